"""What a simulator's ``<gazebo><plugin>`` block says about one link and the fluid.

The readers of the UUV Simulator block (:mod:`uvms_pin.readers.uuv_block`), of
gz-sim's Hydrodynamics and Buoyancy systems (:mod:`uvms_pin.readers.gz_block`) and of
freefloating_gazebo's link elements (:mod:`uvms_pin.readers.freefloating_block`) turn
their dialects into these records, already converted into this project's
convention (link frame, about the link origin, linear first, positive added mass,
positive = dissipative damping, docs/urdf.md). :mod:`uvms_pin.readers.hydro_sources`
merges them with the link's ``<hydrodynamics>`` element and its shapes.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

__all__ = ["SOURCE_UUV", "SOURCE_GZ", "SOURCE_FFG", "WeightBuoyancy", "BlockLink", "BlockFluid",
           "PluginBlock"]

FloatArray = NDArray[np.float64]

SOURCE_UUV = "UUV block"
"""Source label of values read from UUV Simulator's underwater-object plugin."""

SOURCE_GZ = "gz block"
"""Source label of values read from gz-sim's Hydrodynamics or Buoyancy system."""

SOURCE_FFG = "freefloating block"
"""Source label of values read from freefloating_gazebo's ``<buoyancy>``/``<fluid>``."""


@dataclass(frozen=True)
class WeightBuoyancy:
    """A buoyant force given as a multiple of the link's weight, not as a volume.

    The force is ``ratio m g_b`` [N] up, with ``g_b = gravity`` when the simulator
    fixes it and the fluid's g otherwise; this project's buoyancy is ``rho V g``, so
    the volume is resolved when the fluid is known (:meth:`volume`). UUV Simulator's
    ``<neutrally_buoyant>`` is ``ratio = 1`` at the world's g (BuoyantObject.cc:66-79,
    113-118); freefloating_gazebo's ``<compensation>`` is ``ratio = compensation
    density`` at a fixed 9.81 m/s^2 (hydro_model_parser.cpp:317).

    Which mass ``m`` is differs: UUV Simulator takes the mass of the link Gazebo made,
    the merged body (:mod:`uvms_pin.readers.merged_bodies`); freefloating_gazebo reads
    the URDF itself and takes the link's own ``<inertial>`` mass (``inertial->mass``,
    hydro_model_parser.cpp:317), which :attr:`link_mass` then carries.

    Attributes:
        ratio: Buoyancy over weight (dimensionless), > 0.
        gravity: The g the simulator multiplies with [m/s^2], or None for the fluid's.
        source: Where it came from, for messages.
        link_mass: The link's own mass [kg] when the simulator uses it
            (freefloating_gazebo), or None when it uses the merged body's.
    """

    ratio: float = 1.0
    gravity: float | None = None
    source: str = "UUV block <neutrally_buoyant>"
    link_mass: float | None = None

    def mass(self, body_mass: float) -> float:
        """The mass [kg] the simulator multiplies with: :attr:`link_mass`, else ``body_mass``."""
        return body_mass if self.link_mass is None else self.link_mass

    def volume(self, body_mass: float, rho: float, g: float) -> float:
        """The volume [m^3] whose ``rho V g`` is the force.

        Args:
            body_mass: Rigid mass of the body Gazebo merges from the link [kg]; used
                unless :attr:`link_mass` is given (:meth:`mass`), > 0.
            rho: Fluid density [kg/m^3].
            g: The fluid's gravity [m/s^2]; with g = 0 there is no buoyancy whatever
                the volume, which is then ``ratio m / rho``.
        """
        factor = 1.0 if self.gravity is None or g == 0.0 else self.gravity / g
        return self.ratio * factor * self.mass(body_mass) / rho


@dataclass(frozen=True)
class BlockLink:
    """The converted parameters a block gives for one link.

    Attributes:
        link: Link name.
        source: :data:`SOURCE_UUV`, :data:`SOURCE_GZ` or :data:`SOURCE_FFG`.
        plugin: The block, for messages (``<gazebo><plugin filename=... name=...>``).
        values: :class:`hydrodynamics.HydroOverride` keyword arguments (``volume``
            [m^3], ``center_of_buoyancy`` [m] (3,), ``added_mass`` (6, 6),
            ``linear_damping``, ``quadratic_damping``,
            ``linear_damping_forward_speed`` (6, 6)), in the project's convention.
        weight_buoyancy: The buoyancy is a multiple of the weight, its volume
            resolved at the fluid used (UUV Simulator's ``<neutrally_buoyant>``,
            freefloating_gazebo's ``<compensation>``), or None.
        hints: Values read that do not change the dynamics here, by name, with
            what they are (e.g. UUV's ``<box>`` bounding box), for ``uvms info``.
    """

    link: str
    source: str
    plugin: str
    values: dict[str, object] = field(default_factory=dict)
    weight_buoyancy: WeightBuoyancy | None = None
    hints: dict[str, str] = field(default_factory=dict)


@dataclass(frozen=True)
class BlockFluid:
    """Fluid values a block gives (None where it gives none).

    Attributes:
        rho: Fluid density [kg/m^3], > 0.
        rho_source: Where it came from (block and element, or the simulator's
            documented default).
        rho_has_effect: The home simulator uses ``rho`` for forces; False for a
            density it reads and never uses (gz-sim's ``<water_density>``), which
            decides the model's density only when no other block gives one.
        current_W: Constant current in the world frame (z up) [m/s], shape (3,).
        current_source: Where it came from.
    """

    rho: float | None = None
    rho_source: str | None = None
    rho_has_effect: bool = True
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
