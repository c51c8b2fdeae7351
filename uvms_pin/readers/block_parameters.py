"""What a simulator's ``<gazebo><plugin>`` block says about one link and the fluid.

The readers of the UUV Simulator block (:mod:`uvms_pin.readers.uuv_block`) and of
gz-sim's Hydrodynamics and Buoyancy systems (:mod:`uvms_pin.readers.gz_block`) turn
their dialects into these records, already converted into this project's
convention (link frame, about the link origin, linear first, positive added mass,
positive = dissipative damping, docs/urdf.md). :mod:`uvms_pin.readers.hydro_sources`
merges them with the link's ``<hydrodynamics>`` element and its shapes.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

__all__ = ["SOURCE_UUV", "SOURCE_GZ", "BlockLink", "BlockFluid", "PluginBlock"]

FloatArray = NDArray[np.float64]

SOURCE_UUV = "UUV block"
"""Source label of values read from UUV Simulator's underwater-object plugin."""

SOURCE_GZ = "gz block"
"""Source label of values read from gz-sim's Hydrodynamics or Buoyancy system."""


@dataclass(frozen=True)
class BlockLink:
    """The converted parameters a block gives for one link.

    Attributes:
        link: Link name.
        source: :data:`SOURCE_UUV` or :data:`SOURCE_GZ`.
        plugin: The block, for messages (``<gazebo><plugin filename=... name=...>``).
        values: :class:`hydrodynamics.HydroOverride` keyword arguments (``volume``
            [m^3], ``center_of_buoyancy`` [m] (3,), ``added_mass`` (6, 6),
            ``linear_damping``, ``quadratic_damping``,
            ``linear_damping_forward_speed`` (6, 6)), in the project's convention.
        neutrally_buoyant: The volume is ``mass / rho`` at the density used, so
            that buoyancy equals weight (UUV Simulator's ``<neutrally_buoyant>``).
        hints: Values read that do not change the dynamics here, by name, with
            what they are (e.g. UUV's ``<box>`` bounding box), for ``uvms info``.
    """

    link: str
    source: str
    plugin: str
    values: dict[str, object] = field(default_factory=dict)
    neutrally_buoyant: bool = False
    hints: dict[str, str] = field(default_factory=dict)


@dataclass(frozen=True)
class BlockFluid:
    """Fluid values a block gives (None where it gives none).

    Attributes:
        rho: Fluid density [kg/m^3], > 0.
        rho_source: Where it came from (block and element, or the simulator's
            documented default).
        current_W: Constant current in the world frame (z up) [m/s], shape (3,).
        current_source: Where it came from.
    """

    rho: float | None = None
    rho_source: str | None = None
    current_W: FloatArray | None = None
    current_source: str | None = None


@dataclass(frozen=True)
class PluginBlock:
    """One read plugin block.

    Attributes:
        plugin: The block, for messages.
        links: Per-link parameters it gives.
        fluid: Fluid values it gives.
    """

    plugin: str
    links: tuple[BlockLink, ...]
    fluid: BlockFluid
