"""The closed-loop action model against Crocoddyl's numerical differences and the dynamics.

``DifferentialActionModelGrasp`` (the BlueROV2 Heavy with its Alpha 5 in a 0.3 m/s current,
the wrist grasping a valve coaxial with it): ``Fx``, ``Fu``, ``Lx``, ``Lu`` equal
``crocoddyl.DifferentialActionModelNumDiff``'s (forward differences of step ~2e-8: to
1e-5 of each matrix's largest entry), turning and near rest where the smoothed friction's
derivative is large; ``xout`` equals ``environment_forward_dynamics`` (frictionless: the
same numbers; with friction, turning at ``|theta_dot| >= 19 friction_speed``: to
round-off); and the grasp-and-turn plan (slow).
"""

from __future__ import annotations

from dataclasses import replace

import crocoddyl
import numpy as np
import pinocchio as pin
import pytest

from hydrodynamics import Fluid
from uvms_pin.contact import (
    ContactSettings,
    Grasp,
    PlaneContact,
    Valve,
    environment_forward_dynamics,
)
from uvms_pin.control import DifferentialActionModelGrasp, loop_state
from uvms_pin.control.crocoddyl import OptimalControlError

import models

CURRENT = Fluid(current=(0.3, 0.0, 0.0))
FRICTION_SPEED = 0.03
ARM = [0.0, 0.5, 0.8, 0.0]  # bent: the grasp's rows independent of the valve's joint
GRASP = Grasp("alpha_wrist_link", "valve", pin.SE3.Identity())  # the wrist on the handle


def _setup(actuation="generalized", friction=1.0):
    uvms = models.uvms("bluerov2_heavy_alpha5", fluid=CURRENT)
    q0 = uvms.neutral()
    q0[7:] = ARM
    data = uvms.model.createData()
    pin.framesForwardKinematics(uvms.model, data, q0)
    wrist = data.oMf[uvms.model.getFrameId("alpha_wrist_link")]
    valve = Valve("valve", wrist, inertia=0.05, friction=friction, breakaway=friction)
    state = loop_state(uvms, [valve])
    x0 = np.concatenate([q0, [0.0], np.zeros(uvms.nv + 1)])
    target = x0.copy()
    target[uvms.nq] = np.pi / 2
    nu = uvms.nv if actuation == "generalized" else len(uvms.thrusters) + 4
    costs = crocoddyl.CostModelSum(state, nu)
    weights = np.concatenate([np.full(6, 100.0), np.ones(4), [10.0], np.ones(uvms.nv + 1)])
    costs.addCost("state", crocoddyl.CostModelResidual(
        state, crocoddyl.ActivationModelWeightedQuad(weights),
        crocoddyl.ResidualModelState(state, target, nu)), 1.0)
    costs.addCost("u", crocoddyl.CostModelResidual(state, crocoddyl.ResidualModelControl(
        state, nu)), 1e-3)
    costs.addCost("wrist", crocoddyl.CostModelResidual(state, crocoddyl.ResidualModelFrameVelocity(
        state, state.pinocchio.getFrameId("alpha_wrist_link"), pin.Motion.Zero(), pin.LOCAL,
        nu)), 1e-2)
    model = DifferentialActionModelGrasp(uvms, [Grasp("alpha_wrist_link", "valve")], [valve],
                                         costs, x0, actuation, FRICTION_SPEED)
    return uvms, valve, state, x0, model


def _state(uvms, state, x0, rng, theta_dot):
    dx = rng.normal(scale=0.05, size=state.ndx)
    dx[uvms.nv + 1:] *= 4.0
    dx[-1] = theta_dot
    return state.integrate(x0, dx)


@pytest.mark.parametrize(("actuation", "theta_dot"), [("generalized", 0.7),
                                                      ("generalized", 0.02),
                                                      ("thrusters", 0.5)])
def test_derivatives_equal_crocoddyls_numdiff(actuation, theta_dot, rng):
    uvms, _, state, x0, model = _setup(actuation)
    x = _state(uvms, state, x0, rng, theta_dot)
    u = rng.normal(scale=2.0, size=model.nu)
    numdiff = crocoddyl.DifferentialActionModelNumDiff(model, False)
    mine, theirs = model.createData(), numdiff.createData()
    for m, d in ((model, mine), (numdiff, theirs)):
        m.calc(d, x, u)
        m.calcDiff(d, x, u)
    np.testing.assert_array_equal(mine.xout, theirs.xout)
    for name in ("Fx", "Fu", "Lx", "Lu"):
        D, N = getattr(mine, name), getattr(theirs, name)
        assert np.abs(D - N).max() <= 1e-5 * np.abs(N).max(), name
    if theta_dot == 0.02:  # the smoothed friction's derivative is there, and large
        no_friction = _setup(actuation, friction=0.0)[4]
        other = no_friction.createData()
        no_friction.calc(other, x, u)
        no_friction.calcDiff(other, x, u)
        column = uvms.nv + 1 + uvms.nv  # theta_dot's
        assert np.abs(other.Fx[:, column] - mine.Fx[:, column]).max() \
            > 1e3 * 1e-5 * np.abs(theirs.Fx).max()


def test_calcdiff_at_calcs_solution_equals_calcdiff_that_solves_it(rng):
    """calcDiff reuses calc's solution of the loop; without it (no calc on this data) it
    solves the state itself: the same Fx, Fu to the bit."""
    uvms, _, state, x0, model = _setup()
    x = _state(uvms, state, x0, rng, 0.7)
    u = rng.normal(scale=2.0, size=model.nu)
    after_calc, fresh = model.createData(), model.createData()
    model.calc(after_calc, x, u)
    model.calcDiff(after_calc, x, u)
    assert after_calc.solution is not None and fresh.solution is None
    fresh.xout = after_calc.xout  # the acceleration the costs' derivatives are taken at
    model.calcDiff(fresh, x, u)
    np.testing.assert_array_equal(fresh.Fx, after_calc.Fx)
    np.testing.assert_array_equal(fresh.Fu, after_calc.Fu)


def test_terminal_calc_and_calcdiff_cost_the_state(rng):
    uvms, _, state, x0, model = _setup()
    x = _state(uvms, state, x0, rng, 0.3)
    numdiff = crocoddyl.DifferentialActionModelNumDiff(model, False)
    mine, theirs = model.createData(), numdiff.createData()
    for m, d in ((model, mine), (numdiff, theirs)):
        m.calc(d, x)
        m.calcDiff(d, x)
    assert mine.cost == theirs.cost > 0
    np.testing.assert_allclose(mine.Lx, theirs.Lx, atol=1e-5 * np.abs(theirs.Lx).max())


@pytest.mark.parametrize("friction", [0.0, 1.0])
def test_xout_is_environment_forward_dynamics(friction, rng):
    uvms, valve, state, x0, model = _setup(friction=friction)
    x = _state(uvms, state, x0, rng, 19.5 * FRICTION_SPEED)  # tanh = sign to 1e-16
    u = rng.normal(scale=2.0, size=model.nu)
    data = model.createData()
    model.calc(data, x, u)
    nq, nv = uvms.nq, uvms.nv  # the grasp as the model bound it at x0
    a, theta_ddot, _ = environment_forward_dynamics(
        uvms, x[:nq], x[nq + 1:nq + 1 + nv], u, model.constraints, [valve], (x[nq], x[-1]))
    expected = np.concatenate([a, theta_ddot])
    np.testing.assert_allclose(data.xout, expected, rtol=0, atol=1e-11 * np.abs(expected).max())


def test_a_state_the_loop_cannot_hold_costs_infinity():
    """A diverging line-search trial (the vehicle 1e12 m away: the grasp's rows numerically
    rank deficient) is rejected by an infinite cost, not raised inside the solver."""
    uvms, _, _, x0, model = _setup()
    x = x0.copy()
    x[:3] = 1e12
    data = model.createData()
    model.calc(data, x, np.zeros(model.nu))
    assert data.cost == np.inf and not np.any(data.xout)
    assert data.error.startswith("redundant constraints on frames 'alpha_wrist_link'")


def test_bad_input_is_a_one_line_error():
    uvms, valve, state, x0, model = _setup()
    costs = model.costs
    grasp = Grasp("alpha_wrist_link", "valve")
    contact = PlaneContact("vehicle", [(0.2, 0.0, -0.15)], offset=-0.15)
    cases = [
        (lambda: DifferentialActionModelGrasp(uvms, [contact, grasp], [valve], costs, x0),
         "PlaneContact on frame 'vehicle' is unilateral"),
        (lambda: DifferentialActionModelGrasp(uvms, [grasp], [valve], costs, x0[:-1]),
         "x0 must be 23 finite numbers"),
        (lambda: DifferentialActionModelGrasp(uvms, [grasp], [valve], costs, x0,
                                              friction_speed=0.0), "friction_speed"),
        (lambda: DifferentialActionModelGrasp(uvms, [grasp], [valve], costs, x0, "thrusters"),
         "costs: built with nu = 10, the actuation has nu = 12"),
        (lambda: DifferentialActionModelGrasp(
            uvms, [grasp], [valve], crocoddyl.CostModelSum(crocoddyl.StateMultibody(
                uvms.model), 10), x0), "costs must be a crocoddyl.CostModelSum on loop_state"),
        (lambda: DifferentialActionModelGrasp(uvms, [Grasp("alpha_wrist_link", "other")],
                                              [valve], costs, x0), "unknown valve 'other'"),
        (lambda: model.calc(model.createData(), x0, np.zeros(3)), "u must be 10 finite"),
        (lambda: model.calcDiff(model.createData(), x0[:5]), "x must be 23 finite"),
    ]
    for call, words in cases:
        with pytest.raises(OptimalControlError) as caught:
            call()
        message = str(caught.value)
        assert "\n" not in message and words in message, message


def _plan(valve_model, guess, x0, uvms, state, knots, dt):
    u_hold = uvms.nonlinear_effects(x0[:uvms.nq], np.zeros(uvms.nv))
    target = x0.copy()
    target[uvms.nq] = np.pi / 2
    station = [1e4] * 6 + [1.0] * 4
    models_ = []
    for weights, control in (([*station, 0.0, *[10.0] * 6, *[0.1] * 5], True),
                             ([*station, 1e3, *[10.0] * 6, *[1.0] * 4, 100.0], False)):
        costs = crocoddyl.CostModelSum(state, uvms.nv)
        costs.addCost("state", crocoddyl.CostModelResidual(
            state, crocoddyl.ActivationModelWeightedQuad(np.array(weights)),
            crocoddyl.ResidualModelState(state, target, uvms.nv)), 1.0)
        if control:
            costs.addCost("u", crocoddyl.CostModelResidual(
                state, crocoddyl.ResidualModelControl(state, u_hold)), 1e-3)
        models_.append(DifferentialActionModelGrasp(uvms, [GRASP],
                                                    [valve_model], costs, x0,
                                                    friction_speed=FRICTION_SPEED))
    problem = crocoddyl.ShootingProblem(
        x0, [crocoddyl.IntegratedActionModelEuler(models_[0], dt)] * knots,
        crocoddyl.IntegratedActionModelEuler(models_[1], 0.0))
    solver = crocoddyl.SolverFDDP(problem)
    xs, us = guess if guess else ([x0] * (knots + 1), [u_hold] * knots)
    return solver, solver.solve(xs, us, 100)


def _rollout(uvms, state, valve, solver, dt, feedback):
    """The plan's u (with its Riccati gains or not) through environment_forward_dynamics
    and Crocoddyl's Euler step (v += dt a, q = q (+) dt v)."""
    nq, nv = uvms.nq, uvms.nv
    x, settings = np.array(solver.xs[0]), ContactSettings(tolerance=1e-8, max_iterations=20000)
    for k, u in enumerate(solver.us):
        if feedback:
            u = u - solver.K[k] @ state.diff(solver.xs[k], x)
        q, theta, v, theta_dot = x[:nq], x[nq], x[nq + 1:nq + 1 + nv], x[-1]
        a, theta_ddot, _ = environment_forward_dynamics(
            uvms, q, v, u, [GRASP], [valve], (theta, theta_dot),
            settings)
        v, theta_dot = v + dt * a, theta_dot + dt * theta_ddot[0]
        x = np.concatenate([uvms.integrate(q, dt * v), [theta + dt * theta_dot], v, [theta_dot]])
    return x


@pytest.mark.slow
def test_a_quarter_turn_is_planned_and_its_rollout_reaches_it():
    uvms = models.uvms("bluerov2_heavy_alpha5", fluid=CURRENT)
    q0 = uvms.neutral()
    data = uvms.model.createData()
    pin.framesForwardKinematics(uvms.model, data, q0)
    wrist = data.oMf[uvms.model.getFrameId("alpha_wrist_link")]
    valve = Valve("valve", wrist, inertia=0.05, friction=1.0, breakaway=1.0)
    frictionless = replace(valve, friction=0.0, breakaway=0.0)
    state = loop_state(uvms, [valve])
    x0 = np.concatenate([q0, [0.0], np.zeros(uvms.nv + 1)])
    knots, dt, nq = 40, 0.05, uvms.nq
    first, converged = _plan(frictionless, None, x0, uvms, state, knots, dt)
    assert converged
    # frictionless: the rollout of the open-loop plan is the plan (the same dynamics, the
    # same step)
    end = _rollout(uvms, state, frictionless, first, dt, feedback=False)
    np.testing.assert_allclose(state.diff(first.xs[-1], end), 0.0, atol=1e-8)
    solver, converged = _plan(valve, (first.xs, first.us), x0, uvms, state, knots, dt)
    assert converged
    xs = np.array(solver.xs)
    assert abs(xs[-1, nq] - np.pi / 2) < 5e-3
    assert np.abs(xs[:, :3] - q0[:3]).max() < 5e-3  # the vehicle holds station
    end = _rollout(uvms, state, valve, solver, dt, feedback=True)
    assert abs(end[nq] - np.pi / 2) < 5e-3 and abs(end[nq] - xs[-1, nq]) < 1e-3
    assert np.linalg.norm(end[:3] - q0[:3]) < 5e-3
