"""What a file holds that the model does not use, each with why: :func:`ignored_elements`.

Nothing from a file is dropped silently: every element is read, reported here as
ignored (one :class:`IgnoredElement` with a one-line reason, which ``uvms info`` prints
grouped by reason), or refused. Reported:

* ``<gazebo>`` plugins that are not hydrodynamic blocks, by kind: sensors (cameras,
  IMU, DVL, sonar, GPS, pressure ...), ROS interfaces (joint state publisher,
  ros_control), batteries, diagnostics; a plugin of unknown kind is reported too;
* the other ``<gazebo>`` elements: ``<sensor>``, ``<battery>``, contact and visual
  settings (``<selfCollide>``, ``<mu1>``, ``<material>`` ...), ODE joint settings; and
  settings that change a body's dynamics in Gazebo (``<turnGravityOff>``,
  ``<dampingFactor>``, ``<preserveFixedJoint>`` ...), which this model does not
  reproduce;
* ``<transmission>`` (ros_control: joint torques are this model's inputs) and any
  element that urdfdom does not read (an unknown child of ``<robot>``, ``<link>``,
  ``<joint>``, ``<inertial>``, ``<visual>`` or ``<collision>``).

What may act on the vehicle in Gazebo (:attr:`IgnoredElement.may_act`) is also
warned about once per file by :func:`uvms_pin.readers.parse_description`.

The elements other readers handle are not reported: the hydrodynamic blocks
(:mod:`uvms_pin.readers.hydro_sources`), freefloating_gazebo's link elements
(:mod:`uvms_pin.readers.freefloating_block`) and UUV Simulator's thruster and fin plugins
(:func:`uvms_pin.readers.uuv_block.is_uuv_actuator_plugin`).
"""

from __future__ import annotations

import re
import warnings
import xml.etree.ElementTree as ET
from collections import Counter
from collections.abc import Sequence
from dataclasses import dataclass

from uvms_pin.errors import UVMSWarning
from uvms_pin.readers._plugin_xml import plugin_label
from uvms_pin.readers.freefloating_block import FFG_ELEMENTS
from uvms_pin.readers.gz_block import is_gz_buoyancy_block, is_gz_hydrodynamics_block
from uvms_pin.readers.measurement import MEASUREMENT_TAG
from uvms_pin.readers.uuv_block import is_uuv_actuator_plugin, is_uuv_block

__all__ = ["IgnoredElement", "ignored_elements", "later_origins",
           "report_ignored", "summarize_ignored"]

_PLUGIN_KINDS = (
    (re.compile(r"imu|gps|dvl|camera|range|laser|gpu_ray|ray_sensor|sonar|pressure|"
                r"magnetometer|rpt|pose_gt|p3d|cpc|depth|altimeter", re.I),
     "sensor plugin: it measures, no effect on the dynamics"),
    (re.compile(r"joint_state|ros_control|control", re.I),
     "ROS interface plugin (joint states, ros_control): joint torques are this model's "
     "inputs"),
    (re.compile(r"battery", re.I), "battery plugin: no effect on the dynamics"),
    (re.compile(r"accelerations_test", re.I),
     "diagnostic plugin (publishes a link's accelerations): no effect on the dynamics"),
)
_UNKNOWN_PLUGIN = ("plugin of a kind this project does not know: not simulated (if it "
                   "acts on the vehicle in Gazebo, this model lacks that)")

_GAZEBO_SETTINGS = {
    "sensor": "sensor: it measures, no effect on the dynamics",
    "battery": "battery: no effect on the dynamics",
    **dict.fromkeys(("selfCollide", "self_collide", "mu1", "mu2", "kp", "kd", "minDepth",
                     "maxVel", "maxContacts", "max_contacts", "fdir1", "laserRetro",
                     "collision"), "contact setting: this model has no contacts"),
    **dict.fromkeys(("material", "visual"), "visual setting: no effect on the dynamics"),
    **dict.fromkeys(("provideFeedback", "implicitSpringDamper", "stopCfm", "stopErp",
                     "cfmDamping", "fudgeFactor"),
                    "ODE joint setting: no effect on this model's dynamics"),
}
_ACTING = ("Gazebo setting that changes the body's dynamics there (gravity, damping, "
           "merging of links): not reproduced by this model")
_ACTING_SETTINGS = frozenset(("turnGravityOff", "gravity", "dampingFactor", "velocity_decay",
                              "static", "kinematic", "preserveFixedJoint",
                              "disableFixedJointLumping", "springStiffness",
                              "springReference", "enable_wind"))
_UNKNOWN_GAZEBO = ("Gazebo element this project does not know: ignored (if it acts on "
                   "the vehicle in Gazebo, this model lacks that)")

_URDF_CHILDREN = {
    "robot": ("link", "joint", "material", "gazebo", "thruster", MEASUREMENT_TAG),
    "link": ("inertial", "visual", "collision", "hydrodynamics", *FFG_ELEMENTS),
    "joint": ("origin", "parent", "child", "axis", "limit", "dynamics", "safety_controller",
              "calibration", "mimic"),
    "inertial": ("origin", "mass", "inertia"),
    "visual": ("origin", "geometry", "material"),
    "collision": ("origin", "geometry"),
}
"""The children urdfdom (and this project) reads, per element."""
_JOINT_DYNAMICS = ("joint damping or friction: Gazebo applies them, this model has "
                   "neither (give the joint torque -d qdot as an input to model them)")
_TRANSMISSION = ("ros_control transmission: joint torques are this model's inputs")
_NOT_URDF = "not an element urdfdom reads: ignored, as urdfdom ignores it"
_LATER_ORIGIN = "a joint's later <origin>: urdfdom (Pinocchio's parser) reads the first"


@dataclass(frozen=True)
class IgnoredElement:
    """One element of a file that the model does not use.

    Attributes:
        element: Where it is, e.g. ``<gazebo><plugin filename='libgazebo_ros_camera.so'
            name='camera'>`` or ``link 'base' <foo>``.
        name: A short name for summaries (a plugin's filename, ``<sensor type='imu'>``).
        reason: Why it has no effect here, one line.
        may_act: It may act on the vehicle in Gazebo (a warning says so).
    """

    element: str
    name: str
    reason: str
    may_act: bool = False


def _plugin(plugin: ET.Element, where: str) -> IgnoredElement | None:
    filename = plugin.get("filename", "").strip()
    if (is_uuv_actuator_plugin(plugin) or is_uuv_block(plugin)
            or is_gz_hydrodynamics_block(plugin)
            or is_gz_buoyancy_block(plugin)):
        return None
    label = plugin_label(plugin).replace("<gazebo>", where, 1)
    for pattern, reason in _PLUGIN_KINDS:
        if pattern.search(filename):
            return IgnoredElement(label, filename, reason)
    return IgnoredElement(label, filename, _UNKNOWN_PLUGIN, may_act=True)


def _gazebo(gazebo: ET.Element) -> list[IgnoredElement]:
    ref = gazebo.get("reference")
    where = f"<gazebo reference='{ref}'>" if ref else "<gazebo>"
    found = []
    for child in gazebo:
        if not isinstance(child.tag, str):  # a comment
            continue
        if child.tag == "plugin":
            item = _plugin(child, where)
            if item is not None:
                found.append(item)
            continue
        name = f"<{child.tag}>"
        if child.tag == "sensor":
            name = f"<sensor type='{child.get('type', '')}'>"
        label = f"{where}{name[:-1]} name='{child.get('name', '')}'>" if child.get(
            "name") else where + name
        if child.tag in _ACTING_SETTINGS:
            found.append(IgnoredElement(label, name, _ACTING, may_act=True))
        elif child.tag in _GAZEBO_SETTINGS:
            found.append(IgnoredElement(label, name, _GAZEBO_SETTINGS[child.tag]))
        else:
            found.append(IgnoredElement(label, name, _UNKNOWN_GAZEBO, may_act=True))
    return found


def _urdf(elem: ET.Element, where: str) -> list[IgnoredElement]:
    """Children urdfdom does not read, below ``elem`` (recursively through those it reads)."""
    known = _URDF_CHILDREN.get(elem.tag)
    if known is None:
        return []
    found = []
    for child in elem:
        if not isinstance(child.tag, str) or child.tag == "gazebo":  # a comment; see below
            continue
        if child.tag not in known:
            reason = _TRANSMISSION if child.tag in ("transmission", "ros2_control") else (
                _NOT_URDF)
            found.append(IgnoredElement(f"{where} <{child.tag}>".strip(), f"<{child.tag}>",
                                        reason))
            continue
        if elem.tag == "joint" and child.tag == "dynamics":
            found.extend(_joint_dynamics(child, where))
        name = child.get("name")
        inner = f"{child.tag} '{name}'" if elem.tag == "robot" and name else (
            f"{where} <{child.tag}>".strip())
        found.extend(_urdf(child, inner))
    return found


def _joint_dynamics(dynamics: ET.Element, where: str) -> list[IgnoredElement]:
    """A joint's ``<dynamics>`` with damping or friction, which Gazebo applies.

    sdformat turns ``damping`` and ``friction`` into the joint's ``<dynamics>`` (viscous
    damping [N m s/rad] and Coulomb friction [N m]), which Gazebo's physics applies; the
    dynamics here has neither (a joint's torque is an input), so the element may act.
    Its numbers are checked by :mod:`uvms_pin.readers.joints`.
    """
    acting = {k: dynamics.get(k) for k in ("damping", "friction")
              if dynamics.get(k) is not None and float(dynamics.get(k, "0")) != 0.0}
    if not acting:
        return []
    text = "".join(f" {k}='{v}'" for k, v in acting.items())
    return [IgnoredElement(f"{where} <dynamics{text}>".strip(), "<dynamics> of a joint",
                           _JOINT_DYNAMICS, may_act=True)]


def ignored_elements(root: ET.Element) -> tuple[IgnoredElement, ...]:
    """Every element of a ``<robot>`` that the model does not use (module docstring).

    Args:
        root: The checked ``<robot>`` element.

    Returns:
        The ignored elements: the URDF ones first, then the ``<gazebo>`` ones, each in
        document order.
    """
    found = _urdf(root, "")
    for gazebo in root.iter("gazebo"):
        found.extend(_gazebo(gazebo))
    return tuple(found)


def summarize_ignored(items: tuple[IgnoredElement, ...]) -> list[tuple[str, int, str]]:
    """``(reason, count, names)`` per reason, in order of first appearance.

    ``names`` lists each distinct short name once, with ``xN`` when it appears N > 1
    times (``libgazebo_ros_range.so x4, <sensor type='ray'> x4``).
    """
    groups: dict[str, Counter[str]] = {}
    for item in items:
        groups.setdefault(item.reason, Counter())[item.name] += 1
    return [(reason, sum(names.values()),
             ", ".join(n if c == 1 else f"{n} x{c}" for n, c in names.items()))
            for reason, names in groups.items()]


def _attributes(elem: ET.Element) -> str:
    return "".join(f" {key}='{value}'" for key, value in elem.attrib.items())


def later_origins(origins: Sequence[ET.Element], where: str, label: str | None
                  ) -> tuple[IgnoredElement, ...]:
    """The ``<origin>`` elements of a joint after the first, which urdfdom ignores.

    urdfdom reads a joint's first ``<origin>`` (``FirstChildElement("origin")`` in
    ``urdf_parser/src/joint.cpp``), and so does yourdfpy (``find("origin")``); the
    others are reported, with one warning per joint that names them.

    Args:
        origins: The joint's ``<origin>`` children, in document order.
        where: The joint, for messages (``joint 'j'``).
        label: File name, for messages.
    """
    if len(origins) < 2:
        return ()
    ignored = [f"<origin{_attributes(e)}>" for e in origins[1:]]
    warnings.warn(f"file '{label}', {where}: it has {len(origins)} <origin> elements; the "
                  f"first, <origin{_attributes(origins[0])}>, is read, as urdfdom does; "
                  f"ignored: {', '.join(ignored)}", UVMSWarning, stacklevel=4)
    return tuple(IgnoredElement(f"{where} {text}", "<origin> of a joint", _LATER_ORIGIN)
                 for text in ignored)


def report_ignored(found: Sequence[IgnoredElement], root: ET.Element, label: str | None
                   ) -> tuple[IgnoredElement, ...]:
    """``found`` and :func:`ignored_elements`, with one warning for what may act.

    Args:
        found: What the readers of the elements found (e.g. :func:`later_origins`).
        root: The checked ``<robot>`` element.
        label: File name, for messages.
    """
    items = (*found, *ignored_elements(root))
    acting = [item.element for item in items if item.may_act]
    if acting:
        warnings.warn(f"file '{label}': {len(acting)} element(s) may act on the vehicle in "
                      f"Gazebo and are not simulated here: {'; '.join(acting)}",
                      UVMSWarning, stacklevel=4)
    return items
