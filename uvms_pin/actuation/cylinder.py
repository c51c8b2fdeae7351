"""A double-acting hydraulic cylinder: lengths, piston areas, pressure, flow.

Sign convention (everywhere in :mod:`uvms_pin.actuation`): a **positive force
pushes** (the cylinder extends against the load, the cap side is pressurized),
a negative force pulls (the rod side, the annulus, is pressurized). The stroke
``s`` is measured from the fully retracted position, ``0 <= s <= stroke``, and the
pin-to-pin length is ``L = retracted_length + s``.

Areas: cap side ``pi D^2 / 4``, rod side (annulus) ``pi (D^2 - d^2) / 4`` for a
single-rod cylinder; a through-rod cylinder (``rod_sides=2``, the rod leaves at
both ends, as the wrist's cylinder-1 around cylinder-2 in Fig. 40.2) has the
annulus on both sides.

Pressures are load pressures: the pressure in the working chamber above that in
the other chamber, which is connected to the (depth-compensated) return, so they
compare directly with the supply pressure of the power unit.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from uvms_pin.actuation import _checks
from uvms_pin.actuation.errors import ActuationError

__all__ = ["HydraulicCylinder"]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class HydraulicCylinder:
    """Geometry of a double-acting hydraulic cylinder.

    Attributes:
        bore: Piston (bore) diameter D [m].
        rod: Rod diameter d [m], 0 < d < D.
        stroke: Stroke [m]: extended length minus retracted length.
        dead_length: Retracted pin-to-pin length minus the stroke [m] (pivot eyes,
            piston, gland): ``retracted_length = stroke + dead_length``. Because the
            body must hold the rod's stroke, ``extended_length < 2 retracted_length``.
        rod_sides: 1 for a single-rod (differential) cylinder, 2 for a through-rod
            cylinder (equal annular areas on both sides).
        name: Label used in messages and reports (e.g. ``"cylinder-1"``).
    """

    bore: float
    rod: float
    stroke: float
    dead_length: float
    rod_sides: int = 1
    name: str = "cylinder"

    def __post_init__(self) -> None:
        owner = f"HydraulicCylinder '{self.name}'"
        _checks.name("HydraulicCylinder", "name", self.name)
        for field in ("bore", "rod", "stroke", "dead_length"):
            object.__setattr__(self, field, _checks.positive(owner, field, getattr(self, field)))
        if not self.rod < self.bore:
            raise ActuationError(
                f"{owner}: the rod diameter {self.rod!r} m must be smaller than the bore "
                f"{self.bore!r} m")
        if self.rod_sides not in (1, 2):
            raise ActuationError(f"{owner}.rod_sides must be 1 or 2, got {self.rod_sides!r}")

    # -------------------------------------------------------------- geometry
    @property
    def retracted_length(self) -> float:
        """Pin-to-pin length fully retracted, L_min [m]."""
        return self.stroke + self.dead_length

    @property
    def extended_length(self) -> float:
        """Pin-to-pin length fully extended, L_max [m]."""
        return 2.0 * self.stroke + self.dead_length

    @property
    def bore_area(self) -> float:
        """Piston area pi D^2 / 4 [m^2]."""
        return math.pi * self.bore**2 / 4.0

    @property
    def annulus_area(self) -> float:
        """Annulus area pi (D^2 - d^2) / 4 [m^2]."""
        return math.pi * (self.bore**2 - self.rod**2) / 4.0

    @property
    def push_area(self) -> float:
        """Area the pressure acts on when pushing (extending) [m^2]."""
        return self.bore_area if self.rod_sides == 1 else self.annulus_area

    @property
    def pull_area(self) -> float:
        """Area the pressure acts on when pulling (retracting) [m^2]."""
        return self.annulus_area

    @property
    def swept_volume(self) -> float:
        """Oil volume to extend fully, push_area * stroke [m^3]."""
        return self.push_area * self.stroke

    # ------------------------------------------------------------ hydraulics
    def working_area(self, force: ArrayLike) -> FloatArray:
        """Area of the pressurized chamber for a force [m^2] (push area for F >= 0)."""
        f = np.asarray(force, dtype=np.float64)
        return np.where(f >= 0.0, self.push_area, self.pull_area)

    def pressure(self, force: ArrayLike) -> FloatArray:
        """Load pressure that produces ``force`` [Pa], >= 0.

        Args:
            force: Cylinder force [N], positive pushing (cap side), negative pulling.

        Returns:
            ``F / push_area`` for F >= 0, ``-F / pull_area`` for F < 0 [Pa].
        """
        f = np.asarray(force, dtype=np.float64)
        return np.abs(f) / self.working_area(f)

    def flow(self, force: ArrayLike, stroke_rate: ArrayLike) -> FloatArray:
        """Oil flow into the pressurized chamber [m^3/s].

        Positive when the supply feeds the working chamber (the cylinder does
        work on the load), negative when the load pushes oil back out of it.

        Args:
            force: Cylinder force [N] (positive pushing); it selects the chamber.
            stroke_rate: ds/dt [m/s] (positive extending).

        Returns:
            ``push_area * s_dot`` when pushing, ``-pull_area * s_dot`` when pulling;
            ``pressure * flow`` equals ``force * stroke_rate``.
        """
        f = np.asarray(force, dtype=np.float64)
        sd = np.asarray(stroke_rate, dtype=np.float64)
        return np.where(f >= 0.0, self.push_area * sd, -self.pull_area * sd)

    def force_capacity(self, pressure: float) -> tuple[float, float]:
        """Largest push and pull forces at a load pressure [N] (both >= 0).

        Args:
            pressure: Available load pressure [Pa], > 0.
        """
        p = _checks.positive(f"HydraulicCylinder '{self.name}'", "pressure", pressure)
        return p * self.push_area, p * self.pull_area
