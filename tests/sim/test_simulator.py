"""Simulator.step: the zero-order hold, the callback contract, thruster actuation."""

import numpy as np
import pytest

from uvms_pin import SimulationError, StateError
from uvms_pin.control import allocate
from uvms_pin.sim import SensorReading, Simulator, simulate
from uvms_pin.sim.drive import Drive

import models


@pytest.fixture(scope="module")
def uvms():
    return models.uvms()


def test_controller_is_called_once_per_control_period_at_its_start(uvms):
    """The issue's count: 2 steps made 11 calls (every RK4 stage and every sample)."""
    calls = []

    def law(t, q, v):
        calls.append(t)
        return np.zeros(uvms.nv)

    simulate(uvms, uvms.neutral(), None, 0.01, controller=law, dt=0.005)
    assert calls == [0.0, 0.005]
    calls.clear()
    simulate(uvms, uvms.neutral(), None, 0.1, controller=law, dt=0.005, control_dt=0.025,
             output_dt=0.05)
    np.testing.assert_allclose(calls, [0.0, 0.025, 0.05, 0.075], atol=1e-15)


def test_a_four_argument_controller_gets_the_sensors(uvms):
    seen = []

    def law(t, q, v, sensors):
        seen.append(sensors)
        return np.zeros(uvms.nv)

    simulate(uvms, uvms.neutral(), None, 0.02, controller=law, dt=0.01)
    assert len(seen) == 2 and all(isinstance(s, SensorReading) for s in seen)
    np.testing.assert_array_equal(seen[1].joint_positions.shape, (4,))


def test_step_holds_u_over_the_period_like_the_compiled_loop(uvms):
    tau = np.linspace(-3.0, 3.0, uvms.nv)
    sim = Simulator(uvms, dt=0.004, control_dt=0.04, joint_limits="ignore")
    q, v = sim.step(tau)
    assert sim.t == pytest.approx(0.04)
    q_ref, v_ref = uvms.neutral(), np.zeros(uvms.nv)
    status, done = uvms.core.rk4_run(q_ref, v_ref, 0, 0.004, 10, tau, np.zeros(6),
                                      np.zeros(0), np.zeros((0, 4)), 1e3)
    assert (status, done) == (0, 10)
    np.testing.assert_array_equal(q, q_ref)
    np.testing.assert_array_equal(v, v_ref)
    tr = sim.trajectory()
    np.testing.assert_allclose(tr.t, [0.0, 0.04])
    np.testing.assert_array_equal(tr.tau[0], tau)
    sim.reset()
    assert sim.t == 0.0 and sim.events == []
    np.testing.assert_array_equal(sim.q, uvms.neutral())


def test_thruster_commands_drive_the_bundled_bluerov2():
    uvms = models.uvms("bluerov2_heavy_alpha5")
    assert Simulator(uvms).actuation == "generalized"  # the default, whatever the model
    sim = Simulator(uvms, dt=0.002, control_dt=0.02, actuation="thrusters")
    assert sim.n_controls == 8 + 4
    wrench = np.array([20.0, 0.0, 0.0, 0.0, 0.0, 0.0])  # surge
    sol = allocate(uvms, wrench)
    u = np.concatenate([sol.commands, np.zeros(4)])
    np.testing.assert_allclose(sim.generalized_force(u)[:6], wrench, atol=1e-6)
    for _ in range(25):
        sim.step(u)
    assert sim.v[0] > 0.05  # it moves forward
    with pytest.raises(StateError, match="u"):
        sim.step(np.zeros(uvms.nv))


def test_bad_arguments(uvms):
    with pytest.raises(SimulationError, match="whole multiple"):
        Simulator(uvms, dt=0.003, control_dt=0.01)
    with pytest.raises(SimulationError, match="integrator"):
        Simulator(uvms, integrator="euler")
    with pytest.raises(SimulationError, match="has no thrusters"):
        Simulator(uvms, actuation="thrusters")
    with pytest.raises(SimulationError, match="method='rk4'"):
        simulate(uvms, uvms.neutral(), None, 0.1, method="adaptive",
                 controller=lambda t, q, v: np.zeros(uvms.nv))


def test_simulators_and_allocation_in_threads_match_sequential_runs():
    from concurrent.futures import ThreadPoolExecutor

    uvms = models.uvms("bluerov2_heavy_alpha5")
    wrenches = [np.array([10.0 * k, -5.0, 3.0, 0.2, 0.1, -0.3 * k]) for k in range(8)]

    def drive(wrench):
        sim = Simulator(uvms, dt=0.004, control_dt=0.02, actuation="thrusters")
        for _ in range(10):
            sol = allocate(uvms, wrench)
            sim.step(np.concatenate([sol.commands, np.zeros(4)]))
        return sim.q

    sequential = [drive(w) for w in wrenches]
    with ThreadPoolExecutor(4) as pool:
        threaded = list(pool.map(drive, wrenches))
    for a, b in zip(sequential, threaded):
        np.testing.assert_array_equal(a, b)


def test_constant_joint_torques_stay_compiled_and_match_the_python_loop(uvms, monkeypatch):
    """A constant joint torque used to force the Python path (only thrust= was compiled)."""
    torques = np.array([0.5, -1.0, 0.3, 0.2])
    run = Drive(uvms, None, None, None, 1e3, torques)
    plan = run.compiled_plan()
    assert plan is not None
    np.testing.assert_array_equal(plan[0][6:], torques)
    compiled_run = simulate(uvms, uvms.neutral(), None, 0.4, dt=0.004, joint_torques=torques)
    np.testing.assert_array_equal(compiled_run.tau[:, 6:], np.tile(torques, (101, 1)))
    monkeypatch.setattr(Drive, "compiled_plan", lambda self: None)
    python_run = simulate(uvms, uvms.neutral(), None, 0.4, dt=0.004, joint_torques=torques)
    np.testing.assert_allclose(compiled_run.q, python_run.q, rtol=0, atol=1e-12)
    with pytest.raises(StateError, match="joint_torques"):
        simulate(uvms, uvms.neutral(), None, 0.1, joint_torques=[1.0, 2.0])
