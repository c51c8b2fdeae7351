"""The bodies in the water of the Kane tree, each with its :class:`hydrodynamics.HydroBody`.

A link is a body in the water unless its role (:attr:`KinematicTree.hydro_roles`,
the rule of the Pinocchio path's body table, :mod:`uvms_pin.readers.merged_bodies`)
is ``"dry"``. A link with mass only, or merged into a body a plugin block describes,
has its weight and no hydrodynamics; for the others the description — volume,
center of buoyancy, added mass about the link origin, drag strips, all in the
link frame L — is built by :meth:`hydrodynamics.HydroBody.from_shapes` from the
shapes that yourdfpy read (the one construction both paths share), a described
link's ``<neutrally_buoyant>`` with the mass of the whole body.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from hydrodynamics import Fluid, HydroBody, HydrodynamicsError
from uvms_pin.dynamics.options import HydroOptions
from uvms_pin.errors import HydroModelError
from uvms_pin.kane.tree import KinematicTree, TreeLink
from uvms_pin.readers.hydro_sources import override_at_density
from uvms_pin.readers.merged_bodies import ROLE_DRY, inert_body

__all__ = ["WaterBody", "water_bodies"]


@dataclass(frozen=True)
class WaterBody:
    """A link in the water.

    Attributes:
        link: Index of the link in :attr:`KinematicTree.links`.
        name: Link name.
        hydro: Its hydrodynamic description (link frame L).
        added_mass_sizes: Spectral norms of the four 3x3 blocks of its added mass,
            ``[[|M_vv|, |M_vw|], [|M_wv|, |M_ww|]]``, shape (2, 2) (for round-off
            scales).
    """

    link: int
    name: str
    hydro: HydroBody
    added_mass_sizes: NDArray[np.float64]


def water_bodies(
    tree: KinematicTree, fluid: Fluid, options: HydroOptions
) -> tuple[WaterBody, ...]:
    """Hydrodynamic descriptions of the tree's links that are in the water.

    Args:
        tree: The kinematic tree.
        fluid: The fluid (its density scales added mass and drag).
        options: Drag quadrature order and cuboid method.

    Returns:
        One :class:`WaterBody` per link in the water, in the order of ``tree.links``.

    Raises:
        HydroModelError: naming the file and the link when a description cannot be built.
    """
    bodies = []
    for index, link in enumerate(tree.links):
        role = tree.hydro_roles[link.name]
        if role.kind == ROLE_DRY:
            continue
        hydro = _hydro(tree, link, role.body_mass, fluid, options) if (
            role.has_hydrodynamics) else inert_body(link.name)
        M_A = hydro.added_mass_L
        if not np.all(np.isfinite(M_A)):
            raise HydroModelError("the added mass of the link's shapes is not finite (it "
                                  "overflows double precision): the shapes are too large",
                                  path=tree.label, element=f"link '{link.name}'")
        sizes = np.array([[np.linalg.norm(M_A[i:i + 3, j:j + 3], 2) for j in (0, 3)]
                          for i in (0, 3)])
        bodies.append(WaterBody(index, link.name, hydro, sizes))
    return tuple(bodies)


def _hydro(tree: KinematicTree, link: TreeLink, body_mass: float, fluid: Fluid,
           options: HydroOptions) -> HydroBody:
    """The link's own description (``body_mass`` [kg]: its ``<neutrally_buoyant>``'s)."""
    try:
        return HydroBody.from_shapes(
            link.name,
            link.shapes,
            rho=fluid.rho,
            override=override_at_density(link.override, link.weight_buoyancy, body_mass,
                                         fluid.rho, g=fluid.g, link=link.name,
                                         label=tree.label),
            drag_order=options.drag_order,
            cuboid_method=options.cuboid_drag,
            exact_lines=options.exact_line_drag,
            has_unsupported_geometry=link.has_mesh,
        )
    except HydrodynamicsError as exc:
        raise HydroModelError(str(exc), path=tree.label) from exc
