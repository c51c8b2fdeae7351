"""SampledJointMotion: a C2 smoothing spline of measured joints, run in the compiled loop."""

import numpy as np
import pytest

from uvms_pin.sim import MotionError, SampledJointMotion, simulate
from uvms_pin.sim.drive import Drive
from uvms_pin.sim.sampled_motion import smoothing_parameter

import models


def _samples(rng, n=400, rate=54.0, noise=0.0):
    t = np.cumsum(rng.uniform(0.7, 1.3, n)) / rate
    y = np.stack([0.4 * np.sin(1.3 * t), 0.2 * np.cos(0.7 * t) + 0.1 * t,
                  -0.3 * np.sin(0.5 * t + 1), 0.25 * np.sin(2.0 * t)], axis=1)
    return t, y + noise * rng.standard_normal(y.shape)


def test_spline_is_c2_at_every_break(rng):
    t, y = _samples(rng, noise=0.002)
    motion = SampledJointMotion(t, y)
    c = motion.coefficients
    h = np.diff(motion.breaks)[:-1, None]
    # end of segment i equals start of segment i+1: position, velocity, acceleration
    pos_end = ((c[:-1, 0] * h + c[:-1, 1]) * h + c[:-1, 2]) * h + c[:-1, 3]
    vel_end = (3 * c[:-1, 0] * h + 2 * c[:-1, 1]) * h + c[:-1, 2]
    acc_end = 6 * c[:-1, 0] * h + 2 * c[:-1, 1]
    scale = np.abs(c).max()
    np.testing.assert_allclose(pos_end, c[1:, 3], atol=1e-9 * scale)
    np.testing.assert_allclose(vel_end, c[1:, 2], atol=1e-8 * scale)
    np.testing.assert_allclose(acc_end, 2 * c[1:, 1], atol=1e-7 * scale)


def test_smoothing_removes_encoder_noise_and_keeps_the_motion(rng):
    t, clean = _samples(rng)
    noisy = clean + 0.003 * rng.standard_normal(clean.shape)
    motion = SampledJointMotion(t, noisy, cutoff_hz=2.0)
    inner = slice(40, -40)
    fitted = np.array([motion.positions(ti) for ti in t[inner]])
    np.testing.assert_allclose(fitted, clean[inner], atol=2.5e-3)
    acc = np.array([motion.accelerations(ti) for ti in t[inner]])
    true_acc = np.stack([-0.4 * 1.69 * np.sin(1.3 * t), -0.2 * 0.49 * np.cos(0.7 * t),
                         0.3 * 0.25 * np.sin(0.5 * t + 1), -0.25 * 4 * np.sin(2.0 * t)],
                        axis=1)[inner]
    assert np.abs(acc - true_acc).max() < 0.3  # raw double differences: tens of rad/s^2
    raw = np.diff(noisy[:, 0], 2) / np.diff(t)[:-1] ** 2
    assert np.abs(raw).max() > 20.0


def test_cutoff_sets_the_half_gain_frequency():
    rate, f_c = 50.0, 2.0
    t = np.arange(0, 20, 1 / rate)
    gains = {}
    for f in (f_c / 4, f_c, 4 * f_c):
        motion = SampledJointMotion(t, np.sin(2 * np.pi * f * t), cutoff_hz=f_c)
        inner = (t > 5) & (t < 15)
        fitted = np.array([motion.positions(ti)[0] for ti in t[inner]])
        gains[f] = np.abs(fitted).max()
    assert gains[f_c / 4] == pytest.approx(1 / (1 + (1 / 4) ** 4), abs=0.01)
    assert gains[f_c] == pytest.approx(0.5, abs=0.05)
    assert gains[4 * f_c] < 0.01
    assert smoothing_parameter(0.02, 2.0) == pytest.approx(1 / (0.02 * (4 * np.pi) ** 4))


def test_offsets_column_map_and_rest_outside(rng):
    t, y = _samples(rng, n=50)
    cols = {"a": y[:, 0], "b": y[:, 1], "c": y[:, 2], "d": y[:, 3]}
    jmap = {"j1": ("c", 1.0), "j2": ("a", 0.0)}
    motion = SampledJointMotion.from_columns(t, cols, jmap, ["j1", "j2"], cutoff_hz=None)
    np.testing.assert_allclose(motion.positions(t[10]), [y[10, 2] + 1.0, y[10, 0]],
                               atol=1e-12)
    np.testing.assert_array_equal(motion.velocities(t[0] - 1), [0, 0])
    np.testing.assert_allclose(motion.positions(t[-1] + 1), [y[-1, 2] + 1.0, y[-1, 0]],
                               atol=1e-12)
    with pytest.raises(MotionError, match="joint 'j3' has no column"):
        SampledJointMotion.from_columns(t, cols, jmap, ["j1", "j3"])
    with pytest.raises(MotionError, match="column 'zz'"):
        SampledJointMotion.from_columns(t, cols, {"j1": ("zz", 0.0)}, ["j1"])


@pytest.mark.parametrize("times, positions, kwargs, match", [
    ([0, 1, 1, 2, 3], np.zeros(5), {}, "row 2"),
    ([0, 1, 2], np.zeros(3), {}, "at least 4"),
    ([0, 1, 2, 3], [0, np.nan, 0, 0], {}, "row 1, column 0"),
    ([0, 1, 2, 3], np.zeros((4, 2)), {"offsets": [1.0]}, "offsets"),
    ([0, 1, 2, 3], np.zeros(4), {"cutoff_hz": -1.0}, "cutoff_hz"),
    ([0, 1, 2, 3], np.zeros(3), {}, "shape"),
])
def test_bad_input_is_refused(times, positions, kwargs, match):
    with pytest.raises(MotionError, match=match):
        SampledJointMotion(times, positions, **kwargs)


def test_compiled_loop_runs_a_sampled_motion_like_the_python_loop(monkeypatch, rng):
    uvms = models.uvms()
    t, y = _samples(rng, n=60, noise=0.002)
    motion = SampledJointMotion(t - t[0] + 0.02, y)
    plan_used = []
    original = Drive.compiled_plan
    monkeypatch.setattr(Drive, "compiled_plan",
                        lambda self: plan_used.append(original(self)) or plan_used[-1])
    q0 = uvms.neutral()
    compiled = simulate(uvms, q0, None, 0.8, motion=motion, dt=0.004, output_dt=0.02)
    assert plan_used[0] is not None  # the sampled motion did not force the Python loop
    monkeypatch.setattr(Drive, "compiled_plan", lambda self: None)
    python = simulate(uvms, q0, None, 0.8, motion=motion, dt=0.004, output_dt=0.02)
    np.testing.assert_allclose(compiled.q, python.q, rtol=0, atol=1e-12)
    np.testing.assert_allclose(compiled.v, python.v, rtol=0, atol=1e-11)
    assert np.abs(compiled.v[:, :6]).max() > 1e-3  # the vehicle moved
