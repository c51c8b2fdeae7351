"""The adaptive loop: scipy's DOP853 on the configuration manifold, sampled every output_dt.

``method="adaptive"`` runs :func:`adaptive_loop`:
:class:`uvms_pin.sim.integrators.ChartIntegrator` (DOP853 with ``rtol``/``atol`` and
largest step ``dt``, re-charted on the manifold) advances to the pending sample
instants ``0, output_dt, ..., duration``; the drive records each sample by single
calls (:meth:`uvms_pin.sim.drive.Drive.record`). Joint limits do not apply (the
options refuse asking for them); a controller needs the fixed-step loop.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from uvms_pin.sim.drive import Drive
from uvms_pin.sim.failures import run_failures
from uvms_pin.sim.integrators import ChartIntegrator
from uvms_pin.sim.loops.progress import progress_bar
from uvms_pin.sim.loops.run_state import RunState
from uvms_pin.sim.simulate_options import SimulateOptions
from uvms_pin.sim.trajectory import Trajectory, trajectory_meta
from uvms_pin.system import UVMS

__all__ = ["adaptive_loop"]

FloatArray = NDArray[np.float64]


def adaptive_loop(uvms: UVMS, drive: Drive, options: SimulateOptions, q: FloatArray,
                  v: FloatArray) -> Trajectory:
    """The adaptive run of simulate (module docstring), from (q, v).

    Args:
        uvms: The system.
        drive: What drives it (no controller).
        options: The checked options (``method="adaptive"``).
        q: Initial configuration (nq,), checked.
        v: Initial velocity (nv,) [m/s, rad/s].

    Returns:
        The trajectory sampled at ``t = 0, output_dt, ..., duration`` (the last
        interval shortened to end at the duration).
    """
    duration = options.duration
    n_out = max(1, math.ceil(duration / options.output_dt - 1e-9))  # type: ignore[operator]
    t_out = np.linspace(0.0, duration, n_out + 1)
    meta = trajectory_meta(uvms, method="adaptive", dt=options.dt, notes=options.notes or {},
                           joint_limits=options.joint_limits)
    state = RunState(drive, meta, method="adaptive", step=options.dt, q=q, v=v)
    with progress_bar(duration, options.progress) as bar, run_failures(state):
        state.q, state.v = drive.constrain(0.0, q, v)
        state.good = (0.0, state.q, state.v, 0)
        drive.record(0.0, state.q, state.v)
        integrator = ChartIntegrator(uvms.model, drive.f, rtol=options.rtol, atol=options.atol,
                                     max_step=options.dt)
        pending = t_out[1:]
        while pending.size:
            state.t, state.q, state.v, samples = integrator.advance(state.t, state.q, state.v,
                                                                    pending)
            for ts, qs, vs in samples:
                drive.record(ts, qs, vs)
            pending = pending[len(samples):]
            state.q, state.v = drive.constrain(state.t, state.q, state.v)
            drive.check(state.t, state.q, state.v)
            state.good = (state.t, state.q, state.v, None)
            bar.update(state.t - bar.n)
    return state.trajectory()
