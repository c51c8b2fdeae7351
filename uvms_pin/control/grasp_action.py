"""A Crocoddyl action model of the UVMS in closed loops with valves, the fluid inside.

``DifferentialActionModelGrasp(uvms, constraints, environment, costs, x0, actuation)`` is a
Python subclass of ``crocoddyl.DifferentialActionModelAbstract`` for planning a
grasp-and-turn (docs/contact.md, "Planning a grasp-and-turn"):

* state ``x = [q; theta; v; theta_dot]`` on ``crocoddyl.StateMultibody`` of the augmented
  model (:func:`loop_state`: the robot's joints, then each valve's revolute joint), so
  Crocoddyl's residuals cost the valves' angles and the robot's frames;
* control ``u``: the robot's actuation (:class:`~uvms_pin.control.crocoddyl.UVMSActuation`,
  generalized or thrusters, ``tau = S u`` with a constant ``S``); the valves are not
  actuated;
* ``calc``: ``xout = [a; theta_ddot]`` of
  :func:`~uvms_pin.contact.environment_forward_dynamics` (every fluid term in ``M`` and
  ``h``; the grasps and the robot's welds and anchors, bound once at ``x0``);
* ``calcDiff``: ``Fx``, ``Fu`` from
  :func:`~uvms_pin.contact.loop_derivatives.environment_forward_dynamics_derivatives`
  (exact) and the costs' derivatives on Pinocchio's kinematic derivatives at
  ``(q, v, a)``.

The valve's friction in the planner is smoothed: each valve is planned frictionless with
the applied torque ``tau_f = -friction tanh(theta_dot / friction_speed)`` (its exact
derivative ``-friction / friction_speed (1 - tanh^2)`` by ``theta_dot`` enters ``Fx``);
no breakaway torque (a static box has no derivative). Far from rest
(``|theta_dot| >= 19 friction_speed``: ``1 - tanh`` below 1e-16) it is the kinetic
torque of ``environment_forward_dynamics``; near rest it is weaker: a rollout of the plan
through ``environment_forward_dynamics`` with the true friction departs from the plan there.

The model runs Python per knot: ``crocoddyl.ShootingProblem`` with ``nthreads = 1``.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import replace
from typing import Any

import crocoddyl
import numpy as np
import pinocchio as pin
from numpy.typing import ArrayLike, NDArray

from uvms_pin.contact import (
    DEFAULT_SETTINGS,
    ContactError,
    ContactSettings,
    Grasp,
    PlaneContact,
    PointAnchor,
    Valve,
    Weld,
    augmented_model,
    bind_constraints,
    environment_forward_dynamics,
)
from uvms_pin.contact.loop_derivatives import (
    derivatives_at_solution,
    environment_forward_dynamics_derivatives,
)
from uvms_pin.contact.valve_dynamics import bind_grasps
from uvms_pin.control.crocoddyl import OptimalControlError, UVMSActuation
from uvms_pin.errors import StateError
from uvms_pin.system import UVMS

__all__ = ["DifferentialActionModelGrasp", "DifferentialActionDataGrasp", "loop_state"]

FloatArray = NDArray[np.float64]


def loop_state(uvms: UVMS, environment: Sequence[Valve]) -> Any:
    """``crocoddyl.StateMultibody`` of ``uvms.model`` with the valves' joints appended."""
    if not isinstance(uvms, UVMS):
        raise OptimalControlError(f"uvms must be a uvms_pin.UVMS, got {type(uvms).__name__}")
    try:
        return crocoddyl.StateMultibody(augmented_model(uvms.model, environment))
    except ContactError as error:
        raise OptimalControlError(f"environment: {error}") from None


def _checked_constraints(constraints: object) -> list[object]:
    if not isinstance(constraints, Sequence) or isinstance(constraints, (str, Grasp)):
        raise OptimalControlError("constraints must be a sequence of Weld, PointAnchor and "
                                  f"Grasp, got {type(constraints).__name__}")
    for spec in constraints:
        if isinstance(spec, PlaneContact):
            raise OptimalControlError(f"constraints: PlaneContact on frame '{spec.frame}' is "
                                      f"unilateral: the planner takes Weld, PointAnchor and "
                                      f"Grasp only")
        if not isinstance(spec, (Weld, PointAnchor, Grasp)):
            raise OptimalControlError(f"constraints: {type(spec).__name__} is not a Weld, "
                                      f"PointAnchor or Grasp")
    return list(constraints)


def _vector(name: str, value: ArrayLike | None, size: int) -> FloatArray:
    try:
        array = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError):
        raise OptimalControlError(f"{name} must be {size} finite numbers, got {value!r}") from None
    if array.shape != (size,) or not np.all(np.isfinite(array)):
        raise OptimalControlError(f"{name} must be {size} finite numbers, got shape "
                                  f"{array.shape}")
    return array


class DifferentialActionModelGrasp(crocoddyl.DifferentialActionModelAbstract):
    """The constrained dynamics of a UVMS grasping valves, for Crocoddyl's solvers.

    Args:
        uvms: The system (its fluid and current are the model's).
        constraints: Grasps of the valves and the robot's welds and anchors (bilateral).
        environment: The valves (their friction enters smoothed: module docstring).
        costs: A ``crocoddyl.CostModelSum`` on :func:`loop_state` ``(uvms, environment)``
            (or a StateMultibody of the same augmented model) with ``nu`` the actuation's.
        x0: The state the constraints left unbound are bound at (nq + n + nv + n,): a
            grasp's offset, a weld's placement, an anchor's point.
        actuation: ``"generalized"``, ``"thrusters"`` or a ``UVMSActuation`` of ``uvms``
            with a constant ``S``.
        friction_speed: The smoothing speed ``friction_speed`` of the friction [rad/s] (> 0).
        settings: The Baumgarte gains.

    Raises:
        OptimalControlError: an argument that does not fit (naming it), a PlaneContact.
    """

    def __init__(self, uvms: UVMS, constraints: Sequence[object], environment: Sequence[Valve],
                 costs: Any, x0: ArrayLike, actuation: Any = "generalized",
                 friction_speed: float = 0.05, settings: ContactSettings = DEFAULT_SETTINGS):
        state = loop_state(uvms, environment)
        if not isinstance(costs, crocoddyl.CostModelSum) \
                or not isinstance(costs.state, crocoddyl.StateMultibody) \
                or costs.state.nx != state.nx \
                or list(costs.state.pinocchio.names) != list(state.pinocchio.names):
            raise OptimalControlError("costs must be a crocoddyl.CostModelSum on "
                                      "loop_state(uvms, environment)")
        if isinstance(actuation, str):
            actuation = UVMSActuation(uvms, actuation)
        if not isinstance(actuation, UVMSActuation) or actuation.uvms is not uvms \
                or not actuation.constant:
            raise OptimalControlError("actuation must be 'generalized', 'thrusters' or a "
                                      "UVMSActuation of this uvms with a constant S")
        if costs.nu != actuation.nu:
            raise OptimalControlError(f"costs: built with nu = {costs.nu}, the actuation has "
                                      f"nu = {actuation.nu}")
        if isinstance(friction_speed, bool) or not isinstance(friction_speed, (int, float)) \
                or not np.isfinite(friction_speed) or friction_speed <= 0:
            raise OptimalControlError(f"friction_speed must be a number > 0 [rad/s], got "
                                      f"{friction_speed!r}")
        crocoddyl.DifferentialActionModelAbstract.__init__(self, costs.state, actuation.nu,
                                                           costs.nr)
        self.uvms, self.costs, self.settings = uvms, costs, settings
        self.uvms_actuation, self.S = actuation, actuation.matrix()
        self.u_lb, self.u_ub = np.array(actuation.u_lb), np.array(actuation.u_ub)
        self.friction = np.array([valve.friction for valve in environment])
        self.friction_speed = float(friction_speed)
        # planned frictionless: the smoothed friction is the applied valve torque
        self.environment = tuple(replace(valve, friction=0.0, breakaway=0.0)
                                 for valve in environment)
        self.constraints = self._bind(_checked_constraints(constraints),
                                      _vector("x0", x0, state.nx))

    def _bind(self, constraints: list[object], x0: FloatArray) -> tuple[object, ...]:
        q_aug = x0[:self.state.nq]
        q = self.uvms.check_configuration(q_aug[:self.uvms.nq])
        try:
            robot = list(bind_constraints(self.uvms, [c for c in constraints
                                                      if not isinstance(c, Grasp)], q))
            model = self.state.pinocchio
            data = model.createData()
            pin.framesForwardKinematics(model, data, q_aug)
            grasps = bind_grasps(model, data, [c for c in constraints if isinstance(c, Grasp)],
                                 self.environment)
        except ContactError as error:
            raise OptimalControlError(f"constraints: {error}") from None
        return (*robot, *grasps)

    def _split(self, x: ArrayLike, u: ArrayLike | None) -> tuple[FloatArray, ...]:
        x = _vector("x", x, self.state.nx)
        nq, nv, n = self.uvms.nq, self.uvms.nv, len(self.environment)
        q, theta = x[:nq], x[nq:nq + n]
        v, theta_dot = x[nq + n:nq + n + nv], x[nq + n + nv:]
        tau = None if u is None else self.S @ _vector("u", u, self.nu)
        return q, theta, v, theta_dot, tau

    def valve_torque(self, theta_dot: ArrayLike) -> tuple[FloatArray, FloatArray]:
        """The smoothed friction and its derivative by ``theta_dot``.

        ``-friction tanh(theta_dot / friction_speed)`` [N m] (n,) and
        ``-friction / friction_speed (1 - tanh^2)`` [N m s/rad] (n,).
        """
        t = np.tanh(np.asarray(theta_dot, dtype=np.float64) / self.friction_speed)
        return -self.friction * t, -self.friction / self.friction_speed * (1.0 - t * t)

    def calc(self, data: Any, x: ArrayLike, u: ArrayLike | None = None) -> None:
        """``data.xout = [a; theta_ddot]`` and the cost; with u None (terminal) the cost only.

        A state whose closed loop cannot be solved (a diverging line-search trial: the
        rows' Jacobian numerically rank deficient, a non-finite state) gives ``cost = inf``
        and ``xout = 0``, its reason in ``data.error``: Crocoddyl's solvers reject the step.
        """
        q, theta, v, theta_dot, tau = self._split(x, u)
        model, q_aug = self.state.pinocchio, np.concatenate([q, theta])
        v_aug = np.concatenate([v, theta_dot])
        if tau is None:
            pin.forwardKinematics(model, data.pinocchio, q_aug, v_aug)
            pin.updateFramePlacements(model, data.pinocchio)
            self.costs.calc(data.costs, x)
        else:
            data.solution = None
            try:
                a, theta_ddot, forces = environment_forward_dynamics(
                    self.uvms, q, v, tau, self.constraints, self.environment,
                    (theta, theta_dot), self.settings, self.valve_torque(theta_dot)[0])
            except (ContactError, StateError) as error:  # a trial the loop cannot hold
                data.xout, data.cost, data.error = np.zeros(model.nv), np.inf, str(error)
                return
            data.solution = (a, theta_ddot, forces)  # calcDiff's, as data.xout is
            data.xout = np.concatenate([a, theta_ddot])
            pin.forwardKinematics(model, data.pinocchio, q_aug, v_aug, data.xout)
            pin.updateFramePlacements(model, data.pinocchio)
            self.costs.calc(data.costs, x, u)
        data.cost = data.costs.cost

    def calcDiff(self, data: Any, x: ArrayLike, u: ArrayLike | None = None) -> None:  # noqa: N802
        """``Fx``, ``Fu`` (exact, the smoothed friction's included) and the cost derivatives."""
        q, theta, v, theta_dot, tau = self._split(x, u)
        model, q_aug = self.state.pinocchio, np.concatenate([q, theta])
        v_aug = np.concatenate([v, theta_dot])
        if tau is None:
            acceleration = np.zeros(model.nv)
        else:
            torque, dtorque = self.valve_torque(theta_dot)
            if data.solution is None:  # calc did not solve this state: solve it here
                da_dx, da_dv, da_dtau, *_ = environment_forward_dynamics_derivatives(
                    self.uvms, q, v, tau, self.constraints, self.environment,
                    (theta, theta_dot), self.settings, torque)
            else:  # at calc's solution (Crocoddyl calls calcDiff after calc, at its x, u)
                da_dx, da_dv, da_dtau, *_ = derivatives_at_solution(
                    self.uvms, q, v, self.constraints, self.environment, (theta, theta_dot),
                    data.solution, self.settings)
            nv = self.uvms.nv
            da_dv[:, nv:] += da_dtau[:, nv:] * dtorque  # the friction's chain rule
            data.Fx = np.hstack([da_dx, da_dv])
            data.Fu = da_dtau[:, :nv] @ self.S
            acceleration = np.array(data.xout)
        pin.computeForwardKinematicsDerivatives(model, data.pinocchio, q_aug, v_aug, acceleration)
        pin.computeJointJacobians(model, data.pinocchio, q_aug)
        pin.updateFramePlacements(model, data.pinocchio)
        if tau is None:
            self.costs.calcDiff(data.costs, x)
        else:
            self.costs.calcDiff(data.costs, x, u)

    def createData(self) -> DifferentialActionDataGrasp:  # noqa: N802
        """A :class:`DifferentialActionDataGrasp` for this model."""
        return DifferentialActionDataGrasp(self)


class DifferentialActionDataGrasp(crocoddyl.DifferentialActionDataAbstract):
    """One evaluation's data: Pinocchio's data of the augmented model and the costs'."""

    def __init__(self, model: DifferentialActionModelGrasp):
        crocoddyl.DifferentialActionDataAbstract.__init__(self, model)
        self.pinocchio = pin.Data(model.state.pinocchio)
        self.multibody = crocoddyl.DataCollectorMultibody(self.pinocchio)
        self.costs = model.costs.createData(self.multibody)
        self.costs.shareMemory(self)
        self.error = ""
        self.solution: tuple | None = None  # calc's (a, theta_ddot, forces) at its x, u
