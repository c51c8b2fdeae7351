"""The fluid's constants folded into the joint frames of the compiled core.

The compiled recursions (``uvms_pin/native/src/recursions.hpp``) work joint by
joint, in each joint's frame J. Every hydrodynamic law is a wrench on a link that
depends only on the link's pose and twist, so the links lumped on one joint (a
fixed joint, a frame) fold into that joint's frame exactly, once per model:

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
term (``tests/dynamics/test_kernel.py``), which is where a folding error shows.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from hydrodynamics import Fluid
from uvms_pin.dynamics.body_arrays import BodyArrays
from uvms_pin.dynamics.options import HydroOptions

__all__ = ["JointConstants", "fold_bodies"]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]


@dataclass(frozen=True)
class JointConstants:
    """The arrays the compiled core reads, per joint (row 0, the universe, unused).

    Attributes:
        flags: Added mass, drag, buoyancy, gravity on/off.
        current_W: Current in W [m/s] (zeros when off), (3,).
        added_mass_J: ``M_A,J`` per joint, (nj, 6, 6) [kg, kg m, kg m^2].
        has_added_mass: 1 where ``M_A,J`` is not zero, (nj,).
        buoyancy: ``rho g V`` per joint [N], (nj,).
        buoyancy_moment_J: ``rho g V c_B`` per joint [N m], (nj, 3).
        weight: ``g m`` per joint [N], (nj,).
        weight_moment_J: ``g m c_G`` per joint [N m], (nj, 3).
        strip_start: Strips of joint j are rows ``strip_start[j]:strip_start[j+1]``.
        strips_J: One row per strip: ``r`` (3) [m], ``e`` (3), the moment arm ``r_m``
            (3) [m], alpha, beta, coef [kg/m^2], force scale, (N, 13).
        line_start: Lines of joint j are rows ``line_start[j]:line_start[j+1]``.
        lines_J: One row per line: ``n`` (3), ``c x n`` (3) [m], ``a x n`` (3) [m],
            the moment's ``c x n + (s - 1) p x n`` (3) [m], ``h`` [m], ``k``
            [kg/m^2], force scale ``s``, (N_s, 15).
        damping_joint: Joint of each damping law, (N_d,).
        damping_placement: Link frame in the joint frame: rotation (row-major, 9)
            and translation (3) [m], (N_d, 12).
        damping_identity: 1 where that placement is the identity, (N_d,).
        damping_matrices: D_L, Q, D_LFS of each law, (N_d, 3, 6, 6).
    """

    flags: tuple[bool, bool, bool, bool]
    current_W: FloatArray
    added_mass_J: FloatArray
    has_added_mass: IntArray
    buoyancy: FloatArray
    buoyancy_moment_J: FloatArray
    weight: FloatArray
    weight_moment_J: FloatArray
    strip_start: IntArray
    strips_J: FloatArray
    line_start: IntArray
    lines_J: FloatArray
    damping_joint: IntArray
    damping_placement: FloatArray
    damping_identity: IntArray
    damping_matrices: FloatArray


def _starts(joint_of_row: NDArray[np.intp], nj: int) -> IntArray:
    return np.concatenate([[0], np.cumsum(np.bincount(joint_of_row, minlength=nj))]).astype(
        np.int64)


def fold_bodies(model: pin.Model, bodies: BodyArrays, fluid: Fluid,
                hydro: HydroOptions) -> JointConstants:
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
    buoyancy = np.bincount(joint, weights=rho_g * bodies.volume, minlength=nj)
    weight = np.bincount(joint, weights=g * bodies.mass, minlength=nj)
    b_moment = np.zeros((nj, 3))
    w_moment = np.zeros((nj, 3))
    np.add.at(b_moment, joint, (rho_g * bodies.volume)[:, None] * cob_J)
    np.add.at(w_moment, joint, (g * bodies.mass)[:, None] * com_J)

    s = bodies.strips
    s_joint = joint[bodies.strip_body] if len(s.alpha) else np.zeros(0, dtype=np.intp)
    s_R, s_p = R[bodies.strip_body], p[bodies.strip_body]
    r_J = np.einsum("nij,nj->ni", s_R, s.r_L) + s_p
    strips = np.column_stack([
        r_J, np.einsum("nij,nj->ni", s_R, s.e_L), r_J + (s.force_scale - 1.0)[:, None] * s_p,
        s.alpha, s.beta, s.coef, s.force_scale,
    ]).reshape(-1, 13)
    order = np.argsort(s_joint, kind="stable")

    seg = bodies.segments
    l_joint = joint[bodies.segment_body] if len(seg) else np.zeros(0, dtype=np.intp)
    l_R, l_p = R[bodies.segment_body], p[bodies.segment_body]
    n_J = np.einsum("nij,nj->ni", l_R, seg.n_L)
    c_J = np.einsum("nij,nj->ni", l_R, seg.c_L) + l_p
    a_J = np.einsum("nij,nj->ni", l_R, seg.a_L)
    cn_J = np.cross(c_J, n_J)
    lines = np.column_stack([
        n_J, cn_J, np.cross(a_J, n_J),
        cn_J + (seg.force_scale - 1.0)[:, None] * np.cross(l_p, n_J), seg.half_length,
        seg.coef, seg.force_scale,
    ]).reshape(-1, 15)
    l_order = np.argsort(l_joint, kind="stable")

    matrices = np.stack([bodies.linear_damping_L, bodies.quadratic_damping_L,
                         bodies.forward_speed_damping_L], axis=1)  # (n, 3, 6, 6)
    damped = np.flatnonzero(np.any(matrices.reshape(n, 108) != 0.0, axis=1))
    identity = [bool(np.array_equal(R[i], np.eye(3)) and not np.any(p[i])) for i in damped]
    return JointConstants(
        flags=(hydro.added_mass, hydro.drag, hydro.buoyancy, hydro.gravity),
        current_W=np.array(fluid.current if hydro.current else np.zeros(3), dtype=np.float64),
        added_mass_J=np.ascontiguousarray(added),
        has_added_mass=np.any(added.reshape(nj, 36) != 0.0, axis=1).astype(np.int64),
        buoyancy=np.ascontiguousarray(buoyancy, dtype=np.float64),
        buoyancy_moment_J=b_moment,
        weight=np.ascontiguousarray(weight, dtype=np.float64),
        weight_moment_J=w_moment,
        strip_start=_starts(s_joint, nj),
        strips_J=np.ascontiguousarray(strips[order]),
        line_start=_starts(l_joint, nj),
        lines_J=np.ascontiguousarray(lines[l_order]),
        damping_joint=joint[damped].astype(np.int64),
        damping_placement=np.ascontiguousarray(
            np.column_stack([R[damped].reshape(-1, 9), p[damped]]).reshape(-1, 12)),
        damping_identity=np.array(identity, dtype=np.int64),
        damping_matrices=np.ascontiguousarray(matrices[damped]),
    )
