"""Exact derivatives of the bilateral constrained dynamics, with the fluid inside.

The constrained dynamics (:mod:`uvms_pin.contact.dynamics`) solves the KKT system

    M(q) a + h(q, v) - tau - J(q)^T lambda = 0,    r(q, v, a) = 0,
    r = J a + J_dot v + kd J v + kp e,

with ``M`` (added mass inside) and ``h`` (every fluid term) the project's. Its
derivative along a direction ``x`` of ``(q, v, tau)`` is the linear system

    [M  -J^T] [da/dx     ]      [d(M a + h)/dx - dtau/dx - d(J^T lambda)/dx]
    [J    0 ] [dlambda/dx]  = - [dr/dx                                     ]

with ``a`` and ``lambda`` held where they solve it: ``d(M a + h)/dq, /dv`` at fixed
``a`` are the project's exact inverse dynamics derivatives at the constrained ``a``
(the fluid's included); ``dr/dq, /dv`` at fixed ``a`` come from Pinocchio's kinematic
derivatives (``computeForwardKinematicsDerivatives`` at the constrained ``a``, then a
weld's frame in WORLD, an anchor's point classically in LOCAL_WORLD_ALIGNED) and
``Jlog6``; ``d(J^T lambda)/dq`` at fixed ``lambda`` from Pinocchio's
``computeStaticTorqueDerivatives`` (the row force held in the joint's frame) plus the
turning of the row force with the frame. Pinocchio's own
``computeConstraintDynamicsDerivatives`` is not used: it knows only the rigid ``M``.

Only bilateral constraints (:class:`Weld`, :class:`PointAnchor`) are differentiated: a
:class:`PlaneContact` is refused (its force is the solution of a cone complementarity
problem, whose derivative is not defined here).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pinocchio as pin
import scipy.linalg
from numpy.typing import ArrayLike, NDArray

from uvms_pin.contact.binding import bind_constraints
from uvms_pin.contact.dynamics import constrained_forward_dynamics
from uvms_pin.contact.errors import ContactError
from uvms_pin.contact.settings import DEFAULT_SETTINGS, ContactSettings
from uvms_pin.contact.specs import Constraint, PlaneContact, PointAnchor, Weld

__all__ = ["constrained_forward_dynamics_derivatives"]

FloatArray = NDArray[np.float64]


def skew(x: FloatArray) -> FloatArray:
    return np.array([[0.0, -x[2], x[1]], [x[2], 0.0, -x[0]], [-x[1], x[0], 0.0]])


def force_turning(f: FloatArray) -> FloatArray:
    """``D`` (6, 6) with ``D delta = ad(delta)^T f``, linear first.

    How a wrench ``f`` fixed in the world is seen from a frame moved by the body twist
    ``delta``: ``Ad(exp(delta))^T f = f + D delta`` to first order.
    """
    D = np.zeros((6, 6))
    D[:3, 3:] = skew(f[:3])
    D[3:, :3] = skew(f[:3])
    D[3:, 3:] = skew(f[3:])
    return D


def static_torque_derivative(model: pin.Model, data: pin.Data, q: FloatArray,
                              joint: int, placement: pin.SE3, f_local: FloatArray,
                              ) -> FloatArray:
    """``d(J^T f)/dq`` (nv, nv), the wrench ``f_local`` held in a frame of the robot.

    The frame is ``placement`` in ``joint``; J its LOCAL Jacobian. Pinocchio's static
    torque is ``g(q) - J^T f`` with the wrench held in the joint's frame.
    """
    fext = pin.StdVec_Force()
    for _ in range(model.njoints):
        fext.append(pin.Force.Zero())
    fext[joint] = placement.act(pin.Force(f_local))
    scratch = model.createData()  # data keeps the kinematic derivatives at the state
    with_force = np.array(pin.computeStaticTorqueDerivatives(model, scratch, q, fext))
    gravity = np.array(pin.computeGeneralizedGravityDerivatives(model, scratch, q))
    return gravity - with_force


def weld_terms(model: pin.Model, data: pin.Data, q: FloatArray, spec: Weld,
                lam: FloatArray, settings: ContactSettings) -> tuple[FloatArray, ...]:
    """``(dr/dq, dr/dv, d(J^T lambda)/dq)`` of a weld.

    Its rows are the twist of the frame relative to its target, in the target frame:
    ``Ad(c1^-1)`` of the WORLD twist; its error ``log6(c1^-1 oMf)``.
    """
    fid = model.getFrameId(spec.frame)
    frame = model.frames[fid]
    c1_inv = spec.placement.inverse().action
    _, da_dq, da_dv, _ = pin.getFrameAccelerationDerivatives(model, data, fid, pin.WORLD)
    dv_dq, dv_dv = pin.getFrameVelocityDerivatives(model, data, fid, pin.WORLD)
    J_local = pin.getFrameJacobian(model, data, fid, pin.LOCAL)
    c1Mc2 = spec.placement.actInv(data.oMf[fid])
    dr_dq = (c1_inv @ (np.array(da_dq) + settings.kd * np.array(dv_dq))
             + settings.kp * pin.Jlog6(c1Mc2) @ J_local)
    dr_dv = c1_inv @ (np.array(da_dv) + settings.kd * np.array(dv_dv))
    f_local = c1Mc2.action.T @ lam  # the weld's wrench on the robot, LOCAL
    dforce_dq = (static_torque_derivative(model, data, q, frame.parentJoint,
                                           frame.placement, f_local)
                 + J_local.T @ force_turning(f_local) @ J_local)
    return dr_dq, dr_dv, dforce_dq


def anchor_terms(model: pin.Model, data: pin.Data, q: FloatArray, spec: PointAnchor,
                  lam: FloatArray, settings: ContactSettings) -> tuple[FloatArray, ...]:
    """``(dr/dq, dr/dv, d(J^T lambda)/dq)`` of an anchor.

    Its rows are the point's classical acceleration, velocity and offset from the
    anchor, in the world frame.
    """
    frame = model.frames[model.getFrameId(spec.frame)]
    joint, placement = frame.parentJoint, frame.placement * pin.SE3(np.eye(3), spec.point)
    world = pin.LOCAL_WORLD_ALIGNED
    _, da_dq, da_dv, _ = pin.getPointClassicAccelerationDerivatives(model, data, joint,
                                                                    placement, world)
    dv_dq, dv_dv = pin.getPointVelocityDerivatives(model, data, joint, placement, world)
    J_local = pin.getFrameJacobian(model, data, joint, placement, pin.LOCAL)
    rotation = data.oMi[joint].rotation @ placement.rotation
    J_world = rotation @ J_local[:3]
    dr_dq = np.array(da_dq) + settings.kd * np.array(dv_dq) + settings.kp * J_world
    dr_dv = np.array(da_dv) + settings.kd * np.array(dv_dv)
    f_local = rotation.T @ lam  # the world force on the robot, in the point's frame
    dforce_dq = (static_torque_derivative(model, data, q, joint, placement,
                                           np.concatenate([f_local, np.zeros(3)]))
                 + J_local[:3].T @ skew(f_local) @ J_local[3:])
    return dr_dq, dr_dv, dforce_dq


def constrained_forward_dynamics_derivatives(
    uvms: object,
    q: ArrayLike,
    v: ArrayLike,
    tau: ArrayLike,
    constraints: Sequence[Constraint],
    settings: ContactSettings = DEFAULT_SETTINGS,
) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray, FloatArray, FloatArray]:
    """Exact derivatives of :func:`~uvms_pin.contact.constrained_forward_dynamics`.

    Conventions of docs/derivatives.md: a derivative by q is along
    ``uvms.integrate(q, dq)`` at dq = 0 (Pinocchio's tangent space), with v and tau held;
    by v and tau the ordinary ones. The constraints' targets are held fixed (a target
    left None is bound at ``q``, then held). ``lambda`` is the rows' force as the solver
    returns it (``ConstraintForces.multipliers``, Pinocchio's row order; it acts on the
    robot as ``tau + J^T lambda``): for a :class:`PointAnchor` it is the force on the
    robot in the world frame (``forces[i]``), for a :class:`Weld` the wrench on the
    robot in the target frame (``forces[i]`` is it moved to the weld's frame).

    Args:
        uvms: The :class:`~uvms_pin.UVMS`.
        q: Configuration (nq,).
        v: Generalized velocity (nv,) [m/s, rad/s].
        tau: Generalized force (nv,) [N, N m].
        constraints: Weld and PointAnchor specifications (bilateral only).
        settings: The Baumgarte gains (the solver's tolerance is not used).

    Returns:
        ``(da_dq, da_dv, da_dtau, dlambda_dq, dlambda_dv, dlambda_dtau)``: the first
        three (nv, nv), the last three (m, nv) with m the rows (6 per weld, 3 per anchor).

    Raises:
        ContactError: a PlaneContact is given (unilateral: no derivative here), or as
            :func:`~uvms_pin.contact.constrained_forward_dynamics`.
        StateError: a state argument is invalid.
    """
    for spec in constraints if isinstance(constraints, Sequence) else ():
        if isinstance(spec, PlaneContact):
            raise ContactError(f"constraint derivatives: PlaneContact on frame "
                               f"'{spec.frame}' is unilateral, its derivatives are not "
                               f"defined (Weld and PointAnchor only)")
    q = uvms.check_configuration(q)  # type: ignore[attr-defined]
    bound = bind_constraints(uvms, constraints, q)
    a, forces = constrained_forward_dynamics(uvms, q, v, tau, bound, settings)
    v, tau = np.asarray(v, dtype=np.float64), np.asarray(tau, dtype=np.float64)
    dtau_dq, dtau_dv, M = uvms.inverse_dynamics_derivatives(q, v, a)  # type: ignore[attr-defined]
    nv = M.shape[0]
    chol = scipy.linalg.cho_factor(M)
    if not bound:
        Minv = scipy.linalg.cho_solve(chol, np.eye(nv))
        zero = np.zeros((0, nv))
        return -Minv @ dtau_dq, -Minv @ dtau_dv, Minv, zero, zero, zero
    model, data = uvms.model, uvms.data  # type: ignore[attr-defined]
    pin.computeForwardKinematicsDerivatives(model, data, q, v, a)
    pin.computeJointJacobians(model, data, q)
    pin.updateFramePlacements(model, data)
    rows_q, rows_v, force_q, jacobians = [], [], np.zeros((nv, nv)), []
    lam = forces.multipliers
    for spec, rows in zip(bound, row_slices(bound), strict=True):
        terms = weld_terms if isinstance(spec, Weld) else anchor_terms
        dr_dq, dr_dv, dforce_dq = terms(model, data, q, spec, lam[rows], settings)
        rows_q.append(dr_dq)
        rows_v.append(dr_dv)
        force_q += dforce_dq
        jacobians.append(rows_jacobian(model, data, spec))
    J = np.vstack(jacobians)
    (da_dq, dl_dq), (da_dv, dl_dv), (da_dtau, dl_dtau) = solve_kkt_derivatives(
        chol, J, ((dtau_dq - force_q, np.vstack(rows_q)), (dtau_dv, np.vstack(rows_v)),
                  (-np.eye(nv), np.zeros((J.shape[0], nv)))))
    result = (da_dq, da_dv, da_dtau, dl_dq, dl_dv, dl_dtau)
    if not all(np.all(np.isfinite(x)) for x in result):
        raise ContactError("constrained dynamics derivatives not finite at this state")
    return result


def solve_kkt_derivatives(chol: tuple, J: FloatArray,
                          blocks: Sequence[tuple[FloatArray, FloatArray]],
                          ) -> list[tuple[FloatArray, FloatArray]]:
    """``(da/dx, dlambda/dx)`` of ``[M, -J^T; J, 0] [da; dlambda] = -[b1; b2]`` per block.

    ``chol`` the Cholesky factors of ``M`` (``scipy.linalg.cho_factor``), ``J`` (m, nv)
    the rows' Jacobian, each block ``(b1, b2)`` of shapes (nv, k) and (m, k): solved by the
    Schur complement ``G = J M^-1 J^T``. The robot's constraints and the closed loop
    (:mod:`uvms_pin.contact.loop_derivatives`) share it.
    """
    Minv_JT = scipy.linalg.cho_solve(chol, J.T)
    G = scipy.linalg.cho_factor(J @ Minv_JT)
    out = []
    for b1, b2 in blocks:
        Minv_b1 = scipy.linalg.cho_solve(chol, b1)
        dlam = scipy.linalg.cho_solve(G, J @ Minv_b1 - b2)
        out.append((Minv_JT @ dlam - Minv_b1, dlam))
    return out


def row_slices(bound: tuple[Constraint, ...]) -> list[slice]:
    """The slice of each bilateral constraint's rows in ``lambda`` (6 a weld, 3 an anchor)."""
    slices, start = [], 0
    for spec in bound:
        slices.append(slice(start, start + spec.dim))
        start += spec.dim
    return slices


def rows_jacobian(model: pin.Model, data: pin.Data, spec: Constraint) -> FloatArray:
    """The rows' Jacobian of one bilateral constraint, as problem.py's models give it."""
    fid = model.getFrameId(spec.frame)
    if isinstance(spec, Weld):
        c1_inv = spec.placement.inverse().action
        return c1_inv @ pin.getFrameJacobian(model, data, fid, pin.WORLD)
    frame = model.frames[fid]
    placement = frame.placement * pin.SE3(np.eye(3), spec.point)
    return pin.getFrameJacobian(model, data, frame.parentJoint, placement,
                                pin.LOCAL_WORLD_ALIGNED)[:3]
