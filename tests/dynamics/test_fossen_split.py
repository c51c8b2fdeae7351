"""The Fossen split of h (C v, D v, g), the added-mass matrix and one body's Fossen matrices."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from hydrodynamics import coriolis_matrix, rigid_body_inertia
from uvms_pin import UVMS, Fluid, HydroOptions, StateError

import models
from conftest import TEST_URDFS
from helpers import box, random_state, single_body_urdf

MODELS = [None, *sorted(TEST_URDFS)]
CURRENT = Fluid(current=(0.6, -0.4, 0.25))


def load(name, **kwargs):
    return models.uvms(name, **kwargs)


@pytest.mark.parametrize("name", MODELS)
def test_coriolis_damping_restoring_sum_to_h(name, rng):
    uvms = load(name, fluid=CURRENT)
    for _ in range(5):
        q, v, a = random_state(uvms, rng, speed=2.0)
        h = uvms.nonlinear_effects(q, v)
        C, D, g = (uvms.coriolis_forces(q, v), uvms.damping_forces(q, v),
                   uvms.restoring_forces(q))
        # one kernel pass, grouped differently: equal to a few ulp, not bitwise
        np.testing.assert_allclose(C + D + g, h, rtol=0, atol=1e-12 * (1 + np.abs(h).max()))
        forces = uvms.hydro_generalized_forces(q, v, a)
        np.testing.assert_array_equal(D, -forces["drag"])
        at_rest = uvms.hydro_generalized_forces(q, np.zeros(uvms.nv), np.zeros(uvms.nv))
        np.testing.assert_allclose(g, -(at_rest["gravity"] + at_rest["buoyancy"]),
                                   rtol=1e-15, atol=1e-13)
        split = uvms.fossen_split(q, v)
        for x, y in zip(split, (C, D, g)):
            np.testing.assert_array_equal(x, y)
        M_A = uvms.added_mass_matrix(q)
        np.testing.assert_allclose(M_A, uvms.mass_matrix(q) - uvms.rigid_mass_matrix(q),
                                   rtol=0, atol=1e-12 * np.abs(M_A).max())


def test_restoring_forces_without_buoyancy_are_pinocchios_generalized_gravity(rng):
    uvms = load(None, hydro=HydroOptions(buoyancy=False))
    data = uvms.model.createData()
    for _ in range(3):
        q, _, _ = random_state(uvms, rng)
        np.testing.assert_allclose(uvms.restoring_forces(q),
                                   pin.computeGeneralizedGravity(uvms.model, data, q),
                                   rtol=1e-12, atol=1e-11)


def test_each_part_is_zero_with_its_terms_off(rng):
    uvms = load("damped", fluid=CURRENT, hydro=HydroOptions.only("added_mass"))
    q, v, _ = random_state(uvms, rng, speed=2.0)
    np.testing.assert_array_equal(uvms.damping_forces(q, v), 0.0)
    np.testing.assert_array_equal(uvms.restoring_forces(q), 0.0)
    # equal to round-off: the RNEA sums the rigid and added-mass forces per body before
    # projecting, the split projects them apart
    h = uvms.nonlinear_effects(q, v)
    np.testing.assert_allclose(uvms.coriolis_forces(q, v), h, rtol=0,
                               atol=1e-14 * np.abs(h).max())
    rigid = load("damped", hydro=HydroOptions.rigid())
    np.testing.assert_array_equal(rigid.added_mass_matrix(q), 0.0)


# --------------------------------------------------------------- Fossen matrices
def _fossen_C_RB(m, r_g, I_o, nu):
    """Fossen (2011) eq. 3.60, written out: I_o is the inertia about the body origin."""
    def S(a):
        return np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])
    v, w = nu[:3], nu[3:]
    top = -m * S(v) - m * S(S(w) @ r_g)
    C = np.zeros((6, 6))
    C[:3, 3:] = top
    C[3:, :3] = top
    C[3:, 3:] = m * S(S(v) @ r_g) - S(I_o @ w)
    return C


def _fossen_C_A_diagonal(m_A, nu):
    """Fossen (2011) eq. 6.51 for a diagonal M_A = -diag(X_udot, ..., N_rdot)."""
    X, Y, Z, K, M, N = (-x for x in m_A)  # SNAME derivatives X_udot ... N_rdot
    u, v, w, p, q, r = nu
    return np.array([
        [0, 0, 0, 0, -Z * w, Y * v],
        [0, 0, 0, Z * w, 0, -X * u],
        [0, 0, 0, -Y * v, X * u, 0],
        [0, -Z * w, Y * v, 0, -N * r, M * q],
        [Z * w, 0, -X * u, N * r, 0, -K * p],
        [-Y * v, X * u, 0, -M * q, K * p, 0],
    ])


def test_rigid_coriolis_matches_fossen_closed_form_and_pinocchio_inertia(rng):
    m, r_g = 11.5, np.array([0.02, -0.01, -0.03])
    I_g = np.array([[0.16, 0.01, 0.0], [0.01, 0.2, 0.02], [0.0, 0.02, 0.25]])
    M_RB = rigid_body_inertia(m, r_g, I_g)
    np.testing.assert_allclose(M_RB, pin.Inertia(m, r_g, I_g).matrix(), rtol=1e-15, atol=1e-15)
    I_o = M_RB[3:, 3:]
    for _ in range(5):
        nu = rng.normal(size=6)
        C = coriolis_matrix(M_RB, nu)
        np.testing.assert_allclose(C, _fossen_C_RB(m, r_g, I_o, nu), rtol=1e-14, atol=1e-14)
        np.testing.assert_allclose(C, -C.T, atol=1e-15)
        # C nu is the rigid body's gyroscopic wrench, Pinocchio's v x* (I v)
        bias = pin.Motion(nu).cross(pin.Inertia(m, r_g, I_g) * pin.Motion(nu)).vector
        np.testing.assert_allclose(C @ nu, bias, rtol=1e-13, atol=1e-13)


def test_added_mass_coriolis_matches_fossen_closed_form(rng):
    m_A = np.array([5.5, 12.7, 14.6, 0.12, 0.12, 0.12])
    for _ in range(5):
        nu = rng.normal(size=6)
        np.testing.assert_allclose(coriolis_matrix(np.diag(m_A), nu),
                                   _fossen_C_A_diagonal(m_A, nu), rtol=1e-14, atol=1e-14)
    # cross-coupled M_A: Munk moment (m22 - m11) u v on the yaw axis of an elongated body
    M_A = np.diag(m_A)
    M_A[1, 5] = M_A[5, 1] = 0.4
    nu = np.array([1.2, 0.3, 0.0, 0.0, 0.0, 0.0])
    C = coriolis_matrix(M_A, nu)
    assert (C @ nu)[5] == pytest.approx((m_A[1] - m_A[0]) * 1.2 * 0.3, rel=1e-14)
    assert (C @ nu)[3] == pytest.approx(0.0, abs=1e-15)


def hull(damping_law: bool = True) -> str:
    law = ('<linear_damping value="4.03 6.22 5.18 0.07 0.07 0.07"/>'
           '<quadratic_damping value="18.18 21.66 36.99 1.55 1.55 1.55"/>') if damping_law else ""
    return single_body_urdf(
        box("0.5 0.35 0.25"), mass=20.0, com="0.02 0 -0.03",
        hydro=f'<hydrodynamics><drag coefficient="1.0"/>{law}'
              '<center_of_buoyancy xyz="0 0 0.04"/></hydrodynamics>')


def test_fossen_equation_of_one_body_closes_with_forward_dynamics(rng):
    """M_RB nu_dot + C_RB nu + M_A nu_r_dot + C_A nu_r + D nu_r + g = tau for a lone body."""
    uvms = UVMS.from_urdf_text(hull(), fluid=CURRENT)
    strips_only = UVMS.from_urdf_text(hull(damping_law=False), fluid=CURRENT)
    for _ in range(5):
        q, v, _ = random_state(uvms, rng, speed=1.5)
        tau = rng.normal(size=6) * 20.0
        nu_dot = uvms.forward_dynamics(q, v, tau)
        f = uvms.fossen_matrices(q, v)
        assert f.body == "body"
        np.testing.assert_allclose(f.residual(nu_dot, tau), 0.0, atol=1e-10 * np.abs(tau).max())
        # the damping vector is the law's D(nu_r) nu_r plus the strips
        strips = -strips_only.body_wrenches(q, v)["drag"][0]
        np.testing.assert_allclose(f.damping, f.D @ f.nu_r + strips, rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(f.C_A, -f.C_A.T, atol=1e-14)
        np.testing.assert_allclose(f.M_RB[:3, :3], 20.0 * np.eye(3))


def test_fossen_matrices_of_an_arm_link_and_bad_body(rng):
    uvms = load("damped", fluid=CURRENT)
    q, v, _ = random_state(uvms, rng)
    f = uvms.fossen_matrices(q, v, body="upper")
    row = uvms.bodies["upper"]
    np.testing.assert_array_equal(f.M_A, row.added_mass_L)
    np.testing.assert_allclose(f.g, -(uvms.body_wrenches(q, v)["gravity"][1]
                                      + uvms.body_wrenches(q, v)["buoyancy"][1]))
    assert uvms.fossen_matrices(q, v).body == "vehicle"
    with pytest.raises(StateError, match="no body named 'nope'"):
        uvms.fossen_matrices(q, v, body="nope")
