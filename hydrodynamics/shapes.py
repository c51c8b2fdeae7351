"""Hydrodynamic shapes: the paper's cuboid vehicle and cylinder links, and a sphere.

Each shape is centered at its own origin with the URDF's axis conventions: a box
of ``size = (lx, ly, lz)`` along x, y, z; a cylinder of ``radius`` and ``length``
along z; a sphere. The paper (section 40.3.1) models the vehicle as a cuboid and
each link as a cylinder.

Added mass (6x6, linear first, about the shape center, shape axes) and default
drag coefficients, with their sources:

* Cylinder, transverse: ``rho pi r^2 L`` (strip theory with the 2D potential-flow
  added mass of a circle, C_A = 1; DNV-RP-C205 Table A-1). Rotation about a
  transverse axis through the center: ``rho pi r^2 L^3 / 12`` (the same strips
  integrated with their lever arm). Rotation about the axis: none (an ideal fluid
  exerts no tangential stress). Axial: strip theory gives none; we use the axial
  added mass of the equivalent spheroid (semi-axes L/2 and r) from Lamb's
  k-factors (:mod:`hydrodynamics.ellipsoid`). UUV Simulator and Stonefish write
  this term as ``rho pi r^2``, which is not even a mass; we avoid that bug.
* Cuboid: the ellipsoid of equal volume whose semi-axes are proportional to the
  box's edges, ``a_i = (6/pi)^(1/3) l_i / 2``, with Lamb's coefficients (the same
  route MuJoCo's ellipsoid fluid model takes). For a cube this gives
  ``C_A = 0.5`` against 0.67 in DNV-RP-C205 Table A-2: the equivalent ellipsoid
  underestimates a sharp-edged box by about a quarter; override with an explicit
  ``<added_mass>`` in the URDF where better data exist.
* Sphere: ``rho V / 2`` in translation, nothing in rotation (Lamb section 92).

Drag coefficients (defaults, overridable per link with ``<drag coefficient>``):
cylinder in cross-flow 1.1 (DNV-RP-C205: 1.0-1.2 for a smooth cylinder in
sub-critical flow); cuboid face 1.05 (Hoerner, Fluid-Dynamic Drag, 1965, cube
face-on); sphere 0.47 (Hoerner 1965, sub-critical Reynolds number).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import ClassVar

import numpy as np
from numpy.typing import NDArray

from hydrodynamics._checks import bounded_positive, finite_vector, positive
from hydrodynamics.ellipsoid import ellipsoid_added_mass

__all__ = ["MIN_DIMENSION", "MAX_DIMENSION", "Shape", "Cuboid", "Cylinder", "Sphere"]

MIN_DIMENSION = 1.0e-6
"""Smallest edge, radius or length of a shape [m] (1 micrometre): below it a volume
(down to 1e-18 m^3) and the added-mass products would approach underflow."""

MAX_DIMENSION = 1.0e6
"""Largest edge, radius or length of a shape [m] (1000 km): the volume stays below
1e18 m^3 and every added-mass entry (up to rho V L^2) finite."""


def _dimension(name: str, value: float, where: str) -> float:
    return bounded_positive(name, value, MIN_DIMENSION, MAX_DIMENSION, where, "m")

FloatArray = NDArray[np.float64]

_EQUAL_VOLUME_ELLIPSOID_SCALE = (6.0 / math.pi) ** (1.0 / 3.0)


class Shape:
    """Common interface of the hydrodynamic shapes (centered at their own origin)."""

    kind: ClassVar[str] = "shape"
    default_drag_coefficient: ClassVar[float] = 1.0

    @property
    def volume(self) -> float:
        """Displaced volume [m^3]."""
        raise NotImplementedError

    @property
    def center_of_buoyancy(self) -> FloatArray:
        """Centroid of the displaced volume in the shape frame [m], shape (3,)."""
        return np.zeros(3)

    @property
    def projected_areas(self) -> FloatArray:
        """Frontal areas seen along the shape's x, y and z axes [m^2], shape (3,)."""
        raise NotImplementedError

    def added_mass(self, rho: float) -> FloatArray:
        """6x6 added mass about the shape center in shape axes (linear first).

        Args:
            rho: Fluid density [kg/m^3].

        Returns:
            Symmetric positive semi-definite matrix, shape (6, 6).
        """
        raise NotImplementedError


@dataclass(frozen=True)
class Cuboid(Shape):
    """Rectangular box, the paper's vehicle shape.

    Attributes:
        size: Edge lengths (lx, ly, lz) along the shape's x, y, z [m].
    """

    size: tuple[float, float, float]
    kind: ClassVar[str] = "box"
    default_drag_coefficient: ClassVar[float] = 1.05

    def __post_init__(self) -> None:
        vec = finite_vector("size", self.size, 3, "Cuboid: ")
        sizes = tuple(_dimension(n, x, "Cuboid: ") for n, x in zip(("lx", "ly", "lz"), vec))
        object.__setattr__(self, "size", sizes)

    @property
    def volume(self) -> float:
        """Volume lx ly lz [m^3]."""
        lx, ly, lz = self.size
        return lx * ly * lz

    @property
    def projected_areas(self) -> FloatArray:
        """(ly lz, lx lz, lx ly) [m^2]."""
        lx, ly, lz = self.size
        return np.array([ly * lz, lx * lz, lx * ly])

    def added_mass(self, rho: float) -> FloatArray:
        """Added mass of the equal-volume ellipsoid (see module docstring)."""
        rho = positive("rho", rho, "Cuboid: ")
        semi = [_EQUAL_VOLUME_ELLIPSOID_SCALE * 0.5 * x for x in self.size]
        return ellipsoid_added_mass(semi[0], semi[1], semi[2], rho)


@dataclass(frozen=True)
class Cylinder(Shape):
    """Circular cylinder with its axis along the shape's z, the paper's link shape.

    Attributes:
        radius: Radius r [m].
        length: Length L along z [m].
    """

    radius: float
    length: float
    kind: ClassVar[str] = "cylinder"
    default_drag_coefficient: ClassVar[float] = 1.1

    def __post_init__(self) -> None:
        object.__setattr__(self, "radius", _dimension("radius", self.radius, "Cylinder: "))
        object.__setattr__(self, "length", _dimension("length", self.length, "Cylinder: "))

    @property
    def volume(self) -> float:
        """Volume pi r^2 L [m^3]."""
        return math.pi * self.radius**2 * self.length

    @property
    def projected_areas(self) -> FloatArray:
        """(2 r L, 2 r L, pi r^2) [m^2]."""
        side = 2.0 * self.radius * self.length
        return np.array([side, side, math.pi * self.radius**2])

    def added_mass(self, rho: float) -> FloatArray:
        """Strip-theory transverse terms plus the equivalent spheroid's axial term."""
        rho = positive("rho", rho, "Cylinder: ")
        r, L = self.radius, self.length
        transverse = rho * math.pi * r * r * L
        rotational = transverse * L * L / 12.0
        axial = ellipsoid_added_mass(r, r, 0.5 * L, rho)[2, 2]
        return np.diag([transverse, transverse, axial, rotational, rotational, 0.0])


@dataclass(frozen=True)
class Sphere(Shape):
    """Sphere.

    Attributes:
        radius: Radius r [m].
    """

    radius: float
    kind: ClassVar[str] = "sphere"
    default_drag_coefficient: ClassVar[float] = 0.47

    def __post_init__(self) -> None:
        object.__setattr__(self, "radius", _dimension("radius", self.radius, "Sphere: "))

    @property
    def volume(self) -> float:
        """Volume 4/3 pi r^3 [m^3]."""
        return 4.0 / 3.0 * math.pi * self.radius**3

    @property
    def projected_areas(self) -> FloatArray:
        """Pi r^2 along every axis [m^2]."""
        return np.full(3, math.pi * self.radius**2)

    def added_mass(self, rho: float) -> FloatArray:
        """``rho V / 2`` in translation, zero in rotation."""
        rho = positive("rho", rho, "Sphere: ")
        m = 0.5 * rho * self.volume
        return np.diag([m, m, m, 0.0, 0.0, 0.0])
