"""The compiled fixed-step loop: RKMK4 in the core, the samples recorded into arrays.

A run the compiled stepper covers (free dynamics under a constant force, the
quintic-waypoint or sampled motion with a constant thrust:
:meth:`uvms_pin.sim.drive.Drive.compiled_plan`) runs :func:`compiled_fixed_step_loop`:
chunks of at most :data:`CHUNK` steps of the core's RKMK4 loop
(:meth:`uvms_pin.dynamics.fast.FastDynamics.rk4_record`, so that Ctrl-C and the
progress bar are served between chunks) keep the states of the sample instants,
and one compiled batch per chunk computes their quantities
(:class:`uvms_pin.sim.recording.SampleRecorder`). A step the core refuses (a state
it does not take, a diverging step) is taken again by the Python step
(:meth:`uvms_pin.sim.loops.fixed_step.FixedStepRun.python_step`), which raises the
same errors or normalizes the state, and the chunks go on from there.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from uvms_pin.errors import UVMSError
from uvms_pin.sim.drive import CompiledPlan, Drive
from uvms_pin.sim.failures import run_failures
from uvms_pin.sim.joint_limits import JointLimitError
from uvms_pin.sim.loops.fixed_step import FixedStepRun
from uvms_pin.sim.loops.progress import progress_bar
from uvms_pin.sim.recording import SampleRecorder
from uvms_pin.sim.simulate_options import SimulateOptions
from uvms_pin.sim.trajectory import Trajectory
from uvms_pin.system import UVMS

__all__ = ["CHUNK", "compiled_fixed_step_loop"]

FloatArray = NDArray[np.float64]

CHUNK = 2000
"""Longest run of compiled steps between two returns to Python."""


def _compiled_chunk(run: FixedStepRun, recorder: SampleRecorder, plan: CompiledPlan,
                    max_speed: float) -> int:
    """Up to :data:`CHUNK` compiled steps from the run's state; the core's status.

    The states of the sample instants in the chunk go to the recorder, then the
    chunk's contact events, then its error (a joint past its limit).
    """
    state, limits = run.state, run.limits
    k, n_steps, every, h = state.k, run.n_steps, run.every, run.h
    stop = min(n_steps, k + CHUNK)
    q, v = state.q.copy(), state.v.copy()  # the loop works in place
    state.q, state.v = q, v
    kept = (stop // every - k // every  # sample instants in (k, stop]
            + int(stop == n_steps and n_steps % every != 0))
    status, done, Q, V, A, known = run.uvms.core.rk4_record(
        q, v, k, h, stop - k, *plan, max_speed, every=every, last=n_steps,
        out=recorder.free_rows(kept), **limits.arguments(stop - k))
    steps = np.arange(k + 1, k + done + 1)
    steps = steps[(steps % every == 0) | (steps == n_steps)]
    if steps.size != Q.shape[0]:  # pragma: no cover - the loop's own rule
        raise UVMSError(f"internal: the compiled loop kept {Q.shape[0]} "
                        f"states for {steps.size} sample instants")
    try:  # the chunk's contact events, then its samples, then its error
        limits.note(k, done, status, q)
        stopped = None
    except JointLimitError as exc:
        stopped = exc
    recorder.add(steps * h, Q, V, plan[0][None, :], A, known)
    if stopped is not None:
        raise stopped
    state.k = k + done
    state.t = state.k * h
    state.good = (state.t, q, v, state.k)
    return int(status)


def compiled_fixed_step_loop(uvms: UVMS, drive: Drive, options: SimulateOptions,
                             plan: CompiledPlan, q: FloatArray, v: FloatArray) -> Trajectory:
    """The fixed-step run of simulate in the core (module docstring), from (q, v).

    Args:
        uvms: The system.
        drive: What drives it (covered by the compiled loop).
        options: The checked options (``method="rk4"``).
        plan: ``(tau, thrust, times, points)`` of :meth:`Drive.compiled_plan`.
        q: Initial configuration (nq,), checked.
        v: Initial velocity (nv,) [m/s, rad/s].

    Returns:
        The trajectory sampled every ``every`` steps and at the end, bit for bit the
        per-sample record of the same states (tests/sim/test_recording.py).
    """
    run = FixedStepRun.start(uvms, drive, options, q, v)
    state = run.state
    recorder = drive.recorder(plan, run.n_steps // run.every + 2)  # the run's samples
    state.record_into(recorder, plan[0])
    with progress_bar(options.duration, options.progress) as bar, run_failures(state):
        state.q, state.v = drive.constrain(0.0, q, v)
        state.good = (0.0, state.q, state.v, 0)
        drive.check(0.0, state.q, state.v)
        state.add(0.0, state.q, state.v)
        while state.k < run.n_steps:
            status = _compiled_chunk(run, recorder, plan, drive.max_speed)
            bar.update(state.t - bar.n)
            if status != 0:  # a step the core refused: the Python step
                run.python_step(bar)
    return state.trajectory()
