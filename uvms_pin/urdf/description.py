"""Validated description of the links and joints of a URDF (no Pinocchio).

:func:`parse_description` walks the checked XML once and refuses, with a message
naming the file, the link or joint and the value, everything the dynamics cannot
use: unknown joint types, non-positive dimensions or masses, broken trees,
malformed ``<hydrodynamics>`` elements (docs/urdf.md). The Pinocchio path takes
each link's collision shapes from here; the Kane path reads the same file with
yourdfpy and uses only :func:`parse_hydro_override` from this module.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from hydrodynamics import (
    Cuboid,
    Cylinder,
    HydrodynamicsError,
    HydroOverride,
    LumpedLoad,
    Shape,
    Sphere,
    merge_lumped_inertia,
)
from uvms_pin.errors import HydroModelError, URDFStructureError
from uvms_pin.urdf.hydro_sources import FileFluid, HydroParameters, read_hydro_parameters
from uvms_pin.urdf.meshes import load_mesh_shape, resolve_mesh_path
from uvms_pin.urdf.safe_xml import URDFSource
from uvms_pin.urdf.text_form import attribute_or_text

__all__ = [
    "DEFAULT_LOCKED_JOINTS",
    "SUPPORTED_JOINT_TYPES",
    "CollisionSpec",
    "LinkSpec",
    "JointSpec",
    "URDFDescription",
    "rpy_to_matrix",
    "parse_description",
    "parse_hydro_override",
    "resolve_locked_joints",
]

FloatArray = NDArray[np.float64]

SUPPORTED_JOINT_TYPES = ("revolute", "continuous", "prismatic", "fixed")

DEFAULT_LOCKED_JOINTS: tuple[str, ...] = ("claw",)
"""Joints locked when ``locked_joints`` is None and the URDF has them: the bundled
model's claw (the paper's dynamics has 10 DOF, eq. 40.1)."""


def rpy_to_matrix(rpy: FloatArray | tuple[float, float, float]) -> FloatArray:
    """URDF roll-pitch-yaw to a rotation matrix, ``Rz(yaw) Ry(pitch) Rx(roll)``."""
    r, p, y = (float(x) for x in rpy)
    cr, sr = math.cos(r), math.sin(r)
    cp, sp = math.cos(p), math.sin(p)
    cy, sy = math.cos(y), math.sin(y)
    return np.array(
        [
            [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
            [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
            [-sp, cp * sr, cp * cr],
        ]
    )


@dataclass(frozen=True)
class CollisionSpec:
    """One ``<collision>`` of a link.

    Attributes:
        kind: 'box', 'cylinder', 'sphere' or 'mesh'.
        shape: The hydrodynamic shape (a :class:`hydrodynamics.MeshShape` inferred
            from the file for a mesh).
        R_LS: Orientation of the geometry in the link frame, shape (3, 3).
        p_LS: Origin of the geometry in the link frame [m], shape (3,).
        mesh_path: The mesh file read (real path), or None for a primitive.
    """

    kind: str
    shape: Shape | None
    R_LS: FloatArray
    p_LS: FloatArray
    mesh_path: str | None = None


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
            simulator's plugin block, :mod:`uvms_pin.urdf.hydro_sources`), or None.
        neutrally_buoyant: Its volume is ``mass / rho`` at the density used
            (:func:`uvms_pin.urdf.hydro_sources.override_at_density`).
        massless_inertial: It has an ``<inertial>`` of mass 0 (a frame).
    """

    name: str
    mass: float
    com_L: FloatArray
    inertia_L: FloatArray
    collisions: tuple[CollisionSpec, ...]
    override: HydroOverride | None
    neutrally_buoyant: bool = False
    massless_inertial: bool = False

    @property
    def needs_hydrodynamics(self) -> bool:
        """True when the link is a body in the water (has mass, geometry or overrides)."""
        return self.mass > 0.0 or bool(self.collisions) or self.override is not None


@dataclass(frozen=True)
class JointSpec:
    """One ``<joint>``.

    Attributes:
        name: Joint name.
        type: One of :data:`SUPPORTED_JOINT_TYPES`.
        parent: Parent link name.
        child: Child link name.
        xyz: Origin translation in the parent link frame [m], shape (3,).
        rpy: Origin roll-pitch-yaw [rad], shape (3,).
        axis: Unit joint axis in the joint frame, shape (3,).
        lower: Lower limit [rad or m] (-inf when none).
        upper: Upper limit [rad or m] (+inf when none).
    """

    name: str
    type: str
    parent: str
    child: str
    xyz: FloatArray
    rpy: FloatArray
    axis: FloatArray
    lower: float
    upper: float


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


class _Context:
    """Error factory that knows the file (and how to find its meshes)."""

    def __init__(self, source: URDFSource, package_paths: Mapping[str, str] | None = None,
                 mesh_volume: str = "mesh", continuous_unlimited: bool = False,
                 mesh_dirs: Sequence[str] = ()):
        self.label = source.label
        self.continuous_unlimited = continuous_unlimited
        self.mesh_dirs = tuple(mesh_dirs)
        self.path = source.path
        self.package_paths = package_paths
        self.mesh_volume = mesh_volume

    def error(self, element: str, message: str) -> URDFStructureError:
        return URDFStructureError(message, path=self.label, element=element)

    def hydro_error(self, element: str, message: str) -> HydroModelError:
        return HydroModelError(message, path=self.label, element=element)


def _numbers(ctx: _Context, where: str, what: str, text: str | None, count: int) -> FloatArray:
    if text is None:
        raise ctx.error(where, f"{what} is missing")
    parts = text.split()
    try:
        values = np.array([float(x) for x in parts])
    except ValueError:
        raise ctx.error(where, f"{what} must be {count} numbers, got {text!r}") from None
    if values.size != count:
        raise ctx.error(where, f"{what} must have {count} numbers, got {values.size}: {text!r}")
    if not np.all(np.isfinite(values)):
        raise ctx.error(where, f"{what} must be finite, got {text!r}")
    return values


def _positive(ctx: _Context, where: str, what: str, text: str | None) -> float:
    value = float(_numbers(ctx, where, what, text, 1)[0])
    if value <= 0.0:
        raise ctx.error(where, f"{what} must be > 0, got {value:g}")
    return value


def _origin(ctx: _Context, where: str, elem: ET.Element | None) -> tuple[FloatArray, FloatArray]:
    if elem is None:
        return np.zeros(3), np.zeros(3)
    xyz = _numbers(ctx, where, "origin xyz", elem.get("xyz", "0 0 0"), 3)
    rpy = _numbers(ctx, where, "origin rpy", elem.get("rpy", "0 0 0"), 3)
    return xyz, rpy


def _collision(ctx: _Context, where: str, elem: ET.Element) -> CollisionSpec:
    xyz, rpy = _origin(ctx, where, elem.find("origin"))
    geometry = elem.find("geometry")
    if geometry is None or len(geometry) == 0:
        raise ctx.error(where, "<collision> has no <geometry>")
    geo = geometry[0]
    shape: Shape | None
    try:
        if geo.tag == "box":
            size = _numbers(ctx, where, "box size", geo.get("size"), 3)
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
            if not filename:
                raise ctx.error(where, "<mesh> has no filename")
            scale = _numbers(ctx, where, "mesh scale", geo.get("scale", "1 1 1"), 3)
            real = resolve_mesh_path(filename, urdf_path=ctx.path,
                                     package_paths=ctx.package_paths, where=where,
                                     mesh_dirs=ctx.mesh_dirs)
            shape = load_mesh_shape(real, tuple(scale), mesh_volume=ctx.mesh_volume,
                                    label=ctx.label, where=where)
            return CollisionSpec("mesh", shape, rpy_to_matrix(rpy), xyz, str(real))
        else:
            raise ctx.error(where, f"unknown geometry <{geo.tag}>")
    except HydrodynamicsError as exc:
        raise ctx.error(where, str(exc)) from exc
    return CollisionSpec(geo.tag, shape, rpy_to_matrix(rpy), xyz)


def parse_hydro_override(
    elem: ET.Element | None, link: str, label: str | None = None
) -> HydroOverride | None:
    """Parse a link's ``<hydrodynamics>`` element (docs/urdf.md).

    Args:
        elem: The ``<hydrodynamics>`` element, or None.
        link: Name of the link, for messages.
        label: File name, for messages.

    Returns:
        The override, or None when there is no element.

    Raises:
        HydroModelError: naming the link for a malformed element: wrong number of
            added-mass entries, non-numeric text, non-positive volume or drag
            coefficient, non-symmetric or indefinite added mass, unknown child.
    """
    if elem is None:
        return None
    where = f"link '{link}' <hydrodynamics>"

    def fail(message: str) -> HydroModelError:
        return HydroModelError(message, path=label, element=where)

    def numbers(what: str, text: str | None, count: int | None) -> list[float]:
        if text is None or not text.split():
            raise fail(f"{what} is missing")
        try:
            values = [float(x) for x in text.split()]
        except ValueError:
            raise fail(f"{what} must be numeric, got {text.strip()!r}") from None
        if count is not None and len(values) != count:
            raise fail(f"{what} needs {count} numbers, got {len(values)}")
        if not all(math.isfinite(v) for v in values):
            raise fail(f"{what} must be finite, got {text.strip()!r}")
        return values

    known = {"drag", "volume", "center_of_buoyancy", "added_mass", *_INTEROP_CHILDREN}
    for child in elem:
        if not isinstance(child.tag, str):  # comments
            continue
        if child.tag not in known:
            raise fail(f"unknown child <{child.tag}>; expected one of {sorted(known)}")
    kwargs: dict[str, object] = {}
    if (drag := elem.find("drag")) is not None:
        kwargs["drag_coefficient"] = numbers("<drag coefficient>", drag.get("coefficient"), 1)[0]
    if (volume := elem.find("volume")) is not None:
        what, text = attribute_or_text(volume, "value", fail)
        kwargs["volume"] = numbers(what, text, 1)[0]
    if (cob := elem.find("center_of_buoyancy")) is not None:
        what, text = attribute_or_text(cob, "xyz", fail)
        kwargs["center_of_buoyancy"] = numbers(what, text, 3)
    if (added := elem.find("added_mass")) is not None:
        values = numbers("<added_mass>", added.text, 36)
        kwargs["added_mass"] = np.array(values).reshape(6, 6)
    kwargs.update(_interop_children(elem, fail, numbers))
    try:
        return HydroOverride(**kwargs)  # type: ignore[arg-type]
    except HydrodynamicsError as exc:
        raise fail(str(exc)) from exc


_INTEROP_CHILDREN = (
    "linear_damping",
    "quadratic_damping",
    "linear_damping_forward_speed",
    "lumped",
)
"""``<hydrodynamics>`` children of the damping law and the lumped loads (docs/urdf.md)."""

_LUMPED_ATTRIBUTES = ("name", "mass", "volume", "xyz")


def _interop_children(
    elem: ET.Element,
    fail: Callable[[str], HydroModelError],
    numbers: Callable[[str, str | None, int | None], list[float]],
) -> dict[str, object]:
    """The damping-law matrices and lumped loads of a ``<hydrodynamics>`` element.

    ``<linear_damping value="6 or 36 numbers"/>`` (and ``quadratic_damping``,
    ``linear_damping_forward_speed``): link frame, about the link origin, linear
    first, row-major when 36, positive = dissipative (:mod:`hydrodynamics.damping`).
    ``<lumped name=".." mass="kg" volume="m^3" xyz="x y z"/>``, any number: mass and
    volume default to 0 (not both), xyz to the link origin.
    """
    out: dict[str, object] = {}
    for tag in _INTEROP_CHILDREN[:3]:
        found = elem.findall(tag)
        if len(found) > 1:
            raise fail(f"<{tag}> is given {len(found)} times; give it once")
        if found:
            child = found[0]
            extra = sorted(set(child.attrib) - {"value"})
            if extra:
                raise fail(f"<{tag}> has unknown attribute(s) {extra}; expected 'value'")
            if (child.text is not None and child.text.strip()) or len(child):
                raise fail(f"<{tag}> takes its numbers in value=\"...\", not as text or "
                           "child elements")
            values = numbers(f"<{tag} value>", child.get("value"), None)
            if len(values) not in (6, 36):
                raise fail(f"<{tag} value> needs 6 (diagonal) or 36 (row-major) numbers, "
                           f"got {len(values)}")
            out[tag] = np.array(values)
    loads = []
    for child in elem.findall("lumped"):
        name = child.get("name")
        label = f"<lumped name={name!r}>" if name else "<lumped>"
        if not name or not name.strip():
            raise fail("<lumped> needs a non-empty name attribute")
        extra = sorted(set(child.attrib) - set(_LUMPED_ATTRIBUTES))
        if extra:
            raise fail(f"{label} has unknown attribute(s) {extra}; expected {_LUMPED_ATTRIBUTES}")
        if (child.text is not None and child.text.strip()) or len(child):
            raise fail(f"{label} takes attributes only, not text or child elements")
        mass = numbers(f"{label} mass", child.get("mass", "0"), 1)[0]
        volume = numbers(f"{label} volume", child.get("volume", "0"), 1)[0]
        xyz = numbers(f"{label} xyz", child.get("xyz", "0 0 0"), 3)
        try:
            loads.append(LumpedLoad(name, mass=mass, volume=volume, position_L=xyz))
        except HydrodynamicsError as exc:
            raise fail(str(exc)) from exc
    if loads:
        out["lumped"] = tuple(loads)
    return out


def _link(ctx: _Context, elem: ET.Element, hydro: HydroParameters) -> LinkSpec:
    name = elem.get("name")
    if not name:
        raise ctx.error("<link>", "a link has no name")
    where = f"link '{name}'"
    mass, com, inertia_L = 0.0, np.zeros(3), np.zeros((3, 3))
    inertial = elem.find("inertial")
    if inertial is not None:
        mass_elem = inertial.find("mass")
        if mass_elem is None:
            raise ctx.error(where, "<inertial> has no <mass>")
        mass = float(_numbers(ctx, where, "mass", mass_elem.get("value"), 1)[0])
        if mass < 0.0:
            raise ctx.error(where, f"mass must be > 0, got {mass:g} (0 makes a massless frame)")
        com, inertial_rpy = _origin(ctx, where, inertial.find("origin"))
        inertia = inertial.find("inertia")
        if inertia is None:
            raise ctx.error(where, "<inertial> has no <inertia>")
        keys = ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")
        vals = {k: float(_numbers(ctx, where, f"inertia {k}", inertia.get(k, "0"), 1)[0])
                for k in keys}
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
        inertia_L = R @ matrix @ R.T
    collisions = tuple(_collision(ctx, where, c) for c in elem.findall("collision"))
    override = hydro.override(name)  # <hydrodynamics> or a plugin block, merged
    massless = inertial is not None and mass == 0.0
    if override is not None and override.lumped:  # point masses join the rigid inertia
        mass, com, inertia_L = merge_lumped_inertia(mass, com, inertia_L, override.lumped)
    return LinkSpec(name, mass, com, inertia_L, collisions, override,
                    hydro.neutrally_buoyant(name), massless_inertial=massless and mass == 0.0)


def _check_massless(ctx: _Context, links: dict[str, LinkSpec],
                    joints: dict[str, JointSpec]) -> None:
    """Refuse a massless body of its own that has a shape in the water.

    A ``<mass value="0">`` link is a frame (as Pinocchio reads it): allowed without a
    shape in the water, or on a fixed joint (its geometry then belongs to the parent
    body).
    """
    parent_type = {j.child: j.type for j in joints.values()}
    for link in links.values():
        if not link.massless_inertial:
            continue
        has_shape = bool(link.collisions) or link.override is not None
        if has_shape and parent_type.get(link.name) != "fixed":
            raise ctx.error(
                f"link '{link.name}'",
                "mass must be > 0, got 0 for a link with a shape in the water that is a "
                "body of its own (the root or on a movable joint); a massless link is a "
                "frame: allowed without collision geometry, or on a fixed joint")


def _joint(ctx: _Context, elem: ET.Element, links: dict[str, LinkSpec]) -> JointSpec:
    name = elem.get("name")
    if not name:
        raise ctx.error("<joint>", "a joint has no name")
    where = f"joint '{name}'"
    kind = elem.get("type")
    if kind not in SUPPORTED_JOINT_TYPES:
        raise ctx.error(
            where, f"unknown or unsupported joint type {kind!r}; supported: {SUPPORTED_JOINT_TYPES}"
        )
    ends = {}
    for tag in ("parent", "child"):
        e = elem.find(tag)
        link = e.get("link") if e is not None else None
        if link is None:
            raise ctx.error(where, f"<{tag} link=...> is missing")
        if link not in links:
            raise ctx.error(where, f"{tag} link '{link}' is not defined")
        ends[tag] = link
    xyz, rpy = _origin(ctx, where, elem.find("origin"))
    axis_elem = elem.find("axis")
    axis = _numbers(ctx, where, "axis", axis_elem.get("xyz"), 3) if axis_elem is not None else (
        np.array([1.0, 0.0, 0.0]))
    lower, upper = -math.inf, math.inf
    if kind != "fixed":
        norm = float(np.linalg.norm(axis))
        if norm < 1e-9:
            raise ctx.error(where, f"axis must be non-zero, got {axis.tolist()}")
        axis = axis / norm
    if kind in ("revolute", "prismatic"):
        limit = elem.find("limit")
        if limit is None and kind == "revolute" and ctx.continuous_unlimited:
            return JointSpec(name, "continuous", ends["parent"], ends["child"], xyz, rpy, axis,
                             -math.inf, math.inf)
        if limit is None:
            hint = ("; pass --continuous-unlimited (continuous_unlimited=True) to read a "
                    "revolute joint without <limit> as continuous" if kind == "revolute" else "")
            raise ctx.error(where, f"a {kind} joint needs a <limit> (urdfdom, Pinocchio's "
                                   f"parser, refuses it without){hint}")
        lower = float(_numbers(ctx, where, "limit lower", limit.get("lower", "0"), 1)[0])
        upper = float(_numbers(ctx, where, "limit upper", limit.get("upper", "0"), 1)[0])
        if lower > upper:
            raise ctx.error(where, f"limit lower {lower:g} > upper {upper:g}")
    return JointSpec(name, kind, ends["parent"], ends["child"], xyz, rpy, axis, lower, upper)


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
            (:func:`uvms_pin.urdf.meshes.resolve_mesh_path`).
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
        joint = _joint(ctx, elem, links)
        if joint.name in joints:
            raise ctx.error(f"joint '{joint.name}'", "is defined twice")
        if joint.child in parent_of:
            raise ctx.error(
                f"joint '{joint.name}'",
                f"link '{joint.child}' already has parent joint '{parent_of[joint.child]}'",
            )
        joints[joint.name] = joint
        parent_of[joint.child] = joint.name
    _check_massless(ctx, links, joints)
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
    return URDFDescription(source, root.get("name", ""), links, joints, roots[0], hydro,
                           paths, mesh_volume, dirs, continuous_unlimited)


def resolve_locked_joints(
    description: URDFDescription,
    locked_joints: Sequence[str] | None,
    lock_positions: Mapping[str, float] | None,
) -> dict[str, float]:
    """The joints to lock and their positions, checked.

    Args:
        description: The validated URDF.
        locked_joints: Joint names; None locks :data:`DEFAULT_LOCKED_JOINTS` where the
            URDF has them; ``()`` keeps every joint.
        lock_positions: Position of each locked joint [rad or m]; default 0 clipped
            into the joint's limits.

    Returns:
        Joint name -> lock position, in the order given.

    Raises:
        URDFStructureError: for an unknown or fixed joint, a position outside the
            limits, or a position given for a joint that is not locked.
    """
    label = description.source.label
    if locked_joints is None:
        locked_joints = tuple(j for j in DEFAULT_LOCKED_JOINTS if j in description.joints)
    positions = dict(lock_positions or {})
    unknown = set(positions) - set(locked_joints)
    if unknown:
        raise URDFStructureError(
            f"lock positions given for joints not locked: {sorted(unknown)}", path=label
        )
    locked: dict[str, float] = {}
    for name in locked_joints:
        spec = description.joints.get(name)
        if spec is None or spec.type == "fixed":
            raise URDFStructureError(
                "cannot lock it: no movable joint of that name in the model",
                path=label,
                element=f"joint '{name}'",
            )
        value = float(positions.get(name, min(max(0.0, spec.lower), spec.upper)))
        if not (math.isfinite(value) and spec.lower <= value <= spec.upper):
            raise URDFStructureError(
                f"lock position {value!r} is outside the limits [{spec.lower}, {spec.upper}]",
                path=label,
                element=f"joint '{name}'",
            )
        locked[name] = value
    return locked
