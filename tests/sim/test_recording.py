"""The array recording of simulate equals the per-sample record it replaced, field by field.

The old way (kept here as the specification): the compiled loop stopped at every sample
instant and ``Drive.sample`` (``record``, ``uvms_pin/sim/drive.py``) computed the sample by
single calls (``forward_dynamics`` / ``prescribed_joint_dynamics``, ``hydro_generalized_forces``,
``kinetic_energy``, ``potential_energy``). The new way keeps the states of the sample
instants in the compiled loop and computes their quantities in one compiled batch
(``uvms_pin/sim/recording.py``, ``native/src/record.hpp``).
"""

import math

import numpy as np
import pytest

from uvms_pin import Fluid, HydroOptions, SimulationError
from uvms_pin.dynamics.options import TERMS
from uvms_pin.errors import StateError
from uvms_pin.sim import QuinticWaypoints, SampledJointMotion, Trajectory, simulate
from uvms_pin.sim.drive import Drive
from uvms_pin.sim.loops.limits import StepLimits
from uvms_pin.sim.recording import SampleRecorder

import models
from helpers import random_state

CURRENT = Fluid(current=(0.4, -0.2, 0.1))
RELATIVE = 1e-12


@pytest.fixture(scope="module", params=["uvms_five_function", "bluerov2_heavy_alpha5"])
def uvms(request):
    return models.uvms(request.param, fluid=CURRENT)


def _motion(uvms, sampled=False):
    n = uvms.nv - 6
    target = np.linspace(0.5, -0.4, n)
    lower, upper = uvms.joint_lower_limits, uvms.joint_upper_limits
    target = np.clip(target, np.where(np.isfinite(lower), lower, -1.0) + 0.05,
                     np.where(np.isfinite(upper), upper, 1.0) - 0.05)
    motion = QuinticWaypoints.back_and_forth(target, start=0.05, move_time=0.25)
    if not sampled:
        return motion
    times = np.linspace(0.0, 0.7, 15)
    return SampledJointMotion(times, np.array([motion.positions(t) for t in times]))


def _v0(uvms):
    return np.linspace(-0.4, 0.6, uvms.nv) * np.r_[np.ones(6), 3.0 * np.ones(uvms.nv - 6)]


def _old_way(uvms, q0, v0, duration, *, dt, output_dt, thrust=None, motion=None,
             joint_torques=None, joint_limits="ignore", max_speed=1e3):
    """simulate's compiled path before the array recording: one record per sample."""
    run = Drive(uvms, None, thrust, motion, max_speed, joint_torques)
    every = max(1, round(output_dt / dt))
    n_steps = max(1, math.ceil(duration / dt - 1e-9))
    h = duration / n_steps
    limits = StepLimits(uvms, joint_limits, h)
    plan = run.compiled_plan()
    assert plan is not None
    q = uvms.check_configuration(q0)
    v = np.asarray(v0, dtype=float).copy()
    q, v = run.constrain(0.0, q, v)
    run.record(0.0, q, v)
    k = 0
    error = None
    try:
        while k < n_steps:
            stop = min(n_steps, (k // every + 1) * every)
            q, v = q.copy(), v.copy()
            status, done = uvms.core.rk4_run(q, v, k, h, stop - k, *plan, max_speed,
                                              **limits.arguments(stop - k))
            limits.note(k, done, status, q)
            assert status == 0  # these runs need no Python step
            k += done
            run.record(k * h, q, v)
    except SimulationError as exc:
        error = exc
    return Trajectory.from_samples(run.samples, {}, (*TERMS, "total")), limits.json, error


def _assert_same(new, old):
    """Every field within 1e-12 of its largest entry (relative), t exactly."""
    assert len(new) == len(old) > 1
    np.testing.assert_array_equal(new.t, old.t)
    fields = {name: (getattr(new, name), getattr(old, name))
              for name in ("q", "v", "a", "tau", "kinetic_energy", "potential_energy")}
    assert set(new.forces) == set(old.forces) == {*TERMS, "total"}
    fields.update({f"force {t}": (new.forces[t], old.forces[t]) for t in old.forces})
    for name, (x, y) in fields.items():
        scale = max(float(np.abs(y).max()), 1e-300)
        err = float(np.abs(x - y).max())
        assert err <= RELATIVE * scale, f"{name}: {err:.3g} off, scale {scale:.3g}"


DRIVES = {
    "free": {},
    "thrust and joint torques": {"thrust": np.array([40.0, -10.0, 25.0, 3.0, -2.0, 1.0]),
                                 "joint_torques": "small"},
    "motion": {"motion": "quintic"},
    "motion and thrust": {"motion": "quintic",
                          "thrust": np.array([30.0, 5.0, -20.0, 1.0, 2.0, -1.5])},
    "sampled motion": {"motion": "sampled"},
    "joint stops": {"joint_limits": "stop", "thrust": np.array([0.0, 0.0, 0.0, 0.0, 0.0, 9.0])},
}


def _drive(uvms, name):
    drive = dict(DRIVES[name])
    drive.setdefault("joint_limits", "ignore")  # as the per-sample record below
    if drive.get("motion"):
        drive["motion"] = _motion(uvms, sampled=drive["motion"] == "sampled")
    if drive.get("joint_torques") == "small":
        drive["joint_torques"] = np.linspace(0.03, -0.02, uvms.nv - 6)  # the light jaw
    return drive


@pytest.mark.parametrize("name", DRIVES)
@pytest.mark.parametrize("output_dt", [0.004, 0.012])
def test_recorded_every_field_equals_the_per_sample_record(uvms, name, output_dt):
    drive = _drive(uvms, name)
    v0 = _v0(uvms)
    if name == "joint stops":
        v0[6:] = 6.0 * np.sign(np.linspace(1.0, -1.0, uvms.nv - 6) + 0.1)  # thrown at stops
    new = simulate(uvms, uvms.neutral(), v0, 0.6, dt=0.004, output_dt=output_dt, **drive)
    old, events, error = _old_way(uvms, uvms.neutral(), v0, 0.6, dt=0.004,
                                  output_dt=output_dt, **drive)
    assert error is None
    _assert_same(new, old)
    # the same compiled calls at the same states: the state, a and the forces bit for bit
    for name in ("q", "v", "a"):
        np.testing.assert_array_equal(getattr(new, name), getattr(old, name), err_msg=name)
    for term in old.forces:
        np.testing.assert_array_equal(new.forces[term], old.forces[term], err_msg=term)
    assert new.meta["joint_limit_events"] == events
    if name == "joint stops":
        assert events  # the stops were hit
    assert np.abs(new.v).max() > 0.1 and np.abs(new.forces["drag"]).max() > 0.1


def test_every_term_off_and_on_in_turn(uvms):
    """Each term alone (and none): the batch's flags follow the options, energies too."""
    for hydro in (HydroOptions(added_mass=False, drag=False, buoyancy=False, gravity=False),
                  HydroOptions(drag=False, buoyancy=False, gravity=False),
                  HydroOptions(added_mass=False, buoyancy=False, gravity=False),
                  HydroOptions(added_mass=False, drag=False, gravity=False),
                  HydroOptions(added_mass=False, drag=False, buoyancy=False)):
        system = uvms.with_options(hydro=hydro)
        new = simulate(system, system.neutral(), _v0(system), 0.1, dt=0.005)
        old, _, _ = _old_way(system, system.neutral(), _v0(system), 0.1, dt=0.005,
                             output_dt=0.005)
        _assert_same(new, old)


def test_a_joint_limit_error_keeps_the_samples_before_it(uvms):
    """joint_limits="error": the partial trajectory is the old record's, up to the stop."""
    v0 = _v0(uvms)
    v0[6:] = 8.0
    with pytest.raises(SimulationError, match="limit") as info:
        simulate(uvms, uvms.neutral(), v0, 1.0, dt=0.004, joint_limits="error")
    old, events, error = _old_way(uvms, uvms.neutral(), v0, 1.0, dt=0.004, output_dt=0.004,
                                  joint_limits="error")
    assert error is not None and str(error) in str(info.value)
    _assert_same(info.value.trajectory, old)
    assert info.value.trajectory.meta["joint_limit_events"] == events != []


def test_the_compiled_path_makes_no_single_call_record(uvms, monkeypatch):
    """The samples of a compiled run come from the batch, not from Drive.sample."""
    calls = []
    sample = Drive.sample
    monkeypatch.setattr(Drive, "sample", lambda self, t, q, v: calls.append(t) or
                        sample(self, t, q, v))
    simulate(uvms, uvms.neutral(), _v0(uvms), 0.2, dt=0.005, motion=_motion(uvms))
    assert calls == []
    simulate(uvms, uvms.neutral(), _v0(uvms), 0.02, dt=0.005, thrust=lambda t, q, v: np.zeros(6))
    assert len(calls) == 5  # the Python loop (a thrust law) records sample by sample


def _single_calls(uvms, q, v, tau):
    a = uvms.forward_dynamics(q, v, tau)
    return a, uvms.hydro_generalized_forces(q, v, a), uvms.kinetic_energy(q, v), \
        uvms.potential_energy(q)


def test_batch_equals_single_calls_at_random_states_on_any_threads(uvms):
    rng = np.random.default_rng(7)
    states = [random_state(uvms, rng, speed=2.0) for _ in range(12)]
    Q = np.array([s[0] for s in states])
    V = np.array([s[1] for s in states])
    TAU = rng.normal(scale=20.0, size=V.shape)
    T = np.arange(len(Q)) * 0.1
    out = {}
    for threads in (1, 2):
        recorder = SampleRecorder(uvms, lambda *args: pytest.fail("no fallback"),
                                  threads=threads)
        recorder.add(T, Q, V, TAU)
        out[threads] = recorder.arrays()
    for key in out[1]:
        np.testing.assert_array_equal(out[1][key], out[2][key])
    got = out[1]
    for k in range(len(Q)):
        a, forces, kinetic, potential = _single_calls(uvms, Q[k], V[k], TAU[k])
        np.testing.assert_array_equal(got["a"][k], a)  # the same ABA
        np.testing.assert_array_equal(got["tau"][k], TAU[k])
        for term in (*TERMS, "total"):
            np.testing.assert_array_equal(got[term][k], forces[term])  # the same RNEA
        assert got["kinetic_energy"][k] == pytest.approx(kinetic, rel=RELATIVE, abs=0)
        scale = uvms.fluid.g * uvms.total_mass * (1.0 + np.abs(Q[k, :3]).max())
        assert abs(got["potential_energy"][k] - potential) <= RELATIVE * scale


def test_known_accelerations_are_used_as_given(uvms):
    rng = np.random.default_rng(3)
    q, v, _ = random_state(uvms, rng)
    a = rng.normal(size=uvms.nv)
    recorder = SampleRecorder(uvms, lambda *args: pytest.fail("no fallback"))
    recorder.add(np.zeros(1), q[None], v[None], np.zeros((1, uvms.nv)), a[None],
                 np.ones(1, dtype=np.int8))
    got = recorder.arrays()
    np.testing.assert_array_equal(got["a"][0], a)
    np.testing.assert_array_equal(got["added_mass"][0],
                                  uvms.hydro_generalized_forces(q, v, a)["added_mass"])


def test_refused_rows_go_through_the_single_calls(uvms):
    """A quaternion 1e-10 off unit (the core refuses it; the API normalizes it)."""
    rng = np.random.default_rng(5)
    q, v, _ = random_state(uvms, rng)
    q_off = q.copy()
    q_off[3:7] *= 1.0 + 1e-10
    Q = np.array([q, q_off])
    V = np.array([v, v])
    run = Drive(uvms, None, None, None, 1e3)
    used = []
    recorder = SampleRecorder(uvms, lambda t, q, v, tau: used.append(t) or run.sample(t, q, v))
    recorder.add(np.array([0.0, 0.5]), Q, V, np.zeros((2, uvms.nv)))
    got = recorder.arrays()
    assert used == [0.5]
    expected = run.sample(0.5, q_off, v)
    np.testing.assert_array_equal(got["q"][1], q_off)  # stored as given, as before
    np.testing.assert_array_equal(got["a"][1], expected["a"])
    assert got["potential_energy"][1] == expected["potential_energy"]


def test_a_failing_row_raises_and_keeps_the_rows_before_it(uvms):
    rng = np.random.default_rng(9)
    Q = np.array([random_state(uvms, rng)[0] for _ in range(3)])
    V = np.zeros((3, uvms.nv))
    V[2, 0] = 1e200  # drag of this speed overflows
    run = Drive(uvms, None, None, None, math.inf)
    recorder = SampleRecorder(uvms, lambda t, q, v, tau: run.sample(t, q, v))
    with pytest.raises(StateError, match="too large"):
        recorder.add(np.array([0.0, 0.1, 0.2]), Q, V, np.zeros((3, uvms.nv)))
    assert len(recorder) == 2
    np.testing.assert_array_equal(recorder.arrays()["q"], Q[:2])


def test_the_simulators_trajectory_equals_its_single_call_records(uvms):
    """A controller's run: the records' batch equals the per-record single calls."""
    from uvms_pin.sim import Simulator
    from uvms_pin.sim.simulator import _sample

    sim = Simulator(uvms, dt=0.004, control_dt=0.02, v0=_v0(uvms), actuation="generalized")
    for k in range(15):
        sim.step(np.r_[20.0 * np.sin(k), -5.0, 10.0, 0.0, 1.0, -1.0,
                       0.01 * np.ones(uvms.nv - 6)])
    new = sim.trajectory()
    fallback = _sample(uvms)
    samples = [fallback(float(t), q, v, tau) for t, q, v, tau in
               zip(new.t, new.q, new.v, new.tau)]
    old = Trajectory.from_samples(samples, {}, (*TERMS, "total"))
    _assert_same(new, old)
    np.testing.assert_array_equal(new.a, old.a)


def test_arrays_of_other_shapes_are_refused_by_name(uvms):
    recorder = SampleRecorder(uvms, lambda *args: pytest.fail("no fallback"))
    q, v = uvms.neutral()[None], np.zeros((1, uvms.nv))
    with pytest.raises(StateError, match=r"Q must have shape \(1, "):
        recorder.add(np.zeros(1), q[:, :-1], v, v)
    with pytest.raises(StateError, match=r"TAU must have shape"):
        recorder.add(np.zeros(1), q, v, np.zeros((2, uvms.nv)))
    with pytest.raises(StateError, match=r"known must have shape \(1,\)"):
        recorder.add(np.zeros(1), q, v, v, v, np.zeros(2, dtype=np.int8))
    with pytest.raises(StateError, match=r"T must have shape \(N,\)"):
        recorder.add(np.zeros((1, 1)), q, v, v)
    assert len(recorder) == 0
    recorder.add([0.0], q.tolist(), v.tolist(), [[0.0] * uvms.nv])  # lists are converted
    assert len(recorder) == 1 and recorder.arrays()["a"].shape == (1, uvms.nv)
