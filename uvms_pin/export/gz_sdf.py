"""gz-sim SDF (1.9): links, joints, inertials, visuals and collisions, and the gz systems.

Frames as sdformat's own URDF conversion writes them: a joint's ``<pose relative_to=P>``
is the URDF joint origin in its parent link P; a link's ``<pose relative_to=J>`` is the
identity in the joint J that moves it (the URDF link frame is the joint frame), the root
link's the identity in ``__model__``; axes ``<xyz>`` in the joint frame. Inertials and
visuals keep their URDF origins as ``<pose>`` in the link frame (the text of the numbers
is copied, so they read back exactly); meshes become ``<uri>`` (relative paths rewritten
relative to the written file).

**Collisions.** gz-sim's Buoyancy system (gazebosim/gz-sim 93bbf3ed,
``src/systems/buoyancy/Buoyancy.cc``, ``B``) gives each link the volume
``V = sum_k V_k`` of *all* its ``<collision>`` shapes (box, sphere, cylinder, capsule,
ellipsoid, cone by their formulas, a mesh by ``Mesh::Volume``; B:316-378) and the centre
``sum_k V_k p_k / V`` of their *pose positions* p_k in the link frame (B:379-388), and
applies ``-rho V g`` there (B:597-613). So with ``collisions="buoyancy"`` (the default)
each link with a volume gets one collision ``<link>_buoyancy``: a sphere of radius
``(3 V / (4 pi))^(1/3)`` (gz-math's ``Sphere::Volume`` is ``4/3 pi r^3``,
gazebosim/gz-math 12f4a7bb ``include/gz/math/detail/Sphere.hh``:109-112, as
:class:`hydrodynamics.shapes.Sphere`) posed at the centre of buoyancy, with
``<surface><contact><collide_bitmask>0`` and ``<category_bitmask>0`` (SDFormat 1.9:
two collisions touch only if ``(category1 & collide2) | (category2 & collide1)`` is not
0; gz-sim's Physics system passes the collide bitmask to the engine,
``src/systems/physics/Physics.cc``:1614, 1806), and
the source's collisions are dropped: gz-sim then holds the project's volume and centre of
buoyancy exactly, and the model makes no contacts. With ``collisions="source"`` the
source's collisions are kept (box, cylinder, sphere, mesh, their URDF origins as poses):
contacts, and gz's buoyancy of those shapes.

Per link with fluid terms (gz-sim keeps an SDF's fixed links apart: no merging,
:func:`uvms_pin.export.bodies.export_bodies`) one ``gz-sim-hydrodynamics-system``
(:mod:`uvms_pin.readers.gz_block`'s inverse, SNAME names and signs, FLU link frame: no
frame change): ``<{xyzkmn}Dot{UVWPQR}>`` = -M_A (36), ``<{f}{v}>`` = -(D_L + diag(d)) (36),
``<{f}{v}abs{v}>`` = -(q + q_fit) (6), ``<default_current>`` when the current is on; one
``gz-sim-buoyancy-system`` with ``<uniform_fluid_density>`` (a world system in gz-sim: it
belongs in the world file); per thruster a rotor link and continuous joint as for UUV
Simulator (:mod:`uvms_pin.export.uuv_thrusters`) and one ``gz-sim-thruster-system`` on
that joint (:mod:`uvms_pin.export.gz_thrusters`).
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from collections.abc import Sequence

import numpy as np

from uvms_pin.export.elements import num, nums, sub
from uvms_pin.export.errors import ExportModelError
from uvms_pin.export.gz_thrusters import write_gz_thrusters
from uvms_pin.export.plan import ExportedBody
from uvms_pin.export.uuv_thrusters import ROTOR_MASS, exported, rotor_inertials, rpy_for
from uvms_pin.readers.gz_block import SNAME_FORCES, SNAME_VELOCITIES
from uvms_pin.system import UVMS

__all__ = ["gz_sdf_text", "COLLISIONS", "GZ_HYDRODYNAMICS", "GZ_BUOYANCY",
           "buoyancy_radius"]

GZ_HYDRODYNAMICS = ("gz-sim-hydrodynamics-system", "gz::sim::systems::Hydrodynamics")
GZ_BUOYANCY = ("gz-sim-buoyancy-system", "gz::sim::systems::Buoyancy")
COLLISIONS = ("buoyancy", "source")
"""What a link's ``<collision>`` elements are (module docstring)."""
_JOINT_TYPES = ("revolute", "continuous", "prismatic", "fixed")





def _pose_text(origin: ET.Element | None) -> str:
    if origin is None:
        return "0 0 0 0 0 0"
    return f"{origin.get('xyz', '0 0 0')} {origin.get('rpy', '0 0 0')}"


def _geometry(parent: ET.Element, geometry: ET.Element, where: str) -> None:
    out = sub(parent, "geometry")
    shape = next(iter(geometry), None)
    if shape is None or shape.tag not in ("box", "cylinder", "sphere", "mesh"):
        raise ExportModelError(f"{where}: a geometry that is not a box, cylinder, sphere or "
                               "mesh has no SDF form here")
    elem = sub(out, shape.tag)
    if shape.tag == "box":
        sub(elem, "size", shape.get("size"))
    elif shape.tag == "cylinder":
        sub(elem, "radius", shape.get("radius"))
        sub(elem, "length", shape.get("length"))
    elif shape.tag == "sphere":
        sub(elem, "radius", shape.get("radius"))
    else:
        sub(elem, "uri", shape.get("filename"))
        if shape.get("scale"):
            sub(elem, "scale", shape.get("scale"))


def _inertial(link: ET.Element, mass: float, com: object, I: np.ndarray) -> None:  # noqa: E741
    inertial = sub(link, "inertial")
    sub(inertial, "pose", f"{nums(com)} 0 0 0")
    sub(inertial, "mass", num(mass))
    inertia = sub(inertial, "inertia")
    for tag, (i, j) in (("ixx", (0, 0)), ("ixy", (0, 1)), ("ixz", (0, 2)), ("iyy", (1, 1)),
                        ("iyz", (1, 2)), ("izz", (2, 2))):
        sub(inertia, tag, num(I[i, j]))


def buoyancy_radius(volume: float) -> float:
    """Radius [m] of the sphere of ``volume`` [m^3]: ``(3 V / (4 pi))^(1/3)``."""
    return (3.0 * volume / (4.0 * math.pi)) ** (1.0 / 3.0)


def _buoyancy_collision(link: ET.Element, name: str, volume: float, center: object) -> None:
    """A sphere of ``volume`` at ``center`` that collides with nothing (bitmasks 0)."""
    out = sub(link, "collision", name=f"{name}_buoyancy")
    sub(out, "pose", f"{nums(center)} 0 0 0")
    sub(sub(sub(out, "geometry"), "sphere"), "radius", num(buoyancy_radius(volume)))
    contact = sub(sub(out, "surface"), "contact")
    sub(contact, "collide_bitmask", "0")
    sub(contact, "category_bitmask", "0")


def _link(model: ET.Element, uvms: UVMS, elem: ET.Element, frame: str,
          rotors: dict, buoyancy: dict | None) -> None:  # noqa: ANN401
    name = elem.get("name", "")
    link = sub(model, "link", name=name)
    sub(link, "pose", "0 0 0 0 0 0", relative_to=frame)
    spec = uvms.description.links[name]
    mass, com, inertia = rotors.get(name, (spec.mass, spec.com_L, spec.inertia_L))
    _inertial(link, mass, com, inertia)  # also a massless link's: SDFormat's default is 1 kg
    if buoyancy is not None and name in buoyancy:
        _buoyancy_collision(link, name, *buoyancy[name])
    for kind in ("collision", "visual") if buoyancy is None else ("visual",):
        for k, part in enumerate(elem.findall(kind)):
            out = sub(link, kind, name=f"{name}_{kind}_{k}")
            sub(out, "pose", _pose_text(part.find("origin")))
            _geometry(out, part.find("geometry"), f"link '{name}' <{kind}>")


def _joint(model: ET.Element, elem: ET.Element) -> None:
    name, kind = elem.get("name", ""), elem.get("type", "")
    if kind not in _JOINT_TYPES or elem.find("mimic") is not None:
        raise ExportModelError(f"joint '{name}': a {kind} joint"
                               f"{' with <mimic>' if elem.find('mimic') is not None else ''} "
                               "has no SDF 1.9 form here")
    parent = elem.find("parent").get("link")  # type: ignore[union-attr]
    joint = sub(model, "joint", name=name, type=kind)
    sub(joint, "pose", _pose_text(elem.find("origin")), relative_to=parent)
    sub(joint, "parent", parent)
    sub(joint, "child", elem.find("child").get("link"))  # type: ignore[union-attr]
    if kind == "fixed":
        return
    axis = sub(joint, "axis")
    source_axis = elem.find("axis")
    sub(axis, "xyz", "1 0 0" if source_axis is None else source_axis.get("xyz", "1 0 0"))
    limit = elem.find("limit")
    if limit is not None:
        out = sub(axis, "limit")
        for tag in ("lower", "upper", "effort", "velocity"):
            value = limit.get(tag)
            if value is None and tag in ("lower", "upper") and kind != "continuous":
                value = "0"  # urdfdom's default, where SDFormat's is -/+1e16
            if value is not None and not (kind == "continuous" and tag in ("lower", "upper")):
                sub(out, tag, value)


def _hydrodynamics(model: ET.Element, item: ExportedBody, current: np.ndarray | None) -> None:
    plugin = sub(model, "plugin", filename=GZ_HYDRODYNAMICS[0], name=GZ_HYDRODYNAMICS[1])
    sub(plugin, "link_name", item.body.link)
    M_A, D_L, q = item.body.added_mass_L, item.linear_damping_L, item.quadratic_diagonal_L
    for i, f in enumerate(SNAME_FORCES):
        for j, v in enumerate(SNAME_VELOCITIES):
            sub(plugin, f"{f}Dot{v}", num(-M_A[i, j]))
    for i, f in enumerate(SNAME_FORCES):
        for j, v in enumerate(SNAME_VELOCITIES):
            sub(plugin, f"{f}{v}", num(-D_L[i, j]))
    for i, (f, v) in enumerate(zip(SNAME_FORCES, SNAME_VELOCITIES)):
        sub(plugin, f"{f}{v}abs{v}", num(-q[i]))
    if current is not None:
        sub(plugin, "default_current", nums(current))


def _rotors(model: ET.Element, uvms: UVMS) -> dict[str, str]:
    """A rotor link and continuous joint per exported thruster; the joint of every thruster."""
    joint_of = {}
    for t in uvms.description.thrusters:
        if t.provenance is not None:
            joint_of[t.name] = t.provenance.joint_name
            continue
        joint = joint_of[t.name] = f"{t.name}_rotor_joint"
        rotor = sub(model, "link", name=f"{t.name}_rotor")
        sub(rotor, "pose", "0 0 0 0 0 0", relative_to=joint)
        _inertial(rotor, ROTOR_MASS, np.zeros(3), np.zeros((3, 3)))
        elem = sub(model, "joint", name=joint, type="continuous")
        sub(elem, "pose", f"{nums(t.xyz)} {nums(rpy_for(np.asarray(t.axis)))}",
             relative_to=t.link)
        sub(elem, "parent", t.link)
        sub(elem, "child", f"{t.name}_rotor")
        sub(sub(elem, "axis"), "xyz", "1 0 0")
    return joint_of


def gz_sdf_text(uvms: UVMS, root: ET.Element, bodies: Sequence[ExportedBody],
                header: str, collisions: str = "buoyancy") -> str:
    """The SDF text of ``uvms`` (module docstring) from its URDF tree ``root``.

    Args:
        uvms: The model.
        root: Its URDF tree.
        bodies: Its exported bodies (one per link with fluid terms).
        header: The comment at the top.
        collisions: One of :data:`COLLISIONS`.

    Raises:
        ExportModelError: for a joint or geometry SDF 1.9 cannot hold here.
    """
    if collisions not in COLLISIONS:
        raise ExportModelError(f"collisions {collisions!r} is not one of {list(COLLISIONS)}")
    buoyancy = None if collisions == "source" else {
        b.body.link: (b.body.volume, b.body.center_of_buoyancy_L) for b in bodies
        if b.body.volume > 0.0}
    sdf = ET.Element("sdf", version="1.9")
    model = sub(sdf, "model", name=uvms.description.robot_name or "uvms")
    parent_joint = {j.find("child").get("link"): j.get("name")  # type: ignore[union-attr]
                    for j in root.findall("joint")}
    rotors = rotor_inertials(uvms) if exported(uvms) else {}
    for elem in root.findall("link"):
        _link(model, uvms, elem, parent_joint.get(elem.get("name"), "__model__"), rotors,
              buoyancy)
    for elem in root.findall("joint"):
        _joint(model, elem)
    current = np.asarray(uvms.fluid.current) if uvms.hydro.current else None
    for item in bodies:
        _hydrodynamics(model, item, current)
    plugin = sub(model, "plugin", filename=GZ_BUOYANCY[0], name=GZ_BUOYANCY[1])
    sub(plugin, "uniform_fluid_density", num(uvms.fluid.rho))
    write_gz_thrusters(model, uvms, _rotors(model, uvms))
    ET.indent(sdf, space="  ")
    comment = "<!--" + header.replace("--", "- -") + "-->"
    return "\n".join(['<?xml version="1.0"?>', comment,
                      ET.tostring(sdf, encoding="unicode")]) + "\n"
