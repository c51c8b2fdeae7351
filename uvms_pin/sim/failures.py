"""How a simulate run fails: one wrapper around every loop of simulate.

Each loop of :func:`~uvms_pin.sim.simulate.simulate` (:mod:`uvms_pin.sim.loops`)
runs inside :func:`run_failures`, which reads the loop's :class:`LoopWatch` (where
it is, what it recorded, why it diverged) when the loop stops early:

* Ctrl-C (``KeyboardInterrupt``) becomes :class:`SimulationInterrupted` at the
  watch's time, carrying the trajectory computed so far;
* a :class:`~uvms_pin.errors.SimulationError` that knows its time (a diverging
  state, a joint past its limit) is raised again with the partial trajectory and
  the watch's explanation (:func:`uvms_pin.sim.divergence.explain_divergence`)
  appended; a loop whose errors arrive explained (the Simulator's) has none, and
  its error keeps its class;
* any other failure of the model (:class:`~uvms_pin.errors.UVMSError`, a
  ``FloatingPointError``, a ``LinAlgError``) becomes a SimulationError that says
  when and in which state, with the partial trajectory and the explanation.
"""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager
from typing import TYPE_CHECKING, Protocol

import numpy as np
from numpy.typing import NDArray

from uvms_pin.errors import SimulationError, UVMSError

if TYPE_CHECKING:
    from uvms_pin.sim.trajectory import Trajectory

__all__ = ["FAILURES", "LoopWatch", "SimulationInterrupted", "run_failures"]

FloatArray = NDArray[np.float64]

FAILURES = (SimulationError, UVMSError, FloatingPointError, np.linalg.LinAlgError)
"""The errors a loop turns into a SimulationError with its partial trajectory."""


class SimulationInterrupted(SimulationError):
    """The run was interrupted (Ctrl-C); ``trajectory`` holds what was computed."""


class LoopWatch(Protocol):
    """What :func:`run_failures` reads of a loop that stopped early.

    Attributes:
        t: The loop's time [s] (the failure message's).
    """

    t: float

    def state(self) -> tuple[FloatArray, FloatArray]:
        """The loop's (q, v) (the failure message's)."""

    def partial(self, interrupted: bool) -> Trajectory | None:
        """The trajectory recorded so far (None: nothing to give)."""

    def explanation(self) -> str | None:
        """Why the run diverged, or None when the loop's errors say it themselves."""


@contextmanager
def run_failures(watch: LoopWatch) -> Iterator[None]:
    """Turn a loop's Ctrl-C and failures into simulate's errors (module docstring).

    Raises:
        SimulationInterrupted: on Ctrl-C.
        SimulationError: on any of :data:`FAILURES`.
    """
    try:
        yield
    except KeyboardInterrupt as exc:
        raise SimulationInterrupted(f"interrupted at t = {watch.t:.6g} s", time=watch.t,
                                    trajectory=watch.partial(interrupted=True)) from exc
    except FAILURES as exc:
        partial = watch.partial(interrupted=False)
        why = watch.explanation()
        if isinstance(exc, SimulationError) and exc.time is not None:
            if why is None:
                raise type(exc)(str(exc), time=exc.time, trajectory=partial) from exc
            raise SimulationError(f"{exc}; {why}", time=exc.time, trajectory=partial) from exc
        q, v = watch.state()
        raise SimulationError(
            f"the simulation failed at t = {watch.t:.6g} s: {exc}; "
            f"q = {np.array2string(q, precision=4)}, v = {np.array2string(v, precision=4)}"
            + ("" if why is None else f"; {why}"), time=watch.t, trajectory=partial,
        ) from exc
