"""Stepping under constraints: one velocity-level impulse solve per step.

One step of ``dt`` from ``(q, v)`` under a held ``tau`` (docs/contact.md, "Stepping
with constraints"), a semi-implicit (symplectic) Euler step of the constrained
dynamics at the velocity level (Moreau's time-stepping, restitution 0):

1. the free velocity ``v_free = v + dt M^-1 (tau - h)`` (``M`` with the added mass, ``h``
   every fluid term of the project, both at ``(q, v)``);
2. the constraint rows at ``q`` (Pinocchio's constraint models, as
   :func:`~uvms_pin.contact.constrained_forward_dynamics`): ``J``, the Delassus operator
   ``G = J M^-1 J^T`` and ``g = J v_free + sqrt(kp) e`` (``e`` the rows' position error:
   a weld's ``log6``, an anchor's offset, a contact's penetration; corrected at
   ``sqrt(kp)`` = 10 1/s by default);
3. the impulse ``Lambda``: ``G Lambda = -g`` exactly (Cholesky) for bilateral rows only,
   else Pinocchio's ``ADMMConstraintSolver`` with the Coulomb cones (``Lambda`` in the
   cones, the post-step row velocity ``G Lambda + g`` in the dual cones, complementary);
4. ``v1 = v_free + M^-1 J^T Lambda``, ``q1 = q (+) dt v1`` (``uvms.integrate``).

An impact (a contact point in contact moving into the plane, a bilateral row with a
velocity error, above ``impact_tolerance``) is the same solve: its impulse stops the
rows' velocity within the step (restitution 0); :attr:`ConstrainedStepper.impacts`
counts them. Between impacts ``Lambda / dt`` is the constraint force (the step's mean),
given as :class:`~uvms_pin.contact.ConstraintForces`. The constraints are bound once
(:func:`~uvms_pin.contact.bind_constraints` at ``q0``), so the targets do not drift.
"""

from __future__ import annotations

import math
import threading
from collections.abc import Sequence
from typing import Any

import numpy as np
import scipy.linalg
from numpy.typing import ArrayLike, NDArray

from uvms_pin._arrays import as_vector
from uvms_pin.contact.binding import bind_constraints
from uvms_pin.contact.dynamics import solve_rows
from uvms_pin.contact.errors import ContactError
from uvms_pin.contact.forces import ConstraintForces, constraint_forces
from uvms_pin.contact.problem import ConstraintProblem, build_problem
from uvms_pin.contact.settings import ContactSettings
from uvms_pin.contact.specs import Constraint, PlaneContact, PointAnchor

__all__ = ["ConstrainedStepper", "IMPACT_TOLERANCE", "STEP_SETTINGS", "constraint_records",
           "is_impact"]

FloatArray = NDArray[np.float64]

STEP_SETTINGS = ContactSettings(tolerance=1e-6)
"""The step's defaults: kp = 100 1/s^2 (a 10 1/s position correction), the impulses
solved to 1e-6 [N s] (ADMM stalls near 1e-7 on a rigid body on four skids)."""

IMPACT_TOLERANCE = 1e-6
"""A constraint velocity error above this [m/s, rad/s] is an impact (an impulse)."""


class ConstrainedStepper:
    """Steps of the constrained dynamics of ``uvms`` (module docstring).

    Args:
        uvms: The :class:`~uvms_pin.UVMS`.
        constraints: A sequence of Weld, PointAnchor and PlaneContact specifications.
        q0: The configuration the targets are bound at.
        settings: Baumgarte gains and the solver's tolerance.
        impact_tolerance: The velocity error [m/s, rad/s] above which an impulse is
            applied (> 0).

    Raises:
        ContactError: invalid constraints (not a sequence of constraints, an unknown
            frame, redundant welds) or impact tolerance.
    """

    def __init__(self, uvms: object, constraints: Sequence[Constraint], q0: FloatArray,
                 settings: ContactSettings = STEP_SETTINGS,
                 impact_tolerance: float = IMPACT_TOLERANCE):
        if not isinstance(settings, ContactSettings):
            raise ContactError(f"contact settings must be a ContactSettings, got "
                               f"{type(settings).__name__}")
        tol = float(impact_tolerance) if isinstance(impact_tolerance, (int, float)) \
            and not isinstance(impact_tolerance, bool) else float("nan")
        if not tol > 0 or not np.isfinite(tol):
            raise ContactError(f"impact_tolerance must be a finite number > 0, got "
                               f"{impact_tolerance!r}")
        self.uvms = uvms
        self.bound = bind_constraints(uvms, constraints, q0)
        self.settings = settings
        self.impact_tolerance = tol
        self.impacts = 0
        """The number of impulses applied so far."""
        self._lock = threading.RLock()  # the stepper's own state (impacts, a subclass's)

    def step(self, q: ArrayLike, v: ArrayLike, tau: ArrayLike, dt: float
             ) -> tuple[FloatArray, FloatArray, FloatArray, Any]:
        """One step of ``dt`` [s] (module docstring): ``(q1, v1, a, forces)``.

        ``a = (v1 - v) / dt`` and the constraint forces ``Lambda / dt`` (the step's mean).

        Raises:
            StateError: ``q``, ``v`` or ``tau`` of the wrong size or not finite.
            ContactError: ``dt`` not a finite number > 0; the step not solved.
        """
        with self._lock:
            return self._step(*self._checked(q, v, tau, dt))

    def sample(self, q: ArrayLike, v: ArrayLike, tau: ArrayLike, dt: float
               ) -> tuple[FloatArray, Any]:
        """``(a, forces)`` of the step from ``(q, v)``, the stepper left as it was.

        A recorded sample, not a step: the impact count (and a subclass's state) kept.
        """
        with self._lock:
            impacts = self.impacts
            try:
                _, _, a, forces = self.step(q, v, tau, dt)
            finally:
                self.impacts = impacts
            return a, forces

    def _checked(self, q: ArrayLike, v: ArrayLike, tau: ArrayLike, dt: float
                 ) -> tuple[FloatArray, FloatArray, FloatArray, float]:
        uvms = self.uvms
        q = uvms.check_configuration(q)  # type: ignore[attr-defined]
        v = as_vector("v", v, uvms.nv)  # type: ignore[attr-defined]
        tau = as_vector("tau", tau, uvms.nv)  # type: ignore[attr-defined]
        if isinstance(dt, bool) or not isinstance(dt, (int, float, np.floating)) \
                or not math.isfinite(dt) or dt <= 0:
            raise ContactError(f"constrained step: dt must be a finite number > 0 [s], "
                               f"got {dt!r}")
        return q, v, tau, float(dt)

    def _step(self, q: FloatArray, v: FloatArray, tau: FloatArray, dt: float
              ) -> tuple[FloatArray, FloatArray, FloatArray, ConstraintForces]:
        """The step of :meth:`step` on checked arguments (the lock held)."""
        uvms = self.uvms
        model, data = uvms.model, uvms.data  # type: ignore[attr-defined]
        M = uvms.mass_matrix(q)  # type: ignore[attr-defined]
        h = uvms.nonlinear_effects(q, v)  # type: ignore[attr-defined]
        chol = scipy.linalg.cho_factor(M, check_finite=False)
        v_free = v + dt * scipy.linalg.cho_solve(chol, tau - h, check_finite=False)
        problem = build_problem(model, data, self.bound, q, v)
        impulse = np.zeros(problem.J.shape[0])
        stats: tuple[str, int, float] = ("exact", 0, 0.0)
        if impulse.size:
            rate = math.sqrt(self.settings.kp)
            g = problem.J @ v_free + rate * problem.position_error
            G = problem.J @ scipy.linalg.cho_solve(chol, problem.J.T, check_finite=False)
            impulse, stats = solve_rows(G, g, problem, self.settings, self.bound)
            if is_impact(self.bound, problem, v, self.impact_tolerance):
                self.impacts += 1
        v1 = v_free + scipy.linalg.cho_solve(chol, problem.J.T @ impulse, check_finite=False)
        q1 = uvms.integrate(q, dt * v1)  # type: ignore[attr-defined]
        if not (np.all(np.isfinite(v1)) and np.all(np.isfinite(q1))):
            raise ContactError("constrained step not finite: the constraints are infeasible "
                               "at this state")
        forces = constraint_forces(model, data, self.bound, problem, impulse / dt, stats)
        return q1, v1, (v1 - v) / dt, forces


def is_impact(bound: Sequence[Constraint], problem: ConstraintProblem, v: FloatArray,
              tolerance: float) -> bool:
    """Whether a row's velocity error at the step's start exceeds ``tolerance``.

    ``bound`` the constraints whose rows ``problem`` holds, in its order (a contact's
    normal velocity into the plane, a bilateral row's velocity error).
    """
    u = problem.J @ v
    violation = 0.0
    for spec, rows in zip(bound, problem.slices, strict=True):
        if isinstance(spec, PlaneContact):
            normal = u[rows][2::3]  # the normal row is each point's last
            violation = max(violation, float(-normal.min(initial=0.0)))
        else:
            violation = max(violation, float(np.abs(u[rows]).max(initial=0.0)))
    return violation > tolerance


def constraint_records(bound: Sequence[Constraint],
                       samples: Sequence[ConstraintForces]) -> dict[str, Any]:
    """The trajectory's constraint arrays ``{"0": (N, ...), ...}`` and their metadata."""
    arrays = {str(i): np.array([forces[i] for forces in samples], dtype=np.float64)
              for i in range(len(bound))}
    meta = [{"index": i, "kind": type(spec).__name__, "frame": spec.frame,
             "shape": list(arrays[str(i)].shape[1:]), **_points(spec)}
            for i, spec in enumerate(bound)]
    return {"arrays": arrays, "meta": meta}


def _points(spec: Constraint) -> dict[str, Any]:
    """Where a constraint's forces act, in its frame [m] (for the HTML export's arrows)."""
    if isinstance(spec, PlaneContact):
        return {"points": spec.points.tolist()}
    if isinstance(spec, PointAnchor):
        return {"point": spec.point.tolist()}
    return {}
