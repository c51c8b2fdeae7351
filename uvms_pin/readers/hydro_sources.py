"""Each link's explicit hydrodynamic parameters, merged, with where each came from.

A parameter of a link can come from (docs/urdf.md, "Precedence"):

* ``<hydrodynamics>`` inside the link (this project's element);
* a simulator's ``<gazebo><plugin>`` block: UUV Simulator's underwater-object
  plugin (:mod:`uvms_pin.readers.uuv_block`) or gz-sim's Hydrodynamics system
  (:mod:`uvms_pin.readers.gz_block`);
* otherwise the link's collision shapes ("shape"), or a default.

Explicit values replace what the shapes imply: a given added mass replaces the
shapes', a given damping replaces the strip drag, a given volume the shapes'
volume. A link given parameters in two places (``<hydrodynamics>`` and a block, or
two blocks) is refused, and so is every ``<gazebo><plugin>`` that looks
hydrodynamic (its filename mentions uuv, hydrodynamics, buoyancy or underwater)
but is not one of the blocks read here, unless it is a UUV Simulator plugin that
holds no hydrodynamic element (thrusters, sensors).

:func:`read_hydro_parameters` is the one function both the Pinocchio path
(:func:`uvms_pin.readers.parse_description`) and the Kane path
(:func:`uvms_pin.kane.tree.build_tree`) use.
"""

from __future__ import annotations

import dataclasses
import re
import warnings
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from hydrodynamics import HydrodynamicsError, HydroOverride
from uvms_pin.errors import HydroModelError, HydroModelWarning
from uvms_pin.readers._plugin_xml import plugin_label
from uvms_pin.readers.block_parameters import SOURCE_UUV, BlockFluid, BlockLink, PluginBlock
from uvms_pin.readers.gz_block import (
    is_gz_buoyancy_block,
    is_gz_hydrodynamics_block,
    read_gz_buoyancy_block,
    read_gz_hydrodynamics_block,
)
from uvms_pin.readers.hydro_element import parse_hydro_override
from uvms_pin.readers.safe_xml import URDFSource
from uvms_pin.readers.uuv_block import is_uuv_block, read_uuv_block

__all__ = [
    "HYDRODYNAMIC_PLUGIN_PATTERN",
    "SOURCE_ELEMENT",
    "SOURCE_SHAPE",
    "SOURCE_DEFAULT",
    "PARAMETERS",
    "LinkHydroParameters",
    "FileFluid",
    "HydroParameters",
    "read_hydro_parameters",
    "override_at_density",
]

FloatArray = NDArray[np.float64]

HYDRODYNAMIC_PLUGIN_PATTERN = re.compile(r"uuv|hydrodynamic|buoyan|underwater", re.IGNORECASE)
"""A ``<plugin filename>`` matching this holds (or may hold) hydrodynamic parameters."""

SOURCE_ELEMENT = "<hydrodynamics>"
"""Source label of values from the link's own ``<hydrodynamics>`` element."""

SOURCE_SHAPE = "shape"
"""Source label of values implied by the link's collision shapes."""

SOURCE_DEFAULT = "default"
"""Source label of defaults (per-shape C_D, zero added mass, CoB at the origin)."""

PARAMETERS = ("volume", "center_of_buoyancy", "added_mass", "damping", "drag_coefficient")
"""The parameters whose source ``uvms info`` reports, in that order."""

_DAMPING_FIELDS = ("linear_damping", "quadratic_damping", "linear_damping_forward_speed")
_UUV_FORCE_KEYS = {"added_mass", *_DAMPING_FIELDS}
_UUV_HYDRO_ELEMENTS = ("link", "fluid_density", "hydrodynamic_model", "volume",
                       "added_mass", "center_of_buoyancy")


@dataclass(frozen=True)
class LinkHydroParameters:
    """The explicit parameters of one link, merged, and their sources.

    Attributes:
        link: Link name.
        override: The merged values, or None when nothing is explicit.
        sources: Source of each explicit field of ``override`` (field name ->
            :data:`SOURCE_ELEMENT`, ``"UUV block"`` or ``"gz block"``).
        neutrally_buoyant: The volume is ``mass / rho`` at the density used
            (:func:`override_at_density`).
        hints: Values read that do not change the dynamics, with what they are.
        plugin: The plugin block that gives them (``<gazebo><plugin ...>``), None
            for ``<hydrodynamics>`` or nothing: a block describes the whole body
            Gazebo makes of the link (:mod:`uvms_pin.readers.merged_bodies`).
    """

    link: str
    override: HydroOverride | None
    sources: dict[str, str] = field(default_factory=dict)
    neutrally_buoyant: bool = False
    hints: dict[str, str] = field(default_factory=dict)
    plugin: str | None = None

    def parameter_sources(self, has_shapes: bool) -> dict[str, str]:
        """Source of each of :data:`PARAMETERS`, for reports.

        Args:
            has_shapes: The link has primitive collision shapes.
        """
        fallback = SOURCE_SHAPE if has_shapes else SOURCE_DEFAULT
        out = {}
        for name in ("volume", "center_of_buoyancy", "added_mass"):
            out[name] = self.sources.get(name, fallback)
        damping = [self.sources[f] for f in _DAMPING_FIELDS if f in self.sources]
        if damping:
            out["damping"] = damping[0]
        else:
            out["damping"] = "shape (strip drag)" if has_shapes else "none"
        cd = self.sources.get("drag_coefficient")
        if cd is None:
            cd = "-" if damping or not has_shapes else SOURCE_DEFAULT
        out["drag_coefficient"] = cd
        return out


FileFluid = BlockFluid
"""The fluid the file's plugin blocks give, merged over the blocks (None where they give
none): the same fields as one block's :class:`BlockFluid`."""


@dataclass(frozen=True)
class HydroParameters:
    """Everything explicit about the water in one URDF.

    Attributes:
        links: Per-link parameters, for every link of the file (document order).
        fluid: What the plugin blocks say about the fluid.
        blocks: The plugin blocks read, for reports.
    """

    links: dict[str, LinkHydroParameters]
    fluid: FileFluid
    blocks: tuple[str, ...] = ()

    def override(self, link: str) -> HydroOverride | None:
        """The merged explicit values of a link, or None."""
        entry = self.links.get(link)
        return None if entry is None else entry.override

    def neutrally_buoyant(self, link: str) -> bool:
        """True when the link's volume is ``mass / rho`` (UUV's ``<neutrally_buoyant>``)."""
        entry = self.links.get(link)
        return entry is not None and entry.neutrally_buoyant


def _looks_hydrodynamic(plugin: ET.Element) -> bool:
    return bool(HYDRODYNAMIC_PLUGIN_PATTERN.search(plugin.get("filename", "")))


def _uuv_without_hydrodynamics(plugin: ET.Element) -> bool:
    """A UUV Simulator plugin other than the underwater object that holds no fluid data."""
    name = plugin.get("filename", "").lower()
    if "uuv" not in name or re.search(r"hydrodynamic|buoyan|underwater", name):
        return False
    return all(next(plugin.iter(tag), None) is None for tag in _UUV_HYDRO_ELEMENTS)


def _blocks(source: URDFSource) -> list[PluginBlock]:
    label = source.label
    blocks = []
    for gazebo in source.root.iter("gazebo"):
        for plugin in gazebo.findall("plugin"):
            if is_uuv_block(plugin):
                blocks.append(read_uuv_block(plugin, label))
            elif is_gz_hydrodynamics_block(plugin):
                blocks.append(read_gz_hydrodynamics_block(plugin, label))
            elif is_gz_buoyancy_block(plugin):
                blocks.append(read_gz_buoyancy_block(plugin, label))
            elif _looks_hydrodynamic(plugin) and not _uuv_without_hydrodynamics(plugin):
                raise HydroModelError(
                    "this plugin looks hydrodynamic but is not one this project reads "
                    "(UUV Simulator's libuuv_underwater_object_ros_plugin.so, gz-sim's "
                    "hydrodynamics and buoyancy systems); remove it or give its values in "
                    "<hydrodynamics> (docs/urdf.md)",
                    path=label, element=plugin_label(plugin))
    return blocks


def _file_fluid(blocks: list[PluginBlock], label: str) -> FileFluid:
    rho = current = None
    rho_source = current_source = None
    for block in blocks:
        f = block.fluid
        if f.rho is not None:
            if rho is not None and f.rho != rho:
                raise HydroModelError(
                    f"fluid densities disagree: {rho:g} kg/m^3 ({rho_source}) and "
                    f"{f.rho:g} kg/m^3 ({f.rho_source} of {block.plugin})", path=label)
            if rho is None:
                rho, rho_source = f.rho, f.rho_source
        if f.current_W is not None:
            if current is not None and not np.array_equal(current, f.current_W):
                raise HydroModelError(
                    f"currents disagree: {current.tolist()} m/s ({current_source}) and "
                    f"{f.current_W.tolist()} m/s ({block.plugin})", path=label)
            current, current_source = f.current_W, f.current_source
    return FileFluid(rho, rho_source, current, current_source)


def _merge(
    name: str, element: HydroOverride | None, given: list[BlockLink], label: str
) -> LinkHydroParameters:
    where = f"link '{name}'"
    places = ([SOURCE_ELEMENT] if element is not None else []) + [b.plugin for b in given]
    if len(places) > 1:
        raise HydroModelError(
            f"hydrodynamic parameters are given in {len(places)} places ({'; '.join(places)}); "
            "give them in one", path=label, element=where)
    if element is not None:
        sources = {f.name: SOURCE_ELEMENT for f in dataclasses.fields(element)
                   if f.name != "lumped" and getattr(element, f.name) is not None}
        if element.lumped:
            sources["lumped"] = SOURCE_ELEMENT
        return LinkHydroParameters(name, element, sources)
    if not given:
        return LinkHydroParameters(name, None)
    block = given[0]
    try:
        override = HydroOverride(**block.values)  # type: ignore[arg-type]
    except HydrodynamicsError as exc:
        raise HydroModelError(f"{block.plugin}: {exc}", path=label, element=where) from exc
    sources = {key: block.source for key in block.values}
    if block.neutrally_buoyant:
        sources["volume"] = f"{block.source} <neutrally_buoyant>"
    return LinkHydroParameters(name, override, sources, block.neutrally_buoyant, block.hints,
                               block.plugin)


def _link_mass(elem: ET.Element) -> float:
    """The link's ``<inertial><mass value>`` if it is a number (validated elsewhere)."""
    mass = elem.find("inertial/mass")
    try:
        return float(mass.get("value", "0")) if mass is not None else 0.0
    except ValueError:
        return 0.0


def _link_com(elem: ET.Element) -> FloatArray | None:
    """The link's ``<inertial><origin xyz>`` if it is 3 numbers (validated elsewhere)."""
    origin = elem.find("inertial/origin")
    if origin is None:
        return None
    try:
        xyz = np.array([float(x) for x in origin.get("xyz", "0 0 0").split()])
    except ValueError:
        return None
    return xyz if xyz.shape == (3,) else None


def read_hydro_parameters(source: URDFSource) -> HydroParameters:
    """Read every link's ``<hydrodynamics>`` and every hydrodynamic plugin block, merged.

    Args:
        source: The checked URDF.

    Returns:
        Per-link merged overrides with their sources, and the file's fluid.

    Raises:
        HydroModelError: naming the file, the block or link and the value, for a
            malformed or unsupported block, a block naming a link the file does not
            have, a link given parameters in two places, or disagreeing densities.

    Warns:
        HydroModelWarning: for a link with mass that gets no added mass and has no
            collision shape (only a given volume), and for what the dialect readers
            report (an asymmetric added mass symmetrized, a gz-sim Coriolis detail),
            and for a UUV Simulator block's forces on a link whose center of mass is
            not at its origin (UUV Simulator applies them at the center of mass).
    """
    label = source.label
    blocks = _blocks(source)
    link_elems = {e.get("name", ""): e for e in source.root.findall("link")}
    given: dict[str, list[BlockLink]] = {}
    for block in blocks:
        for entry in block.links:
            if entry.link not in link_elems:
                raise HydroModelError(
                    f"names link '{entry.link}', which the URDF does not have (links: "
                    f"{sorted(link_elems)})", path=label, element=block.plugin)
            given.setdefault(entry.link, []).append(entry)
    links = {}
    for name, elem in link_elems.items():
        element = parse_hydro_override(elem.find("hydrodynamics"), name, label)
        merged = _merge(name, element, given.get(name, []), label)
        override = merged.override
        shapes = [g for g in elem.iter("geometry") if len(g) and g[0].tag != "mesh"]
        if (_link_mass(elem) > 0.0 and not shapes and override is not None
                and (override.volume is not None or merged.neutrally_buoyant)
                and override.added_mass is None):
            warnings.warn(
                f"file '{label}', link '{name}': it has mass and a volume but no collision "
                "shape and no added mass, so it gets no added mass; give <added_mass>",
                HydroModelWarning, stacklevel=2)
        if any(b.source == SOURCE_UUV and set(b.values) & _UUV_FORCE_KEYS
               for b in given.get(name, [])):
            com = _link_com(elem)
            if com is not None and np.any(com != 0.0):
                warnings.warn(
                    f"file '{label}', link '{name}': its center of mass {com.tolist()} m is "
                    "not at the link origin; UUV Simulator applies the block's force at the "
                    "center of mass (Gazebo's AddRelativeForce -> ODE dBodyAddRelForce), "
                    "this project at the link origin, where the block's velocity is "
                    "measured: the moments differ by r_G x f",
                    HydroModelWarning, stacklevel=2)
        links[name] = merged
    return HydroParameters(links, _file_fluid(blocks, label), tuple(b.plugin for b in blocks))


def override_at_density(
    override: HydroOverride | None,
    neutrally_buoyant: bool,
    mass: float,
    rho: float,
    *,
    link: str,
    label: str | None = None,
) -> HydroOverride | None:
    """The override with a neutrally buoyant link's volume set to ``mass / rho``.

    UUV Simulator's ``<neutrally_buoyant>`` makes buoyancy equal weight
    (``BuoyantObject.cc``:66-79, 113-118): ``rho V g = m g`` at whatever density is
    used, so the volume is resolved only when the fluid is known.

    Args:
        override: The link's merged override.
        neutrally_buoyant: Whether the link is neutrally buoyant.
        mass: The rigid mass of the body the block describes [kg]: the link's and
            those of the links fixed to it, which Gazebo merges into it
            (:mod:`uvms_pin.readers.merged_bodies`).
        rho: The fluid density [kg/m^3].
        link: Link name, for messages.
        label: File name, for messages.

    Raises:
        HydroModelError: when a neutrally buoyant link has no mass.
    """
    if not neutrally_buoyant:
        return override
    if not mass > 0.0:
        raise HydroModelError("<neutrally_buoyant> needs a link with mass, or links with mass "
                              "fixed to it (volume = mass / rho of the body Gazebo merges)",
                              path=label, element=f"link '{link}'")
    return dataclasses.replace(override or HydroOverride(), volume=mass / rho)
