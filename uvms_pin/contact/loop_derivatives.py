"""Exact derivatives of the closed loop: a robot grasping valves, with the fluid inside.

:func:`~uvms_pin.contact.valve_dynamics.environment_forward_dynamics` solves the KKT
system of the augmented system (``q_aug = [q; theta]``, ``v_aug = [v; theta_dot]``)

    M_aug a + h_aug - [tau; f_valves] - J^T lambda = 0,    r = J a + J_dot v + kd J v + kp e = 0,

``M_aug = blockdiag(M(q), I_valves)``, ``h_aug = [h(q, v); -tau_weight(theta)]`` (a
hatch's weight in water about its hinge, :func:`~uvms_pin.contact.environment.weight_torques`;
0 for a valve), ``f_valves`` the valves' friction plus an applied torque. Its
derivative along ``x`` in ``(q_aug, v_aug, [tau; valve torque])`` is the linear system
of :mod:`uvms_pin.contact.derivatives`,

    [M_aug  -J^T] [da/dx     ]      [d(M_aug a + h_aug)/dx - d[tau; f]/dx - d(J^T lambda)/dx]
    [J        0 ] [dlambda/dx]  = - [dr/dx                                                  ]

with the same pieces for the robot's welds and anchors, and for a grasp (a weld between
the valve's handle ``c1``, on the valve's joint, and the robot's frame ``c2``: both
sides move) its rows in the handle's frame written with WORLD spatial quantities,

    J v = Y_v = Ad(oMc1^-1) (V_2 - V_1),
    J a + J_dot v = Ad(oMc1^-1) (A_2 - A_1) - v_1 x Y_v,      e = log6(c1Mc2),

``V_i``, ``A_i`` the joints' spatial velocity and acceleration in the world (the time
derivative of ``V_i``), ``v_1`` the handle's LOCAL twist (these are Pinocchio's
``FrameAnchorConstraintModel`` rows; tests/contact/test_loop_derivatives.py checks them
against its drift). By q, with ``a`` held: Pinocchio's joint velocity and acceleration
derivatives in WORLD, the turning of the handle's frame ``d(Ad(oMc1^-1) X) = ad(Y) J_1
dq`` (``Y = Ad(oMc1^-1) X``, ``J_1`` the handle's LOCAL Jacobian), the handle's LOCAL
velocity derivatives for ``v_1`` and ``Jlog6(c1Mc2) (J_2 - Ad(c2Mc1) J_1)`` for ``e``.
``J^T lambda = (J_2W - J_1W)^T F_W`` with the world wrench ``F_W = Ad(oMc1^-1)^T
lambda``: the static torque derivatives of ``+F_W`` at the robot's frame and ``-F_W`` at
the handle (each a wrench fixed in the world, as a robot's weld's), plus ``-J^T
D(lambda) J_1`` for the turning of ``F_W`` with the handle.

The valve's friction: a turning valve's kinetic torque ``-friction sign(theta_dot)``
is constant (its derivative 0) while ``|theta_dot| >= still_speed``; a frictionless
valve (``breakaway = 0``) has none at any speed. A still valve with a breakaway torque
is held by its static friction box (a complementarity problem whose multiplier sticks
or breaks loose): refused, as a ``PlaneContact`` is.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pinocchio as pin
import scipy.linalg
from numpy.typing import ArrayLike, NDArray

from uvms_pin.contact.binding import bind_constraints
from uvms_pin.contact.derivatives import (
    anchor_terms,
    force_turning,
    row_slices,
    rows_jacobian,
    solve_kkt_derivatives,
    static_torque_derivative,
    weld_terms,
)
from uvms_pin.contact.environment import (
    Grasp,
    Valve,
    augmented_model,
    weight_torque_derivatives,
)
from uvms_pin.contact.errors import ContactError
from uvms_pin.contact.settings import DEFAULT_SETTINGS, ContactSettings
from uvms_pin.contact.specs import PlaneContact, Weld
from uvms_pin.contact.valve_dynamics import (
    EnvironmentForces,
    bind_grasps,
    environment_forward_dynamics,
)

__all__ = ["derivatives_at_solution", "environment_forward_dynamics_derivatives"]

FloatArray = NDArray[np.float64]


def _world_motion(data: pin.Data, joint: int) -> tuple[FloatArray, FloatArray]:
    """The joint's spatial velocity and acceleration in the world (6,), linear first."""
    placement = data.oMi[joint]
    return placement.act(data.v[joint]).vector, placement.act(data.a[joint]).vector


def handle_turning(Y: FloatArray, J_handle: FloatArray) -> FloatArray:
    """``d(Ad(oMc1^-1) X)/dq = ad(Y) J_1`` (6, nv) at ``X`` held, ``Y = Ad(oMc1^-1) X``.

    The handle's frame moved by the LOCAL twist ``J_1 dq`` sees a world motion ``X`` as
    ``Ad(exp(-J_1 dq)) Y = Y + Y x (J_1 dq)`` to first order.
    """
    return pin.Motion(Y).action @ J_handle


def relative_motion_derivatives(model: pin.Model, data: pin.Data, j1: int,
                                j2: int) -> tuple[FloatArray, FloatArray, FloatArray]:
    """``d(V_2 - V_1)/dq``, ``d(A_2 - A_1)/dq``, ``d(A_2 - A_1)/dv`` (6, nv), WORLD.

    The joints' spatial velocity and acceleration in the world, from Pinocchio's
    kinematic derivatives in ``data``.
    """
    derivatives = []
    for joint in (j1, j2):
        dV_dq, _ = pin.getJointVelocityDerivatives(model, data, joint, pin.WORLD)
        _, dA_dq, dA_dv, _ = pin.getJointAccelerationDerivatives(model, data, joint, pin.WORLD)
        derivatives.append([np.array(x) for x in (dV_dq, dA_dq, dA_dv)])
    first, second = derivatives
    return tuple(b - a for a, b in zip(first, second, strict=True))  # type: ignore[return-value]


def grasp_force_derivative(model: pin.Model, data: pin.Data, q: FloatArray, sides: tuple,
                           J: FloatArray, J_handle: FloatArray, F_W: FloatArray,
                           lam: FloatArray) -> FloatArray:
    """``d(J^T lambda)/dq`` (nv, nv) at ``lambda`` held (the module docstring).

    ``sides`` the robot's and the handle's ``(sign, joint, placement, LOCAL Jacobian,
    world placement)``, ``F_W`` the rows' world wrench ``Ad(oMc1^-1)^T lambda``.
    """
    derivative = -J.T @ force_turning(lam) @ J_handle  # F_W turns with the handle
    for sign, joint, placement, J_local, oMc in sides:
        f_local = oMc.action.T @ F_W
        derivative += sign * (static_torque_derivative(model, data, q, joint, placement, f_local)
                              + J_local.T @ force_turning(f_local) @ J_local)
    return derivative


def grasp_terms(model: pin.Model, data: pin.Data, q: FloatArray, grasp: Grasp, valve: Valve,
                lam: FloatArray, settings: ContactSettings) -> tuple[FloatArray, ...]:
    """``(dr/dq, dr/dv, d(J^T lambda)/dq, J)`` of a grasp (the module docstring).

    ``data`` holds Pinocchio's kinematic derivatives, Jacobians and frames at the
    augmented state; ``lam`` the grasp's rows' multipliers (6,), in the handle's frame.
    """
    frame = model.frames[model.getFrameId(grasp.frame)]
    j1, c1 = model.getJointId(valve.name), valve.handle * grasp.offset
    j2, c2 = frame.parentJoint, frame.placement
    oMc1, oMc2 = data.oMi[j1] * c1, data.oMi[j2] * c2
    Ad = oMc1.inverse().action  # world spatial motion -> the handle's frame
    (V1, A1), (V2, A2) = _world_motion(data, j1), _world_motion(data, j2)
    dV_dq, dA_dq, dA_dv = relative_motion_derivatives(model, data, j1, j2)
    J1 = pin.getFrameJacobian(model, data, j1, c1, pin.LOCAL)
    J2 = pin.getFrameJacobian(model, data, j2, c2, pin.LOCAL)
    J = Ad @ (pin.getJointJacobian(model, data, j2, pin.WORLD)
              - pin.getJointJacobian(model, data, j1, pin.WORLD))
    Yv, Ya = Ad @ (V2 - V1), Ad @ (A2 - A1)
    v1 = oMc1.actInv(pin.Motion(V1)).vector
    dv1_dq, dv1_dv = (np.array(x) for x in
                      pin.getFrameVelocityDerivatives(model, data, j1, c1, pin.LOCAL))
    ad_Yv, ad_v1 = pin.Motion(Yv).action, pin.Motion(v1).action
    dYv_dq = Ad @ dV_dq + handle_turning(Yv, J1)
    dYa_dq = Ad @ dA_dq + handle_turning(Ya, J1)
    c1Mc2 = oMc1.actInv(oMc2)
    de_dq = pin.Jlog6(c1Mc2) @ (J2 - c1Mc2.inverse().action @ J1)
    # r = Ya - v1 x Yv + kd Yv + kp e
    dr_dq = (dYa_dq + ad_Yv @ dv1_dq - ad_v1 @ dYv_dq + settings.kd * dYv_dq
             + settings.kp * de_dq)
    dr_dv = Ad @ dA_dv + ad_Yv @ dv1_dv - ad_v1 @ J + settings.kd * J
    sides = ((1.0, j2, c2, J2, oMc2), (-1.0, j1, c1, J1, oMc1))
    dforce_dq = grasp_force_derivative(model, data, q, sides, J, J1, Ad.T @ lam, lam)
    return dr_dq, dr_dv, dforce_dq, J


def _refuse_unsmooth(constraints: Sequence[object], environment: Sequence[Valve],
                     theta_dot: FloatArray) -> None:
    for spec in constraints:
        if isinstance(spec, PlaneContact):
            raise ContactError(f"closed-loop derivatives: PlaneContact on frame "
                               f"'{spec.frame}' is unilateral, its derivatives are not "
                               f"defined (Weld, PointAnchor and Grasp only)")
    for valve, speed in zip(environment, theta_dot, strict=True):
        if abs(speed) < valve.still_speed and valve.breakaway > 0:
            raise ContactError(f"closed-loop derivatives: valve '{valve.name}' is still "
                               f"(|theta_dot| = {abs(speed):.3g} < {valve.still_speed:.3g} "
                               f"rad/s) with breakaway {valve.breakaway} N m: its static "
                               f"friction box has no derivative (turning or frictionless "
                               f"valves only)")


def environment_forward_dynamics_derivatives(
    uvms: object, q: ArrayLike, v: ArrayLike, tau: ArrayLike, constraints: Sequence[object],
    environment: Sequence[Valve], env_state: tuple[ArrayLike, ArrayLike],
    settings: ContactSettings = DEFAULT_SETTINGS, valve_torque: ArrayLike | None = None,
) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray, FloatArray, FloatArray]:
    """Exact derivatives of :func:`~uvms_pin.contact.environment_forward_dynamics`.

    Conventions of :func:`~uvms_pin.contact.derivatives.constrained_forward_dynamics_derivatives`
    on the augmented system: by ``(q, theta)`` along ``(uvms.integrate(q, dq), theta +
    dtheta)``, by ``(v, theta_dot)`` and by the generalized force ``[tau; valve_torque]``
    the ordinary ones. The targets and the grasps' offsets are held (bound at ``q``
    when None). ``lambda`` is ``forces.constraints.multipliers``: the robot's rows, then
    each grasp's 6 (its wrench on the robot in the handle's frame).

    Args:
        uvms: The :class:`~uvms_pin.UVMS`.
        q: The robot's configuration (nq,).
        v: Its generalized velocity (nv,) [m/s, rad/s].
        tau: Its generalized force (nv,) [N, N m].
        constraints: Weld, PointAnchor and Grasp (bilateral only).
        environment: The valves (n).
        env_state: ``(theta, theta_dot)`` (n,) [rad, rad/s].
        settings: The Baumgarte gains.
        valve_torque: An applied torque on each valve (n,) [N m], held; None: zero.

    Returns:
        ``(da_dx, da_dv, da_dtau, dlambda_dx, dlambda_dv, dlambda_dtau)``, ``a`` the
        augmented acceleration ``[a; theta_ddot]`` (nv + n): the first three
        (nv + n, nv + n) (by tau: the columns of tau, then of the valve torques), the
        last three (m, nv + n).

    Raises:
        ContactError: a PlaneContact, a still valve with a breakaway torque, or as
            :func:`~uvms_pin.contact.environment_forward_dynamics`.
        StateError: a robot state argument is invalid.
    """
    if isinstance(constraints, Sequence) and not isinstance(constraints, str):
        _refuse_unsmooth(constraints, [], [])
    solution = environment_forward_dynamics(uvms, q, v, tau, constraints, environment,
                                            env_state, settings, valve_torque)
    return derivatives_at_solution(uvms, q, v, constraints, environment, env_state, solution,
                                   settings)


def derivatives_at_solution(
    uvms: object, q: ArrayLike, v: ArrayLike, constraints: Sequence[object],
    environment: Sequence[Valve], env_state: tuple[ArrayLike, ArrayLike],
    solution: tuple[FloatArray, FloatArray, EnvironmentForces],
    settings: ContactSettings = DEFAULT_SETTINGS,
) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray, FloatArray, FloatArray]:
    """:func:`environment_forward_dynamics_derivatives` at a state already solved.

    ``solution`` is ``environment_forward_dynamics(uvms, q, v, tau, constraints,
    environment, env_state, settings, valve_torque)`` at this state (its ``a``,
    ``theta_ddot`` and multipliers are what the derivatives are taken at), for a caller
    that solved it already (a Crocoddyl model's ``calc`` before its ``calcDiff``).
    """
    a, theta_ddot, forces = solution
    theta, theta_dot = (np.atleast_1d(np.asarray(x, dtype=np.float64)) for x in env_state)
    _refuse_unsmooth(constraints, environment, theta_dot)
    q = uvms.check_configuration(q)  # type: ignore[attr-defined]
    v = np.asarray(v, dtype=np.float64)
    robot_specs = bind_constraints(uvms, [c for c in constraints if not isinstance(c, Grasp)], q)
    model = augmented_model(uvms.model, environment)  # type: ignore[attr-defined]
    data = model.createData()
    q_aug, v_aug = np.concatenate([q, theta]), np.concatenate([v, theta_dot])
    a_aug = np.concatenate([a, theta_ddot])
    pin.framesForwardKinematics(model, data, q_aug)
    grasps = bind_grasps(model, data, [c for c in constraints if isinstance(c, Grasp)],
                         environment)
    dtau_dq, dtau_dv, M = uvms.inverse_dynamics_derivatives(q, v, a)  # type: ignore[attr-defined]
    nv, size = M.shape[0], model.nv
    M_aug = scipy.linalg.block_diag(M, np.diag([valve.inertia for valve in environment]))
    b_q, b_v = np.zeros((size, size)), np.zeros((size, size))
    b_q[:nv, :nv], b_v[:nv, :nv] = dtau_dq, dtau_dv  # the valves: constant inertia, no fluid
    # a hatch's h_aug row is minus its weight torque: d h / d theta = -d tau_weight / d theta
    b_q[nv:, nv:] -= np.diag(weight_torque_derivatives(uvms, model, data, environment))
    pin.computeForwardKinematicsDerivatives(model, data, q_aug, v_aug, a_aug)
    pin.computeJointJacobians(model, data, q_aug)
    pin.updateFramePlacements(model, data)
    lam = forces.constraints.multipliers
    rows_q, rows_v, jacobians = [], [], []
    for spec, rows in zip(robot_specs, row_slices(robot_specs), strict=True):
        terms = weld_terms if isinstance(spec, Weld) else anchor_terms
        dr_dq, dr_dv, dforce_dq = terms(model, data, q_aug, spec, lam[rows], settings)
        rows_q.append(dr_dq)
        rows_v.append(dr_dv)
        b_q -= dforce_dq
        jacobians.append(rows_jacobian(model, data, spec))
    start = sum(spec.dim for spec in robot_specs)
    for k, grasp in enumerate(grasps):
        valve = next(body for body in environment if body.name == grasp.valve)
        dr_dq, dr_dv, dforce_dq, J = grasp_terms(model, data, q_aug, grasp, valve,
                                                 lam[start + 6 * k: start + 6 * (k + 1)],
                                                 settings)
        rows_q.append(dr_dq)
        rows_v.append(dr_dv)
        b_q -= dforce_dq
        jacobians.append(J)
    chol = scipy.linalg.cho_factor(M_aug)
    J = np.vstack(jacobians) if jacobians else np.zeros((0, size))
    if J.shape[0] == 0:
        Minv = scipy.linalg.cho_solve(chol, np.eye(size))
        zero = np.zeros((0, size))
        return -Minv @ b_q, -Minv @ b_v, Minv, zero, zero, zero
    (da_dq, dl_dq), (da_dv, dl_dv), (da_dtau, dl_dtau) = solve_kkt_derivatives(
        chol, J, ((b_q, np.vstack(rows_q)), (b_v, np.vstack(rows_v)),
                  (-np.eye(size), np.zeros((J.shape[0], size)))))
    result = (da_dq, da_dv, da_dtau, dl_dq, dl_dv, dl_dtau)
    if not all(np.all(np.isfinite(x)) for x in result):
        raise ContactError("closed-loop derivatives not finite at this state")
    return result
