"""The joints of a URDF: :class:`JointSpec` and :func:`read_joint`.

Each ``<joint>`` is read in urdfdom's grammar: its type (one of
:data:`SUPPORTED_JOINT_TYPES`), its two links, its origin (a second ``<origin>``,
which urdfdom ignores, is read as urdfdom reads it and reported), its axis
(normalized; zero or overlong refused), its ``<limit>`` as urdfdom requires it, its
``<mimic>``, and the children urdfdom converts (``<dynamics>``, ``<safety_controller>``,
``<calibration>``) checked though the dynamics does not use them.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from uvms_pin.readers._urdf_elements import Context as _Context
from uvms_pin.readers._urdf_elements import double as _double
from uvms_pin.readers._urdf_elements import origin as _origin
from uvms_pin.readers._urdf_elements import single as _single
from uvms_pin.readers._urdf_elements import vector as _vector
from uvms_pin.readers.ignored import later_origins

if TYPE_CHECKING:
    from collections.abc import Container

__all__ = ["MAX_AXIS_NORM", "SUPPORTED_JOINT_TYPES", "JointSpec", "read_joint"]

FloatArray = NDArray[np.float64]

SUPPORTED_JOINT_TYPES = ("revolute", "continuous", "prismatic", "fixed")

MAX_AXIS_NORM = 1.0e6
"""Longest joint axis vector accepted before normalization (longer ones overflow)."""

@dataclass(frozen=True)
class JointSpec:
    """One ``<joint>``.

    Attributes:
        name: Joint name.
        type: One of :data:`SUPPORTED_JOINT_TYPES`.
        parent: Parent link name.
        child: Child link name.
        xyz: Origin translation in the parent link frame [m], shape (3,).
        rpy: Origin roll-pitch-yaw [rad], shape (3,).
        axis: Unit joint axis in the joint frame, shape (3,).
        lower: Lower limit [rad or m] (-inf when none).
        upper: Upper limit [rad or m] (+inf when none).
        mimic: ``(leader joint, multiplier, offset)`` of a ``<mimic>`` joint
            (``q = multiplier q_leader + offset``), or None.
    """

    name: str
    type: str
    parent: str
    child: str
    xyz: FloatArray
    rpy: FloatArray
    axis: FloatArray
    lower: float
    upper: float
    mimic: tuple[str, float, float] | None = None


_OPTIONAL_JOINT_NUMBERS = {
    "dynamics": ("damping", "friction"),
    "safety_controller": ("soft_lower_limit", "soft_upper_limit", "k_position", "k_velocity"),
    "calibration": ("rising", "falling"),
}
"""Joint children whose numbers urdfdom converts (a bad one fails the whole file)."""


def _mimic(ctx: _Context, where: str, elem: ET.Element) -> tuple[str, float, float] | None:
    """``(leader, multiplier, offset)`` of a ``<mimic>`` child, or None.

    The dynamics cannot keep the coupling, so a mimic joint is accepted only locked
    with its leader (:func:`resolve_locked_joints` locks both by default).
    """
    mimic = _single(ctx, where, elem, "mimic")
    if mimic is None:
        return None
    leader = mimic.get("joint")
    if not leader:
        raise ctx.error(where, "<mimic> has no joint")
    return (leader, _double(ctx, where, "mimic multiplier", mimic.get("multiplier", "1")),
            _double(ctx, where, "mimic offset", mimic.get("offset", "0")))


def _joint_extras(ctx: _Context, where: str, elem: ET.Element) -> None:
    """Check the joint children the dynamics does not use, as urdfdom does."""
    for tag, keys in _OPTIONAL_JOINT_NUMBERS.items():
        child = _single(ctx, where, elem, tag)
        if child is None:
            continue
        for key in keys:
            if child.get(key) is not None:
                _double(ctx, where, f"{tag} {key}", child.get(key))
        if tag == "dynamics" and child.get("damping") is None and child.get("friction") is None:
            raise ctx.error(where, "<dynamics> has neither damping nor friction")
        if tag == "safety_controller" and child.get("k_velocity") is None:
            raise ctx.error(where, "<safety_controller> has no k_velocity")


def read_joint(ctx: _Context, elem: ET.Element, links: Container[str]) -> JointSpec:
    """One ``<joint>``, checked; ``links`` are the names of the links defined."""
    name = elem.get("name")
    if not name:
        raise ctx.error("<joint>", "a joint has no name")
    where = f"joint '{name}'"
    kind = elem.get("type")
    if kind not in SUPPORTED_JOINT_TYPES:
        raise ctx.error(
            where, f"unknown or unsupported joint type {kind!r}; supported: {SUPPORTED_JOINT_TYPES}"
        )
    ends = {}
    for tag in ("parent", "child"):
        e = _single(ctx, where, elem, tag)
        link = e.get("link") if e is not None else None
        if link is None:
            raise ctx.error(where, f"<{tag} link=...> is missing")
        if link not in links:
            raise ctx.error(where, f"{tag} link '{link}' is not defined")
        ends[tag] = link
    origins = elem.findall("origin")  # urdfdom reads the first; later ones are reported
    ctx.ignored.extend(later_origins(origins, where, ctx.label))
    xyz, rpy = _origin(ctx, where, origins[0] if origins else None)
    axis_elem = _single(ctx, where, elem, "axis")
    axis = _vector(ctx, where, "axis", axis_elem.get("xyz")) if axis_elem is not None else (
        np.array([1.0, 0.0, 0.0]))
    lower, upper = -math.inf, math.inf
    if kind != "fixed":
        largest = float(np.max(np.abs(axis)))
        norm = largest * float(np.linalg.norm(axis / largest)) if largest > 0.0 else 0.0
        if not norm >= 1e-9:
            raise ctx.error(where, f"axis must be non-zero, got {axis.tolist()}")
        if not norm <= MAX_AXIS_NORM:  # its normalization would overflow in Pinocchio
            raise ctx.error(where, f"axis {axis.tolist()} is longer than the limit of "
                                   f"{MAX_AXIS_NORM:g}")
        axis = axis / norm
    limit = _single(ctx, where, elem, "limit")
    if limit is None and kind == "revolute" and ctx.continuous_unlimited:
        _joint_extras(ctx, where, elem)
        return JointSpec(name, "continuous", ends["parent"], ends["child"], xyz, rpy, axis,
                         -math.inf, math.inf, _mimic(ctx, where, elem))
    if limit is None and kind in ("revolute", "prismatic"):
        hint = ("; pass --continuous-unlimited (continuous_unlimited=True) to read a "
                "revolute joint without <limit> as continuous" if kind == "revolute" else "")
        raise ctx.error(where, f"a {kind} joint needs a <limit> (urdfdom, Pinocchio's "
                               f"parser, refuses it without){hint}")
    if limit is not None:
        # urdfdom reads lower and upper (default 0) and requires effort and velocity
        # on every joint that has a <limit>, whatever its type
        limits = {key: _double(ctx, where, f"limit {key}", limit.get(key, default))
                  for key, default in (("lower", "0"), ("upper", "0"), ("effort", None),
                                       ("velocity", None))}
        for key in ("effort", "velocity"):
            if limits[key] < 0.0:  # Pinocchio refuses a negative bound
                raise ctx.error(where, f"limit {key} must be >= 0, got {limits[key]:g}")
        if kind in ("revolute", "prismatic"):
            lower, upper = limits["lower"], limits["upper"]
            if lower > upper:
                raise ctx.error(where, f"limit lower {lower:g} > upper {upper:g}")
    _joint_extras(ctx, where, elem)
    return JointSpec(name, kind, ends["parent"], ends["child"], xyz, rpy, axis, lower, upper,
                     _mimic(ctx, where, elem))
