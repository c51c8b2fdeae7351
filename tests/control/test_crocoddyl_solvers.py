"""Crocoddyl's solvers on the compiled UVMS model, and its one-line argument errors.

FDDP reaches a tip target, Box-FDDP keeps the thrusters within their force limits where
FDDP does not, mim-solvers' CSQP solves the same problem; bad arguments are named.
"""

from __future__ import annotations

import crocoddyl
import numpy as np
import pinocchio as pin
import pytest

from hydrodynamics import Fluid
from uvms_pin.control.crocoddyl import (
    DifferentialActionModelUVMS,
    OptimalControlError,
    UVMSActuation,
    multibody_state,
)

import models

TIP = {"tip": ("alpha_wrist_link", (0.0, 0.0, -0.19))}


@pytest.fixture(scope="module")
def rov():
    return models.uvms("bluerov2_heavy_alpha5", fluid=Fluid(rho=997.0, current=(0.3, 0.0, 0.0)))


def reach(rov, knots: int = 20, dt: float = 0.05, offset=(0.05, 0.0, -0.05), effort=1e-2):
    state = multibody_state(rov, TIP)
    tip = state.pinocchio.getFrameId("tip")
    actuation = UVMSActuation(rov, "thrusters")
    q0 = rov.neutral()
    q0[7:] = (0.0, 2.5, 1.2, 0.0)
    x0 = np.concatenate([q0, np.zeros(rov.nv)])
    data = state.pinocchio.createData()
    pin.framesForwardKinematics(state.pinocchio, data, q0)
    target = data.oMf[tip].translation + np.array(offset)
    pose = np.r_[np.ones(6), np.zeros(2 * rov.nv - 6)]

    def costs(terminal: bool):
        c = crocoddyl.CostModelSum(state, actuation.nu)
        c.addCost("station", crocoddyl.CostModelResidual(
            state, crocoddyl.ActivationModelWeightedQuad(pose),
            crocoddyl.ResidualModelState(state, x0, actuation.nu)), 1e4)
        c.addCost("velocity", crocoddyl.CostModelResidual(
            state, crocoddyl.ActivationModelWeightedQuad(1.0 - pose),
            crocoddyl.ResidualModelState(state, x0, actuation.nu)), 1e3 if terminal else 1e-1)
        if terminal:
            c.addCost("tip", crocoddyl.CostModelResidual(
                state, crocoddyl.ResidualModelFrameTranslation(state, tip, target,
                                                               actuation.nu)), 1e6)
        else:
            c.addCost("effort", crocoddyl.CostModelResidual(
                state, crocoddyl.ResidualModelControl(state, actuation.nu)), effort)
        return c

    run = crocoddyl.IntegratedActionModelRK(
        DifferentialActionModelUVMS(rov, costs(False), actuation), crocoddyl.RKType.four, dt)
    end = crocoddyl.IntegratedActionModelRK(
        DifferentialActionModelUVMS(rov, costs(True), actuation), crocoddyl.RKType.four, 0.0)
    problem = crocoddyl.ShootingProblem(x0, [run] * knots, end)
    return problem, state, tip, target, actuation


def _tip_error(state, tip, target, xs) -> float:
    """The tip's distance from the target at the last of xs (the solver's list, kept
    alive here: the arrays Crocoddyl returns view memory that goes with the list)."""
    x = np.array(xs[-1])
    data = state.pinocchio.createData()
    pin.framesForwardKinematics(state.pinocchio, data, x[:state.pinocchio.nq])
    return float(np.linalg.norm(data.oMf[tip].translation - target))


def test_fddp_solves_a_small_reach(rov):
    problem, state, tip, target, _ = reach(rov)
    solver = crocoddyl.SolverFDDP(problem)
    xs = [problem.x0] * (problem.T + 1)
    assert solver.solve(xs, problem.quasiStatic(xs[:-1]), 50)
    assert _tip_error(state, tip, target, solver.xs) < 2e-3


def test_box_fddp_keeps_the_thrusters_within_their_limits(rov):
    # a fast, far reach with cheap effort: FDDP asks more thrust than the thrusters have
    problem, state, tip, target, actuation = reach(rov, knots=10, dt=0.05,
                                                   offset=(0.3, 0.2, -0.2), effort=1e-6)
    n = len(rov.thrusters)
    xs = [problem.x0] * (problem.T + 1)
    us = problem.quasiStatic(xs[:-1])
    free = crocoddyl.SolverFDDP(problem)
    free.solve(xs, us, 100)
    free_us = free.us
    beyond = max(float(np.max(np.abs(u[:n]) - actuation.u_ub[:n])) for u in free_us)
    assert beyond > 1.0
    boxed = crocoddyl.SolverBoxFDDP(problem)
    boxed.solve(xs, us, 100)
    boxed_us = boxed.us
    for u in boxed_us:
        assert np.all(u[:n] <= actuation.u_ub[:n] + 1e-9)
        assert np.all(u[:n] >= actuation.u_lb[:n] - 1e-9)


def test_mim_solvers_csqp_solves_the_reach(rov):
    mim_solvers = pytest.importorskip("mim_solvers")
    problem, state, tip, target, _ = reach(rov)
    solver = mim_solvers.SolverCSQP(problem)
    xs = [problem.x0] * (problem.T + 1)
    solver.solve(xs, problem.quasiStatic(xs[:-1]), 100)
    assert _tip_error(state, tip, target, solver.xs) < 2e-3


def test_bad_arguments_are_one_line_errors(rov):
    paper = models.uvms()
    state = multibody_state(rov, TIP)
    costs = crocoddyl.CostModelSum(state, 12)
    with pytest.raises(OptimalControlError, match="actuation must be one of"):
        UVMSActuation(rov, "jets")
    with pytest.raises(OptimalControlError, match="has no thrusters"):
        UVMSActuation(paper, "thrusters")
    with pytest.raises(OptimalControlError, match="uvms must be a uvms_pin.UVMS"):
        UVMSActuation(object(), "generalized")
    with pytest.raises(OptimalControlError, match="costs: built with nu = 12, the actuation "
                                                  "has nu = 10"):
        DifferentialActionModelUVMS(rov, costs, "generalized")
    with pytest.raises(OptimalControlError, match="costs must be a crocoddyl.CostModelSum"):
        DifferentialActionModelUVMS(rov, object(), "thrusters")
    with pytest.raises(OptimalControlError, match="costs must be built on a "
                                                  "crocoddyl.StateMultibody"):
        DifferentialActionModelUVMS(rov, crocoddyl.CostModelSum(crocoddyl.StateVector(3), 3))
    with pytest.raises(OptimalControlError, match="is not the model of"):
        DifferentialActionModelUVMS(paper, crocoddyl.CostModelSum(state, 10), "generalized")
    with pytest.raises(OptimalControlError, match="actuation was built for another UVMS"):
        DifferentialActionModelUVMS(rov, costs, UVMSActuation(paper, "generalized"))
    with pytest.raises(OptimalControlError, match="actuation must be 'generalized'"):
        DifferentialActionModelUVMS(rov, costs, 3)
    with pytest.raises(OptimalControlError, match="link 'fin' is not in the model"):
        multibody_state(rov, {"p": ("fin", (0, 0, 0))})
    with pytest.raises(OptimalControlError, match="xyz must be 3 finite numbers"):
        multibody_state(rov, {"p": ("vehicle", (0, 0))})
    with pytest.raises(OptimalControlError, match="frame 'vehicle' is already in the model"):
        multibody_state(rov, {"vehicle": ("vehicle", (0, 0, 0))})
    with pytest.raises(OptimalControlError, match=r"u must be a finite \(12,\) vector"):
        UVMSActuation(rov, "thrusters").tau(np.zeros(3))
    dam = DifferentialActionModelUVMS(rov, costs, "thrusters")
    for value in (np.zeros(3), [np.nan] * rov.nv, "x"):
        with pytest.raises(OptimalControlError, match="disturbance must be 10 finite numbers"):
            dam.disturbance = value


def test_the_python_copies_of_crocoddyls_state_and_residuals_are_gone():
    import uvms_pin.control as control
    import uvms_pin.control.crocoddyl as module

    for name in ("StateUVMS", "ResidualState", "ResidualFrameTranslation",
                 "ResidualFramePlacement", "DifferentialActionDataUVMS"):
        assert not hasattr(module, name), name
        with pytest.raises(AttributeError):
            getattr(control, name)
    assert control.DifferentialActionModelUVMS is DifferentialActionModelUVMS
    assert issubclass(DifferentialActionModelUVMS, crocoddyl.DifferentialActionModelAbstract)
