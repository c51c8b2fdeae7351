"""Generalized inertia forces F_r* (eq. 40.13): rigid bodies (40.10) and added mass (40.2).

Rigid body i, at its center of mass G_i (eq. 40.10, all vectors in W):

    R_i* = -m_i a_Gi,     T_i* = -I_i alpha_i - omega_i x I_i omega_i

with ``I_i = R_WL I_L R_WL^T`` the inertia about G_i. Added mass of body i, in its
link frame L about L's origin O (eq. 40.2, :mod:`hydrodynamics.added_mass`):

    [R_A*; T_A*] = -M_A nu_r_dot - nu_r x* (M_A nu_r),
    nu_r = [R_WL^T (v_O - v_c); R_WL^T omega],
    nu_r_dot = [R_WL^T a_O - omega_L x R_WL^T (v_O - v_c); R_WL^T alpha]

(``omega_L = R_WL^T omega``; the rate of the body-frame components of the relative
twist, with the current ``v_c`` constant in W). Their generalized forces are
``F_r* = sum_i (V_r . R* + Omega_r . T*)`` with the partials of G_i (rigid) or of O
and omega in L's axes (added mass). With ``a_P = V u_dot + V_dot u`` and
``alpha = Omega u_dot + Omega_dot u`` every F_r* is affine in ``u_dot``:

    F_r* = -sum_s M_rs u_dot_s + F_r*(u_dot = 0),

    M = sum_i (m_i V_Gi^T V_Gi + Omega_i^T I_i Omega_i) + sum_i J_i^T M_A,i J_i,

``J_i = [R^T V_O; R^T Omega]``: the mass matrix ``M_rs = -dF_r*/du_dot_s``.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from hydrodynamics import added_mass_velocity_wrench
from uvms_pin.kane.bodies import WaterBody
from uvms_pin.kane.generalized import GeneralizedForce, MassMatrix
from uvms_pin.kane.partials import LinkMotion
from uvms_pin.kane.rotations import cross
from uvms_pin.kane.tree import KinematicTree

__all__ = [
    "rigid_mass_matrix",
    "rigid_inertia_force",
    "added_mass_matrix",
    "added_mass_force",
]

FloatArray = NDArray[np.float64]


def _inertia_W(motion: LinkMotion, inertia_L: FloatArray) -> FloatArray:
    """Inertia about the center of mass in W axes."""
    I_W = motion.R_WL @ inertia_L @ motion.R_WL.T
    return 0.5 * (I_W + I_W.T)


def rigid_mass_matrix(tree: KinematicTree, motions: tuple[LinkMotion, ...]) -> MassMatrix:
    """Rigid part of M: ``sum_i m_i V_Gi^T V_Gi + Omega_i^T I_i Omega_i``.

    Args:
        tree: The kinematic tree.
        motions: The links' motions (:func:`uvms_pin.kane.partials.link_motions`).

    Returns:
        Symmetric matrix (nv, nv) [kg, kg m, kg m^2], and its scale.
    """
    nv = tree.nv
    M = np.zeros((nv, nv))
    S = np.zeros((nv, nv))
    for link, motion in zip(tree.links, motions):
        if link.mass <= 0.0:
            continue
        G = motion.point_in_link(link.com_L)
        I_W = _inertia_W(motion, link.inertia_L)
        M += link.mass * (G.V.T @ G.V) + motion.Omega.T @ I_W @ motion.Omega
        S += link.mass * np.outer(G.V_size, G.V_size) + link.inertia_size * np.outer(
            motion.Omega_size, motion.Omega_size
        )
    return MassMatrix(0.5 * (M + M.T), 0.5 * (S + S.T))


def rigid_inertia_force(
    tree: KinematicTree, motions: tuple[LinkMotion, ...], a: FloatArray | None = None
) -> GeneralizedForce:
    """Generalized inertia force of the rigid bodies, eqs. 40.10 and 40.13.

    Args:
        tree: The kinematic tree.
        motions: The links' motions at (q, v).
        a: Generalized acceleration ``u_dot`` (nv,); None for zero.

    Returns:
        ``F_r* = sum_i V_Gi,r . R_i* + Omega_i,r . T_i*`` (nv,), and its scale.
    """
    nv = tree.nv
    a = np.zeros(nv) if a is None else a
    value = np.zeros(nv)
    scale = np.zeros(nv)
    for link, motion in zip(tree.links, motions):
        if link.mass <= 0.0:
            continue
        G = motion.point_in_link(link.com_L)
        I_W = _inertia_W(motion, link.inertia_L)
        a_G = G.V @ a + G.a_bias_W
        alpha = motion.Omega @ a + motion.alpha_bias_W
        omega = motion.omega_W
        R_star = -link.mass * a_G
        T_star = -I_W @ alpha - cross(omega, I_W @ omega)
        value += G.V.T @ R_star + motion.Omega.T @ T_star
        a_abs = np.abs(a)
        I_size = link.inertia_size
        R_size = link.mass * (G.V_size @ a_abs + G.a_bias_size)
        T_size = I_size * (motion.Omega_size @ a_abs + motion.alpha_bias_size) + (
            I_size * motion.omega_size**2
        )
        scale += G.V_size * R_size + motion.Omega_size * T_size
    return GeneralizedForce(value, scale)


def added_mass_matrix(
    bodies: tuple[WaterBody, ...], motions: tuple[LinkMotion, ...], nv: int
) -> MassMatrix:
    """Added-mass part of M: ``sum_i J_i^T M_A,i J_i``.

    Args:
        bodies: The bodies in the water.
        motions: The links' motions.
        nv: Number of generalized speeds.

    Returns:
        Symmetric matrix (nv, nv) [kg, kg m, kg m^2], and its scale.
    """
    M = np.zeros((nv, nv))
    S = np.zeros((nv, nv))
    for body in bodies:
        motion = motions[body.link]
        J = motion.J_L
        M += J.T @ body.hydro.added_mass_L @ J
        sizes = np.vstack([motion.origin.V_size, motion.Omega_size])  # (2, nv)
        S += sizes.T @ body.added_mass_sizes @ sizes
    return MassMatrix(0.5 * (M + M.T), 0.5 * (S + S.T))


def added_mass_force(
    bodies: tuple[WaterBody, ...],
    motions: tuple[LinkMotion, ...],
    v_c_W: FloatArray,
    nv: int,
    a: FloatArray | None = None,
) -> GeneralizedForce:
    """Generalized inertia force of the added mass, eqs. 40.2 and 40.13.

    Args:
        bodies: The bodies in the water.
        motions: The links' motions at (q, v).
        v_c_W: Current [m/s], shape (3,), world frame (zeros for still water).
        nv: Number of generalized speeds.
        a: Generalized acceleration (nv,); None for zero (the velocity part only).

    Returns:
        ``sum_i J_i^T [R_A*; T_A*]_i`` (nv,), and its scale.
    """
    a = np.zeros(nv) if a is None else a
    value = np.zeros(nv)
    scale = np.zeros(nv)
    for body in bodies:
        motion = motions[body.link]
        R = motion.R_WL
        M_A = body.hydro.added_mass_L
        J = motion.J_L
        omega_L = R.T @ motion.omega_W
        v_rel_W = motion.origin.v_W - v_c_W
        nu_r = np.concatenate([R.T @ v_rel_W, omega_L])
        nu_r_dot = J @ a + np.concatenate(
            [R.T @ motion.origin.a_bias_W - cross(omega_L, R.T @ v_rel_W),
             R.T @ motion.alpha_bias_W]
        )
        wrench = -M_A @ nu_r_dot + added_mass_velocity_wrench(M_A, nu_r)
        value += J.T @ wrench
        # scale: the same expressions evaluated with the norms of the factors
        B = body.added_mass_sizes
        a_abs = np.abs(a)
        nu_size = np.array([motion.origin.v_size + float(np.linalg.norm(v_c_W)),
                            motion.omega_size])
        nu_dot_size = np.array([
            motion.origin.V_size @ a_abs + motion.origin.a_bias_size
            + motion.omega_size * nu_size[0],
            motion.Omega_size @ a_abs + motion.alpha_bias_size,
        ])
        momentum = B @ nu_size
        wrench_size = B @ nu_dot_size + np.array(
            [nu_size[1] * momentum[0], nu_size[0] * momentum[0] + nu_size[1] * momentum[1]]
        )
        scale += motion.origin.V_size * wrench_size[0] + motion.Omega_size * wrench_size[1]
    return GeneralizedForce(value, scale)
