"""Hydrodynamics projected through the Jacobians: structure, analytic values, fext path."""

import math

import numpy as np
import pinocchio as pin
import pytest

from uvms_pin import UVMS, Fluid, HydroOptions

import models
from conftest import TEST_URDFS
from helpers import box, cylinder, random_state, single_body_urdf, sphere

MODELS = [None, *sorted(TEST_URDFS)]
CURRENT = Fluid(current=(0.6, -0.4, 0.25))
IDEAL = HydroOptions(drag=False, buoyancy=False, gravity=False, current=False)


def load(name, **kwargs):
    return models.uvms(name, **kwargs)


@pytest.mark.parametrize("name", MODELS)
def test_mass_matrix_symmetric_positive_definite(name, rng):
    uvms = load(name)
    for _ in range(10):
        q, _, _ = random_state(uvms, rng)
        M = uvms.mass_matrix(q)
        np.testing.assert_array_equal(M, M.T)
        assert np.linalg.eigvalsh(M)[0] > 0.0
        # added mass only adds: M - M_RB is positive semi-definite
        assert np.linalg.eigvalsh(M - uvms.rigid_mass_matrix(q))[0] > -1e-12


@pytest.mark.parametrize("name", MODELS)
def test_ideal_fluid_power_identity(name, rng):
    """v . h_vp = 1/2 v . M_dot v (the velocity terms do no net work)."""
    uvms = load(name, hydro=IDEAL)
    for _ in range(5):
        q, v, _ = random_state(uvms, rng, speed=2.0)
        h = uvms.nonlinear_effects(q, v)

        def M_along(eps):
            return uvms.mass_matrix(uvms.integrate(q, eps * v))

        # Richardson-extrapolated central difference of M along v
        d1 = (M_along(1e-4) - M_along(-1e-4)) / 2e-4
        d2 = (M_along(2e-4) - M_along(-2e-4)) / 4e-4
        M_dot = (4 * d1 - d2) / 3
        lhs, rhs = v @ h, 0.5 * v @ M_dot @ v
        assert lhs == pytest.approx(rhs, rel=1e-8, abs=1e-9 * np.abs(h) @ np.abs(v))


@pytest.mark.parametrize("name", MODELS)
def test_drag_never_adds_energy(name, rng):
    uvms = load(name, fluid=CURRENT, hydro=HydroOptions.only("drag"))
    for _ in range(20):
        q, v, _ = random_state(uvms, rng, speed=3.0)
        wrenches = uvms.body_wrenches(q, v)["drag"]
        kin = uvms.body_kinematics(q, v)
        for i, W in enumerate(wrenches):
            R = kin.R_WL[i]
            nu_r = kin.nu_L[i] - np.concatenate([R.T @ CURRENT.current, np.zeros(3)])
            assert W @ nu_r <= 1e-12 * np.abs(W) @ np.abs(nu_r)


@pytest.mark.parametrize("name", MODELS)
def test_jacobian_projection_equals_pinocchio_fext(name, rng):
    uvms = load(name, fluid=CURRENT)
    data = uvms.model.createData()
    for _ in range(5):
        q, v, a = random_state(uvms, rng, speed=2.0)
        fext = uvms.joint_external_forces(q, v, a)
        tau = uvms.inverse_dynamics(q, v, a)
        np.testing.assert_allclose(pin.rnea(uvms.model, data, q, v, a, fext), tau,
                                   rtol=1e-10, atol=1e-9)
        np.testing.assert_allclose(pin.aba(uvms.model, data, q, v, tau, fext), a,
                                   rtol=1e-8, atol=1e-8)


@pytest.mark.parametrize("name", MODELS)
def test_generalized_forces_close_the_equation(name, rng):
    """M_RB a + C_RB v = tau + Q_total, and Q per term equals sum J^T F per body."""
    uvms = load(name, fluid=CURRENT)
    data = uvms.model.createData()
    q, v, a = random_state(uvms, rng, speed=2.0)
    Q = uvms.hydro_generalized_forces(q, v, a)
    tau = uvms.inverse_dynamics(q, v, a)
    rigid = pin.rnea(uvms.model, data, q, v, a) - pin.computeGeneralizedGravity(
        uvms.model, data, q)
    np.testing.assert_allclose(rigid, tau + Q["total"], rtol=1e-10, atol=1e-9)
    np.testing.assert_allclose(Q["total"], sum(Q[t] for t in ("added_mass", "drag", "buoyancy",
                                                               "gravity")))
    kin = uvms.body_kinematics(q, v)
    W = uvms.body_wrenches(q, v, a)
    for term in ("added_mass", "drag", "buoyancy", "gravity", "total"):
        np.testing.assert_allclose(np.einsum("bki,bk->i", kin.J_L, W[term]), Q[term],
                                   rtol=1e-12, atol=1e-10)


def test_round_trip_with_all_terms_and_current(rng):
    uvms = load("branched", fluid=CURRENT)
    for _ in range(10):
        q, v, _ = random_state(uvms, rng, speed=3.0)
        tau = 20 * rng.normal(size=uvms.nv)
        a = uvms.forward_dynamics(q, v, tau)
        np.testing.assert_allclose(uvms.inverse_dynamics(q, v, a), tau, rtol=1e-10, atol=1e-9)


# ------------------------------------------------------------- analytic values
def test_buoyancy_generalized_force_is_rho_v_g_at_cob(write_urdf, rng):
    hydro = '<hydrodynamics><center_of_buoyancy xyz="0.02 -0.01 0.05"/></hydrodynamics>'
    uvms = UVMS.from_urdf(write_urdf(single_body_urdf(sphere(0.1), hydro=hydro)),
                          hydro=HydroOptions.only("buoyancy"))
    q, v, a = random_state(uvms, rng)
    Q = uvms.hydro_generalized_forces(q, v, a)["buoyancy"]
    R = pin.XYZQUATToSE3(q[:7]).rotation
    f_body = R.T @ [0, 0, 1025.0 * (4 / 3 * math.pi * 0.001) * 9.8]
    np.testing.assert_allclose(Q[:3], f_body, rtol=1e-12)
    np.testing.assert_allclose(Q[3:], np.cross([0.02, -0.01, 0.05], f_body), rtol=1e-12)


def test_cylinder_transverse_added_mass_in_mass_matrix(write_urdf):
    r, L = 0.05, 0.4
    uvms = UVMS.from_urdf(write_urdf(single_body_urdf(cylinder(r, L))))
    q = uvms.neutral()
    M_A = uvms.mass_matrix(q) - uvms.rigid_mass_matrix(q)
    transverse = 1025.0 * math.pi * r * r * L
    assert M_A[0, 0] == pytest.approx(transverse, rel=1e-12)
    assert M_A[1, 1] == pytest.approx(transverse, rel=1e-12)
    assert M_A[3, 3] == pytest.approx(transverse * L * L / 12, rel=1e-12)


def test_cylinder_cross_flow_drag_from_a_current(write_urdf):
    """A cylinder at rest in a current U normal to its axis feels 1/2 rho C_D (2 r L) U^2."""
    r, L, U = 0.05, 0.4, 1.3
    uvms = UVMS.from_urdf(write_urdf(single_body_urdf(cylinder(r, L))),
                          fluid=Fluid(current=(0.0, U, 0.0)), hydro=HydroOptions.only("drag"))
    Q = uvms.hydro_generalized_forces(uvms.neutral(), np.zeros(6), np.zeros(6))["drag"]
    np.testing.assert_allclose(Q, [0, 0.5 * 1025.0 * 1.1 * 2 * r * L * U * U, 0, 0, 0, 0],
                               rtol=1e-12, atol=1e-12)


def test_munk_moment_on_lone_elongated_body(write_urdf):
    uvms = UVMS.from_urdf(write_urdf(single_body_urdf(box("1.0 0.2 0.2"))), hydro=IDEAL)
    M_A = uvms.bodies["body"].added_mass_L
    m11, m22 = M_A[0, 0], M_A[1, 1]
    assert m22 > 5 * m11
    u, v = 1.2, 0.3
    h = uvms.nonlinear_effects(uvms.neutral(), [u, v, 0, 0, 0, 0])
    # h is on the left of M a + h = tau: +(m22 - m11) u v; the applied moment is its negative
    np.testing.assert_allclose(h, [0, 0, 0, 0, 0, (m22 - m11) * u * v], atol=1e-12)
    W = uvms.body_wrenches(uvms.neutral(), [u, v, 0, 0, 0, 0])["added_mass"][0]
    assert W[5] == pytest.approx(-(m22 - m11) * u * v)


def test_body_moving_with_the_current_feels_no_drag(rng):
    uvms = load(None, fluid=CURRENT)
    q = uvms.neutral()
    q[3:7] = [0.1, -0.2, 0.3, 0.927]
    q[3:7] /= np.linalg.norm(q[3:7])
    R = pin.XYZQUATToSE3(q[:7]).rotation
    v = np.zeros(uvms.nv)
    v[:3] = R.T @ CURRENT.current
    W = uvms.body_wrenches(q, v)
    np.testing.assert_allclose(W["drag"], 0.0, atol=1e-12)
    np.testing.assert_allclose(W["added_mass"], 0.0, atol=1e-12)


def test_prescribed_joint_dynamics(rng):
    uvms = load(None, fluid=CURRENT)
    q, v, _ = random_state(uvms, rng)
    a_joints = rng.normal(size=uvms.nv - 6)
    thrust = rng.normal(size=6)
    sol = uvms.prescribed_joint_dynamics(q, v, a_joints, thrust)
    np.testing.assert_array_equal(sol.a[6:], a_joints)
    np.testing.assert_array_equal(sol.tau[:6], thrust)
    np.testing.assert_allclose(uvms.forward_dynamics(q, v, sol.tau), sol.a, rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(uvms.inverse_dynamics(q, v, sol.a), sol.tau, rtol=1e-10,
                               atol=1e-9)


def test_each_term_can_be_switched_off(rng):
    full = load(None, fluid=CURRENT)
    q, v, a = random_state(full, rng)
    Q_full = full.hydro_generalized_forces(q, v, a)
    for term in ("added_mass", "drag", "buoyancy", "gravity"):
        alone = full.with_options(hydro=HydroOptions.only(term))
        Q = alone.hydro_generalized_forces(q, v, a)
        np.testing.assert_allclose(Q[term], Q_full[term], rtol=1e-12, atol=1e-12)
        for other in {"added_mass", "drag", "buoyancy", "gravity"} - {term}:
            assert not np.any(Q[other])
    still = full.with_options(hydro=HydroOptions(current=False))
    moving = full.hydro_generalized_forces(q, v, a)["drag"]
    assert not np.allclose(still.hydro_generalized_forces(q, v, a)["drag"], moving)
