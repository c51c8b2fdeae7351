"""A valve turned by the gripper welded to its handle (a closed loop), with dry friction.

The independent side builds its own augmented model (``pin.Model.addJoint``), its loop's
Jacobian and drift from frame Jacobians and accelerations (``J = c1Xc2 J2 - J1``,
``J_dot v = c1Xc2 a2 - a1 - v1 x c1Xc2 v2``, all LOCAL) and solves the KKT system
``[M J^T; J 0]`` with the project's M and h, not the package's constraint models.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
import scipy.linalg

from hydrodynamics import Fluid
from uvms_pin.contact import (
    DEFAULT_SETTINGS,
    ContactError,
    ContactSettings,
    Grasp,
    PlaneContact,
    Valve,
    Weld,
    augmented_model,
    environment_forward_dynamics,
)

import models

CURRENT = Fluid(current=(0.3, 0.0, 0.0))
KP, KD = DEFAULT_SETTINGS.kp, DEFAULT_SETTINGS.kd
GRIPPER = "alpha_wrist_link"


def _wrist(uvms, q):
    data = uvms.model.createData()
    pin.framesForwardKinematics(uvms.model, data, q)
    return data.oMf[uvms.model.getFrameId(GRIPPER)]


def _state(uvms, rng):
    q = uvms.neutral()
    q[:3] = [0.3, -0.2, -4.0]
    q[7:] += rng.uniform(-0.3, 0.3, size=uvms.nq - 7)
    return q, rng.normal(scale=0.2, size=uvms.nv), rng.normal(scale=3.0, size=uvms.nv)


def _loop_rows(uvms, valve, offset, q, v, theta, theta_dot):
    """(J, drift, error) of the handle-gripper loop, and the model, from frame kinematics."""
    model = uvms.model.copy()
    joint = model.addJoint(0, pin.JointModelRevoluteUnaligned(valve.axis), valve.placement, "v")
    c1 = model.addFrame(pin.Frame("c1", joint, 0, valve.handle * offset, pin.OP_FRAME))
    frame = model.frames[model.getFrameId(GRIPPER)]
    c2 = model.addFrame(pin.Frame("c2", frame.parentJoint, 0, frame.placement, pin.OP_FRAME))
    data = model.createData()
    q_aug, v_aug = np.append(q, theta), np.append(v, theta_dot)
    pin.forwardKinematics(model, data, q_aug, v_aug, np.zeros(model.nv))
    pin.computeJointJacobians(model, data, q_aug)
    pin.updateFramePlacements(model, data)
    X = data.oMf[c1].actInv(data.oMf[c2])
    J = X.action @ pin.getFrameJacobian(model, data, c2, pin.LOCAL) \
        - pin.getFrameJacobian(model, data, c1, pin.LOCAL)
    v1, v2 = (pin.getFrameVelocity(model, data, f, pin.LOCAL) for f in (c1, c2))
    a1, a2 = (pin.getFrameAcceleration(model, data, f, pin.LOCAL) for f in (c1, c2))
    drift = (X.act(a2) - a1 - v1.cross(X.act(v2))).vector
    return J, drift, pin.log6(X).vector, v_aug


def _kkt(uvms, valve, q, v, tau, rows, torque, lock=False):
    """(a_aug, lambda) of [M J^T; J 0] with M_aug = blockdiag(M, I), h_aug = [h; 0]."""
    J, drift, error, v_aug = rows
    rhs_c = -(drift + KD * (J @ v_aug) + KP * error)
    if lock:  # the valve held: theta_ddot + kd theta_dot = 0
        row = np.zeros((1, J.shape[1]))
        row[0, -1] = 1.0
        J, rhs_c = np.vstack([J, row]), np.append(rhs_c, -KD * v_aug[-1])
    M = scipy.linalg.block_diag(uvms.mass_matrix(q), [[valve.inertia]])
    f = np.append(tau - uvms.nonlinear_effects(q, v), torque)
    m = J.shape[0]
    sol = np.linalg.solve(np.block([[M, J.T], [J, np.zeros((m, m))]]), np.append(f, rhs_c))
    return sol[:M.shape[0]], -sol[M.shape[0]:]


def _valve(uvms, q, **kwargs):
    """A valve coaxial with the wrist's joint (its z axis), the handle at the wrist."""
    return Valve("valve", _wrist(uvms, q), inertia=0.05, **kwargs)


def test_the_closed_loop_equals_the_kkt_solve_with_the_fluid(rng):
    uvms = models.uvms("bluerov2_heavy_alpha5", fluid=CURRENT)
    for _ in range(3):
        q, v, tau = _state(uvms, rng)
        handle = pin.SE3(pin.utils.rotate("x", 0.3), np.array([0.0, 0.02, 0.01]))
        oMv = _wrist(uvms, q) * handle.inverse() * pin.SE3(pin.utils.rotate("z", -0.2),
                                                           np.zeros(3))
        valve = Valve("valve", oMv, axis=(0.2, 0.0, 1.0), inertia=0.07, handle=handle)
        offset = pin.SE3(pin.utils.rotate("y", 0.01), np.array([0.003, 0.0, -0.002]))
        theta, theta_dot = 0.2, 0.4
        a, th_dd, forces = environment_forward_dynamics(
            uvms, q, v, tau, [Grasp(GRIPPER, "valve", offset)], [valve], (theta, theta_dot))
        rows = _loop_rows(uvms, valve, offset, q, v, theta, theta_dot)
        a_kkt, lam = _kkt(uvms, valve, q, v, tau, rows, 0.0)
        np.testing.assert_allclose(np.append(a, th_dd), a_kkt, rtol=1e-9,
                                   atol=1e-9 * np.abs(a_kkt).max())
        np.testing.assert_allclose(forces.constraints.multipliers, lam, rtol=1e-9,
                                   atol=1e-9 * np.abs(lam).max())
        assert forces.constraints.solver == "exact" and forces.friction[0] == 0.0
        # the wrench (on the robot at its frame, LOCAL) gives the loop's generalized forces
        data = uvms.model.createData()
        pin.computeJointJacobians(uvms.model, data, q)
        pin.updateFramePlacements(uvms.model, data)
        J_f = pin.getFrameJacobian(uvms.model, data, uvms.model.getFrameId(GRIPPER), pin.LOCAL)
        generalized = rows[0].T @ lam
        np.testing.assert_allclose(J_f.T @ forces[0], generalized[:-1], rtol=1e-9,
                                   atol=1e-9 * np.abs(generalized).max())
        on_valve = _torque_of_the_arm_on_the_valve(valve, forces[0],
                                                   data.oMf[uvms.model.getFrameId(GRIPPER)])
        assert on_valve == pytest.approx(generalized[-1], rel=1e-9)
        # the fluid is in: without the current the loop's forces differ
        still = models.uvms("bluerov2_heavy_alpha5")
        _, _, without = environment_forward_dynamics(
            still, q, v, tau, [Grasp(GRIPPER, "valve", offset)], [valve], (theta, theta_dot))
        assert np.abs(without.constraints.multipliers - lam).max() > 1e-3


def _turning(uvms, q, extra, **kwargs):
    """The wrist driven by ``extra`` N m on top of holding the arm; the vehicle free."""
    v = np.zeros(uvms.nv)
    tau = uvms.nonlinear_effects(q, v)
    tau[:6] = 0.0
    tau[9] += extra
    valve = _valve(uvms, q, **kwargs)
    out = environment_forward_dynamics(uvms, q, v, tau, [Grasp(GRIPPER, "valve")], [valve],
                                       (0.0, 0.0))
    return (valve, v, tau, *out)


def _torque_of_the_arm_on_the_valve(valve, wrench_on_robot, oMf):
    """The moment about the valve's axis of the gripper's wrench on the handle."""
    force = pin.Force(-wrench_on_robot[:3], -wrench_on_robot[3:])
    at_valve = valve.placement.actInv(oMf.act(force))  # in the valve's frame, at its origin
    return float(valve.axis @ at_valve.angular)


def test_below_the_breakaway_torque_the_valve_stays_still():
    uvms = models.uvms("bluerov2_heavy_alpha5", fluid=CURRENT)
    q = uvms.neutral()
    *_, locked = _turning(uvms, q, 2.0, friction=1e5, breakaway=1e6)
    demand = float(locked.friction[0])
    # the wrist link, welded to the still valve coaxial with its joint, does not move: its
    # inertial and fluid forces are those h holds, so the valve feels the extra 2 N m
    assert demand == pytest.approx(-2.0, rel=1e-9)
    valve, v, tau, a, th_dd, forces = _turning(uvms, q, 2.0, friction=0.5 * abs(demand),
                                               breakaway=1.5 * abs(demand))
    assert forces.sticking[0] and forces.constraints.solver == "admm"
    assert abs(th_dd[0]) < 1e-8
    np.testing.assert_allclose(forces.friction[0], demand, rtol=1e-8)
    arm = _torque_of_the_arm_on_the_valve(valve, forces[0], _wrist(uvms, q) * pin.SE3.Identity())
    np.testing.assert_allclose(forces.friction[0] + arm, 0.0, atol=1e-9 * abs(demand))
    rows = _loop_rows(uvms, valve, pin.SE3.Identity(), q, v, 0.0, 0.0)
    a_kkt, _ = _kkt(uvms, valve, q, v, tau, rows, 0.0, lock=True)
    np.testing.assert_allclose(a, a_kkt[:-1], rtol=1e-9, atol=1e-9 * np.abs(a_kkt).max())


def test_above_the_breakaway_torque_the_valve_turns_against_the_kinetic_friction():
    uvms = models.uvms("bluerov2_heavy_alpha5", fluid=CURRENT)
    q = uvms.neutral()
    *_, locked = _turning(uvms, q, 2.0, friction=1e5, breakaway=1e6)
    demand = float(locked.friction[0])
    kinetic = 0.3 * abs(demand)
    valve, v, tau, a, th_dd, forces = _turning(uvms, q, 2.0, friction=kinetic,
                                               breakaway=0.5 * abs(demand))
    assert not forces.sticking[0]
    assert abs(th_dd[0]) > 1.0 and np.sign(th_dd[0]) == -np.sign(demand)
    assert forces.friction[0] == pytest.approx(-np.sign(th_dd[0]) * kinetic, rel=1e-12)
    # closed form: the wrist link turns with the valve about their common fixed axis, so
    # (I_valve + M_99) theta_ddot = 2 N m - the kinetic friction
    wrist_inertia = uvms.mass_matrix(q)[9, 9]
    assert th_dd[0] == pytest.approx((2.0 + forces.friction[0]) / (0.05 + wrist_inertia),
                                     rel=1e-9)
    rows = _loop_rows(uvms, valve, pin.SE3.Identity(), q, v, 0.0, 0.0)
    a_kkt, _ = _kkt(uvms, valve, q, v, tau, rows, forces.friction[0])
    np.testing.assert_allclose(np.append(a, th_dd), a_kkt, rtol=1e-9,
                               atol=1e-9 * np.abs(a_kkt).max())


def test_a_turning_valve_feels_the_kinetic_friction_against_its_speed():
    uvms = models.uvms("bluerov2_heavy_alpha5", fluid=CURRENT)
    q = uvms.neutral()
    valve = _valve(uvms, q, friction=0.8, breakaway=3.0)
    v, tau = np.zeros(uvms.nv), np.zeros(uvms.nv)
    for speed in (0.5, -0.5):
        _, _, forces = environment_forward_dynamics(uvms, q, v, tau, [Grasp(GRIPPER, "valve")],
                                                    [valve], ([0.0], [speed]))
        assert forces.friction[0] == -np.sign(speed) * 0.8 and not forces.sticking[0]


def test_valves_not_grasped_keep_still_or_slow_down_by_their_own_friction():
    uvms = models.uvms("bluerov2_heavy_alpha5", fluid=CURRENT)
    q = uvms.neutral()
    held = _valve(uvms, q, friction=0.5, breakaway=1.0)
    free = [Valve("still", inertia=0.2, friction=0.3, breakaway=0.6),
            Valve("spinning", inertia=0.2, friction=0.3, breakaway=0.6)]
    tau = uvms.nonlinear_effects(q, np.zeros(uvms.nv))
    tau[9] += 0.4
    a, th_dd, forces = environment_forward_dynamics(
        uvms, q, np.zeros(uvms.nv), tau, [Grasp(GRIPPER, "valve")], [free[0], held, free[1]],
        ([0.0, 0.0, 1.0], [0.0, 0.0, 2.0]))
    assert forces.sticking.tolist() == [True, True, False]
    np.testing.assert_allclose(th_dd, [0.0, 0.0, -0.3 / 0.2], atol=1e-9)
    np.testing.assert_allclose(forces.friction, [0.0, -0.4, -0.3], atol=1e-9)


def test_a_valve_turned_from_the_seabed_mixes_contacts_and_friction_rows():
    """The vehicle on three skids, the wrist on the valve: ADMM on the (redundant) rows."""
    uvms = models.uvms("bluerov2_heavy_alpha5", fluid=Fluid(rho=500.0))
    q, v = uvms.neutral(), np.zeros(uvms.nv)
    tau = uvms.nonlinear_effects(q, v)
    tau[:6] = 0.0
    tau[9] += 2.0
    skids = np.array([(0.25, 0.0, -0.15), (-0.1, 0.2, -0.15), (-0.15, -0.1, -0.15)])
    constraints = [PlaneContact("vehicle", skids, offset=q[2] - 0.15, mu=0.5),
                   Grasp(GRIPPER, "valve")]
    settings = ContactSettings(tolerance=1e-8, max_iterations=50000)
    wrist_inertia = uvms.mass_matrix(q)[9, 9]
    for breakaway, still in ((3.0, True), (1.5, False)):
        valve = _valve(uvms, q, friction=1.0, breakaway=breakaway)
        a, th_dd, forces = environment_forward_dynamics(uvms, q, v, tau, constraints, [valve],
                                                        (0.0, 0.0), settings)
        assert forces.constraints.solver == "admm" and forces.sticking[0] == still
        assert np.all(forces[0][:, 2] > 1.0)  # the skids bear
        if still:
            assert forces.friction[0] == pytest.approx(-2.0, rel=1e-6)
            assert abs(th_dd[0]) < 1e-6 and np.abs(a).max() < 1e-5
        else:
            assert forces.friction[0] == -1.0
            assert th_dd[0] == pytest.approx(1.0 / (0.05 + wrist_inertia), rel=1e-6)


def test_the_augmented_model_appends_the_valves_after_the_robot():
    uvms = models.uvms("bluerov2_heavy_alpha5")
    valves = [Valve("a", inertia=0.07, axis=(1.0, 1.0, 0.0)), Valve("b", inertia=0.2)]
    model = augmented_model(uvms.model, valves)
    assert (model.nq, model.nv, model.njoints) == (uvms.nq + 2, uvms.nv + 2, uvms.model.njoints + 2)
    for frame in uvms.model.frames:
        assert model.getFrameId(frame.name) == uvms.model.getFrameId(frame.name)
    q_aug = np.append(uvms.neutral(), [0.4, -1.0])
    M = pin.crba(model, model.createData(), q_aug)
    rigid = pin.crba(uvms.model, uvms.model.createData(), uvms.neutral())
    np.testing.assert_allclose(M[:uvms.nv, :uvms.nv], rigid, atol=1e-12)
    np.testing.assert_allclose(M[uvms.nv:, uvms.nv:], np.diag([0.07, 0.2]), atol=1e-12)
    assert np.abs(M[:uvms.nv, uvms.nv:]).max() == 0.0
    with pytest.raises(ContactError, match="valve name 'a' is not unique"):
        augmented_model(uvms.model, [valves[0], valves[0]])
    with pytest.raises(ContactError, match="valve name 'vehicle' is not unique"):
        augmented_model(uvms.model, [Valve("vehicle")])


@pytest.mark.parametrize("make, message", [
    (lambda u, q: Valve("valve", friction=2.0, breakaway=1.0), "breakaway torque 1.0 is below"),
    (lambda u, q: Valve("valve", inertia=-0.1), "inertia must be > 0, got -0.1"),
    (lambda u, q: Valve("valve", axis=(0, 0, 0)), "axis must be a finite non-zero"),
    (lambda u, q: Valve("valve", handle=2 * np.eye(4)), "handle is not a rigid transform"),
    (lambda u, q: environment_forward_dynamics(u, q, np.zeros(u.nv), np.zeros(u.nv),
                                               [Grasp("gripper_x", "valve")], [_valve(u, q)],
                                               (0.0, 0.0)), "'gripper_x' is not a frame"),
    (lambda u, q: environment_forward_dynamics(u, q, np.zeros(u.nv), np.zeros(u.nv),
                                               [Grasp(GRIPPER, "valve"), Grasp("vehicle", "valve")],
                                               [_valve(u, q)], (0.0, 0.0)),
     "valve 'valve' is grasped twice"),
    (lambda u, q: environment_forward_dynamics(u, q, np.zeros(u.nv), np.zeros(u.nv),
                                               [Grasp(GRIPPER, "tap")], [_valve(u, q)],
                                               (0.0, 0.0)), "unknown valve 'tap'"),
    (lambda u, q: environment_forward_dynamics(u, q, np.zeros(u.nv), np.zeros(u.nv),
                                               [Grasp(GRIPPER, "valve"), Weld(GRIPPER)],
                                               [_valve(u, q)], (0.0, 0.0)),
     "redundant constraints on frames"),
    (lambda u, q: environment_forward_dynamics(u, q, np.zeros(u.nv), np.zeros(u.nv), [],
                                               [_valve(u, q)], (0.0, [np.nan])),
     "theta_dot must be finite of shape (1,)"),
])
def test_bad_valves_and_grasps_are_refused_in_one_line(make, message):
    uvms = models.uvms("bluerov2_heavy_alpha5")
    with pytest.raises(ContactError) as caught:
        make(uvms, uvms.neutral())
    assert message in str(caught.value) and "\n" not in str(caught.value)
