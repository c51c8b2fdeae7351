"""Where a simulate loop without a controller is, and what it recorded.

A :class:`RunState` is what the fixed-step and adaptive loops update as they go
(the time, the state, the last finite state) and where their samples go: the
drive's per-sample record (:meth:`uvms_pin.sim.drive.Drive.record`) or, for the
compiled loop, an array recorder (:class:`uvms_pin.sim.recording.SampleRecorder`).
It is the loops' :class:`~uvms_pin.sim.failures.LoopWatch`: the error wrapper
reads from it the partial trajectory and the explanation of a divergence.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from uvms_pin.dynamics.options import TERMS
from uvms_pin.sim.drive import Drive
from uvms_pin.sim.recording import SampleRecorder
from uvms_pin.sim.trajectory import Trajectory

__all__ = ["RunState"]

FloatArray = NDArray[np.float64]
GoodState = tuple[float, FloatArray, FloatArray, "int | None"]


class RunState:
    """One loop's progress and record (module docstring).

    Args:
        drive: The run's drive.
        meta: The trajectory's metadata (:func:`uvms_pin.sim.trajectory.trajectory_meta`).
        method: ``"rk4"`` or ``"adaptive"`` (for the explanation).
        step: The step the explanation names [s]: the fixed step, or the adaptive
            method's largest step.
        q: Initial configuration (nq,).
        v: Initial velocity (nv,) [m/s, rad/s].

    Attributes:
        t: The loop's time [s].
        q: The loop's configuration (nq,).
        v: The loop's velocity (nv,) [m/s, rad/s].
        k: The steps done (fixed-step loops).
        recorder: The array recorder of a compiled run (None: the drive's record,
            :meth:`record_into`).
        good: ``(t, q, v, steps done)`` of the last finite state (steps None: not
            counted), where a divergence is explained from.
    """

    def __init__(self, drive: Drive, meta: dict[str, Any], *, method: str, step: float,
                 q: FloatArray, v: FloatArray):
        self.drive = drive
        self.meta = meta
        self.method = method
        self.step = step
        self.recorder: SampleRecorder | None = None
        self._tau_row: FloatArray | None = None
        self.t = 0.0
        self.q = q
        self.v = v
        self.k = 0
        self.good: GoodState = (0.0, q, v, 0)

    def record_into(self, recorder: SampleRecorder, tau: FloatArray) -> None:
        """Record the samples from now on into ``recorder``, each with ``tau`` (nv,) [N, N m].

        The compiled run's array recording, under its constant generalized force.
        """
        self.recorder = recorder
        self._tau_row = tau[None, :]

    def add(self, t: float, q: FloatArray, v: FloatArray) -> None:
        """Record the sample at (t, q, v)."""
        if self.recorder is None:
            self.drive.record(t, q, v)
        else:
            self.recorder.add(np.array([t]), q[None, :], v[None, :], self._tau_row)

    def recorded(self) -> int:
        """The samples recorded so far."""
        return len(self.recorder) if self.recorder is not None else len(self.drive.samples)

    def trajectory(self) -> Trajectory:
        """The samples recorded so far as a trajectory."""
        if self.recorder is not None:
            return self.recorder.trajectory(self.meta)
        return Trajectory.from_samples(self.drive.samples, self.meta, (*TERMS, "total"))

    def state(self) -> tuple[FloatArray, FloatArray]:
        """The loop's (q, v)."""
        return self.q, self.v

    def partial(self, interrupted: bool) -> Trajectory | None:
        """What an interrupted run recorded; for a failed one, None if nothing."""
        if interrupted or self.recorded():
            return self.trajectory()
        return None

    def explanation(self) -> str:
        """Why the run diverged, from the last finite state (:meth:`Drive.why_diverged`)."""
        t, q, v, done = self.good
        step = None if done is None or self.method != "rk4" else done + 1
        return self.drive.why_diverged(t, q, v, dt=self.step, method=self.method, step=step)
