"""``uvms_pin.control.MPC``, the action model's ``disturbance`` and the disturbance observer.

A small problem on the paper's model (generalized actuation, 0.3 m/s current in the model
where it matters, 6 RK4 knots of 20 ms): the MPC's argument errors, its warm start by
shifting, its iteration budget and solve times; the disturbance d adds exactly M^-1 d to
the acceleration and nothing to Fu, and Fx is the exact derivative at S u + d
(Crocoddyl's finite differences); the observer's estimate of a constant d contracts by
1 - alpha per period (alpha = h / (T + h)) and converges to d.
"""

from __future__ import annotations

import numpy as np
import pytest

from hydrodynamics import Fluid

crocoddyl = pytest.importorskip("crocoddyl")

from uvms_pin.control import MPC, DisturbanceObserver, MPCStats  # noqa: E402
from uvms_pin.control.crocoddyl import (  # noqa: E402
    DifferentialActionModelUVMS,
    OptimalControlError,
    multibody_state,
)

import models  # noqa: E402

H = 0.02
KNOTS = 6


@pytest.fixture(scope="module")
def paper():
    return models.uvms(fluid=Fluid(current=(0.3, 0.0, 0.0)))


def _start(uvms) -> np.ndarray:
    q = uvms.neutral()
    q[7:] = 0.3
    return np.concatenate([q, np.zeros(uvms.nv)])


def _dam(uvms, x_ref: np.ndarray) -> DifferentialActionModelUVMS:
    state = multibody_state(uvms)
    costs = crocoddyl.CostModelSum(state, uvms.nv)
    costs.addCost("state", crocoddyl.CostModelResidual(
        state, crocoddyl.ResidualModelState(state, x_ref, uvms.nv)), 10.0)
    costs.addCost("control", crocoddyl.CostModelResidual(
        state, crocoddyl.ResidualModelControl(state, uvms.nv)), 1e-3)
    return DifferentialActionModelUVMS(uvms, costs, "generalized")


def _rk4(uvms, x_ref, dt=H):
    return crocoddyl.IntegratedActionModelRK(_dam(uvms, x_ref), crocoddyl.RKType.four, dt)


def _problem(uvms):
    x0 = _start(uvms)
    x_ref = x0.copy()
    x_ref[uvms.nq + 6:] = 0.0
    x_ref[7:uvms.nq] += 0.2
    running = [_rk4(uvms, x_ref) for _ in range(KNOTS)]
    return crocoddyl.ShootingProblem(x0, running, _rk4(uvms, x_ref, 0.0))


def test_bad_arguments_are_one_line_errors_naming_them(paper):
    problem = _problem(paper)
    bad = [({"problem": "p"}, "problem must be a crocoddyl.ShootingProblem, got str"),
           ({"control_period": 0.0}, "control_period must be a positive finite number, got 0.0"),
           ({"control_period": np.nan}, "control_period must be .* got nan"),
           ({"iterations": 0}, "iterations must be a positive integer, got 0"),
           ({"iterations": True}, "iterations must be a positive integer, got True"),
           ({"iterations": 1.5}, "iterations must be a positive integer, got 1.5"),
           ({"shift": KNOTS}, f"shift must be below the problem's {KNOTS} knots, got {KNOTS}"),
           ({"bounds": "yes"}, "bounds must be True or False, got 'yes'"),
           ({"stop_threshold": 0.0}, "stop_threshold must be a positive finite number, got 0.0"),
           ({"before_solve": 3}, "before_solve must be callable, got 3"),
           ({"observer": object()}, "observer must be a DisturbanceObserver, got object")]
    for change, message in bad:
        kwargs = {"problem": problem, "control_period": H, **change}
        with pytest.raises(OptimalControlError, match=message) as info:
            MPC(kwargs.pop("problem"), kwargs.pop("control_period"), **kwargs)
        assert "\n" not in str(info.value)
    slow = DisturbanceObserver(paper, _rk4(paper, _start(paper), 0.05))
    with pytest.raises(OptimalControlError, match="observer: its model's step 0.05 s is not "
                       "the control period 0.02 s"):
        MPC(problem, H, observer=slow)
    mpc = MPC(problem, H)
    with pytest.raises(OptimalControlError, match="stats: no solve yet"):
        mpc.stats()
    with pytest.raises(OptimalControlError, match=f"x must be {problem.nx} finite numbers"):
        mpc.solve(np.zeros(3))
    with pytest.raises(OptimalControlError, match="t must be a finite number"):
        mpc.solve(_start(paper), np.inf)
    with pytest.raises(OptimalControlError, match=f"warm_start: {KNOTS + 1} states and "
                       f"{KNOTS} controls expected, got 2 and {KNOTS}"):
        mpc.warm_start([_start(paper)] * 2, [np.zeros(paper.nv)] * KNOTS)


def test_the_second_guess_is_the_first_solution_shifted(paper):
    mpc = MPC(_problem(paper), H, iterations=2)
    x = _start(paper)
    mpc.solve(x)
    xs1, us1 = [np.array(a) for a in mpc.solver.xs], [np.array(a) for a in mpc.solver.us]
    assert isinstance(mpc.solver, crocoddyl.SolverFDDP)
    x2 = xs1[1].copy()
    x2[paper.nq:] += 1e-3  # a measured state off the prediction
    mpc.solve(x2)
    xs, us = mpc.guess
    np.testing.assert_array_equal(xs[0], x2)
    for k in range(1, KNOTS):
        np.testing.assert_array_equal(xs[k], xs1[k + 1])
    np.testing.assert_array_equal(xs[KNOTS], xs1[KNOTS])  # the last knot repeated
    for k in range(KNOTS - 1):
        np.testing.assert_array_equal(us[k], us1[k + 1])
    np.testing.assert_array_equal(us[KNOTS - 1], us1[KNOTS - 1])
    np.testing.assert_array_equal(mpc.problem.x0, x2)


def test_the_iteration_budget_and_the_solve_times(paper):
    seen = []
    mpc = MPC(_problem(paper), H, iterations=3, stop_threshold=1e-300,
              before_solve=lambda t, x: seen.append(t))
    x = _start(paper)
    for _ in range(4):
        u = mpc.solve(x)
        x = np.array(mpc.solver.xs)[1]  # copies while the list lives
    assert u.shape == (paper.nv,)
    np.testing.assert_array_equal(mpc.solve_iterations, [3, 3, 3, 3])
    np.testing.assert_allclose(seen, H * np.arange(4), rtol=0, atol=1e-15)
    times = mpc.solve_times
    assert times.shape == (4,) and np.all(times > 0)
    stats = mpc.stats()
    assert isinstance(stats, MPCStats) and stats.solves == 4 and stats.period_s == H
    assert stats.p50_s == pytest.approx(np.median(times))
    assert stats.p95_s == pytest.approx(np.percentile(times, 95))
    assert stats.max_s == times.max() and stats.over_period == int(np.sum(times > H))
    budget = MPC(_problem(paper), H, iterations=1, bounds=True)
    budget.solve(_start(paper))
    assert isinstance(budget.solver, crocoddyl.SolverBoxFDDP)
    assert budget.solve_iterations.tolist() == [1]
    mpc.reset()
    assert mpc.solve_times.size == 0 and mpc.guess is not None


def test_the_disturbance_adds_exactly_m_inverse_d(paper):
    rng = np.random.default_rng(7)
    x = _start(paper)
    x[paper.nq:] = 0.2 * rng.normal(size=paper.nv)
    u = rng.normal(size=paper.nv)
    d = np.r_[5.0, -3.0, 2.0, 0.4, -0.2, 0.3, 0.1 * rng.normal(size=paper.nv - 6)]
    model = _dam(paper, _start(paper))
    np.testing.assert_array_equal(model.disturbance, np.zeros(paper.nv))
    data = model.createData()
    model.calc(data, x, u)
    model.calcDiff(data, x, u)
    a0, Fu0 = np.array(data.xout), np.array(data.Fu)
    model.disturbance = d
    model.calc(data, x, u)
    model.calcDiff(data, x, u)
    M = paper.mass_matrix(x[:paper.nq])
    np.testing.assert_allclose(data.xout - a0, np.linalg.solve(M, d), rtol=1e-10, atol=1e-12)
    np.testing.assert_array_equal(data.Fu, Fu0)  # constant: no term of its own
    da_dq, da_dv, _ = paper.forward_dynamics_derivatives(x[:paper.nq], x[paper.nq:], u + d)
    np.testing.assert_allclose(data.Fx, np.hstack([da_dq, da_dv]), rtol=0, atol=1e-12)
    numdiff = crocoddyl.DifferentialActionModelNumDiff(model, False)
    nd_data = numdiff.createData()
    numdiff.calc(nd_data, x, u)
    numdiff.calcDiff(nd_data, x, u)
    scale = np.abs(data.Fx).max()
    np.testing.assert_allclose(data.Fx, nd_data.Fx, rtol=0, atol=1e-5 * scale)
    # the hold against a known d: S u = h - d
    np.testing.assert_allclose(model.quasiStatic(data, np.r_[x[:paper.nq], 0 * x[paper.nq:]]),
                               paper.nonlinear_effects(x[:paper.nq], np.zeros(paper.nv)) - d,
                               rtol=1e-12, atol=1e-12)
    for value in (np.zeros(3), np.full(paper.nv, np.nan)):
        with pytest.raises(OptimalControlError, match=f"disturbance must be {paper.nv} finite"):
            model.disturbance = value


def _observe(uvms, d_true, steps, time_constant=0.1, rows=None):
    """A plant (the model with d_true) held by the quasi-static control; the estimates."""
    x_ref = _start(uvms)
    plant, model = _rk4(uvms, x_ref), _rk4(uvms, x_ref)
    plant.differential.disturbance = d_true
    observer = DisturbanceObserver(uvms, model, time_constant, rows)
    data = plant.createData()
    x, estimates = _start(uvms), []
    for _ in range(steps):
        u = np.asarray(model.differential.quasiStatic(model.differential.createData(), x))
        plant.calc(data, x, u)
        x_next = np.array(data.xnext)
        estimates.append(observer.update(x, u, x_next))
        x = x_next
    return observer, np.array(estimates)


def test_the_observer_converges_to_a_constant_disturbance(paper):
    d = np.r_[4.0, -2.0, 3.0, 0.5, -0.3, 0.2, np.linspace(0.05, 0.1, paper.nv - 6)]
    observer, estimates = _observe(paper, d, 60)
    alpha = H / (0.1 + H)
    assert observer.gain == pytest.approx(alpha) and observer.period == H
    errors = np.linalg.norm(estimates - d, axis=1)
    # the first period: d_hat_1 = alpha d to first order in h (the drag and M(q) move
    # within the 20 ms: 6 % of the largest entry here)
    np.testing.assert_allclose(estimates[0], alpha * d, rtol=0,
                               atol=0.08 * alpha * np.abs(d).max())
    # then the error contracts by about 1 - alpha per period (the plant's state moves, so
    # M(q) and the O(h^2) terms change: 20 % over 20 periods), monotonically, to d
    ratio = errors[:20] / np.linalg.norm(d) / (1 - alpha) ** np.arange(1, 21)
    assert np.all(np.abs(ratio - 1) < 0.25), ratio
    assert np.all(np.diff(errors) < 0)
    assert errors[-1] < 1e-4 * np.linalg.norm(d)
    vehicle, est = _observe(paper, d, 60, rows=range(6))
    np.testing.assert_array_equal(est[:, 6:], 0.0)
    np.testing.assert_array_equal(vehicle.rows, np.arange(6))


def test_observer_arguments_and_the_mpc_sets_its_estimate(paper):
    model = _rk4(paper, _start(paper))
    with pytest.raises(OptimalControlError, match="time_constant must be a positive finite "
                       "number"):
        DisturbanceObserver(paper, model, 0.0)
    with pytest.raises(OptimalControlError, match="rows must be distinct indices in"):
        DisturbanceObserver(paper, model, rows=[0, 0])
    with pytest.raises(OptimalControlError, match="uvms must be a uvms_pin.UVMS"):
        DisturbanceObserver("uvms", model)
    with pytest.raises(OptimalControlError, match="model must be a Crocoddyl integrated"):
        DisturbanceObserver(paper, model.differential)
    problem = _problem(paper)
    observer = DisturbanceObserver(paper, problem.runningModels[0])
    mpc = MPC(problem, H, observer=observer)
    x = _start(paper)
    mpc.solve(x)
    x = np.array(mpc.solver.xs)[1]  # copies while the list lives
    x[paper.nq:] += 1e-3  # off the prediction: an estimate
    mpc.solve(x)
    assert np.linalg.norm(observer.estimate) > 0
    for m in [*problem.runningModels, problem.terminalModel]:
        np.testing.assert_array_equal(m.differential.disturbance, observer.estimate)
