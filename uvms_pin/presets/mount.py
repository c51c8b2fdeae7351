"""Mount an arm's URDF on a vehicle's URDF: one fixed joint, one new URDF text.

:func:`mount` joins the two documents as they are:

* a ``world`` root of the arm (a link with nothing in it whose one fixed joint
  carries the arm's base, as ROS descriptions write it) is dropped, so the arm's
  base hangs on the vehicle;
* arm names (links, joints, top-level materials) that clash with the vehicle's are
  renamed ``arm_<name>`` (again until unique), and every reference to them (joint
  parent/child, mimic, transmission, gazebo reference, visual material) follows;
* a fixed joint ``<arm base>_mount`` places the arm's base in the vehicle's root
  link (or ``parent_link``) at ``at = (x, y, z, roll, pitch, yaw)`` [m, rad];
* mesh paths stay reachable: ``package://`` paths are kept (they resolve through
  the package roots); relative paths are rewritten relative to the folder of the
  output file (``output_dir``, default the current folder); meshes that would lie
  outside it then need ``--package-path``/``package_paths`` for the arm's folder.

The vehicle may be a URDF file or :data:`BUNDLED_VEHICLES` by name (``"paper"``:
the bundled UVMS's vehicle link, the paper's 0.7 x 0.5 x 0.5 m, 70 kg box).
"""

from __future__ import annotations

import copy
import os
import xml.etree.ElementTree as ET
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from uvms_pin.errors import URDFStructureError
from uvms_pin.readers import (
    URDFSource,
    bundled_urdf_path,
    parse_description,
    parse_urdf_text,
    read_urdf,
)

__all__ = ["BUNDLED_VEHICLES", "mount", "vehicle_source"]

BUNDLED_VEHICLES = ("paper",)
"""Vehicles usable by name: ``"paper"``, the root link of the bundled paper UVMS."""

_RENAME_PREFIX = "arm_"


def vehicle_source(vehicle: str | Path) -> URDFSource:
    """The vehicle's URDF: a file, or a bundled vehicle by name (:data:`BUNDLED_VEHICLES`).

    Raises:
        URDFError: for a missing, unsafe or invalid file.
    """
    if str(vehicle) in BUNDLED_VEHICLES:
        full = read_urdf(bundled_urdf_path())
        root = full.root
        joints = root.findall("joint")
        children = {j.find("child").get("link") for j in joints}  # type: ignore[union-attr]
        base = next(link for link in root.findall("link") if link.get("name") not in children)
        robot = ET.Element("robot", name=f"{vehicle}_vehicle")
        used = {m.get("name") for m in base.iter("material")}
        for material in root.findall("material"):
            if material.get("name") in used:
                robot.append(copy.deepcopy(material))
        robot.append(copy.deepcopy(base))
        return parse_urdf_text(ET.tostring(robot, encoding="unicode"), full.path)
    return read_urdf(vehicle)


def _root_link(source: URDFSource) -> str:
    children = set()
    for joint in source.root.findall("joint"):
        child = joint.find("child")
        if child is not None and child.get("link"):
            children.add(child.get("link"))
    roots = [link.get("name") for link in source.root.findall("link")
             if link.get("name") not in children]
    if len(roots) != 1:
        raise URDFStructureError(f"must have exactly one root link to be mounted, found {roots}",
                                 path=source.label)
    return str(roots[0])


def _is_empty_world(link: ET.Element) -> bool:
    return all(link.find(tag) is None for tag in ("inertial", "collision", "visual"))


def _drop_world_root(root: ET.Element, label: str) -> None:
    """Remove an empty root link with one fixed joint to the arm's base (in place)."""
    src = parse_urdf_text(ET.tostring(root, encoding="unicode"))
    name = _root_link(src)
    link = next(e for e in root.findall("link") if e.get("name") == name)
    out = [j for j in root.findall("joint")
           if (p := j.find("parent")) is not None and p.get("link") == name]
    if not (_is_empty_world(link) and len(out) == 1 and out[0].get("type") == "fixed"):
        return
    origin = out[0].find("origin")
    if origin is not None:
        xyz = [float(x) for x in origin.get("xyz", "0 0 0").split()]
        rpy = [float(x) for x in origin.get("rpy", "0 0 0").split()]
        if np.any(np.abs(xyz + rpy) > 0.0):
            raise URDFStructureError(
                f"its root link '{name}' carries the arm through a fixed joint with a "
                f"non-zero origin (xyz {xyz}, rpy {rpy}); remove it or mount at that pose",
                path=label)
    root.remove(link)
    root.remove(out[0])


def _rename_map(arm: ET.Element, vehicle: ET.Element) -> dict[str, dict[str, str]]:
    taken = {tag: {e.get("name") for e in vehicle.findall(tag)}
             for tag in ("link", "joint", "material")}
    mapping: dict[str, dict[str, str]] = {}
    for tag in ("link", "joint", "material"):
        own = {e.get("name") for e in arm.findall(tag)}
        used = taken[tag] | own
        mapping[tag] = {}
        for name in [e.get("name") for e in arm.findall(tag)]:
            if name in taken[tag]:
                new = _RENAME_PREFIX + str(name)
                while new in used:
                    new = _RENAME_PREFIX + new
                used.add(new)
                mapping[tag][str(name)] = new
    return mapping


def _apply_renames(arm: ET.Element, mapping: dict[str, dict[str, str]]) -> None:
    links, joints, materials = mapping["link"], mapping["joint"], mapping["material"]
    for elem in arm.iter():
        tag = elem.tag
        if tag == "link" and elem.get("name") in links:
            elem.set("name", links[elem.get("name")])  # type: ignore[index]
        elif tag in ("parent", "child") and elem.get("link") in links:
            elem.set("link", links[elem.get("link")])  # type: ignore[index]
        elif tag == "joint" and elem.get("name") in joints:
            elem.set("name", joints[elem.get("name")])  # type: ignore[index]
        elif tag == "mimic" and elem.get("joint") in joints:
            elem.set("joint", joints[elem.get("joint")])  # type: ignore[index]
        elif tag == "gazebo" and elem.get("reference") in links:
            elem.set("reference", links[elem.get("reference")])  # type: ignore[index]
        elif tag == "material" and elem.get("name") in materials:
            elem.set("name", materials[elem.get("name")])  # type: ignore[index]


def _rewrite_meshes(arm: ET.Element, arm_dir: Path | None, output_dir: Path) -> None:
    for mesh in arm.iter("mesh"):
        filename = mesh.get("filename", "")
        if not filename or filename.startswith(("package://", "file://")):
            continue
        path = Path(filename)
        if not path.is_absolute() and arm_dir is not None:
            path = arm_dir / path
        mesh.set("filename", os.path.relpath(path.resolve(), output_dir.resolve()))


def mount(
    arm: str | Path,
    *,
    on: str | Path = "paper",
    at: Sequence[float] = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
    parent_link: str | None = None,
    output_dir: str | Path | None = None,
) -> str:
    """URDF text of ``arm`` mounted on the vehicle ``on`` by one fixed joint.

    Args:
        arm: The arm's URDF file.
        on: The vehicle's URDF file, or a name of :data:`BUNDLED_VEHICLES`.
        at: Pose of the arm's base in the parent link, ``(x, y, z, roll, pitch,
            yaw)`` [m, rad] (URDF origin convention).
        parent_link: Vehicle link the arm hangs on; default its root link.
        output_dir: Folder the text will be written to (relative mesh paths are
            made relative to it); default the current folder.

    Returns:
        The combined URDF text.

    Raises:
        URDFError: for an unreadable or invalid file (each is checked as a
            description: its numbers, tree and meshes), a bad pose, an unknown parent
            link, or an arm whose root cannot be mounted.
    """
    pose = np.array(at, dtype=np.float64).reshape(-1) if len(at) else np.zeros(0)
    if pose.size != 6 or not np.all(np.isfinite(pose)):
        raise URDFStructureError(f"--at must be 6 finite numbers x y z roll pitch yaw, "
                                 f"got {list(at)}")
    arm_src = read_urdf(arm)
    veh_src = vehicle_source(on)
    for source in (arm_src, veh_src):  # each a valid description (numbers, tree, meshes)
        parse_description(source)
    vehicle = copy.deepcopy(veh_src.root)
    arm_root = copy.deepcopy(arm_src.root)
    _drop_world_root(arm_root, arm_src.label)
    parent = parent_link or _root_link(veh_src)
    if parent not in {e.get("name") for e in vehicle.findall("link")}:
        raise URDFStructureError(f"the vehicle has no link '{parent}'", path=veh_src.label)
    mapping = _rename_map(arm_root, vehicle)
    _apply_renames(arm_root, mapping)
    arm_dir = arm_src.path.resolve().parent if arm_src.path is not None else None
    _rewrite_meshes(arm_root, arm_dir, Path(output_dir) if output_dir else Path())
    base = _root_link(parse_urdf_text(ET.tostring(arm_root, encoding="unicode")))
    vehicle.set("name", f"{vehicle.get('name', 'vehicle')}_{arm_root.get('name', 'arm')}")
    vehicle.append(ET.Comment(f" mounted by uvms-pin: {arm_src.label} on {veh_src.label} "))
    for child in arm_root:
        vehicle.append(child)
    joint_names = {e.get("name") for e in vehicle.findall("joint")}
    name = f"{base}_mount"
    while name in joint_names:
        name = _RENAME_PREFIX + name
    joint = ET.SubElement(vehicle, "joint", name=name, type="fixed")
    ET.SubElement(joint, "parent", link=parent)
    ET.SubElement(joint, "child", link=base)
    ET.SubElement(joint, "origin", xyz=" ".join(repr(float(x)) for x in pose[:3]),
                  rpy=" ".join(repr(float(x)) for x in pose[3:]))
    ET.indent(vehicle)
    return '<?xml version="1.0"?>\n' + ET.tostring(vehicle, encoding="unicode") + "\n"
