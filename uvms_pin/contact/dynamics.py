"""Forward dynamics under constraints, with the fluid inside ``M`` and ``h``.

``M(q) a + h(q, v) = tau + J^T lambda`` with ``M`` the system's mass matrix including
the added mass and ``h`` every other term of the project (rigid and added-mass
Coriolis, drag, buoyancy, gravity, the current), ``J`` the constraints' Jacobian from
Pinocchio's constraint models (:mod:`uvms_pin.contact.problem`). The rows are asked

    J a + J_dot v + kd J v + kp e = 0      (bilateral; e the position error)

and, for a contact point, the same free acceleration ``g`` enters Pinocchio's conic
problem: ``lambda`` in the Coulomb cone, ``G lambda + g`` in its dual (with de Saxce's
correction), complementary, ``G = J M^-1 J^T`` the Delassus operator
(``pin.DelassusOperatorDense``) and ``g = J M^-1 (tau - h) + J_dot v + kd J v + kp e``,
solved by ``pin.ADMMConstraintSolver``. Bilateral constraints alone are solved exactly
(``G lambda = -g`` by Cholesky), after refusing a rank-deficient ``J`` (redundant).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pinocchio as pin
import scipy.linalg
from numpy.typing import ArrayLike, NDArray

from uvms_pin._arrays import as_vector
from uvms_pin.contact.binding import bind_constraints
from uvms_pin.contact.errors import ContactError
from uvms_pin.contact.forces import ConstraintForces, constraint_forces
from uvms_pin.contact.problem import ConstraintProblem, build_problem
from uvms_pin.contact.settings import DEFAULT_SETTINGS, ContactSettings
from uvms_pin.contact.specs import Constraint

__all__ = ["constrained_forward_dynamics"]

FloatArray = NDArray[np.float64]


def _check_rank(problem: ConstraintProblem, settings: ContactSettings,
                bound: tuple[Constraint, ...]) -> None:
    singular = np.linalg.svd(problem.J, compute_uv=False)
    if problem.J.shape[0] > problem.J.shape[1]:  # more rows than degrees of freedom
        singular = np.append(singular, 0.0)
    if singular.size and singular[-1] <= settings.rank_tolerance * max(singular[0], 1e-300):
        frames = ", ".join(f"'{spec.frame}'" for spec in bound)
        raise ContactError(f"redundant constraints on frames {frames}: their Jacobian has "
                           f"rank < {problem.J.shape[0]} rows (smallest singular value "
                           f"{singular[-1]:.3g})")


def _solve_exact(G: FloatArray, g: FloatArray) -> tuple[FloatArray, tuple[str, int, float]]:
    lam = -scipy.linalg.cho_solve(scipy.linalg.cho_factor(G), g)
    return lam, ("exact", 0, float(np.abs(G @ lam + g).max(initial=0.0)))


def _solve_admm(G: FloatArray, g: FloatArray, problem: ConstraintProblem,
                settings: ContactSettings) -> tuple[FloatArray, tuple[str, int, float]]:
    solver = pin.ADMMConstraintSolver(G.shape[0])
    options = pin.ADMMSolverSettings()
    options.max_iterations = settings.max_iterations
    options.absolute_feasibility_tol = settings.tolerance
    options.absolute_complementarity_tol = settings.tolerance
    options.relative_feasibility_tol = 0.0
    options.relative_complementarity_tol = 0.0
    result = pin.ADMMSolverResult()
    solver.solve(pin.DelassusOperatorDense(G), g, problem.models, problem.datas, options,
                 result)
    lam = np.zeros(G.shape[0])
    result.retrievePrimalSolution(lam)
    residual = max(result.primal_feasibility, result.dual_feasibility, result.complementarity)
    if not result.converged or not np.all(np.isfinite(lam)):
        raise ContactError(f"contact problem not solved: ADMM stopped after "
                           f"{result.iterations} iterations at residual {residual:.3g} "
                           f"(tolerance {settings.tolerance:.3g}); infeasible constraints?")
    return lam, ("admm", int(result.iterations), float(residual))


def solve_rows(G: FloatArray, g: FloatArray, problem: ConstraintProblem,
               settings: ContactSettings, specs: Sequence[object]
               ) -> tuple[FloatArray, tuple[str, int, float]]:
    """The rows' multipliers of ``G lambda + g`` (its complementarity problem) and stats.

    Bilateral rows only: ``G lambda = -g`` exactly, after the rank check of ``J``; with a
    contact: Pinocchio's ADMM with the Coulomb cones. The accelerations' solve here and the
    impulses of the constrained step (:mod:`uvms_pin.sim.constrained`) share it.
    """
    if problem.unilateral:
        return _solve_admm(G, g, problem, settings)
    _check_rank(problem, settings, specs)  # type: ignore[arg-type]
    return _solve_exact(G, g)


def solve_accelerations(M: FloatArray, rhs: FloatArray, problem: ConstraintProblem,
                        v: FloatArray, settings: ContactSettings,
                        specs: Sequence[object]) -> tuple[FloatArray, FloatArray,
                                                          tuple[str, int, float]]:
    """``(a, lambda, stats)`` of ``M a = rhs + J^T lambda`` under the problem's rows.

    ``rhs = tau - h``; the rows ask ``J a + drift + kd J v + kp e = 0`` (bilateral: exact,
    rank-checked) or Pinocchio's conic problem (contacts: ADMM). The robot's and the
    environment's dynamics (:mod:`uvms_pin.contact.valve_dynamics`) share it.
    """
    chol = scipy.linalg.cho_factor(M)
    a_free = scipy.linalg.cho_solve(chol, rhs)
    if problem.J.shape[0] == 0:
        return a_free, np.zeros(0), ("exact", 0, 0.0)
    g = (problem.J @ a_free + problem.drift + settings.kd * (problem.J @ v)
         + settings.kp * problem.position_error)
    G = problem.J @ scipy.linalg.cho_solve(chol, problem.J.T)
    lam, stats = solve_rows(G, g, problem, settings, specs)
    return a_free + scipy.linalg.cho_solve(chol, problem.J.T @ lam), lam, stats


def constrained_forward_dynamics(
    uvms: object,
    q: ArrayLike,
    v: ArrayLike,
    tau: ArrayLike,
    constraints: Sequence[Constraint],
    settings: ContactSettings = DEFAULT_SETTINGS,
) -> tuple[FloatArray, ConstraintForces]:
    """The accelerations and constraint forces of ``uvms`` under ``constraints``.

    Args:
        uvms: The :class:`~uvms_pin.UVMS`.
        q: Configuration (nq,).
        v: Generalized velocity (nv,) [m/s, rad/s].
        tau: Generalized force (nv,) [N, N m].
        constraints: Weld, PointAnchor and PlaneContact specifications (a target left
            None is taken at ``q``: bind them once with
            :func:`~uvms_pin.contact.binding.bind_constraints` to hold a target).
        settings: Baumgarte gains and the contact solver's tolerance.

    Returns:
        ``(a, forces)``: the acceleration (nv,) and the
        :class:`~uvms_pin.contact.forces.ConstraintForces` (one array per constraint).

    Raises:
        ContactError: a constraint is invalid for the model, redundant, or the contact
            problem is not solved to ``settings.tolerance``.
        StateError: a state argument is invalid.
    """
    M = uvms.mass_matrix(q)  # type: ignore[attr-defined]
    h = uvms.nonlinear_effects(q, v)  # type: ignore[attr-defined]
    q = uvms.check_configuration(q)  # type: ignore[attr-defined]
    v, tau = as_vector("v", v, uvms.nv), as_vector("tau", tau, uvms.nv)  # type: ignore[attr-defined]
    bound = bind_constraints(uvms, constraints, q)
    model, data = uvms.model, uvms.data  # type: ignore[attr-defined]
    problem = build_problem(model, data, bound, q, v)
    a, lam, stats = solve_accelerations(M, tau - h, problem, v, settings, bound)
    if not np.all(np.isfinite(a)):
        raise ContactError("constrained dynamics not finite: the constraints are "
                           "infeasible at this state")
    return a, constraint_forces(model, data, bound, problem, lam, stats)
