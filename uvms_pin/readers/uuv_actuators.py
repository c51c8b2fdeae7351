"""UUV Simulator's thruster and fin plugins of a URDF, read together, and the joints they lock.

Each plugin drives one joint: the thruster plugin spins a rotor joint
(``SetVelocity``, ``ThrusterPlugin.cc``:243-247), the fin plugin sets a fin joint's
angle (``SetPosition``, ``FinPlugin.cc``:183). This project simulates neither: the
thrust is the rotor's steady state, the fin angle an input. So both joints are
**locked at 0** and their links (in the fleet's files 1 g rotors and 0.1 g fins,
some with zero inertia, which a free joint could not move) are lumped into the
parent: :attr:`UUVActuators.implied_locks`, which
:func:`uvms_pin.readers.resolve_locked_joints` honours on both dynamics paths.

Refused (one line naming the file, plugin and value): two plugins on one joint or
link, two thrusters (or two fins) with the same id (UUV's topics would collide), a
plugin name that repeats another thruster's name.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from uvms_pin.errors import URDFStructureError
from uvms_pin.readers._actuator_xml import ActuatorContext, uuv_plugins
from uvms_pin.readers.thrusters import ThrusterSpec
from uvms_pin.readers.uuv_fins import FinSpec, read_uuv_fin
from uvms_pin.readers.uuv_thrusters import read_uuv_thruster

if TYPE_CHECKING:
    from uvms_pin.readers.description import JointSpec, LinkSpec

__all__ = ["UUVActuators", "read_uuv_actuators"]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class UUVActuators:
    """The thruster and fin plugins of a file.

    Attributes:
        thrusters: One spec per thruster plugin, in ``thrusterID`` order.
        fins: One spec per fin plugin, in ``fin_id`` order.
        implied_locks: Joint name -> (lock position [rad], reason) for every rotor and
            fin joint.
    """

    thrusters: tuple[ThrusterSpec, ...] = ()
    fins: tuple[FinSpec, ...] = ()
    implied_locks: dict[str, tuple[float, str]] = field(default_factory=dict)


def read_uuv_actuators(root: ET.Element, label: str, links: Mapping[str, LinkSpec],
                       joints: Mapping[str, JointSpec], R_PJ: Mapping[str, FloatArray],
                       taken_names: tuple[str, ...] = ()) -> UUVActuators:
    """Every UUV thruster and fin plugin of ``<gazebo>`` blocks (module docstring).

    Args:
        root: The ``<robot>`` element.
        label: File name, for messages.
        links: The model's links by name.
        joints: The model's joints by name.
        R_PJ: Each joint's origin rotation in its parent's frame (3, 3), by joint name.
        taken_names: Thruster names already used (the ``<thruster>`` elements).

    Raises:
        URDFStructureError: for a bad plugin
            (:func:`~uvms_pin.readers.uuv_thrusters.read_uuv_thruster`,
            :func:`~uvms_pin.readers.uuv_fins.read_uuv_fin`) or a conflict (module
            docstring).
    """
    drivers: dict[tuple[str, str], str] = {}  # (link or joint, name) -> its plugin
    locks: dict[str, tuple[float, str]] = {}

    def claim(plugin: ET.Element, kind: str, name: str) -> None:
        ctx = ActuatorContext.of(plugin, label)
        if (kind, name) in drivers:  # a link and a joint may share a name in a URDF
            raise ctx.error(f"{kind} '{name}' is driven by {drivers[kind, name]} too; one "
                            "plugin per joint and link")
        drivers[kind, name] = ctx.where

    thrusters = []
    for plugin in uuv_plugins(root, fin=False):
        spec, model = read_uuv_thruster(plugin, label, links, joints, R_PJ)
        claim(plugin, "link", model.link_name)
        claim(plugin, "joint", model.joint_name)
        if spec.name in taken_names:
            raise ActuatorContext.of(plugin, label).error(
                f"thruster name '{spec.name}' is also a <thruster> element's")
        locks[model.joint_name] = (0.0, "rotor driven by a UUV thruster plugin (its speed "
                                        "is not simulated: steady-state thrust; its link "
                                        f"lumped into '{spec.link}')")
        thrusters.append((model.thruster_id, model.plugin, spec))
    fins = []
    for plugin in uuv_plugins(root, fin=True):
        fin = read_uuv_fin(plugin, label, links, joints)
        claim(plugin, "link", fin.link)
        claim(plugin, "joint", fin.joint)
        locks[fin.joint] = (0.0, "fin driven by a UUV fin plugin (its angle is an input, "
                                 "uvms_pin.dynamics.fins; its link lumped into "
                                 f"'{fin.parent}')")
        fins.append(fin)
    _unique_ids(label, [(number, plugin) for number, plugin, _ in thrusters], "thrusterID")
    _unique_ids(label, [(f.fin_id, f.plugin) for f in fins], "fin_id")
    thrusters.sort(key=lambda entry: entry[0])
    fins.sort(key=lambda f: f.fin_id)
    return UUVActuators(tuple(spec for _, _, spec in thrusters), tuple(fins), locks)


def _unique_ids(label: str, ids: list[tuple[int, str]], tag: str) -> None:
    """Refuse two plugins with the same id (their UUV topics would be the same)."""
    seen: dict[int, str] = {}
    for number, plugin in ids:
        if number in seen:
            raise URDFStructureError(f"<{tag}> {number} is also {seen[number]}'s; UUV "
                                     "Simulator's topics of the two would collide",
                                     path=label, element=plugin)
        seen[number] = plugin
