"""The controlled loop: simulate with a controller, a loop over :meth:`Simulator.step`.

A controller ``u(t, q, v[, sensors])`` is called **exactly once per control
period**, at its start, and its output held over the period (a zero-order hold)
by :meth:`uvms_pin.sim.simulator.Simulator.step` (compiled RKMK4 substeps,
docs/control.md). The period is ``control_dt`` (default dt) shortened so that a
whole number of periods makes the duration, and dt with it so that a whole number
of steps makes a period. With ``actuation="generalized"`` a thrust and constant
joint torques are added to the controller's tau at the period's start.

A run with contacts or environment bodies (``simulate(..., contacts=...,
environment=...)``) is this loop too: the Simulator
steps the constrained dynamics (:mod:`uvms_pin.sim.constrained`); without a
controller, the control is zero tau plus the thrust and joint torques, sampled at
the period's start.

The Simulator's errors already say why a run diverged
(:func:`uvms_pin.sim.divergence.explain_divergence`): the error wrapper
(:func:`uvms_pin.sim.failures.run_failures`) only adds the partial trajectory.
"""

from __future__ import annotations

import inspect
import math
from collections.abc import Callable, Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray

from uvms_pin._arrays import as_float_array
from uvms_pin.contact.environment import Valve
from uvms_pin.contact.specs import Constraint
from uvms_pin.errors import StateError, UVMSError
from uvms_pin.sim.drive import Drive
from uvms_pin.sim.failures import run_failures
from uvms_pin.sim.loops.progress import progress_bar
from uvms_pin.sim.simulate_options import SimulateOptions
from uvms_pin.sim.simulator import Simulator
from uvms_pin.sim.trajectory import Trajectory
from uvms_pin.system import UVMS

__all__ = ["controlled_loop"]

FloatArray = NDArray[np.float64]


def takes_sensors(controller: Callable[..., ArrayLike]) -> bool:
    """True when ``controller`` accepts a fourth positional argument (the sensors)."""
    try:
        inspect.signature(controller).bind(0.0, None, None, None)
    except TypeError:
        return False
    except ValueError:  # no signature (a builtin): the three-argument form
        return False
    return True


class SimulatorWatch:
    """The Simulator of a controlled run, as the error wrapper reads it.

    Attributes:
        t: The start of the current control period [s].
    """

    def __init__(self, sim: Simulator):
        self.sim = sim
        self.t = 0.0

    def state(self) -> tuple[FloatArray, FloatArray]:
        """The Simulator's (q, v)."""
        return self.sim.q, self.sim.v

    def partial(self, interrupted: bool) -> Trajectory | None:
        """What the run recorded (its samples before the failure), or None."""
        try:
            return self.sim.trajectory(include_current=False)
        except (UVMSError, FloatingPointError, np.linalg.LinAlgError):
            return None

    def explanation(self) -> None:
        """None: the Simulator's errors say why themselves."""
        return None


def controlled_loop(uvms: UVMS, drive: Drive, options: SimulateOptions, q: FloatArray,
                    v: FloatArray, contacts: Sequence[Constraint] | None = None,
                    environment: Sequence[Valve] | None = None) -> Trajectory:
    """The run of simulate with a controller (module docstring), from (q, v).

    Args:
        uvms: The system.
        drive: What drives it (its controller, and a thrust or joint torques).
        options: The checked options (``control_dt`` resolved).
        q: Initial configuration (nq,), checked.
        v: Initial velocity (nv,) [m/s, rad/s].
        contacts: The constraints of a constrained run (module docstring), or None.
        environment: The environment bodies of a constrained run, or None.

    Returns:
        The Simulator's trajectory: a sample at the start of every ``every``-th
        period (``output_dt`` rounded to a multiple of the period) and at the end.
    """
    controller = drive.controller
    actuation = options.actuation
    if controller is None and (contacts is not None or environment is not None):  # zero tau
        actuation = "generalized"

        def controller(t: float, q: FloatArray, v: FloatArray) -> FloatArray:
            return np.zeros(uvms.nv)
    if controller is None:  # pragma: no cover - simulate dispatches on it
        raise UVMSError("internal: a controlled run without a controller")
    dt, period = options.dt, float(options.control_dt)  # type: ignore[arg-type]
    substeps = round(period / dt)
    n_periods = max(1, math.ceil(options.duration / period - 1e-9))
    period = options.duration / n_periods
    every = max(1, round(options.output_dt / period))  # type: ignore[operator]
    sim = Simulator(uvms, dt=period / substeps, control_dt=period, q0=q, v0=v,
                    joint_limits=options.joint_limits, actuation=actuation,
                    sensors=options.sensors, max_speed=options.max_speed, record_every=every,
                    notes=options.notes, fin_angles=drive.fin_angles, contacts=contacts,
                    environment=environment)
    four = takes_sensors(controller)
    n_u = sim.n_controls
    name = "controller(t, q, v, sensors)" if four else "controller(t, q, v)"
    adds = actuation == "generalized" and (drive.thrust is not None
                                                   or drive.joint_torques is not None)
    watch = SimulatorWatch(sim)
    with progress_bar(options.duration, options.progress) as bar, run_failures(watch):
        for _ in range(n_periods):
            t = watch.t = sim.t
            q, v = sim.q, sim.v
            out = controller(t, q, v, sim.sensors()) if four else controller(t, q, v)
            u = as_float_array(name, out)
            if u.shape != (n_u,):
                raise StateError(f"{name} must return {n_u} numbers, got shape {u.shape}")
            if adds:
                u = u.copy()
                u[:6] += drive.thrust_at(t, q, v)
                if drive.joint_torques is not None:
                    u[6:] += drive.joint_torques
            sim.step(u)  # the fins' force (drive.fin_angles) anew at every dt step
            bar.update(sim.t - bar.n)
        return sim.trajectory()
