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
    damping_matrix,
    finite_vector,
    positive,
    quadratic_damping_matrix,
    rotation_matrix,
    symmetric_psd,
)
from hydrodynamics.drag import CUBOID_DRAG_METHODS, StripSet, shape_strips
from hydrodynamics.errors import HydrodynamicsError
from hydrodynamics.line_drag import SegmentSet, cuboid_segments
from hydrodynamics.lumped import LumpedLoad
from hydrodynamics.shapes import MAX_DIMENSION, MIN_DIMENSION, Cuboid, Shape
from hydrodynamics.spatial import transform_inertia_to

__all__ = [
    "MAX_ADDED_MASS_ENTRY", "PlacedShape", "HydroOverride", "HydroBody", "DEFAULT_DRAG_ORDER",
]

FloatArray = NDArray[np.float64]

DEFAULT_DRAG_ORDER = 8
"""Default Gauss-Legendre points per strip direction (see docs/hydrodynamics.md)."""

_ZERO66 = np.zeros((6, 6))
_ZERO66.setflags(write=False)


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
            (1e-18 to 1e18 m^3, :mod:`hydrodynamics.shapes`), or exactly 0: no
            buoyancy whatever the shapes (a simulator told to give none, e.g.
            freefloating_gazebo's ``<compensation>0</compensation>``).
        center_of_buoyancy: Center of buoyancy in the link frame [m], shape (3,),
            entries at most MAX_DIMENSION.
        added_mass: 6x6 added mass about the link origin in link axes, linear first,
            symmetric positive semi-definite.
        linear_damping: D_L [N s/m, N s, N m s], the linear part of the damping law
            (:mod:`hydrodynamics.damping`), about the link origin in link axes
            (FLU), linear first. A 6-vector is the diagonal; after validation a
            (6, 6) array. Positive = dissipative: its symmetric part must be
            positive semi-definite (then ``nu^T D_L nu >= 0``).
        quadratic_damping: Q [N s^2/m^2, ...] of ``D_Q(|nu|)[i, j] = Q[i, j] |nu_j|``,
            same frame and order. A 6-vector is the diagonal. Checked: finite, a
            diagonal >= 0, and ``Q[k, k] >= (1/3) sum_{j != k} |Q[k, j]| + (2/3)
            sum_{i != k} |Q[i, k]|`` for every k, which guarantees
            ``nu^T D_Q(|nu|) nu >= 0`` for every nu (Young's inequality); a
            diagonal Q >= 0 always passes.
        linear_damping_forward_speed: D_LFS [N s^2/m^2, ...], multiplied by the
            signed forward (surge) speed u_r (UUV Simulator's
            ``linear_damping_forward_speed``), same frame and order. Only checked
            finite: its power ``u_r nu^T D_LFS nu`` changes sign with u_r, so it is
            not dissipative in general (it models speed-dependent lift).
        lumped: Point masses and volumes fixed to the link (:class:`LumpedLoad`),
            names unique.
    """

    drag_coefficient: float | None = None
    volume: float | None = None
    center_of_buoyancy: FloatArray | ArrayLike | None = None
    added_mass: FloatArray | ArrayLike | None = None
    linear_damping: FloatArray | ArrayLike | None = None
    quadratic_damping: FloatArray | ArrayLike | None = None
    linear_damping_forward_speed: FloatArray | ArrayLike | None = None
    lumped: tuple[LumpedLoad, ...] = ()

    def __post_init__(self) -> None:
        if self.drag_coefficient is not None:
            object.__setattr__(
                self, "drag_coefficient", positive("drag coefficient", self.drag_coefficient)
            )
        if self.volume is not None and not (isinstance(self.volume, (int, float))
                                            and not isinstance(self.volume, bool)
                                            and self.volume == 0.0):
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
        if self.linear_damping is not None:
            object.__setattr__(
                self,
                "linear_damping",
                damping_matrix("linear_damping", self.linear_damping, dissipative=True),
            )
        if self.quadratic_damping is not None:
            object.__setattr__(
                self,
                "quadratic_damping",
                quadratic_damping_matrix("quadratic_damping", self.quadratic_damping),
            )
        if self.linear_damping_forward_speed is not None:
            object.__setattr__(
                self,
                "linear_damping_forward_speed",
                damping_matrix(
                    "linear_damping_forward_speed",
                    self.linear_damping_forward_speed,
                    dissipative=False,
                ),
            )
        if isinstance(self.lumped, (LumpedLoad, str)) or not hasattr(self.lumped, "__iter__"):
            raise HydrodynamicsError(
                f"lumped must be a tuple of LumpedLoad objects, got {self.lumped!r}"
            )
        lumped = tuple(self.lumped)
        for load in lumped:
            if not isinstance(load, LumpedLoad):
                raise HydrodynamicsError(f"lumped must hold LumpedLoad objects, got {load!r}")
        names = [load.name for load in lumped]
        for name in names:
            if names.count(name) > 1:
                raise HydrodynamicsError(f"lumped load name '{name}' is used twice")
        object.__setattr__(self, "lumped", lumped)

    @property
    def has_damping_law(self) -> bool:
        """True when any damping-law matrix is given (then strips need an explicit C_D)."""
        return any(
            m is not None
            for m in (
                self.linear_damping,
                self.quadratic_damping,
                self.linear_damping_forward_speed,
            )
        )




def _volume_and_center(shapes: tuple[PlacedShape, ...], override: HydroOverride
                       ) -> tuple[float, NDArray[np.float64]]:
    """The displaced volume [m^3] and center of buoyancy in L [m] of a link.

    The override's values, else the shapes' sum and volume-weighted centroid; then the
    volumes of the lumped loads add at their points.
    """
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
    return _add_lumped_volumes(volume, cob, override.lumped)


def _drag_parts(shapes: tuple[PlacedShape, ...], override: HydroOverride, rho: float,
                drag_order: int, cuboid_method: str, exact_lines: bool
                ) -> tuple[tuple[float, ...], StripSet, SegmentSet]:
    """``(C_D per strip shape, strips, closed-form segments)`` of a link's shapes.

    A link whose override gives a damping law gets no strips unless the override also
    gives a drag coefficient; boxes of the two-axis scheme get closed-form lines
    (eq. 40.5-40.7) when ``exact_lines``, the other shapes Gauss-Legendre strips.
    """
    strip_shapes = shapes
    if override.has_damping_law and override.drag_coefficient is None:
        strip_shapes = ()
    cds = tuple(
        override.drag_coefficient
        if override.drag_coefficient is not None
        else s.shape.default_drag_coefficient
        for s in strip_shapes
    )
    exact = [exact_lines and cuboid_method == "two_axis" and isinstance(s.shape, Cuboid)
             for s in strip_shapes]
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
            for s, cd, closed in zip(strip_shapes, cds, exact) if not closed
        ]
    )
    segments = SegmentSet.concatenate(
        [
            cuboid_segments(s.shape, 0.5 * rho * cd, s.R_LS, s.p_LS)
            for s, cd, closed in zip(strip_shapes, cds, exact) if closed
        ]
    )
    return cds, strips, segments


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
        linear_damping_L: D_L of the damping law (:mod:`hydrodynamics.damping`),
            about L's origin in L axes, shape (6, 6) [N s/m, N s, N m s]; zeros
            when not given.
        quadratic_damping_L: Q of the damping law, shape (6, 6); zeros when not given.
        forward_speed_damping_L: D_LFS of the damping law, shape (6, 6); zeros
            when not given.
        lumped: The link's lumped loads; their volumes are already in
            :attr:`volume` and :attr:`center_of_buoyancy_L` (their masses belong
            to the rigid inertia, see :func:`hydrodynamics.lumped.merge_lumped_inertia`).
    """

    name: str
    shapes: tuple[PlacedShape, ...]
    volume: float
    center_of_buoyancy_L: FloatArray
    added_mass_L: FloatArray
    drag_coefficients: tuple[float, ...]
    strips: StripSet
    segments: SegmentSet = field(default_factory=SegmentSet.empty)
    linear_damping_L: FloatArray = field(default_factory=lambda: _ZERO66)
    quadratic_damping_L: FloatArray = field(default_factory=lambda: _ZERO66)
    forward_speed_damping_L: FloatArray = field(default_factory=lambda: _ZERO66)
    lumped: tuple[LumpedLoad, ...] = ()

    @property
    def has_damping_law(self) -> bool:
        """True when any damping-law matrix is non-zero."""
        return bool(
            np.any(self.linear_damping_L)
            or np.any(self.quadratic_damping_L)
            or np.any(self.forward_speed_damping_L)
        )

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
        treated as if alone in the fluid: no interaction between shapes). The
        volumes of the override's lumped loads add at their points (after the
        override's volume and center of buoyancy, which describe the shapes). A
        link whose override gives a damping law gets no strips unless the
        override also gives a drag coefficient.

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
            if not shapes and override.volume is None and not override.lumped:
                raise HydrodynamicsError(
                    "it has no collision geometry, so its hydrodynamic shape cannot be "
                    "inferred; add box/cylinder/sphere collision geometry or a "
                    "<hydrodynamics> element with <volume>"
                )
            shapes = tuple(shapes)
            volume, cob = _volume_and_center(shapes, override)
            if override.added_mass is not None:
                added = np.array(override.added_mass, dtype=np.float64)
            else:
                added = sum((s.added_mass_L(rho) for s in shapes), np.zeros((6, 6)))
            cds, strips, segments = _drag_parts(shapes, override, rho, drag_order,
                                                cuboid_method, exact_lines)
        except HydrodynamicsError as exc:
            raise HydrodynamicsError(where + str(exc)) from exc
        cob.setflags(write=False)
        added.setflags(write=False)
        return HydroBody(
            name,
            shapes,
            float(volume),
            cob,
            added,
            cds,
            strips,
            segments,
            linear_damping_L=_or_zero(override.linear_damping),
            quadratic_damping_L=_or_zero(override.quadratic_damping),
            forward_speed_damping_L=_or_zero(override.linear_damping_forward_speed),
            lumped=override.lumped,
        )

    def displaced_mass(self, rho: float) -> float:
        """Mass of the displaced fluid ``rho V`` [kg]."""
        return rho * self.volume


def _or_zero(matrix: FloatArray | ArrayLike | None) -> FloatArray:
    return _ZERO66 if matrix is None else np.asarray(matrix, dtype=np.float64)


def _add_lumped_volumes(
    volume: float, cob_L: FloatArray, lumped: Sequence[LumpedLoad]
) -> tuple[float, FloatArray]:
    """Add the lumped volumes at their points: ``V = V0 + sum V_k``, volume-weighted CoB."""
    total = volume + sum(load.volume for load in lumped)
    if not lumped or total == 0.0:
        return volume, cob_L
    moment = volume * cob_L + sum(
        (load.volume * np.asarray(load.position_L) for load in lumped), np.zeros(3)
    )
    return total, moment / total
