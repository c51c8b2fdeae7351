"""The damping law of hydrodynamics.damping: hand values, its Jacobian, dissipation."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hydrodynamics import (
    Cuboid,
    HydroBody,
    HydroOverride,
    LumpedLoad,
    PlacedShape,
    Sphere,
    damping_wrench,
    damping_wrench_jacobian,
    damping_wrenches,
    drag_wrenches,
)

ZERO = np.zeros((6, 6))
BLUEROV2_LINEAR = np.array([4.03, 6.22, 5.18, 0.07, 0.07, 0.07])
BLUEROV2_QUADRATIC = np.array([18.18, 21.66, 36.99, 1.55, 1.55, 1.55])


def test_diagonal_hand_values():
    nu = np.array([0.5, -0.2, 0.1, 0.3, -1.0, 2.0])
    got = damping_wrench(np.diag(BLUEROV2_LINEAR), np.diag(BLUEROV2_QUADRATIC), ZERO, nu)
    # surge: -(4.03 * 0.5 + 18.18 * 0.5 * |0.5|) = -(2.015 + 4.545)
    assert got[0] == pytest.approx(-6.56, rel=1e-14)
    # sway: -(6.22 * -0.2 + 21.66 * -0.2 * 0.2) = 1.244 + 0.8664
    assert got[1] == pytest.approx(2.1104, rel=1e-14)
    # yaw: -(0.07 * 2 + 1.55 * 2 * 2)
    assert got[5] == pytest.approx(-6.34, rel=1e-14)
    np.testing.assert_allclose(
        got, -(BLUEROV2_LINEAR * nu + BLUEROV2_QUADRATIC * np.abs(nu) * nu), rtol=1e-15)


def test_full_matrices_and_forward_speed_hand_values():
    D_L = np.zeros((6, 6))
    D_L[1, 5] = 2.0  # sway force from yaw rate
    Q = np.zeros((6, 6))
    Q[5, 1] = 3.0  # yaw moment from |v| v
    D_F = np.zeros((6, 6))
    D_F[1, 1] = 0.5  # sway force u_r * v_r (UUV's linear_damping_forward_speed)
    nu = np.array([-2.0, 0.4, 0.0, 0.0, 0.0, 0.25])
    got = damping_wrench(D_L, Q, D_F, nu)
    expected = np.zeros(6)
    expected[1] = -(2.0 * 0.25 + (-2.0) * 0.5 * 0.4)  # the forward speed keeps its sign
    expected[5] = -(3.0 * 0.4 * 0.4)
    np.testing.assert_allclose(got, expected, rtol=1e-15, atol=1e-300)


def test_batch_equals_single(rng):
    n = 4
    D_L = rng.normal(size=(n, 6, 6))
    Q = rng.normal(size=(n, 6, 6))
    D_F = rng.normal(size=(n, 6, 6))
    nu = rng.normal(size=(n, 6))
    batch = damping_wrenches(D_L, Q, D_F, nu)
    for i in range(n):
        np.testing.assert_allclose(batch[i], damping_wrench(D_L[i], Q[i], D_F[i], nu[i]),
                                   rtol=1e-14, atol=1e-14)


def test_velocity_jacobian_against_central_differences(rng):
    D_L, Q, D_F = rng.normal(size=(3, 6, 6))
    for _ in range(5):
        nu = rng.normal(size=6)
        J = damping_wrench_jacobian(D_L, Q, D_F, nu)
        eps = 1e-6
        fd = np.empty((6, 6))
        for k in range(6):
            step = np.zeros(6)
            step[k] = eps
            fd[:, k] = (damping_wrench(D_L, Q, D_F, nu + step)
                        - damping_wrench(D_L, Q, D_F, nu - step)) / (2 * eps)
        # central differences of a quadratic are exact up to round-off ~ 1e-16 / eps
        np.testing.assert_allclose(J, fd, rtol=0, atol=1e-8)


def test_quadratic_coefficient_equals_a_sphere_strip_drag_in_translation():
    """A sphere's strips give 1/2 rho C_D (pi a^2) |U| U for any pure translation."""
    rho, radius, cd = 1025.0, 0.1, 0.47
    strips_body = HydroBody.from_shapes("ball", [PlacedShape(Sphere(radius))], rho=rho,
                                        override=HydroOverride(drag_coefficient=cd))
    k = 0.5 * rho * cd * np.pi * radius**2
    law_body = HydroBody.from_shapes(
        "ball", [PlacedShape(Sphere(radius))], rho=rho,
        override=HydroOverride(quadratic_damping=[k, k, k, 0.0, 0.0, 0.0]))
    assert len(law_body.strips) == 0 and len(law_body.segments) == 0
    for nu in ([0.7, 0.0, 0.0, 0, 0, 0], [0.0, -1.3, 0.0, 0, 0, 0], [0.0, 0.0, 0.4, 0, 0, 0]):
        nu = np.array(nu, dtype=float)
        strips = drag_wrenches(strips_body.strips,
                               np.zeros(len(strips_body.strips), dtype=np.intp), nu[None])[0]
        law = damping_wrench(law_body.linear_damping_L, law_body.quadratic_damping_L,
                             law_body.forward_speed_damping_L, nu)
        np.testing.assert_allclose(law, strips, rtol=2e-3, atol=1e-9 * np.abs(strips).max())


def test_damping_law_removes_strips_unless_a_drag_coefficient_is_given():
    shape = [PlacedShape(Cuboid((0.4, 0.3, 0.2)))]
    plain = HydroBody.from_shapes("box", shape, rho=1000.0)
    assert len(plain.segments) > 0 and not plain.has_damping_law
    law = HydroBody.from_shapes("box", shape, rho=1000.0,
                                override=HydroOverride(linear_damping=[1.0] * 6))
    assert len(law.segments) == 0 and len(law.strips) == 0 and law.drag_coefficients == ()
    assert law.has_damping_law
    both = HydroBody.from_shapes("box", shape, rho=1000.0,
                                 override=HydroOverride(linear_damping=[1.0] * 6,
                                                        drag_coefficient=1.2))
    assert len(both.segments) == len(plain.segments) and both.drag_coefficients == (1.2,)
    np.testing.assert_array_equal(law.added_mass_L, plain.added_mass_L)


def test_lumped_volumes_add_to_buoyancy_at_their_points():
    shape = [PlacedShape(Cuboid((0.4, 0.3, 0.2)), p_LS=(0.1, 0.0, 0.0))]
    loads = (LumpedLoad("foam", 0.1, 0.004, (0.0, 0.0, 0.2)),
             LumpedLoad("lead", 2.0, 0.0, (0.0, 0.0, -0.2)))
    body = HydroBody.from_shapes("box", shape, rho=1000.0, override=HydroOverride(lumped=loads))
    V0 = 0.4 * 0.3 * 0.2
    assert body.volume == pytest.approx(V0 + 0.004, rel=1e-15)
    np.testing.assert_allclose(body.center_of_buoyancy_L,
                               (V0 * np.array([0.1, 0, 0]) + 0.004 * np.array([0, 0, 0.2]))
                               / (V0 + 0.004), rtol=1e-14)
    only = HydroBody.from_shapes("dvl", [], rho=1000.0,
                                 override=HydroOverride(lumped=(loads[0],)))
    assert only.volume == 0.004
    np.testing.assert_allclose(only.center_of_buoyancy_L, [0, 0, 0.2])
    np.testing.assert_array_equal(only.added_mass_L, np.zeros((6, 6)))


@pytest.mark.slow
@settings(max_examples=300, deadline=None)
@given(
    nu=st.lists(st.floats(-20.0, 20.0), min_size=6, max_size=6),
    seed=st.integers(0, 2**31 - 1),
)
def test_damping_power_is_never_positive(nu, seed):
    """Drag power nu . F <= 0 for every checked D_L (PSD) and Q (dominant diagonal)."""
    rng = np.random.default_rng(seed)
    A = rng.normal(size=(6, 6))
    D_L = A @ A.T
    # a Q with off-diagonal terms that just passes the dominance check
    Q = rng.normal(size=(6, 6))
    np.fill_diagonal(Q, 0.0)
    bound = np.abs(Q).sum(axis=1) / 3 + 2 * np.abs(Q).sum(axis=0) / 3
    Q = HydroOverride(quadratic_damping=Q + np.diag(bound)).quadratic_damping
    skew = rng.normal(size=(6, 6))
    D_L = D_L + (skew - skew.T)  # a skew part does no work
    nu = np.array(nu)
    wrench = damping_wrench(HydroOverride(linear_damping=D_L).linear_damping, Q, ZERO, nu)
    scale = (np.abs(D_L) @ np.abs(nu) + np.abs(Q) @ nu**2) @ np.abs(nu)
    assert nu @ wrench <= 1e-12 * (1.0 + scale)
