"""The Pinocchio model checked against the description: one source of truth.

urdfdom (Pinocchio's parser) does not always fail on what it cannot read: it logs
to stderr and drops the element, so a link can reach Pinocchio with mass 0 while
:mod:`uvms_pin.readers`, ``uvms info``, the hydrodynamics and the Kane path use the
file's values. After the model is built, :func:`check_pinocchio_model` recomputes
from the description what Pinocchio must hold and refuses any difference beyond
round-off with a :class:`uvms_pin.errors.URDFStructureError` naming the joint or
link and both values:

* the joints: one Pinocchio joint per movable, unlocked joint of the file, with
  the right parent joint, placement (the joint's origin composed with every fixed
  or locked joint between it and its parent body), motion axis (revolute: the
  angular part of the motion subspace, prismatic: the linear part) and position
  limits (continuous joints: the unbounded limits of
  :mod:`uvms_pin.model.pinocchio_model`);
* the bodies: each joint's mass, center of mass and rotational inertia about the
  center of mass, the sum (``m = sum m_i``, ``c = sum m_i c_i / m``,
  ``I_c = sum R_i I_i R_i^T + m_i (|d_i|^2 E - d_i d_i^T)`` with ``d_i = c_i - c``,
  the parallel-axis theorem) of the links lumped into it through fixed or locked
  joints, in the joint frame;
* the frames: each link's BODY frame on the right joint at the right placement
  (the hydrodynamics is evaluated in these frames).

Round-off: a quantity is compared with a tolerance of :data:`RTOL` times the sum
of the sizes of its contributions (e.g. ``sum m_i |c_i|`` for the first moment
``m c``), so a value that Pinocchio rounded differently passes and a dropped or
different element does not.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from uvms_pin.errors import URDFStructureError
from uvms_pin.readers import URDFDescription, rpy_to_matrix

__all__ = ["RTOL", "ExpectedBody", "ExpectedJoint", "expected_bodies", "check_pinocchio_model"]

FloatArray = NDArray[np.float64]

RTOL = 1.0e-9
"""Relative agreement asked of Pinocchio's values (round-off of the lumping)."""

ROOT_JOINT = "root_joint"
UNBOUNDED = 1.0e10
"""Limits Pinocchio is given for a continuous joint (see pinocchio_model)."""


@dataclass(frozen=True)
class ExpectedJoint:
    """What a Pinocchio joint must be, from the description.

    Attributes:
        name: Joint name (``root_joint`` for the free flyer).
        parent: Name of the parent Pinocchio joint (None for the free flyer).
        type: URDF type ('revolute', 'continuous', 'prismatic'; 'floating' for the root).
        R_PJ: Orientation of the joint frame in the parent joint frame, shape (3, 3).
        p_PJ: Origin of the joint frame in the parent joint frame [m], shape (3,).
        p_scale: Sum of the lengths composed into ``p_PJ`` [m] (round-off scale).
        axis_J: Unit axis in the joint frame, shape (3,).
        lower: Lower position limit [rad or m] as Pinocchio must hold it.
        upper: Upper position limit [rad or m] as Pinocchio must hold it.
    """

    name: str
    parent: str | None
    type: str
    R_PJ: FloatArray
    p_PJ: FloatArray
    p_scale: float
    axis_J: FloatArray
    lower: float
    upper: float


@dataclass(frozen=True)
class ExpectedBody:
    """The rigid body a Pinocchio joint must carry: its lumped links.

    Attributes:
        joint: Name of the joint that moves it.
        links: The links lumped into it.
        mass: Total mass [kg].
        first_moment: ``sum m_i c_i`` in the joint frame [kg m], shape (3,).
        first_moment_scale: ``sum m_i |c_i|`` [kg m] (round-off scale).
        inertia_c: Rotational inertia about the center of mass, joint axes
            [kg m^2], shape (3, 3).
        inertia_scale: ``sum (|I_i| + m_i |c_i|^2)`` [kg m^2] (round-off scale).
    """

    joint: str
    links: tuple[str, ...]
    mass: float
    first_moment: FloatArray
    first_moment_scale: float
    inertia_c: FloatArray
    inertia_scale: float

    @property
    def com(self) -> FloatArray:
        """Center of mass in the joint frame [m] (0 for a massless body), shape (3,)."""
        return self.first_moment / self.mass if self.mass > 0.0 else np.zeros(3)


@dataclass(frozen=True)
class _Placed:
    """A link placed in its body's joint frame."""

    body: str
    R_BL: FloatArray
    p_BL: FloatArray
    p_scale: float


def _axis_angle(axis: FloatArray, angle: float) -> FloatArray:
    """Rodrigues' rotation about a unit axis by an angle [rad], shape (3, 3)."""
    k = np.array([[0.0, -axis[2], axis[1]], [axis[2], 0.0, -axis[0]], [-axis[1], axis[0], 0.0]])
    return np.eye(3) + math.sin(angle) * k + (1.0 - math.cos(angle)) * (k @ k)


def expected_bodies(
    desc: URDFDescription, locked_joints: Mapping[str, float]
) -> tuple[dict[str, ExpectedJoint], dict[str, ExpectedBody], dict[str, _Placed]]:
    """The joints, bodies and link placements Pinocchio must build from ``desc``.

    Args:
        desc: The validated URDF.
        locked_joints: Locked joints and their positions [rad or m].

    Returns:
        Joints by name, bodies by joint name, and each link's placement in its body.
    """
    children: dict[str, list[str]] = {}
    for joint in desc.joints.values():
        children.setdefault(joint.parent, []).append(joint.name)
    placed = {desc.root_link: _Placed(ROOT_JOINT, np.eye(3), np.zeros(3), 0.0)}
    joints = {ROOT_JOINT: ExpectedJoint(ROOT_JOINT, None, "floating", np.eye(3), np.zeros(3),
                                        0.0, np.zeros(3), -math.inf, math.inf)}
    stack = [desc.root_link]
    while stack:
        parent = stack.pop()
        where = placed[parent]
        for name in children.get(parent, []):
            j = desc.joints[name]
            R_PJ = where.R_BL @ rpy_to_matrix(j.rpy)
            p_PJ = where.p_BL + where.R_BL @ j.xyz
            p_scale = where.p_scale + float(np.linalg.norm(j.xyz))
            if j.type == "fixed" or name in locked_joints:
                if name in locked_joints:
                    q = locked_joints[name]
                    if j.type == "prismatic":
                        p_PJ = p_PJ + R_PJ @ j.axis * q
                        p_scale += abs(q)
                    else:
                        R_PJ = R_PJ @ _axis_angle(j.axis, q)
                placed[j.child] = _Placed(where.body, R_PJ, p_PJ, p_scale)
            else:
                if j.type == "continuous":
                    lower, upper = -UNBOUNDED, UNBOUNDED
                else:
                    lower, upper = j.lower, j.upper
                joints[name] = ExpectedJoint(name, where.body, j.type, R_PJ, p_PJ, p_scale,
                                             j.axis, lower, upper)
                placed[j.child] = _Placed(name, np.eye(3), np.zeros(3), 0.0)
            stack.append(j.child)
    bodies: dict[str, ExpectedBody] = {}
    for body in joints:
        members = [(n, p) for n, p in placed.items() if p.body == body]
        links = [desc.links[n] for n, _ in members]
        masses = np.array([link.mass for link in links])
        coms = np.array([p.R_BL @ link.com_L + p.p_BL for link, (_, p) in zip(links, members)])
        mass = float(masses.sum())
        first = masses @ coms
        center = first / mass if mass > 0.0 else np.zeros(3)
        inertia = np.zeros((3, 3))
        scale = 0.0
        for link, (_, p), m_i, c_i in zip(links, members, masses, coms):
            d = c_i - center
            inertia += p.R_BL @ link.inertia_L @ p.R_BL.T + m_i * (d @ d * np.eye(3)
                                                                   - np.outer(d, d))
            scale += float(np.linalg.norm(link.inertia_L, 2)) + m_i * float(c_i @ c_i)
        bodies[body] = ExpectedBody(
            body, tuple(n for n, _ in members), mass, first,
            float(masses @ np.linalg.norm(coms, axis=1)) if len(links) else 0.0,
            inertia, scale,
        )
    return joints, bodies, placed


def _fmt(x: FloatArray | float) -> str:
    return np.array2string(np.asarray(x, dtype=np.float64), precision=6, separator=", ")


def _differs(a: FloatArray | float, b: FloatArray | float, scale: float) -> bool:
    diff = float(np.max(np.abs(np.asarray(a, dtype=np.float64) - np.asarray(b, dtype=np.float64))))
    return not diff <= RTOL * scale + 1e-300


def check_pinocchio_model(
    desc: URDFDescription, model: pin.Model, locked_joints: Mapping[str, float]
) -> None:
    """Refuse a Pinocchio model that differs from the description.

    Args:
        desc: The validated URDF.
        model: The floating-base model built from it (after locking joints).
        locked_joints: The locked joints and their positions [rad or m].

    Raises:
        URDFStructureError: naming the joint or link, the quantity and both values.
    """
    label = desc.source.label
    joints, bodies, placed = expected_bodies(desc, locked_joints)

    def fail(element: str, what: str, pin_value: object, file_value: object) -> None:
        raise URDFStructureError(
            f"Pinocchio's model differs from the file: {what} is {pin_value} in Pinocchio, "
            f"{file_value} from the file (urdfdom may have dropped or misread an element; "
            "see the messages it printed)",
            path=label, element=element,
        )

    names = [str(n) for n in model.names][1:]
    if sorted(names) != sorted(joints):
        fail("<robot>", "the set of joints", sorted(names), sorted(joints))
    data = model.createData()
    q0 = pin.neutral(model)
    pin.computeJointJacobians(model, data, q0)
    for jid in range(1, model.njoints):
        name = str(model.names[jid])
        expected = joints[name]
        element = f"joint '{name}'"
        parent = str(model.names[model.parents[jid]]) if model.parents[jid] > 0 else None
        if parent != expected.parent:
            fail(element, "the parent joint", parent, expected.parent)
        placement = model.jointPlacements[jid]
        if _differs(placement.rotation, expected.R_PJ, 1.0):
            fail(element, "the origin rotation", _fmt(placement.rotation), _fmt(expected.R_PJ))
        if _differs(placement.translation, expected.p_PJ, expected.p_scale):
            fail(element, "the origin xyz [m]", _fmt(placement.translation), _fmt(expected.p_PJ))
        if expected.type != "floating":
            S = pin.getJointJacobian(model, data, jid, pin.LOCAL)[:, model.joints[jid].idx_v]
            axis = S[3:] if expected.type in ("revolute", "continuous") else S[:3]
            other = S[:3] if expected.type in ("revolute", "continuous") else S[3:]
            if _differs(axis, expected.axis_J, 1.0) or _differs(other, np.zeros(3), 1.0):
                fail(element, f"the {expected.type} motion [v; w]", _fmt(S),
                     f"axis {_fmt(expected.axis_J)}")
            iq = model.joints[jid].idx_q
            limits = (float(model.lowerPositionLimit[iq]), float(model.upperPositionLimit[iq]))
            if limits != (expected.lower, expected.upper):
                fail(element, "the position limits", limits, (expected.lower, expected.upper))
        body = bodies[name]
        inertia = model.inertias[jid]
        where = f"{element} (links {', '.join(body.links) or 'none'})"
        mass_scale = float(sum(desc.links[n].mass for n in body.links))
        if _differs(inertia.mass, body.mass, mass_scale):
            fail(where, "the mass [kg]", f"{inertia.mass:.17g}", f"{body.mass:.17g}")
        if _differs(inertia.mass * inertia.lever, body.first_moment, body.first_moment_scale):
            fail(where, "the center of mass [m]", _fmt(inertia.lever), _fmt(body.com))
        if _differs(inertia.inertia, body.inertia_c, body.inertia_scale):
            fail(where, "the rotational inertia [kg m^2]", _fmt(inertia.inertia),
                 _fmt(body.inertia_c))
    for link, where in placed.items():
        element = f"link '{link}'"
        fid = model.getFrameId(link, pin.FrameType.BODY)
        if fid >= model.nframes:
            fail(element, "the link frame", "missing", f"on joint '{where.body}'")
        frame = model.frames[fid]
        parent = str(model.names[frame.parentJoint])
        if parent != where.body:
            fail(element, "the joint that moves the link", parent, where.body)
        if _differs(frame.placement.rotation, where.R_BL, 1.0) or _differs(
            frame.placement.translation, where.p_BL, where.p_scale
        ):
            fail(element, "the link frame placement",
                 f"{_fmt(frame.placement.rotation)} {_fmt(frame.placement.translation)}",
                 f"{_fmt(where.R_BL)} {_fmt(where.p_BL)}")
