"""Each link's explicit hydrodynamic parameters, merged, with where each came from.

A parameter of a link can come from (docs/urdf.md, "Precedence"):

* ``<hydrodynamics>`` inside the link (this project's element);
* a simulator's ``<gazebo><plugin>`` block: UUV Simulator's underwater-object
  plugin (:mod:`uvms_pin.readers.uuv_block`) or gz-sim's Hydrodynamics system
  (:mod:`uvms_pin.readers.gz_block`);
* freefloating_gazebo's ``<buoyancy>`` or ``<fluid>`` inside the link
  (:mod:`uvms_pin.readers.freefloating_block`);
* otherwise the link's collision shapes ("shape"), or a default.

Explicit values replace what the shapes imply: a given added mass replaces the
shapes', a given damping replaces the strip drag, a given volume the shapes'
volume. A link given parameters in two places (``<hydrodynamics>`` and a block, or
two blocks) is refused, and so is every ``<gazebo><plugin>`` that looks
hydrodynamic (its filename mentions uuv, hydrodynamics, buoyancy, underwater or
freefloating_gazebo's fluid) but is not one of the blocks read here, unless it is a
UUV Simulator fin or thruster plugin (:data:`~uvms_pin.readers.uuv_block.
UUV_ACTUATOR_PLUGINS`, read with the actuators) or another UUV Simulator plugin that
holds no hydrodynamic element (sensors).

The file's density (:func:`_file_fluid`) is the one the blocks agree on; a density the
home simulator never uses (gz-sim's ``<water_density>``) is reported, not refused, when
it disagrees; disagreeing densities that have an effect are refused when the model is
built, unless the user gives the density (:func:`uvms_pin.fluid_choice.choose_fluid`).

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
from uvms_pin.readers.block_parameters import (
    SOURCE_UUV,
    BlockLink,
    PluginBlock,
    WeightBuoyancy,
)
from uvms_pin.readers.freefloating_block import read_freefloating_links
from uvms_pin.readers.gz_block import (
    is_gz_buoyancy_block,
    is_gz_hydrodynamics_block,
    read_gz_buoyancy_block,
    read_gz_hydrodynamics_block,
)
from uvms_pin.readers.hydro_element import parse_hydro_override
from uvms_pin.readers.safe_xml import URDFSource
from uvms_pin.readers.uuv_block import is_uuv_actuator_plugin, is_uuv_block, read_uuv_block

__all__ = [
    "HYDRODYNAMIC_PLUGIN_PATTERN",
    "SOURCE_ELEMENT",
    "SOURCE_SHAPE",
    "SOURCE_DEFAULT",
    "PARAMETERS",
    "SHAPE_VALUES",
    "LinkHydroParameters",
    "FileFluid",
    "HydroParameters",
    "WeightBuoyancy",
    "read_hydro_parameters",
    "override_at_density",
]

FloatArray = NDArray[np.float64]

HYDRODYNAMIC_PLUGIN_PATTERN = re.compile(r"uuv|hydrodynamic|buoyan|underwater|freefloating_"
                                         r"gazebo_fluid", re.IGNORECASE)
"""A ``<plugin filename>`` matching this holds (or may hold) hydrodynamic parameters."""

FFG_FLUID_PATTERN = re.compile(r"freefloating_gazebo_fluid", re.IGNORECASE)
"""freefloating_gazebo's fluid plugin: a world plugin (freefloating_gazebo_fluid.cpp:39)."""

SOURCE_ELEMENT = "<hydrodynamics>"
"""Source label of values from the link's own ``<hydrodynamics>`` element."""

SOURCE_SHAPE = "shape"
"""Source label of values implied by the link's collision shapes."""

SOURCE_DEFAULT = "default"
"""Source label of defaults (per-shape C_D, zero added mass, CoB at the origin)."""

PARAMETERS = ("volume", "center_of_buoyancy", "added_mass", "damping", "drag_coefficient")
"""The parameters whose source ``uvms info`` reports, in that order."""

SHAPE_VALUES = ("volume", "center of buoyancy", "added mass", "damping")
"""What a link's collision shapes give it unless given explicitly (damping: strip drag)."""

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
        weight_buoyancy: The buoyancy is a multiple of the weight, its volume
            resolved at the fluid used (:func:`override_at_density`), or None.
        hints: Values read that do not change the dynamics, with what they are.
        plugin: The plugin block that gives them (``<gazebo><plugin ...>``), None
            for ``<hydrodynamics>`` or nothing: a block describes the whole body
            Gazebo makes of the link (:mod:`uvms_pin.readers.merged_bodies`).
    """

    link: str
    override: HydroOverride | None
    sources: dict[str, str] = field(default_factory=dict)
    weight_buoyancy: WeightBuoyancy | None = None
    hints: dict[str, str] = field(default_factory=dict)
    plugin: str | None = None

    @property
    def neutrally_buoyant(self) -> bool:
        """True when the volume is resolved from the weight (:attr:`weight_buoyancy`)."""
        return self.weight_buoyancy is not None

    def shape_values_needed(self) -> tuple[str, ...]:
        """The values this link takes from its collision shapes, given nowhere else.

        Each of :data:`SHAPE_VALUES` not given explicitly: the volume (a value or
        ``<neutrally_buoyant>``), the center of buoyancy, the added mass, and the
        damping (a damping law without a drag coefficient, which would bring the
        shapes' strips back). An open collision mesh is accepted only where this is
        empty (:func:`uvms_pin.readers.meshes.load_collision_mesh`).
        """
        o = self.override
        given = {
            "volume": self.neutrally_buoyant or (o is not None and o.volume is not None),
            "center of buoyancy": o is not None and o.center_of_buoyancy is not None,
            "added mass": o is not None and o.added_mass is not None,
            "damping": o is not None and o.has_damping_law and o.drag_coefficient is None,
        }
        return tuple(name for name in SHAPE_VALUES if not given[name])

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


@dataclass(frozen=True)
class FileFluid:
    """The fluid the file's plugin blocks give, merged over the blocks (None where none).

    Attributes:
        rho: The density the blocks agree on [kg/m^3] (a density without effect only
            when no other is given), or None (none given, or they disagree).
        rho_source: Where it came from.
        current_W: Constant current in the world frame (z up) [m/s], shape (3,).
        current_source: Where it came from.
        densities: Every density read, ``(rho [kg/m^3], source)``, with an effect or
            not: what a density the user gives overrides.
        conflict: Why the densities with an effect disagree (one line), or None; the
            model then needs the user's density.
        label: The file, for messages.
        currents: Every current read, ``(current_W [m/s] as 3 floats, source)``: what a
            current the user gives overrides.
        current_conflict: Why the blocks' currents disagree (one line), or None; the
            model then needs the user's current.
    """

    rho: float | None = None
    rho_source: str | None = None
    current_W: FloatArray | None = None
    current_source: str | None = None
    densities: tuple[tuple[float, str], ...] = ()
    conflict: str | None = None
    label: str | None = None
    currents: tuple[tuple[tuple[float, float, float], str], ...] = ()
    current_conflict: str | None = None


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

    def weight_buoyancy(self, link: str) -> WeightBuoyancy | None:
        """The link's buoyancy as a multiple of its weight, or None.

        UUV Simulator's ``<neutrally_buoyant>``, freefloating_gazebo's ``<compensation>``.
        """
        entry = self.links.get(link)
        return None if entry is None else entry.weight_buoyancy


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
    masses = {e.get("name", ""): _link_mass(e) for e in source.root.findall("link")}
    fixed_parent = {child.get("link", ""): parent.get("link", "")
                    for j in source.root.findall("joint") if j.get("type") == "fixed"
                    for child in j.findall("child") for parent in j.findall("parent")}
    merged = _merged_masses(masses, fixed_parent)
    blocks = []
    for gazebo in source.root.iter("gazebo"):
        for plugin in gazebo.findall("plugin"):
            if is_uuv_actuator_plugin(plugin):
                continue  # a fin or thruster: read with the actuators, not a fluid block
            if FFG_FLUID_PATTERN.search(plugin.get("filename", "")):
                raise HydroModelError(
                    "freefloating_gazebo's fluid plugin is a world plugin: it belongs in the "
                    ".world file, from where it reads each link's <buoyancy> or <fluid> "
                    "(freefloating_gazebo_fluid.cpp:39-89, 253-292); remove it from the URDF "
                    "(the links' elements are read here)", path=label,
                    element=plugin_label(plugin))
            if is_uuv_block(plugin):
                blocks.append(read_uuv_block(plugin, label, merged))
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
    ffg = read_freefloating_links(source.root, label, masses, set(fixed_parent))
    if ffg is not None:
        blocks.append(ffg)
    return blocks


def _file_fluid(blocks: list[PluginBlock], label: str) -> FileFluid:
    """The file's fluid: the density and current the blocks agree on.

    Densities with an effect (UUV ``<fluid_density>`` or its default, gz Buoyancy's)
    decide; gz ``<water_density>``, which gz-sim never uses, decides only without them,
    and is reported (warning and ``uvms info`` hint) when it disagrees with the density
    decided; when only such densities exist and they disagree, the first decides and
    each other is reported. Disagreeing densities with an effect leave ``rho`` None with a
    :attr:`FileFluid.conflict`: the user's density settles it, else the model is refused
    (:func:`uvms_pin.fluid_choice.choose_fluid`).

    Currents are decided the same way: disagreeing ones leave ``current_W`` None with a
    :attr:`FileFluid.current_conflict`, which the user's current settles.
    """
    read = [(b.fluid.rho, str(b.fluid.rho_source), b.plugin, b.fluid.rho_has_effect)
            for b in blocks if b.fluid.rho is not None]
    effective = [entry for entry in read if entry[3]]
    tier = effective or read
    rho = rho_source = conflict = None
    if tier and all(entry[0] == tier[0][0] for entry in tier):
        rho, rho_source = tier[0][0], tier[0][1]
    elif tier and not effective:  # none has an effect in gz-sim: nothing to settle
        rho, rho_source = tier[0][0], (f"{tier[0][1]}, the first of the file's disagreeing "
                                       "densities, none of which gz-sim uses")
    elif tier:
        conflict = "fluid densities disagree: " + "; ".join(
            f"{r:g} kg/m^3 ({src} of {plugin})" for r, src, plugin, _ in tier)
    if rho is not None:
        for r, src, plugin, effect in read:
            if not effect and r != rho:
                warnings.warn(
                    f"file '{label}', {plugin}: {src} {r:g} kg/m^3 disagrees with the "
                    f"file's density {rho:g} kg/m^3 ({rho_source}); read, no effect: gz-sim "
                    "never uses <water_density> for a force (Hydrodynamics.cc at "
                    "57e28a00^:296)", HydroModelWarning, stacklevel=3)
    currents = [(tuple(float(x) for x in b.fluid.current_W), str(b.fluid.current_source),
                 b.plugin) for b in blocks if b.fluid.current_W is not None]
    current = current_source = current_conflict = None
    if currents and all(c == currents[0][0] for c, _, _ in currents):
        current, current_source = np.array(currents[0][0]), currents[0][1]
    elif currents:
        current_conflict = "currents disagree: " + "; ".join(
            f"{list(c)} m/s ({src} of {plugin})" for c, src, plugin in currents)
    return FileFluid(rho, rho_source, current, current_source,
                     tuple((r, src) for r, src, _, _ in read), conflict, label,
                     tuple((c, src) for c, src, _ in currents), current_conflict)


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
    if block.weight_buoyancy is not None:
        sources["volume"] = block.weight_buoyancy.source
    return LinkHydroParameters(name, override, sources, block.weight_buoyancy, block.hints,
                               block.plugin)


def _merged_masses(masses: dict[str, float], fixed_parent: dict[str, str]) -> dict[str, float]:
    """Link -> mass [kg] of the link Gazebo makes of it: its own and every link fixed to it.

    A link merged away keeps its own (a block naming it is refused,
    :mod:`uvms_pin.readers.merged_bodies`). A cycle of fixed joints, refused elsewhere,
    stops the walk.
    """
    merged = dict(masses)
    for name, mass in masses.items():
        head, seen = name, {name}
        while head in fixed_parent and fixed_parent[head] not in seen:
            head = fixed_parent[head]
            seen.add(head)
        if head != name and head in merged:
            merged[head] += mass
    return merged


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
        # a collision mesh gives added mass as a primitive does (an open one is accepted
        # only where the added mass is given); visuals give none
        collisions = elem.findall("collision")
        if (_link_mass(elem) > 0.0 and not collisions and override is not None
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
    weight_buoyancy: WeightBuoyancy | bool | None,
    mass: float,
    rho: float,
    *,
    g: float,
    link: str,
    label: str | None = None,
) -> HydroOverride | None:
    """The override with the volume of a buoyancy given from the weight resolved.

    UUV Simulator's ``<neutrally_buoyant>`` makes buoyancy equal weight
    (``BuoyantObject.cc``:66-79, 113-118), freefloating_gazebo's ``<compensation>`` a
    multiple of it (``hydro_model_parser.cpp``:317): ``rho V g`` equals that force at
    whatever fluid is used, so the volume is resolved only when the fluid is known
    (:meth:`~uvms_pin.readers.block_parameters.WeightBuoyancy.volume`).

    Args:
        override: The link's merged override.
        weight_buoyancy: The link's buoyancy from its weight (True: neutrally
            buoyant), or None/False.
        mass: The rigid mass of the body the block describes [kg]: the link's and
            those of the links fixed to it, which Gazebo merges into it
            (:mod:`uvms_pin.readers.merged_bodies`); a buoyancy from the link's own
            mass (freefloating_gazebo, :attr:`WeightBuoyancy.link_mass`) uses that.
        rho: The fluid density [kg/m^3].
        g: The fluid's gravity [m/s^2].
        link: Link name, for messages.
        label: File name, for messages.

    Raises:
        HydroModelError: when such a link has no mass.
    """
    if not weight_buoyancy:
        return override
    weight = WeightBuoyancy() if weight_buoyancy is True else weight_buoyancy
    if not weight.mass(mass) > 0.0:
        raise HydroModelError(f"{weight.source} needs a link with mass, or links with mass "
                              "fixed to it (buoyancy from the weight of the body Gazebo "
                              "merges)", path=label, element=f"link '{link}'")
    return dataclasses.replace(override or HydroOverride(),
                               volume=weight.volume(mass, rho, g))
