"""A prescribed joint motion from measured joint positions: a C2 smoothing spline.

Measured joint positions (encoders at ~54 Hz, with quantization and jitter) cannot
be differentiated twice as they are: finite differences give accelerations of
100 rad/s^2 and more. :class:`SampledJointMotion` fits each joint with a cubic
smoothing spline (Reinsch; :func:`scipy.interpolate.make_smoothing_spline`), which
minimizes

    sum_i (y_i - f(t_i))^2 + lambda * integral f''(t)^2 dt

and is C2: position, velocity and acceleration are continuous. On samples spaced
dt apart the spline acts as the zero-phase low-pass filter
``H(omega) = 1 / (1 + lambda dt omega^4)`` (the sum is ``1/dt`` times an integral);
the smoothing is set by its cutoff frequency f_c (``H = 1/2`` at
``omega_c = 2 pi f_c``), i.e. ``lambda = 1 / (dt (2 pi f_c)^4)`` with dt the median
sample spacing.

The result is a piecewise cubic: breaks ``t_0 < ... < t_K`` and per segment and
joint the coefficients of ``sum_k c_k (t - t_i)^(3-k)``, the layout that
:meth:`uvms_pin.dynamics.fast.FastDynamics.rk4_run` evaluates, so a sampled motion runs in
the compiled stepper. Before ``t_0`` and after ``t_K`` the joints rest at the end
positions (zero velocity and acceleration).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.interpolate import PPoly, make_smoothing_spline

from uvms_pin.sim.motion import EvaluatedMotion, MotionError

__all__ = ["SampledJointMotion", "DEFAULT_CUTOFF_HZ", "smoothing_parameter"]

FloatArray = NDArray[np.float64]

DEFAULT_CUTOFF_HZ = 2.0
"""Default cutoff [Hz]: the Alpha 5's joints move at <= 0.5 rad/s (Reach datasheet) in
quintic moves of seconds, so their content is below ~1 Hz; encoder jitter is above."""

_DEGREE = 3


def smoothing_parameter(dt: float, cutoff_hz: float) -> float:
    """Smoothing-spline lambda [s^3] with ``H(2 pi f_c) = 1/2`` for samples ``dt`` apart.

    Args:
        dt: Sample spacing [s], > 0.
        cutoff_hz: Cutoff frequency f_c [Hz], > 0.
    """
    return 1.0 / (dt * (2.0 * np.pi * cutoff_hz) ** 4)


class SampledJointMotion(EvaluatedMotion):
    """Joint positions, velocities and accelerations from a C2 smoothing spline.

    Args:
        times: Sample times [s], shape (N,), strictly increasing, N >= 4.
        positions: Measured positions [rad or m], shape (N, n) (or (N,) for one joint).
        cutoff_hz: Smoothing cutoff f_c [Hz] (default :data:`DEFAULT_CUTOFF_HZ`);
            None interpolates (no smoothing, still C2).
        offsets: Added to each column before fitting [rad or m], shape (n,)
            (``q_joint = measured + offset``); default zeros.
        time_offset: Added to the sample times [s] (clock alignment); default 0.

    Raises:
        MotionError: for sizes, non-finite values, non-increasing times, too few
            samples or a non-positive cutoff; the message names the argument.
    """

    def __init__(
        self,
        times: ArrayLike,
        positions: ArrayLike,
        *,
        cutoff_hz: float | None = DEFAULT_CUTOFF_HZ,
        offsets: ArrayLike | None = None,
        time_offset: float = 0.0,
    ):
        t = np.array(times, dtype=np.float64).reshape(-1)
        y = np.array(positions, dtype=np.float64)
        if y.ndim == 1:
            y = y[:, None]
        if y.ndim != 2 or y.shape[0] != t.size:
            raise MotionError(f"positions must have shape ({t.size}, n) to match times, "
                              f"got {y.shape}")
        if t.size < 4:
            raise MotionError(f"need at least 4 samples for a cubic spline, got {t.size}")
        if not np.all(np.isfinite(t)):
            raise MotionError(f"times must be finite (row {int(np.argmin(np.isfinite(t)))})")
        bad = ~np.isfinite(y)
        if bad.any():
            row, col = np.argwhere(bad)[0]
            raise MotionError(f"positions must be finite: row {row}, column {col} is "
                              f"{y[row, col]!r}")
        steps = np.diff(t)
        if np.any(steps <= 0.0):
            k = int(np.argmax(steps <= 0.0))
            raise MotionError(f"times must increase strictly: row {k + 1} ({t[k + 1]!r} s) "
                              f"follows {t[k]!r} s")
        if not np.isfinite(time_offset):
            raise MotionError(f"time_offset must be finite, got {time_offset!r}")
        off = np.zeros(y.shape[1]) if offsets is None else np.array(offsets, dtype=np.float64)
        if off.shape != (y.shape[1],) or not np.all(np.isfinite(off)):
            raise MotionError(f"offsets must be {y.shape[1]} finite numbers, got {offsets!r}")
        if cutoff_hz is not None and not (np.isfinite(cutoff_hz) and cutoff_hz > 0.0):
            raise MotionError(f"cutoff_hz must be finite and > 0 (or None), got {cutoff_hz!r}")
        t = t + float(time_offset)
        y = y + off
        lam = 0.0 if cutoff_hz is None else smoothing_parameter(float(np.median(steps)),
                                                                  float(cutoff_hz))
        coeffs = []
        for j in range(y.shape[1]):
            spline = make_smoothing_spline(t, y[:, j], lam=lam) if lam > 0.0 else None
            pp = (PPoly.from_spline(spline) if spline is not None
                  else PPoly.from_spline(_interpolating_spline(t, y[:, j])))
            coeffs.append(self._on_breaks(pp, t))
        self._breaks = t
        self._coeffs = np.stack(coeffs, axis=-1)  # (K, 4, n)
        self._breaks.setflags(write=False)
        self._coeffs.setflags(write=False)
        self.cutoff_hz = cutoff_hz
        self.offsets = off

    @staticmethod
    def _on_breaks(pp: PPoly, t: FloatArray) -> FloatArray:
        """The coefficients of ``pp`` on the segments ``[t_i, t_i+1]``, shape (K, 4)."""
        idx = np.clip(np.searchsorted(pp.x, t[:-1], side="right") - 1, 0, pp.c.shape[1] - 1)
        a, b, c, d = pp.c[:, idx]
        dx = t[:-1] - pp.x[idx]  # re-expand each cubic about t_i (zero when aligned)
        return np.stack([a, 3.0 * a * dx + b, (3.0 * a * dx + 2.0 * b) * dx + c,
                         ((a * dx + b) * dx + c) * dx + d], axis=1)

    @classmethod
    def from_columns(
        cls,
        times: ArrayLike,
        columns: Mapping[str, ArrayLike],
        joint_map: Mapping[str, tuple[str, float]],
        joint_names: Sequence[str],
        *,
        cutoff_hz: float | None = DEFAULT_CUTOFF_HZ,
        time_offset: float = 0.0,
    ) -> SampledJointMotion:
        """A motion of the joints ``joint_names`` from named columns of a log.

        Args:
            times: Sample times [s], shape (N,).
            columns: Column name -> samples, shape (N,).
            joint_map: Joint name -> (column name, offset [rad or m]) with
                ``q = column + offset``; every joint of ``joint_names`` must be there.
            joint_names: The model's joint order (``uvms.joint_names``).
            cutoff_hz: As for the constructor.
            time_offset: As for the constructor.

        Raises:
            MotionError: for no joint, a joint missing from the map or a column missing
                from the data (both named).
        """
        if not joint_names:
            raise MotionError("the model has no movable joint for the joint columns to drive "
                              f"(mapped joints: {sorted(joint_map)})")
        cols, offsets = [], []
        for name in joint_names:
            if name not in joint_map:
                raise MotionError(f"joint {name!r} has no column in the joint map "
                                  f"(mapped: {sorted(joint_map)})")
            column, offset = joint_map[name]
            if column not in columns:
                raise MotionError(f"column {column!r} (joint {name!r}) is not in the data "
                                  f"(columns: {sorted(columns)})")
            cols.append(np.asarray(columns[column], dtype=np.float64))
            offsets.append(float(offset))
        return cls(times, np.stack(cols, axis=1), cutoff_hz=cutoff_hz, offsets=offsets,
                   time_offset=time_offset)

    @property
    def n_joints(self) -> int:
        """Number of joints."""
        return int(self._coeffs.shape[2])

    @property
    def breaks(self) -> FloatArray:
        """Segment boundaries t_0..t_K [s], shape (K+1,) (read-only)."""
        return self._breaks

    @property
    def coefficients(self) -> FloatArray:
        """Cubic coefficients, highest power first, shape (K, 4, n) (read-only)."""
        return self._coeffs

    @property
    def packed_coefficients(self) -> FloatArray:
        """The coefficients as rows ``4 i + k`` (segment i, power 3-k), shape (4K, n).

        The layout :meth:`uvms_pin.dynamics.fast.FastDynamics.rk4_run` reads with the breaks.
        """
        return np.ascontiguousarray(self._coeffs.reshape(-1, self.n_joints))

    @property
    def start(self) -> float:
        """First sample time [s]."""
        return float(self._breaks[0])

    @property
    def end(self) -> float:
        """Last sample time [s]."""
        return float(self._breaks[-1])

    def _eval(self, t: float) -> tuple[FloatArray, FloatArray, FloatArray]:
        x, c = self._breaks, self._coeffs
        n = self.n_joints
        if t <= x[0] or t >= x[-1]:
            if t <= x[0]:
                pos = c[0, 3].copy()
            else:
                last, s = c[-1], x[-1] - x[-2]
                pos = ((last[0] * s + last[1]) * s + last[2]) * s + last[3]
            return pos, np.zeros(n), np.zeros(n)
        i = int(np.searchsorted(x, t, side="right")) - 1
        s = t - x[i]
        c3, c2, c1, c0 = c[i]
        pos = ((c3 * s + c2) * s + c1) * s + c0
        vel = (3.0 * c3 * s + 2.0 * c2) * s + c1
        acc = 6.0 * c3 * s + 2.0 * c2
        return pos, vel, acc


def _interpolating_spline(t: FloatArray, y: FloatArray):  # type: ignore[no-untyped-def]
    """The natural cubic interpolating spline (no smoothing) as a B-spline."""
    from scipy.interpolate import make_interp_spline

    return make_interp_spline(t, y, k=3, bc_type="natural")
