"""An SDF model read as the URDF it describes (the form :mod:`uvms_pin.export.gz_sdf` writes).

``UVMS.from_urdf("model.sdf")`` reads SDF 1.9 whose frames are those of sdformat's URDF
conversion: each joint ``<pose relative_to="PARENT">`` (the URDF joint origin), each link
``<pose relative_to="JOINT">0 0 0 0 0 0</pose>`` (the identity in the joint that moves it;
the root link's in ``__model__``), axes in the joint frame. A link posed otherwise is
refused by name (a general SDF frame graph is not read). The text of every number is
copied, so the URDF made is exact. Every child and attribute of ``<model>``, ``<link>``,
``<joint>``, ``<axis>``, ``<limit>``, ``<inertial>``, ``<inertia>``, ``<collision>``,
``<visual>``, ``<geometry>``, its shape and a Thruster system is one read below or one
whose value changes nothing at its SDFormat 1.9 default (accepted only at that value, e.g.
``<gravity>true``, ``<static>false``, ``<dynamics><damping>0``); anything else is a
one-line :class:`~uvms_pin.errors.URDFError` naming the element:

* ``<pose>``: 6 numbers, ``degrees="true"`` converted to radians, ``rotation_format``
  ``euler_rpy`` (the default) or ``quat_xyzw`` (7 numbers, a unit quaternion, converted to
  roll-pitch-yaw); ``relative_to`` only the owning frame (an inertial's, collision's or
  visual's: none or its link; a model's: none, and the identity: a placement in the world
  is a state, not the model);
* ``<link>``: ``<inertial>`` (``<pose>`` -> ``<origin xyz rpy>``, ``<mass>``,
  ``<inertia>``; what is absent SDFormat's default, as gz reads it (inertial.sdf): 1 kg,
  ``ixx = iyy = izz = 1``, products 0),
  ``<collision>``/``<visual>`` (``<pose>``, box, cylinder, sphere,
  mesh ``<uri>`` -> ``filename``, ``<scale>``);
* ``<joint>`` of type revolute, continuous, prismatic or fixed: parent, child, origin,
  ``<axis><xyz>`` in the joint frame (``expressed_in`` only the joint; absent: SDFormat's
  ``0 0 1``, not URDF's ``1 0 0``), ``<limit>`` (absent bounds SDFormat's -+1e16 of
  joint.sdf; an absent or negative effort or velocity, not enforced in SDFormat, this
  project's 0, no limit); a ``fixed`` joint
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
  their poses); of ``<surface>`` only ``<contact>``'s ``<collide_bitmask>`` and
  ``<category_bitmask>`` (e.g. the 0 of an exported buoyancy sphere), which only choose
  the pairs gz makes contacts of: this project makes no contacts from collisions (its
  contacts are the constraints bound, :mod:`uvms_pin.contact`). A mesh collision under a
  Buoyancy system is read with a warning:
  gz-sim puts a mesh's volume at the collision's pose position
  (``src/systems/buoyancy/Buoyancy.cc``:379-380), this project at the mesh's centroid.
"""

from __future__ import annotations

import math
import warnings
import xml.etree.ElementTree as ET

import defusedxml.ElementTree as SafeET
import numpy as np
from defusedxml import DefusedXmlException

from uvms_pin.errors import HydroModelWarning, UnsafeXMLError, URDFError
from uvms_pin.readers.numbers import NumberSyntaxError, parse_number_list
from uvms_pin.readers.rpy import matrix_to_rpy, rpy_to_matrix
from uvms_pin.readers.xml_text import check_nesting_depth, decode_xml

__all__ = ["is_sdf_path", "sdf_to_urdf_text"]

_THRUSTER = "gz::sim::systems::Thruster"
_FLUID_SYSTEMS = ("gz::sim::systems::Hydrodynamics", "gz::sim::systems::Buoyancy")
_GEOMETRIES = ("box", "cylinder", "sphere", "mesh")


def is_sdf_path(path: object) -> bool:
    """True for a file name ending in ``.sdf``."""
    return str(path).lower().endswith(".sdf")


_SDF_BOOL = {"true": True, "1": True, "false": False, "0": False}
_POSE_ATTRIBUTES = ("relative_to", "degrees", "rotation_format")
_JOINT_TYPES = ("revolute", "continuous", "prismatic", "fixed")
_SDF_LIMITS = {"lower": "-1e16", "upper": "1e16"}
"""SDFormat 1.9's defaults of a joint ``<limit>``'s bounds (joint.sdf)."""
_SHAPE_CHILDREN = {"box": ("size",), "cylinder": ("radius", "length"), "sphere": ("radius",),
                   "mesh": ("uri", "scale")}
_LINK_DEFAULTS = {"gravity": "true", "enable_wind": "false", "self_collide": "false",
                  "kinematic": "false", "must_be_base_link": "false"}
_MODEL_DEFAULTS = {"static": "false", "self_collide": "false", "allow_auto_disable": "true",
                   "enable_wind": "false"}
_THRUSTER_CHILDREN = ("joint_name", "min_thrust_cmd", "max_thrust_cmd", "use_angvel_cmd",
                      "thrust_coefficient", "propeller_diameter", "fluid_density",
                      "velocity_control")
_QUATERNION_TOLERANCE = 1e-9
"""Largest ``| |q| - 1 |`` of a ``quat_xyzw`` pose read (a unit quaternion's round-off)."""


def _quaternion_matrix(x: float, y: float, z: float, w: float) -> np.ndarray:
    """The rotation of the unit quaternion ``w + x i + y j + z k``."""
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                     [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                     [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


class _Context:
    def __init__(self, label: str):
        self.label = label

    def error(self, where: str, message: str) -> URDFError:
        return URDFError(f"{where}: {message}", path=self.label)

    def text(self, parent: ET.Element, tag: str, where: str, default: str | None = None,
             allowed: tuple[str, ...] = ()) -> str:
        elem = parent.find(tag)
        if elem is None or not (elem.text or "").strip():
            if default is not None:
                return default
            raise self.error(where, f"<{tag}> is missing")
        if set(elem.attrib) - set(allowed) or len(elem):
            raise self.error(where, f"<{tag}>'s attributes and children are not read")
        return " ".join((elem.text or "").split())

    def boolean(self, text: str, where: str) -> bool:
        value = _SDF_BOOL.get(text.strip().lower())
        if value is None:
            raise self.error(where, f"{text!r} is not an SDF bool (true, false, 1, 0)")
        return value

    def attributes(self, elem: ET.Element, where: str, allowed: tuple[str, ...] = ()) -> None:
        unknown = sorted(set(elem.attrib) - set(allowed))
        if unknown:
            raise self.error(where, f"attributes {unknown} are not read")

    def children(self, elem: ET.Element, where: str, read: tuple[str, ...],
                 defaults: dict[str, str] | None = None, repeated: tuple[str, ...] = ()
                 ) -> None:
        """Refuse by name a child not read, a repeated one, or one away from its default.

        ``defaults``: the children accepted only at their SDFormat default (the value that
        changes nothing); ``repeated``: those that may appear more than once.
        """
        defaults = defaults or {}
        tags = [child.tag for child in elem]
        for tag in dict.fromkeys(tags):
            if tag not in read and tag not in defaults:
                raise self.error(where, f"<{tag}> is not read (this reader reads "
                                        f"{[*read, *defaults]} here)")
            if tags.count(tag) > 1 and tag not in repeated:
                raise self.error(where, f"<{tag}> appears {tags.count(tag)} times")
            if tag in defaults and not self._is_default(elem.find(tag), defaults[tag], where):
                raise self.error(where, f"<{tag}> other than its default {defaults[tag]} is "
                                        "not read")

    def _is_default(self, elem: ET.Element, default: str, where: str) -> bool:
        text = " ".join((elem.text or "").split())
        if elem.attrib or len(elem) or not text:
            return False
        if default in ("true", "false"):
            return self.boolean(text, f"{where} <{elem.tag}>") == _SDF_BOOL[default]
        try:
            return bool((parse_number_list(text) == parse_number_list(default)).all())
        except NumberSyntaxError as exc:
            raise self.error(f"{where} <{elem.tag}>", f"{text!r}: {exc.reason}") from None

    def pose(self, parent: ET.Element, where: str, frames: tuple[str | None, ...] | None = None
             ) -> tuple[str, str, str | None]:
        """``(xyz, rpy [rad], relative_to)`` of ``parent``'s ``<pose>`` (module docstring).

        ``frames``: the ``relative_to`` accepted (None: the caller checks it).
        """
        elem = parent.find("pose")
        if elem is None:
            return "0 0 0", "0 0 0", None
        where = f"{where} <pose>"
        self.attributes(elem, where, _POSE_ATTRIBUTES)
        if elem.get("relative_to") == "":
            raise self.error(where, "relative_to is empty")
        if frames is not None and elem.get("relative_to") not in frames:
            raise self.error(where, f"relative_to '{elem.get('relative_to')}' is not read "
                                    f"(only {[f for f in frames if f is not None]} or none: "
                                    "a general SDF frame graph is not read)")
        quaternion = elem.get("rotation_format", "euler_rpy")
        if quaternion not in ("euler_rpy", "quat_xyzw"):
            raise self.error(where, f"rotation_format {quaternion!r} is not one of "
                                    "['euler_rpy', 'quat_xyzw']")
        quaternion = quaternion == "quat_xyzw"
        degrees = self.boolean(elem.get("degrees", "false"), f"{where} degrees")
        if degrees and quaternion:
            raise self.error(where, "degrees with rotation_format quat_xyzw is not read")
        words = (elem.text or "").split() or ["0"] * 6 + ["1"] * quaternion
        try:
            values = parse_number_list(" ".join(words))
        except NumberSyntaxError as exc:
            raise self.error(where, f"{elem.text!r}: {exc.reason}") from None
        count = 7 if quaternion else 6
        if len(words) != count:
            raise self.error(where, f"needs {count} numbers (x y z "
                                    f"{'qx qy qz qw' if quaternion else 'roll pitch yaw'}), "
                                    f"got {len(words)}")
        rpy = " ".join(words[3:])
        if quaternion:
            if not abs(float(np.linalg.norm(values[3:])) - 1.0) <= _QUATERNION_TOLERANCE:
                raise self.error(where, f"quaternion {words[3:]} is not of norm 1")
            rpy = " ".join(repr(float(a)) for a in matrix_to_rpy(_quaternion_matrix(
                *values[3:])))
        elif degrees:
            rpy = " ".join(repr(math.radians(float(a))) for a in values[3:])
        return " ".join(words[:3]), rpy, elem.get("relative_to")


def _geometry(ctx: _Context, parent: ET.Element, where: str) -> ET.Element:
    geometry = parent.find("geometry")
    shapes = [] if geometry is None else list(geometry)
    if len(shapes) != 1 or shapes[0].tag not in _GEOMETRIES:
        raise ctx.error(where, f"needs a <geometry> of one of {list(_GEOMETRIES)}")
    shape = shapes[0]
    ctx.attributes(geometry, f"{where} <geometry>")
    ctx.attributes(shape, f"{where} <{shape.tag}>")
    ctx.children(shape, f"{where} <{shape.tag}>", _SHAPE_CHILDREN[shape.tag])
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


def _surface(ctx: _Context, part: ET.Element, where: str) -> None:
    """A collision's ``<surface>``: only gz's contact bitmasks (module docstring).

    They choose the pairs gz's engine makes contacts of; this project makes none from
    collisions (its contacts are the constraints bound, :mod:`uvms_pin.contact`) and gz's
    Buoyancy ignores them.
    """
    if (surface := part.find("surface")) is None:
        return
    ctx.attributes(surface, f"{where} <surface>")
    ctx.children(surface, f"{where} <surface>", ("contact",))
    if (contact := surface.find("contact")) is not None:
        ctx.attributes(contact, f"{where} <contact>")
        ctx.children(contact, f"{where} <contact>", ("collide_bitmask", "category_bitmask"))
        for tag in ("collide_bitmask", "category_bitmask"):
            ctx.text(contact, tag, f"{where} <contact>", "0")


def _inertial(ctx: _Context, link: ET.Element, elem: ET.Element, where: str) -> None:
    """The ``<inertial>`` of ``link``, SDFormat 1.9's defaults for what is absent.

    inertial.sdf: 1 kg, ``ixx = iyy = izz = 1``, products 0, as gz reads it.
    """
    out = ET.SubElement(link, "inertial")
    inertial = elem.find("inertial")
    if inertial is None:
        inertial = ET.Element("inertial")
    where = f"{where} <inertial>"
    ctx.attributes(inertial, where)
    ctx.children(inertial, where, ("pose", "mass", "inertia"))
    ixyz, irpy, _ = ctx.pose(inertial, where, (None, elem.get("name")))
    ET.SubElement(out, "origin", xyz=ixyz, rpy=irpy)
    ET.SubElement(out, "mass", value=ctx.text(inertial, "mass", where, "1"))
    inertia = inertial.find("inertia")
    if inertia is None:
        inertia = ET.Element("inertia")
    ctx.attributes(inertia, f"{where} <inertia>")
    tags = ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")
    ctx.children(inertia, f"{where} <inertia>", tags)
    ET.SubElement(out, "inertia", {tag: ctx.text(inertia, tag, f"{where} <inertia>",
                                                 "1" if tag in ("ixx", "iyy", "izz") else "0")
                                   for tag in tags})


def _link(ctx: _Context, elem: ET.Element, moved_by: dict[str, str]) -> ET.Element:
    name = elem.get("name", "")
    where = f"<link name='{name}'>"
    ctx.attributes(elem, where, ("name",))
    ctx.children(elem, where, ("pose", "inertial", "collision", "visual"), _LINK_DEFAULTS,
                 ("collision", "visual"))
    xyz, rpy, frame = ctx.pose(elem, where)
    expected = moved_by.get(name, "__model__")
    if (frame or "__model__") != expected or parse_number_list(f"{xyz} {rpy}").any():
        raise ctx.error(where, f"its <pose> must be the identity relative_to '{expected}' "
                               "(the frames sdformat's URDF conversion writes; a general SDF "
                               "frame graph is not read)")
    link = ET.Element("link", name=name)
    _inertial(ctx, link, elem, where)
    for kind, defaults in (("collision", {"laser_retro": "0", "max_contacts": "10"}),
                           ("visual", {"cast_shadows": "true", "laser_retro": "0",
                                       "transparency": "0"})):
        for part in elem.findall(kind):
            at = f"{where} <{kind} name='{part.get('name')}'>"
            ctx.attributes(part, at, ("name",))
            ctx.children(part, at, ("pose", "geometry", "surface")[:3 if kind == "collision"
                                                                    else 2], defaults)
            _surface(ctx, part, at)
            out = ET.SubElement(link, kind)
            pxyz, prpy, _ = ctx.pose(part, at, (None, name))
            ET.SubElement(out, "origin", xyz=pxyz, rpy=prpy)
            out.append(_geometry(ctx, part, at))
    return link


def _axis(ctx: _Context, elem: ET.Element, where: str) -> tuple[str, ET.Element | None]:
    """A joint's ``<axis>``: ``<xyz>`` in the joint frame and its ``<limit>``.

    ``<xyz>`` absent: SDFormat's ``0 0 1``; ``<dynamics>`` only at its defaults (no
    damping, friction or spring).
    """
    axis = elem.find("axis")
    if axis is None:
        return "0 0 1", None
    where = f"{where} <axis>"
    ctx.attributes(axis, where)
    ctx.children(axis, where, ("xyz", "limit", "dynamics"))
    if (xyz := axis.find("xyz")) is not None:
        ctx.attributes(xyz, f"{where} <xyz>", ("expressed_in",))
        if xyz.get("expressed_in", elem.get("name")) != elem.get("name"):
            raise ctx.error(f"{where} <xyz>", f"expressed_in '{xyz.get('expressed_in')}' is "
                                              "not read (only the joint's own frame)")
    if (dynamics := axis.find("dynamics")) is not None:
        ctx.attributes(dynamics, f"{where} <dynamics>")
        ctx.children(dynamics, f"{where} <dynamics>", (), dict.fromkeys(
            ("damping", "friction", "spring_reference", "spring_stiffness"), "0"))
    if (limit := axis.find("limit")) is not None:
        ctx.attributes(limit, f"{where} <limit>")
        ctx.children(limit, f"{where} <limit>", ("lower", "upper", "effort", "velocity"),
                     {"stiffness": "1e8", "dissipation": "1"})
    return ctx.text(axis, "xyz", where, "0 0 1", ("expressed_in",)), limit


def _joint_limit(ctx: _Context, joint: ET.Element, kind: str, limit: ET.Element | None,
                 where: str) -> None:
    """The URDF ``<limit>`` of an SDF one, SDFormat's defaults for what is absent.

    Bounds -+1e16 (joint.sdf); an effort or velocity absent or negative (SDFormat: not
    enforced) is 0, this project's no limit.
    """
    if limit is None and kind == "continuous":
        return
    limit = ET.Element("limit") if limit is None else limit
    attrs = {}
    for tag in ("lower", "upper", "effort", "velocity"):
        text = ctx.text(limit, tag, f"{where} <limit>", _SDF_LIMITS.get(tag, "-1"))
        try:
            value = parse_number_list(text, 1)[0]
        except NumberSyntaxError as exc:
            raise ctx.error(f"{where} <limit> <{tag}>", f"{text!r}: {exc.reason}") from None
        attrs[tag] = "0" if tag in ("effort", "velocity") and value < 0.0 else text
    ET.SubElement(joint, "limit", attrs)


def _joint(ctx: _Context, elem: ET.Element, rotors: set[str]) -> ET.Element:
    name, kind = elem.get("name", ""), elem.get("type", "")
    where = f"<joint name='{name}'>"
    ctx.attributes(elem, where, ("name", "type"))
    if kind not in _JOINT_TYPES:
        raise ctx.error(where, f"type {kind!r} is not one of {list(_JOINT_TYPES)}")
    ctx.children(elem, where, ("parent", "child", "pose", "axis"))
    parent = ctx.text(elem, "parent", where)
    xyz, rpy, frame = ctx.pose(elem, where)
    if frame != parent:
        raise ctx.error(where, f"its <pose> must be relative_to its parent '{parent}'")
    locked = name in rotors or kind == "fixed"
    joint = ET.Element("joint", name=name, type="revolute" if locked else kind)
    ET.SubElement(joint, "origin", xyz=xyz, rpy=rpy)
    ET.SubElement(joint, "parent", link=parent)
    ET.SubElement(joint, "child", link=ctx.text(elem, "child", where))
    axis, limit = _axis(ctx, elem, where)
    ET.SubElement(joint, "axis", xyz=axis)
    if locked:
        ET.SubElement(joint, "limit", lower="0", upper="0", effort="0", velocity="0")
    else:
        _joint_limit(ctx, joint, kind, limit, where)
    return joint


def _thruster(ctx: _Context, plugin: ET.Element, joints: dict[str, ET.Element]) -> ET.Element:
    where = f"<plugin name='{_THRUSTER}'>"
    ctx.children(plugin, where, _THRUSTER_CHILDREN)
    name = ctx.text(plugin, "joint_name", where)
    if name not in joints:
        raise ctx.error(where, f"<joint_name> '{name}' is not a joint of the model")
    joint = joints[name]
    xyz, rpy, _ = ctx.pose(joint, where)
    axis_elem = joint.find("axis")
    axis = parse_number_list("0 0 1" if axis_elem is None else
                             ctx.text(axis_elem, "xyz", where, "0 0 1", ("expressed_in",)))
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


def _model_settings(ctx: _Context, model: ET.Element) -> None:
    """Check the ``<model>``'s own children and attributes.

    Its pose the identity (a pose in the world is an initial state, not part of the
    model), its settings at their defaults.
    """
    where = f"<model name='{model.get('name', '')}'>"
    ctx.attributes(model, where, ("name", "canonical_link"))
    ctx.children(model, where, ("link", "joint", "plugin", "pose"), _MODEL_DEFAULTS,
                 ("link", "joint", "plugin"))
    first = model.find("link")
    if model.get("canonical_link", first is not None and first.get("name")) != (
            first is not None and first.get("name")):
        raise ctx.error(where, f"canonical_link '{model.get('canonical_link')}' other than "
                               "its first link (SDFormat's default) is not read")
    xyz, rpy, frame = ctx.pose(model, where, (None,))
    if parse_number_list(f"{xyz} {rpy}").any():
        raise ctx.error(f"{where} <pose>", "a model pose other than the identity is not "
                                           "read (its placement in the world is a state)")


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
    if root.tag != "sdf" or [child.tag for child in root] != ["model"]:
        raise URDFError("an SDF file needs the root <sdf> with one <model> (and nothing "
                        "else)", path=label)
    ctx.attributes(root, "<sdf>", ("version",))
    model = root[0]
    _model_settings(ctx, model)
    joints = {j.get("name", ""): j for j in model.findall("joint")}
    if len(joints) != len(model.findall("joint")):
        raise ctx.error(f"<model name='{model.get('name', '')}'>", "two joints have one name")
    plugins = model.findall("plugin")
    rotors = {ctx.text(p, "joint_name", "<plugin>") for p in plugins if p.get("name") == _THRUSTER}
    robot = ET.Element("robot", name=model.get("name", "sdf_model"))
    moved_by = {ctx.text(j, "child", f"<joint name='{n}'>"): n for n, j in joints.items()}
    for elem in model.findall("link"):
        robot.append(_link(ctx, elem, moved_by))
    for elem in joints.values():
        robot.append(_joint(ctx, elem, rotors))
    for plugin in plugins:
        ctx.attributes(plugin, f"<plugin name='{plugin.get('name')}'>", ("name", "filename"))
        if plugin.get("name") in _FLUID_SYSTEMS:
            ET.SubElement(robot, "gazebo").append(plugin)
        elif plugin.get("name") == _THRUSTER:
            robot.append(_thruster(ctx, plugin, joints))
        else:
            raise ctx.error(f"<plugin name='{plugin.get('name')}'>", "is not one of the gz "
                            f"systems read ({[*_FLUID_SYSTEMS, _THRUSTER]})")
    if any(p.get("name") == _FLUID_SYSTEMS[1] for p in plugins):
        _warn_mesh_centres(model, label)
    return ET.tostring(robot, encoding="unicode")
