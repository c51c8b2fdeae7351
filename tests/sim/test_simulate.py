"""The simulation engine: integrators, prescribed motion, trajectories, failures."""


import numpy as np
import pytest

from uvms_pin import Fluid, HydroOptions, SimulationError
from uvms_pin.sim import QuinticWaypoints, SimulationInterrupted, Trajectory, simulate
from uvms_pin.sim.replay import model_for_trajectory

import models

IDEAL = HydroOptions(drag=False, buoyancy=False, gravity=False, current=False)
V0 = np.array([0.3, 0.1, -0.2, 0.5, -0.3, 0.4, 1.0, -0.5, 0.7, 2.0])


@pytest.fixture(scope="module")
def ideal():
    return models.uvms(hydro=IDEAL)


def test_rk4_is_fourth_order(ideal):
    q0 = ideal.neutral()
    ref = simulate(ideal, q0, V0, 1.0, dt=1 / 640, output_dt=1.0, joint_limits="ignore")
    errors = []
    for dt in (1 / 20, 1 / 40, 1 / 80):
        tr = simulate(ideal, q0, V0, 1.0, dt=dt, output_dt=1.0, joint_limits="ignore")
        errors.append(np.abs(ideal.difference(tr.q[-1], ref.q[-1])).max())
    rates = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    assert np.all(rates > 3.6), rates


def test_rk4_and_adaptive_agree_and_quaternion_stays_unit(ideal):
    q0 = ideal.neutral()
    rk4 = simulate(ideal, q0, V0, 2.0, dt=0.0025, output_dt=0.25, joint_limits="ignore")
    adaptive = simulate(ideal, q0, V0, 2.0, method="adaptive", rtol=1e-10, atol=1e-12,
                        dt=0.1, output_dt=0.25)
    np.testing.assert_allclose(rk4.t, adaptive.t)
    for qa, qb in zip(rk4.q, adaptive.q):
        assert np.abs(ideal.difference(qa, qb)).max() < 1e-7
    np.testing.assert_allclose(rk4.v, adaptive.v, atol=1e-7)
    for tr in (rk4, adaptive):
        np.testing.assert_allclose(np.linalg.norm(tr.q[:, 3:7], axis=1), 1.0, atol=1e-14)


def test_adaptive_recenters_its_chart_for_large_rotations(ideal):
    spin = np.zeros(ideal.nv)
    spin[5] = 3.0  # 3 rad/s yaw: the chart limit of 0.5 rad is crossed many times
    tr = simulate(ideal, ideal.neutral(), spin, 3.0, method="adaptive", dt=0.05, output_dt=0.5)
    rk4 = simulate(ideal, ideal.neutral(), spin, 3.0, dt=0.002, output_dt=0.5,
                   joint_limits="ignore")
    assert np.abs(ideal.difference(tr.q[-1], rk4.q[-1])).max() < 1e-6


@pytest.mark.slow
def test_prescribed_motion_is_followed_exactly_and_matches_torque_driven_run():
    uvms = models.uvms(fluid=Fluid(current=(0.2, 0.0, 0.0)))
    motion = QuinticWaypoints.back_and_forth([0.5, 0.8, 0.6, 1.2], start=0.2, move_time=0.8)
    q0 = uvms.neutral()
    prescribed = simulate(uvms, q0, None, 2.0, motion=motion, dt=0.002, output_dt=0.1)
    for t, q, v in zip(prescribed.t, prescribed.q, prescribed.v):
        np.testing.assert_array_equal(q[7:], motion.positions(t))
        np.testing.assert_array_equal(v[6:], motion.velocities(t))

    def feedforward(t, q, v):
        """Joint torques from the partial dynamics: the arm then follows the motion."""
        sol = uvms.prescribed_joint_dynamics(q, v, motion.accelerations(t))
        return sol.tau

    # A controller is sampled once per control period and held (issue 16), so the
    # open-loop feedforward reproduces the prescribed run to first order in the
    # period, not to round-off as the per-stage torque law of before did: the error
    # halves with the period.
    errors = []
    for dt in (0.002, 0.001):
        reference = simulate(uvms, q0, None, 2.0, motion=motion, dt=dt, output_dt=0.1)
        driven = simulate(uvms, q0, None, 2.0, controller=feedforward, dt=dt, output_dt=0.1)
        errors.append(max(np.abs(uvms.difference(qa, qb)).max()
                          for qa, qb in zip(driven.q, reference.q)))
    assert 1.7 < errors[0] / errors[1] < 2.3, errors
    assert np.abs(prescribed.q[-1, :3] - q0[:3]).max() > 1e-4  # the vehicle did move


def test_trajectory_contents_and_file_round_trip(tmp_path):
    uvms = models.uvms()
    motion = QuinticWaypoints.back_and_forth([0.3, 0.3, 0.3, 0.3], start=0.0, move_time=0.3)
    tr = simulate(uvms, uvms.neutral(), None, 0.5, motion=motion, dt=0.01, output_dt=0.05)
    assert len(tr) == 11
    np.testing.assert_allclose(tr.t, np.linspace(0, 0.5, 11))
    assert set(tr.forces) == {"added_mass", "drag", "buoyancy", "gravity", "total"}
    # the recorded accelerations and forces close the equation of motion
    for k in (0, 5, 10):
        M, h = uvms.mass_matrix_and_bias(tr.q[k], tr.v[k])
        np.testing.assert_allclose(M @ tr.a[k] + h, tr.tau[k], rtol=1e-9, atol=1e-9)
    assert tr.euler_zyx.shape == (11, 3)
    assert tr.joint_names == uvms.joint_names
    path = tr.save(tmp_path / "run.npz")
    back = Trajectory.load(path)
    np.testing.assert_array_equal(back.q, tr.q)
    np.testing.assert_array_equal(back.forces["drag"], tr.forces["drag"])
    assert back.meta["joint_names"] == list(uvms.joint_names)
    rebuilt = model_for_trajectory(back)
    np.testing.assert_allclose(rebuilt.mass_matrix(tr.q[3]), uvms.mass_matrix(tr.q[3]))


def test_loading_a_non_trajectory_is_a_clear_error(tmp_path):
    from uvms_pin.sim import TrajectoryFileError

    bad = tmp_path / "x.npz"
    np.savez(bad, a=np.zeros(3))
    with pytest.raises(TrajectoryFileError, match="no trajectory metadata"):
        Trajectory.load(bad)
    with pytest.raises(TrajectoryFileError, match="no trajectory file"):
        Trajectory.load(tmp_path / "missing.npz")


def test_diverging_run_stops_with_time_state_and_partial_trajectory():
    uvms = models.uvms(hydro=IDEAL)
    arm_at_rest = QuinticWaypoints([0.0, 1.0], np.zeros((2, 4)))

    def runaway(t, q, v):
        return [100.0 * np.exp(2.0 * t), 0, 0, 0, 0, 0]  # a thruster that blows up

    with pytest.raises(SimulationError, match=r"diverged at t = .* s .*speed.*max_speed") as info:
        simulate(uvms, uvms.neutral(), None, 5.0, motion=arm_at_rest, thrust=runaway, dt=0.01,
                 output_dt=0.1, max_speed=50.0)
    err = info.value
    assert 0.0 < err.time < 5.0
    assert isinstance(err.trajectory, Trajectory)
    assert len(err.trajectory) > 1
    assert err.trajectory.t[-1] <= err.time


def test_nan_from_a_controller_is_caught():
    uvms = models.uvms(hydro=IDEAL)

    def broken(t, q, v):
        return np.full(uvms.nv, np.nan if t > 0.05 else 0.0)

    with pytest.raises(SimulationError, match=r"failed at t = .*non-finite"):
        simulate(uvms, uvms.neutral(), None, 1.0, controller=broken, dt=0.01)


def test_interrupt_keeps_what_was_computed():
    uvms = models.uvms(hydro=IDEAL)

    def interrupt(t, q, v):
        if t > 0.3:
            raise KeyboardInterrupt
        return np.zeros(uvms.nv)

    with pytest.raises(SimulationInterrupted) as info:
        simulate(uvms, uvms.neutral(), V0, 1.0, controller=interrupt, dt=0.01, output_dt=0.1)
    assert info.value.trajectory.t[-1] == pytest.approx(0.3)


def test_bad_arguments():
    uvms = models.uvms(hydro=IDEAL)
    with pytest.raises(SimulationError, match="duration"):
        simulate(uvms, uvms.neutral(), None, -1.0)
    with pytest.raises(SimulationError, match="method"):
        simulate(uvms, uvms.neutral(), None, 1.0, method="euler")
    motion = QuinticWaypoints([0, 1], [[0] * 4, [0.1] * 4])
    with pytest.raises(SimulationError, match="not both"):
        simulate(uvms, uvms.neutral(), None, 1.0, motion=motion,
                 controller=lambda t, q, v: np.zeros(10))


def test_quintic_waypoints_are_smooth_and_rest_to_rest():
    m = QuinticWaypoints([0.0, 1.0, 3.0], [[0.0, 1.0], [1.0, -1.0], [0.5, 0.0]])
    for t in (0.0, 1.0, 3.0):
        np.testing.assert_allclose(m.velocities(t), 0.0, atol=1e-15)
        np.testing.assert_allclose(m.accelerations(t), 0.0, atol=1e-12)
    # derivatives by finite differences
    for t in np.linspace(0.05, 2.95, 17):
        eps = 1e-6
        np.testing.assert_allclose((m.positions(t + eps) - m.positions(t - eps)) / (2 * eps),
                                   m.velocities(t), rtol=1e-6, atol=1e-7)
        np.testing.assert_allclose((m.velocities(t + eps) - m.velocities(t - eps)) / (2 * eps),
                                   m.accelerations(t), rtol=1e-5, atol=1e-5)


def test_quintic_waypoints_duration_and_trajectory_accessors(bundled):
    from uvms_pin.sim import QuinticWaypoints, simulate

    amplitude = 0.1 * np.ones(bundled.nv - 6)
    motion = QuinticWaypoints.back_and_forth(amplitude, center=np.zeros(bundled.nv - 6),
                                             start=0.2, move_time=0.3, repeats=1)
    assert motion.duration == pytest.approx(0.2 + 3 * 0.3)
    np.testing.assert_allclose(motion.positions(motion.duration), 0.0, atol=1e-12)
    tr = simulate(bundled, bundled.neutral(), None, 0.2, dt=0.01, output_dt=0.1)
    np.testing.assert_array_equal(tr.position_W, tr.q[:, :3])
    np.testing.assert_array_equal(tr.joint_velocities, tr.v[:, 6:])
