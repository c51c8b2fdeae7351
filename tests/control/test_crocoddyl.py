"""The Crocoddyl model of the UVMS: derivatives against Crocoddyl's finite differences.

Every bundled model, the fluid and a 0.3 m/s current on; both actuations. Crocoddyl's
``DifferentialActionModelNumDiff`` (forward differences of ``calc``, step sqrt(2 eps) ~
1.5e-8 on the manifold) checks ``Fx``, ``Fu``, ``Lx``, ``Lu`` of ``calcDiff`` (the
exact derivatives of the compiled core plus the costs' residual Jacobians); its own
error is ~1e-7 of the scale, so the tolerance is 1e-5 of each matrix's largest entry.
``ActionModelNumDiff`` checks the RK4-integrated model the same way (the state's
``Jintegrate``/``JintegrateTransport``), and an FDDP solve of a small reach converges.
"""

from __future__ import annotations

import subprocess
import sys
import threading

import numpy as np
import pinocchio as pin
import pytest

from hydrodynamics import Fluid
from uvms_pin import UVMS
from uvms_pin.readers import bundled_urdf_path

crocoddyl = pytest.importorskip("crocoddyl")

from uvms_pin.control.crocoddyl import (  # noqa: E402
    DifferentialActionModelUVMS,
    OptimalControlError,
    ResidualFramePlacement,
    ResidualFrameTranslation,
    ResidualState,
    StateUVMS,
    UVMSActuation,
)

import models  # noqa: E402

CURRENT = (0.3, -0.1, 0.05)
TIP = {"tip": ("alpha_wrist_link", (0.0, 0.0, -0.19))}


@pytest.fixture(scope="module")
def rov():
    return models.uvms("bluerov2_heavy_alpha5", fluid=Fluid(rho=997.0, current=CURRENT))


@pytest.fixture(scope="module")
def paper():
    return models.uvms(fluid=Fluid(current=CURRENT))


def _random_state(uvms: UVMS, rng: np.random.Generator) -> np.ndarray:
    q = uvms.neutral()
    q[:3] = rng.uniform(-1, 1, 3)
    quat = rng.normal(size=4)
    q[3:7] = quat / np.linalg.norm(quat)
    lo = np.maximum(uvms.joint_lower_limits, -1.5)
    hi = np.minimum(uvms.joint_upper_limits, 1.5)
    q[7:] = rng.uniform(lo, hi)
    return np.concatenate([q, 0.3 * rng.normal(size=uvms.nv)])


def _costs(state: StateUVMS, nu: int, frame: str, x_ref: np.ndarray, rng) -> object:
    costs = crocoddyl.CostModelSum(state, nu)
    costs.addCost("translation", crocoddyl.CostModelResidual(
        state, ResidualFrameTranslation(state, frame, rng.normal(size=3), nu)), 3.0)
    target = pin.SE3(pin.exp3(rng.normal(size=3)), rng.normal(size=3))
    costs.addCost("placement", crocoddyl.CostModelResidual(
        state, ResidualFramePlacement(state, frame, target, nu)), 2.0)
    costs.addCost("state", crocoddyl.CostModelResidual(
        state, ResidualState(state, x_ref, nu)), 0.5)
    costs.addCost("control", crocoddyl.CostModelResidual(
        state, crocoddyl.ResidualModelControl(state, nu)), 1e-2)
    return costs


def _case(uvms: UVMS, kind: str, frame: str, points=None, seed: int = 3):
    rng = np.random.default_rng(seed)
    state = StateUVMS(uvms, points)
    actuation = UVMSActuation(uvms, kind)
    x_ref = _random_state(uvms, rng)
    dam = DifferentialActionModelUVMS(uvms, _costs(state, actuation.nu, frame, x_ref, rng),
                                      actuation)
    x = _random_state(uvms, rng)
    u = rng.normal(size=actuation.nu) * 5.0
    return dam, x, u


def _assert_close(ours: np.ndarray, numdiff: np.ndarray, what: str) -> None:
    scale = max(float(np.abs(ours).max()), 1.0)
    err = float(np.abs(ours - numdiff).max())
    assert err <= 1e-5 * scale, f"{what}: max |ours - NumDiff| = {err:.3g} (scale {scale:.3g})"


CASES = [("bluerov2_heavy_alpha5", "thrusters"), ("bluerov2_heavy_alpha5", "generalized"),
         ("uvms_five_function", "generalized")]


@pytest.mark.parametrize(("name", "kind"), CASES)
def test_calc_diff_agrees_with_crocoddyl_numdiff(name, kind, rov, paper):
    uvms = rov if name == "bluerov2_heavy_alpha5" else paper
    frame = "tip" if uvms is rov else uvms.model.frames[-1].name
    dam, x, u = _case(uvms, kind, frame, TIP if uvms is rov else None)
    data = dam.createData()
    dam.calc(data, x, u)
    dam.calcDiff(data, x, u)
    numdiff = crocoddyl.DifferentialActionModelNumDiff(dam, False)
    nd = numdiff.createData()
    numdiff.calc(nd, x, u)
    numdiff.calcDiff(nd, x, u)
    np.testing.assert_allclose(data.xout, nd.xout, rtol=0, atol=0)
    assert data.cost == nd.cost
    for what in ("Fx", "Fu", "Lx", "Lu"):
        _assert_close(getattr(data, what), getattr(nd, what), f"{name} {kind} {what}")
    # the dynamics are the compiled ones, with the current inside
    tau = dam.actuation.tau(u)
    np.testing.assert_array_equal(data.xout, uvms.forward_dynamics(x[:uvms.nq], x[uvms.nq:],
                                                                    tau))


def test_terminal_calc_diff_has_the_costs_only(rov):
    dam, x, _ = _case(rov, "thrusters", "tip", TIP, seed=5)
    data = dam.createData()
    dam.calc(data, x)
    dam.calcDiff(data, x)
    numdiff = crocoddyl.DifferentialActionModelNumDiff(dam, False)
    nd = numdiff.createData()
    numdiff.calc(nd, x)
    numdiff.calcDiff(nd, x)
    _assert_close(data.Lx, nd.Lx, "terminal Lx")


@pytest.mark.slow
def test_rk4_integrated_model_agrees_with_numdiff(rov):
    """The state's Jintegrate and JintegrateTransport, through Crocoddyl's RK4."""
    dam, x, u = _case(rov, "thrusters", "tip", TIP, seed=7)
    iam = crocoddyl.IntegratedActionModelRK(dam, crocoddyl.RKType.four, 0.03)
    data = iam.createData()
    iam.calc(data, x, u)
    iam.calcDiff(data, x, u)
    numdiff = crocoddyl.ActionModelNumDiff(iam, False)
    nd = numdiff.createData()
    numdiff.calc(nd, x, u)
    numdiff.calcDiff(nd, x, u)
    for what in ("Fx", "Fu", "Lx", "Lu"):
        _assert_close(getattr(data, what), getattr(nd, what), f"RK4 {what}")


def test_state_operations_are_pinocchios_on_the_manifold(rov):
    state = StateUVMS(rov)
    rng = np.random.default_rng(11)
    x0, x1 = _random_state(rov, rng), _random_state(rov, rng)
    dx = state.diff(x0, x1)
    np.testing.assert_allclose(dx[:10], pin.difference(rov.model, x0[:11], x1[:11]), atol=0)
    np.testing.assert_allclose(dx[10:], x1[11:] - x0[11:], atol=0)
    back = state.integrate(x0, dx)
    np.testing.assert_allclose(state.diff(back, x1), np.zeros(20), atol=1e-12)
    J0, J1 = state.Jdiff(x0, x1)
    eps = 1e-7
    for k in range(20):  # central differences along the tangent of x1
        e = np.zeros(20)
        e[k] = eps
        column = (state.diff(x0, state.integrate(x1, e))
                  - state.diff(x0, state.integrate(x1, -e))) / (2 * eps)
        np.testing.assert_allclose(J1[:, k], column, atol=1e-6)
    np.testing.assert_array_equal(J1, state.Jdiff(x0, x1, crocoddyl.Jcomponent.second))
    np.testing.assert_array_equal(J0, state.Jdiff(x0, x1, crocoddyl.Jcomponent.first))


def test_quasi_static_control_holds_station_in_the_current(rov):
    state = StateUVMS(rov)
    actuation = UVMSActuation(rov, "thrusters")
    dam = DifferentialActionModelUVMS(rov, crocoddyl.CostModelSum(state, actuation.nu),
                                      actuation)
    data = dam.createData()
    x = state.zero()
    u = dam.quasiStatic(data, x)
    dam.calc(data, x, u)
    assert np.abs(data.xout).max() < 1e-10
    assert np.abs(u[:8]).max() > 0.1  # it pushes against the current


def test_fddp_solves_a_small_reach(rov):
    state = StateUVMS(rov, TIP)
    actuation = UVMSActuation(rov, "thrusters")
    q0 = rov.neutral()
    q0[7:] = (0.0, 2.5, 1.2, 0.0)
    x0 = np.concatenate([q0, np.zeros(rov.nv)])
    data = state.pinocchio.createData()
    pin.framesForwardKinematics(state.pinocchio, data, q0)
    target = data.oMf[state.pinocchio.getFrameId("tip")].translation + [0.05, 0.0, -0.05]

    def costs(terminal: bool):
        c = crocoddyl.CostModelSum(state, actuation.nu)
        pose = np.r_[np.ones(6), np.zeros(14)]
        c.addCost("station", crocoddyl.CostModelResidual(
            state, crocoddyl.ActivationModelWeightedQuad(pose),
            ResidualState(state, x0, actuation.nu)), 1e4)
        c.addCost("velocity", crocoddyl.CostModelResidual(
            state, crocoddyl.ActivationModelWeightedQuad(1.0 - pose),
            ResidualState(state, x0, actuation.nu)), 1e3 if terminal else 1e-1)
        if terminal:
            c.addCost("tip", crocoddyl.CostModelResidual(
                state, ResidualFrameTranslation(state, "tip", target, actuation.nu)), 1e6)
        else:
            c.addCost("effort", crocoddyl.CostModelResidual(
                state, crocoddyl.ResidualModelControl(state, actuation.nu)), 1e-2)
        return c

    run = crocoddyl.IntegratedActionModelRK(
        DifferentialActionModelUVMS(rov, costs(False), actuation), crocoddyl.RKType.four, 0.05)
    end = crocoddyl.IntegratedActionModelRK(
        DifferentialActionModelUVMS(rov, costs(True), actuation), crocoddyl.RKType.four, 0.0)
    problem = crocoddyl.ShootingProblem(x0, [run] * 20, end)
    solver = crocoddyl.SolverFDDP(problem)
    xs = [x0] * 21
    assert solver.solve(xs, problem.quasiStatic(xs[:-1]), 50)
    assert solver.iter <= 50
    pin.framesForwardKinematics(state.pinocchio, data, solver.xs[-1][:rov.nq])
    error = np.linalg.norm(data.oMf[state.pinocchio.getFrameId("tip")].translation - target)
    assert error < 2e-3


def test_calc_from_two_threads_gives_the_serial_results(rov):
    dam, x, u = _case(rov, "thrusters", "tip", TIP, seed=13)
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
    for xout, Fx, Lx in results.values():
        np.testing.assert_array_equal(xout, serial.xout)
        np.testing.assert_array_equal(Fx, serial.Fx)
        np.testing.assert_array_equal(Lx, serial.Lx)


# ------------------------------------------------------------------ bad input
def test_bad_arguments_are_one_line_errors(rov, paper):
    state = StateUVMS(rov, TIP)
    costs = crocoddyl.CostModelSum(state, 12)
    with pytest.raises(OptimalControlError, match="actuation must be one of"):
        UVMSActuation(rov, "jets")
    with pytest.raises(OptimalControlError, match="has no thrusters"):
        UVMSActuation(paper, "thrusters")
    with pytest.raises(OptimalControlError, match="uvms must be a uvms_pin.UVMS"):
        UVMSActuation(object(), "generalized")
    with pytest.raises(OptimalControlError, match="nu = 12, the generalized actuation has nu = 10"):
        DifferentialActionModelUVMS(rov, costs, "generalized")
    with pytest.raises(OptimalControlError, match="costs must be a crocoddyl.CostModelSum"):
        DifferentialActionModelUVMS(rov, object(), "thrusters")
    with pytest.raises(OptimalControlError, match="another UVMS"):
        DifferentialActionModelUVMS(paper, crocoddyl.CostModelSum(state, 10), "generalized")
    with pytest.raises(OptimalControlError, match="actuation was built for another UVMS"):
        DifferentialActionModelUVMS(rov, costs, UVMSActuation(paper, "generalized"))
    with pytest.raises(OptimalControlError, match="frame 'nose' is not in the state's model"):
        ResidualFrameTranslation(state, "nose", np.zeros(3), 12)
    with pytest.raises(OptimalControlError, match="reference must be 3 finite numbers"):
        ResidualFrameTranslation(state, "tip", [0.0, np.nan, 0.0], 12)
    with pytest.raises(OptimalControlError, match="state must be a StateUVMS"):
        ResidualFrameTranslation(crocoddyl.StateVector(3), "tip", np.zeros(3), 12)
    with pytest.raises(OptimalControlError, match="link 'fin' is not in the model"):
        StateUVMS(rov, {"p": ("fin", (0, 0, 0))})
    with pytest.raises(OptimalControlError, match="xyz must be 3 finite numbers"):
        StateUVMS(rov, {"p": ("vehicle", (0, 0))})
    with pytest.raises(OptimalControlError, match="frame 'vehicle' is already in the model"):
        StateUVMS(rov, {"vehicle": ("vehicle", (0, 0, 0))})
    with pytest.raises(OptimalControlError, match=r"u must be a finite \(12,\) vector"):
        UVMSActuation(rov, "thrusters").tau(np.zeros(3))


def test_crocoddyls_state_residual_has_a_wrong_gradient_here_and_is_refused(rov):
    """Why ResidualState exists: Crocoddyl's takes Lx = r off a StateMultibody."""
    state = StateUVMS(rov)
    rng = np.random.default_rng(3)
    x_ref, x = _random_state(rov, rng), _random_state(rov, rng)
    theirs = crocoddyl.CostModelResidual(state, crocoddyl.ResidualModelState(state, x_ref, 10))
    ours = crocoddyl.CostModelResidual(state, ResidualState(state, x_ref, 10))
    gradients = []
    for cost in (theirs, ours):
        data = cost.createData(crocoddyl.DataCollectorAbstract())
        cost.calc(data, x, np.zeros(10))
        cost.calcDiff(data, x, np.zeros(10))
        gradients.append(data.Lx.copy())
    np.testing.assert_array_equal(gradients[0], state.diff(x_ref, x))  # Lx = r: Jdiff ignored
    r = state.diff(x_ref, x)
    np.testing.assert_allclose(gradients[1], state.Jdiff(x_ref, x, crocoddyl.Jcomponent.second
                                                         ).T @ r, rtol=1e-12, atol=1e-12)
    assert np.abs(gradients[0] - gradients[1]).max() > 1e-2
    costs = crocoddyl.CostModelSum(state, 10)
    costs.addCost("x", theirs, 1.0)
    with pytest.raises(OptimalControlError,
                       match=r"costs\['x'\]: residual ResidualModelState is not supported"):
        DifferentialActionModelUVMS(rov, costs, "generalized")


def test_overflowing_dynamics_cost_infinity_and_nan_input_is_refused(rov):
    dam, x, u = _case(rov, "thrusters", "tip", TIP, seed=17)
    data = dam.createData()
    far = x.copy()
    far[rov.nq:] = 1e200  # finite, but M^-1 h overflows: a diverged line-search trial
    dam.calc(data, far, u)
    assert data.cost == np.inf and np.all(data.xout == 0.0)
    bad = x.copy()
    bad[rov.nq] = np.nan
    with pytest.raises(OptimalControlError, match="calc: x and u must be finite"):
        dam.calc(data, bad, u)


def test_a_thruster_on_an_arm_link_is_refused():
    text = bundled_urdf_path("bluerov2_heavy_alpha5").read_text(encoding="utf-8")
    text = text.replace('<thruster name="thruster8" link="vehicle"',
                        '<thruster name="thruster8" link="alpha_forearm_link"', 1)
    uvms = UVMS.from_urdf_text(text)
    with pytest.raises(OptimalControlError,
                       match="thruster 'thruster8' is on link 'alpha_forearm_link'.*dB/dq"):
        UVMSActuation(uvms, "thrusters")
    B0 = uvms.thruster_generalized_matrix(uvms.neutral())
    q = uvms.neutral()
    q[7:] = 0.5
    assert np.abs(uvms.thruster_generalized_matrix(q) - B0).max() > 1e-3  # why it is refused


@pytest.mark.slow
def test_importing_uvms_pin_does_not_import_crocoddyl():
    code = ("import sys, uvms_pin, uvms_pin.control, uvms_pin.sim; "
            "assert 'crocoddyl' not in sys.modules, 'crocoddyl imported'")
    subprocess.run([sys.executable, "-c", code], check=True)


def test_the_control_package_gives_the_crocoddyl_names_on_first_use():
    import uvms_pin.control as control

    assert control.DifferentialActionModelUVMS is DifferentialActionModelUVMS
    assert control.StateUVMS is StateUVMS
    with pytest.raises(AttributeError, match="no attribute 'Solver'"):
        _ = control.Solver


@pytest.mark.slow
def test_without_crocoddyl_the_module_says_how_to_install_it():
    code = ("import sys; sys.modules['crocoddyl'] = None\n"
            "try:\n    import uvms_pin.control.crocoddyl\n"
            "except ImportError as e:\n"
            "    from uvms_pin.errors import UVMSError\n"
            "    assert isinstance(e, UVMSError), type(e)\n    print(e)\n")
    out = subprocess.run([sys.executable, "-c", code], check=True, capture_output=True,
                         text=True).stdout
    assert "pip install 'uvms-pin[mpc]'" in out and "\n" not in out.strip()
