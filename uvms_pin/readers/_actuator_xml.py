"""Reading UUV Simulator's thruster and fin plugin blocks (private helpers).

The two plugins are recognized by their file names (ROS or not), the one list
:data:`uvms_pin.readers.uuv_block.UUV_ACTUATOR_PLUGINS` (``libuuv_thruster_ros_plugin.so``
/ ``libuuv_thruster_plugin.so`` and ``libuuv_fin_ros_plugin.so`` / ``libuuv_fin_plugin.so``),
which the hydrodynamic block readers skip. Their values are SDF element texts, read
with :class:`uvms_pin.readers._plugin_xml.BlockContext`'s helpers; an error here is a
:class:`uvms_pin.errors.URDFStructureError` naming the file, the plugin, the element and
the value (they are actuators, not hydrodynamic parameters).
"""

from __future__ import annotations

import re
import xml.etree.ElementTree as ET
from collections.abc import Collection, Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from uvms_pin.errors import URDFStructureError
from uvms_pin.readers._plugin_xml import BlockContext, plugin_label
from uvms_pin.readers.uuv_block import is_uuv_actuator_plugin

if TYPE_CHECKING:
    from uvms_pin.readers.joints import JointSpec

__all__ = [
    "TURNING_JOINT_TYPES",
    "ActuatorContext",
    "is_uuv_fin_plugin",
    "is_uuv_thruster_plugin",
    "uuv_plugins",
]

FloatArray = NDArray[np.float64]

TURNING_JOINT_TYPES = ("continuous", "revolute")
"""Joint types a rotor or a fin turns on."""

_INTEGER = re.compile(r"[+-]?[0-9]+")


def is_uuv_thruster_plugin(plugin: ET.Element) -> bool:
    """True when a ``<plugin>`` is UUV Simulator's thruster plugin (ROS or not)."""
    return is_uuv_actuator_plugin(plugin) and "thruster" in plugin.get("filename", "")


def is_uuv_fin_plugin(plugin: ET.Element) -> bool:
    """True when a ``<plugin>`` is UUV Simulator's fin plugin (ROS or not)."""
    return is_uuv_actuator_plugin(plugin) and "_fin_" in plugin.get("filename", "")


def uuv_plugins(root: ET.Element, fin: bool) -> list[ET.Element]:
    """The thruster (``fin=False``) or fin plugins of ``<gazebo>`` blocks, in document order."""
    test = is_uuv_fin_plugin if fin else is_uuv_thruster_plugin
    return [p for gazebo in root.iter("gazebo") for p in gazebo.findall("plugin") if test(p)]


@dataclass(frozen=True)
class ActuatorContext(BlockContext):
    """Where in the file an actuator plugin's element is; errors are structural."""

    @classmethod
    def of(cls, plugin: ET.Element, label: str) -> ActuatorContext:
        """The context of a plugin block."""
        return cls(label, plugin_label(plugin))

    def inside(self, element: str) -> ActuatorContext:
        """The context of a child element."""
        return ActuatorContext(self.label, f"{self.where} {element}")

    def error(self, message: str) -> URDFStructureError:  # type: ignore[override]
        """A :class:`URDFStructureError` naming the file and the element."""
        return URDFStructureError(message, path=self.label, element=self.where)

    def children(self, elem: ET.Element, known: Collection[str]) -> dict[str, ET.Element]:
        """The child elements by tag: unknown tags and repeated ones are refused."""
        self.check_children(elem, known)
        found: dict[str, ET.Element] = {}
        for child in elem:
            if not isinstance(child.tag, str):  # comments
                continue
            if child.tag in found:
                raise self.error(f"<{child.tag}> is given twice")
            found[child.tag] = child
        return found

    def typed(self, elem: ET.Element, table: Mapping[str, tuple[str, ...]], what: str,
              known_at: str, source: str) -> tuple[str, dict[str, ET.Element]]:
        """The ``<type>`` of one of UUV Simulator's factory elements and its parameters.

        A ``<dynamics>``, ``<conversion>`` or ``<liftdrag>`` names its kind in ``<type>``
        (a key of ``table``) and gives every parameter ``table[kind]`` lists, nothing
        else; ``what`` names the element in messages ("dynamics"), ``known_at`` cites
        where the factory lists the kinds and ``source`` the file that reads them.
        """
        type_elem = elem.find("type")
        if type_elem is None:
            raise self.error(f"<type> is missing; one of {sorted(table)} ({known_at})")
        kind = self.text(type_elem)
        if kind not in table:
            raise self.error(f"unknown <type> {kind!r}; UUV Simulator knows {sorted(table)} "
                             f"({known_at})")
        found = self.children(elem, ("type", *table[kind]))
        for name in table[kind]:
            self.required(found, name, f"the {kind} {what} needs it ({source})")
        return kind, found

    def driven_joint(self, found: dict[str, ET.Element], tags: tuple[str, str], link: str,
                     why: str, model: tuple[Collection[str], Mapping[str, JointSpec]],
                     kinds: tuple[str, ...], role: str) -> JointSpec:
        """The joint a plugin drives, checked against the link it names.

        Args:
            found: The plugin's children by tag.
            tags: The plugin's link and joint elements (``linkName``, ``jointName``).
            link: The link it names.
            why: Why the joint is required (the home simulator's source).
            model: The model's link names and its joints by name.
            kinds: The joint types the part turns on.
            role: The part ("rotor", "fin"), for messages.
        """
        links, joints = model
        if link not in links:
            raise self.error(f"<{tags[0]}> '{link}' is not a link of the model")
        name = self.text(self.required(found, tags[1], why))
        joint = joints.get(name)
        if joint is None:
            raise self.error(f"<{tags[1]}> '{name}' is not a joint of the model")
        if joint.type not in kinds:
            raise self.error(f"{role} joint '{name}' is {joint.type}; a {role} turns on a "
                             f"{' or '.join(kinds)} joint")
        if joint.child != link:
            raise self.error(f"{role} joint '{name}' moves link '{joint.child}', not the link "
                             f"'{link}' of <{tags[0]}>: UUV Simulator would apply the "
                             "joint's motion to another link")
        return joint

    def required(self, found: dict[str, ET.Element], tag: str, why: str) -> ET.Element:
        """``found[tag]``, or an error saying the plugin needs it and why."""
        if tag not in found:
            raise self.error(f"<{tag}> is missing; {why}")
        return found[tag]

    def number_list(self, elem: ET.Element) -> FloatArray:
        """The finite numbers of an element's text, one or more."""
        count = len((elem.text or "").split())
        return self.numbers(elem, (max(count, 1),))

    def integer(self, elem: ET.Element) -> int:
        """An SDF integer (``Get<int>``): optional sign and decimal digits."""
        text = (elem.text or "").strip()
        if not _INTEGER.fullmatch(text):
            raise self.error(f"<{elem.tag}> must be an integer, got {text!r}")
        return int(text)
