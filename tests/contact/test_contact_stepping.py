"""Stepping with constraints: a drop onto skids, a weld in a current, a light vehicle."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
from contact_states import light_vehicle

from hydrodynamics import Fluid
from uvms_pin.contact import ContactError, PlaneContact, Weld
from uvms_pin.errors import SimulationArgumentError
from uvms_pin.sim.simulate import simulate
from uvms_pin.sim.simulator import Simulator
from uvms_pin.sim.trajectory import Trajectory, TrajectoryFileError

import models

#: A fluid lighter than the bundled vehicle (neutrally buoyant in water), so it sinks.
LIGHT = Fluid(rho=500.0)
ARM = ("alpha_axis_e", "alpha_axis_d", "alpha_axis_c", "alpha_axis_b")
SKIDS = np.array([(0.2, 0.15, -0.15), (0.2, -0.15, -0.15), (-0.2, 0.15, -0.15),
                  (-0.2, -0.15, -0.15)])


def _skid_heights(uvms, q):
    """The world heights of the four skids at q."""
    R = pin.Quaternion(np.array(q[3:7])).toRotationMatrix()
    return q[2] + SKIDS @ R[2]


def test_a_vehicle_dropped_on_four_skids_comes_to_rest_carrying_its_weight_in_water():
    uvms = models.uvms("bluerov2_heavy_alpha5", fluid=LIGHT, locked_joints=ARM)
    q0 = uvms.neutral()
    q0[2] = -4.0
    plane = q0[2] - 0.15 - 0.02  # the skids 2 cm above the plane
    sim = Simulator(uvms, dt=0.005, q0=q0, record_every=20,
                    contacts=[PlaneContact("vehicle", SKIDS, offset=plane, mu=0.5)])
    for _ in range(400):  # 2 s: the fall (about 0.3 s) and the settling
        sim.step()
    q_settled = sim.q
    assert sim.impacts >= 1
    for _ in range(1600):  # 8 s more at rest
        sim.step()
    traj = sim.trajectory()
    weight_in_water = (uvms.total_mass - LIGHT.rho * uvms.total_volume) * LIGHT.g
    assert weight_in_water > 50.0
    normal = traj.constraint_forces["0"][:, :, 2].sum(axis=1)
    assert normal[0] == 0.0  # in the water, not yet on the plane
    np.testing.assert_allclose(normal[-50:], weight_in_water, rtol=1e-5)
    np.testing.assert_allclose(sim.v, 0.0, atol=1e-6)  # at rest
    gaps = _skid_heights(uvms, sim.q) - plane
    assert np.abs(gaps).max() < 1e-6  # on the plane, no sinking in
    drift = np.abs(uvms.difference(q_settled, sim.q)).max()
    print(f"drift over the 8 s at rest {drift:.3g}, gaps {np.abs(gaps).max():.3g} m")
    # the sticking is solved to the ADMM's 1e-6 N s: a creep of about 3e-7 m/s
    assert drift < 1e-5


def test_a_welded_vehicle_in_a_current_stays_put_and_the_weld_carries_the_fluid_wrench():
    uvms = models.uvms("bluerov2_heavy_alpha5", fluid=Fluid(current=(0.3, 0.0, 0.0)))
    q0 = uvms.neutral()
    sim = Simulator(uvms, dt=0.01, q0=q0, record_every=500, contacts=[Weld("vehicle")])
    for _ in range(6000):  # 60 s, the arm held by its rest torques
        tau = uvms.nonlinear_effects(sim.q, np.zeros(uvms.nv))
        tau[:6] = 0.0
        sim.step(tau)
    drift = np.abs(uvms.difference(q0, sim.q)[:6]).max()
    print(f"weld drift over 60 s {drift:.3g}")
    assert drift < 1e-9
    traj = sim.trajectory()
    h = uvms.nonlinear_effects(sim.q, sim.v)
    wrench = traj.constraint_forces["0"]
    assert wrench.shape == (len(traj), 6)
    np.testing.assert_allclose(wrench[-1], h[:6], rtol=1e-9, atol=1e-9)
    assert wrench[-1][0] < -1.0  # the drag pushes along +x: the weld pulls back


def test_a_light_vehicle_with_twenty_times_its_mass_added_pushed_on_a_plane_stays_stable():
    uvms = light_vehicle()
    M = uvms.mass_matrix(uvms.neutral())
    assert M[0, 0] == pytest.approx(42.0)
    corners = np.array([(x, y, -0.05) for x in (-0.15, 0.15) for y in (-0.1, 0.1)])
    q0 = uvms.neutral()
    sim = Simulator(uvms, dt=0.01, q0=q0, record_every=10,
                    contacts=[PlaneContact("body", corners, offset=-0.05, mu=0.3)])
    weight = (2.0 - 1025.0 * 0.001) * 9.8
    push = np.zeros(6)
    push[1] = 2.0 * 0.3 * weight  # above the friction bound: it slides
    energies = []
    for k in range(1000):  # 10 s: pushed for 3 s, then let go
        sim.step(push if k < 300 else None)
        energies.append(0.5 * sim.v @ uvms.mass_matrix(sim.q) @ sim.v)
    traj = sim.trajectory()
    assert np.all(np.isfinite(traj.q)) and np.all(np.isfinite(traj.v))
    assert sim.q[1] > 0.05  # it slid along the push
    assert max(energies[300:]) <= energies[300] + 1e-12  # no energy growth once let go
    assert energies[-1] < 1e-8  # friction and drag stop it
    np.testing.assert_allclose(sim.q[2], q0[2], atol=1e-5)  # still on the plane
    print(f"slid {sim.q[1]:.3f} m, largest |v| {np.abs(traj.v).max():.3f}, final energy "
          f"{energies[-1]:.3g} J")


def test_constraint_forces_are_saved_and_loaded_with_the_trajectory(tmp_path):
    uvms = models.uvms("bluerov2_heavy_alpha5", fluid=LIGHT, locked_joints=ARM)
    q0 = uvms.neutral()
    sim = Simulator(uvms, dt=0.01, q0=q0, contacts=[
        PlaneContact("vehicle", SKIDS, offset=q0[2] - 0.15), Weld("vehicle")])
    for _ in range(3):
        sim.step()
    traj = sim.trajectory()
    loaded = Trajectory.load(traj.save(tmp_path / "run.npz"))
    assert loaded.meta["method"] == "constrained-euler"
    assert [c["kind"] for c in loaded.meta["constraints"]] == ["PlaneContact", "Weld"]
    assert loaded.constraint_forces["0"].shape == (4, 4, 3)
    for key in ("0", "1"):
        np.testing.assert_array_equal(loaded.constraint_forces[key],
                                      traj.constraint_forces[key])


def test_a_trajectory_without_contacts_has_no_constraint_arrays(tmp_path):
    uvms = models.uvms("bluerov2_heavy_alpha5")
    sim = Simulator(uvms, dt=0.01)
    sim.step()
    loaded = Trajectory.load(sim.trajectory().save(tmp_path / "free.npz"))
    assert loaded.constraint_forces == {} and "constraints" not in loaded.meta
    assert sim.impacts == 0


@pytest.mark.parametrize("contacts, message", [
    (Weld("vehicle"), "must be a sequence of constraints"),
    (["vehicle"], "must be Weld, PointAnchor or PlaneContact"),
    ([Weld("no_such_link")], "constraint frame 'no_such_link' is not a frame"),
], ids=["not-a-sequence", "not-a-constraint", "unknown-frame"])
def test_bad_contacts_are_refused_in_one_line(contacts, message):
    uvms = models.uvms("bluerov2_heavy_alpha5")
    with pytest.raises(ContactError, match=message) as info:
        Simulator(uvms, contacts=contacts)
    assert "\n" not in str(info.value)


def test_step_derivatives_are_refused_with_contacts():
    uvms = models.uvms("bluerov2_heavy_alpha5")
    sim = Simulator(uvms, contacts=[Weld("vehicle")])
    with pytest.raises(SimulationArgumentError, match="not available with contacts"):
        sim.step_derivatives()


def test_an_impact_stops_the_skids_in_one_step_without_a_bounce():
    uvms = models.uvms("bluerov2_heavy_alpha5", fluid=LIGHT, locked_joints=ARM)
    q0 = uvms.neutral()
    plane = q0[2] - 0.15 - 0.001
    v0 = np.zeros(6)
    v0[2] = -0.5  # falling at 0.5 m/s, 1 mm above the plane
    sim = Simulator(uvms, dt=0.005, q0=q0, v0=v0,
                    contacts=[PlaneContact("vehicle", SKIDS, offset=plane, mu=0.5)])
    heights, speeds = [], []
    for _ in range(200):  # 1 s
        sim.step()
        heights.append(_skid_heights(uvms, sim.q).min() - plane)
        speeds.append(sim.v[2])
    heights = np.array(heights)
    # the touch-down is seen at the step's start: the skids sink in by at most the last
    # step's fall (2.55 mm from 1 mm above), then the impulse stops them (restitution 0)
    assert -2.6e-3 < heights[0] < -1e-3
    assert sim.impacts == 1  # one impact, then resting contact
    # after it the vertical velocity is the penetration's correction, sqrt(kp) e (up),
    # not a bounce (0.5 m/s for restitution 1): the skids rise back monotonically
    assert 0.0 < speeds[1] < 10.0 * 1.6e-3 * 1.01
    assert np.all(np.diff(heights[1:]) > 0.0)
    assert abs(heights[-1]) < 1e-6


def test_a_weld_with_a_velocity_error_is_stopped_by_one_impulse():
    uvms = models.uvms("bluerov2_heavy_alpha5")
    v0 = np.zeros(uvms.nv)
    v0[:6] = [0.3, -0.2, 0.1, 0.05, 0.0, -0.1]
    sim = Simulator(uvms, dt=0.01, v0=v0, contacts=[Weld("vehicle")])
    sim.step()
    assert sim.impacts == 1
    # the step ends with the weld's velocity zero (the impulse and the step's force)
    np.testing.assert_allclose(sim.v[:6], 0.0, atol=1e-12)
    assert np.abs(sim.v[6:]).max() > 1e-3  # the arm is thrown by the stop


def test_simulate_with_contacts_steps_the_constrained_dynamics():
    uvms = models.uvms("bluerov2_heavy_alpha5", fluid=Fluid(current=(0.3, 0.0, 0.0)))
    q0 = uvms.neutral()
    tau = uvms.nonlinear_effects(q0, np.zeros(uvms.nv))[6:]
    traj = simulate(uvms, q0, None, 2.0, dt=0.01, output_dt=0.5, joint_torques=tau,
                    contacts=[Weld("vehicle")])
    assert traj.meta["method"] == "constrained-euler" and len(traj) == 5
    np.testing.assert_allclose(traj.q[:, :7], np.tile(q0[:7], (5, 1)), atol=1e-12)
    assert np.all(traj.constraint_forces["0"][:, 0] < -1.0)  # holding against the current


@pytest.mark.parametrize("options", [{"method": "adaptive"},
                                     {"motion": "a motion"}], ids=["adaptive", "motion"])
def test_simulate_refuses_options_the_contacts_cannot_take(options):
    uvms = models.uvms("bluerov2_heavy_alpha5")
    with pytest.raises(SimulationArgumentError, match="use method='rk4' and no prescribed"):
        simulate(uvms, uvms.neutral(), None, 1.0, contacts=[Weld("vehicle")], **options)


@pytest.mark.parametrize("bad, message", [
    (np.zeros((3, 6)), r"member 'constraint_0': shape \(3, 6\), expected \(2, 6\)"),
    (np.zeros(2), r"member 'constraint_0': shape \(2,\), expected \(2, 1\)"),
    (np.array([[0.0] * 6, [np.nan] * 6]), "member 'constraint_0': not finite at sample 1"),
], ids=["rows", "one-dimensional", "nan"])
def test_a_damaged_constraint_array_is_refused_when_loaded(tmp_path, bad, message):
    uvms = models.uvms("bluerov2_heavy_alpha5")
    sim = Simulator(uvms, dt=0.01, contacts=[Weld("vehicle")])
    sim.step()
    traj = sim.trajectory()
    assert len(traj) == 2
    path = traj.save(tmp_path / "run.npz")
    members = dict(np.load(path))
    members["constraint_0"] = bad
    np.savez_compressed(path, **members)
    with pytest.raises(TrajectoryFileError, match=message):
        Trajectory.load(path)


def test_the_imu_of_a_vehicle_resting_on_its_skids_feels_the_floor():
    uvms = models.uvms("bluerov2_heavy_alpha5", fluid=LIGHT, locked_joints=ARM)
    q0 = uvms.neutral()
    floor = PlaneContact("vehicle", SKIDS, offset=q0[2] - 0.15, mu=0.5)
    sim = Simulator(uvms, dt=0.01, q0=q0, contacts=[floor])
    free = Simulator(uvms, dt=0.01, q0=q0)
    for _ in range(20):
        sim.step()
        free.step()
    # on the floor the IMU reads -g (up, 9.8 m/s^2); sinking freely it reads less
    np.testing.assert_allclose(sim.sensors().specific_force, [0.0, 0.0, LIGHT.g], atol=1e-4)
    assert free.sensors().specific_force[2] < LIGHT.g - 1.0


def test_joint_limits_stop_a_joint_of_a_welded_vehicle():
    uvms = models.uvms("bluerov2_heavy_alpha5")
    q0 = uvms.neutral()
    sim = Simulator(uvms, dt=0.01, q0=q0, contacts=[Weld("vehicle")])
    tau = np.zeros(uvms.nv)
    tau[6:] = uvms.nonlinear_effects(q0, np.zeros(uvms.nv))[6:]
    tau[9] += 0.5  # the last joint driven to its upper limit
    for _ in range(300):
        sim.step(tau)
    upper = uvms.joint_upper_limits[3]
    assert [(e.joint, e.side) for e in sim.events][:1] == [("alpha_axis_b", "upper")]
    assert sim.q[10] <= upper + 1e-12
    assert np.abs(uvms.difference(q0, sim.q)[:6]).max() < 1e-9  # the weld still holds


def test_the_recorded_forces_are_those_of_the_step_from_each_sample():
    uvms = models.uvms("bluerov2_heavy_alpha5", fluid=LIGHT, locked_joints=ARM)
    q0 = uvms.neutral()
    floor = [PlaneContact("vehicle", SKIDS, offset=q0[2] - 0.15 - 0.005, mu=0.5)]
    sim = Simulator(uvms, dt=0.005, q0=q0, record_every=4, contacts=floor)
    for _ in range(40):
        sim.step()
    traj = sim.trajectory()
    touched = np.flatnonzero(traj.constraint_forces["0"][:, :, 2].sum(axis=1) > 0)
    assert touched.size > 3 and touched[0] > 0
    for k in (touched[0], touched[-1], len(traj) - 1):  # the impact, at rest, the end
        again = Simulator(uvms, dt=0.005, q0=traj.q[k], v0=traj.v[k], contacts=floor)
        again.step()
        first = again.trajectory()
        # the four skids' split is indeterminate (the run's step starts its solver from
        # the last step's impulse, this one from zero): their resultant is the step's
        ours, recorded = first.constraint_forces["0"][0], traj.constraint_forces["0"][k]
        np.testing.assert_array_equal(ours == 0.0, recorded == 0.0)
        np.testing.assert_allclose(ours.sum(axis=0), recorded.sum(axis=0), atol=1e-4)
        np.testing.assert_allclose(first.a[0], traj.a[k], rtol=1e-6, atol=1e-5)


def test_reset_binds_the_constraints_at_the_new_initial_state():
    uvms = models.uvms("bluerov2_heavy_alpha5", fluid=Fluid(current=(0.3, 0.0, 0.0)))
    sim = Simulator(uvms, dt=0.01, contacts=[Weld("vehicle")])
    q1 = uvms.neutral()
    q1[:3] = [1.0, -2.0, -3.0]
    sim.reset(q0=q1)
    hold = np.r_[np.zeros(6), uvms.nonlinear_effects(q1, np.zeros(uvms.nv))[6:]]
    for _ in range(50):
        sim.step(hold)
    # held where it was reset to, not pulled back to where it was built
    np.testing.assert_allclose(sim.q[:3], q1[:3], atol=1e-12)
