"""A linear cylinder between two pivots: the triangle drive of the arm joints.

In the plane normal to the joint axis, the joint axis O, a pivot A fixed on the
parent link at distance ``a`` from O and a pivot B on the child link at distance
``b`` make a triangle whose side AB is the cylinder. With phi the angle AOB,

    L(theta) = sqrt(a^2 + b^2 - 2 a b cos(phi)),   phi = offset + sigma theta,

(law of cosines), sigma = +1 when the cylinder extends as the joint angle grows
and -1 otherwise, and

    dL/dtheta = sigma a b sin(phi) / L,

whose magnitude is the moment arm: the distance from O to the cylinder's line.
The length is monotonic only between the two dead points phi = 0 and phi = pi
(A, O, B aligned, zero moment arm), so **one such cylinder turns a joint by less
than 180 deg**; in practice much less, since the moment arm near the dead points
is too small to be useful (``min_moment_arm``) and ``L_max < 2 L_min``. The usable
range is where ``L_min <= L <= L_max`` and the moment arm is at least
``min_moment_arm``, on the branch 0 < phi < pi.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import ClassVar

import numpy as np
from numpy.typing import ArrayLike, NDArray

from uvms_pin.actuation import _checks
from uvms_pin.actuation.cylinder import HydraulicCylinder
from uvms_pin.actuation.drive import JointDrive
from uvms_pin.actuation.errors import ActuationError

__all__ = ["PivotCylinderDrive"]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class PivotCylinderDrive(JointDrive):
    """A cylinder pinned to the parent at A and to the child at B (module docstring).

    Attributes:
        joint: Joint name in the dynamics model.
        cylinder: The cylinder (its retracted and extended lengths are L_min, L_max).
        a: Distance of the parent pivot A from the joint axis [m].
        b: Distance of the child pivot B from the joint axis [m].
        offset: Angle AOB at zero joint angle [rad], in (0, pi).
        required_range: Joint angles (lower, upper) the drive must reach [rad].
        extends_with_angle: True if the cylinder lengthens as the joint angle grows
            (sigma = +1), False otherwise.
        min_moment_arm: Smallest acceptable moment arm [m] (keeps the drive away
            from its dead points), > 0.
        efficiency: Mechanical efficiency eta in (0, 1] (pivot and seal friction).
    """

    kind: ClassVar[str] = "cylinder between two pivots"

    joint: str
    cylinder: HydraulicCylinder
    a: float
    b: float
    offset: float
    required_range: tuple[float, float]
    extends_with_angle: bool = True
    min_moment_arm: float = 1e-3
    efficiency: float = 1.0

    def __post_init__(self) -> None:
        self._check_common()
        owner = "PivotCylinderDrive"
        for field in ("a", "b", "min_moment_arm"):
            object.__setattr__(self, field, _checks.positive(owner, field, getattr(self, field),
                                                             self.joint))
        offset = _checks.number(owner, "offset", self.offset, self.joint)
        if not 0.0 < offset < math.pi:
            raise ActuationError(f"{owner}.offset (the angle AOB at zero joint angle) must be "
                                 f"in (0, pi) rad, got {offset!r}", joint=self.joint)
        object.__setattr__(self, "offset", offset)
        if not isinstance(self.extends_with_angle, bool):
            raise ActuationError(f"{owner}.extends_with_angle must be True or False, got "
                                 f"{self.extends_with_angle!r}", joint=self.joint)
        self._phi_limits()  # raises when no angle at all is usable
        self._check_coverage()

    # ------------------------------------------------------------- geometry
    @property
    def sigma(self) -> float:
        """+1 if the cylinder extends with the joint angle, else -1."""
        return 1.0 if self.extends_with_angle else -1.0

    def phi(self, theta: ArrayLike) -> FloatArray:
        """Angle AOB [rad] at joint angle theta [rad]."""
        return self.offset + self.sigma * np.asarray(theta, dtype=np.float64)

    def _length_of_phi(self, phi: ArrayLike) -> FloatArray:
        a, b = self.a, self.b
        return np.sqrt(a * a + b * b - 2.0 * a * b * np.cos(phi))

    def _phi_of_length(self, length: float) -> float:
        a, b = self.a, self.b
        return math.acos(min(1.0, max(-1.0, (a * a + b * b - length * length) / (2.0 * a * b))))

    def cylinder_length(self, theta: ArrayLike) -> FloatArray:
        """Pin-to-pin length |AB| [m] at joint angle theta [rad] (law of cosines)."""
        return self._length_of_phi(self.phi(theta))

    def stroke(self, theta: ArrayLike) -> FloatArray:
        """Stroke L(theta) - L_min [m] at joint angle theta [rad]."""
        return self.cylinder_length(theta) - self.cylinder.retracted_length

    def stroke_derivative(self, theta: ArrayLike) -> FloatArray:
        """ds/dtheta = sigma a b sin(phi) / L [m/rad]."""
        phi = self.phi(theta)
        return self.sigma * self.a * self.b * np.sin(phi) / self._length_of_phi(phi)

    def moment_arm(self, theta: ArrayLike) -> FloatArray:
        """Distance of the joint axis from the cylinder's line [m], |ds/dtheta|."""
        return np.abs(self.stroke_derivative(theta))

    def angle(self, stroke: ArrayLike) -> FloatArray:
        """Joint angle [rad] at stroke s [m], on the branch 0 < phi < pi."""
        a, b = self.a, self.b
        length = self.cylinder.retracted_length + np.asarray(stroke, dtype=np.float64)
        phi = np.arccos(np.clip((a * a + b * b - length * length) / (2.0 * a * b), -1.0, 1.0))
        return self.sigma * (phi - self.offset)

    # --------------------------------------------------------------- ranges
    def _phi_limits(self) -> tuple[float, float]:
        """Usable interval of phi [rad] from the cylinder lengths and the moment arm."""
        a, b, m = self.a, self.b, self.min_moment_arm
        l_min, l_max = self.cylinder.retracted_length, self.cylinder.extended_length
        shortest, longest = abs(a - b), a + b
        if l_min >= longest or l_max <= shortest:
            raise ActuationError(
                f"the cylinder's length range [{1e3 * l_min:.1f}, {1e3 * l_max:.1f}] mm does "
                f"not meet the pivot triangle's [{1e3 * shortest:.1f}, {1e3 * longest:.1f}] mm "
                f"(a = {1e3 * a:g} mm, b = {1e3 * b:g} mm)", joint=self.joint)
        if m >= min(a, b):
            raise ActuationError(
                f"min_moment_arm {1e3 * m:g} mm is not below the largest moment arm of the "
                f"pivots, min(a, b) = {1e3 * min(a, b):g} mm", joint=self.joint)
        phi_short = self._phi_of_length(l_min) if l_min > shortest else 0.0
        phi_long = self._phi_of_length(l_max) if l_max < longest else math.pi
        # moment arm = m  <=>  cos(phi) = (m^2 +- sqrt((a^2 - m^2)(b^2 - m^2))) / (a b)
        root = math.sqrt((a * a - m * m) * (b * b - m * m))
        phi_m1 = math.acos(min(1.0, (m * m + root) / (a * b)))
        phi_m2 = math.acos(max(-1.0, (m * m - root) / (a * b)))
        lo, hi = max(phi_short, phi_m1), min(phi_long, phi_m2)
        if not lo < hi:
            raise ActuationError(
                f"no joint angle is usable: the cylinder's lengths allow phi in "
                f"[{math.degrees(phi_short):.2f}, {math.degrees(phi_long):.2f}] deg but the "
                f"moment arm is >= {1e3 * m:g} mm only for phi in [{math.degrees(phi_m1):.2f}, "
                f"{math.degrees(phi_m2):.2f}] deg", joint=self.joint)
        return lo, hi

    def usable_range(self) -> tuple[float, float]:
        """Joint angles (lower, upper) [rad] with L_min <= L <= L_max and arm >= min."""
        lo, hi = self._phi_limits()
        if self.extends_with_angle:
            return lo - self.offset, hi - self.offset
        return self.offset - hi, self.offset - lo

    def describe(self) -> str:
        """One line: cylinder and pivots."""
        c = self.cylinder
        return (f"{c.name} {1e3 * c.bore:g}/{1e3 * c.rod:g} mm, L {1e3 * c.retracted_length:g}-"
                f"{1e3 * c.extended_length:g} mm, pivots a = {1e3 * self.a:g} mm, b = "
                f"{1e3 * self.b:g} mm, offset {math.degrees(self.offset):g} deg")

    def _coverage_hint(self) -> str:
        lo, hi = self.required_range
        if hi - lo >= math.pi:
            return ("; a cylinder between two pivots turns a joint by less than 180 deg (its "
                    "length is monotonic only between the two dead points): use a "
                    "RackPinionDrive or a linkage")
        phi = self.phi(np.array([lo, hi]))
        need = np.sort(self._length_of_phi(phi))
        return (f"; the required range needs lengths {1e3 * need[0]:.1f}-{1e3 * need[1]:.1f} mm "
                f"and a moment arm >= {1e3 * self.min_moment_arm:g} mm, the cylinder gives "
                f"{1e3 * self.cylinder.retracted_length:.1f}-"
                f"{1e3 * self.cylinder.extended_length:.1f} mm")
