"""Stepping a UVMS with environment bodies (valves, hatches) in the same constrained step.

The state is the robot's ``(q, v)`` and the bodies' ``(theta, theta_dot)``; one step of
``dt`` is the velocity-level Moreau-Euler step of :mod:`uvms_pin.sim.constrained` on the
augmented system (:func:`~uvms_pin.contact.environment.augmented_model`)

    M_aug = blockdiag(M(q), I),   h_aug = [h(q, v); -tau_weight(theta)]

(``M``, ``h`` the project's with every fluid term; ``I`` each body's inertia about its
axis; ``tau_weight`` a hatch's weight in water about its hinge,
:func:`~uvms_pin.contact.environment.weight_torques`; no fluid acts on the bodies):

1. ``v_free = v_aug + dt M_aug^-1 ([tau; 0] - h_aug) + dt I^-1 [0; tau_kinetic]``, the
   kinetic friction ``tau_kinetic = -friction sign(theta_dot)`` of a turning body
   (``|theta_dot| >= still_speed``), applied;
2. the rows at ``q_aug``: the robot's constraints, each :class:`~uvms_pin.contact.Grasp`
   (a ``pin.FrameAnchorConstraintModel`` from the handle to the robot's frame), and per
   still body with a breakaway torque a ``pin.JointFrictionConstraintModel`` row whose
   impulse is boxed in ``[-breakaway dt, breakaway dt]``;
3. one impulse ``Lambda`` of ``G Lambda + g`` (``g = J v_free + sqrt(kp) e``): exact
   (Cholesky) for bilateral rows only, else Pinocchio's ADMM (cones and boxes), as the
   robot's step (:func:`~uvms_pin.contact.dynamics.solve_rows`);
4. a still body whose friction impulse ends on its box's bound breaks loose: the row is
   replaced by the kinetic impulse ``friction dt`` against the incipient motion, and
   the step is solved again; a turning body whose applied kinetic impulse would reverse
   its speed gets a row boxed in ``[-friction dt, friction dt]`` instead (it stops within
   the step: Coulomb friction at the velocity level does not reverse a motion);
5. ``v1 = v_free + M_aug^-1 J^T Lambda``, ``q1 = q (+) dt v1``, ``theta1 = theta + dt
   theta_dot1``.

The forces are ``Lambda / dt`` (the step's mean), as an
:class:`~uvms_pin.contact.EnvironmentForces` (a grasp's: the handle's wrench on the robot
at its frame, LOCAL, linear first; each body's friction torque on it).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np
import scipy.linalg
from numpy.typing import NDArray

from uvms_pin.contact.dynamics import solve_rows
from uvms_pin.contact.environment import Grasp, Valve, augmented_model, weight_torques
from uvms_pin.contact.errors import ContactError
from uvms_pin.contact.problem import build_problem
from uvms_pin.contact.settings import ContactSettings
from uvms_pin.contact.valve_dynamics import (
    EnvironmentForces,
    bind_grasps,
    environment_forces,
    environment_state,
    loop_problem,
)
from uvms_pin.sim.constrained import (
    IMPACT_TOLERANCE,
    STEP_SETTINGS,
    ConstrainedStepper,
    is_impact,
)

__all__ = ["EnvironmentStepper", "environment_records"]

FloatArray = NDArray[np.float64]


class EnvironmentStepper(ConstrainedStepper):
    """Constrained steps of ``uvms`` with environment bodies (module docstring).

    Args:
        uvms: The :class:`~uvms_pin.UVMS`.
        constraints: Weld, PointAnchor, PlaneContact (robot to world) and Grasp (a robot
            frame to a body's handle), bound at ``q0`` and ``state0``.
        environment: The bodies (Valve, Hatch), a non-empty sequence, names unique.
        q0: The robot's configuration the targets are bound at (nq,).
        state0: The bodies' ``(theta, theta_dot)`` [rad, rad/s] (n,) each; None: rest at 0.
        settings: Baumgarte gains and the solver's tolerance.
        impact_tolerance: The velocity error [m/s, rad/s] above which a step counts as
            an impact.

    Attributes:
        state: The bodies' current ``(theta, theta_dot)`` (advanced by :meth:`step`).
    """

    def __init__(self, uvms: object, constraints: Sequence[object],
                 environment: Sequence[Valve], q0: FloatArray,
                 state0: tuple[object, object] | None = None,
                 settings: ContactSettings = STEP_SETTINGS,
                 impact_tolerance: float = IMPACT_TOLERANCE):
        if isinstance(constraints, (str, Grasp)) or not isinstance(constraints, Sequence):
            raise ContactError(f"constraints must be a sequence of constraints, got "
                               f"{type(constraints).__name__}")
        if isinstance(environment, Valve) or not isinstance(environment, Sequence) \
                or not environment:
            raise ContactError("environment must be a non-empty sequence of Valve or Hatch")
        robot = [c for c in constraints if not isinstance(c, Grasp)]
        super().__init__(uvms, robot, q0, settings, impact_tolerance)
        self.constraints = tuple(constraints)
        self.environment = tuple(environment)
        self.model = augmented_model(uvms.model, self.environment)  # type: ignore[attr-defined]
        self.data = self.model.createData()
        n = len(self.environment)
        self.state = environment_state((np.zeros(n), np.zeros(n)) if state0 is None else state0, n)
        self.inertia = np.array([body.inertia for body in self.environment])
        build_problem(self.model, self.data, (), np.concatenate([q0, self.state[0]]),
                      np.zeros(self.model.nv))
        self.grasps = bind_grasps(self.model, self.data,
                                   [c for c in constraints if isinstance(c, Grasp)],
                                   self.environment)
        self._robot_bound = self.bound
        robot_iter, grasp_iter = iter(self.bound), iter(self.grasps)
        self.bound = tuple(next(grasp_iter) if isinstance(c, Grasp) else next(robot_iter)
                           for c in constraints)  # bound, in the order given

    def sample(self, q: FloatArray, v: FloatArray, tau: FloatArray, dt: float
               ) -> tuple[FloatArray, EnvironmentForces]:
        """``(a, forces)`` of the step from ``(q, v)`` and ``state``, both left as they were."""
        with self._lock:
            state = self.state
            try:
                return super().sample(q, v, tau, dt)
            finally:
                self.state = state

    def _step(self, q: FloatArray, v: FloatArray, tau: FloatArray, dt: float
              ) -> tuple[FloatArray, FloatArray, FloatArray, EnvironmentForces]:
        """One step of ``dt`` [s] (module docstring): ``(q1, v1, a, forces)``; ``state`` advances.

        ``a = (v1 - v) / dt`` (the robot's), the forces ``Lambda / dt``. Called by
        :meth:`ConstrainedStepper.step` with the arguments checked and the lock held (the
        bodies' state and the augmented model's data are this stepper's).
        """
        uvms, model, data, bodies = self.uvms, self.model, self.data, self.environment
        nv = uvms.nv  # type: ignore[attr-defined]
        theta, theta_dot = self.state
        M = uvms.mass_matrix(q)  # type: ignore[attr-defined]
        h = uvms.nonlinear_effects(q, v)  # type: ignore[attr-defined]
        chol = scipy.linalg.cho_factor(scipy.linalg.block_diag(M, np.diag(self.inertia)),
                                       check_finite=False)
        v_aug = np.concatenate([v, theta_dot])
        robot = build_problem(model, data, self._robot_bound, np.concatenate([q, theta]), v_aug)
        weight = weight_torques(uvms, model, data, bodies)
        kinetic = np.array([body.friction for body in bodies])
        moving = np.abs(theta_dot) >= [body.still_speed for body in bodies]
        applied = np.where(moving, -np.sign(theta_dot) * kinetic * dt, 0.0)
        held = {i: b.breakaway * dt for i, b in enumerate(bodies)
                if not moving[i] and b.breakaway > 0}
        v_free = v_aug + dt * scipy.linalg.cho_solve(
            chol, np.concatenate([tau - h, weight]), check_finite=False)
        for _ in range(2 * len(bodies) + 1):  # each body changes its row at most twice
            problem = loop_problem(model, data, robot, self.grasps, bodies, list(held),
                               list(held.values()))
            impulse, stats = self._impulse(problem, chol, v_free + np.r_[np.zeros(nv),
                                                                         applied / self.inertia])
            v1 = v_free + scipy.linalg.cho_solve(
                chol, problem.J.T @ impulse + np.r_[np.zeros(nv), applied], check_finite=False)
            boxed = impulse[impulse.size - len(held):] if held else np.zeros(0)
            changed = self._update_rows(held, boxed, applied, moving, theta_dot, v1[nv:], dt)
            if not changed:
                break
        else:  # pragma: no cover - the rows settle within 2 n passes
            raise ContactError("environment step: the valves' friction rows did not settle")
        friction = applied.copy()
        friction[list(held)] = boxed
        still = [i for (i, bound), f in zip(held.items(), boxed, strict=True)
                 if abs(f) < bound - 2 * self.settings.tolerance]
        return self._finish(q, v, v1, dt, problem, impulse, stats, friction, still, robot)

    def _impulse(self, problem, chol, v_free: FloatArray):
        """The rows' impulse at the free velocity (the robot's step's solve)."""
        if problem.J.shape[0] == 0:
            return np.zeros(0), ("exact", 0, 0.0)
        g = problem.J @ v_free + math.sqrt(self.settings.kp) * problem.position_error
        G = problem.J @ scipy.linalg.cho_solve(chol, problem.J.T, check_finite=False)
        return solve_rows(G, g, problem, self.settings, self.bound)

    def _update_rows(self, held: dict[int, float], boxed: FloatArray, applied: FloatArray,
                     moving: NDArray[np.bool_], theta_dot: FloatArray, theta_dot1: FloatArray,
                     dt: float) -> bool:
        """Break loose the held rows on their bound, box the reversed turning ones."""
        changed = False
        slack = 2 * self.settings.tolerance
        for (i, bound), impulse in zip(list(held.items()), boxed, strict=True):
            if abs(impulse) >= bound - slack and not moving[i]:  # broken loose (step 4)
                applied[i] = np.sign(impulse) * self.environment[i].friction * dt
                del held[i]
                changed = True
        for i in np.flatnonzero(moving & (theta_dot * theta_dot1 < 0)):
            if i not in held and applied[i] != 0.0:  # friction would reverse it: a box
                held[int(i)] = abs(applied[i])
                applied[i] = 0.0
                changed = True
        return changed

    def _is_loop_impact(self, robot, problem, v_aug: FloatArray) -> bool:
        """An impact of the robot's rows (as the robot's step) or a grasp's velocity error."""
        m = robot.J.shape[0]
        grasp_rows = problem.J[m:m + 6 * len(self.grasps)] @ v_aug
        if float(np.abs(grasp_rows).max(initial=0.0)) > self.impact_tolerance:
            return True
        return is_impact(self._robot_bound, robot, v_aug, self.impact_tolerance)

    def _finish(self, q, v, v1, dt, problem, impulse, stats, friction, held, robot):
        uvms, nv = self.uvms, self.uvms.nv  # type: ignore[attr-defined]
        q1 = uvms.integrate(q, dt * v1[:nv])  # type: ignore[attr-defined]
        theta1 = self.state[0] + dt * v1[nv:]
        if not (np.all(np.isfinite(v1)) and np.all(np.isfinite(q1))):
            raise ContactError("constrained step not finite: the constraints are infeasible "
                               "at this state")
        if self._is_loop_impact(robot, problem, np.concatenate([v, self.state[1]])):
            self.impacts += 1
        forces = environment_forces(self.model, self.data, self.constraints, self._robot_bound,
                         self.grasps, robot, impulse / dt, stats, friction / dt,
                         list(held), self.environment)
        self.state = (theta1, v1[nv:].copy())
        return q1, v1[:nv], (v1[:nv] - v) / dt, forces


def environment_records(environment: Sequence[Valve],
                        states: Sequence[tuple[FloatArray, FloatArray]],
                        samples: Sequence[EnvironmentForces]) -> dict[str, Any]:
    """The trajectory's environment arrays and their metadata.

    ``{"arrays": {"theta": (N, n) [rad], "theta_dot": (N, n) [rad/s], "friction": (N, n)
    [N m]}, "meta": [{"index", "name", "kind"}, ...]}``: per sample the bodies' state and
    the friction torque on each of the step from it.
    """
    arrays = {"theta": np.array([s[0] for s in states], dtype=np.float64),
              "theta_dot": np.array([s[1] for s in states], dtype=np.float64),
              "friction": np.array([f.friction for f in samples], dtype=np.float64)}
    meta = [{"index": i, "name": body.name, "kind": type(body).__name__}
            for i, body in enumerate(environment)]
    return {"arrays": arrays, "meta": meta}
