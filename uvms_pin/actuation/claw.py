"""The claw drive: cylinder-2 opens and closes the moving jaw through a push rod and a link.

Fig. 40.2 embodies cylinder-2 in the wrist, along the forearm axis, so its rod
moves axially; the bundled model's claw is one moving jaw hinged on the ``claw``
joint (about z of the wrist, 0 = closed, positive opens) and one fixed jaw. The
mechanism chosen here is a slider-crank: in the claw joint's frame (hinge H at
the origin, the closed jaw along +x, opening towards +y),

* the rod-end pin P = (x_r + s, y_r) slides along the rod's line y = y_r (the
  forearm axis lies at y_r = -jaw_gap / 2 from the moving jaw's hinge);
* the jaw's tail pin J = e (cos(theta + beta), sin(theta + beta)) sits on a lever
  of length e behind the hinge;
* a link of length c joins P and J, so ``(J_x - x_P)^2 + (J_y - y_r)^2 = c^2`` and

      s(theta) = J_x - sqrt(c^2 - (J_y - y_r)^2) - x_r,
      ds/dtheta = -J_y + (J_y - y_r) J_x / sqrt(c^2 - (J_y - y_r)^2).

The usable range is where the link reaches (its angle to the rod's line below
``max_link_angle``, so the rod's side load ``F tan`` stays bounded), the moment
arm |ds/dtheta| is at least ``min_moment_arm`` and the stroke is inside
[0, stroke]. With the default geometry the cylinder pulls to close the jaw: the
rod is in tension while gripping (no buckling) and the grip uses the rod side.

Grip: a jaw normal force N on the object at ``grip_radius`` l from the hinge needs
the closing torque ``tau = -N l`` about the claw axis.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import ClassVar

import numpy as np
import scipy.optimize
from numpy.typing import ArrayLike, NDArray

from uvms_pin.actuation import _checks
from uvms_pin.actuation.cylinder import HydraulicCylinder
from uvms_pin.actuation.drive import JointDrive, valid_interval
from uvms_pin.actuation.errors import ActuationError

__all__ = ["ClawDrive"]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class ClawDrive(JointDrive):
    """Cylinder-2, push rod and link opening the moving jaw (module docstring).

    Attributes:
        joint: Joint name of the moving jaw (the bundled model's ``claw``).
        cylinder: Cylinder-2.
        lever: Tail lever e from the hinge to the jaw's link pin J [m].
        lever_angle: Angle beta of the tail lever from the closed jaw's direction
            (+x of the claw frame) [rad].
        link_length: Length c of the link P-J [m].
        rod_offset: y_r, the rod line's distance from the hinge along y of the
            claw frame [m] (negative: towards the forearm axis).
        rod_retracted_x: x of the rod-end pin P at zero stroke [m].
        required_range: Jaw openings (lower, upper) the drive must reach [rad].
        grip_radius: Distance l from the hinge to the grip contact on the jaw [m].
        max_link_angle: Largest angle between the link and the rod's line [rad],
            in (0, pi/2).
        min_moment_arm: Smallest acceptable |ds/dtheta| [m/rad], > 0.
        efficiency: Mechanical efficiency eta in (0, 1].
    """

    kind: ClassVar[str] = "claw push rod and link"

    joint: str
    cylinder: HydraulicCylinder
    lever: float
    lever_angle: float
    link_length: float
    rod_offset: float
    rod_retracted_x: float
    required_range: tuple[float, float]
    grip_radius: float
    max_link_angle: float = math.radians(45.0)
    min_moment_arm: float = 1e-3
    efficiency: float = 1.0

    def __post_init__(self) -> None:
        self._check_common()
        owner = "ClawDrive"
        for field in ("lever", "link_length", "grip_radius", "min_moment_arm"):
            object.__setattr__(self, field, _checks.positive(owner, field, getattr(self, field),
                                                             self.joint))
        for field in ("lever_angle", "rod_offset", "rod_retracted_x"):
            object.__setattr__(self, field, _checks.number(owner, field, getattr(self, field),
                                                           self.joint))
        gamma = _checks.number(owner, "max_link_angle", self.max_link_angle, self.joint)
        if not 0.0 < gamma < math.pi / 2.0:
            raise ActuationError(f"{owner}.max_link_angle must be in (0, pi/2) rad, got "
                                 f"{gamma!r}", joint=self.joint)
        object.__setattr__(self, "max_link_angle", gamma)
        self._check_coverage()

    # ------------------------------------------------------------- geometry
    def tail_pin(self, theta: ArrayLike) -> tuple[FloatArray, FloatArray]:
        """Jaw link pin J = e (cos(theta + beta), sin(theta + beta)) in the claw frame [m]."""
        angle = np.asarray(theta, dtype=np.float64) + self.lever_angle
        return self.lever * np.cos(angle), self.lever * np.sin(angle)

    def _reach(self, theta: ArrayLike) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
        jx, jy = self.tail_pin(theta)
        dy = jy - self.rod_offset
        with np.errstate(invalid="ignore"):
            w = np.sqrt(self.link_length**2 - dy * dy)
        return jx, jy, dy, w

    def link_angle(self, theta: ArrayLike) -> FloatArray:
        """Angle of the link to the rod's line [rad] (NaN where the link cannot reach)."""
        _, _, dy, _ = self._reach(theta)
        with np.errstate(invalid="ignore"):
            return np.arcsin(np.abs(dy) / self.link_length)

    def stroke(self, theta: ArrayLike) -> FloatArray:
        """Stroke s [m] at jaw opening theta [rad] (NaN where the link cannot reach)."""
        jx, _, _, w = self._reach(theta)
        return jx - w - self.rod_retracted_x

    def stroke_derivative(self, theta: ArrayLike) -> FloatArray:
        """ds/dtheta = -J_y + (J_y - y_r) J_x / sqrt(c^2 - (J_y - y_r)^2) [m/rad]."""
        jx, jy, dy, w = self._reach(theta)
        return -jy + dy * jx / w

    def _valid(self, theta: float) -> bool:
        gamma = float(self.link_angle(theta))
        if not gamma <= self.max_link_angle:  # also False for NaN
            return False
        s = float(self.stroke(theta))
        k = float(self.stroke_derivative(theta))
        return 0.0 <= s <= self.cylinder.stroke and abs(k) >= self.min_moment_arm

    def usable_range(self) -> tuple[float, float]:
        """Jaw openings (lower, upper) [rad] around the required range's middle."""
        lo, hi = self.required_range
        start = 0.5 * (lo + hi)
        if not self._valid(start):
            raise ActuationError(
                f"the claw mechanism does not work at the middle of its range, "
                f"{math.degrees(start):.2f} deg (stroke {1e3 * float(self.stroke(start)):.2f} mm "
                f"of {1e3 * self.cylinder.stroke:g} mm, link angle "
                f"{math.degrees(float(self.link_angle(start))):.1f} deg, moment arm "
                f"{1e3 * abs(float(self.stroke_derivative(start))):.2f} mm)", joint=self.joint)
        return valid_interval(self._valid, start, (start - math.pi, start + math.pi))

    def angle(self, stroke: ArrayLike) -> FloatArray:
        """Jaw opening [rad] at stroke s [m] (inverted numerically in the usable range)."""
        lo, hi = self.usable_range()
        s = np.asarray(stroke, dtype=np.float64)
        out = np.empty(s.shape)
        for idx, value in np.ndenumerate(s):
            f_lo = float(self.stroke(lo)) - value
            f_hi = float(self.stroke(hi)) - value
            if f_lo * f_hi > 0.0:
                raise ActuationError(f"stroke {1e3 * value:.3f} mm is outside the claw's "
                                     "usable range", joint=self.joint)
            out[idx] = scipy.optimize.brentq(lambda th, v=value: float(self.stroke(th)) - v,
                                             lo, hi, xtol=1e-14)
        return out

    def grip_torque(self, grip_force: ArrayLike) -> FloatArray:
        """Claw torque [N m] pressing the jaw on the object with ``grip_force`` [N]: -N l."""
        return -np.asarray(grip_force, dtype=np.float64) * self.grip_radius

    def grip_cylinder_force(self, grip_force: ArrayLike, opening: ArrayLike) -> FloatArray:
        """Cylinder-2 force [N] (positive pushing) for a grip force [N] at an opening [rad]."""
        return self.cylinder_force(opening, self.grip_torque(grip_force))

    def describe(self) -> str:
        """One line: cylinder-2 and the linkage."""
        c = self.cylinder
        return (f"{c.name} {1e3 * c.bore:g}/{1e3 * c.rod:g} mm, stroke {1e3 * c.stroke:g} mm, "
                f"tail lever {1e3 * self.lever:g} mm at {math.degrees(self.lever_angle):g} deg, "
                f"link {1e3 * self.link_length:g} mm, rod line y = {1e3 * self.rod_offset:g} mm")
