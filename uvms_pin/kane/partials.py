"""Kane kinematics: poses, partial velocities and their time derivatives, in W.

For the generalized speeds ``u = v = [u, v, w, p, q, r, theta_dot_1 ...]`` (eq.
40.1) every link L has a *partial angular velocity* ``Omega_r = d omega_L / d u_r``
and every point P fixed in L a *partial velocity* ``V_r = d v_P / d u_r``, all in
the world frame W (Kane and Levinson, Dynamics: Theory and Applications, 1985,
sections 2.14 and 3.6):

    omega_L = sum_r Omega_r u_r,        v_P = sum_r V_r u_r.

Each speed r that moves L is a screw: an axis ``k_r`` (W) that is either a
rotation through the point ``o_r`` or a translation. The vehicle's six speeds
are three translations along and three rotations about the body axes
``R_W0 e_k`` through the vehicle origin; a joint is a rotation about (or a
translation along) its axis ``k_j``, which is fixed in the joint's parent link:

    revolute (and p, q, r):   Omega_r = k_r,   V_r = k_r x (p_P - o_r)
    prismatic (and u, v, w):  Omega_r = 0,     V_r = k_r

Accelerations need the time derivatives of these along the motion,
``a_P = sum_r V_r u_dot_r + sum_r V_r_dot u_r`` and likewise for alpha_L. An axis
fixed in a body that turns with ``omega_par`` (the vehicle for its own axes, the
parent link for a joint) changes as ``k_dot = omega_par x k``, and the point
``o_r`` moves with velocity ``v_o``, so

    revolute:   Omega_r_dot = k_dot,   V_r_dot = k_dot x (p_P - o_r) + k x (v_P - v_o)
    prismatic:  Omega_r_dot = 0,       V_r_dot = k_dot.

Speeds that do not move L (joints in other branches) have zero partials.

Positions are taken relative to the vehicle origin (in W's axes): the dynamics is
invariant under translation, and lever arms ``p_P - o_r`` computed from positions
near the vehicle keep their digits however far the vehicle is from W's origin.

Along with each vector its *size* is kept (``V_size`` ...): the same expression
evaluated with the Euclidean norm of every factor, ``|a x b| -> |a| |b|``,
``|a + b| -> |a| + |b|``, ``|R x| -> |x|``, and for a lever arm the sum of the
joint offsets along the chain from ``o_r`` to P. It bounds the vector's norm and
its round-off (also where the exact value is zero: a point on a joint axis, a
body axis normal to gravity at 90 degrees pitch), does not depend on the frame,
and feeds the round-off scales of the generalized forces
(:mod:`uvms_pin.kane.generalized`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from uvms_pin.kane.rotations import axis_angle_matrix, cross, quaternion_to_matrix
from uvms_pin.kane.tree import KinematicTree

__all__ = ["Screws", "PointMotion", "LinkMotion", "link_motions"]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class Screws:
    """The generalized speeds that move one link, each as a screw axis in W.

    Attributes:
        cols: Index r of each speed in v, shape (m,).
        revolute: True for a rotation, False for a translation, shape (m,).
        k_W: Unit axis ``k_r`` [-], shape (m, 3), world axes.
        o_W: A point on a rotation axis ``o_r`` relative to the vehicle origin [m],
            shape (m, 3), world axes (unused for translations).
        k_dot_W: ``d k_r / dt = omega_par x k_r`` [1/s], shape (m, 3), world axes.
        v_o_W: Velocity of ``o_r`` [m/s], shape (m, 3), world axes.
        k_dot_size: Size of ``k_dot_W`` (the size of omega_par) [1/s], shape (m,).
        v_o_size: Size of ``v_o_W`` [m/s], shape (m,).
    """

    cols: NDArray[np.intp]
    revolute: NDArray[np.bool_]
    k_W: FloatArray
    o_W: FloatArray
    k_dot_W: FloatArray
    v_o_W: FloatArray
    k_dot_size: FloatArray
    v_o_size: FloatArray

    def extended(
        self,
        col: int,
        revolute: bool,
        k_W: FloatArray,
        o_W: FloatArray,
        k_dot_W: FloatArray,
        k_dot_size: float,
    ) -> Screws:
        """These screws and one more (its point velocity zero, set it afterwards)."""
        return Screws(
            np.append(self.cols, col),
            np.append(self.revolute, revolute),
            np.vstack([self.k_W, k_W]),
            np.vstack([self.o_W, o_W]),
            np.vstack([self.k_dot_W, k_dot_W]),
            np.vstack([self.v_o_W, np.zeros(3)]),
            np.append(self.k_dot_size, k_dot_size),
            np.append(self.v_o_size, 0.0),
        )

    def with_last_point_velocity(self, v_o_W: FloatArray, v_o_size: float) -> Screws:
        """A copy whose last screw's point moves with ``v_o_W`` [m/s] (W)."""
        v_o, size = self.v_o_W.copy(), self.v_o_size.copy()
        v_o[-1], size[-1] = v_o_W, v_o_size
        return Screws(
            self.cols, self.revolute, self.k_W, self.o_W, self.k_dot_W, v_o,
            self.k_dot_size, size,
        )


@dataclass(frozen=True)
class PointMotion:
    """Partial velocities of a point P fixed in a link, in W.

    Attributes:
        p_W: Position of P relative to the vehicle origin [m], shape (3,), W axes.
        V: Partial velocities ``V_r`` as columns [m/s per unit u_r], shape (3, nv).
        V_dot: Their time derivatives ``dV_r/dt``, shape (3, nv).
        v_W: Velocity of P, ``V u`` [m/s], shape (3,).
        a_bias_W: Acceleration of P at zero ``u_dot``, ``V_dot u`` [m/s^2], shape (3,).
        V_size: Size of each column of V (lever length or 1), shape (nv,).
        V_dot_size: Size of each column of V_dot, shape (nv,).
        v_size: Size of v_W [m/s].
        a_bias_size: Size of a_bias_W [m/s^2].
    """

    p_W: FloatArray
    V: FloatArray
    V_dot: FloatArray
    v_W: FloatArray
    a_bias_W: FloatArray
    V_size: FloatArray
    V_dot_size: FloatArray
    v_size: float
    a_bias_size: float


@dataclass(frozen=True)
class LinkMotion:
    """Pose, angular partials and the screws that move one link, at (q, v).

    Attributes:
        R_WL: Orientation of L in W, shape (3, 3).
        p_WL: Origin of L relative to the vehicle origin [m], shape (3,), W axes
            (add ``q[:3]`` for the position in W).
        Omega: Partial angular velocities ``Omega_r`` as columns, shape (3, nv), W.
        Omega_dot: Their time derivatives [1/s], shape (3, nv), W.
        omega_W: Angular velocity ``Omega u`` [rad/s], shape (3,), W.
        alpha_bias_W: Angular acceleration at zero ``u_dot``, ``Omega_dot u``
            [rad/s^2], shape (3,), W.
        origin: Partial velocities of L's origin.
        screws: The speeds that move L.
        u: The generalized speeds (nv,) the motion was evaluated at.
        lever_size: Size of the lever arm ``p_WL - o_r`` of each screw [m], shape
            (m,): the sum of the joint offsets along the chain.
        Omega_size: Size of each column of Omega (1 or 0), shape (nv,).
        Omega_dot_size: Size of each column of Omega_dot [1/s], shape (nv,).
        omega_size: Size of omega_W [rad/s].
        alpha_bias_size: Size of alpha_bias_W [rad/s^2].
    """

    R_WL: FloatArray
    p_WL: FloatArray
    Omega: FloatArray
    Omega_dot: FloatArray
    omega_W: FloatArray
    alpha_bias_W: FloatArray
    origin: PointMotion
    screws: Screws
    u: FloatArray
    lever_size: FloatArray
    Omega_size: FloatArray
    Omega_dot_size: FloatArray
    omega_size: float
    alpha_bias_size: float

    def point(self, p_W: FloatArray) -> PointMotion:
        """Partial velocities of the point of L at ``p_W`` [m] (relative to the vehicle).

        Its sizes take the lever arms ``|p_W - o_r|`` as they are; use
        :meth:`point_in_link` for a point given in L.
        """
        p_W = np.asarray(p_W, dtype=np.float64)
        lever = np.linalg.norm(p_W - self.screws.o_W, axis=1)
        return _point_motion(self.screws, self.u, p_W, lever)

    def point_in_link(self, r_L: FloatArray) -> PointMotion:
        """Partial velocities of the point of L at ``r_L`` [m] in L's frame."""
        r_L = np.asarray(r_L, dtype=np.float64)
        return _point_motion(
            self.screws,
            self.u,
            self.p_WL + self.R_WL @ r_L,
            self.lever_size + float(np.linalg.norm(r_L)),
        )

    @property
    def J_L(self) -> FloatArray:
        """Partials of the origin's velocity and of omega in L's axes, shape (6, nv).

        ``[R_WL^T V_O; R_WL^T Omega]``: the map from u to the link's twist in L,
        used to project wrenches given in L about L's origin (eq. 40.13).
        """
        return np.vstack([self.R_WL.T @ self.origin.V, self.R_WL.T @ self.Omega])


def _scatter(cols: NDArray[np.intp], values: FloatArray, nv: int) -> FloatArray:
    """Columns ``cols`` of a (3, nv) matrix (values (m, 3)) or entries of an (nv,) one."""
    out = np.zeros((3, nv) if values.ndim == 2 else nv)
    out[..., cols] = values.T
    return out


def _point_motion(
    screws: Screws, u: FloatArray, p_W: FloatArray, lever_size: FloatArray
) -> PointMotion:
    nv = u.shape[0]
    u_abs = np.abs(u)
    rev = screws.revolute
    r = p_W - screws.o_W
    V = _scatter(screws.cols, np.where(rev[:, None], cross(screws.k_W, r), screws.k_W), nv)
    V_size = _scatter(screws.cols, np.where(rev, lever_size, 1.0), nv)
    v_P = V @ u
    v_size = float(V_size @ u_abs)
    V_dot_cols = np.where(
        rev[:, None],
        cross(screws.k_dot_W, r) + cross(screws.k_W, v_P - screws.v_o_W),
        screws.k_dot_W,
    )
    V_dot_size_cols = np.where(
        rev, screws.k_dot_size * lever_size + v_size + screws.v_o_size, screws.k_dot_size
    )
    V_dot = _scatter(screws.cols, V_dot_cols, nv)
    V_dot_size = _scatter(screws.cols, V_dot_size_cols, nv)
    return PointMotion(
        p_W, V, V_dot, v_P, V_dot @ u, V_size, V_dot_size, v_size, float(V_dot_size @ u_abs)
    )


def _motion(
    R_WL: FloatArray, p_WL: FloatArray, screws: Screws, u: FloatArray, lever_size: FloatArray
) -> LinkMotion:
    nv = u.shape[0]
    rev = screws.revolute
    Omega = _scatter(screws.cols, np.where(rev[:, None], screws.k_W, 0.0), nv)
    Omega_dot = _scatter(screws.cols, np.where(rev[:, None], screws.k_dot_W, 0.0), nv)
    Omega_size = _scatter(screws.cols, np.where(rev, 1.0, 0.0), nv)
    Omega_dot_size = _scatter(screws.cols, np.where(rev, screws.k_dot_size, 0.0), nv)
    origin = _point_motion(screws, u, p_WL, lever_size)
    u_abs = np.abs(u)
    return LinkMotion(
        R_WL, p_WL, Omega, Omega_dot, Omega @ u, Omega_dot @ u, origin, screws, u,
        lever_size, Omega_size, Omega_dot_size, float(Omega_size @ u_abs),
        float(Omega_dot_size @ u_abs),
    )


def link_motions(tree: KinematicTree, q: FloatArray, u: FloatArray) -> tuple[LinkMotion, ...]:
    """Motion of every link of the tree at configuration q and speeds u.

    Args:
        tree: The kinematic tree.
        q: Checked configuration ``[p_W, quaternion x y z w, joints]`` (nq,).
        u: Generalized speeds ``[u v w p q r, joint rates]`` (nv,) [m/s, rad/s].

    Returns:
        One :class:`LinkMotion` per link, in the order of ``tree.links``; positions
        relative to the vehicle origin ``q[:3]``.
    """
    u_abs = np.abs(u)
    R_W0 = quaternion_to_matrix(q[3:7])
    omega_0 = R_W0 @ u[3:6]
    omega_0_size = float(u_abs[3:6].sum())
    axes = R_W0.T  # rows: the body axes R_W0 e_k
    k_dot = cross(omega_0, axes)
    base = Screws(
        cols=np.arange(6, dtype=np.intp),
        revolute=np.array([False] * 3 + [True] * 3),
        k_W=np.vstack([axes, axes]),
        o_W=np.zeros((6, 3)),
        k_dot_W=np.vstack([k_dot, k_dot]),
        v_o_W=np.tile(R_W0 @ u[:3], (6, 1)),
        k_dot_size=np.full(6, omega_0_size),
        v_o_size=np.full(6, float(u_abs[:3].sum())),
    )
    motions = [_motion(R_W0, np.zeros(3), base, u, np.zeros(6))]
    for joint in tree.joints:
        parent = motions[joint.parent]
        R_WJ = parent.R_WL @ joint.R_PJ
        p_WJ = parent.p_WL + parent.R_WL @ joint.p_PJ
        lever = parent.lever_size + float(np.linalg.norm(joint.p_PJ))
        if joint.kind == "fixed":
            motions.append(_motion(R_WJ, p_WJ, parent.screws, u, lever))
            continue
        theta = float(q[joint.dof + 1])  # q[7 + i] for v[6 + i]
        k_W = R_WJ @ joint.axis_J
        if joint.kind == "revolute":
            R_WL, p_WL = R_WJ @ axis_angle_matrix(joint.axis_J, theta), p_WJ
        else:
            R_WL, p_WL = R_WJ, p_WJ + k_W * theta
            lever = lever + abs(theta)
        screws = parent.screws.extended(
            joint.dof, joint.kind == "revolute", k_W, p_WL, cross(parent.omega_W, k_W),
            parent.omega_size,
        )
        lever = np.append(lever, 0.0)  # L's origin is the new screw's point
        # The new screw's point o is L's origin, where its partial is zero (revolute) or
        # k (prismatic): the origin's velocity does not depend on v_o. Compute it, then
        # give the screw its point velocity.
        origin = _point_motion(screws, u, p_WL, lever)
        screws = screws.with_last_point_velocity(origin.v_W, origin.v_size)
        motions.append(_motion(R_WL, p_WL, screws, u, lever))
    return tuple(motions)
