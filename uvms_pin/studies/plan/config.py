"""The planned reach's assumptions: :class:`PlanConfig`, the model, the quick run."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from uvms_pin.errors import UVMSError
from uvms_pin.studies.locks import locked_joint_names

__all__ = ["PlanError", "PlanConfig"]


FloatArray = NDArray[np.float64]


MODEL = "bluerov2_heavy_alpha5"


INTEGRATORS = ("rk4", "euler")


TIP_NAME = "jaw_tip"


class PlanError(UVMSError, ValueError):
    """The study cannot run as asked (a bad option, or crocoddyl missing)."""


def _vector(name: str, value: Sequence[float], size: int) -> tuple[float, ...]:
    arr = np.asarray(value, dtype=np.float64)
    if arr.shape != (size,) or not np.all(np.isfinite(arr)):
        raise PlanError(f"{name} must be {size} finite numbers, got {value!r}")
    return tuple(float(x) for x in arr)


def _positive(name: str, value: float) -> float:
    if not (isinstance(value, (int, float)) and np.isfinite(value) and value > 0):
        raise PlanError(f"{name} must be a positive finite number, got {value!r}")
    return float(value)


@dataclass(frozen=True)
class PlanConfig:
    """Every choice of the study (SI units; defaults are the issue's task).

    Attributes:
        current: Current in the world frame [m/s] (default 0.3 m/s from ahead).
        fluid_density: Water density [kg/m^3] (the bundled model's 997).
        horizon: Planned duration [s].
        knots: Intervals of the plan (its step is horizon / knots).
        start_joints: Alpha 5 joint angles at the start [rad] (axes e, d, c, b).
        target_offset: Target minus the start position of the jaw tip, world frame [m].
        tip_link: Link of the jaw tip.
        tip_xyz: Jaw tip in the link frame [m] (the claw's lumped point of the URDF).
        station_tolerance: Largest accepted vehicle displacement [m] (reported).
        w_tip: Weight of the terminal tip error [1/m^2].
        w_station: Weight of the vehicle pose error per second [1/(m^2 s)].
        w_velocity: Weight of the velocities per second.
        w_effort: Weight of u (thruster forces [N], joint torques [N m]) per second.
        w_final_velocity: Weight of the terminal velocities.
        max_iterations: FDDP iterations of the plan, at most.
        stop_threshold: FDDP's stopping criterion (Crocoddyl's ``th_stop``).
        sim_dt: Fine RKMK4 step of the simulator [s].
        mpc_rate: MPC rate [Hz] (its knots are one control period).
        mpc_horizon: MPC horizon [s].
        mpc_iterations: FDDP iterations per MPC step.
        w_track: MPC weight of the tip's distance from the planned path per second.
        mpc_observer: The MPC estimates the unknown current's generalized force with a
            :class:`uvms_pin.control.DisturbanceObserver` (default on).
        observer_time_constant: The observer's low-pass time constant T [s].
        current_switch_time: When the switched-current run turns the current on [s]
            (default mid-reach, half the horizon).
        switch_settle: After the switch, the time within which the tip error must be
            below 5 mm (issue 30) [s]; the run goes on 0.5 s past it.
        integrator: Crocoddyl's integrator of the knots, ``"rk4"`` (default: its replay in
            the simulator follows the plan) or ``"euler"`` (Crocoddyl's semi-implicit
            Euler: a quarter of the model evaluations, for comparison).
        model: Bundled model name or URDF path (``--model``; default the BlueROV2 Heavy
            + Alpha 5: another model needs ``tip_link`` and four joints).
        package_paths: ``(NAME, DIR)`` pairs of the model's meshes (``--package-path``).
        xacro_args: ``(name, value)`` arguments of a ``.xacro`` model (``--arg``).
        trust_xacro: Evaluate a ``.xacro`` model's expressions with Python
            (``--trust-xacro``; default: the safe evaluator).
        locked_joints: Joints to lock (``--lock``), held at 0 clipped into their limits,
            besides the file's own locks; None (default) for the default locks
            (:func:`uvms_pin.readers.resolve_locked_joints`). ``start_joints`` lists the
            joints the default locks leave free; a joint locked here drops out of it.
    """

    current: tuple[float, float, float] = (-0.3, 0.0, 0.0)
    fluid_density: float = 997.0
    horizon: float = 3.0
    knots: int = 100
    start_joints: tuple[float, float, float, float] = (0.0, 2.5, 1.2, 0.0)
    target_offset: tuple[float, float, float] = (0.4, 0.0, -0.4)
    tip_link: str = "alpha_wrist_link"
    tip_xyz: tuple[float, float, float] = (0.0, 0.0, -0.19)
    station_tolerance: float = 0.05
    w_tip: float = 1e5
    w_station: float = 1e4
    w_velocity: float = 1e-1
    w_effort: float = 1e-2
    w_final_velocity: float = 1e3
    max_iterations: int = 100
    stop_threshold: float = 1e-8
    sim_dt: float = 0.001
    mpc_rate: float = 50.0
    mpc_horizon: float = 0.6
    mpc_iterations: int = 2
    w_track: float = 1e4
    mpc_observer: bool = True
    observer_time_constant: float = 0.1
    current_switch_time: float = 1.5
    switch_settle: float = 2.0
    integrator: str = "rk4"
    model: str = MODEL
    package_paths: tuple[tuple[str, str], ...] = ()
    xacro_args: tuple[tuple[str, str], ...] = ()
    trust_xacro: bool = False
    locked_joints: tuple[str, ...] | None = None
    notes: dict[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        for name in ("package_paths", "xacro_args"):
            object.__setattr__(self, name, tuple((str(k), str(v))
                                                 for k, v in getattr(self, name)))
        object.__setattr__(self, "locked_joints", locked_joint_names(self.locked_joints, PlanError))
        if self.integrator not in INTEGRATORS:
            raise PlanError(f"integrator must be one of {INTEGRATORS}, got {self.integrator!r}")
        for name in ("current", "target_offset", "tip_xyz"):
            object.__setattr__(self, name, _vector(name, getattr(self, name), 3))
        object.__setattr__(self, "start_joints", _vector("start_joints", self.start_joints, 4))
        for name in ("fluid_density", "horizon", "station_tolerance", "w_tip", "w_station",
                     "w_velocity", "w_effort", "w_final_velocity", "stop_threshold", "sim_dt",
                     "mpc_rate", "mpc_horizon", "w_track", "observer_time_constant",
                     "current_switch_time", "switch_settle"):
            _positive(name, getattr(self, name))
        for name in ("knots", "max_iterations", "mpc_iterations"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, int) or value < 1:
                raise PlanError(f"{name} must be a positive integer, got {value!r}")
        if not isinstance(self.mpc_observer, bool):
            raise PlanError(f"mpc_observer must be True or False, got {self.mpc_observer!r}")
        if self.current_switch_time >= self.horizon:
            raise PlanError(f"current_switch_time {self.current_switch_time:g} s must be within "
                            f"the horizon {self.horizon:g} s (mid-reach)")
        if self.mpc_horizon < self.control_dt:
            raise PlanError(f"mpc_horizon {self.mpc_horizon:g} s is shorter than one control "
                            f"period {self.control_dt:g} s")
        ratio = self.dt / self.sim_dt
        if abs(ratio - round(ratio)) > 1e-9 * ratio or round(ratio) < 1:
            raise PlanError(f"the knot step {self.dt:g} s must be a whole multiple of sim_dt "
                            f"{self.sim_dt:g} s")
        ratio = self.control_dt / self.sim_dt
        if abs(ratio - round(ratio)) > 1e-9 * ratio or round(ratio) < 1:
            raise PlanError(f"the control period {self.control_dt:g} s (mpc_rate "
                            f"{self.mpc_rate:g} Hz) must be a whole multiple of sim_dt "
                            f"{self.sim_dt:g} s")

    @property
    def dt(self) -> float:
        """Knot step of the plan [s]."""
        return self.horizon / self.knots

    @property
    def control_dt(self) -> float:
        """MPC period [s]."""
        return 1.0 / self.mpc_rate

    @property
    def mpc_knots(self) -> int:
        """Intervals of an MPC problem."""
        return max(1, round(self.mpc_horizon / self.control_dt))


QUICK = {"horizon": 1.5, "knots": 30, "mpc_horizon": 0.2, "mpc_iterations": 1,
         "target_offset": (0.2, 0.0, -0.2), "current_switch_time": 0.75}
"""What ``--quick`` changes (a smoke run in seconds; the report says it is one)."""
