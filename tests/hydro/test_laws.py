"""Added mass (eq. 40.2), gravity and buoyancy (eq. 40.9), current, spatial algebra, bodies."""

import numpy as np
import pytest

from hydrodynamics import (
    Cylinder,
    Fluid,
    HydroBody,
    HydrodynamicsError,
    HydroOverride,
    PlacedShape,
    Sphere,
    added_mass_velocity_wrench,
    added_mass_wrench,
    buoyancy_wrench,
    force_cross,
    gravity_wrench,
    motion_cross,
    relative_twist,
    relative_twist_rate_offset,
)
from hydrodynamics.spatial import transform_inertia_to, twist_transform, wrench_transform

RNG = np.random.default_rng(11)


def random_rotation():
    Q, R = np.linalg.qr(RNG.normal(size=(3, 3)))
    Q = Q @ np.diag(np.sign(np.diag(R)))
    return Q * np.linalg.det(Q)


def random_spd(n=6):
    A = RNG.normal(size=(n, n))
    return A @ A.T + n * np.eye(n)


def test_force_cross_is_dual_of_motion_cross():
    for _ in range(20):
        nu, m, f = RNG.normal(size=(3, 6))
        assert motion_cross(nu, m) @ f == pytest.approx(-(m @ force_cross(nu, f)))


def test_transforms_preserve_power_and_energy():
    R, p = random_rotation(), RNG.normal(size=3)
    X, Xs = twist_transform(R, p), wrench_transform(R, p)
    np.testing.assert_allclose(Xs, np.linalg.inv(X).T, atol=1e-12)
    M = random_spd()
    M_A = transform_inertia_to(M, R, p)
    nu_A = RNG.normal(size=6)
    # the same motion seen in B: nu_B = X_BA nu_A
    X_BA = np.linalg.inv(X)
    nu_B = X_BA @ nu_A
    assert nu_A @ M_A @ nu_A == pytest.approx(nu_B @ M @ nu_B)


def test_added_mass_velocity_term_does_no_work():
    for _ in range(50):
        M = random_spd()
        nu = RNG.normal(size=6) * 3
        assert nu @ added_mass_velocity_wrench(M, nu) == pytest.approx(0.0, abs=1e-10)


def test_added_mass_wrench_formula_and_stacking():
    M = np.stack([random_spd(), random_spd()])
    nu, nu_dot = RNG.normal(size=(2, 6)), RNG.normal(size=(2, 6))
    W = added_mass_wrench(M, nu, nu_dot)
    for i in range(2):
        wx = np.array([[0, -nu[i, 5], nu[i, 4]], [nu[i, 5], 0, -nu[i, 3]],
                       [-nu[i, 4], nu[i, 3], 0]])
        vx = np.array([[0, -nu[i, 2], nu[i, 1]], [nu[i, 2], 0, -nu[i, 0]],
                       [-nu[i, 1], nu[i, 0], 0]])
        op = np.block([[wx, np.zeros((3, 3))], [vx, wx]])  # eq. 40.2
        np.testing.assert_allclose(W[i], -M[i] @ nu_dot[i] - op @ M[i] @ nu[i], rtol=1e-12)


def test_munk_moment_of_elongated_body():
    m11, m22 = 5.0, 40.0
    M = np.diag([m11, m22, m22, 0.0, 3.0, 3.0])
    u, v = 1.5, 0.4
    W = added_mass_velocity_wrench(M, [u, v, 0, 0, 0, 0])
    np.testing.assert_allclose(W, [0, 0, 0, 0, 0, -(m22 - m11) * u * v], atol=1e-14)


def test_buoyancy_is_rho_v_g_at_center_of_buoyancy():
    R = random_rotation()
    cob = np.array([0.1, -0.2, 0.05])
    W = buoyancy_wrench(R, 0.02, cob, 1025.0, 9.8)
    f_W = np.array([0, 0, 1025.0 * 0.02 * 9.8])
    np.testing.assert_allclose(W[:3], R.T @ f_W)
    np.testing.assert_allclose(W[3:], np.cross(cob, R.T @ f_W))
    G = gravity_wrench(R, 3.0, cob, 9.8)
    np.testing.assert_allclose(G[:3], R.T @ [0, 0, -3.0 * 9.8])


def test_relative_twist_and_rate_offset():
    R = random_rotation()
    nu = RNG.normal(size=6)
    v_c = np.array([0.5, -1.0, 0.2])
    nu_r = relative_twist(nu, R, v_c)
    np.testing.assert_allclose(nu_r[:3], nu[:3] - R.T @ v_c)
    np.testing.assert_allclose(nu_r[3:], nu[3:])
    # d/dt (R^T v_c) with R_dot = R w~  is -w x R^T v_c; the offset is its negative
    dt = 1e-6
    w = nu[3:]
    from scipy.spatial.transform import Rotation

    # central difference: its error O(dt^2) is far below the tolerance whatever the state
    R_plus = R @ Rotation.from_rotvec(w * dt).as_matrix()
    R_minus = R @ Rotation.from_rotvec(-w * dt).as_matrix()
    numeric = -(R_plus.T @ v_c - R_minus.T @ v_c) / (2.0 * dt)
    np.testing.assert_allclose(relative_twist_rate_offset(nu, R, v_c)[:3], numeric, rtol=1e-7,
                               atol=1e-9 * np.linalg.norm(w) * np.linalg.norm(v_c))


def test_fluid_validation():
    with pytest.raises(HydrodynamicsError, match="rho"):
        Fluid(rho=-1.0)
    with pytest.raises(HydrodynamicsError, match="current"):
        Fluid(current=(0.0, float("nan"), 0.0))
    with pytest.raises(HydrodynamicsError, match="current"):
        Fluid(current=(1.0, 2.0))
    f = Fluid(current=[1, 2, 3])
    assert f == Fluid(current=(1.0, 2.0, 3.0))
    np.testing.assert_array_equal(f.gravity_W, [0, 0, -9.8])


def test_body_combines_shapes_and_moves_added_mass_to_link_origin():
    R = random_rotation()
    p = np.array([0.2, 0.0, -0.1])
    cyl = Cylinder(0.05, 0.4)
    ball = Sphere(0.08)
    body = HydroBody.from_shapes(
        "arm", [PlacedShape(cyl, R, p), PlacedShape(ball, np.eye(3), [0.0, 0.3, 0.0])], rho=1000.0
    )
    assert body.volume == pytest.approx(cyl.volume + ball.volume)
    cob = (cyl.volume * p + ball.volume * np.array([0, 0.3, 0])) / body.volume
    np.testing.assert_allclose(body.center_of_buoyancy_L, cob)
    # pure translation: added mass of translation equals the rotated shape matrices
    expected = R @ cyl.added_mass(1000.0)[:3, :3] @ R.T + ball.added_mass(1000.0)[:3, :3]
    np.testing.assert_allclose(body.added_mass_L[:3, :3], expected, rtol=1e-12)
    assert body.drag_coefficients == (1.1, 0.47)
    assert len(body.strips) == 8 + 1


def test_override_validation():
    with pytest.raises(HydrodynamicsError, match="symmetric"):
        HydroOverride(added_mass=np.triu(np.ones((6, 6))))
    with pytest.raises(HydrodynamicsError, match="positive semi-definite"):
        HydroOverride(added_mass=-np.eye(6))
    with pytest.raises(HydrodynamicsError, match="volume"):
        HydroOverride(volume=-1.0)
    with pytest.raises(HydrodynamicsError, match="link 'x'.*no collision geometry"):
        HydroBody.from_shapes("x", [], rho=1000.0)


def integer_and_float(*arrays):
    """The same numbers as integer arrays and as float64 arrays."""
    ints = [np.asarray(a).astype(int) for a in arrays]
    floats = [np.asarray(a, dtype=np.float64) for a in arrays]
    return ints, floats


def test_the_laws_accept_integer_input():
    """A law called with integers (a twist of [1, 0, 0, 0, 0, 2], a mass of 3) gives the
    float answer: each converts its inputs to float64 first (an integer array would make
    in-place updates truncate or fail)."""
    from hydrodynamics.added_mass import added_mass_velocity_wrench, added_mass_wrench
    from hydrodynamics.buoyancy import buoyancy_wrench, gravity_wrench
    from hydrodynamics.coriolis import coriolis_matrix, rigid_body_inertia
    from hydrodynamics.current import relative_twist, relative_twist_rate_offset
    from hydrodynamics.damping import damping_wrench, damping_wrench_jacobian, damping_wrenches
    from hydrodynamics.spatial import force_cross, motion_cross, wrench_transform

    R = np.array([[0, -1, 0], [1, 0, 0], [0, 0, 1]])  # a quarter turn: integer entries
    nu = np.array([1, 0, -2, 0, 1, 2])
    M = np.diag([3, 4, 5, 1, 2, 3]) + np.eye(6, k=1) + np.eye(6, k=-1)
    v_c = np.array([1, 2, 0])
    cases = [
        (relative_twist, (nu, R, v_c)),
        (relative_twist_rate_offset, (nu, R, v_c)),
        (gravity_wrench, (R, 3, np.array([0, 1, -1]), 10)),
        (buoyancy_wrench, (R, 2, np.array([1, 0, 1]), 1000, 10)),
        (coriolis_matrix, (M, nu)),
        (rigid_body_inertia, (3, np.array([0, 1, 0]), np.diag([1, 2, 3]))),
        (added_mass_velocity_wrench, (M, nu)),
        (added_mass_wrench, (M, nu, nu[::-1])),
        (motion_cross, (nu, nu[::-1])),
        (force_cross, (nu, nu[::-1])),
        (wrench_transform, (R, v_c)),
    ]
    Mf = M.astype(np.float64)  # the damping law's matrices are float arrays by contract
    damping = [(damping_wrench, (nu,)), (damping_wrench_jacobian, (nu,)),
               (damping_wrenches, (nu[None],))]
    for function, (x,) in damping:
        n = Mf if x.ndim == 1 else Mf[None]
        np.testing.assert_allclose(function(n, n, n, x.astype(int)),
                                   function(n, n, n, x.astype(np.float64)), rtol=1e-15)
    for function, args in cases:
        arrays = [a for a in args if isinstance(a, np.ndarray)]
        ints, floats = integer_and_float(*arrays)
        it_i, it_f = iter(ints), iter(floats)
        as_int = [next(it_i) if isinstance(a, np.ndarray) else a for a in args]
        as_float = [next(it_f) if isinstance(a, np.ndarray) else float(a) for a in args]
        expected = np.asarray(function(*as_float))
        got = np.asarray(function(*as_int))
        assert got.dtype == np.float64, function.__name__
        np.testing.assert_allclose(got, expected, rtol=1e-15, atol=0, err_msg=function.__name__)


def test_coriolis_matrix_blocks_of_a_body():
    """``C(nu) = [[0, -S(M11 v + M12 w)], [-S(M11 v + M12 w), -S(M21 v + M22 w)]]``
    (Fossen 2011 eq. 6.43), checked entry by entry on a full M."""
    from hydrodynamics.coriolis import coriolis_matrix
    from hydrodynamics.spatial import skew

    rng = np.random.default_rng(3)
    A = rng.normal(size=(6, 6))
    M = A @ A.T + 6 * np.eye(6)
    nu = rng.normal(size=6)
    p = M @ nu
    C = coriolis_matrix(M, nu)
    np.testing.assert_allclose(C[:3, :3], 0.0)
    np.testing.assert_allclose(C[:3, 3:], -skew(p[:3]))
    np.testing.assert_allclose(C[3:, :3], -skew(p[:3]))
    np.testing.assert_allclose(C[3:, 3:], -skew(p[3:]))
    np.testing.assert_allclose(nu @ C @ nu, 0.0, atol=1e-12)  # it does no work
