"""One body's hydrodynamic description: shapes placed in its link frame.

A link of the URDF carries zero or more primitive shapes (its collision
geometry). :meth:`HydroBody.from_shapes` sums their volumes, centers of buoyancy,
added-mass matrices (moved to the link origin) and drag strips, and applies the
optional overrides of the URDF's ``<hydrodynamics>`` element
(:class:`HydroOverride`). Both the Pinocchio path and the Kane path build their
bodies through this one function, so they share the constitutive description but
nothing of the kinematics.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hydrodynamics._checks import (
    bounded_positive,
    finite_vector,
    positive,
    rotation_matrix,
    symmetric_psd,
)
from hydrodynamics.drag import CUBOID_DRAG_METHODS, StripSet, shape_strips
from hydrodynamics.errors import HydrodynamicsError
from hydrodynamics.line_drag import SegmentSet, cuboid_segments
from hydrodynamics.shapes import MAX_DIMENSION, MIN_DIMENSION, Cuboid, Shape
from hydrodynamics.spatial import transform_inertia_to

__all__ = [
    "MAX_ADDED_MASS_ENTRY", "PlacedShape", "HydroOverride", "HydroBody", "DEFAULT_DRAG_ORDER",
]

FloatArray = NDArray[np.float64]

DEFAULT_DRAG_ORDER = 8
"""Default Gauss-Legendre points per strip direction (see docs/hydrodynamics.md)."""


@dataclass(frozen=True)
class PlacedShape:
    """A shape and its placement in a link frame L.

    Attributes:
        shape: The shape, centered at its own frame S.
        R_LS: Orientation of S in L, shape (3, 3).
        p_LS: Origin of S in L [m], shape (3,).
    """

    shape: Shape
    R_LS: FloatArray | ArrayLike = ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0))
    p_LS: FloatArray | ArrayLike = (0.0, 0.0, 0.0)

    def __post_init__(self) -> None:
        if not isinstance(self.shape, Shape):
            raise HydrodynamicsError(f"PlacedShape.shape must be a Shape, got {self.shape!r}")
        object.__setattr__(self, "R_LS", rotation_matrix("R_LS", self.R_LS, "PlacedShape: "))
        object.__setattr__(self, "p_LS", finite_vector("p_LS", self.p_LS, 3, "PlacedShape: "))

    @property
    def center_of_buoyancy_L(self) -> FloatArray:
        """Centroid of the shape in L [m], shape (3,)."""
        return self.R_LS @ self.shape.center_of_buoyancy + self.p_LS

    def added_mass_L(self, rho: float) -> FloatArray:
        """The shape's added mass about L's origin in L axes, shape (6, 6)."""
        return transform_inertia_to(self.shape.added_mass(rho), self.R_LS, self.p_LS)


MAX_ADDED_MASS_ENTRY = 1.0e36
"""Largest entry of an explicit added-mass matrix [kg, kg m, kg m^2]: above the
largest a shape within :data:`hydrodynamics.shapes.MAX_DIMENSION` can have in water
(rho V L^2 ~ 1e3 * 1e18 * 1e12), and far enough from overflow that the
eigenvalue check and the dynamics stay finite."""


@dataclass(frozen=True)
class HydroOverride:
    """Explicit values from a URDF ``<hydrodynamics>`` element (all optional, SI).

    Attributes:
        drag_coefficient: C_D for all of the link's shapes (dimensionless, > 0).
        volume: Displaced volume [m^3], in [MIN_DIMENSION^3, MAX_DIMENSION^3]
            (1e-18 to 1e18 m^3, :mod:`hydrodynamics.shapes`).
        center_of_buoyancy: Center of buoyancy in the link frame [m], shape (3,),
            entries at most MAX_DIMENSION.
        added_mass: 6x6 added mass about the link origin in link axes, linear first,
            symmetric positive semi-definite.
    """

    drag_coefficient: float | None = None
    volume: float | None = None
    center_of_buoyancy: FloatArray | ArrayLike | None = None
    added_mass: FloatArray | ArrayLike | None = None

    def __post_init__(self) -> None:
        if self.drag_coefficient is not None:
            object.__setattr__(
                self, "drag_coefficient", positive("drag coefficient", self.drag_coefficient)
            )
        if self.volume is not None:
            object.__setattr__(self, "volume", bounded_positive(
                "volume", self.volume, MIN_DIMENSION**3, MAX_DIMENSION**3, unit="m^3"))
        if self.center_of_buoyancy is not None:
            cob = finite_vector("center_of_buoyancy", self.center_of_buoyancy, 3)
            if float(np.max(np.abs(cob))) > MAX_DIMENSION:
                raise HydrodynamicsError(
                    f"center_of_buoyancy {cob.tolist()} exceeds the limit of "
                    f"{MAX_DIMENSION:g} m"
                )
            object.__setattr__(self, "center_of_buoyancy", cob)
        if self.added_mass is not None:
            added = np.array(self.added_mass, dtype=np.float64)
            if added.size and float(np.max(np.abs(added))) > MAX_ADDED_MASS_ENTRY:
                raise HydrodynamicsError(
                    f"added_mass entries must not exceed {MAX_ADDED_MASS_ENTRY:g} "
                    f"[kg, kg m, kg m^2], got {float(np.max(np.abs(added))):g}"
                )
            object.__setattr__(self, "added_mass", symmetric_psd("added_mass", self.added_mass))


@dataclass(frozen=True)
class HydroBody:
    """Hydrodynamic description of one link, everything in its link frame L.

    Attributes:
        name: Link name.
        shapes: Primitive shapes placed in L.
        volume: Displaced volume [m^3].
        center_of_buoyancy_L: Center of buoyancy in L [m], shape (3,).
        added_mass_L: Added mass about L's origin in L axes, shape (6, 6), linear
            first [kg, kg m, kg m^2].
        drag_coefficients: C_D of each shape (dimensionless).
        strips: Drag strips of all shapes integrated numerically, in L (eqs. 40.3-40.8).
        segments: Strip lines integrated in closed form (the two-axis cuboid scheme,
            eqs. 40.5-40.7, see :mod:`hydrodynamics.line_drag`), in L.
    """

    name: str
    shapes: tuple[PlacedShape, ...]
    volume: float
    center_of_buoyancy_L: FloatArray
    added_mass_L: FloatArray
    drag_coefficients: tuple[float, ...]
    strips: StripSet
    segments: SegmentSet = field(default_factory=SegmentSet.empty)

    @staticmethod
    def from_shapes(
        name: str,
        shapes: Sequence[PlacedShape],
        *,
        rho: float,
        override: HydroOverride | None = None,
        drag_order: int = DEFAULT_DRAG_ORDER,
        cuboid_method: str = "two_axis",
        exact_lines: bool = True,
        has_unsupported_geometry: bool = False,
    ) -> HydroBody:
        """Combine a link's shapes and its overrides into one body.

        Volumes add; the center of buoyancy is the volume-weighted centroid; the
        added-mass matrices are moved to the link origin and add (each shape is
        treated as if alone in the fluid: no interaction between shapes).

        Args:
            name: Link name, used in error messages.
            shapes: The link's primitive shapes, placed in L.
            rho: Fluid density [kg/m^3].
            override: Values from the URDF ``<hydrodynamics>`` element, if any.
            drag_order: Gauss-Legendre points per strip direction.
            cuboid_method: ``"two_axis"`` or ``"face_integral"`` for boxes.
            exact_lines: Integrate the two-axis lines of boxes in closed form
                (:attr:`segments`); False makes them Gauss-Legendre strips.
            has_unsupported_geometry: The link also has geometry that is not a
                primitive (a mesh); then the override must give both the volume
                and the added mass, and the mesh gets no drag.

        Returns:
            The body.

        Raises:
            HydrodynamicsError: naming the link, when a value is invalid or the
                shape cannot be inferred.
        """
        where = f"link '{name}': "
        try:
            override = override or HydroOverride()
            if cuboid_method not in CUBOID_DRAG_METHODS:
                raise HydrodynamicsError(
                    f"cuboid drag method must be one of {CUBOID_DRAG_METHODS}, "
                    f"got {cuboid_method!r}"
                )
            incomplete = override.volume is None or override.added_mass is None
            if has_unsupported_geometry and incomplete:
                raise HydrodynamicsError(
                    "its collision geometry is a mesh, whose hydrodynamic shape cannot be "
                    "inferred; use box/cylinder/sphere collision geometry, or give <volume> "
                    "and <added_mass> in a <hydrodynamics> element"
                )
            if not shapes and override.volume is None:
                raise HydrodynamicsError(
                    "it has no collision geometry, so its hydrodynamic shape cannot be "
                    "inferred; add box/cylinder/sphere collision geometry or a "
                    "<hydrodynamics> element with <volume>"
                )
            shapes = tuple(shapes)
            volumes = np.array([s.shape.volume for s in shapes])
            shape_volume = float(volumes.sum())
            volume = override.volume if override.volume is not None else shape_volume
            if override.center_of_buoyancy is not None:
                cob = np.array(override.center_of_buoyancy, dtype=np.float64)
            elif shapes:
                centroids = np.array([s.center_of_buoyancy_L for s in shapes])
                cob = volumes @ centroids / shape_volume
            else:
                cob = np.zeros(3)
            if override.added_mass is not None:
                added = np.array(override.added_mass, dtype=np.float64)
            else:
                added = sum((s.added_mass_L(rho) for s in shapes), np.zeros((6, 6)))
            cds = tuple(
                override.drag_coefficient
                if override.drag_coefficient is not None
                else s.shape.default_drag_coefficient
                for s in shapes
            )
            exact = [exact_lines and cuboid_method == "two_axis" and isinstance(s.shape, Cuboid)
                     for s in shapes]
            strips = StripSet.concatenate(
                [
                    shape_strips(
                        s.shape,
                        s.R_LS,
                        s.p_LS,
                        rho=rho,
                        drag_coefficient=cd,
                        order=drag_order,
                        cuboid_method=cuboid_method,
                    )
                    for s, cd, closed in zip(shapes, cds, exact) if not closed
                ]
            )
            segments = SegmentSet.concatenate(
                [
                    cuboid_segments(s.shape, 0.5 * rho * positive("drag coefficient", cd),
                                    s.R_LS, s.p_LS)
                    for s, cd, closed in zip(shapes, cds, exact) if closed
                ]
            )
        except HydrodynamicsError as exc:
            raise HydrodynamicsError(where + str(exc)) from exc
        cob.setflags(write=False)
        added.setflags(write=False)
        return HydroBody(name, shapes, float(volume), cob, added, cds, strips, segments)

    def displaced_mass(self, rho: float) -> float:
        """Mass of the displaced fluid ``rho V`` [kg]."""
        return rho * self.volume
