"""Joint limits of the fixed-step loops without a controller (compiled and Python).

:class:`StepLimits` applies simulate's ``joint_limits`` mode
(:mod:`uvms_pin.sim.joint_limits`) after every RKMK4 step of ``h``: the compiled
loop (:meth:`uvms_pin.dynamics.fast.FastDynamics.rk4_run`, its ``lower``, ``upper``,
``events`` and ``limit_mode`` arguments) and a Python step (:meth:`StepLimits.python_step`)
do the same, an inelastic stop (:func:`~uvms_pin.sim.joint_limits.stop_at_limits`)
or a :class:`~uvms_pin.sim.joint_limits.JointLimitError`. Each contact onset (a
:class:`~uvms_pin.sim.joint_limits.JointLimitEvent`) is added to ``json`` as the run
goes: the trajectory's ``joint_limit_events``.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from uvms_pin import native
from uvms_pin.sim.joint_limits import ContactTracker, limit_arrays, limit_error, stop_at_limits
from uvms_pin.system import UVMS

__all__ = ["StepLimits"]

FloatArray = NDArray[np.float64]

_LIMIT_MODE = {"ignore": native.LIMIT_IGNORE, "stop": native.LIMIT_STOP,
               "error": native.LIMIT_ERROR}


class StepLimits:
    """The joint limits of a fixed-step run (module docstring).

    Args:
        uvms: The system.
        mode: ``"stop"``, ``"ignore"`` or ``"error"`` (checked by the caller).
        h: The step [s] (the time of step k is ``k h``).
    """

    def __init__(self, uvms: UVMS, mode: str, h: float):
        self.uvms = uvms
        self.h = h
        self.lower, self.upper = limit_arrays(uvms.joint_lower_limits, uvms.joint_upper_limits)
        nd = uvms.nv - 6
        finite = bool(np.any(np.isfinite(self.lower)) or np.any(np.isfinite(self.upper)))
        self.mode = _LIMIT_MODE[mode] if finite and nd else native.LIMIT_IGNORE
        self.tracker = ContactTracker(uvms.joint_names, h)
        self.json: list[dict[str, object]] = []
        self._buffer = np.zeros((0, nd), dtype=np.int8)  # the events of one compiled call

    def arguments(self, n: int) -> dict[str, Any]:
        """Keyword arguments of ``FastDynamics.rk4_run`` for n steps."""
        if self.mode == native.LIMIT_IGNORE:
            return {}
        if self._buffer.shape[0] < n:
            self._buffer = np.zeros((n, self._buffer.shape[1]), dtype=np.int8)
        self._buffer[:n] = 0
        return {"lower": self.lower, "upper": self.upper, "events": self._buffer[:n],
                "limit_mode": self.mode}

    def _record(self, rows: NDArray[np.int8], k0: int) -> None:
        before = len(self.tracker.events)
        self.tracker.note(rows, k0)
        self.json.extend(e.to_json() for e in self.tracker.events[before:])

    def note(self, k0: int, done: int, status: int, q: FloatArray) -> None:
        """Events of a compiled call from step k0; raise for ``"error"``."""
        if self.mode == native.LIMIT_IGNORE:
            return
        hit = status == native.JOINT_LIMIT
        self._record(self._buffer[: done + hit], k0)
        if hit:
            raise limit_error(self.uvms.joint_names, self._buffer[done], q, self.lower,
                              self.upper, (k0 + done + 1) * self.h)

    def python_step(self, k: int, q: FloatArray, v: FloatArray) -> tuple[FloatArray, FloatArray]:
        """The limits after a Python step ending at step k (same as the compiled loop)."""
        if self.mode == native.LIMIT_IGNORE:
            return q, v
        row = np.zeros(self.uvms.nv - 6, dtype=np.int8)
        if self.mode == native.LIMIT_STOP:
            clamped = q.copy()
            clamped[7:] = np.clip(q[7:], self.lower, self.upper)
            if np.any(clamped[7:] >= self.upper) or np.any(clamped[7:] <= self.lower):
                q, v, row = stop_at_limits(q, v, self.uvms.mass_matrix(clamped), self.lower,
                                           self.upper)
        else:
            row[q[7:] > self.upper] = 1
            row[q[7:] < self.lower] = -1
            if row.any():
                raise limit_error(self.uvms.joint_names, row, q, self.lower, self.upper,
                                  k * self.h)
        self._record(row[None, :], k - 1)
        return q, v
