"""The options of one :func:`~uvms_pin.sim.simulate.simulate` run, checked once.

:class:`SimulateOptions` holds simulate's keyword arguments that say how to
integrate (not what drives the system: that is :class:`~uvms_pin.sim.drive.Drive`),
checks them when it is made and resolves what was left to a default:

* ``method``: one of :data:`METHODS`;
* ``joint_limits``: one of :data:`~uvms_pin.sim.joint_limits.JOINT_LIMIT_MODES`;
  None becomes :data:`uvms_pin.sim.defaults.JOINT_LIMITS` where stops apply (an
  ``"rk4"`` run without a prescribed motion), else ``"ignore"``; asking for stops
  where they cannot apply is refused;
* a controller needs ``method="rk4"``;
* ``duration``, ``dt``, ``output_dt`` (default ``dt`` for ``"rk4"``, 0.01 s for
  ``"adaptive"``) finite and > 0 [s];
* the samples ``duration / output_dt`` asks for within ``max_samples``
  (:data:`uvms_pin.limits.MAX_SAMPLES`), before the run starts;
* with a controller, ``control_dt`` (default ``dt``) finite, > 0 and a whole
  multiple of ``dt`` (without one, ``control_dt`` is not read).

The checks run in this order, so that a call with several bad options names the
first of them. Each failure is a one-line
:class:`~uvms_pin.errors.SimulationArgumentError` (the sample budget: a
:class:`~uvms_pin.errors.SimulationError`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

from uvms_pin.errors import SimulationArgumentError, SimulationError
from uvms_pin.limits import MAX_SAMPLES
from uvms_pin.sim import defaults
from uvms_pin.sim.joint_limits import JOINT_LIMIT_MODES
from uvms_pin.sim.sensors import SensorConfig

__all__ = ["METHODS", "SimulateOptions", "check_contacts", "check_positive"]

METHODS = ("rk4", "adaptive")
"""Integrators of simulate: fixed-step RKMK4 and scipy's DOP853 on the chart."""

ADAPTIVE_OUTPUT_DT = 0.01
"""Default sampling interval [s] of an ``"adaptive"`` run."""


def check_positive(name: str, value: float) -> float:
    """``float(value)``, or a SimulationArgumentError when it is not finite and > 0."""
    x = float(value)
    if not (math.isfinite(x) and x > 0.0):
        raise SimulationArgumentError(f"{name} must be finite and > 0, got {value!r}")
    return x


@dataclass(frozen=True)
class SimulateOptions:
    """How one simulate run integrates, checked and resolved when made.

    Attributes:
        duration: Simulated time [s], > 0.
        method: ``"rk4"`` or ``"adaptive"``.
        dt: Step [s] of ``"rk4"``; the largest step of ``"adaptive"``.
        output_dt: Sampling interval of the trajectory [s] (resolved: never None).
        rtol: Relative tolerance of ``"adaptive"``.
        atol: Absolute tolerance of ``"adaptive"``.
        max_speed: Largest accepted |v| entry [m/s or rad/s].
        progress: Show a tqdm progress bar on stderr.
        notes: Extra JSON-serializable metadata of the trajectory.
        max_samples: Most output samples (None: ``UVMS_MAX_SAMPLES``).
        control_dt: Control period [s] of a controller (resolved with one: never
            None; without one: as given, unread).
        joint_limits: ``"stop"``, ``"ignore"`` or ``"error"`` (resolved: never None).
        actuation: What a controller returns: ``"generalized"`` or ``"thrusters"``.
        sensors: Sensor mounting and noise of a 4-argument controller's readings.
        controlled: A controller drives the run (the Simulator's loop).
        prescribed: A prescribed motion moves the joints.
    """

    duration: float
    method: str = "rk4"
    dt: float = defaults.DT
    output_dt: float | None = None
    rtol: float = 1e-8
    atol: float = 1e-10
    max_speed: float = 1.0e3
    progress: bool = False
    notes: dict[str, Any] | None = None
    max_samples: int | None = None
    control_dt: float | None = None
    joint_limits: str | None = None
    actuation: str = defaults.ACTUATION
    sensors: SensorConfig | None = None
    controlled: bool = False
    prescribed: bool = False

    def __post_init__(self) -> None:
        method = self.method
        if method not in METHODS:
            raise SimulationArgumentError(f"method must be one of {METHODS}, got {method!r}")
        self._resolve("joint_limits", self._checked_joint_limits())
        if self.controlled and method != "rk4":
            raise SimulationArgumentError("a controller is sampled at the control rate by the "
                                          "fixed-step loop: use method='rk4' (with control_dt)")
        duration = check_positive("duration", self.duration)
        dt = check_positive("dt", self.dt)
        self._resolve("duration", duration)
        self._resolve("dt", dt)
        default = dt if method == "rk4" else ADAPTIVE_OUTPUT_DT
        spacing = check_positive("output_dt",
                                 self.output_dt if self.output_dt is not None else default)
        self._resolve("output_dt", spacing)
        wanted = duration / max(spacing, dt if method == "rk4" else spacing) + 2.0
        MAX_SAMPLES.check(math.ceil(wanted) if math.isfinite(wanted) else 2**63,
                          SimulationError, f"a {duration:g} s run sampled every {spacing:g} s: ",
                          self.max_samples)
        if self.controlled:
            self._resolve("control_dt", self._checked_control_period())

    def _resolve(self, name: str, value: object) -> None:
        object.__setattr__(self, name, value)  # frozen: set once, while checking

    def _checked_joint_limits(self) -> str:
        """The joint-limit mode asked for, or the default where stops apply."""
        mode = self.joint_limits
        if mode is not None and mode not in JOINT_LIMIT_MODES:
            raise SimulationArgumentError(f"joint_limits must be one of {JOINT_LIMIT_MODES}, "
                                          f"got {mode!r}")
        stops_possible = self.method == "rk4" and not self.prescribed
        if mode is None:
            return defaults.JOINT_LIMITS if stops_possible else "ignore"
        if mode != "ignore" and not stops_possible:
            raise SimulationArgumentError(f"joint_limits={mode!r} needs method='rk4' and no "
                                          "prescribed motion; use joint_limits='ignore'")
        return mode

    def _checked_control_period(self) -> float:
        """``control_dt`` (default dt), a whole multiple of dt [s]."""
        dt = self.dt
        period = check_positive("control_dt",
                                self.control_dt if self.control_dt is not None else dt)
        substeps = round(period / dt)
        if substeps < 1 or abs(period / dt - substeps) > 1e-9 * period / dt:
            raise SimulationArgumentError(f"control_dt {period:g} s must be a whole multiple "
                                          f"of dt {dt:g} s")
        return period

    @property
    def fixed_grid(self) -> tuple[int, float, int]:
        """``(n_steps, h, every)`` of a fixed-step run without a controller.

        ``n_steps`` steps of ``h = duration / n_steps`` (dt shortened so that whole
        steps make the duration) [s], a sample every ``every`` steps (``output_dt``
        rounded to a multiple of dt) and at the end.
        """
        every = max(1, round(self.output_dt / self.dt))  # type: ignore[operator]
        n_steps = max(1, math.ceil(self.duration / self.dt - 1e-9))
        return n_steps, self.duration / n_steps, every


def check_contacts(contacts: object, method: str, motion: object,
                   environment: object = None) -> None:
    """Refuse a run with contacts that the constrained loop cannot take (one line)."""
    if contacts is not None and (method != "rk4" or motion is not None):
        raise SimulationArgumentError("contacts are stepped by the fixed-step constrained "
                                      "loop: use method='rk4' and no prescribed motion")
    if environment is not None and (method != "rk4" or motion is not None):
        raise SimulationArgumentError("environment bodies are stepped by the fixed-step "
                                      "constrained loop: use method='rk4' and no prescribed "
                                      "motion")
