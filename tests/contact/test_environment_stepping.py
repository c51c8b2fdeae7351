"""Stepping with environment bodies: valves spun down by friction, held, broken loose.

Closed forms: a free valve spinning at w0 under a kinetic friction f decelerates at f / I
and stops at ``t = I w0 / f`` after ``theta = I w0^2 / (2 f)`` (the step: within one step
and one step's travel), then its breakaway holds it; a grasped valve's row of the
step, ``I (theta_dot_1 - theta_dot_0) = dt (tau_grasp + tau_friction)``, with the recorded
forces.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from uvms_pin.contact import ContactError, Grasp, Valve, Weld
from uvms_pin.errors import SimulationArgumentError
from uvms_pin.sim.simulate import simulate
from uvms_pin.sim.simulator import Simulator
from uvms_pin.sim.trajectory import Trajectory, TrajectoryFileError
from uvms_pin.viz.forces import constraint_arrows

import models

GRIPPER = "alpha_wrist_link"
ARM = ("alpha_axis_e", "alpha_axis_d", "alpha_axis_c", "alpha_axis_b")


def _coaxial_valve(uvms, q, **kwargs):
    """A valve coaxial with the wrist's joint, its handle at the wrist link's origin."""
    data = uvms.model.createData()
    pin.framesForwardKinematics(uvms.model, data, q)
    return Valve("valve", data.oMf[uvms.model.getFrameId(GRIPPER)], inertia=0.05, **kwargs)


def _moment_on_valve(valve, wrench_on_robot, oMf):
    force = pin.Force(-wrench_on_robot[:3], -wrench_on_robot[3:])
    return float(valve.axis @ valve.placement.actInv(oMf.act(force)).angular)


def test_a_free_valve_spun_down_by_its_friction_stops_in_closed_form_and_stays():
    rov = models.uvms("bluerov2_heavy_alpha5", locked_joints=ARM)
    w0, friction, inertia, dt = 2.0, 0.3, 0.2, 0.01
    valve = Valve("valve", inertia=inertia, friction=friction, breakaway=2 * friction)
    sim = Simulator(rov, dt=dt, contacts=[Weld("vehicle")], environment=[valve],
                    environment_state=([0.0], [w0]))
    for _ in range(200):
        sim.step()
    traj = sim.trajectory()
    theta, speed, torque = (traj.environment[k][:, 0] for k in ("theta", "theta_dot", "friction"))
    stop = int(np.flatnonzero(speed == 0.0)[0])
    assert traj.t[stop] == pytest.approx(inertia * w0 / friction, abs=dt)
    assert theta[-1] == pytest.approx(inertia * w0**2 / (2 * friction), abs=w0 * dt)
    np.testing.assert_allclose(np.diff(speed[:stop]), -friction / inertia * dt, rtol=1e-12)
    assert np.all(speed[stop:] == 0.0) and np.all(theta[stop:] == theta[stop])  # no reversal
    np.testing.assert_array_equal(torque[:stop - 1], -friction)  # kinetic while turning
    assert -friction <= torque[stop - 1] < 0.0  # the last step: stopped within it
    np.testing.assert_array_equal(torque[stop:], 0.0)  # still and unloaded


def _turn(uvms, drive, breakaway, steps=100, dt=0.01):
    q = uvms.neutral()
    valve = _coaxial_valve(uvms, q, friction=1.0, breakaway=breakaway)
    tau = uvms.nonlinear_effects(q, np.zeros(uvms.nv))
    tau[:6] = 0.0  # the vehicle free
    tau[9] += drive  # the wrist turns with this much more than holding the arm [N m]
    sim = Simulator(uvms, dt=dt, q0=q, contacts=[Grasp(GRIPPER, "valve")], environment=[valve])
    for _ in range(steps):
        sim.step(tau)
    return valve, sim.trajectory()


def _valve_row_residual(uvms, valve, traj, dt):
    """``I dtheta_dot / dt - tau_grasp - tau_friction`` per step, from the records."""
    data = uvms.model.createData()
    moments = []
    for q, wrench in zip(traj.q[:-1], traj.constraint_forces["0"][:-1], strict=True):
        pin.framesForwardKinematics(uvms.model, data, q)
        moments.append(_moment_on_valve(valve, wrench, data.oMf[uvms.model.getFrameId(GRIPPER)]))
    rate = valve.inertia * np.diff(traj.environment["theta_dot"][:, 0]) / dt
    return rate - np.array(moments) - traj.environment["friction"][:-1, 0]


def test_below_its_breakaway_a_grasped_valve_stays_still_while_the_robot_moves():
    uvms = models.uvms("bluerov2_heavy_alpha5")
    valve, traj = _turn(uvms, 1.2, breakaway=1.5)
    assert np.abs(traj.environment["theta"]).max() < 1e-7
    assert np.abs(traj.q[:, :3] - traj.q[0, :3]).max() > 1e-3  # the vehicle swings
    friction = traj.environment["friction"][:, 0]
    assert np.all(np.abs(friction) <= 1.5 + 1e-4) and friction[0] == pytest.approx(-1.2, rel=1e-3)
    assert np.abs(_valve_row_residual(uvms, valve, traj, 0.01)).max() < 1e-3


def test_above_its_breakaway_a_grasped_valve_turns_against_the_kinetic_friction():
    uvms = models.uvms("bluerov2_heavy_alpha5")
    valve, traj = _turn(uvms, 2.0, breakaway=1.5)
    theta, friction = traj.environment["theta"][:, 0], traj.environment["friction"][:, 0]
    assert theta[-1] > 0.1 and np.all(np.diff(theta) >= 0.0)
    np.testing.assert_array_equal(friction[1:-1], -1.0)  # broken loose at the first step
    assert friction[0] == -1.0
    # the recorded grasp wrench and friction are those the valve's row of each step felt
    residual = _valve_row_residual(uvms, valve, traj, 0.01)
    assert np.abs(residual).max() < 1e-8 * np.abs(traj.environment["theta_dot"]).max() / 0.01


def test_the_environment_is_saved_and_loaded_with_the_trajectory(tmp_path):
    uvms = models.uvms("bluerov2_heavy_alpha5")
    valve, traj = _turn(uvms, 2.0, breakaway=1.5, steps=3)
    loaded = Trajectory.load(traj.save(tmp_path / "valve.npz"))
    assert loaded.meta["environment"] == [{"index": 0, "name": "valve", "kind": "Valve"}]
    assert [c["kind"] for c in loaded.meta["constraints"]] == ["Grasp"]
    for key in ("theta", "theta_dot", "friction"):
        assert loaded.environment[key].shape == (4, 1)
        np.testing.assert_array_equal(loaded.environment[key], traj.environment[key])
    members = dict(np.load(tmp_path / "valve.npz"))
    members["environment_theta"] = np.zeros((4, 2))
    np.savez_compressed(tmp_path / "bad.npz", **members)
    with pytest.raises(TrajectoryFileError, match=r"'environment_theta': shape \(4, 2\), "
                                                  r"expected \(4, 1\)"):
        Trajectory.load(tmp_path / "bad.npz")


def test_simulate_steps_the_environment_and_reset_restores_its_state():
    rov = models.uvms("bluerov2_heavy_alpha5", locked_joints=ARM)
    valve = Valve("valve", inertia=0.2, friction=0.3, breakaway=0.6)
    traj = simulate(rov, rov.neutral(), None, 0.5, dt=0.01, output_dt=0.1,
                    contacts=[Weld("vehicle")], environment=[valve])
    assert traj.environment["theta"].shape == (6, 1) and np.all(traj.environment["theta"] == 0)
    sim = Simulator(rov, dt=0.01, contacts=[Weld("vehicle")], environment=[valve],
                    environment_state=([0.5], [1.0]))
    sim.step()
    assert sim.environment_state[0][0] > 0.5
    sim.reset()
    assert sim.environment_state == (np.array([0.5]), np.array([1.0]))
    assert Simulator(rov, dt=0.01).environment_state is None


@pytest.mark.parametrize("kwargs, message", [
    ({"contacts": [Grasp(GRIPPER, "valve")]}, "a Grasp (of frame 'alpha_wrist_link') holds an "
                                              "environment body: give its valve in"),
    ({"environment": [Valve("valve"), Valve("valve")]}, "valve name 'valve' is not unique"),
    ({"environment": Valve("valve")}, "environment must be a non-empty sequence of Valve"),
    ({"environment": []}, "environment must be a non-empty sequence of Valve"),
    ({"environment": ["valve"]},
     "environment must be a sequence of Valve or Hatch, got str 'valve'"),
    ({"environment": [Valve("valve")], "environment_state": ([0.0, 1.0], [0.0])},
     "env_state: theta must be finite of shape (1,)"),
    ({"environment": [Valve("valve")], "contacts": [Grasp(GRIPPER, "tap")]}, "unknown valve 'tap'"),
    ({"environment": [Valve("valve")], "contacts": Grasp(GRIPPER, "valve")},
     "constraints must be a sequence of constraints, got Grasp"),
], ids=["grasp-without-environment", "named-twice", "not-a-sequence", "empty", "not-a-valve",
        "state-shape", "unknown-valve", "grasp-not-in-a-sequence"])
def test_bad_environments_are_refused_in_one_line(kwargs, message):
    uvms = models.uvms("bluerov2_heavy_alpha5")
    with pytest.raises(ContactError) as caught:
        Simulator(uvms, **kwargs)
    assert message in str(caught.value) and "\n" not in str(caught.value)


@pytest.mark.parametrize("options", [{"method": "adaptive"}, {"motion": "a motion"}],
                         ids=["adaptive", "motion"])
def test_simulate_refuses_options_the_environment_cannot_take(options):
    uvms = models.uvms("bluerov2_heavy_alpha5")
    with pytest.raises(SimulationArgumentError, match="environment bodies are stepped by the "
                                                      "fixed-step constrained loop"):
        simulate(uvms, uvms.neutral(), None, 1.0, environment=[Valve("valve")], **options)
    sim = Simulator(uvms, environment=[Valve("valve")])
    with pytest.raises(SimulationArgumentError, match="not available with contacts"):
        sim.step_derivatives()


def test_a_grasp_is_drawn_as_its_wrench_force_at_the_gripper_in_the_world():
    uvms = models.uvms("bluerov2_heavy_alpha5")
    _, traj = _turn(uvms, 2.0, breakaway=1.5, steps=5)
    arrows = constraint_arrows(uvms.model, traj, traj.t, traj.q)
    assert len(arrows) == 1
    data = uvms.model.createData()
    for k, q in enumerate(traj.q):
        pin.framesForwardKinematics(uvms.model, data, q)
        oMf = data.oMf[uvms.model.getFrameId(GRIPPER)]
        np.testing.assert_allclose(arrows[0].points[k], oMf.translation, atol=1e-12)
        np.testing.assert_allclose(arrows[0].forces[k],
                                   oMf.rotation @ traj.constraint_forces["0"][k, :3], atol=1e-9)
