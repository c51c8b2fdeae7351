"""Prescribed joint motions: positions, velocities and accelerations of time.

The paper's study (section 40.4) moves the manipulator while the vehicle floats
free. A motion here is any object with ``positions(t)``, ``velocities(t)`` and
``accelerations(t)`` returning arrays of the joint count; :class:`QuinticWaypoints`
is the one the study uses: rest-to-rest minimum-jerk (quintic) segments between
waypoints, so position, velocity and acceleration are continuous (smooth in
acceleration) and the arm starts and ends at rest.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Protocol

import numpy as np
from numpy.typing import ArrayLike, NDArray

from uvms_pin.errors import UVMSError

__all__ = ["JointMotion", "EvaluatedMotion", "QuinticWaypoints", "MotionError"]

FloatArray = NDArray[np.float64]


class MotionError(UVMSError, ValueError):
    """An invalid prescribed motion (times, waypoints, sizes)."""


class JointMotion(Protocol):
    """What :func:`uvms_pin.sim.simulate` needs of a prescribed joint motion."""

    def positions(self, t: float) -> FloatArray:
        """Joint positions at time t [rad or m], shape (n,)."""
        ...

    def velocities(self, t: float) -> FloatArray:
        """Joint rates at time t [rad/s or m/s], shape (n,)."""
        ...

    def accelerations(self, t: float) -> FloatArray:
        """Joint accelerations at time t [rad/s^2 or m/s^2], shape (n,)."""
        ...


def _quintic(s: float) -> tuple[float, float, float]:
    """Minimum-jerk blend 10 s^3 - 15 s^4 + 6 s^5 and its first two derivatives."""
    s2 = s * s
    return (
        s2 * s * (10.0 - 15.0 * s + 6.0 * s2),
        30.0 * s2 * (1.0 - 2.0 * s + s2),
        60.0 * s * (1.0 - 3.0 * s + 2.0 * s2),
    )


class EvaluatedMotion:
    """The :class:`JointMotion` methods of a motion that evaluates all three at once.

    A subclass defines ``_eval(t) -> (positions, rates, accelerations)``.
    """

    def _eval(self, t: float) -> tuple[FloatArray, FloatArray, FloatArray]:
        raise NotImplementedError

    def positions(self, t: float) -> FloatArray:
        """Joint positions [rad or m], shape (n,)."""
        return self._eval(t)[0]

    def velocities(self, t: float) -> FloatArray:
        """Joint rates [rad/s or m/s], shape (n,)."""
        return self._eval(t)[1]

    def accelerations(self, t: float) -> FloatArray:
        """Joint accelerations [rad/s^2 or m/s^2], shape (n,)."""
        return self._eval(t)[2]


@dataclass(frozen=True)
class QuinticWaypoints(EvaluatedMotion):
    """Rest-to-rest quintic segments through waypoints (C2 in time).

    Between ``times[k]`` and ``times[k+1]`` every joint moves from ``waypoints[k]``
    to ``waypoints[k+1]`` along ``p(s) = 10 s^3 - 15 s^4 + 6 s^5``, with zero
    velocity and acceleration at each waypoint. Before the first and after the last
    time the joints rest at the first and last waypoint.

    Attributes:
        times: Increasing waypoint times [s], shape (K,).
        waypoints: Joint positions at those times [rad or m], shape (K, n).
    """

    times: FloatArray | ArrayLike
    waypoints: FloatArray | ArrayLike

    def __post_init__(self) -> None:
        t = np.array(self.times, dtype=np.float64).reshape(-1)
        w = np.array(self.waypoints, dtype=np.float64)
        if w.ndim == 1:
            w = w[:, None]
        if t.size < 2 or w.shape[0] != t.size:
            raise MotionError(
                f"need at least two times and one waypoint per time, got {t.size} times and "
                f"waypoints of shape {w.shape}"
            )
        if not (np.all(np.isfinite(t)) and np.all(np.isfinite(w))):
            raise MotionError("times and waypoints must be finite")
        if np.any(np.diff(t) <= 0.0):
            raise MotionError(f"times must increase strictly, got {t.tolist()}")
        t.setflags(write=False)
        w.setflags(write=False)
        object.__setattr__(self, "times", t)
        object.__setattr__(self, "waypoints", w)

    @property
    def n_joints(self) -> int:
        """Number of joints."""
        return int(self.waypoints.shape[1])  # type: ignore[union-attr]

    @property
    def duration(self) -> float:
        """Time of the last waypoint [s]."""
        return float(self.times[-1])  # type: ignore[index]

    def _eval(self, t: float) -> tuple[FloatArray, FloatArray, FloatArray]:
        times, w = self.times, self.waypoints
        n = self.n_joints
        if t <= times[0]:  # type: ignore[index]
            return w[0].copy(), np.zeros(n), np.zeros(n)  # type: ignore[index]
        if t >= times[-1]:  # type: ignore[index]
            return w[-1].copy(), np.zeros(n), np.zeros(n)  # type: ignore[index]
        k = int(np.searchsorted(times, t, side="right")) - 1
        t0, t1 = times[k], times[k + 1]  # type: ignore[index]
        T = t1 - t0
        p, dp, ddp = _quintic((t - t0) / T)
        delta = w[k + 1] - w[k]  # type: ignore[index]
        return w[k] + p * delta, dp / T * delta, ddp / (T * T) * delta  # type: ignore[index]

    @staticmethod
    def back_and_forth(
        amplitude: Sequence[float] | ArrayLike,
        *,
        start: float,
        move_time: float,
        hold_time: float = 0.0,
        repeats: int = 1,
        center: Sequence[float] | ArrayLike | None = None,
    ) -> QuinticWaypoints:
        """Cycles ``center -> center + amplitude -> center - amplitude -> center``.

        Args:
            amplitude: Excursion of each joint from ``center`` [rad or m], shape (n,).
            start: Time the motion starts [s].
            move_time: Duration of each of the segments [s].
            hold_time: Rest at each extreme [s].
            repeats: Number of cycles.
            center: Rest position (default zeros).
        """
        amp = np.asarray(amplitude, dtype=np.float64).reshape(-1)
        c = np.zeros_like(amp) if center is None else np.asarray(center, dtype=np.float64)
        if move_time <= 0.0 or hold_time < 0.0 or repeats < 1:
            raise MotionError("move_time must be > 0, hold_time >= 0 and repeats >= 1")
        times, points = [start], [c]
        t = start
        for _ in range(repeats):
            for target in (c + amp, c - amp):
                t += move_time
                times.append(t)
                points.append(target)
                if hold_time > 0.0:
                    t += hold_time
                    times.append(t)
                    points.append(target)
            t += move_time
            times.append(t)
            points.append(c)
        return QuinticWaypoints(np.array(times), np.array(points))
