"""UUV Simulator URDF: the model with one ``libuuv_underwater_object_ros_plugin`` block.

The source URDF is kept (links, joints, visuals, collisions with their meshes, materials,
actuator plugins); this project's
``<hydrodynamics>`` elements and every fluid plugin block are replaced by one block in
``<gazebo>`` with a ``<link>`` per merged body (:mod:`uvms_pin.export.bodies`), written as
:mod:`uvms_pin.readers.uuv_block` reads it (its exact inverse, T = diag(1, -1, -1, 1, -1,
-1) between FLU and FRD):

* ``<added_mass>`` = ``T M_A T`` (36 numbers, FRD, positive);
* ``<linear_damping>`` = ``-T D_L T`` (36 numbers, Fossen sign), D_L held exactly plus
  the fitted diagonal;
* ``<quadratic_damping>`` = ``-q`` (6 numbers, the diagonal: all UUV Simulator applies);
* ``<linear_damping_forward_speed>`` = ``-T D_LFS T`` when non-zero;
* ``<volume>``, ``<center_of_buoyancy>`` (link frame, no FRD change), ``<fluid_density>``.

A link's lumped masses (a ``<hydrodynamics>`` child) go into its ``<inertial>``; the
project's thrusters become UUV thruster plugins (:mod:`uvms_pin.export.uuv_thrusters`).
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from collections.abc import Sequence

import numpy as np

from uvms_pin.export.elements import num, nums, sub
from uvms_pin.export.errors import ExportModelError
from uvms_pin.export.plan import ExportedBody
from uvms_pin.export.uuv_thrusters import rotor_inertials, write_thrusters
from uvms_pin.readers.hydro_sources import HYDRODYNAMIC_PLUGIN_PATTERN
from uvms_pin.readers.uuv_block import T_FLU_FRD, is_uuv_actuator_plugin
from uvms_pin.readers.write_back import parse_tree
from uvms_pin.system import UVMS

__all__ = ["UUV_PLUGIN_FILENAME", "uuv_urdf_text"]

UUV_PLUGIN_FILENAME = "libuuv_underwater_object_ros_plugin.so"





def _strip_fluid(root: ET.Element) -> None:
    """Remove ``<hydrodynamics>`` and the fluid plugin blocks (actuator plugins stay)."""
    for link in root.findall("link"):
        for hydro in link.findall("hydrodynamics"):
            link.remove(hydro)
    for gazebo in root.findall("gazebo"):
        for plugin in gazebo.findall("plugin"):
            if (HYDRODYNAMIC_PLUGIN_PATTERN.search(plugin.get("filename", ""))
                    and not is_uuv_actuator_plugin(plugin)):
                gazebo.remove(plugin)
        if len(gazebo) == 0:
            root.remove(gazebo)


def _write_inertial(elem: ET.Element, mass: float, com_L: object, I: np.ndarray) -> None:  # noqa: E741
    for old in elem.findall("inertial"):
        elem.remove(old)
    inertial = ET.Element("inertial")
    elem.insert(0, inertial)
    sub(inertial, "origin", xyz=nums(com_L), rpy="0 0 0")
    sub(inertial, "mass", value=num(mass))
    sub(inertial, "inertia", ixx=num(I[0, 0]), ixy=num(I[0, 1]), ixz=num(I[0, 2]),
         iyy=num(I[1, 1]), iyz=num(I[1, 2]), izz=num(I[2, 2]))


def _inertials(root: ET.Element, uvms: UVMS) -> None:
    """Merged ``<inertial>`` of a link with lumped masses; rotor masses taken out."""
    rotors = rotor_inertials(uvms)
    for elem in root.findall("link"):
        name = elem.get("name", "")
        spec = uvms.description.links[name]
        if name in rotors:
            _write_inertial(elem, *rotors[name])
        elif spec.override is not None and any(load.mass for load in spec.override.lumped):
            _write_inertial(elem, spec.mass, spec.com_L, spec.inertia_L)


def _block_link(plugin: ET.Element, item: ExportedBody) -> None:
    b, T = item.body, T_FLU_FRD
    if b.volume <= 0.0:
        raise ExportModelError(
            f"link '{b.link}': a buoyant volume of 0 (no buoyancy) with added mass or drag "
            "cannot be written: UUV Simulator's <volume> must be > 0, gz-sim's Buoyancy and "
            "MuJoCo take the volume of the collision shapes; not written")
    link = sub(plugin, "link", name=b.link)
    sub(link, "volume", num(b.volume))
    sub(link, "center_of_buoyancy", nums(b.center_of_buoyancy_L))
    model = sub(link, "hydrodynamic_model")
    sub(model, "type", "fossen")
    sub(model, "added_mass", nums(T @ b.added_mass_L @ T))
    sub(model, "linear_damping", nums(-(T @ item.linear_damping_L @ T)))
    sub(model, "quadratic_damping", nums(-item.quadratic_diagonal_L))
    if np.any(b.forward_speed_L):
        sub(model, "linear_damping_forward_speed", nums(-(T @ b.forward_speed_L @ T)))


def uuv_urdf_text(uvms: UVMS, bodies: Sequence[ExportedBody], header: str) -> str:
    """The URDF text of ``uvms`` for UUV Simulator (see the module docstring).

    Args:
        uvms: The model (its source document is the starting point).
        bodies: The exported bodies (:func:`uvms_pin.export.plan.plan_bodies`).
        header: A comment put first (what was exported, from where).

    Raises:
        ExportModelError: for a body UUV Simulator cannot describe.
    """
    before, root = parse_tree(uvms.description.source)
    _strip_fluid(root)
    _inertials(root, uvms)
    write_thrusters(root, uvms)
    gazebo = ET.SubElement(root, "gazebo")
    plugin = sub(gazebo, "plugin", name="uuv_plugin", filename=UUV_PLUGIN_FILENAME)
    sub(plugin, "fluid_density", num(uvms.fluid.rho))
    for item in bodies:
        _block_link(plugin, item)
    ET.indent(gazebo, space="  ", level=1)
    gazebo.tail = "\n"
    comment = "<!--" + header.replace("--", "- -") + "-->"
    return "\n".join(['<?xml version="1.0"?>', comment, *before,
                      ET.tostring(root, encoding="unicode")]) + "\n"
