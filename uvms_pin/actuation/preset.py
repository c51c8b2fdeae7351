"""Actuator parameters of the five-function arm: :class:`ActuationPreset`, :data:`PAPER_ACTUATION`.

The paper gives no actuator geometry, only that hydraulic cylinders drive every
joint and the claw (section 40.2), that the wrist turns through a groove cam
(Fig. 40.2) and the ranges and payload of Table 40.1. Every number below is a
documented choice (``docs/actuation.md``): the actuators are sized for the
**design arm** of Table 40.1 (650 mm, 10 kg payload) and cover the Table 40.1
ranges, which the bundled simulation model of Table 40.2 shares, so they map its
joint angles and torques too. All values SI: [m], [rad], [Pa].
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

from uvms_pin.actuation import _checks
from uvms_pin.actuation.claw import ClawDrive
from uvms_pin.actuation.cylinder import HydraulicCylinder
from uvms_pin.actuation.drive import ANGLE_TOLERANCE, JointDrive
from uvms_pin.actuation.errors import ActuationError
from uvms_pin.actuation.groove_cam import GrooveCamDrive, lead_for_range
from uvms_pin.actuation.pivot import PivotCylinderDrive
from uvms_pin.actuation.rack import RackPinionDrive
from uvms_pin.presets.preset import PAPER_PRESET, JointRange

__all__ = [
    "ActuationPreset",
    "PAPER_ACTUATION",
    "SUPPLY_PRESSURE",
    "paper_shoulder_drive",
    "paper_lift_drive",
    "paper_elbow_drive",
    "paper_wrist_drive",
    "paper_claw_drive",
]

SUPPLY_PRESSURE = 10.0e6
"""Design supply pressure [Pa] (100 bar): the rated loads are met at or below it."""


def _range(r: JointRange) -> tuple[float, float]:
    return (r.lower, r.upper)


def paper_shoulder_drive() -> PivotCylinderDrive:
    """Shoulder rotating, 120 deg: a 25/12 mm cylinder between two pivots.

    L = 195-310 mm (stroke 115 mm, dead length 80 mm) between a = 255 mm on the
    shoulder base and b = 65 mm on the shoulder link; the end stops lie 2.2 deg
    beyond the +-60 deg limits and the moment arm stays >= 31 mm.
    """
    return PivotCylinderDrive(
        joint="shoulder_rotate",
        cylinder=HydraulicCylinder(bore=0.025, rod=0.012, stroke=0.115, dead_length=0.080,
                                   name="shoulder cylinder"),
        a=0.255, b=0.065, offset=math.radians(82.0),
        required_range=_range(PAPER_PRESET.shoulder_range),
        extends_with_angle=True, min_moment_arm=0.010)


def paper_lift_drive() -> RackPinionDrive:
    """Upper-arm lifting, 190 deg: a 32/16 mm cylinder driving a rack on a 25 mm pinion.

    190 deg cannot be turned by a cylinder between two pivots (less than 180 deg);
    90 mm of stroke on a 25 mm pitch radius give 206 deg. The cylinder extends
    when the arm lifts (negative angle), so holding a load is a push.
    """
    return RackPinionDrive(
        joint="upper_arm_lift",
        cylinder=HydraulicCylinder(bore=0.032, rod=0.016, stroke=0.090, dead_length=0.100,
                                   name="lift cylinder"),
        pitch_radius=0.025, stroke_at_zero=0.045,
        required_range=_range(PAPER_PRESET.lift_range), extends_with_angle=False)


def paper_elbow_drive() -> PivotCylinderDrive:
    """Elbow rotating, 135 deg: a 25/12 mm cylinder between two pivots.

    L = 190-290 mm (stroke 100 mm, dead length 90 mm) between a = 240 mm on the
    upper arm and b = 52.5 mm on the forearm; end stops 4.8 deg beyond the
    +-67.5 deg limits, moment arm >= 18 mm; holding the forearm up is a push.
    """
    return PivotCylinderDrive(
        joint="elbow_rotate",
        cylinder=HydraulicCylinder(bore=0.025, rod=0.012, stroke=0.100, dead_length=0.090,
                                   name="elbow cylinder"),
        a=0.240, b=0.0525, offset=math.radians(88.0),
        required_range=_range(PAPER_PRESET.elbow_range),
        extends_with_angle=False, min_moment_arm=0.010)


def paper_wrist_drive() -> GrooveCamDrive:
    """Wrist rotating, 180 deg: cylinder-1 (25/16 mm, through rod) and the groove cam.

    A 40 mm stroke and the lead ``lead_for_range(0.040, pi) = 80 mm`` give exactly
    the 180 deg of Table 40.1 (the end stops are the wrist's limits); the groove's
    mean radius of 30 mm makes a 23 deg helix. The rod is hollow: cylinder-2's
    push rod runs through it (Fig. 40.2).
    """
    stroke = 0.040
    wrist = PAPER_PRESET.wrist_range
    return GrooveCamDrive(
        joint="wrist_rotate",
        cylinder=HydraulicCylinder(bore=0.025, rod=0.016, stroke=stroke, dead_length=0.070,
                                   rod_sides=2, name="cylinder-1"),
        lead=lead_for_range(stroke, wrist.span), stroke_at_zero=stroke / 2.0,
        required_range=_range(wrist), cam_radius=0.030)


def paper_claw_drive() -> ClawDrive:
    """Claw, 0-45 deg: cylinder-2 (16/8 mm, stroke 10 mm), push rod and a 20 mm link.

    The rod runs on the forearm axis, ``jaw_gap / 2`` = 15 mm from the moving
    jaw's hinge; a 12 mm tail lever at -110 deg and a 20 mm link open the jaw by
    49 deg over the stroke; the grip contact is at mid-jaw (20 mm). Pulling closes.
    """
    lever, beta, link = 0.012, math.radians(-110.0), 0.020
    rod_offset = -PAPER_PRESET.jaw_gap / 2.0
    jx, jy = lever * math.cos(beta), lever * math.sin(beta)
    x_closed = jx - math.sqrt(link**2 - (jy - rod_offset) ** 2)
    return ClawDrive(
        joint="claw",
        cylinder=HydraulicCylinder(bore=0.016, rod=0.008, stroke=0.010, dead_length=0.050,
                                   name="cylinder-2"),
        lever=lever, lever_angle=beta, link_length=link, rod_offset=rod_offset,
        rod_retracted_x=round(x_closed - 0.0005, 6),  # 0.5 mm of stroke left when closed
        required_range=_range(PAPER_PRESET.claw_range),
        grip_radius=PAPER_PRESET.jaw_size[0] / 2.0, min_moment_arm=0.003)


@dataclass(frozen=True)
class ActuationPreset:
    """The five hydraulic drives of the arm and the supply pressure.

    Attributes:
        name: Preset name.
        supply_pressure: Supply pressure of the power unit [Pa] (reports compare
            the cylinders' load pressures with it).
        shoulder: Drive of ``shoulder_rotate``.
        lift: Drive of ``upper_arm_lift``.
        elbow: Drive of ``elbow_rotate``.
        wrist: Drive of ``wrist_rotate`` (the groove cam).
        claw: Drive of the claw (cylinder-2).
        sized_for: What the actuators were sized for (free text, for reports).
    """

    name: str = "paper"
    supply_pressure: float = SUPPLY_PRESSURE
    shoulder: JointDrive = field(default_factory=paper_shoulder_drive)
    lift: JointDrive = field(default_factory=paper_lift_drive)
    elbow: JointDrive = field(default_factory=paper_elbow_drive)
    wrist: JointDrive = field(default_factory=paper_wrist_drive)
    claw: ClawDrive = field(default_factory=paper_claw_drive)
    sized_for: str = ("the 650 mm design arm of Table 40.1 holding its 10 kg payload in water, "
                      "with the Table 40.1 ranges")

    def __post_init__(self) -> None:
        owner = f"ActuationPreset '{self.name}'"
        _checks.name("ActuationPreset", "name", self.name)
        object.__setattr__(self, "supply_pressure", _checks.positive(
            owner, "supply_pressure", self.supply_pressure))
        for slot in ("shoulder", "lift", "elbow", "wrist"):
            if not isinstance(getattr(self, slot), JointDrive):
                raise ActuationError(f"{owner}.{slot} must be a JointDrive, got "
                                     f"{getattr(self, slot)!r}")
        if not isinstance(self.claw, ClawDrive):
            raise ActuationError(f"{owner}.claw must be a ClawDrive, got {self.claw!r}")
        joints = [d.joint for d in self.drives]
        duplicates = sorted({j for j in joints if joints.count(j) > 1})
        if duplicates:
            raise ActuationError(f"{owner}: several drives for the joints {duplicates}")

    @property
    def drives(self) -> tuple[JointDrive, ...]:
        """All drives: shoulder, lift, elbow, wrist, claw."""
        return (self.shoulder, self.lift, self.elbow, self.wrist, self.claw)

    @property
    def joints(self) -> tuple[str, ...]:
        """Names of the driven joints, in the order of :attr:`drives`."""
        return tuple(d.joint for d in self.drives)

    def drive(self, joint: str) -> JointDrive:
        """The drive of a joint.

        Raises:
            ActuationError: for a joint without a drive, listing the driven ones.
        """
        for d in self.drives:
            if d.joint == joint:
                return d
        raise ActuationError(f"no actuator model for this joint in the actuation preset "
                             f"'{self.name}' (it drives {list(self.joints)})", joint=joint)

    def check_joint_limits(self, joint_names: Any, lower: Any, upper: Any) -> None:
        """Raise ActuationError unless every drive reaches the model's joint limits.

        Args:
            joint_names: Joint names of a model (e.g. ``UVMS.joint_names``).
            lower: Their lower limits [rad].
            upper: Their upper limits [rad].
        """
        for name, lo, hi in zip(joint_names, lower, upper):
            drive = self.drive(str(name))
            u_lo, u_hi = drive.usable_range()
            if float(lo) < u_lo - ANGLE_TOLERANCE or float(hi) > u_hi + ANGLE_TOLERANCE:
                raise ActuationError(
                    f"the model's limits [{math.degrees(float(lo)):+.2f}, "
                    f"{math.degrees(float(hi)):+.2f}] deg exceed the {drive.kind}'s usable range "
                    f"[{math.degrees(u_lo):+.2f}, {math.degrees(u_hi):+.2f}] deg", joint=str(name))


PAPER_ACTUATION = ActuationPreset()
"""The chosen drives of the paper's arm (docs/actuation.md)."""
