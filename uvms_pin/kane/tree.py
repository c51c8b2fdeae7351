"""The Kane path's own kinematic tree, read from the URDF with yourdfpy.

The file is first read safely and validated by :mod:`uvms_pin.readers` (which gives
the clear error messages); the tree itself — joint origins, axes, types, parents
and children, link inertials and collision geometry — is then taken from
yourdfpy's parse of the same checked text, so that no kinematic data of the
Pinocchio path (or its parser) is reused. From the validated description only the
joint limits are used (for locked positions and for ``neutral``); every value
yourdfpy returns is compared with the description (:mod:`uvms_pin.kane.consistency`),
so a file the two parsers read differently is refused, never simulated two ways.

Conventions (docs/conventions.md): the root link is the vehicle {0} on a free
flyer; continuous joints are revolute joints with one coordinate and no limits;
fixed joints attach the child rigidly (no lumping is needed in Kane's method);
a locked joint becomes a fixed joint at its lock position. Movable joints are
numbered as Pinocchio numbers them: depth first from the root, the child joints
of a link taken in order of their names (byte order of the UTF-8 names, which
is what Pinocchio's URDF reader does — it keeps a link's child joints in a map
keyed by name), fixed joints included in the walk.
"""

from __future__ import annotations

import io
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np
import yourdfpy
from numpy.typing import NDArray

from hydrodynamics import (
    Cuboid,
    Cylinder,
    HydroOverride,
    MeshShape,
    PlacedShape,
    Sphere,
    merge_lumped_inertia,
)
from uvms_pin.errors import URDFStructureError
from uvms_pin.kane.consistency import check_joint, check_link
from uvms_pin.kane.rotations import axis_angle_matrix
from uvms_pin.readers import (
    DEFAULT_LOCKED_JOINTS,
    LinkSpec,
    URDFDescription,
    URDFSource,
    load_collision_mesh,
    resolve_locked_joints,
    resolve_mesh_path,
)
from uvms_pin.readers.hydro_sources import (
    SHAPE_VALUES,
    HydroParameters,
    WeightBuoyancy,
    read_hydro_parameters,
)
from uvms_pin.readers.merged_bodies import HydroRole, LinkFacts, hydro_roles

__all__ = ["DEFAULT_LOCKED_JOINTS", "TreeJoint", "TreeLink", "KinematicTree", "build_tree"]

FloatArray = NDArray[np.float64]

MOVABLE_KINDS = ("revolute", "prismatic")


@dataclass(frozen=True)
class TreeJoint:
    """A joint of the Kane tree (the joint that moves ``child``).

    Attributes:
        name: URDF joint name.
        urdf_type: Type in the file ('revolute', 'continuous', 'prismatic', 'fixed').
        kind: 'revolute' (also continuous), 'prismatic', or 'fixed' (also locked).
        parent: Index of the parent link in :attr:`KinematicTree.links`.
        child: Index of the child link.
        R_PJ: Orientation of the joint frame J in the parent link frame P, shape
            (3, 3). For a locked joint it includes the locked motion.
        p_PJ: Origin of J in P [m], shape (3,) (locked prismatic: includes the offset).
        axis_J: Unit joint axis in J (= in the child frame at zero motion), shape (3,).
        dof: Index of the joint's generalized speed in v (6 + joint number), or
            None for a fixed or locked joint.
    """

    name: str
    urdf_type: str
    kind: str
    parent: int
    child: int
    R_PJ: FloatArray
    p_PJ: FloatArray
    axis_J: FloatArray
    dof: int | None


@dataclass(frozen=True)
class TreeLink:
    """A link of the Kane tree, everything in its link frame L.

    Attributes:
        name: URDF link name.
        parent_joint: Index in :attr:`KinematicTree.joints` of the joint that moves
            it, None for the root (the vehicle, on the free flyer).
        mass: Rigid mass [kg] (0 without ``<inertial>``), with the masses of the
            ``<hydrodynamics>`` lumped loads added.
        com_L: Center of mass in L [m], shape (3,) (lumped loads included).
        inertia_L: Rotational inertia about the center of mass in L's axes
            [kg m^2], shape (3, 3) (the URDF inertial's rpy applied).
        inertia_size: Its spectral norm [kg m^2] (for round-off scales).
        shapes: Primitive collision shapes (box, cylinder, sphere) placed in L.
        has_mesh: The link also has mesh collision geometry.
        override: Its explicit hydrodynamic values (``<hydrodynamics>`` or a
            simulator's plugin block, :func:`uvms_pin.readers.read_hydro_parameters`),
            or None.
        weight_buoyancy: Its buoyancy as a multiple of its weight (the volume resolved
            at the fluid used), or None.
    """

    name: str
    parent_joint: int | None
    mass: float
    com_L: FloatArray
    inertia_L: FloatArray
    inertia_size: float
    shapes: tuple[PlacedShape, ...]
    has_mesh: bool
    override: HydroOverride | None
    weight_buoyancy: WeightBuoyancy | None = None


@dataclass(frozen=True)
class KinematicTree:
    """Links (parents before children, root first) and the joints that move them.

    Attributes:
        label: File name for messages.
        robot_name: The ``<robot name>``.
        links: Links in depth-first order (index 0 is the vehicle).
        joints: Joints; ``joints[i]`` moves ``links[i + 1]``.
        joint_names: Movable joints in the order of q[7:] and v[6:].
        lower_limits: Lower limits of q[7:] [rad or m] (-inf when unbounded).
        upper_limits: Upper limits of q[7:] [rad or m] (+inf when unbounded).
        locked_joints: Locked joints and their positions [rad or m].
        hydro_roles: What Gazebo makes of each link in the water, by link name, from
            this tree's own links and fixed joints (:mod:`uvms_pin.readers.merged_bodies`).
    """

    label: str
    robot_name: str
    links: tuple[TreeLink, ...]
    joints: tuple[TreeJoint, ...]
    joint_names: tuple[str, ...]
    lower_limits: FloatArray
    upper_limits: FloatArray
    locked_joints: dict[str, float]
    hydro_roles: dict[str, HydroRole]

    @property
    def n_joints(self) -> int:
        """Number of movable (not locked) joints."""
        return len(self.joint_names)

    @property
    def nq(self) -> int:
        """Size of q: 7 + number of movable joints."""
        return 7 + self.n_joints

    @property
    def nv(self) -> int:
        """Size of v: 6 + number of movable joints."""
        return 6 + self.n_joints


def _transform(origin: FloatArray | None) -> tuple[FloatArray, FloatArray]:
    """Rotation and translation of a yourdfpy 4x4 origin (None is the identity)."""
    if origin is None:
        return np.eye(3), np.zeros(3)
    T = np.asarray(origin, dtype=np.float64)
    return T[:3, :3].copy(), T[:3, 3].copy()


def _load(source: URDFSource) -> yourdfpy.URDF:
    try:
        # bytes: lxml refuses a text stream whose document declares an encoding, and
        # the checked text is the decoded one (uvms_pin.readers.xml_text), handed on as UTF-8
        return yourdfpy.URDF.load(
            io.BytesIO(source.text.encode("utf-8")),
            build_scene_graph=False,
            load_meshes=False,
            build_collision_scene_graph=False,
            load_collision_meshes=False,
        )
    except Exception as exc:  # yourdfpy raises assorted types on malformed input
        raise URDFStructureError(f"yourdfpy cannot read the file: {exc}",
                                 path=source.label) from exc


def _mesh_shape(source: URDFSource, description: URDFDescription, hydro: HydroParameters,
                name: str, mesh: yourdfpy.Mesh) -> MeshShape | None:
    """The hydrodynamic shape of a mesh collision (None: open, its values given elsewhere).

    The same file rule and law as the Pinocchio path's description: the mesh is a
    constitutive input, like a box's size; kinematics stay this path's own.
    """
    where = f"link '{name}'"
    scale = mesh.scale
    if scale is None:
        scale = (1.0, 1.0, 1.0)
    elif np.ndim(scale) == 0:
        scale = (float(scale),) * 3
    real = resolve_mesh_path(mesh.filename, urdf_path=source.path,
                             package_paths=description.package_paths, where=where,
                             mesh_dirs=description.mesh_dirs)
    entry = hydro.links.get(name)
    shape, _ = load_collision_mesh(
        real, tuple(float(x) for x in scale),
        needed=entry.shape_values_needed() if entry is not None else SHAPE_VALUES,
        mesh_volume=description.mesh_volume, label=source.label, where=where)
    return shape


def _link(
    hydro: HydroParameters, source: URDFSource, description: URDFDescription,
    ylink: yourdfpy.Link, parent_joint: int | None, spec: LinkSpec,
) -> TreeLink:
    name = ylink.name
    mass, com, inertia = 0.0, np.zeros(3), np.zeros((3, 3))
    if ylink.inertial is not None and ylink.inertial.mass is not None:
        mass = float(ylink.inertial.mass)
        R_LI, com = _transform(ylink.inertial.origin)
        I_I = np.asarray(ylink.inertial.inertia, dtype=np.float64)
        inertia = R_LI @ I_I @ R_LI.T
        inertia = 0.5 * (inertia + inertia.T)
    shapes = []
    has_mesh = False
    for collision in ylink.collisions:
        R_LS, p_LS = _transform(collision.origin)
        geo = collision.geometry
        if geo.box is not None:
            shape = Cuboid(tuple(float(x) for x in geo.box.size))
        elif geo.cylinder is not None:
            shape = Cylinder(float(geo.cylinder.radius), float(geo.cylinder.length))
        elif geo.sphere is not None:
            shape = Sphere(float(geo.sphere.radius))
        elif geo.mesh is not None:
            mesh_shape = _mesh_shape(source, description, hydro, name, geo.mesh)
            if mesh_shape is None:  # open, for contact only: as a mesh without a shape
                has_mesh = True
                continue
            shape = mesh_shape
        else:
            has_mesh = True
            continue
        shapes.append(PlacedShape(shape, R_LS, p_LS))
    override = hydro.override(name)  # <hydrodynamics> or a plugin block, merged
    if override is not None and override.lumped:  # point masses join the rigid inertia
        mass, com, inertia = merge_lumped_inertia(mass, com, inertia, override.lumped)
    check_link(source.label, spec, mass, com, inertia, tuple(shapes), has_mesh)
    return TreeLink(name, parent_joint, mass, com, inertia, float(np.linalg.norm(inertia, 2)),
                    tuple(shapes), has_mesh, override, hydro.weight_buoyancy(name))


def _unit(axis: FloatArray | None) -> FloatArray:
    a = np.array([1.0, 0.0, 0.0]) if axis is None else np.asarray(axis, dtype=np.float64)
    a = a / float(np.max(np.abs(a)))  # first by the largest entry: no overflow in the norm
    return a / float(np.linalg.norm(a))


def build_tree(
    source: URDFSource,
    description: URDFDescription,
    *,
    locked_joints: Sequence[str] | None = None,
    lock_positions: Mapping[str, float] | None = None,
) -> KinematicTree:
    """Build the tree of a checked, validated URDF.

    Args:
        source: The checked document (:func:`uvms_pin.readers.read_urdf`).
        description: Its validation (:func:`uvms_pin.readers.parse_description`); only
            its joint types and limits are used.
        locked_joints: Joints to lock besides those the file locks; None locks
            :data:`DEFAULT_LOCKED_JOINTS` where the URDF has them; ``()`` keeps every
            joint the file does not lock (:func:`uvms_pin.readers.resolve_locked_joints`).
        lock_positions: Position of each locked joint [rad or m]; default 0 clipped
            into the joint's limits.

    Returns:
        The tree.

    Raises:
        URDFStructureError: for an unknown locked joint, a lock position outside the
            limits or for a joint not locked, or when yourdfpy's reading disagrees
            with the validation.
        HydroModelError: for a malformed ``<hydrodynamics>`` element.
    """
    label = source.label
    locked = resolve_locked_joints(description, locked_joints, lock_positions)

    urdf = _load(source)
    ylinks = {link.name: link for link in urdf.robot.links}
    yjoints = {joint.name: joint for joint in urdf.robot.joints}
    if set(ylinks) != set(description.links) or set(yjoints) != set(description.joints):
        raise URDFStructureError(
            "yourdfpy reads other links or joints than the validator: links "
            f"{sorted(ylinks)} vs {sorted(description.links)}, joints {sorted(yjoints)} vs "
            f"{sorted(description.joints)}",
            path=label,
        )
    children: dict[str, list[yourdfpy.Joint]] = {}
    for joint in urdf.robot.joints:
        children.setdefault(joint.parent, []).append(joint)
    for siblings in children.values():
        siblings.sort(key=lambda j: j.name.encode("utf-8"))

    hydro = read_hydro_parameters(source)  # the Kane path's own reading of the file
    links: list[TreeLink] = [
        _link(hydro, source, description, ylinks[description.root_link], None,
              description.links[description.root_link])
    ]
    joints: list[TreeJoint] = []
    names: list[str] = []
    lower: list[float] = []
    upper: list[float] = []

    # depth first, a link's child joints in name order (Pinocchio's numbering)
    stack: list[tuple[yourdfpy.Joint, int]] = [
        (yj, 0) for yj in reversed(children.get(description.root_link, []))
    ]
    while stack:
        yj, parent_index = stack.pop()
        spec = description.joints[yj.name]
        R_PJ, p_PJ = _transform(yj.origin)
        axis = _unit(yj.axis) if spec.type != "fixed" else np.array([1.0, 0.0, 0.0])
        check_joint(label, spec, R_PJ, p_PJ, axis)
        kind = "revolute" if spec.type in ("revolute", "continuous") else spec.type
        dof = None
        if yj.name in locked:
            if kind == "revolute":
                R_PJ = R_PJ @ axis_angle_matrix(axis, locked[yj.name])
            else:
                p_PJ = p_PJ + R_PJ @ axis * locked[yj.name]
            kind = "fixed"
        elif kind in MOVABLE_KINDS:
            dof = 6 + len(names)
            names.append(yj.name)
            lower.append(spec.lower)
            upper.append(spec.upper)
        child_index = len(links)
        joints.append(
            TreeJoint(yj.name, spec.type, kind, parent_index, child_index, R_PJ, p_PJ, axis, dof)
        )
        links.append(_link(hydro, source, description, ylinks[yj.child], len(joints) - 1,
                           description.links[yj.child]))
        stack.extend((c, child_index) for c in reversed(children.get(yj.child, [])))
    return KinematicTree(
        label=label,
        robot_name=description.robot_name,
        links=tuple(links),
        joints=tuple(joints),
        joint_names=tuple(names),
        lower_limits=np.array(lower, dtype=np.float64),
        upper_limits=np.array(upper, dtype=np.float64),
        locked_joints=locked,
        hydro_roles=_roles(label, hydro, links, joints),
    )


def _roles(label: str, hydro: HydroParameters, links: list[TreeLink],
           joints: list[TreeJoint]) -> dict[str, HydroRole]:
    """The role of each link, from this tree's masses, geometry and ``fixed`` joints."""
    facts = [LinkFacts(link.name, link.mass, bool(link.shapes) or link.has_mesh,
                       hydro.links[link.name]) for link in links]
    fixed = {links[j.child].name: links[j.parent].name for j in joints
             if j.urdf_type == "fixed"}
    return hydro_roles(facts, fixed, label=label)


