"""Validated description of the links and joints of a URDF (no Pinocchio).

:func:`parse_description` walks the checked XML once and refuses, with a message
naming the file, the link or joint and the value, everything the dynamics cannot
use: unknown joint types, non-positive dimensions or masses, broken trees,
malformed ``<hydrodynamics>`` elements (docs/urdf.md). Every number is read in
urdfdom's grammar (:mod:`uvms_pin.readers.numbers`), and what urdfdom would drop or
ignore (a missing inertia entry, a repeated element) is refused, as are values
beyond the load limits (docs/robustness.md); a joint's second ``<origin>``, which
urdfdom ignores, is read as urdfdom reads it and reported
(:attr:`URDFDescription.ignored`, with everything else the model does not use). The
Pinocchio path takes each link's collision shapes from here; the Kane path reads the
same file with yourdfpy and uses only
:func:`~uvms_pin.readers.hydro_element.parse_hydro_override` (re-exported here).
"""

from __future__ import annotations

import dataclasses
import xml.etree.ElementTree as ET
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from hydrodynamics import (
    Cuboid,
    Cylinder,
    HydrodynamicsError,
    HydroOverride,
    Shape,
    Sphere,
    merge_lumped_inertia,
)
from uvms_pin.readers._urdf_elements import MAX_LENGTH, rpy_to_matrix
from uvms_pin.readers._urdf_elements import Context as _Context
from uvms_pin.readers._urdf_elements import bounded as _bounded
from uvms_pin.readers._urdf_elements import double as _double
from uvms_pin.readers._urdf_elements import origin as _origin
from uvms_pin.readers._urdf_elements import positive as _positive
from uvms_pin.readers._urdf_elements import single as _single
from uvms_pin.readers._urdf_elements import vector as _vector
from uvms_pin.readers.hydro_element import parse_hydro_override
from uvms_pin.readers.hydro_sources import (
    SHAPE_VALUES,
    FileFluid,
    HydroParameters,
    WeightBuoyancy,
    read_hydro_parameters,
)
from uvms_pin.readers.ignored import IgnoredElement, report_ignored
from uvms_pin.readers.implied_locks import limit_locks
from uvms_pin.readers.joints import MAX_AXIS_NORM, SUPPORTED_JOINT_TYPES, JointSpec, read_joint
from uvms_pin.readers.measurement import MeasurementSpec, parse_measurement
from uvms_pin.readers.merged_bodies import HydroRole, LinkFacts, hydro_roles
from uvms_pin.readers.meshes import load_collision_mesh, resolve_mesh_path
from uvms_pin.readers.safe_xml import URDFSource
from uvms_pin.readers.thrusters import ThrusterSpec, parse_thrusters
from uvms_pin.readers.uuv_actuators import read_uuv_actuators
from uvms_pin.readers.uuv_fins import FinSpec

__all__ = [
    "INERTIA_KEYS",
    "MAX_AXIS_NORM",
    "MAX_INERTIA",
    "MAX_LENGTH",
    "MAX_MASS",
    "MIN_MASS",
    "SUPPORTED_JOINT_TYPES",
    "CollisionSpec",
    "LinkSpec",
    "JointSpec",
    "URDFDescription",
    "rpy_to_matrix",
    "parse_description",
    "parse_hydro_override",
]

FloatArray = NDArray[np.float64]

MAX_MASS = 1.0e12
"""Largest link mass accepted at load [kg]."""

MIN_MASS = 1.0e-9
"""Smallest link mass accepted at load [kg]: Pinocchio's inertia sum divides by
``max(m, eps)`` (eps = 2.2e-16), so a smaller mass gets a wrong center of mass."""

MAX_INERTIA = MAX_MASS * MAX_LENGTH**2
"""Largest inertia entry accepted at load [kg m^2]."""



@dataclass(frozen=True)
class CollisionSpec:
    """One ``<collision>`` of a link.

    Attributes:
        kind: 'box', 'cylinder', 'sphere' or 'mesh'.
        shape: The hydrodynamic shape (a :class:`hydrodynamics.MeshShape` inferred
            from the file for a mesh); None for an open mesh whose values the link is
            given elsewhere (contact and visuals only).
        R_LS: Orientation of the geometry in the link frame, shape (3, 3).
        p_LS: Origin of the geometry in the link frame [m], shape (3,).
        mesh_path: The mesh file read (real path), or None for a primitive.
        unused: Why a mesh gives no hydrodynamic shape (its open edges), or "".
    """

    kind: str
    shape: Shape | None
    R_LS: FloatArray
    p_LS: FloatArray
    mesh_path: str | None = None
    unused: str = ""


@dataclass(frozen=True)
class LinkSpec:
    """One ``<link>``.

    Attributes:
        name: Link name.
        mass: Rigid mass [kg] (0 for a link without ``<inertial>``), with the masses
            of its ``<hydrodynamics><lumped>`` loads added.
        com_L: Center of gravity in the link frame [m], shape (3,) (lumped loads
            included).
        inertia_L: Rotational inertia about the center of gravity, in link axes
            [kg m^2], shape (3, 3) (lumped point masses included).
        collisions: Its collision geometries.
        override: Its explicit hydrodynamic values (``<hydrodynamics>`` or a
            simulator's plugin block, :mod:`uvms_pin.readers.hydro_sources`), or None.
        weight_buoyancy: Its buoyancy as a multiple of its weight, the volume resolved
            at the fluid used (:func:`uvms_pin.readers.hydro_sources.override_at_density`),
            or None.
        massless_inertial: It has an ``<inertial>`` of mass 0 (a frame).
    """

    name: str
    mass: float
    com_L: FloatArray
    inertia_L: FloatArray
    collisions: tuple[CollisionSpec, ...]
    override: HydroOverride | None
    weight_buoyancy: WeightBuoyancy | None = None
    massless_inertial: bool = False


@dataclass(frozen=True)
class URDFDescription:
    """Links and joints of a checked URDF.

    Attributes:
        source: The checked document.
        robot_name: The ``<robot name>``.
        links: Links by name, in document order.
        joints: Joints by name, in document order.
        root_link: Name of the one link that is no joint's child.
        hydro_parameters: Every link's explicit hydrodynamic parameters with their
            sources, and the fluid the file's plugin blocks give.
        package_paths: Package roots given by the user for mesh files, name -> folder.
        mesh_volume: How mesh volumes were taken (``"mesh"`` or ``"hull"``).
        mesh_dirs: Folders given by the user for relative mesh paths.
        continuous_unlimited: Revolute joints without ``<limit>`` were read as continuous.
        thrusters: The ``<thruster>`` elements (:mod:`uvms_pin.readers.thrusters`), in
            document order, then UUV Simulator's thruster plugins in ``thrusterID``
            order (:mod:`uvms_pin.readers.uuv_thrusters`).
        fins: UUV Simulator's fin plugins in ``fin_id`` order (:mod:`uvms_pin.readers.uuv_fins`).
        implied_locks: Joints the file itself locks, name -> (position [rad or m],
            why), which :func:`~uvms_pin.readers.resolve_locked_joints` always locks:
            a ``<limit>`` with ``lower == upper`` (:mod:`uvms_pin.readers.implied_locks`)
            and the joints UUV Simulator's rotor and fin plugins drive
            (:mod:`uvms_pin.readers.uuv_actuators`).
        hydro_roles: What Gazebo makes of each link in the water, by link name
            (:mod:`uvms_pin.readers.merged_bodies`).
        ignored: What the file holds that the model does not use, each with why
            (:mod:`uvms_pin.readers.ignored`).
        measurement: The ``<measurement>`` element: the IMU's link and rotation and the
            logs' clock shift, each None when absent (:mod:`uvms_pin.readers.measurement`).
    """

    source: URDFSource
    robot_name: str
    links: dict[str, LinkSpec]
    joints: dict[str, JointSpec]
    root_link: str
    hydro_parameters: HydroParameters = HydroParameters({}, FileFluid())
    package_paths: Mapping[str, str] | None = None
    mesh_volume: str = "mesh"
    mesh_dirs: tuple[str, ...] = ()
    continuous_unlimited: bool = False
    thrusters: tuple[ThrusterSpec, ...] = ()
    fins: tuple[FinSpec, ...] = ()
    implied_locks: Mapping[str, tuple[float, str]] = dataclasses.field(default_factory=dict)
    hydro_roles: Mapping[str, HydroRole] = dataclasses.field(default_factory=dict)
    ignored: tuple[IgnoredElement, ...] = ()
    measurement: MeasurementSpec = MeasurementSpec()


def _geometry(ctx: _Context, where: str, elem: ET.Element, tag: str,
              needed: tuple[str, ...] = SHAPE_VALUES) -> CollisionSpec:
    """A ``<collision>`` or ``<visual>``: origin and geometry, numbers checked.

    ``needed``: the values the link takes from its shapes (an open collision mesh is
    accepted only when it is empty).
    """
    xyz, rpy = _origin(ctx, where, _single(ctx, where, elem, "origin"))
    geometry = _single(ctx, where, elem, "geometry")
    if geometry is None or len(geometry) == 0:
        raise ctx.error(where, f"<{tag}> has no <geometry>")
    if len(geometry) > 1:
        raise ctx.error(where, f"<{tag}> <geometry> has {len(geometry)} shapes; urdfdom reads "
                               "only the first, so only one is accepted")
    geo = geometry[0]
    shape: Shape | None
    try:
        if geo.tag == "box":
            size = _vector(ctx, where, "box size", geo.get("size"))
            if np.any(size <= 0.0):
                raise ctx.error(where, f"box size must be > 0, got {size.tolist()}")
            shape = Cuboid(tuple(size))
        elif geo.tag == "cylinder":
            shape = Cylinder(
                _positive(ctx, where, "cylinder radius", geo.get("radius")),
                _positive(ctx, where, "cylinder length", geo.get("length")),
            )
        elif geo.tag == "sphere":
            shape = Sphere(_positive(ctx, where, "sphere radius", geo.get("radius")))
        elif geo.tag == "mesh":
            filename = geo.get("filename")
            if filename is None:
                raise ctx.error(where, "<mesh> has no filename")
            scale = (_vector(ctx, where, "mesh scale", geo.get("scale"))
                     if geo.get("scale") is not None else np.ones(3))
            if tag != "collision":
                shape = None  # a visual mesh is drawn by the viewer, not read here
            else:
                real = resolve_mesh_path(filename, urdf_path=ctx.path,
                                         package_paths=ctx.package_paths, where=where,
                                         mesh_dirs=ctx.mesh_dirs)
                shape, unused = load_collision_mesh(
                    real, tuple(scale), needed=needed, mesh_volume=ctx.mesh_volume,
                    label=ctx.label, where=where)
                return CollisionSpec("mesh", shape, rpy_to_matrix(rpy), xyz, str(real),
                                     unused)
        else:
            raise ctx.error(where, f"unknown geometry <{geo.tag}>")
    except HydrodynamicsError as exc:
        raise ctx.error(where, str(exc)) from exc
    return CollisionSpec(geo.tag, shape, rpy_to_matrix(rpy), xyz)


_GEOMETRY_NUMBERS = {
    "box": (("size", 3),),
    "cylinder": (("radius", 1), ("length", 1)),
    "sphere": (("radius", 1),),
    "mesh": (("scale", 3),),
}
"""Numeric attributes of each geometry (count 3: a vector; 1: a scalar)."""


def _visual_numbers(ctx: _Context, where: str, elem: ET.Element) -> None:
    """Check that urdfdom and yourdfpy can read a ``<visual>`` (urdfdom drops it otherwise).

    Its structure (one geometry with its attributes) and the grammar of its numbers
    only: what the values mean (e.g. a positive size) is :mod:`uvms_pin.viz`'s business.
    """
    for origin in elem.findall("origin"):
        for key in ("xyz", "rpy"):
            if origin.get(key) is not None:
                _vector(ctx, where, f"origin {key}", origin.get(key))
    geometry = _single(ctx, where, elem, "geometry")
    if geometry is None or len(geometry) == 0:
        raise ctx.error(where, "<visual> has no <geometry> (urdfdom would drop the visual)")
    if len(geometry) > 1:
        raise ctx.error(where, f"<visual> <geometry> has {len(geometry)} shapes; urdfdom reads "
                               "only the first, so only one is accepted")
    for geo in geometry:
        if geo.tag == "mesh" and geo.get("filename") is None:
            raise ctx.error(where, "<mesh> has no filename")
        for key, count in _GEOMETRY_NUMBERS.get(geo.tag, ()):
            text = geo.get(key)
            if text is None:
                if geo.tag != "mesh":
                    raise ctx.error(where, f"{geo.tag} {key} is missing")
                continue
            if count == 3:
                _vector(ctx, where, f"{geo.tag} {key}", text)
            else:
                _double(ctx, where, f"{geo.tag} {key}", text)


INERTIA_KEYS = ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")
"""Attributes of ``<inertia>``: all six are required, as by urdfdom (which drops the
whole inertial, silently to the model, when one is missing)."""


def _inertial(ctx: _Context, where: str, inertial: ET.Element) -> tuple[float, FloatArray,
                                                                         FloatArray]:
    """Mass [kg], center of mass in the link frame [m] and inertia about it [kg m^2]."""
    mass_elem = _single(ctx, where, inertial, "mass")
    if mass_elem is None:
        raise ctx.error(where, "<inertial> has no <mass>")
    mass = _double(ctx, where, "mass", mass_elem.get("value"))
    if mass < 0.0:
        raise ctx.error(where, f"mass must be > 0, got {mass:g} (0 makes a massless frame)")
    _bounded(ctx, where, "mass", mass, MAX_MASS, "kg")
    if 0.0 < mass < MIN_MASS:  # exactly 0 is a massless frame (as Pinocchio reads it)
        raise ctx.error(where, f"mass {mass:g} kg is below the limit of {MIN_MASS:g} kg "
                               "(Pinocchio's inertia sums lose the center of mass below it; "
                               "give 0 or omit <inertial> for a massless link)")
    com, inertial_rpy = _origin(ctx, where, _single(ctx, where, inertial, "origin"))
    inertia = _single(ctx, where, inertial, "inertia")
    if inertia is None:
        raise ctx.error(where, "<inertial> has no <inertia>")
    missing = [k for k in INERTIA_KEYS if inertia.get(k) is None]
    if missing:
        raise ctx.error(where, f"<inertia> lacks {', '.join(missing)}: all of "
                               f"{', '.join(INERTIA_KEYS)} are required (urdfdom would drop "
                               "the inertial)")
    vals = {k: _double(ctx, where, f"inertia {k}", inertia.get(k)) for k in INERTIA_KEYS}
    _bounded(ctx, where, "inertia", np.array(list(vals.values())), MAX_INERTIA, "kg m^2")
    matrix = np.array(
        [
            [vals["ixx"], vals["ixy"], vals["ixz"]],
            [vals["ixy"], vals["iyy"], vals["iyz"]],
            [vals["ixz"], vals["iyz"], vals["izz"]],
        ]
    )
    lam = np.linalg.eigvalsh(matrix)
    if lam[0] < -1e-12 * max(1.0, abs(lam[-1])):
        raise ctx.error(where, f"inertia is not positive semi-definite (eigenvalues {lam})")
    R = rpy_to_matrix(inertial_rpy)
    return mass, com, R @ matrix @ R.T


def _link(ctx: _Context, elem: ET.Element, hydro: HydroParameters) -> LinkSpec:
    name = elem.get("name")
    if not name:
        raise ctx.error("<link>", "a link has no name")
    where = f"link '{name}'"
    mass, com, inertia_L = 0.0, np.zeros(3), np.zeros((3, 3))
    inertial = _single(ctx, where, elem, "inertial")
    if inertial is not None:
        mass, com, inertia_L = _inertial(ctx, where, inertial)
    entry = hydro.links.get(name)
    needed = entry.shape_values_needed() if entry is not None else SHAPE_VALUES
    collisions = tuple(_geometry(ctx, where, c, "collision", needed)
                       for c in elem.findall("collision"))
    for visual in elem.findall("visual"):
        _visual_numbers(ctx, where + " <visual>", visual)
    _single(ctx, where, elem, "hydrodynamics")  # a repeated element is refused
    override = hydro.override(name)  # <hydrodynamics> or a plugin block, merged
    massless = inertial is not None and mass == 0.0
    if override is not None and override.lumped:  # point masses join the rigid inertia
        mass, com, inertia_L = merge_lumped_inertia(mass, com, inertia_L, override.lumped)
    return LinkSpec(name, mass, com, inertia_L, collisions, override,
                    hydro.weight_buoyancy(name), massless_inertial=massless and mass == 0.0)


def _materials(ctx: _Context, root: ET.Element) -> set[str]:
    """Names of the top-level ``<material>`` elements, each named once (as urdfdom asks)."""
    names: set[str] = set()
    for material in root.findall("material"):
        name = material.get("name")
        if not name:
            raise ctx.error("<material>", "a material has no name")
        if name in names:
            raise ctx.error(f"material '{name}'", "is defined twice (urdfdom refuses the file)")
        names.add(name)
    return names


def parse_description(
    source: URDFSource,
    *,
    package_paths: Mapping[str, str | Path] | None = None,
    mesh_volume: str = "mesh",
    continuous_unlimited: bool = False,
    mesh_dirs: Sequence[str | Path] = (),
) -> URDFDescription:
    """Validate a checked URDF and describe its links and joints.

    Args:
        source: The checked document.
        package_paths: Package roots for ``package://`` mesh files, name -> folder
            (:func:`uvms_pin.readers.meshes.resolve_mesh_path`).
        mesh_volume: ``"mesh"`` (closed meshes only) or ``"hull"`` (convex hulls).
        continuous_unlimited: Read a revolute joint without ``<limit>`` as a
            continuous joint (urdfdom refuses it; docs/urdf.md).
        mesh_dirs: Folders for relative mesh paths, after the URDF's folder.

    Raises:
        URDFStructureError: for an invalid link, joint or tree, naming it.
        HydroModelError: for a malformed ``<hydrodynamics>`` element or plugin block,
            a link given parameters in two places (docs/urdf.md), or a mesh that
            cannot be found, read or closed.
    """
    paths = {str(k): str(v) for k, v in (package_paths or {}).items()}
    dirs = tuple(str(d) for d in mesh_dirs)
    ctx = _Context(source, paths, mesh_volume, continuous_unlimited, dirs)
    root = source.root
    if not root.get("name"):
        raise ctx.error("<robot>", "the robot has no name (urdfdom requires one)")
    materials = _materials(ctx, root)
    for elem in root.findall("link"):
        for visual in elem.findall("visual"):
            for material in visual.findall("material"):
                defined = material.find("color") is not None or material.find(
                    "texture") is not None
                if not defined and material.get("name") not in materials:
                    raise ctx.error(f"link '{elem.get('name')}' <visual>",
                                    f"material {material.get('name')!r} is not defined")
    links: dict[str, LinkSpec] = {}
    for elem in root.findall("link"):
        if not elem.get("name"):
            raise ctx.error("<link>", "a link has no name")
    hydro = read_hydro_parameters(source)
    for elem in root.findall("link"):
        link = _link(ctx, elem, hydro)
        if link.name in links:
            raise ctx.error(f"link '{link.name}'", "is defined twice")
        links[link.name] = link
    if not links:
        raise ctx.error("<robot>", "the URDF has no link")
    joints: dict[str, JointSpec] = {}
    parent_of: dict[str, str] = {}
    for elem in root.findall("joint"):
        joint = read_joint(ctx, elem, links)
        if joint.name in joints:
            raise ctx.error(f"joint '{joint.name}'", "is defined twice")
        if joint.child in parent_of:
            raise ctx.error(
                f"joint '{joint.name}'",
                f"link '{joint.child}' already has parent joint '{parent_of[joint.child]}'",
            )
        joints[joint.name] = joint
        parent_of[joint.child] = joint.name
    roots = [name for name in links if name not in parent_of]
    if len(roots) != 1:
        raise ctx.error("<robot>", f"the URDF must have exactly one root link, found {roots}")
    # every link reachable from the root (no cycles)
    children: dict[str, list[str]] = {}
    for j in joints.values():
        children.setdefault(j.parent, []).append(j.child)
    seen, stack = set(), [roots[0]]
    while stack:
        link = stack.pop()
        seen.add(link)
        stack.extend(c for c in children.get(link, []) if c not in seen)
    if seen != set(links):
        raise ctx.error("<robot>", f"links not connected to the root: {sorted(set(links) - seen)}")
    thrusters = parse_thrusters(root, list(links), ctx.label)
    plugins = read_uuv_actuators(root, ctx.label, links, joints,
                                 {n: rpy_to_matrix(j.rpy) for n, j in joints.items()},
                                 tuple(t.name for t in thrusters))
    return URDFDescription(source, root.get("name", ""), links, joints, roots[0], hydro,
                           paths, mesh_volume, dirs, continuous_unlimited,
                           thrusters + plugins.thrusters, plugins.fins,
                           {**limit_locks(joints), **plugins.implied_locks},
                           _roles(ctx, links, joints, hydro),
                           report_ignored(ctx.ignored, root, ctx.label),
                           parse_measurement(root, links, ctx.label))


def _roles(ctx: _Context, links: dict[str, LinkSpec], joints: dict[str, JointSpec],
           hydro: HydroParameters) -> dict[str, HydroRole]:
    """The role of each link in the water (:mod:`uvms_pin.readers.merged_bodies`)."""
    facts = [LinkFacts(name, link.mass, bool(link.collisions), hydro.links[name])
             for name, link in links.items()]
    fixed = {j.child: j.parent for j in joints.values() if j.type == "fixed"}
    return hydro_roles(facts, fixed, label=ctx.label)
