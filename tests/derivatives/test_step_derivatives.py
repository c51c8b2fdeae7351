"""Step derivatives (A, B) of RKMK4 and of the Simulator's control period against central
differences on the manifold (the rule and the step in derivative_support.py): of the
step with the numpy reference dynamics, with the Kane dynamics, and of the compiled
``Simulator.step`` (with thrusters, their curves and a thruster on an arm link); the
compiled step derivatives against their Python specification, to round-off."""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin
import pytest
from derivative_support import assert_derivative, relative_error

from uvms_pin import UVMS, Fluid, HydroOptions
from uvms_pin.errors import SimulationError, StateError
from uvms_pin.readers.safe_xml import bundled_urdf_path
from uvms_pin.readers.thrusters import ThrustCurve, ThrusterSpec
from uvms_pin.sim import Simulator, control_period_derivatives, rkmk4_step_derivatives
from uvms_pin.sim.integrators import rkmk4_step
from uvms_pin.sim.step_derivatives import (
    MAX_STAGE_ROTATION,
    inverse_right_jacobian_se3,
    rkmk4_step_derivatives_reference,
    tangent_derivatives,
    thrust_slopes,
)

import models
from conftest import TEST_URDFS
from helpers import FD_STEP, random_state

CURRENT = (0.7, -0.5, 0.3)  # [m/s] in W


def _ad(theta):
    def hat(x):
        return np.array([[0.0, -x[2], x[1]], [x[2], 0.0, -x[0]], [-x[1], x[0], 0.0]])

    out = np.zeros((6, 6))
    out[:3, :3] = out[3:, 3:] = hat(theta[3:])
    out[:3, 3:] = hat(theta[:3])
    return out


def _theta(rng, angle):
    theta = rng.normal(size=6)
    theta[3:] *= angle / np.linalg.norm(theta[3:])
    return theta


@pytest.mark.parametrize("angle", [0.0, 1e-6, 1e-3, 0.05, 0.5, 1.5, 1.99])
def test_inverse_right_jacobian_series(angle):
    """The series equals the inverse of the right Jacobian ``Jr = sum (-ad)^n / (n+1)!``
    (summed here independently, 40 terms) to round-off, and pin.Jlog6(pin.exp6(theta)):
    to 1e-12 from 0.05 rad, to 1e-7 below (Pinocchio 4.1's small-angle branch of Jlog6
    is off by up to 4e-8 at 1e-3 rad; the series is not)."""
    theta = _theta(np.random.default_rng(1), angle)
    Jr = sum(np.linalg.matrix_power(-_ad(theta), n) / math.factorial(n + 1) for n in range(40))
    series = inverse_right_jacobian_se3(theta)
    np.testing.assert_allclose(series, np.linalg.inv(Jr), rtol=0, atol=1e-14)
    np.testing.assert_allclose(series, pin.Jlog6(pin.exp6(theta)), rtol=0,
                               atol=1e-12 if angle >= 0.05 or angle == 0.0 else 1e-7)


@pytest.mark.parametrize("angle", [0.0, 1e-3, 0.3, 1.9])
def test_tangent_derivative_matches_differences(angle):
    rng = np.random.default_rng(2)
    theta, w = _theta(rng, angle), rng.normal(size=6)
    J, D = tangent_derivatives(theta, w)
    np.testing.assert_allclose(J, inverse_right_jacobian_se3(theta), rtol=0, atol=1e-15)
    cols = [(inverse_right_jacobian_se3(theta + FD_STEP * e) @ w
             - inverse_right_jacobian_se3(theta - FD_STEP * e) @ w) / (2 * FD_STEP)
            for e in np.eye(6)]
    assert_derivative("dT/dtheta", D, np.stack(cols, axis=1))


def test_a_stage_turning_too_far_is_refused():
    theta = np.zeros(6)
    theta[5] = MAX_STAGE_ROTATION
    with pytest.raises(SimulationError, match="turns the vehicle by 2 rad"):
        inverse_right_jacobian_se3(theta)


def _step_differences(model, step, q, v, tau, n_controls=None):
    """Central differences of ``step(q, v, tau) -> (q_next, v_next)`` by (dq, dv, dtau),
    and the f_i of their rows: the size of the configuration (the round-off of
    ``difference``) and of the velocities."""
    nv = model.nv
    q_next, v_next = step(q, v, tau)
    cols = []
    for k in range(2 * nv + (n_controls or nv)):
        def shifted(s, k=k):
            dq, dv, dtau = np.zeros(nv), np.zeros(nv), np.zeros(n_controls or nv)
            (dq if k < nv else dv if k < 2 * nv else dtau)[k % nv if k < 2 * nv
                                                           else k - 2 * nv] = s
            qs, vs = step(pin.integrate(model, q, dq), v + dv, tau + dtau)
            return np.concatenate([pin.difference(model, q_next, qs), vs - v_next])
        cols.append((shifted(FD_STEP) - shifted(-FD_STEP)) / (2 * FD_STEP))
    F = np.stack(cols, axis=1)
    sizes = np.concatenate([np.full(nv, 1.0 + np.abs(q_next).max()),
                            np.abs(v_next) + np.abs(v)])
    return F[:, : 2 * nv], F[:, 2 * nv:], sizes


def _check(label, got, A, B, sizes):
    assert_derivative(f"{label} A", got.A, A, sizes)
    assert_derivative(f"{label} B", got.B, B, sizes)


@pytest.mark.slow
@pytest.mark.parametrize("name", [None, "branched"], ids=lambda n: n or "bundled")
def test_step_derivatives_match_the_reference_path(name):
    uvms = models.uvms(name, fluid=Fluid(current=CURRENT))
    rng = np.random.default_rng(7)
    q, v, _ = random_state(uvms, rng, speed=1.5)
    tau = 20.0 * rng.normal(size=uvms.nv)
    dt = 0.01

    def step(qs, vs, taus):
        def f(t, q_, v_):
            M, h, _ = uvms.reference_terms(q_, v_, np.zeros(uvms.nv))
            return q_, v_, np.linalg.solve(M, taus - h)
        return rkmk4_step(uvms.model, f, 0.0, qs, vs, dt)

    got = rkmk4_step_derivatives(uvms, q, v, tau, dt)
    q_next, v_next = step(q, v, tau)
    np.testing.assert_allclose(got.q, q_next, atol=1e-12)
    np.testing.assert_allclose(got.v, v_next, atol=1e-10)
    _check(f"reference step {name}", got, *_step_differences(uvms.model, step, q, v, tau))


@pytest.mark.slow
def test_step_derivatives_match_the_kane_path():
    uvms = models.uvms(fluid=Fluid(current=CURRENT))
    kane = models.kane(fluid=Fluid(current=CURRENT))
    rng = np.random.default_rng(8)
    q, v, _ = random_state(uvms, rng, speed=1.5)
    tau = 20.0 * rng.normal(size=uvms.nv)
    dt = 0.02

    def step(qs, vs, taus):
        return rkmk4_step(uvms.model, lambda t, q_, v_: (q_, v_, kane.forward_dynamics(
            q_, v_, taus)), 0.0, qs, vs, dt)

    got = rkmk4_step_derivatives(uvms, q, v, tau, dt)
    _check("kane step", got, *_step_differences(uvms.model, step, q, v, tau))


def _simulator_differences(sim, u):
    """Central differences of one ``sim.step(u)`` from its current state."""
    q0, v0 = sim.q, sim.v

    def step(qs, vs, us):
        sim.reset(qs, vs)
        return sim.step(us)

    out = _step_differences(sim.uvms.model, step, q0, v0, np.asarray(u, dtype=float),
                            n_controls=sim.n_controls)
    sim.reset(q0, v0)
    return out


def test_control_period_derivatives_match_the_compiled_simulator():
    """Four steps of 5 ms held (zero-order hold), generalized forces, current on."""
    uvms = models.uvms(fluid=Fluid(current=CURRENT))
    rng = np.random.default_rng(9)
    q, v, _ = random_state(uvms, rng, speed=1.0)
    sim = Simulator(uvms, dt=0.005, control_dt=0.02, q0=q, v0=v, joint_limits="ignore")
    tau = 20.0 * rng.normal(size=uvms.nv)
    got = sim.step_derivatives(tau)
    np.testing.assert_array_equal(sim.q, q)  # not stepped
    q_next, v_next = sim.step(tau)
    np.testing.assert_allclose(got.q, q_next, atol=1e-12)
    np.testing.assert_allclose(got.v, v_next, atol=1e-10)
    sim.reset(q, v)
    _check("simulator period", got, *_simulator_differences(sim, tau))
    assert got.stopped == ()


def _bluerov_text(thruster_link="vehicle"):
    text = bundled_urdf_path("bluerov2_heavy_alpha5").read_text()
    return text.replace('<thruster name="thruster1" link="vehicle"',
                        f'<thruster name="thruster1" link="{thruster_link}"')


@pytest.mark.parametrize("link", ["vehicle", "alpha_forearm_link"])
def test_thruster_period_derivatives_match_the_compiled_simulator(link):
    """u = 8 thruster commands (through their thrust curves) + 4 joint torques; with a
    thruster on the forearm, B_T depends on q (the A correction of the period's hold)."""
    uvms = UVMS.from_urdf_text(_bluerov_text(link), fluid=Fluid(current=(0.3, 0.0, -0.1)))
    rng = np.random.default_rng(10)
    q, v, _ = random_state(uvms, rng, speed=0.5)
    sim = Simulator(uvms, dt=0.005, control_dt=0.01, q0=q, v0=v, joint_limits="ignore",
                    actuation="thrusters")
    u = np.concatenate([[0.4, -0.3, 0.1, 0.6, -0.7, 0.2, 0.33, -0.15], rng.normal(size=4)])
    got = sim.step_derivatives(u)
    A, B, sizes = _simulator_differences(sim, u)
    _check(f"thrusters on {link}", got, A, B, sizes)
    held = control_period_derivatives(uvms, q, v, sim.generalized_force(u), 0.005, 2)
    error = relative_error(held.A, A, sizes)
    if link == "vehicle":  # B_T constant: A is that of the held tau
        assert error <= 1e-6
    else:  # without the dependence of B_T on q the check would fail
        assert error > 1e-4


def test_a_clipped_thruster_command_has_no_effect():
    uvms = models.uvms("bluerov2_heavy_alpha5")
    sim = Simulator(uvms, dt=0.01, joint_limits="ignore", actuation="thrusters")
    u = np.zeros(sim.n_controls)
    u[2] = 1.5  # above max_thrust_cmd 1
    got = sim.step_derivatives(u)
    np.testing.assert_array_equal(got.B[:, 2], 0.0)
    assert np.abs(got.B[:, 3]).max() > 0.0


def test_thrust_slopes_are_one_sided_at_knots_and_limits():
    curve = ThrustCurve(command=(-1.0, 0.0, 1.0), thrust=(-2.0, 0.0, 3.0))
    spec = ThrusterSpec("t", "vehicle", (0, 0, 0), (1, 0, 0), -1.0, 0.5, curve)
    plain = ThrusterSpec("p", "vehicle", (0, 0, 0), (1, 0, 0), -2.0, 2.0)
    np.testing.assert_array_equal(
        thrust_slopes((spec,) * 6, np.array([-1.5, -1.0, -0.5, 0.0, 0.5, 0.7])),
        [0.0, 2.0, 2.0, 3.0, 3.0, 0.0])  # outside, at min (right), inside, knot (right),
    np.testing.assert_array_equal(thrust_slopes((plain,) * 3, np.array([-3.0, 2.0, 0.1])),
                                  [0.0, 1.0, 1.0])  # at max: from inside
    right = ThrusterSpec("r", "vehicle", (0, 0, 0), (1, 0, 0), -1.0, 0.0, curve)
    np.testing.assert_array_equal(thrust_slopes((right,), np.array([0.0])), [2.0])


def test_a_joint_stop_is_named_and_ignored():
    """A joint driven into its limit within the period: the stop acts on the nominal
    state, ``stopped`` names the joint, and A, B are those of the free steps."""
    uvms = models.uvms("arm6", hydro=HydroOptions.rigid())
    q = uvms.neutral()
    j = 0
    q[7 + j] = uvms.joint_upper_limits[j] - 1e-4
    v = np.zeros(uvms.nv)
    v[6 + j] = 1.0
    stop = Simulator(uvms, dt=0.01, q0=q, v0=v, joint_limits="stop").step_derivatives()
    free = Simulator(uvms, dt=0.01, q0=q, v0=v, joint_limits="ignore").step_derivatives()
    assert stop.stopped == (uvms.joint_names[j],)
    assert free.stopped == ()
    np.testing.assert_array_equal(stop.A, free.A)
    assert stop.q[7 + j] == uvms.joint_upper_limits[j]
    assert abs(stop.v[6 + j]) < 1e-12 < abs(free.v[6 + j])


def test_bad_arguments_name_themselves():
    uvms = models.uvms("arm6")
    q, v, tau = uvms.neutral(), np.zeros(uvms.nv), np.zeros(uvms.nv)
    with pytest.raises(StateError, match="v"):
        rkmk4_step_derivatives(uvms, q, v[:-1], tau, 0.01)
    with pytest.raises(StateError, match="tau"):
        rkmk4_step_derivatives(uvms, q, v, np.full(uvms.nv, np.nan), 0.01)
    for dt in (0.0, -1.0, float("inf"), "fast"):
        with pytest.raises(SimulationError, match="dt"):
            rkmk4_step_derivatives(uvms, q, v, tau, dt)
    with pytest.raises(SimulationError, match="n_steps"):
        control_period_derivatives(uvms, q, v, tau, 0.01, 0)
    with pytest.raises(SimulationError, match="lower: 6 joint limits"):
        control_period_derivatives(uvms, q, v, tau, 0.01, 1, lower=np.zeros(2),
                                   upper=np.ones(6))
    with pytest.raises(SimulationError, match="only lower"):
        control_period_derivatives(uvms, q, v, tau, 0.01, 1, lower=np.zeros(6))
    with pytest.raises(StateError, match="u"):
        Simulator(uvms).step_derivatives(np.zeros(3))


def test_calls_from_several_threads_give_the_serial_results():
    from concurrent.futures import ThreadPoolExecutor

    uvms = models.uvms(fluid=Fluid(current=CURRENT))
    rng = np.random.default_rng(11)
    cases = [(*random_state(uvms, rng)[:2], rng.normal(size=uvms.nv)) for _ in range(6)]
    serial = [rkmk4_step_derivatives(uvms, q, v, tau, 0.01) for q, v, tau in cases]
    with ThreadPoolExecutor(3) as pool:
        threaded = list(pool.map(lambda c: rkmk4_step_derivatives(uvms, *c, 0.01), cases))
    for one, other in zip(serial, threaded):
        np.testing.assert_array_equal(one.A, other.A)
        np.testing.assert_array_equal(one.B, other.B)


@pytest.mark.parametrize("name", [None, *sorted(TEST_URDFS)], ids=lambda n: n or "bundled")
def test_the_compiled_step_derivatives_equal_their_specification(name):
    # every test model with every term and a current, fast states, small and large steps:
    # the compiled chain rule (step_derivatives.hpp) is the Python one's arithmetic
    uvms = models.uvms(name, fluid=Fluid(current=CURRENT))
    rng = np.random.default_rng(21)
    for dt in (0.001, 0.02):
        for _ in range(2):
            q, v, _ = random_state(uvms, rng, speed=2.0)
            tau = 20.0 * rng.normal(size=uvms.nv)
            got = rkmk4_step_derivatives(uvms, q, v, tau, dt)
            ref = rkmk4_step_derivatives_reference(uvms, q, v, tau, dt)
            for field in ("A", "B", "q", "v"):
                a, b = getattr(got, field), getattr(ref, field)
                np.testing.assert_allclose(a, b, rtol=0, atol=1e-11 * (1.0 + np.abs(b).max()),
                                           err_msg=f"{name} {field} dt={dt}")


def test_the_compiled_step_refuses_a_stage_turning_too_far_with_the_angle():
    uvms = models.uvms("arm6")
    q, tau = uvms.neutral(), np.zeros(uvms.nv)
    v = np.zeros(uvms.nv)
    v[5] = 150.0  # [rad/s]: at dt = 0.02 the stages turn the vehicle by more than 2 rad
    with pytest.raises(SimulationError, match=r"a stage turns the vehicle by [0-9.]+ rad"):
        rkmk4_step_derivatives(uvms, q, v, tau, 0.02)
    assert rkmk4_step_derivatives(uvms, q, v, tau, 0.001).A.shape == (2 * uvms.nv,) * 2
