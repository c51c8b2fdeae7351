"""This project's ``<thruster>`` elements as UUV Simulator thruster plugins.

UUV Simulator's thruster is a rotor link on a ``continuous`` joint whose axis is the thrust
direction, pushed at the rotor's centre of mass (:mod:`uvms_pin.readers.uuv_thrusters`).
Per thruster (link P, point p, axis a, command limits, thrust curve):

* rotor link ``<name>_rotor``: a point mass :data:`ROTOR_MASS` at its origin, zero
  inertia; joint ``<name>_rotor_joint`` (continuous), parent P, origin ``xyz = p``,
  ``rpy`` turning x onto a, axis ``1 0 0``;
* the rotors' mass is taken out of P's ``<inertial>`` (mass, centre and inertia about the
  centre: ``I_O' = I_O - sum m_r (|p|^2 I - p p^T)``), so the merged body Gazebo and this
  project make of P and its rotors is P as it was;
* ``<dynamics>ZeroOrder</dynamics>`` (the steady state, as this project's thrust), and
  ``<conversion>LinearInterp</conversion>`` with the curve's commands and thrusts (without
  a curve: the command is the force, the table its two limits), ``<clampMin>``,
  ``<clampMax>`` the command limits.

Thrusters read from UUV plugins are kept as their source's plugins, unchanged.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET

import numpy as np
from scipy.spatial.transform import Rotation

from uvms_pin.export.elements import num, nums, sub
from uvms_pin.export.errors import ExportModelError
from uvms_pin.readers.rpy import matrix_to_rpy
from uvms_pin.readers.thrusters import ThrusterSpec
from uvms_pin.system import UVMS

__all__ = ["ROTOR_MASS", "exported", "rotor_inertials", "rpy_for", "write_thrusters"]

ROTOR_MASS = 1e-3
"""Mass of each exported rotor link [kg] (taken out of its parent's inertial)."""




def exported(uvms: UVMS) -> list[ThrusterSpec]:
    """The thrusters written as new plugins (those not read from UUV plugins)."""
    return [t for t in uvms.description.thrusters if t.provenance is None]


def rotor_inertials(uvms: UVMS) -> dict[str, tuple[float, np.ndarray, np.ndarray]]:
    """Per parent link of an exported rotor: ``(mass, com_L, inertia about the com)`` left.

    Raises:
        ExportModelError: when the parent's mass cannot give the rotors their mass.
    """
    rotors: dict[str, list[np.ndarray]] = {}
    for t in exported(uvms):
        rotors.setdefault(t.link, []).append(np.asarray(t.xyz, dtype=np.float64))
    out = {}
    for name, points in rotors.items():
        spec = uvms.description.links[name]
        m = spec.mass - ROTOR_MASS * len(points)
        if not m > 0.0:
            raise ExportModelError(f"link '{name}' of mass {spec.mass:g} kg cannot carry "
                                   f"{len(points)} UUV rotor links of {ROTOR_MASS:g} kg")
        c0 = np.asarray(spec.com_L, dtype=np.float64)

        def point_inertia(mass: float, p: np.ndarray) -> np.ndarray:
            return mass * (float(p @ p) * np.eye(3) - np.outer(p, p))

        I_O = spec.inertia_L + point_inertia(spec.mass, c0)
        moment = spec.mass * c0
        for p in points:
            I_O = I_O - point_inertia(ROTOR_MASS, p)
            moment = moment - ROTOR_MASS * p
        com = moment / m
        out[name] = (m, com, I_O - point_inertia(m, com))
    return out


def rpy_for(axis: np.ndarray) -> np.ndarray:
    """URDF roll-pitch-yaw [rad] of a rotation that turns the x axis onto ``axis``."""
    R = Rotation.align_vectors([axis], [[1.0, 0.0, 0.0]])[0].as_matrix()
    return matrix_to_rpy(R)



def _table(t: ThrusterSpec) -> tuple[tuple[float, ...], tuple[float, ...]]:
    if t.curve is not None:
        return t.curve.command, t.curve.thrust
    lo, hi = t.min_thrust_cmd, t.max_thrust_cmd
    if not (math.isfinite(lo) and math.isfinite(hi)):
        raise ExportModelError(f"thruster '{t.name}': an unbounded force command has no UUV "
                               "Simulator conversion (a LinearInterp table is finite)")
    return (lo, hi), (lo, hi)


def write_thrusters(root: ET.Element, uvms: UVMS) -> None:
    """Replace the ``<thruster>`` elements of ``root`` by rotor links, joints and plugins."""
    for elem in root.findall("thruster"):
        root.remove(elem)
    taken = set(uvms.description.links) | set(uvms.description.joints)
    for k, t in enumerate(exported(uvms)):
        rotor, joint = f"{t.name}_rotor", f"{t.name}_rotor_joint"
        if rotor in taken or joint in taken:
            raise ExportModelError(f"thruster '{t.name}': the model already has a link or "
                                   f"joint named '{rotor}' or '{joint}'")
        link = sub(root, "link", name=rotor)
        inertial = sub(link, "inertial")
        sub(inertial, "origin", xyz="0 0 0", rpy="0 0 0")
        sub(inertial, "mass", value=num(ROTOR_MASS))
        sub(inertial, "inertia", ixx="0", ixy="0", ixz="0", iyy="0", iyz="0", izz="0")
        elem = sub(root, "joint", name=joint, type="continuous")
        sub(elem, "parent", link=t.link)
        sub(elem, "child", link=rotor)
        sub(elem, "origin", xyz=nums(t.xyz), rpy=nums(rpy_for(np.asarray(t.axis))))
        sub(elem, "axis", xyz="1 0 0")
        commands, thrusts = _table(t)
        plugin = sub(sub(root, "gazebo"), "plugin", name=f"{t.name}_thruster_model",
                      filename="libuuv_thruster_ros_plugin.so")
        sub(plugin, "linkName", rotor)
        sub(plugin, "jointName", joint)
        sub(plugin, "thrusterID", str(k))
        sub(sub(plugin, "dynamics"), "type", "ZeroOrder")
        conversion = sub(plugin, "conversion")
        sub(conversion, "type", "LinearInterp")
        sub(conversion, "inputValues", nums(commands))
        sub(conversion, "outputValues", nums(thrusts))
        if math.isfinite(t.min_thrust_cmd) and math.isfinite(t.max_thrust_cmd):
            sub(plugin, "clampMin", num(t.min_thrust_cmd))
            sub(plugin, "clampMax", num(t.max_thrust_cmd))
