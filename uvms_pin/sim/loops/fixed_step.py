"""The Python fixed-step loop: RKMK4 steps of ``h`` in Python, a sample every ``every`` steps.

A run without a controller that the compiled loop does not cover (a thrust law, a
motion other than quintic waypoints or a sampled motion,
:meth:`uvms_pin.sim.drive.Drive.compiled_plan`) runs :func:`python_fixed_step_loop`:
each step is :func:`uvms_pin.sim.integrators.rkmk4_step` on the drive's right-hand
side, then the prescription (:meth:`~uvms_pin.sim.drive.Drive.constrain`), the
divergence test (:meth:`~uvms_pin.sim.drive.Drive.check`) and the joint limits
(:class:`~uvms_pin.sim.loops.limits.StepLimits`); at each sample instant the drive
records the sample by single calls. The compiled loop
(:mod:`uvms_pin.sim.loops.compiled`) takes this same step for a step it refuses.

The grid: ``n_steps`` steps of ``h = duration / n_steps`` (dt shortened so that
whole steps make the duration) [s], a sample every ``every`` steps and at the end
(:attr:`uvms_pin.sim.simulate_options.SimulateOptions.fixed_grid`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from tqdm import tqdm

from uvms_pin.sim.drive import Drive
from uvms_pin.sim.failures import run_failures
from uvms_pin.sim.integrators import rkmk4_step
from uvms_pin.sim.loops.limits import StepLimits
from uvms_pin.sim.loops.progress import progress_bar
from uvms_pin.sim.loops.run_state import RunState
from uvms_pin.sim.simulate_options import SimulateOptions
from uvms_pin.sim.trajectory import Trajectory, trajectory_meta
from uvms_pin.system import UVMS

__all__ = ["FixedStepRun", "python_fixed_step_loop"]

FloatArray = NDArray[np.float64]


@dataclass
class FixedStepRun:
    """One fixed-step run without a controller: its grid, joint limits and state.

    Attributes:
        uvms: The system.
        n_steps: Steps of the run.
        h: The step [s].
        every: Steps between two samples.
        limits: The joint limits applied after each step.
        state: Where the run is and what it recorded.
    """

    uvms: UVMS
    n_steps: int
    h: float
    every: int
    limits: StepLimits
    state: RunState

    @classmethod
    def start(cls, uvms: UVMS, drive: Drive, options: SimulateOptions, q: FloatArray,
              v: FloatArray) -> FixedStepRun:
        """The run from (q, v), recording by the drive's single calls."""
        n_steps, h, every = options.fixed_grid
        limits = StepLimits(uvms, str(options.joint_limits), h)
        meta = trajectory_meta(uvms, method="rk4", dt=options.dt, notes=options.notes or {},
                               joint_limits=options.joint_limits)
        meta["joint_limit_events"] = limits.json  # filled as the run goes
        state = RunState(drive, meta, method="rk4", step=h, q=q, v=v)
        return cls(uvms, n_steps, h, every, limits, state)

    def python_step(self, bar: tqdm) -> None:
        """One RKMK4 step in Python from the state; the sample if it ends at an instant."""
        state, drive = self.state, self.state.drive
        state.good = (state.t, state.q, state.v, state.k)
        state.q, state.v = rkmk4_step(self.uvms.model, drive.f, state.t, state.q, state.v,
                                      self.h)
        state.k += 1
        t = state.t = state.k * self.h
        state.q, state.v = drive.constrain(t, state.q, state.v)
        drive.check(t, state.q, state.v)
        state.q, state.v = self.limits.python_step(state.k, state.q, state.v)
        if state.k % self.every == 0 or state.k == self.n_steps:
            state.add(t, state.q, state.v)
            bar.update(t - bar.n)


def python_fixed_step_loop(uvms: UVMS, drive: Drive, options: SimulateOptions, q: FloatArray,
                           v: FloatArray) -> Trajectory:
    """The fixed-step run of simulate in Python (module docstring), from (q, v).

    Args:
        uvms: The system.
        drive: What drives it (no controller).
        options: The checked options (``method="rk4"``).
        q: Initial configuration (nq,), checked.
        v: Initial velocity (nv,) [m/s, rad/s].

    Returns:
        The trajectory sampled every ``every`` steps and at the end.
    """
    run = FixedStepRun.start(uvms, drive, options, q, v)
    state = run.state
    with progress_bar(options.duration, options.progress) as bar, run_failures(state):
        state.q, state.v = drive.constrain(0.0, q, v)
        state.good = (0.0, state.q, state.v, 0)
        state.add(0.0, state.q, state.v)
        while state.k < run.n_steps:
            run.python_step(bar)
    return state.trajectory()
