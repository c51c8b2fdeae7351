"""Generalized active forces F_r (eq. 40.13): drag, buoyancy, gravity, thrust, joint torques.

Each force acting on a body is projected with the partial velocity of the point
it acts at (and a moment with the body's partial angular velocity):

* drag (eqs. 40.3-40.8): the velocity of every strip point P of body i is
  ``v_P = v_O + omega x (R_WL r_P)`` (W), the flow relative to it
  ``U_L = R_WL^T (v_c - v_P)`` (eq. 40.4, in L); the strip forces and their
  resultant about O (force ``sum s_k dF_k``, moment ``sum r_k x dF_k``, eqs.
  40.5-40.8) come from :func:`hydrodynamics.strip_forces` and
  :func:`hydrodynamics.strip_resultant`, and are projected with O's partial
  velocities and the partial angular velocities (the resultant, not the strip
  forces, because the paper's two-axis cuboid scheme halves forces but not
  moments, eq. 40.7); the two-axis lines integrated in closed form
  (:mod:`hydrodynamics.line_drag`) give their resultant about O from O's twist
  relative to the current, ``[R^T (v_O - v_c); R^T omega]``; the damping law
  ``-D(nu_r) nu_r`` of :mod:`hydrodynamics.damping` (Fossen 2011, eqs.
  6.57-6.62) is a wrench about O from the same relative twist, projected alike;
* buoyancy ``rho V g`` up (+z of W) at the center of buoyancy, gravity ``-m g``
  at the center of mass (eq. 40.9), each with that point's partial velocity;
* thrust ``R_C0, T_C0`` on the vehicle (eq. 40.11), in {0}, at {0}'s origin;
* joint torque ``T_Cj`` about the axis of joint j on its child and the reaction on
  its parent (eq. 40.12; a force along the axis for a prismatic joint), so that
  ``F_r = (Omega_child - Omega_parent)_r . k_j T_Cj``, as in eq. 40.13.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from hydrodynamics import Fluid, damping_wrench, strip_forces, strip_resultant
from hydrodynamics.line_drag import segment_integrals, segment_resultants
from uvms_pin.kane.bodies import WaterBody
from uvms_pin.kane.generalized import GeneralizedForce
from uvms_pin.kane.partials import LinkMotion
from uvms_pin.kane.rotations import cross
from uvms_pin.kane.tree import KinematicTree

__all__ = ["drag_force", "buoyancy_force", "gravity_force", "control_force"]

FloatArray = NDArray[np.float64]

_UP_W = np.array([0.0, 0.0, 1.0])


def drag_force(
    bodies: tuple[WaterBody, ...],
    motions: tuple[LinkMotion, ...],
    v_c_W: FloatArray,
    nv: int,
) -> GeneralizedForce:
    """Generalized force of the strip-theory drag, eqs. 40.3-40.8 and 40.13.

    Args:
        bodies: The bodies in the water.
        motions: The links' motions at (q, v).
        v_c_W: Current [m/s], shape (3,), world frame.
        nv: Number of generalized speeds.

    Returns:
        ``sum_i J_i^T [F_i; N_i]`` (nv,) with the drag wrench about each link
        origin in L, and its scale.
    """
    value = np.zeros(nv)
    scale = np.zeros(nv)
    for body in bodies:
        motion = motions[body.link]
        if body.hydro.has_damping_law:
            R = motion.R_WL
            nu_r_L = np.concatenate([R.T @ (motion.origin.v_W - v_c_W), R.T @ motion.omega_W])
            wrench = damping_wrench(body.hydro.linear_damping_L, body.hydro.quadratic_damping_L,
                                    body.hydro.forward_speed_damping_L, nu_r_L)
            value += motion.J_L.T @ wrench
            size_nu = np.abs(nu_r_L)
            size = (np.abs(body.hydro.linear_damping_L) @ size_nu
                    + size_nu[0] * (np.abs(body.hydro.forward_speed_damping_L) @ size_nu)
                    + np.abs(body.hydro.quadratic_damping_L) @ size_nu**2)
            scale += (motion.origin.V_size * float(np.linalg.norm(size[:3]))
                      + motion.Omega_size * float(np.linalg.norm(size[3:])))
        segments = body.hydro.segments
        if len(segments):  # the two-axis lines in closed form (hydrodynamics.line_drag)
            R = motion.R_WL
            nu_r_L = np.concatenate([R.T @ (motion.origin.v_W - v_c_W), R.T @ motion.omega_W])
            owner = np.zeros(len(segments), dtype=np.intp)
            kK0, kK1 = segment_integrals(segments, owner, nu_r_L[None])
            value += motion.J_L.T @ segment_resultants(segments, owner, kK0, kK1, 1)[0]
            force_size = float(np.abs(segments.force_scale * kK0).sum())
            moment_size = float(np.linalg.norm(segments.c_L, axis=1) @ np.abs(kK0)
                                + np.abs(kK1).sum())
            scale += motion.origin.V_size * force_size + motion.Omega_size * moment_size
        strips = body.hydro.strips
        if len(strips) == 0:
            continue
        R = motion.R_WL
        r_W = strips.r_L @ R.T  # strip points relative to O, in W
        v_P_W = motion.origin.v_W + cross(motion.omega_W, r_W)
        U_L = (v_c_W - v_P_W) @ R  # rows: R^T (v_c - v_P)
        dF_L = strip_forces(strips, U_L)
        wrench = strip_resultant(strips, dF_L)
        value += motion.J_L.T @ wrench
        dF_size = np.linalg.norm(dF_L, axis=1)
        force_size = float(np.abs(strips.force_scale) @ dF_size)
        moment_size = float(np.linalg.norm(strips.r_L, axis=1) @ dF_size)
        scale += motion.origin.V_size * force_size + motion.Omega_size * moment_size
    return GeneralizedForce(value, scale)


def _point_force(motion: LinkMotion, r_L: FloatArray, f_W: FloatArray) -> GeneralizedForce:
    point = motion.point_in_link(r_L)
    return GeneralizedForce(point.V.T @ f_W, point.V_size * float(np.linalg.norm(f_W)))


def buoyancy_force(
    bodies: tuple[WaterBody, ...], motions: tuple[LinkMotion, ...], fluid: Fluid, nv: int
) -> GeneralizedForce:
    """Generalized force of buoyancy ``rho V g`` up at each center of buoyancy (eq. 40.9).

    Args:
        bodies: The bodies in the water.
        motions: The links' motions.
        fluid: Density [kg/m^3] and gravity [m/s^2].
        nv: Number of generalized speeds.

    Returns:
        ``sum_i V_Bi^T f_Bi`` (nv,), and its scale.
    """
    total = GeneralizedForce.zero(nv)
    for body in bodies:
        f_W = fluid.rho * body.hydro.volume * fluid.g * _UP_W
        total = total + _point_force(motions[body.link], body.hydro.center_of_buoyancy_L, f_W)
    return total


def gravity_force(
    tree: KinematicTree, motions: tuple[LinkMotion, ...], g: float
) -> GeneralizedForce:
    """Generalized force of the weight ``-m g`` (along -z of W) at each center of mass.

    Gravity acts on the rigid mass only; added mass has no weight (eq. 40.9).

    Args:
        tree: The kinematic tree.
        motions: The links' motions.
        g: Gravity magnitude [m/s^2].

    Returns:
        ``sum_i V_Gi^T f_Gi`` (nv,), and its scale.
    """
    total = GeneralizedForce.zero(tree.nv)
    for link, motion in zip(tree.links, motions):
        if link.mass > 0.0:
            total = total + _point_force(motion, link.com_L, -link.mass * g * _UP_W)
    return total


def control_force(
    tree: KinematicTree, motions: tuple[LinkMotion, ...], tau: FloatArray
) -> FloatArray:
    """Generalized force of the thrusters and joint actuators (eqs. 40.11-40.13).

    The thrust ``tau[:3] = R_C0`` and ``tau[3:6] = T_C0`` act on the vehicle, in
    {0} at its origin; ``tau[6 + j]`` is the torque of joint j about its axis
    (force along it for a prismatic joint), acting on the child link and, reversed,
    on the parent at the same point. Projected with the partial velocities, the
    result is ``tau`` itself (to round-off): a check of the velocity layout.

    Args:
        tree: The kinematic tree.
        motions: The links' motions.
        tau: ``[R_C0 (3), T_C0 (3), T_C1 ...]`` [N, N m], shape (nv,).

    Returns:
        ``F_r`` of the control forces, shape (nv,).
    """
    vehicle = motions[0]
    R_W0 = vehicle.R_WL
    out = vehicle.origin.V.T @ (R_W0 @ tau[:3]) + vehicle.Omega.T @ (R_W0 @ tau[3:6])
    for joint in tree.joints:
        if joint.dof is None:
            continue
        child, parent = motions[joint.child], motions[joint.parent]
        k_W = child.R_WL @ joint.axis_J
        effort = float(tau[joint.dof])
        if joint.kind == "revolute":
            out = out + (child.Omega - parent.Omega).T @ (k_W * effort)
        else:
            V_child = child.origin.V
            V_parent = parent.point(child.p_WL).V
            out = out + (V_child - V_parent).T @ (k_W * effort)
    return out
