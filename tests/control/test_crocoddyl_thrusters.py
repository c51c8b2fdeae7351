"""Thrusters on any link as a compiled Crocoddyl actuation: B(q) and d(B(q) f)/dq.

The bundled BlueROV2 Heavy + Alpha 5 with two of its thrusters moved onto arm links
(the forearm and the wrist): ``ActuationModelThrustersUVMS`` gives the Python
``B(q) = uvms.thruster_generalized_matrix(q)`` (J^T w per thruster, the principle of
virtual work) to round-off, its ``dtau_dx`` equals central differences of ``B(q) f + [0;
tau_j]`` along ``integrate(q, dq)``, and the action model on it equals NumDiff; with every
thruster on the vehicle, B is constant and dtau/dx is zero.
"""

from __future__ import annotations

import crocoddyl
import numpy as np
import pytest

from hydrodynamics import Fluid
from uvms_pin import UVMS
from uvms_pin.control.crocoddyl import (
    DifferentialActionModelUVMS,
    UVMSActuation,
    multibody_state,
)
from uvms_pin.readers import bundled_urdf_path


@pytest.fixture(scope="module")
def arm_thrusters() -> UVMS:
    text = bundled_urdf_path("bluerov2_heavy_alpha5").read_text(encoding="utf-8")
    text = text.replace('<thruster name="thruster8" link="vehicle"',
                        '<thruster name="thruster8" link="alpha_forearm_link"', 1)
    text = text.replace('<thruster name="thruster7" link="vehicle"',
                        '<thruster name="thruster7" link="alpha_wrist_link"', 1)
    return UVMS.from_urdf_text(text, fluid=Fluid(rho=997.0, current=(0.3, 0.0, 0.1)))


def _x(uvms: UVMS, seed: int = 2) -> np.ndarray:
    rng = np.random.default_rng(seed)
    q = uvms.neutral()
    q[:3] = rng.normal(size=3)
    quat = rng.normal(size=4)
    q[3:7] = quat / np.linalg.norm(quat)
    q[7:] = np.clip(rng.uniform(-1.0, 1.0, uvms.nv - 6), uvms.joint_lower_limits,
                    uvms.joint_upper_limits)
    return np.concatenate([q, 0.2 * rng.normal(size=uvms.nv)])


def test_b_of_q_is_the_python_thruster_matrix(arm_thrusters):
    uvms = arm_thrusters
    actuation = UVMSActuation(uvms, "thrusters")
    assert not actuation.constant
    state = multibody_state(uvms)
    model = actuation.model(state)
    assert not model.constant and model.n_thrusters == 8
    data = model.createData()
    rng = np.random.default_rng(4)
    for seed in range(3):
        x = _x(uvms, seed)
        u = rng.normal(size=actuation.nu) * 10.0
        model.calc(data, x, u)
        B = uvms.thruster_generalized_matrix(x[:uvms.nq])
        np.testing.assert_allclose(data.B, B, rtol=0, atol=1e-14)
        np.testing.assert_allclose(data.tau, actuation.tau(u, x[:uvms.nq]), rtol=0, atol=1e-12)
    with pytest.raises(Exception, match="q is needed"):
        actuation.matrix()


def test_the_thrust_derivative_equals_central_differences(arm_thrusters):
    uvms = arm_thrusters
    actuation = UVMSActuation(uvms, "thrusters")
    state = multibody_state(uvms)
    model = actuation.model(state)
    data = model.createData()
    x = _x(uvms, 7)
    u = np.random.default_rng(8).normal(size=actuation.nu) * 20.0
    model.calc(data, x, u)
    model.calcDiff(data, x, u)
    nv, eps = uvms.nv, 1e-6
    numeric = np.empty((nv, 2 * nv))
    for k in range(2 * nv):
        e = np.zeros(2 * nv)
        e[k] = eps
        plus, minus = state.integrate(x, e), state.integrate(x, -e)
        numeric[:, k] = (actuation.tau(u, plus[:uvms.nq])
                         - actuation.tau(u, minus[:uvms.nq])) / (2 * eps)
    scale = np.abs(numeric).max()
    assert scale > 1.0  # the arm's thrusters turn with it: dB/dq f is not small
    np.testing.assert_allclose(data.dtau_dx, numeric, rtol=0, atol=1e-7 * scale)
    np.testing.assert_array_equal(data.dtau_dx[:, nv:], 0.0)
    S = actuation.matrix(x[:uvms.nq])
    np.testing.assert_allclose(data.dtau_du, S, rtol=0, atol=1e-14)


def test_the_action_model_with_arm_thrusters_agrees_with_numdiff(arm_thrusters):
    uvms = arm_thrusters
    state = multibody_state(uvms)
    actuation = UVMSActuation(uvms, "thrusters")
    costs = crocoddyl.CostModelSum(state, actuation.nu)
    costs.addCost("state", crocoddyl.CostModelResidual(
        state, crocoddyl.ResidualModelState(state, state.zero(), actuation.nu)), 1.0)
    dam = DifferentialActionModelUVMS(uvms, costs, actuation)
    x = _x(uvms, 9)
    u = np.random.default_rng(10).normal(size=actuation.nu) * 20.0
    data = dam.createData()
    dam.calc(data, x, u)
    dam.calcDiff(data, x, u)
    np.testing.assert_array_equal(data.xout, uvms.forward_dynamics(
        x[:uvms.nq], x[uvms.nq:], data.tau))
    numdiff = crocoddyl.DifferentialActionModelNumDiff(dam, False)
    nd = numdiff.createData()
    numdiff.calc(nd, x, u)
    numdiff.calcDiff(nd, x, u)
    for what in ("Fx", "Fu"):
        ours, theirs = getattr(data, what), getattr(nd, what)
        scale = max(1.0, np.abs(ours).max())
        assert np.abs(ours - theirs).max() <= 1e-5 * scale, what


def test_vehicle_thrusters_give_a_constant_b_and_no_state_derivative():
    uvms = UVMS.from_urdf("bluerov2_heavy_alpha5")
    actuation = UVMSActuation(uvms, "thrusters")
    assert actuation.constant
    model = actuation.model(multibody_state(uvms))
    assert model.constant
    data = model.createData()
    x, u = _x(uvms, 3), np.arange(actuation.nu, dtype=float)
    model.calc(data, x, u)
    model.calcDiff(data, x, u)
    np.testing.assert_array_equal(data.B, uvms.thruster_generalized_matrix(uvms.neutral()))
    np.testing.assert_array_equal(data.dtau_dx, 0.0)


def test_the_action_models_fx_and_fu_equal_central_differences(arm_thrusters):
    """Tighter than NumDiff's forward differences: central, per entry, 1e-6 of the scale."""
    uvms = arm_thrusters
    state = multibody_state(uvms)
    actuation = UVMSActuation(uvms, "thrusters")
    dam = DifferentialActionModelUVMS(uvms, crocoddyl.CostModelSum(state, actuation.nu),
                                      actuation)
    x = _x(uvms, 11)
    u = np.random.default_rng(12).normal(size=actuation.nu) * 20.0
    data = dam.createData()
    dam.calcDiff(data, x, u)  # the Python entry runs calc first
    Fx, Fu = np.array(data.Fx), np.array(data.Fu)

    def a(x_, u_):
        dam.calc(data, x_, u_)
        return np.array(data.xout)

    eps, nv = 1e-6, uvms.nv
    Fx_c = np.column_stack([(a(state.integrate(x, e), u) - a(state.integrate(x, -e), u))
                            / (2 * eps) for e in eps * np.eye(2 * nv)])
    Fu_c = np.column_stack([(a(x, u + e) - a(x, u - e)) / (2 * eps)
                            for e in eps * np.eye(actuation.nu)])
    for ours, central, what in ((Fx, Fx_c, "Fx"), (Fu, Fu_c, "Fu")):
        scale = max(1.0, np.abs(ours).max())
        assert np.abs(ours - central).max() <= 1e-6 * scale, what
