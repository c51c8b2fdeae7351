"""Build the floating-base Pinocchio model of a checked URDF.

The root link hangs on a ``JointModelFreeFlyer`` (q: position, quaternion x y z
w; v: body-frame twist, linear first: the paper's generalized speeds, eq. 40.1).
Fixed joints are lumped by Pinocchio's parser (each becomes a frame and its
link's inertia joins the parent body). Continuous joints are passed to Pinocchio
as revolute joints with unbounded limits, so every actuated joint has one
coordinate in q. Locked joints (by default the claw of the bundled model) are
removed with ``pinocchio.buildReducedModel`` at a given position. The result is
checked against the description (:mod:`uvms_pin.model.consistency`).
"""

from __future__ import annotations

import copy
import xml.etree.ElementTree as ET
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from uvms_pin.errors import URDFStructureError
from uvms_pin.model.consistency import UNBOUNDED, check_pinocchio_model
from uvms_pin.readers import URDFDescription

__all__ = ["ROOT_JOINT_NAME", "PinocchioBuild", "build_pinocchio_model"]

ROOT_JOINT_NAME = "root_joint"


@dataclass(frozen=True)
class PinocchioBuild:
    """The Pinocchio model and what it was built from.

    Attributes:
        model: Floating-base model, after locking joints.
        full_model: The model before locking.
        locked_joints: Names of the locked joints and their positions [rad or m].
    """

    model: pin.Model
    full_model: pin.Model
    locked_joints: dict[str, float]


def _write_lumped_inertials(root: ET.Element, desc: URDFDescription) -> None:
    """Replace the ``<inertial>`` of links with lumped loads by the merged one.

    The merged mass, center of mass and inertia (link plus its lumped point
    masses, :func:`hydrodynamics.merge_lumped_inertia`) are those of
    :class:`uvms_pin.readers.LinkSpec`, so Pinocchio sees the lumped masses.
    """
    for elem in root.findall("link"):
        spec = desc.links.get(elem.get("name", ""))
        if spec is None or spec.override is None or not spec.override.lumped:
            continue
        if not any(load.mass > 0.0 for load in spec.override.lumped):
            continue
        for old in elem.findall("inertial"):
            elem.remove(old)
        inertial = ET.SubElement(elem, "inertial")
        ET.SubElement(inertial, "origin", xyz=" ".join(repr(float(x)) for x in spec.com_L),
                      rpy="0 0 0")
        ET.SubElement(inertial, "mass", value=repr(float(spec.mass)))
        inertia = spec.inertia_L
        ET.SubElement(inertial, "inertia",
                      **{key: repr(float(inertia[i, j])) for key, (i, j) in (
                          ("ixx", (0, 0)), ("ixy", (0, 1)), ("ixz", (0, 2)),
                          ("iyy", (1, 1)), ("iyz", (1, 2)), ("izz", (2, 2)))})


def _pinocchio_text(desc: URDFDescription) -> str:
    root = copy.deepcopy(desc.source.root)
    _write_lumped_inertials(root, desc)
    for joint in root.findall("joint"):
        spec = desc.joints.get(joint.get("name", ""))
        # continuous in the file, or a revolute joint without <limit> read as continuous
        if joint.get("type") == "continuous" or (spec is not None and spec.type == "continuous"):
            joint.set("type", "revolute")
            limit = joint.find("limit")
            if limit is None:
                limit = ET.SubElement(joint, "limit", effort="0", velocity="0")
            limit.set("lower", repr(-UNBOUNDED))
            limit.set("upper", repr(UNBOUNDED))
    return ET.tostring(root, encoding="unicode")


def build_pinocchio_model(
    desc: URDFDescription,
    *,
    gravity: float,
    locked_joints: Mapping[str, float],
) -> PinocchioBuild:
    """Build the model.

    Args:
        desc: The validated URDF.
        gravity: Gravity magnitude [m/s^2]; the model's gravity is (0, 0, -g) in W.
        locked_joints: Joints to lock and their positions [rad or m], as returned by
            :func:`uvms_pin.readers.resolve_locked_joints`.

    Raises:
        URDFStructureError: when Pinocchio refuses the file, or when the model it
            builds differs from the description (:mod:`uvms_pin.model.consistency`).
    """
    label = desc.source.label
    try:
        full = pin.buildModelFromXML(
            _pinocchio_text(desc), pin.JointModelFreeFlyer(), ROOT_JOINT_NAME
        )
    except (RuntimeError, ValueError) as exc:
        raise URDFStructureError(f"Pinocchio cannot build the model: {exc}", path=label) from exc
    full.gravity = pin.Motion(np.array([0.0, 0.0, -gravity]), np.zeros(3))
    q_ref = pin.neutral(full)
    ids = []
    for name, value in locked_joints.items():
        jid = full.getJointId(name)
        q_ref[full.joints[jid].idx_q] = value
        ids.append(jid)
    model = pin.buildReducedModel(full, ids, q_ref) if ids else full.copy()
    model.gravity = full.gravity
    check_pinocchio_model(desc, model, locked_joints)
    return PinocchioBuild(model=model, full_model=full, locked_joints=dict(locked_joints))
