"""Cylinder requirements along a motion: force, stroke, stroke rate, pressure, flow, power.

From joint angles theta(t), rates theta_dot(t) and torques tau(t) (a simulated
:class:`~uvms_pin.sim.Trajectory`, whose ``tau[:, 6:]`` are the joint torques of
eq. 40.12, or one static load), each drive gives its cylinder's

* stroke s(theta) [m] and stroke rate s_dot = (ds/dtheta) theta_dot [m/s];
* force F = tau / (ds/dtheta) [N] (positive pushing; with the efficiency);
* load pressure p [Pa] on the cap side (push) or the annulus (pull);
* flow Q into the pressurized chamber [m^3/s] and hydraulic power p Q = F s_dot [W]
  (positive when the supply does work on the arm, negative when the arm pushes
  oil back).

The claw is locked in the dynamics by default: its cylinder then holds the
locked opening (recorded in the trajectory) and a given grip force.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from uvms_pin.actuation.drive import JointDrive
from uvms_pin.actuation.errors import ActuationError
from uvms_pin.actuation.payload import StaticLoad
from uvms_pin.actuation.preset import PAPER_ACTUATION, ActuationPreset
from uvms_pin.sim.trajectory import Trajectory

__all__ = [
    "CylinderHistory",
    "ActuationRequirements",
    "cylinder_history",
    "requirements_from_trajectory",
    "requirements_for_static_load",
]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class CylinderHistory:
    """One cylinder over time (N samples; SI units).

    Attributes:
        drive: The joint's drive (its cylinder is ``drive.cylinder``).
        t: Times [s], (N,).
        angle: Joint angle [rad], (N,).
        angle_rate: Joint rate [rad/s], (N,).
        torque: Joint torque the drive applies [N m], (N,).
        stroke: Cylinder stroke from fully retracted [m], (N,).
        stroke_rate: ds/dt [m/s], (N,).
        force: Cylinder force [N], positive pushing, (N,).
        pressure: Load pressure of the working chamber [Pa], (N,).
        flow: Flow into the working chamber [m^3/s], (N,).
        power: Hydraulic power pressure * flow [W], (N,).
    """

    drive: JointDrive
    t: FloatArray
    angle: FloatArray
    angle_rate: FloatArray
    torque: FloatArray
    stroke: FloatArray
    stroke_rate: FloatArray
    force: FloatArray
    pressure: FloatArray
    flow: FloatArray
    power: FloatArray

    @property
    def joint(self) -> str:
        """Joint name."""
        return self.drive.joint

    @property
    def cylinder_name(self) -> str:
        """The cylinder's label."""
        return self.drive.cylinder.name

    def peaks(self, supply_pressure: float) -> dict[str, Any]:
        """Peak values [SI]; ``pressure_ratio`` is the peak pressure / supply pressure."""
        c = self.drive.cylinder
        pressure = float(np.max(self.pressure))
        return {
            "joint": self.joint,
            "cylinder": c.name,
            "drive": self.drive.kind,
            "bore_m": c.bore,
            "rod_m": c.rod,
            "max_abs_torque_N_m": float(np.max(np.abs(self.torque))),
            "max_push_N": max(0.0, float(np.max(self.force))),
            "max_pull_N": max(0.0, float(-np.min(self.force))),
            "max_abs_force_N": float(np.max(np.abs(self.force))),
            "stroke_min_m": float(np.min(self.stroke)),
            "stroke_max_m": float(np.max(self.stroke)),
            "stroke_available_m": c.stroke,
            "max_abs_stroke_rate_m_s": float(np.max(np.abs(self.stroke_rate))),
            "max_pressure_Pa": pressure,
            "pressure_ratio": pressure / supply_pressure,
            "max_flow_m3_s": float(np.max(self.flow)),
            "max_power_W": float(np.max(self.power)),
            "min_power_W": float(np.min(self.power)),
        }


@dataclass(frozen=True)
class ActuationRequirements:
    """The cylinder histories of one motion or load case.

    Attributes:
        histories: One per drive.
        supply_pressure: Supply pressure the pressures are compared with [Pa].
        source: What was analyzed (for reports).
        notes: Assumptions worth printing with the results.
    """

    histories: tuple[CylinderHistory, ...]
    supply_pressure: float
    source: str
    notes: tuple[str, ...] = ()

    @property
    def t(self) -> FloatArray:
        """Sample times [s]."""
        return self.histories[0].t

    def history(self, joint: str) -> CylinderHistory:
        """The history of a joint's cylinder."""
        for h in self.histories:
            if h.joint == joint:
                return h
        raise ActuationError("no cylinder history for this joint", joint=joint)

    def peak_rows(self) -> list[dict[str, Any]]:
        """:meth:`CylinderHistory.peaks` of every cylinder."""
        return [h.peaks(self.supply_pressure) for h in self.histories]


def cylinder_history(drive: JointDrive, t: ArrayLike, theta: ArrayLike, theta_dot: ArrayLike,
                     torque: ArrayLike) -> CylinderHistory:
    """Evaluate a drive along a motion.

    Args:
        drive: The joint's drive.
        t: Times [s], (N,).
        theta: Joint angles [rad], (N,).
        theta_dot: Joint rates [rad/s], (N,).
        torque: Joint torques [N m], (N,).

    Raises:
        ActuationError: for an angle outside the drive's usable range (naming
            the joint, the angle and the time) or non-finite inputs.
    """
    arrays = [np.array(x, dtype=np.float64).reshape(-1) for x in (t, theta, theta_dot, torque)]
    n = arrays[0].size
    if any(a.size != n for a in arrays) or n == 0:
        raise ActuationError(f"t, theta, theta_dot and torque need the same number (> 0) of "
                             f"samples, got {[a.size for a in arrays]}", joint=drive.joint)
    if not all(np.all(np.isfinite(a)) for a in arrays):
        raise ActuationError("the motion contains non-finite values", joint=drive.joint)
    t_, th, thd, tau = arrays
    drive.check_angles(th, times=t_)
    force = drive.cylinder_force(th, tau, thd)
    rate = drive.stroke_rate(th, thd)
    pressure = drive.cylinder.pressure(force)
    flow = drive.cylinder.flow(force, rate)
    return CylinderHistory(drive=drive, t=t_, angle=th, angle_rate=thd, torque=tau,
                           stroke=drive.stroke(th), stroke_rate=rate, force=force,
                           pressure=pressure, flow=flow, power=pressure * flow)


def _claw_history(preset: ActuationPreset, t: FloatArray, opening: float,
                  grip_force: float) -> CylinderHistory:
    claw = preset.claw
    n = t.size
    return cylinder_history(claw, t, np.full(n, opening), np.zeros(n),
                            np.full(n, float(claw.grip_torque(grip_force))))


def _check_grip(grip_force: float) -> float:
    g = float(grip_force)
    if not (np.isfinite(g) and g >= 0.0):
        raise ActuationError(f"the grip force must be finite and >= 0 N, got {grip_force!r}")
    return g


def requirements_from_trajectory(trajectory: Trajectory,
                                 preset: ActuationPreset = PAPER_ACTUATION,
                                 grip_force: float = 0.0) -> ActuationRequirements:
    """Cylinder requirements along a simulated trajectory.

    Args:
        trajectory: A trajectory whose ``meta`` names its joints (as written by
            :func:`uvms_pin.sim.simulate`); ``tau[:, 6:]`` are the joint torques.
        preset: The drives.
        grip_force: Jaw normal force held during the motion [N] (0: empty claw).

    Raises:
        ActuationError: for a trajectory without joint names, a joint without a
            drive, or an angle outside a drive's range.
    """
    grip = _check_grip(grip_force)
    names = trajectory.joint_names
    n = trajectory.nq - 7
    if not names:
        raise ActuationError("the trajectory does not name its joints (meta['joint_names'])")
    if len(names) != n or trajectory.nv - 6 != n:
        raise ActuationError(f"the trajectory names {len(names)} joints but has nq = "
                             f"{trajectory.nq}, nv = {trajectory.nv}")
    if len(trajectory) == 0:
        raise ActuationError("the trajectory has no samples")
    missing = [j for j in names if j not in preset.joints]
    if missing:
        raise ActuationError(f"the trajectory's joints {missing} have no actuator model in the "
                             f"actuation preset '{preset.name}' (it drives {list(preset.joints)})")
    t = np.asarray(trajectory.t, dtype=np.float64)
    histories = []
    for i, name in enumerate(names):
        drive = preset.drive(name)
        torque = trajectory.tau[:, 6 + i]
        if drive is preset.claw:
            torque = torque + float(preset.claw.grip_torque(grip))
        histories.append(cylinder_history(drive, t, trajectory.q[:, 7 + i],
                                          trajectory.v[:, 6 + i], torque))
    notes = []
    if preset.claw.joint not in names:
        locked = trajectory.meta.get("locked_joints", {}) or {}
        opening = float(locked.get(preset.claw.joint, 0.0))
        histories.append(_claw_history(preset, t, opening, grip))
        notes.append(f"claw locked at {np.degrees(opening):.1f} deg, grip force {grip:g} N")
    return ActuationRequirements(histories=tuple(histories),
                                 supply_pressure=preset.supply_pressure,
                                 source="trajectory", notes=tuple(notes))


def requirements_for_static_load(load: StaticLoad, preset: ActuationPreset = PAPER_ACTUATION,
                                 grip_force: float | None = None,
                                 claw_opening: float = 0.0) -> ActuationRequirements:
    """Cylinder requirements of a static load (one sample at t = 0, zero rates).

    Args:
        load: From :func:`~uvms_pin.actuation.payload.static_payload_torques`.
        preset: The drives.
        grip_force: Jaw normal force [N]; default ``load.grip_force`` (the
            friction grip of the payload).
        claw_opening: Claw opening when the claw is not a joint of the model [rad].

    Raises:
        ActuationError: for a joint without a drive or an angle out of range.
    """
    grip = _check_grip(load.grip_force if grip_force is None else grip_force)
    t = np.zeros(1)
    histories = []
    for i, name in enumerate(load.joint_names):
        drive = preset.drive(name)
        torque = float(load.tau[6 + i])
        if drive is preset.claw:
            torque += float(preset.claw.grip_torque(grip))
        histories.append(cylinder_history(drive, t, [load.q[7 + i]], [0.0], [torque]))
    if preset.claw.joint not in load.joint_names:
        histories.append(_claw_history(preset, t, float(claw_opening), grip))
    p = load.payload
    notes = (f"payload {p.mass:g} kg of density {p.density:g} kg/m^3: net weight in water "
             f"{-load.f_W_payload[2]:.4g} N at p_W = "
             f"({', '.join(f'{x:.4g}' for x in load.p_W_payload)}) m",
             f"grip force {grip:.4g} N (friction coefficient {p.friction_coefficient:g}, "
             f"safety {p.grip_safety:g})")
    return ActuationRequirements(histories=tuple(histories),
                                 supply_pressure=preset.supply_pressure,
                                 source="static load", notes=notes)
