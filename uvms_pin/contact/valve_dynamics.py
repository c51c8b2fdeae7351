"""Forward dynamics of a UVMS with environment bodies (valves) in closed loops.

The state is the robot's ``(q, v)`` and the valves' ``(theta, theta_dot)``; the
augmented system (:func:`~uvms_pin.contact.environment.augmented_model`) has

    M_aug = blockdiag(M(q), I_valves),   h_aug = [h(q, v); -tau_weight]

(``M`` and ``h`` the project's, every fluid term in; the valves rigid and dry, a
hatch's weight in water ``(m - rho V) g`` its only load,
:func:`~uvms_pin.contact.environment.weight_torques`, 0 for a weightless valve). A
:class:`~uvms_pin.contact.environment.Grasp` is a ``pin.FrameAnchorConstraintModel``
between the valve's joint (the handle, ``c1``) and the robot's frame (``c2``), its rows
asked ``J a + J_dot v + kd J v + kp e = 0`` as a weld's. A valve's friction:

* turning (``|theta_dot| >= still_speed``): the kinetic torque ``-friction sign(theta_dot)``,
  applied;
* still, with a breakaway torque: a ``pin.JointFrictionConstraintModel`` row on its joint,
  the torque in the box ``[-breakaway, breakaway]``, the row asked
  ``theta_ddot + kd theta_dot = 0`` (``pin.ADMMConstraintSolver`` with the other rows); a
  torque that ends on the box's bound breaks the valve loose: the row is replaced by the
  kinetic torque opposing the incipient motion and the problem solved again.

Without friction rows the bilateral rows are solved exactly (Cholesky), as
:func:`~uvms_pin.contact.dynamics.constrained_forward_dynamics` does.
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from dataclasses import dataclass

import numpy as np
import pinocchio as pin
import scipy.linalg
from numpy.typing import ArrayLike, NDArray

from uvms_pin._arrays import as_vector
from uvms_pin.contact.binding import bind_constraints, frame_id
from uvms_pin.contact.dynamics import solve_accelerations
from uvms_pin.contact.environment import Grasp, Valve, augmented_model, weight_torques
from uvms_pin.contact.errors import ContactError
from uvms_pin.contact.forces import ConstraintForces, constraint_forces
from uvms_pin.contact.problem import ConstraintProblem, build_problem
from uvms_pin.contact.settings import DEFAULT_SETTINGS, ContactSettings

__all__ = ["EnvironmentForces", "environment_forward_dynamics"]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class EnvironmentForces:
    """The constraint forces and the valves' friction of one solve.

    Attributes:
        constraints: The forces of the constraints in the order given
            (:class:`~uvms_pin.contact.forces.ConstraintForces`; a ``Grasp``'s is the
            handle's wrench on the robot at its frame, LOCAL, linear first (6,)).
        friction: Each valve's friction torque on it about its axis (n,) [N m].
        sticking: Whether each valve is held still by its static friction (n,).
    """

    constraints: ConstraintForces
    friction: FloatArray
    sticking: NDArray[np.bool_]

    def __getitem__(self, index: int) -> FloatArray:
        return self.constraints[index]

    def __len__(self) -> int:
        return len(self.constraints)

    def __iter__(self) -> Iterator[FloatArray]:
        return iter(self.constraints)


def environment_state(env_state: object, n: int) -> tuple[FloatArray, FloatArray]:
    try:
        theta, theta_dot = env_state  # type: ignore[misc]
    except (TypeError, ValueError):
        raise ContactError("env_state must be a pair (theta, theta_dot) of the valves' "
                           "angles and speeds") from None
    out = []
    for name, value in (("theta", theta), ("theta_dot", theta_dot)):
        arr = np.atleast_1d(np.array(value, dtype=np.float64))
        if arr.shape != (n,) or not np.all(np.isfinite(arr)):
            raise ContactError(f"env_state: {name} must be finite of shape ({n},), got "
                               f"{arr.tolist()}")
        out.append(arr)
    return out[0], out[1]


def _valve_torque(value: object, n: int) -> FloatArray:
    if value is None:
        return np.zeros(n)
    try:
        torque = np.atleast_1d(np.array(value, dtype=np.float64))
    except (TypeError, ValueError):
        raise ContactError(f"valve_torque must be {n} numbers [N m], got {value!r}") from None
    if torque.shape != (n,) or not np.all(np.isfinite(torque)):
        raise ContactError(f"valve_torque must be finite of shape ({n},) [N m], got "
                           f"{torque.tolist()}")
    return torque


def bind_grasps(model: pin.Model, data: pin.Data, grasps: list[Grasp],
                 valves: Sequence[Valve]) -> list[Grasp]:
    """The grasps checked (frame, valve, one per valve) with their offsets fixed."""
    names = [valve.name for valve in valves]
    bound, taken = [], set()
    for grasp in grasps:
        fid = frame_id(model, grasp.frame)
        if grasp.frame in names or model.frames[fid].parentJoint == 0:
            raise ContactError(f"grasp frame '{grasp.frame}' is not a moving frame of the robot")
        if grasp.valve not in names:
            raise ContactError(f"grasp of frame '{grasp.frame}': unknown valve "
                               f"'{grasp.valve}' (valves: {', '.join(names) or 'none'})")
        if grasp.valve in taken:
            raise ContactError(f"valve '{grasp.valve}' is grasped twice (one grasp per valve)")
        taken.add(grasp.valve)
        if grasp.offset is None:
            valve = valves[names.index(grasp.valve)]
            handle = data.oMf[model.getFrameId(valve.name)] * valve.handle
            grasp = Grasp(grasp.frame, grasp.valve, handle.actInv(data.oMf[fid]))
        bound.append(grasp)
    return bound


def _grasp_model(model: pin.Model, grasp: Grasp, valves: Sequence[Valve]):
    valve = next(v for v in valves if v.name == grasp.valve)
    frame = model.frames[model.getFrameId(grasp.frame)]
    return pin.FrameAnchorConstraintModel(model, model.getJointId(valve.name),
                                          valve.handle * grasp.offset, frame.parentJoint,
                                          frame.placement)


def _friction_model(model: pin.Model, valve: Valve, bound: float | None = None):
    """The valve's friction row, its torque boxed in ``[-bound, bound]`` (the breakaway's)."""
    joints = pin.StdVec_Index()
    joints.append(model.getJointId(valve.name))
    # per dof of the model; the valve's is used
    bound = np.full(model.nv, valve.breakaway if bound is None else bound)
    return pin.JointFrictionConstraintModel(model, joints, -bound, bound)


def loop_problem(model, data, robot: ConstraintProblem, grasps, valves, held,
             bounds=None) -> ConstraintProblem:
    """The robot's rows, then the grasps', then a friction row per valve in ``held``.

    ``bounds``: each held row's box (default the valve's breakaway torque).
    """
    models, datas = pin.StdVec_ConstraintModel(), pin.StdVec_ConstraintData()
    for cmodel, cdata in zip(robot.models, robot.datas, strict=True):
        models.append(cmodel)
        datas.append(cdata)
    drifts, errors = [robot.drift], [robot.position_error]
    extra = [_grasp_model(model, g, valves) for g in grasps]
    extra += [_friction_model(model, valves[i], None if bounds is None else bounds[k])
              for k, i in enumerate(held)]
    for constraint in extra:
        cdata = constraint.createData()
        constraint.calc(model, data, cdata)
        size = constraint.residualSize()
        grasp = isinstance(constraint, pin.FrameAnchorConstraintModel)
        drifts.append(np.array(cdata.constraint_acceleration_error) if grasp else np.zeros(size))
        errors.append(np.array(cdata.constraint_position_error) if grasp else np.zeros(size))
        generic = pin.ConstraintModel(constraint)
        models.append(generic)
        datas.append(generic.createData())
    for generic, cdata in zip(models, datas, strict=True):
        generic.calc(model, data, cdata)
    J = np.array(pin.getConstraintsJacobian(model, data, models, datas)) if len(models) \
        else np.zeros((0, model.nv))
    return ConstraintProblem(models, datas, J, np.concatenate(drifts), np.concatenate(errors),
                             robot.unilateral or bool(held), robot.slices, robot.active)


def environment_forward_dynamics(
    uvms: object, q: ArrayLike, v: ArrayLike, tau: ArrayLike, constraints: Sequence[object],
    environment: Sequence[Valve], env_state: tuple[ArrayLike, ArrayLike],
    settings: ContactSettings = DEFAULT_SETTINGS, valve_torque: ArrayLike | None = None,
) -> tuple[FloatArray, FloatArray, EnvironmentForces]:
    """The accelerations of ``uvms`` and of the valves, and the forces, in closed loops.

    Args:
        uvms: The :class:`~uvms_pin.UVMS`.
        q: The robot's configuration (nq,).
        v: Its generalized velocity (nv,) [m/s, rad/s].
        tau: Its generalized force (nv,) [N, N m].
        constraints: Weld, PointAnchor, PlaneContact (robot to world) and
            :class:`~uvms_pin.contact.environment.Grasp` (robot to a valve's handle).
        environment: The valves (n).
        env_state: ``(theta, theta_dot)``, the valves' angles [rad] and speeds [rad/s] (n,).
        settings: Baumgarte gains and the solver's tolerance.
        valve_torque: A torque applied to each valve about its axis [N m] (n,), added to
            its friction (a motor, or a planner's smoothed friction on a frictionless
            valve: :mod:`uvms_pin.control.grasp_action`); None: zero.

    Returns:
        ``(a, theta_ddot, forces)``: the robot's acceleration (nv,), the valves' (n,) and
        the :class:`EnvironmentForces`.

    Raises:
        ContactError: an invalid constraint, valve or state, a redundant set, or a
            problem not solved to ``settings.tolerance``.
        StateError: a robot state argument is invalid.
    """
    M, h = uvms.mass_matrix(q), uvms.nonlinear_effects(q, v)  # type: ignore[attr-defined]
    q = uvms.check_configuration(q)  # type: ignore[attr-defined]
    nv = uvms.nv  # type: ignore[attr-defined]
    v, tau = as_vector("v", v, nv), as_vector("tau", tau, nv)
    model = augmented_model(uvms.model, environment)  # type: ignore[attr-defined]
    theta, theta_dot = environment_state(env_state, len(environment))
    applied = _valve_torque(valve_torque, len(environment))
    if isinstance(constraints, (str, Grasp)) or not isinstance(constraints, Sequence):
        raise ContactError(f"constraints must be a sequence of constraints, got "
                           f"{type(constraints).__name__}")
    robot_specs = bind_constraints(uvms, [c for c in constraints if not isinstance(c, Grasp)], q)
    data = model.createData()
    q_aug, v_aug = np.concatenate([q, theta]), np.concatenate([v, theta_dot])
    robot = build_problem(model, data, robot_specs, q_aug, v_aug)
    grasps = bind_grasps(model, data, [c for c in constraints if isinstance(c, Grasp)],
                          environment)
    inertia = np.array([valve.inertia for valve in environment])
    M_aug = scipy.linalg.block_diag(M, np.diag(inertia))
    moving = np.abs(theta_dot) >= np.array([valve.still_speed for valve in environment])
    friction = np.where(moving, -np.sign(theta_dot) * [b.friction for b in environment], 0.0)
    held = [i for i, b in enumerate(environment) if not moving[i] and b.breakaway > 0]
    specs = (*robot_specs, *grasps)
    weight = weight_torques(uvms, model, data, environment)  # h_aug's valve rows: -weight
    while True:
        problem = loop_problem(model, data, robot, grasps, environment, held)
        rhs = np.concatenate([tau - h, friction + applied + weight])
        a, lam, stats = solve_accelerations(M_aug, rhs, problem, v_aug, settings, specs)
        lam_held = lam[lam.size - len(held):] if held else np.zeros(0)
        slack = 10 * settings.tolerance + 1e-9 * np.array([environment[i].breakaway for i in held])
        loose = [i for i, f, s in zip(held, lam_held, slack, strict=True)
                 if abs(f) >= environment[i].breakaway - s]
        if not loose:
            break
        for i in loose:  # broken loose: the kinetic torque opposes the incipient motion
            friction[i] = np.sign(lam_held[held.index(i)]) * environment[i].friction
        held = [i for i in held if i not in loose]
    if not np.all(np.isfinite(a)):
        raise ContactError("constrained dynamics not finite: the constraints are "
                           "infeasible at this state")
    friction[held] = lam_held
    return a[:nv], a[nv:], environment_forces(model, data, constraints, robot_specs, grasps,
                                              robot, lam, stats, friction, held, environment)


def environment_forces(model, data, constraints, robot_specs, grasps, robot, lam, stats,
            friction, held, valves) -> EnvironmentForces:
    m_robot = robot.J.shape[0]
    robot_forces = constraint_forces(model, data, robot_specs, robot, lam[:m_robot], stats)
    grasp_values = []
    for k, grasp in enumerate(grasps):
        fid = model.getFrameId(grasp.frame)
        valve = next(body for body in valves if body.name == grasp.valve)
        c1 = data.oMf[model.getFrameId(valve.name)] * valve.handle * grasp.offset
        c1Mc2 = c1.actInv(data.oMf[fid])
        rows = lam[m_robot + 6 * k: m_robot + 6 * (k + 1)]
        grasp_values.append(np.array(c1Mc2.action.T @ rows))
    robot_iter, grasp_iter = iter(robot_forces.values), iter(grasp_values)
    robot_bound, grasp_bound = iter(robot_specs), iter(grasps)
    values, bound = [], []
    for spec in constraints:
        is_grasp = isinstance(spec, Grasp)
        values.append(next(grasp_iter if is_grasp else robot_iter))
        bound.append(next(grasp_bound if is_grasp else robot_bound))
    sticking = np.zeros(len(valves), dtype=bool)
    sticking[held] = True
    return EnvironmentForces(ConstraintForces(tuple(values), tuple(bound), *stats, np.array(lam)),
                             np.array(friction), sticking)
