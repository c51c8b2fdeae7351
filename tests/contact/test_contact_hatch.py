"""A hatch: a hinged environment body with its own weight in water, held and released.

Closed forms: a hatch of mass m, volume V, its centre a distance d from a horizontal hinge
and opened by alpha above the horizontal, feels the weight-in-water moment
``-(m - rho V) g d cos(alpha)`` about the hinge; held still by the gripper, the grasp's
moment on it about the hinge is the opposite. Released hanging, it swings as a pendulum
of ``omega^2 = (m - rho V) g d / I``.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from uvms_pin.contact import ContactError, Grasp, Hatch, Valve, Weld, environment_forward_dynamics
from uvms_pin.sim.simulator import Simulator

import models

GRIPPER = "alpha_wrist_link"
ARM = ("alpha_axis_e", "alpha_axis_d", "alpha_axis_c", "alpha_axis_b")
MASS, VOLUME, LEVER, LENGTH, INERTIA = 5.0, 0.002, 0.25, 0.4, 0.4125  # [kg, m^3, m, m, kg m^2]


def _held_open(uvms, alpha):
    """The hinge along world x, opened by alpha, its handle (at 0.4 m) on the gripper."""
    data = uvms.model.createData()
    q = uvms.neutral()
    pin.framesForwardKinematics(uvms.model, data, q)
    oMg = data.oMf[uvms.model.getFrameId(GRIPPER)]
    R = pin.utils.rotate("x", alpha)  # the hatch's y axis (0, cos alpha, sin alpha)
    hinge = pin.SE3(R, oMg.translation - R @ np.array([0.0, LENGTH, 0.0]))
    hatch = Hatch("hatch", hinge, axis=(1.0, 0.0, 0.0), inertia=INERTIA,
                  handle=hinge.actInv(oMg), mass=MASS, com=(0.0, LEVER, 0.0), volume=VOLUME)
    return q, oMg, hatch


def _static_tau(uvms, q, hatch, moment):
    """The robot's tau that holds the loop at rest against the hatch's ``moment`` [N m].

    ``[tau - h; moment] + J^T lambda = 0`` at a = 0, with the grasp's rows ``J`` built here
    from frame Jacobians (``J = Ad J_gripper - J_handle``, LOCAL) and the least lambda.
    """
    model = uvms.model.copy()
    joint = model.addJoint(0, pin.JointModelRevoluteUnaligned(hatch.axis), hatch.placement, "h")
    c1 = model.addFrame(pin.Frame("c1", joint, 0, hatch.handle, pin.OP_FRAME))
    data = model.createData()
    q_aug = np.append(q, 0.0)
    pin.computeJointJacobians(model, data, q_aug)
    pin.updateFramePlacements(model, data)
    c2 = model.getFrameId(GRIPPER)
    J = pin.getFrameJacobian(model, data, c2, pin.LOCAL) \
        - pin.getFrameJacobian(model, data, c1, pin.LOCAL)  # c1 = c2: the same frame
    lam = -moment * J[:, -1] / (J[:, -1] @ J[:, -1])
    return uvms.nonlinear_effects(q, np.zeros(uvms.nv)) - J[:, :-1].T @ lam


def _moment_on_hatch(hatch, wrench_on_robot, oMg):
    """The moment about the hinge of the gripper's wrench on the hatch."""
    force = pin.Force(-wrench_on_robot[:3], -wrench_on_robot[3:])
    return float(hatch.axis @ hatch.placement.actInv(oMg.act(force)).angular)


@pytest.mark.parametrize("alpha", [0.0, 0.6, -0.4])
def test_the_grasp_holding_a_hatch_open_carries_its_weight_in_water_moment(alpha):
    uvms = models.uvms("bluerov2_heavy_alpha5")
    q, oMg, hatch = _held_open(uvms, alpha)
    weight = (MASS - uvms.fluid.rho * VOLUME) * uvms.fluid.g
    moment = -weight * LEVER * np.cos(alpha)  # closed form: the weight closes the hatch
    tau = _static_tau(uvms, q, hatch, moment)
    a, theta_ddot, forces = environment_forward_dynamics(
        uvms, q, np.zeros(uvms.nv), tau, [Grasp(GRIPPER, "hatch")], [hatch], (0.0, 0.0))
    assert np.abs(a).max() < 1e-9 and abs(theta_ddot[0]) < 1e-9
    assert _moment_on_hatch(hatch, forces[0], oMg) == pytest.approx(-moment, rel=1e-9)
    # stepped for 1 s under the same tau: nothing moves, the recorded grasp holds it
    sim = Simulator(uvms, dt=0.01, q0=q, contacts=[Grasp(GRIPPER, "hatch")],
                    environment=[hatch], record_every=10)
    for _ in range(100):
        sim.step(tau)
    traj = sim.trajectory()
    assert np.abs(traj.environment["theta"]).max() < 1e-9
    assert np.abs(sim.q - q).max() < 1e-9 and np.abs(sim.v).max() < 1e-9
    np.testing.assert_allclose([_moment_on_hatch(hatch, w, oMg)
                                for w in traj.constraint_forces["0"]], -moment, rtol=1e-8)


def test_without_buoyancy_the_moment_is_the_dry_weight_and_a_neutral_hatch_has_none():
    uvms = models.uvms("bluerov2_heavy_alpha5")
    q, _, hatch = _held_open(uvms, 0.3)
    for volume, expected in ((0.0, MASS), (MASS / uvms.fluid.rho, 0.0)):
        body = Hatch("hatch", hatch.placement, axis=(1.0, 0.0, 0.0), inertia=INERTIA,
                     handle=hatch.handle, mass=MASS, com=(0.0, LEVER, 0.0), volume=volume)
        moment = -expected * uvms.fluid.g * LEVER * np.cos(0.3)
        tau = _static_tau(uvms, q, body, moment)
        a, theta_ddot, _ = environment_forward_dynamics(
            uvms, q, np.zeros(uvms.nv), tau, [Grasp(GRIPPER, "hatch")], [body], (0.0, 0.0))
        assert np.abs(a).max() < 1e-9 and abs(theta_ddot[0]) < 1e-9


def _swing_error(rov, dt, theta0, duration=2.0):
    hatch = Hatch("hatch", pin.SE3(np.eye(3), np.array([2.0, 0.0, 0.0])), axis=(1.0, 0.0, 0.0),
                  inertia=INERTIA, mass=MASS, com=(0.0, 0.0, -LEVER), volume=VOLUME)
    weight = (MASS - rov.fluid.rho * VOLUME) * rov.fluid.g
    omega = np.sqrt(weight * LEVER / INERTIA)
    sim = Simulator(rov, dt=dt, contacts=[Weld("vehicle")], environment=[hatch],
                    environment_state=([theta0], [0.0]), record_every=0)
    error = 0.0
    for _ in range(round(duration / dt)):
        sim.step()
        error = max(error, abs(sim.environment_state[0][0] - theta0 * np.cos(omega * sim.t)))
    return error


def test_a_released_hatch_swings_as_a_pendulum_to_the_first_order_of_the_step():
    rov = models.uvms("bluerov2_heavy_alpha5", locked_joints=ARM)
    theta0 = 0.02  # small: the linear pendulum's error is theta0^3 / 16 a period (6e-6)
    errors = [_swing_error(rov, dt, theta0) for dt in (0.01, 0.005)]
    assert errors[0] < 0.03 * theta0  # 2 % of the amplitude over 2 s at 10 ms
    assert errors[0] / errors[1] == pytest.approx(2.0, rel=0.1)  # Moreau-Euler: first order


@pytest.mark.parametrize("make, message", [
    (lambda: Hatch("h", inertia=0.1), "hatch 'h': mass must be > 0, got 0.0"),
    (lambda: Hatch("h", inertia=0.1, mass=5.0, com=(0.0, 0.25, 0.0)),
     "inertia 0.1 about the axis is below m d^2 = 0.3125"),
    (lambda: Valve("v", inertia=0.1, mass=-1.0), "mass and volume must be >= 0"),
    (lambda: Valve("v", volume=float("nan")), "volume must be a finite number"),
    (lambda: Hatch("h", inertia=0.1, mass=1.0, com=(0.0, 0.1)), "com must be a finite (3,)"),
    (lambda: Hatch("h", inertia=0.1, mass=1.0, com="up"), "com must be a finite (3,)"),
])
def test_bad_hatches_are_refused_in_one_line(make, message):
    with pytest.raises(ContactError) as caught:
        make()
    assert message in str(caught.value) and "\n" not in str(caught.value)
