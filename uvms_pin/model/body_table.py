"""The body table: one row per link that is a body in the water, or has weight.

Each row ties a URDF link to its Pinocchio frame (and that frame's parent joint,
after fixed joints are lumped and locked joints removed) and holds its rigid
mass and center of gravity (from the URDF) and its :class:`hydrodynamics.HydroBody`
(shapes, volume, center of buoyancy, added mass at the link origin, drag strips).
What each link gets is its role (:mod:`uvms_pin.readers.merged_bodies`): a link with
mass only, or merged into a body a plugin block describes, has a row with its weight
and no hydrodynamics; a described link's ``<neutrally_buoyant>`` takes the mass of
the whole body.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from hydrodynamics import Fluid, HydroBody, HydrodynamicsError, PlacedShape
from uvms_pin.errors import HydroModelError
from uvms_pin.readers import URDFDescription
from uvms_pin.readers.hydro_sources import override_at_density
from uvms_pin.readers.merged_bodies import ROLE_DRY, inert_body

__all__ = ["BodyRow", "BodyTable", "build_body_table"]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class BodyRow:
    """One body of the table.

    Attributes:
        name: Link name.
        frame_id: Pinocchio frame of the link.
        joint_id: Pinocchio joint that moves the link.
        joint_name: Name of that joint.
        mass: Rigid mass [kg] of the link alone (URDF ``<inertial>``).
        com_L: Center of gravity in the link frame [m], shape (3,).
        hydro: Hydrodynamic description (link frame).
    """

    name: str
    frame_id: int
    joint_id: int
    joint_name: str
    mass: float
    com_L: FloatArray
    hydro: HydroBody

    @property
    def volume(self) -> float:
        """Displaced volume [m^3]."""
        return self.hydro.volume

    @property
    def center_of_buoyancy_L(self) -> FloatArray:
        """Center of buoyancy in the link frame [m], shape (3,)."""
        return self.hydro.center_of_buoyancy_L

    @property
    def added_mass_L(self) -> FloatArray:
        """Added mass about the link origin, link axes, shape (6, 6)."""
        return self.hydro.added_mass_L

    @property
    def shape_summary(self) -> str:
        """E.g. 'box 0.7x0.5x0.5', 'cylinder r0.04 L0.05' or 'mesh base.stl' (joined by '+')."""
        parts = []
        for placed in self.hydro.shapes:
            s = placed.shape
            if s.kind == "box":
                parts.append("box " + "x".join(f"{x:g}" for x in s.size))  # type: ignore[attr-defined]
            elif s.kind == "cylinder":
                parts.append(f"cylinder r{s.radius:g} L{s.length:g}")  # type: ignore[attr-defined]
            elif s.kind == "mesh":
                parts.append(f"mesh {s.label}")  # type: ignore[attr-defined]
            else:
                parts.append(f"sphere r{s.radius:g}")  # type: ignore[attr-defined]
        if not parts and self.volume == 0.0 and not np.any(self.added_mass_L):
            return "(mass only)"
        return " + ".join(parts) if parts else "(override only)"


@dataclass(frozen=True)
class BodyTable:
    """All bodies in the water, in the order of the URDF's links.

    Attributes:
        rows: The bodies.
    """

    rows: tuple[BodyRow, ...]

    def __iter__(self) -> Iterator[BodyRow]:
        return iter(self.rows)

    def __len__(self) -> int:
        return len(self.rows)

    def __getitem__(self, key: int | str) -> BodyRow:
        if isinstance(key, str):
            for row in self.rows:
                if row.name == key:
                    return row
            raise KeyError(f"no body named {key!r}; bodies: {[r.name for r in self.rows]}")
        return self.rows[key]

    @property
    def names(self) -> tuple[str, ...]:
        """Link names."""
        return tuple(r.name for r in self.rows)

    @property
    def total_volume(self) -> float:
        """Sum of displaced volumes [m^3]."""
        return float(sum(r.volume for r in self.rows))

    @property
    def total_mass(self) -> float:
        """Sum of rigid masses [kg]."""
        return float(sum(r.mass for r in self.rows))


def build_body_table(
    desc: URDFDescription,
    model: pin.Model,
    fluid: Fluid,
    *,
    drag_order: int,
    cuboid_method: str,
    exact_lines: bool = True,
) -> BodyTable:
    """Build the table for a Pinocchio model made from ``desc``.

    Raises:
        HydroModelError: naming the link when its hydrodynamics cannot be built.
    """
    rows = []
    for link in desc.links.values():
        role = desc.hydro_roles[link.name]
        if role.kind == ROLE_DRY:
            continue
        if not role.has_hydrodynamics:
            hydro = inert_body(link.name)
        else:
            shapes = [PlacedShape(c.shape, c.R_LS, c.p_LS) for c in link.collisions
                      if c.shape is not None]
            try:
                hydro = HydroBody.from_shapes(
                    link.name,
                    shapes,
                    rho=fluid.rho,
                    override=override_at_density(link.override, link.weight_buoyancy,
                                                 role.body_mass, fluid.rho, g=fluid.g,
                                                 link=link.name, label=desc.source.label),
                    drag_order=drag_order,
                    cuboid_method=cuboid_method,
                    exact_lines=exact_lines,
                    has_unsupported_geometry=any(c.shape is None for c in link.collisions),
                )
            except HydrodynamicsError as exc:
                raise HydroModelError(str(exc), path=desc.source.label) from exc
        frame_id = model.getFrameId(link.name, pin.FrameType.BODY)
        if frame_id >= model.nframes:
            raise HydroModelError(
                "Pinocchio has no frame for this link", path=desc.source.label,
                element=f"link '{link.name}'",
            )
        joint_id = int(model.frames[frame_id].parentJoint)
        rows.append(
            BodyRow(
                name=link.name,
                frame_id=int(frame_id),
                joint_id=joint_id,
                joint_name=str(model.names[joint_id]),
                mass=link.mass,
                com_L=link.com_L,
                hydro=hydro,
            )
        )
    return BodyTable(tuple(rows))
