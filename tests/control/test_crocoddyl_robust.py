"""The compiled Crocoddyl model under bad input and inside Crocoddyl's own loops.

Crocoddyl runs the models inside OpenMP loops, which an exception cannot leave: a state
the core refuses must give an infinite cost there, not abort the process (run in a
subprocess, so that an abort fails the test instead of the test runner). Wrong states,
actuations, data and thruster arguments are one-line errors; the centre-of-mass residual
gets its centre of mass; several threads give the serial results.
"""

from __future__ import annotations

import subprocess
import sys

import crocoddyl
import numpy as np
import pytest

from hydrodynamics import Fluid
from uvms_pin.control.crocoddyl import (
    DifferentialActionModelUVMS,
    OptimalControlError,
    UVMSActuation,
    _crocoddyl,  # the compiled module it loaded
    multibody_state,
)

import models


@pytest.fixture(scope="module")
def rov():
    return models.uvms("bluerov2_heavy_alpha5", fluid=Fluid(rho=997.0, current=(0.3, 0.0, 0.1)))


def _dam(uvms, kind="thrusters", extra=None):
    state = multibody_state(uvms)
    actuation = UVMSActuation(uvms, kind)
    costs = crocoddyl.CostModelSum(state, actuation.nu)
    costs.addCost("state", crocoddyl.CostModelResidual(
        state, crocoddyl.ResidualModelState(state, state.zero(), actuation.nu)), 1.0)
    for name, residual in (extra or {}).items():
        costs.addCost(name, crocoddyl.CostModelResidual(state, residual(state, actuation.nu)),
                      1.0)
    return DifferentialActionModelUVMS(uvms, costs, actuation), state


SOLVE_OFF_UNIT = """
import numpy as np, crocoddyl
from uvms_pin import UVMS
from uvms_pin.control.crocoddyl import DifferentialActionModelUVMS, UVMSActuation, multibody_state
uvms = UVMS.from_urdf("bluerov2_heavy_alpha5")
state = multibody_state(uvms)
act = UVMSActuation(uvms, "thrusters")
costs = crocoddyl.CostModelSum(state, act.nu)
costs.addCost("x", crocoddyl.CostModelResidual(state, crocoddyl.ResidualModelState(
    state, state.zero(), act.nu)), 1.0)
iam = crocoddyl.IntegratedActionModelRK(DifferentialActionModelUVMS(uvms, costs, act),
                                        crocoddyl.RKType.four, 0.05)
x0 = state.zero()
x0[6] = 1.0 + {off}
problem = crocoddyl.ShootingProblem(x0, [iam] * 5, iam)
xs = [x0] * 6
us = problem.quasiStatic(xs[:-1])
cost = problem.calc(xs, us)
problem.calcDiff(xs, us)
solver = crocoddyl.SolverFDDP(problem)
solver.solve(xs, us, 3)
print("cost", cost, "solver", solver.cost)
"""


@pytest.mark.slow  # a subprocess each: about 3 s
@pytest.mark.parametrize(("off", "finite"), [(5e-11, True), (5e-8, True), (0.1, False)])
def test_an_off_unit_quaternion_inside_crocoddyl_does_not_abort(off, finite):
    """Unit to 1e-6: normalized, solved; 0.1 off: the core refuses, an infinite cost."""
    result = subprocess.run([sys.executable, "-c", SOLVE_OFF_UNIT.format(off=off)],
                            capture_output=True, text=True)
    assert result.returncode == 0, result.stderr[-2000:]
    words = result.stdout.split()
    cost = float(words[words.index("cost") + 1])
    assert np.isfinite(cost) == finite


def test_a_refused_state_is_an_error_in_python_and_an_infinite_cost_in_crocoddyl(rov):
    dam, state = _dam(rov)
    data = dam.createData()
    x = state.zero()
    x[6] = 1.1
    u = np.zeros(dam.nu)
    for call in (dam.calc, dam.calcDiff):
        with pytest.raises(OptimalControlError, match="BAD_STATE.*quaternion not unit"):
            call(data, x, u)
    with pytest.raises(OptimalControlError, match="quasiStatic: .*BAD_STATE"):
        dam.quasiStatic(data, x)
    iam = crocoddyl.IntegratedActionModelEuler(dam, 0.1)
    idata = iam.createData()
    iam.calc(idata, x, u)  # Crocoddyl's own entry: no exception, the step is rejected
    assert idata.cost == np.inf and idata.differential.status == 1  # BAD_STATE


def test_several_threads_in_crocoddyls_problem_give_the_serial_results(rov):
    dam, state = _dam(rov, extra={"tip": lambda s, nu: crocoddyl.ResidualModelFrameTranslation(
        s, s.pinocchio.nframes - 1, np.ones(3), nu)})
    iam = crocoddyl.IntegratedActionModelRK(dam, crocoddyl.RKType.four, 0.05)
    rng = np.random.default_rng(2)
    x0 = state.zero()
    xs = [state.integrate(x0, 0.1 * rng.normal(size=state.ndx)) for _ in range(21)]
    us = [rng.normal(size=dam.nu) for _ in range(20)]
    results = []
    for threads in (1, 2):
        problem = crocoddyl.ShootingProblem(x0, [iam] * 20, iam)
        problem.nthreads = threads
        for _ in range(5):
            cost = problem.calc(xs, us)
            problem.calcDiff(xs, us)
        datas = problem.runningDatas
        results.append((cost, np.array([d.Fx for d in datas]), np.array([d.Lx for d in datas])))
    assert results[0][0] == results[1][0]
    np.testing.assert_array_equal(results[0][1], results[1][1])
    np.testing.assert_array_equal(results[0][2], results[1][2])


def test_the_centre_of_mass_residual_reads_the_centre_of_mass(rov):
    reference = np.array([1.0, 2.0, 3.0])
    dam, state = _dam(rov, "generalized", extra={
        "com": lambda s, nu: crocoddyl.ResidualModelCoMPosition(s, reference, nu)})
    assert dam.center_of_mass
    rng = np.random.default_rng(6)
    x = state.integrate(state.zero(), 0.3 * rng.normal(size=state.ndx))
    u = rng.normal(size=dam.nu)
    data = dam.createData()
    dam.calc(data, x, u)
    dam.calcDiff(data, x, u)
    import pinocchio as pin

    com = pin.centerOfMass(rov.model, rov.model.createData(), x[:rov.nq])
    np.testing.assert_allclose(data.costs.costs["com"].residual.r, com - reference, atol=1e-14)
    numdiff = crocoddyl.DifferentialActionModelNumDiff(dam, False)
    nd = numdiff.createData()
    numdiff.calc(nd, x, u)
    numdiff.calcDiff(nd, x, u)
    assert np.abs(data.Lx - nd.Lx).max() < 1e-5 * max(1.0, np.abs(data.Lx).max())


def test_states_actuations_data_and_residuals_that_do_not_fit_are_refused(rov):
    paper = models.uvms()
    state = multibody_state(rov)
    costs = crocoddyl.CostModelSum(state, rov.nv)
    with pytest.raises(OptimalControlError, match="actuation: its state must be a "
                                                  "crocoddyl.StateMultibody"):
        DifferentialActionModelUVMS(rov, costs, crocoddyl.ActuationModelFull(
            crocoddyl.StateVector(2 * rov.nv + 1)))
    other = crocoddyl.StateMultibody(paper.model)
    with pytest.raises(OptimalControlError, match="actuation: its state must be"):
        DifferentialActionModelUVMS(rov, costs, crocoddyl.ActuationModelFull(other))
    grav = crocoddyl.CostModelSum(state, rov.nv)
    grav.addCost("g", crocoddyl.CostModelResidual(
        state, crocoddyl.ResidualModelControlGrav(state, rov.nv)), 1.0)
    with pytest.raises(OptimalControlError, match=r"costs\['g'\]: ResidualModelControlGrav "
                                                  "is refused: .*buoyancy"):
        DifferentialActionModelUVMS(rov, grav, "generalized")
    # another model's data, through Crocoddyl's own integrated model: an error, no crash
    dam, _ = _dam(rov)
    rigid = crocoddyl.DifferentialActionModelFreeFwdDynamics(
        dam.state, dam.actuation, dam.costs)
    ours, theirs = (crocoddyl.IntegratedActionModelRK(m, crocoddyl.RKType.four, 0.05)
                    for m in (dam, rigid))
    with pytest.raises(ValueError, match="data was not made by this model"):
        ours.calc(theirs.createData(), dam.state.zero(), np.zeros(dam.nu))


def test_the_thruster_actuations_arguments_are_checked(rov):
    state = multibody_state(rov)
    n = len(rov.thrusters)
    nu = n + rov.nv - 6
    good = ([1] * n, np.zeros((6, n)), -np.ones(nu), np.ones(nu))
    make = _crocoddyl.ActuationModelThrustersUVMS
    with pytest.raises(ValueError, match="state must be a StateMultibody"):
        make(None, *good)
    with pytest.raises(ValueError, match=r"wrenches must be \(6, 8\)"):
        make(state, good[0], np.zeros((6, 3)), good[2], good[3])
    with pytest.raises(ValueError, match="wrenches must be finite"):
        make(state, good[0], np.full((6, n), np.nan), good[2], good[3])
    with pytest.raises(ValueError, match=r"bounds of u\[0\] are not an interval"):
        make(state, good[0], good[1], good[3], good[2])
    with pytest.raises(ValueError, match="joint 9 is not a joint"):
        make(state, [9] * n, good[1], good[2], good[3])
    with pytest.raises(ValueError, match="root is not a free flyer"):
        make(crocoddyl.StateMultibody(models.uvms().model.__class__()), [], np.zeros((6, 0)),
             np.zeros(0), np.zeros(0))
    model = UVMSActuation(rov, "thrusters").model(state)
    data = model.createData()
    with pytest.raises(ValueError, match="x has size 3"):
        model.calc(data, np.zeros(3), np.zeros(nu))
    with pytest.raises(ValueError, match="x and u must be finite"):
        model.calc(data, state.zero(), np.full(nu, np.nan))
    with pytest.raises(ValueError, match="tau has size 2"):
        model.commands(data, state.zero(), np.zeros(2))


def test_dependency_error_is_importable_from_the_control_package():
    from uvms_pin.control import DependencyError
    from uvms_pin.control.versions import DependencyError as direct

    assert DependencyError is direct
