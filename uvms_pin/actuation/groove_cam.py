"""The groove-cam wrist (Fig. 40.2): pins in a helical groove turn the stroke into a rotation.

Cylinder-1 pushes pins along the axis of the outer barrel (straight slots keep
them from turning); the pins run in a helical groove of lead p (axial advance
per turn) on the groove cam, which therefore turns by

    theta = 2 pi (s - s_0) / p,    ds/dtheta = p / (2 pi),    F = 2 pi tau / p,

so the wrist's 180 deg (Table 40.1) over a stroke S needs ``p = 2 pi S / pi = 2 S``
(:func:`lead_for_range`). The helix angle, from the circumferential direction at
the groove's mean radius r_c, is ``lambda = atan(p / (2 pi r_c))``; with a pin-to-
flank friction coefficient mu = tan(rho), an axial force drives the cam with the
efficiency of a back-driven screw, ``eta = tan(lambda - rho) / tan(lambda)``
(:func:`helical_groove_efficiency`; self-locking when lambda <= rho). The drive's
``efficiency`` is 1 unless set, e.g. to that estimate.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import ClassVar

from uvms_pin.actuation import _checks
from uvms_pin.actuation._linear import LinearDrive
from uvms_pin.actuation.cylinder import HydraulicCylinder
from uvms_pin.actuation.errors import ActuationError

__all__ = ["GrooveCamDrive", "lead_for_range", "helical_groove_efficiency"]


def lead_for_range(stroke: float, span: float) -> float:
    """Groove lead p [m] that turns the cam by ``span`` over ``stroke``: 2 pi S / span.

    Args:
        stroke: Cylinder stroke S [m].
        span: Angle the cam must turn over the stroke [rad] (Table 40.1 wrist: pi).
    """
    s = _checks.positive("lead_for_range", "stroke", stroke)
    a = _checks.positive("lead_for_range", "span", span)
    return 2.0 * math.pi * s / a


def helical_groove_efficiency(lead: float, cam_radius: float, friction_coefficient: float
                              ) -> float:
    """Efficiency of an axial force turning the cam: tan(lambda - rho) / tan(lambda).

    Args:
        lead: Groove lead p [m].
        cam_radius: Mean radius of the groove r_c [m].
        friction_coefficient: Pin-to-flank friction coefficient mu >= 0 (rho = atan mu).

    Returns:
        eta in (0, 1] (1 for mu = 0).

    Raises:
        ActuationError: when the groove self-locks (lambda <= rho).
    """
    p = _checks.positive("helical_groove_efficiency", "lead", lead)
    r = _checks.positive("helical_groove_efficiency", "cam_radius", cam_radius)
    mu = _checks.nonnegative("helical_groove_efficiency", "friction_coefficient",
                             friction_coefficient)
    lam = math.atan(p / (2.0 * math.pi * r))
    rho = math.atan(mu)
    if lam <= rho:
        raise ActuationError(
            f"the groove self-locks: helix angle {math.degrees(lam):.2f} deg <= friction "
            f"angle {math.degrees(rho):.2f} deg (lead {1e3 * p:g} mm, radius {1e3 * r:g} mm, "
            f"mu = {mu:g})")
    return math.tan(lam - rho) / math.tan(lam)


@dataclass(frozen=True)
class GrooveCamDrive(LinearDrive):
    """Cylinder-1 and the helical groove cam of the wrist (module docstring).

    Attributes:
        joint: Joint name in the dynamics model (the wrist rotation).
        cylinder: Cylinder-1, driving the pins axially.
        lead: Groove lead p [m]: axial pin travel per turn of the cam.
        stroke_at_zero: Stroke at zero wrist angle s_0 [m], in [0, stroke].
        required_range: Wrist angles (lower, upper) the drive must reach [rad].
        cam_radius: Mean radius of the helical groove r_c [m] (sets the helix angle).
        extends_with_angle: True if the cylinder extends as the wrist angle grows
            (right-handed groove), False for a left-handed one.
        efficiency: Mechanical efficiency eta in (0, 1]; 1 by default, see
            :func:`helical_groove_efficiency` for an estimate.
    """

    kind: ClassVar[str] = "groove cam"

    joint: str
    cylinder: HydraulicCylinder
    lead: float
    stroke_at_zero: float
    required_range: tuple[float, float]
    cam_radius: float
    extends_with_angle: bool = True
    efficiency: float = 1.0

    def __post_init__(self) -> None:
        self._check_common()
        for field in ("lead", "cam_radius"):
            object.__setattr__(self, field, _checks.positive(
                "GrooveCamDrive", field, getattr(self, field), self.joint))
        self._check_linear()
        self._check_coverage()

    @property
    def ratio(self) -> float:
        """ds/dtheta = sigma p / (2 pi) [m/rad]."""
        return self.sigma * self.lead / (2.0 * math.pi)

    @property
    def helix_angle(self) -> float:
        """Helix angle lambda = atan(p / (2 pi r_c)) from the circumferential direction [rad]."""
        return math.atan(self.lead / (2.0 * math.pi * self.cam_radius))

    @property
    def angle_per_stroke(self) -> float:
        """Cam rotation over the full stroke, 2 pi S / p [rad]."""
        return 2.0 * math.pi * self.cylinder.stroke / self.lead

    def describe(self) -> str:
        """One line: cylinder-1 and the groove."""
        c = self.cylinder
        return (f"{c.name} {1e3 * c.bore:g}/{1e3 * c.rod:g} mm, stroke {1e3 * c.stroke:g} mm, "
                f"groove lead {1e3 * self.lead:g} mm at radius {1e3 * self.cam_radius:g} mm "
                f"(helix {math.degrees(self.helix_angle):.1f} deg, "
                f"{math.degrees(self.angle_per_stroke):.1f} deg per stroke)")
