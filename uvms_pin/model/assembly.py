"""A system's parts from its URDF: the fluid chosen, joints locked, model and body table built.

The data flow of loading (docs/design.md): a read URDF (:func:`uvms_pin.readers.read_urdf`)
-> the checked description (:func:`uvms_pin.readers.parse_description`) -> the fluid
(the values given over the description's plugin blocks, :mod:`uvms_pin.fluid_choice`)
and the options (:func:`~uvms_pin.dynamics.options.resolve_environment`) -> the
locked joints -> the Pinocchio model (gravity ``(0, 0, -g)`` when gravity is on,
else zero) -> the body table. :class:`uvms_pin.UVMS` is made from the result.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

from hydrodynamics import Fluid
from uvms_pin.dynamics.options import HydroOptions, resolve_environment
from uvms_pin.fluid_choice import fluid_over_file, require_given
from uvms_pin.model.body_table import BodyTable, build_body_table
from uvms_pin.model.pinocchio_model import PinocchioBuild, build_pinocchio_model
from uvms_pin.readers import (
    URDFDescription,
    URDFSource,
    parse_description,
    resolve_locked_joints,
)
from uvms_pin.readers.massless import check_massless_bodies

__all__ = ["SystemParts", "parts_from_source", "parts_with_options"]


@dataclass(frozen=True)
class SystemParts:
    """What a :class:`uvms_pin.UVMS` is made of.

    Attributes:
        description: The checked URDF.
        build: The Pinocchio model and its locked joints.
        bodies: The body table.
        fluid: The fluid (every value resolved).
        hydro: The hydrodynamic options.
        fluid_sources: Where ``rho``, ``g`` and ``current`` came from -> text.
    """

    description: URDFDescription
    build: PinocchioBuild
    bodies: BodyTable
    fluid: Fluid
    hydro: HydroOptions
    fluid_sources: dict[str, str]


def _model_and_bodies(description: URDFDescription, fluid: Fluid, hydro: HydroOptions,
                      locked: Mapping[str, float]) -> tuple[PinocchioBuild, BodyTable]:
    build = build_pinocchio_model(
        description, gravity=fluid.g if hydro.gravity else 0.0, locked_joints=locked)
    bodies = build_body_table(
        description, build.model, fluid, drag_order=hydro.drag_order,
        cuboid_method=hydro.cuboid_drag, exact_lines=hydro.exact_line_drag,
    )
    return build, bodies


def parts_from_source(
    source: URDFSource,
    fluid: Fluid | None,
    hydro: HydroOptions | None,
    locked_joints: Sequence[str] | None,
    lock_positions: Mapping[str, float] | None,
    package_paths: Mapping[str, str | Path] | None = None,
    mesh_volume: str = "mesh",
    continuous_unlimited: bool = False,
    mesh_dirs: Sequence[str | Path] = (),
    *,
    allow_massless: bool = False,
) -> SystemParts:
    """The parts of the system of a read URDF (arguments as :meth:`uvms_pin.UVMS.from_urdf`).

    The fluid: the values given, the URDF's plugin blocks' for the others, else the
    defaults.
    """
    description = parse_description(source, package_paths=package_paths,
                                    mesh_volume=mesh_volume,
                                    continuous_unlimited=continuous_unlimited,
                                    mesh_dirs=mesh_dirs)
    resolve_environment(fluid, hydro)  # the type checks (None: nothing given)
    choice = fluid_over_file(fluid, description.hydro_parameters.fluid)
    fluid, hydro = resolve_environment(choice.fluid, hydro)
    locked = resolve_locked_joints(description, locked_joints, lock_positions)
    check_massless_bodies(description, locked, allow_massless=allow_massless)
    build, bodies = _model_and_bodies(description, fluid, hydro, locked)
    sources = {"rho": choice.rho_source, "g": choice.g_source,
               "current": choice.current_source}
    return SystemParts(description, build, bodies, fluid, hydro, sources)


def parts_with_options(parts: SystemParts, fluid: Fluid | None, hydro: HydroOptions | None
                       ) -> SystemParts:
    """``parts`` with another fluid and/or other options (as :meth:`uvms_pin.UVMS.with_options`).

    The values of ``fluid`` that were given replace those of ``parts.fluid``; the
    others stay (``Fluid()``, which gives none, is refused:
    :func:`uvms_pin.fluid_choice.require_given`). The locked joints stay locked at
    their positions.
    """
    sources = dict(parts.fluid_sources)
    old = parts.fluid
    if fluid is not None:
        require_given(fluid)
        sources.update(dict.fromkeys(fluid.given, "given"))
        fluid = fluid.over(old)
    fluid, hydro = resolve_environment(
        old if fluid is None else fluid, parts.hydro if hydro is None else hydro
    )
    build, bodies = _model_and_bodies(parts.description, fluid, hydro,
                                      parts.build.locked_joints)
    return SystemParts(parts.description, build, bodies, fluid, hydro, sources)
