"""The arrays a compiled ``Core`` is built from, packed by the core's own field names.

The layout is defined once, in C++ (``native/src/layout.hpp``): each row kind (a
placement, an inertia, a joint's fluid constants, a strip, a line, a damping law) is a
list of named fields, exported as ``_core.LAYOUT`` (``{kind: {"fields": {name:
(offset, width)}, "width": w}}``); :func:`pack_model` and :func:`pack_fluid` write the
rows by those names and ``native/src/core_build.hpp`` reads them back by the same
names.

The fluid's constants are folded into the joint frames J of the compiled recursions
(``native/src/recursions.hpp``), which work joint by joint. Every hydrodynamic law is
a wrench on a link that depends only on the link's pose and twist, so the links lumped
on one joint (a fixed joint, a frame) fold into that joint's frame exactly, once per
model:

* added mass (eq. 40.2): ``M_A,J = X^T M_A,L X`` with ``X`` the motion transform
  from J to L coordinates, summed over the joint's links (the kinetic energy
  ``1/2 nu_L^T M_A,L nu_L`` with ``nu_L = X nu_J``);
* buoyancy and gravity (eq. 40.9): ``rho g V`` and its first moment
  ``rho g V c_B`` (in J), ``g m`` and ``g m c_G``: the wrench of parallel vertical
  forces is that of their sum at the weighted center;
* strips (eqs. 40.3-40.8): each strip's point ``r_J = R r_L + p`` and direction
  ``e_J = R e_L`` (the strip law depends on the point's velocity and the
  direction, both frame-invariant vectors). The reference scales a strip's force
  by its factor ``s`` but not its moment about the link origin (``r_L x d``), so
  about J the moment is ``R (r_L x d_L) + p x (s d_J) = r_m x d_J`` with the moment
  arm ``r_m = r_J + (s - 1) p``, stored next to ``r_J``;
* closed-form lines (:mod:`hydrodynamics.line_drag`): ``n``, ``c x n``, ``a x n``
  in J, and for the moment (scaled force, unscaled moment, as for the strips)
  ``c x n + (s - 1) p x n``;
* the damping law (:mod:`hydrodynamics.damping`): ``|nu_r| nu_r`` is taken per
  component in the link axes, which no change of frame preserves, so it stays in
  the link frame with the link's placement in J.

``(R, p)`` is the link frame's placement in its joint frame (the Pinocchio
frame's ``placement``). The core is checked against the numpy reference term by
term (``tests/dynamics/test_compiled_vs_reference.py``), which is where a folding error shows.
"""

from __future__ import annotations

from dataclasses import dataclass, fields
from typing import TYPE_CHECKING, Any

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from uvms_pin.errors import URDFStructureError
from uvms_pin.native._compiled import core_module

if TYPE_CHECKING:
    from hydrodynamics import Fluid
    from uvms_pin.dynamics.body_arrays import BodyArrays
    from uvms_pin.dynamics.options import HydroOptions

__all__ = ["LAYOUT", "JOINT_TYPES", "FluidArrays", "ModelArrays", "pack_fluid", "pack_model"]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]

LAYOUT: dict[str, dict[str, Any]] = core_module.LAYOUT
"""The core's row kinds: ``{kind: {"fields": {name: (offset, width)}, "width": w}}``."""

JOINT_TYPES: dict[str, int] = {t.name: int(t) for t in core_module.JointType}
"""Pinocchio joint types (``shortname()``) the core supports, with their codes."""


def _rows(kind: str, n: int, **columns: Any) -> FloatArray:
    """``n`` rows of ``kind`` with each named field set from ``columns`` (n, width)."""
    spec = LAYOUT[kind]
    if set(columns) != set(spec["fields"]):
        raise ValueError(f"internal: {kind} rows need {sorted(spec['fields'])}, "
                         f"got {sorted(columns)}")
    rows = np.zeros((n, spec["width"]))
    for name, values in columns.items():
        offset, width = spec["fields"][name]
        rows[:, offset:offset + width] = np.asarray(values, dtype=np.float64).reshape(n, width)
    return rows


@dataclass(frozen=True)
class ModelArrays:
    """The rigid model as the core rebuilds it, per joint (row 0, the universe, unused).

    Attributes:
        parents: Parent joint of each joint, (nj,).
        joint_types: :data:`JOINT_TYPES` code of each joint, (nj,).
        axes: Axis of the unaligned joints, (nj, 3).
        placements: Joint placements in their parents (``placement`` rows: rotation
            row-major, translation [m]), (nj, 12).
        inertias: Lumped inertias (``inertia`` rows: mass [kg], center [m], Ixx Ixy
            Ixz Iyy Iyz Izz about the center [kg m^2]), (nj, 10).
        armature: Rotor inertia per velocity coordinate, (nv,).
    """

    parents: IntArray
    joint_types: IntArray
    axes: FloatArray
    placements: FloatArray
    inertias: FloatArray
    armature: FloatArray


@dataclass(frozen=True)
class FluidArrays:
    """The fluid's constants the core reads, per joint frame J (row 0 unused).

    Attributes:
        added_mass, drag, buoyancy, gravity: Which terms are on.
        current_W: Current in W [m/s] (zeros when off), (3,).
        joint_fluid: ``joint_fluid`` rows: ``M_A,J`` (36) [kg, kg m, kg m^2], ``rho g
            V`` [N], ``rho g V c_B`` [N m], ``g m`` [N], ``g m c_G`` [N m], (nj, 44).
        strip_start: Strips of joint j are rows ``strip_start[j]:strip_start[j+1]``.
        strips: ``strip`` rows: point (3) [m], direction (3), moment arm (3) [m],
            alpha, beta, coef [kg/m^2], force scale, (N, 13).
        line_start: Lines of joint j are rows ``line_start[j]:line_start[j+1]``.
        lines: ``line`` rows: ``n`` (3), ``c x n`` (3) [m], ``a x n`` (3) [m], the
            moment's ``c x n + (s - 1) p x n`` (3) [m], ``h`` [m], ``k`` [kg/m^2],
            force scale ``s``, (N_s, 15).
        damping_joint: Joint of each damping law, (N_d,).
        damping: ``damping`` rows: the link frame in the joint frame (rotation
            row-major, translation [m]), D_L, Q, D_LFS (6x6 row-major each), (N_d, 120).
    """

    added_mass: bool
    drag: bool
    buoyancy: bool
    gravity: bool
    current_W: FloatArray
    joint_fluid: FloatArray
    strip_start: IntArray
    strips: FloatArray
    line_start: IntArray
    lines: FloatArray
    damping_joint: IntArray
    damping: FloatArray


def as_arguments(arrays: ModelArrays | FluidArrays) -> dict[str, Any]:
    """The fields of ``arrays`` by name: the core's keyword arguments."""
    return {f.name: getattr(arrays, f.name) for f in fields(arrays)}


def pack_model(model: pin.Model) -> ModelArrays:
    """The rigid model's arrays (joints, placements, lumped inertias, armature).

    Raises:
        URDFStructureError: for a joint type the core does not support, or a free
            flyer that is not the root.
    """
    nj = model.njoints
    types = np.zeros(nj, dtype=np.int64)
    axes = np.zeros((nj, 3))
    X = [model.jointPlacements[j] for j in range(nj)]
    inertias = [model.inertias[j] for j in range(nj)]
    for j in range(1, nj):
        joint = model.joints[j]
        kind = joint.shortname()
        if kind not in JOINT_TYPES:
            raise URDFStructureError(f"joint {model.names[j]!r} is a {kind}; the compiled core "
                                     f"supports {sorted(JOINT_TYPES)}")
        if kind == "JointModelFreeFlyer" and j != 1:
            raise URDFStructureError(
                f"joint {model.names[j]!r}: only the root may be a free flyer")
        types[j] = JOINT_TYPES[kind]
        if kind.endswith("Unaligned"):
            axes[j] = np.asarray(joint.extract().axis).reshape(3)
    Ic = np.array([np.asarray(i.inertia) for i in inertias]).reshape(nj, 3, 3)
    return ModelArrays(
        parents=np.array(list(model.parents), dtype=np.int64),
        joint_types=types,
        axes=axes,
        placements=_rows("placement", nj, rotation=[x.rotation for x in X],
                         translation=[x.translation for x in X]),
        inertias=_rows("inertia", nj, mass=[i.mass for i in inertias],
                       lever=[i.lever for i in inertias],
                       rotational=Ic[:, [0, 0, 0, 1, 1, 2], [0, 1, 2, 1, 2, 2]]),
        armature=np.array(model.armature, dtype=np.float64).reshape(model.nv),
    )


def _starts(joint_of_row: NDArray[np.intp], nj: int) -> IntArray:
    return np.concatenate([[0], np.cumsum(np.bincount(joint_of_row, minlength=nj))]).astype(
        np.int64)


def pack_fluid(model: pin.Model, bodies: BodyArrays, fluid: Fluid,
               hydro: HydroOptions) -> FluidArrays:
    """The per-joint constants of ``bodies`` (link frames of ``model``) for the core.

    Args:
        model: The Pinocchio model the bodies' frame ids refer to.
        bodies: The stacked body parameters (:class:`BodyArrays`).
        fluid: Density, gravity and current.
        hydro: Which terms are on.
    """
    nj, n = model.njoints, bodies.n
    joint = np.array([int(model.frames[f].parentJoint) for f in bodies.frame_ids],
                     dtype=np.intp)
    placements = [model.frames[f].placement for f in bodies.frame_ids]
    R = np.array([X.rotation for X in placements]).reshape(n, 3, 3)
    p = np.array([X.translation for X in placements]).reshape(n, 3)

    added = np.zeros((nj, 6, 6))
    with np.errstate(all="ignore"):  # values that overflow are refused by FastDynamics
        for i in range(n):
            X = placements[i].inverse().action  # motion: J coordinates -> L coordinates
            added[joint[i]] += X.T @ bodies.added_mass_L[i] @ X
    added = 0.5 * (added + np.transpose(added, (0, 2, 1)))  # symmetric to round-off
    rho_g, g = fluid.rho * fluid.g, fluid.g
    cob_J = np.einsum("nij,nj->ni", R, bodies.cob_L) + p
    com_J = np.einsum("nij,nj->ni", R, bodies.com_L) + p
    b_moment = np.zeros((nj, 3))
    w_moment = np.zeros((nj, 3))
    np.add.at(b_moment, joint, (rho_g * bodies.volume)[:, None] * cob_J)
    np.add.at(w_moment, joint, (g * bodies.mass)[:, None] * com_J)
    joint_fluid = _rows(
        "joint_fluid", nj, added_mass=added,
        buoyancy=np.bincount(joint, weights=rho_g * bodies.volume, minlength=nj),
        buoyancy_moment=b_moment, weight=np.bincount(joint, weights=g * bodies.mass,
                                                     minlength=nj),
        weight_moment=w_moment)

    s = bodies.strips
    s_joint = joint[bodies.strip_body] if len(s.alpha) else np.zeros(0, dtype=np.intp)
    s_R, s_p = R[bodies.strip_body], p[bodies.strip_body]
    r_J = np.einsum("nij,nj->ni", s_R, s.r_L) + s_p
    strips = _rows("strip", len(s.alpha), point=r_J, direction=np.einsum("nij,nj->ni", s_R, s.e_L),
                   moment_arm=r_J + (s.force_scale - 1.0)[:, None] * s_p, alpha=s.alpha,
                   beta=s.beta, coef=s.coef, scale=s.force_scale)
    order = np.argsort(s_joint, kind="stable")

    seg = bodies.segments
    l_joint = joint[bodies.segment_body] if len(seg) else np.zeros(0, dtype=np.intp)
    l_R, l_p = R[bodies.segment_body], p[bodies.segment_body]
    n_J = np.einsum("nij,nj->ni", l_R, seg.n_L)
    c_J = np.einsum("nij,nj->ni", l_R, seg.c_L) + l_p
    a_J = np.einsum("nij,nj->ni", l_R, seg.a_L)
    cn_J = np.cross(c_J, n_J)
    lines = _rows("line", len(seg), normal=n_J, center_cross_normal=cn_J,
                  axis_cross_normal=np.cross(a_J, n_J),
                  moment_center=cn_J + (seg.force_scale - 1.0)[:, None] * np.cross(l_p, n_J),
                  half_length=seg.half_length, coef=seg.coef, scale=seg.force_scale)
    l_order = np.argsort(l_joint, kind="stable")

    matrices = np.stack([bodies.linear_damping_L, bodies.quadratic_damping_L,
                         bodies.forward_speed_damping_L], axis=1)  # (n, 3, 6, 6)
    damped = np.flatnonzero(np.any(matrices.reshape(n, 108) != 0.0, axis=1))
    damping = _rows("damping", len(damped), rotation=R[damped], translation=p[damped],
                    linear=matrices[damped, 0], quadratic=matrices[damped, 1],
                    forward=matrices[damped, 2])
    return FluidArrays(
        added_mass=bool(hydro.added_mass), drag=bool(hydro.drag),
        buoyancy=bool(hydro.buoyancy), gravity=bool(hydro.gravity),
        current_W=np.array(fluid.current if hydro.current else np.zeros(3), dtype=np.float64),
        joint_fluid=joint_fluid,
        strip_start=_starts(s_joint, nj),
        strips=np.ascontiguousarray(strips[order]),
        line_start=_starts(l_joint, nj),
        lines=np.ascontiguousarray(lines[l_order]),
        damping_joint=joint[damped].astype(np.int64),
        damping=damping,
    )
