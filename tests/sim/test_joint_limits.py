"""Joint limits: the inelastic stop (spec and compiled), the modes, the events."""

import numpy as np
import pytest

from uvms_pin import HydroOptions, native
from uvms_pin.sim import JointLimitError, Simulator, Trajectory, simulate
from uvms_pin.sim.drive import Drive
from uvms_pin.sim.joint_limits import limit_arrays, stop_at_limits
from uvms_pin.sim.simulate import trajectory_meta

import models

IDEAL = HydroOptions(drag=False, buoyancy=False, gravity=False, current=False)


@pytest.fixture(scope="module")
def uvms():
    return models.uvms()


def _beyond(uvms, rng):
    """A state with joints 0 and 2 beyond their limits and moving outward."""
    q = uvms.neutral()
    q[3:7] = rng.normal(size=4)
    q[3:7] /= np.linalg.norm(q[3:7])
    lower, upper = limit_arrays(uvms.joint_lower_limits, uvms.joint_upper_limits)
    q[7:] = rng.uniform(0.5 * lower, 0.5 * upper)
    q[7] = upper[0] + 0.01
    q[9] = lower[2] - 0.02
    v = rng.normal(size=uvms.nv)
    v[6], v[8] = 0.8, -0.5
    return q, v, lower, upper


def test_stop_removes_outward_speed_keeps_free_momentum_and_loses_energy(uvms):
    rng = np.random.default_rng(3)
    q, v, lower, upper = _beyond(uvms, rng)
    clamped = q.copy()
    clamped[7:] = np.clip(q[7:], lower, upper)
    M = uvms.mass_matrix(clamped)
    q1, v1, events = stop_at_limits(q, v, M, lower, upper)
    np.testing.assert_array_equal(q1[7:], clamped[7:])
    assert events.tolist() == [1, 0, -1, 0]
    assert v1[6] == 0.0 and v1[8] == 0.0
    # momentum along every free direction is kept: M (v1 - v) lies in the span of e_6, e_8
    dp = M @ (v1 - v)
    free = np.setdiff1d(np.arange(uvms.nv), [6, 8])
    np.testing.assert_allclose(dp[free], 0.0, atol=1e-12 * np.abs(M @ v).max())
    assert 0.5 * v1 @ M @ v1 < 0.5 * v @ M @ v
    # the vehicle did take up some of the joints' momentum
    assert np.abs(v1[:6] - v[:6]).max() > 1e-3


def test_a_joint_moving_inward_from_its_limit_is_left_alone(uvms):
    q, v, lower, upper = _beyond(uvms, np.random.default_rng(4))
    v[6], v[8] = -0.8, 0.5  # back into the range
    q1, v1, _ = stop_at_limits(q, v, uvms.mass_matrix(q), lower, upper)
    np.testing.assert_array_equal(v1, v)
    assert q1[7] == upper[0] and q1[9] == lower[2]


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_compiled_stop_equals_the_python_specification(uvms, seed):
    q, v, lower, upper = _beyond(uvms, np.random.default_rng(seed))
    clamped = q.copy()
    clamped[7:] = np.clip(q[7:], lower, upper)
    q_ref, v_ref, ev_ref = stop_at_limits(q, v, uvms.mass_matrix(clamped), lower, upper)
    qc, vc = q.copy(), v.copy()
    events = np.zeros(uvms.nv - 6, dtype=np.int8)
    status = uvms.core.core.joint_limit_stop(qc, vc, lower, upper, events)
    assert status == native.OK
    np.testing.assert_array_equal(events, ev_ref)
    np.testing.assert_array_equal(qc, q_ref)
    np.testing.assert_allclose(vc, v_ref, rtol=0, atol=1e-12)


def test_uncompensated_shoulder_stays_within_its_limit():
    """The issue's case: from 0.3 rad the shoulder fell to -1.5 rad (limit -1.047)."""
    uvms = models.uvms()
    q0 = uvms.neutral()
    q0[7] = 0.3
    v0 = np.zeros(uvms.nv)
    v0[6] = -3.0  # thrown towards its lower limit
    sim = Simulator(uvms, dt=0.002, control_dt=0.02, q0=q0, v0=v0)
    for _ in range(100):
        sim.step()
    tr = sim.trajectory()
    lower, upper = uvms.joint_lower_limits, uvms.joint_upper_limits
    assert np.all(tr.q[:, 7:] >= lower - 1e-12) and np.all(tr.q[:, 7:] <= upper + 1e-12)
    assert ("shoulder_rotate", "lower") in [(j, s) for j, s, _ in tr.joint_limit_events]
    ignored = simulate(uvms, q0, v0, 2.0, dt=0.002, output_dt=0.02, joint_limits="ignore")
    assert ignored.q[:, 7].min() < lower[0] - 0.02  # what happened without the stop


def test_compiled_loop_and_python_steps_agree_through_stops(monkeypatch):
    """The Python step (refused compiled steps) applies the same stop."""
    uvms = models.uvms(hydro=IDEAL)
    v0 = np.array([0.3, 0.1, -0.2, 0.5, -0.3, 0.4, 1.0, -0.5, 0.7, 2.0])
    kwargs = {"dt": 0.004, "output_dt": 0.04, "joint_limits": "stop"}
    compiled_run = simulate(uvms, uvms.neutral(), v0, 1.2, **kwargs)
    monkeypatch.setattr(Drive, "compiled_plan", lambda self: None)
    python_run = simulate(uvms, uvms.neutral(), v0, 1.2, **kwargs)
    assert compiled_run.joint_limit_events  # the run did hit limits
    assert compiled_run.joint_limit_events == python_run.joint_limit_events
    np.testing.assert_allclose(compiled_run.q, python_run.q, rtol=0, atol=1e-10)
    np.testing.assert_allclose(compiled_run.v, python_run.v, rtol=0, atol=1e-9)


def test_error_mode_names_joint_value_limit_and_time():
    uvms = models.uvms()
    v0 = np.zeros(uvms.nv)
    v0[8] = 4.0
    sim = Simulator(uvms, dt=0.002, control_dt=0.01, v0=v0, joint_limits="error")
    with pytest.raises(JointLimitError, match=r"joint 'elbow_rotate' reached 1\.1\d* beyond "
                                              r"its upper limit 1\.1781 at t = 0\.\d+ s"):
        for _ in range(100):
            sim.step()


def test_events_are_saved_and_old_files_still_load(tmp_path, uvms):
    v0 = np.zeros(uvms.nv)
    v0[8] = 4.0
    sim = Simulator(uvms, dt=0.002, control_dt=0.01, v0=v0)
    for _ in range(50):
        sim.step()
    tr = sim.trajectory()
    assert tr.joint_limit_events[0][:2] == ("elbow_rotate", "upper")
    back = Trajectory.load(tr.save(tmp_path / "run.npz"))
    assert back.joint_limit_events == tr.joint_limit_events
    # a file written before joint limits existed: no entry, no events
    old = Trajectory(tr.t, tr.q, tr.v, tr.a, tr.tau, tr.forces, tr.kinetic_energy,
                     tr.potential_energy, trajectory_meta(uvms, method="rk4", dt=0.002,
                                                          notes={}))
    assert Trajectory.load(old.save(tmp_path / "old.npz")).joint_limit_events == []


def test_bad_modes_are_refused(uvms):
    from uvms_pin import SimulationError

    with pytest.raises(SimulationError, match="joint_limits must be one of"):
        Simulator(uvms, joint_limits="bounce")
    with pytest.raises(SimulationError, match="needs method='rk4'"):
        simulate(uvms, uvms.neutral(), None, 0.1, method="adaptive", joint_limits="stop")


def test_simulator_python_steps_equal_its_compiled_steps(monkeypatch):
    """Steps the compiled loop refuses run in Python with the same stop and events."""
    uvms = models.uvms(hydro=IDEAL)
    v0 = np.array([0.3, 0.1, -0.2, 0.5, -0.3, 0.4, 1.0, -0.5, 0.7, 2.0])

    def run():
        sim = Simulator(uvms, dt=0.004, control_dt=0.02, v0=v0)
        for _ in range(60):
            sim.step(np.linspace(-1.0, 1.0, uvms.nv))
        return sim

    compiled_sim = run()
    monkeypatch.setattr(uvms.core, "rk4_run",
                        lambda *args, **kwargs: (native.BAD_STATE, 0))
    python_sim = run()
    assert compiled_sim.events and compiled_sim.events == python_sim.events
    np.testing.assert_allclose(python_sim.q, compiled_sim.q, rtol=0, atol=1e-10)
    np.testing.assert_allclose(python_sim.v, compiled_sim.v, rtol=0, atol=1e-9)
