"""A cylinder driving a rack on a pinion: the drive for spans of 180 deg and more.

The cylinder's rod carries a rack meshing with a pinion of pitch radius r on the
joint axis (a rack-and-pinion rotary actuator, as used on hydraulic arms when a
joint turns further than a cylinder between two pivots can turn it, which is
less than 180 deg). The stroke is proportional to the angle,

    s = s_0 + sigma r theta,     ds/dtheta = sigma r,     F = tau / (sigma r),

with a constant moment arm r over the whole range, no dead point, and a range
``stroke / r`` limited only by the stroke. The upper-arm lifting joint's 190 deg
(Table 40.1) uses it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import ClassVar

from uvms_pin.actuation import _checks
from uvms_pin.actuation._linear import LinearDrive
from uvms_pin.actuation.cylinder import HydraulicCylinder

__all__ = ["RackPinionDrive"]


@dataclass(frozen=True)
class RackPinionDrive(LinearDrive):
    """A cylinder-driven rack on a pinion of pitch radius r (module docstring).

    Attributes:
        joint: Joint name in the dynamics model.
        cylinder: The cylinder whose rod carries the rack.
        pitch_radius: Pitch radius r of the pinion [m].
        stroke_at_zero: Stroke at zero joint angle s_0 [m], in [0, stroke].
        required_range: Joint angles (lower, upper) the drive must reach [rad].
        extends_with_angle: True if the cylinder extends as the joint angle grows.
        efficiency: Mechanical efficiency eta in (0, 1] (gear mesh, rack guide, seals).
    """

    kind: ClassVar[str] = "rack and pinion"

    joint: str
    cylinder: HydraulicCylinder
    pitch_radius: float
    stroke_at_zero: float
    required_range: tuple[float, float]
    extends_with_angle: bool = True
    efficiency: float = 1.0

    def __post_init__(self) -> None:
        self._check_common()
        object.__setattr__(self, "pitch_radius", _checks.positive(
            "RackPinionDrive", "pitch_radius", self.pitch_radius, self.joint))
        self._check_linear()
        self._check_coverage()

    @property
    def ratio(self) -> float:
        """ds/dtheta = sigma r [m/rad]."""
        return self.sigma * self.pitch_radius

    def describe(self) -> str:
        """One line: cylinder and pinion."""
        c = self.cylinder
        return (f"{c.name} {1e3 * c.bore:g}/{1e3 * c.rod:g} mm, stroke {1e3 * c.stroke:g} mm, "
                f"pinion pitch radius {1e3 * self.pitch_radius:g} mm "
                f"({math.degrees(c.stroke / self.pitch_radius):.1f} deg per stroke)")
