"""Resample a trajectory at a frame rate, on the configuration manifold.

A simulation's samples (every ``output_dt``) rarely fall on the frames of an
animation (every ``1/fps``). :func:`frame_times` puts frames at ``t0 + k/fps``
and one last frame at the trajectory's end, so that the animation lasts exactly
as long as the trajectory; :func:`sample_configurations` gives the configuration
at each frame with ``pinocchio.interpolate`` between the two neighbouring
samples: the vehicle pose moves along the screw motion between them (SE(3)) and
the joints linearly. A frame that falls on a sample gets that sample exactly.
"""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin
from numpy.typing import ArrayLike, NDArray

from uvms_pin.errors import ModelMismatchError, StateError
from uvms_pin.limits import MAX_FRAMES
from uvms_pin.viz.errors import VisualizationError

__all__ = ["check_fps", "check_samples", "frame_times", "sample_configurations"]

FloatArray = NDArray[np.float64]

_SNAP = 1.0e-9
"""Relative tolerance [-] under which a time is taken to fall on a frame or sample."""


def check_fps(fps: float) -> float:
    """``fps`` as a float; raises VisualizationError unless finite and > 0 [1/s]."""
    try:
        value = float(fps)
    except (TypeError, ValueError):
        raise VisualizationError(f"fps must be a number, got {fps!r}") from None
    if not (math.isfinite(value) and value > 0.0):
        raise VisualizationError(f"fps must be finite and > 0, got {fps!r}")
    return value


def check_samples(t: ArrayLike, q: ArrayLike, nq: int) -> tuple[FloatArray, FloatArray]:
    """Check a trajectory's times and configurations; normalize the quaternions.

    Args:
        t: Sample times [s], (N,), finite and non-decreasing.
        q: Configurations (N, nq): [p_W [m], quaternion x y z w, joints [rad or m]].
        nq: The model's configuration size.

    Returns:
        ``(t, q)`` as float arrays, with unit quaternions.

    Raises:
        ModelMismatchError: when q does not have nq columns.
        StateError: for no samples, non-finite or decreasing times, non-finite
            configurations or a zero quaternion.
    """
    t = np.asarray(t, dtype=np.float64).reshape(-1)
    q = np.array(q, dtype=np.float64)
    if q.ndim != 2 or q.shape[1] != nq:
        raise ModelMismatchError(f"the trajectory's configurations have shape {q.shape}, "
                                 f"the model needs (N, {nq})")
    if t.size == 0 or q.shape[0] != t.size:
        raise StateError(f"the trajectory needs at least one sample and as many times as "
                         f"configurations, got {t.size} times and {q.shape[0]} configurations")
    if not np.all(np.isfinite(t)) or np.any(np.diff(t) < 0.0):
        raise StateError("the trajectory's times must be finite and non-decreasing")
    bad = np.flatnonzero(~np.all(np.isfinite(q), axis=1))
    if bad.size:
        i = int(bad[0])
        raise StateError(f"the trajectory's configuration at sample {i} (t = {t[i]:g} s) "
                         "is not finite")
    norms = np.linalg.norm(q[:, 3:7], axis=1)
    if np.any(norms < 1.0e-9):
        i = int(np.argmin(norms))
        raise StateError(f"the trajectory's quaternion at sample {i} (t = {t[i]:g} s) is zero")
    q[:, 3:7] /= norms[:, None]
    return t, q


def frame_times(t: ArrayLike, fps: float, *, max_frames: int | None = None) -> FloatArray:
    """Times of the animation frames [s]: ``t0 + k/fps`` and the end time.

    The number of frames is checked against the limit before they are allocated.

    Args:
        t: Sample times [s], (N,), non-decreasing.
        fps: Frame rate [1/s].
        max_frames: Most frames allowed; default :data:`uvms_pin.limits.MAX_FRAMES`
            (environment variable ``UVMS_MAX_FRAMES``).

    Returns:
        Frame times [s], (F,), increasing, from ``t[0]`` to ``t[-1]`` inclusive;
        F = 1 for a trajectory of duration 0.

    Raises:
        VisualizationError: for a bad ``fps``, or when ``duration * fps`` asks for
            more frames than the limit.
    """
    fps = check_fps(fps)
    t = np.asarray(t, dtype=np.float64).reshape(-1)
    t0, duration = float(t[0]), float(t[-1] - t[0])
    wanted = duration * fps * (1.0 + _SNAP)
    limit = MAX_FRAMES.value(max_frames)
    if not (math.isfinite(wanted) and wanted + 2.0 <= limit):
        amount = math.ceil(wanted) + 2 if math.isfinite(wanted) else limit + 1
        raise VisualizationError(
            f"a {duration:g} s trajectory at {fps:g} fps needs about {amount:,} frames: "
            + MAX_FRAMES.exceeded(amount, limit))
    count = math.floor(wanted)
    frames = t0 + np.arange(count + 1) / fps
    if duration - count / fps > _SNAP * max(1.0, duration):
        frames = np.append(frames, t0 + duration)
    frames[-1] = t0 + duration
    return frames


def sample_configurations(model: pin.Model, t: FloatArray, q: FloatArray,
                          times: FloatArray) -> FloatArray:
    """Configurations at ``times``, interpolated on the manifold between samples.

    Args:
        model: The Pinocchio model the configurations belong to.
        t: Sample times [s], (N,), non-decreasing (see :func:`check_samples`).
        q: Sample configurations, (N, nq), unit quaternions.
        times: Query times [s], (F,), within ``[t[0], t[-1]]``.

    Returns:
        Configurations (F, nq): ``pinocchio.interpolate(model, q[i], q[i+1], s)``
        with ``t[i] <= time <= t[i+1]`` and ``s = (time - t[i]) / (t[i+1] - t[i])``.
    """
    times = np.clip(np.asarray(times, dtype=np.float64), t[0], t[-1])
    if t.size == 1:
        return np.repeat(q[:1], times.size, axis=0)
    index = np.clip(np.searchsorted(t, times, side="right") - 1, 0, t.size - 2)
    out = np.empty((times.size, q.shape[1]))
    for k, (i, time) in enumerate(zip(index, times)):
        span = t[i + 1] - t[i]
        s = (time - t[i]) / span if span > 0.0 else 0.0
        tol = _SNAP * max(1.0, abs(time))
        if s * span <= tol:
            out[k] = q[i]
        elif (1.0 - s) * span <= tol:
            out[k] = q[i + 1]
        else:
            out[k] = pin.interpolate(model, q[i], q[i + 1], float(s))
    return out
