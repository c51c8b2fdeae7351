"""The compiled Crocoddyl model of the UVMS against its Python specification and NumDiff.

The bundled BlueROV2 Heavy + Alpha 5 and the paper's model, every fluid term and a
0.3 m/s current on; generalized and thruster actuation. The compiled
``DifferentialActionModelUVMS`` must give the numbers of the Python specification
(``reference_action_model.py``: the UVMS's Python API and Crocoddyl's costs) to round-off,
and its derivatives Crocoddyl's ``DifferentialActionModelNumDiff`` (forward differences of
``calc``, step sqrt(2 eps) on the manifold: ~1e-7 of the scale, tolerance 1e-5 of each
matrix's largest entry); ``ActionModelNumDiff`` checks the RK4-integrated model, and the
solvers (FDDP, Box-FDDP, mim-solvers' CSQP) run it.
"""

from __future__ import annotations

import threading

import crocoddyl
import numpy as np
import pinocchio as pin
import pytest
from reference_action_model import ReferenceActionModel

from hydrodynamics import Fluid
from uvms_pin import UVMS
from uvms_pin.control.crocoddyl import (
    DifferentialActionModelUVMS,
    OptimalControlError,
    UVMSActuation,
    multibody_state,
)

import models

CURRENT = (0.3, -0.1, 0.05)
TIP = {"tip": ("alpha_wrist_link", (0.0, 0.0, -0.19))}


@pytest.fixture(scope="module")
def rov():
    return models.uvms("bluerov2_heavy_alpha5", fluid=Fluid(rho=997.0, current=CURRENT))


@pytest.fixture(scope="module")
def paper():
    return models.uvms(fluid=Fluid(current=CURRENT))


def random_state(uvms: UVMS, rng: np.random.Generator) -> np.ndarray:
    q = uvms.neutral()
    q[:3] = rng.uniform(-1, 1, 3)
    quat = rng.normal(size=4)
    q[3:7] = quat / np.linalg.norm(quat)
    lo = np.maximum(uvms.joint_lower_limits, -1.5)
    hi = np.minimum(uvms.joint_upper_limits, 1.5)
    q[7:] = rng.uniform(lo, hi)
    return np.concatenate([q, 0.3 * rng.normal(size=uvms.nv)])


def crocoddyl_costs(state, nu: int, frame_id: int, x_ref: np.ndarray, rng) -> object:
    """Crocoddyl's own residuals: frame translation, placement, velocity, state, control.

    The frame velocity in LOCAL: in LOCAL_WORLD_ALIGNED Crocoddyl's own rigid
    FreeFwdDynamics disagrees with its NumDiff on a free-floating model too (0.13 of 0.63
    in Lx here), so that is Crocoddyl's, not this model's.
    """
    costs = crocoddyl.CostModelSum(state, nu)
    costs.addCost("translation", crocoddyl.CostModelResidual(
        state, crocoddyl.ResidualModelFrameTranslation(state, frame_id, rng.normal(size=3),
                                                       nu)), 3.0)
    target = pin.SE3(pin.exp3(rng.normal(size=3)), rng.normal(size=3))
    costs.addCost("placement", crocoddyl.CostModelResidual(
        state, crocoddyl.ResidualModelFramePlacement(state, frame_id, target, nu)), 2.0)
    costs.addCost("velocity", crocoddyl.CostModelResidual(
        state, crocoddyl.ResidualModelFrameVelocity(state, frame_id, pin.Motion.Zero(),
                                                    pin.LOCAL, nu)), 0.7)
    costs.addCost("state", crocoddyl.CostModelResidual(
        state, crocoddyl.ResidualModelState(state, x_ref, nu)), 0.5)
    costs.addCost("control", crocoddyl.CostModelResidual(
        state, crocoddyl.ResidualModelControl(state, nu)), 1e-2)
    return costs


def case(uvms: UVMS, kind: str, seed: int = 3):
    """(compiled model, its actuation, the costs, x, u) on a random state."""
    rng = np.random.default_rng(seed)
    state = multibody_state(uvms, TIP if uvms.model.existFrame("alpha_wrist_link") else None)
    frame_id = state.pinocchio.nframes - 1
    actuation = UVMSActuation(uvms, kind)
    costs = crocoddyl_costs(state, actuation.nu, frame_id, random_state(uvms, rng), rng)
    dam = DifferentialActionModelUVMS(uvms, costs, actuation)
    return dam, actuation, costs, random_state(uvms, rng), rng.normal(size=actuation.nu) * 5.0


def assert_close(ours: np.ndarray, numdiff: np.ndarray, what: str) -> None:
    scale = max(float(np.abs(ours).max()), 1.0)
    err = float(np.abs(ours - numdiff).max())
    assert err <= 1e-5 * scale, f"{what}: max |ours - NumDiff| = {err:.3g} (scale {scale:.3g})"


CASES = [("bluerov2_heavy_alpha5", "thrusters"), ("bluerov2_heavy_alpha5", "generalized"),
         ("uvms_five_function", "generalized")]


@pytest.mark.parametrize(("name", "kind"), CASES)
def test_the_compiled_model_gives_the_python_specifications_numbers(name, kind, rov, paper):
    uvms = rov if name == "bluerov2_heavy_alpha5" else paper
    dam, actuation, costs, x, u = case(uvms, kind)
    d = np.random.default_rng(5).normal(size=uvms.nv)
    dam.disturbance = d
    reference = ReferenceActionModel(uvms, costs, actuation)
    reference.disturbance = d
    ours, theirs = dam.createData(), reference.createData()
    for model, data in ((dam, ours), (reference, theirs)):
        model.calc(data, x, u)
        model.calcDiff(data, x, u)
    # the same compiled dynamics (tau summed in another order: round-off)
    np.testing.assert_allclose(ours.xout, theirs.xout, rtol=1e-13, atol=1e-13)
    np.testing.assert_array_equal(ours.tau, actuation.tau(u) + d) if kind == "generalized" \
        else np.testing.assert_allclose(ours.tau, actuation.tau(u) + d, rtol=1e-14, atol=1e-13)
    np.testing.assert_array_equal(ours.xout, uvms.forward_dynamics(
        x[:uvms.nq], x[uvms.nq:], ours.tau))
    assert ours.cost == pytest.approx(theirs.cost, rel=1e-13)
    for what in ("Fx", "Fu", "Lx", "Lu", "Lxx", "Lxu", "Luu"):
        a, b = getattr(ours, what), getattr(theirs, what)
        np.testing.assert_allclose(a, b, rtol=0, atol=1e-11 * max(1.0, np.abs(b).max()),
                                   err_msg=f"{name} {kind} {what}")


@pytest.mark.parametrize(("name", "kind"), CASES)
def test_calc_diff_agrees_with_crocoddyl_numdiff(name, kind, rov, paper):
    uvms = rov if name == "bluerov2_heavy_alpha5" else paper
    dam, _, _, x, u = case(uvms, kind)
    dam.disturbance = np.linspace(-3.0, 3.0, uvms.nv)
    data = dam.createData()
    dam.calc(data, x, u)
    dam.calcDiff(data, x, u)
    numdiff = crocoddyl.DifferentialActionModelNumDiff(dam, False)
    nd = numdiff.createData()
    numdiff.calc(nd, x, u)
    numdiff.calcDiff(nd, x, u)
    np.testing.assert_array_equal(data.xout, nd.xout)
    assert data.cost == nd.cost
    for what in ("Fx", "Fu", "Lx", "Lu"):
        assert_close(getattr(data, what), getattr(nd, what), f"{name} {kind} {what}")


def test_terminal_calc_diff_has_the_costs_only(rov):
    dam, _, _, x, _ = case(rov, "thrusters", seed=5)
    data = dam.createData()
    dam.calc(data, x)
    dam.calcDiff(data, x)
    numdiff = crocoddyl.DifferentialActionModelNumDiff(dam, False)
    nd = numdiff.createData()
    numdiff.calc(nd, x)
    numdiff.calcDiff(nd, x)
    assert_close(data.Lx, nd.Lx, "terminal Lx")


def test_rk4_integrated_model_agrees_with_numdiff(rov):
    """Crocoddyl's RK4 on the compiled model, with StateMultibody's Jintegrate."""
    dam, _, _, x, u = case(rov, "thrusters", seed=7)
    iam = crocoddyl.IntegratedActionModelRK(dam, crocoddyl.RKType.four, 0.03)
    data = iam.createData()
    iam.calc(data, x, u)
    iam.calcDiff(data, x, u)
    numdiff = crocoddyl.ActionModelNumDiff(iam, False)
    nd = numdiff.createData()
    numdiff.calc(nd, x, u)
    numdiff.calcDiff(nd, x, u)
    for what in ("Fx", "Fu", "Lx", "Lu"):
        assert_close(getattr(data, what), getattr(nd, what), f"RK4 {what}")


def test_quasi_static_control_holds_station_in_the_current(rov):
    state = multibody_state(rov)
    actuation = UVMSActuation(rov, "thrusters")
    dam = DifferentialActionModelUVMS(rov, crocoddyl.CostModelSum(state, actuation.nu),
                                      actuation)
    data = dam.createData()
    x = state.zero()
    u = dam.quasiStatic(data, x)
    dam.calc(data, x, u)
    assert np.abs(data.xout).max() < 1e-10
    assert np.abs(u[:8]).max() > 0.1  # it pushes against the current
    # Crocoddyl's problem asks the same compiled quasiStatic
    iam = crocoddyl.IntegratedActionModelEuler(dam, 0.1)
    problem = crocoddyl.ShootingProblem(x, [iam], iam)
    us = problem.quasiStatic([x])  # kept: its arrays view memory that goes with the list
    np.testing.assert_array_equal(us[0], u)


def test_calc_from_two_threads_gives_the_serial_results(rov):
    dam, _, _, x, u = case(rov, "thrusters", seed=13)
    serial = dam.createData()
    dam.calc(serial, x, u)
    dam.calcDiff(serial, x, u)
    results = {}

    def work(k: int) -> None:
        data = dam.createData()
        for _ in range(50):
            dam.calc(data, x, u)
            dam.calcDiff(data, x, u)
        results[k] = (data.xout.copy(), data.Fx.copy(), data.Lx.copy())

    threads = [threading.Thread(target=work, args=(k,)) for k in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert len(results) == 2
    for xout, Fx, Lx in results.values():
        np.testing.assert_array_equal(xout, serial.xout)
        np.testing.assert_array_equal(Fx, serial.Fx)
        np.testing.assert_array_equal(Lx, serial.Lx)


def test_overflowing_dynamics_cost_infinity_and_nan_input_is_refused(rov):
    dam, _, _, x, u = case(rov, "thrusters", seed=17)
    data = dam.createData()
    far = x.copy()
    far[rov.nq:] = 1e200  # finite, but M^-1 h overflows: a diverged line-search trial
    dam.calc(data, far, u)
    assert data.cost == np.inf and np.all(data.xout == 0.0)
    bad = x.copy()
    bad[rov.nq] = np.nan
    with pytest.raises(OptimalControlError, match="calc: .*BAD_STATE"):
        dam.calc(data, bad, u)
    with pytest.raises(OptimalControlError, match="calc: x has size 3"):
        dam.calc(data, np.zeros(3), u)
    other, *_ = case(rov, "generalized")
    with pytest.raises(OptimalControlError, match="calc: data was not made by this model"):
        dam.calc(other.createData(), x, u)


def test_placement_costs_take_the_short_kinematics_with_the_same_numbers(rov):
    """Costs of placements only: Jacobians alone, the numbers of the full kinematics."""
    rng = np.random.default_rng(21)
    state = multibody_state(rov, TIP)
    frame_id = state.pinocchio.getFrameId("tip")
    actuation = UVMSActuation(rov, "thrusters")
    costs = crocoddyl.CostModelSum(state, actuation.nu)
    costs.addCost("tip", crocoddyl.CostModelResidual(state, crocoddyl.ResidualModelFramePlacement(
        state, frame_id, pin.SE3(pin.exp3(rng.normal(size=3)), rng.normal(size=3)),
        actuation.nu)), 1.0)
    costs.addCost("x", crocoddyl.CostModelResidual(state, crocoddyl.ResidualModelState(
        state, random_state(rov, rng), actuation.nu)), 1.0)
    dam = DifferentialActionModelUVMS(rov, costs, actuation)
    assert dam.placements_only
    x, u = random_state(rov, rng), rng.normal(size=actuation.nu)
    out = []
    for short in (True, False):
        dam.placements_only = short
        data = dam.createData()
        dam.calcDiff(data, x, u)
        out.append([np.array(getattr(data, k)) for k in ("Lx", "Lu", "Lxx", "Fx", "Fu")]
                   + [data.cost])
    for a, b in zip(*out, strict=True):
        np.testing.assert_allclose(a, b, rtol=1e-13, atol=1e-13)
    velocity = crocoddyl.CostModelSum(state, actuation.nu)
    velocity.addCost("v", crocoddyl.CostModelResidual(state, crocoddyl.ResidualModelFrameVelocity(
        state, frame_id, pin.Motion.Zero(), pin.LOCAL, actuation.nu)), 1.0)
    assert not DifferentialActionModelUVMS(rov, velocity, actuation).placements_only
