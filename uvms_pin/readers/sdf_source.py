"""An SDF model read as the URDF it describes (the form :mod:`uvms_pin.export.gz_sdf` writes).

``UVMS.from_urdf("model.sdf")`` reads SDF 1.9 whose frames are those of sdformat's URDF
conversion: each joint ``<pose relative_to="PARENT">`` (the URDF joint origin), each link
``<pose relative_to="JOINT">0 0 0 0 0 0</pose>`` (the identity in the joint that moves it;
the root link's in ``__model__``), axes in the joint frame. A link posed otherwise is
refused by name (a general SDF frame graph is not read). The text of every number is
copied, so the URDF made is exact:

* ``<link>``: ``<inertial>`` (``<pose>`` -> ``<origin xyz rpy>``, ``<mass>``,
  ``<inertia>``; absent: SDFormat's default, 1 kg and a unit inertia, as gz reads it),
  ``<collision>``/``<visual>`` (``<pose>``, box, cylinder, sphere,
  mesh ``<uri>`` -> ``filename``, ``<scale>``);
* ``<joint>``: type, parent, child, origin, ``<axis><xyz>``, ``<limit>``; a ``fixed`` joint
  becomes a revolute one locked at 0 (``<limit lower="0" upper="0">``, the same rigid
  attachment): gz-sim keeps an SDF's fixed links apart, each with its own systems, where a
  URDF's fixed links are merged (:mod:`uvms_pin.readers.merged_bodies`);
* gz-sim's Hydrodynamics and Buoyancy systems: into ``<gazebo>`` as they are, read by
  :mod:`uvms_pin.readers.gz_block`;
* gz-sim's Thruster system on a continuous rotor joint: a ``<thruster>``
  (:mod:`uvms_pin.readers.thrusters`) on the joint's parent at the joint's origin along its
  axis, limits ``<min_thrust_cmd>``/``<max_thrust_cmd>`` (in gz's force mode its command
  is the force), the rotor joint locked at 0 (the rotor does not turn here, as UUV
  Simulator's rotors). ``<thrust_coefficient>``, ``<propeller_diameter>``,
  ``<fluid_density>`` and ``<velocity_control>`` only turn gz's rotor in that mode
  (gz-sim ``src/systems/thruster/Thruster.cc``): the force is the command either way.
  ``<use_angvel_cmd>`` true (the command a rotor speed, thrust ``C_T rho D^4 |w| w``) is
  refused by name: this project's thrust is a table of its command.
* collisions are read as shapes (their volume and centre give gz's buoyancy, as gz-sim's
  Buoyancy system takes them: box, cylinder and sphere by the same formulas, centred at
  their poses); ``<surface>`` (e.g. the ``collide_bitmask`` 0 of an exported buoyancy
  sphere) is not read. A mesh collision under a Buoyancy system is read with a warning:
  gz-sim puts a mesh's volume at the collision's pose position
  (``src/systems/buoyancy/Buoyancy.cc``:379-380), this project at the mesh's centroid.
"""

from __future__ import annotations

import warnings
import xml.etree.ElementTree as ET

import defusedxml.ElementTree as SafeET
from defusedxml import DefusedXmlException

from uvms_pin.errors import HydroModelWarning, UnsafeXMLError, URDFError
from uvms_pin.readers.numbers import NumberSyntaxError, parse_number_list
from uvms_pin.readers.rpy import rpy_to_matrix
from uvms_pin.readers.xml_text import check_nesting_depth, decode_xml

__all__ = ["is_sdf_path", "sdf_to_urdf_text"]

_THRUSTER = "gz::sim::systems::Thruster"
_FLUID_SYSTEMS = ("gz::sim::systems::Hydrodynamics", "gz::sim::systems::Buoyancy")
_GEOMETRIES = ("box", "cylinder", "sphere", "mesh")


def is_sdf_path(path: object) -> bool:
    """True for a file name ending in ``.sdf``."""
    return str(path).lower().endswith(".sdf")


class _Context:
    def __init__(self, label: str):
        self.label = label

    def error(self, where: str, message: str) -> URDFError:
        return URDFError(f"{where}: {message}", path=self.label)

    def text(self, parent: ET.Element, tag: str, where: str, default: str | None = None
             ) -> str:
        elem = parent.find(tag)
        if elem is None or not (elem.text or "").strip():
            if default is not None:
                return default
            raise self.error(where, f"<{tag}> is missing")
        return " ".join((elem.text or "").split())

    def pose(self, parent: ET.Element, where: str) -> tuple[str, str, str | None]:
        elem = parent.find("pose")
        if elem is None:
            return "0 0 0", "0 0 0", None
        words = (elem.text or "0 0 0 0 0 0").split()
        try:
            parse_number_list(" ".join(words))
        except NumberSyntaxError as exc:
            raise self.error(where, f"<pose> {elem.text!r}: {exc.reason}") from None
        if len(words) != 6:
            raise self.error(where, f"<pose> needs 6 numbers (x y z roll pitch yaw), got "
                                    f"{len(words)}")
        return " ".join(words[:3]), " ".join(words[3:]), elem.get("relative_to")


def _geometry(ctx: _Context, parent: ET.Element, where: str) -> ET.Element:
    geometry = parent.find("geometry")
    shape = None if geometry is None else next(iter(geometry), None)
    if shape is None or shape.tag not in _GEOMETRIES:
        raise ctx.error(where, f"needs a <geometry> of {list(_GEOMETRIES)}")
    out = ET.Element("geometry")
    if shape.tag == "box":
        ET.SubElement(out, "box", size=ctx.text(shape, "size", where))
    elif shape.tag == "cylinder":
        ET.SubElement(out, "cylinder", radius=ctx.text(shape, "radius", where),
                      length=ctx.text(shape, "length", where))
    elif shape.tag == "sphere":
        ET.SubElement(out, "sphere", radius=ctx.text(shape, "radius", where))
    else:
        mesh = ET.SubElement(out, "mesh", filename=ctx.text(shape, "uri", where))
        if shape.find("scale") is not None:
            mesh.set("scale", ctx.text(shape, "scale", where))
    return out


def _link(ctx: _Context, elem: ET.Element, moved_by: dict[str, str]) -> ET.Element:
    name = elem.get("name", "")
    where = f"<link name='{name}'>"
    xyz, rpy, frame = ctx.pose(elem, where)
    expected = moved_by.get(name, "__model__")
    if (frame or "__model__") != expected or parse_number_list(f"{xyz} {rpy}").any():
        raise ctx.error(where, f"its <pose> must be the identity relative_to '{expected}' "
                               "(the frames sdformat's URDF conversion writes; a general SDF "
                               "frame graph is not read)")
    link = ET.Element("link", name=name)
    if (inertial := elem.find("inertial")) is not None:
        out = ET.SubElement(link, "inertial")
        ixyz, irpy, _ = ctx.pose(inertial, f"{where} <inertial>")
        ET.SubElement(out, "origin", xyz=ixyz, rpy=irpy)
        ET.SubElement(out, "mass", value=ctx.text(inertial, "mass", f"{where} <inertial>"))
        inertia = inertial.find("inertia")
        if inertia is None:
            raise ctx.error(f"{where} <inertial>", "<inertia> is missing")
        ET.SubElement(out, "inertia", {tag: ctx.text(inertia, tag, f"{where} <inertia>", "0")
                                       for tag in ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")})
    else:  # SDFormat 1.9's default inertial (inertial.sdf): 1 kg, a unit inertia, as gz reads it
        out = ET.SubElement(link, "inertial")
        ET.SubElement(out, "origin", xyz="0 0 0", rpy="0 0 0")
        ET.SubElement(out, "mass", value="1")
        ET.SubElement(out, "inertia", ixx="1", ixy="0", ixz="0", iyy="1", iyz="0", izz="1")
    for kind in ("collision", "visual"):
        for part in elem.findall(kind):
            out = ET.SubElement(link, kind)
            pxyz, prpy, _ = ctx.pose(part, f"{where} <{kind}>")
            ET.SubElement(out, "origin", xyz=pxyz, rpy=prpy)
            out.append(_geometry(ctx, part, f"{where} <{kind} name='{part.get('name')}'>"))
    return link


def _joint(ctx: _Context, elem: ET.Element, rotors: set[str]) -> ET.Element:
    name, kind = elem.get("name", ""), elem.get("type", "")
    where = f"<joint name='{name}'>"
    parent = ctx.text(elem, "parent", where)
    xyz, rpy, frame = ctx.pose(elem, where)
    if frame != parent:
        raise ctx.error(where, f"its <pose> must be relative_to its parent '{parent}'")
    locked = name in rotors or kind == "fixed"
    joint = ET.Element("joint", name=name, type="revolute" if locked else kind)
    ET.SubElement(joint, "origin", xyz=xyz, rpy=rpy)
    ET.SubElement(joint, "parent", link=parent)
    ET.SubElement(joint, "child", link=ctx.text(elem, "child", where))
    if locked:
        axis = elem.find("axis")
        ET.SubElement(joint, "axis", xyz="1 0 0" if axis is None else
                      ctx.text(axis, "xyz", where, "1 0 0"))
        ET.SubElement(joint, "limit", lower="0", upper="0", effort="0", velocity="0")
    elif (axis := elem.find("axis")) is not None:
        ET.SubElement(joint, "axis", xyz=ctx.text(axis, "xyz", where, "0 0 1"))
        if (limit := axis.find("limit")) is not None:
            ET.SubElement(joint, "limit", {t: ctx.text(limit, t, where) for t in
                                           ("lower", "upper", "effort", "velocity")
                                           if limit.find(t) is not None})
    return joint


def _thruster(ctx: _Context, plugin: ET.Element, joints: dict[str, ET.Element]) -> ET.Element:
    where = f"<plugin name='{_THRUSTER}'>"
    name = ctx.text(plugin, "joint_name", where)
    if name not in joints:
        raise ctx.error(where, f"<joint_name> '{name}' is not a joint of the model")
    joint = joints[name]
    xyz, rpy, _ = ctx.pose(joint, where)
    axis_elem = joint.find("axis")
    axis = parse_number_list("0 0 1" if axis_elem is None else
                             ctx.text(axis_elem, "xyz", where, "0 0 1"))
    direction = rpy_to_matrix(parse_number_list(rpy)) @ axis
    attrs = {"name": name, "link": ctx.text(joint, "parent", where), "xyz": xyz,
             "axis": " ".join(repr(float(x)) for x in direction)}
    for tag in ("min_thrust_cmd", "max_thrust_cmd"):
        attrs[tag] = ctx.text(plugin, tag, where)
    if ctx.text(plugin, "use_angvel_cmd", where, "false").lower() in ("true", "1"):
        raise ctx.error(where, "<use_angvel_cmd> true (the command a rotor speed, thrust "
                               "C_T rho D^4 |w| w) is not read: this project's thrust is "
                               "the force command or a table of it")
    return ET.Element("thruster", attrs)


def _warn_mesh_centres(model: ET.Element, label: str) -> None:
    for link in model.findall("link"):
        if any(c.find("geometry/mesh") is not None for c in link.findall("collision")):
            warnings.warn(f"file '{label}', link '{link.get('name')}': a mesh collision's "
                          "buoyancy acts at its centroid here, at the collision's pose "
                          "position in gz-sim (Buoyancy.cc:379-380)", HydroModelWarning,
                          stacklevel=3)


def sdf_to_urdf_text(raw: bytes | str, label: str) -> str:
    """The URDF text of an SDF file's one ``<model>`` (module docstring).

    Raises:
        UnsafeXMLError: for DTDs, entities or external references.
        URDFError: naming the element, for SDF this reader does not take.
    """
    text = decode_xml(raw, label) if isinstance(raw, bytes) else raw
    check_nesting_depth(text, label)
    try:
        root = SafeET.fromstring(text, forbid_dtd=True, forbid_entities=True,
                                 forbid_external=True)
    except DefusedXmlException as exc:
        raise UnsafeXMLError(f"the XML declares a DTD, entities or external references: "
                             f"{exc!r}", path=label) from exc
    except ET.ParseError as exc:
        raise URDFError(f"malformed XML: {exc}", path=label) from exc
    ctx = _Context(label)
    models = root.findall("model")
    if root.tag != "sdf" or len(models) != 1:
        raise URDFError("an SDF file needs the root <sdf> with one <model>", path=label)
    model = models[0]
    joints = {j.get("name", ""): j for j in model.findall("joint")}
    plugins = model.findall("plugin")
    rotors = {ctx.text(p, "joint_name", "<plugin>") for p in plugins if p.get("name") == _THRUSTER}
    robot = ET.Element("robot", name=model.get("name", "sdf_model"))
    moved_by = {ctx.text(j, "child", f"<joint name='{n}'>"): n for n, j in joints.items()}
    for elem in model.findall("link"):
        robot.append(_link(ctx, elem, moved_by))
    for elem in joints.values():
        robot.append(_joint(ctx, elem, rotors))
    for plugin in plugins:
        if plugin.get("name") in _FLUID_SYSTEMS:
            ET.SubElement(robot, "gazebo").append(plugin)
        elif plugin.get("name") == _THRUSTER:
            robot.append(_thruster(ctx, plugin, joints))
        else:
            raise ctx.error(f"<plugin name='{plugin.get('name')}'>", "is not one of the gz "
                            f"systems read ({[*_FLUID_SYSTEMS, _THRUSTER]})")
    if any(p.get("name") == _FLUID_SYSTEMS[1] for p in plugins):
        _warn_mesh_centres(model, label)
    unknown = sorted({c.tag for c in model} - {"link", "joint", "plugin", "pose"})
    if unknown:
        raise URDFError(f"<model> children {unknown} are not read", path=label)
    return ET.tostring(robot, encoding="unicode")
