"""The constraint forces of a solve, one array per constraint, in stated frames."""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from uvms_pin.contact.problem import ConstraintProblem
from uvms_pin.contact.specs import Constraint, PlaneContact, PointAnchor, Weld

__all__ = ["ConstraintForces", "constraint_forces"]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class ConstraintForces:
    """The forces of the constraints on the robot, in the order the constraints were given.

    ``forces[i]`` is the force of ``constraints[i]``: a :class:`Weld`'s wrench on the
    robot at its frame, LOCAL, linear first (6,) [N, N m]; a :class:`PointAnchor`'s
    force on the robot at its point, world frame (3,) [N]; a :class:`PlaneContact`'s
    force on the robot at each of its points, world frame (n, 3) [N] (zero for a point
    not in contact).

    Attributes:
        values: The arrays, one per constraint.
        constraints: The bound constraints (targets fixed), in the same order.
        solver: ``"exact"`` (bilateral only: the Delassus system solved by Cholesky) or
            ``"admm"`` (Pinocchio's ``ADMMConstraintSolver``).
        iterations: The solver's iterations (0 for ``"exact"``).
        residual: The solver's largest residual at the end (primal, dual,
            complementarity; for ``"exact"`` the rows' ``|J a + J_dot v + stab|``).
        multipliers: The rows' forces ``lambda`` as Pinocchio orders them (m,).
    """

    values: tuple[FloatArray, ...]
    constraints: tuple[Constraint, ...]
    solver: str
    iterations: int
    residual: float
    multipliers: FloatArray

    def __getitem__(self, index: int) -> FloatArray:
        return self.values[index]

    def __len__(self) -> int:
        return len(self.values)

    def __iter__(self) -> Iterator[FloatArray]:
        return iter(self.values)


def _value(spec: Constraint, lam: FloatArray, active: FloatArray, oMf: pin.SE3) -> FloatArray:
    if isinstance(spec, Weld):
        c1Mc2 = spec.placement.actInv(oMf)
        return np.array(c1Mc2.action.T @ lam)
    if isinstance(spec, PointAnchor):
        return np.array(lam)
    assert isinstance(spec, PlaneContact)
    out = np.zeros((len(spec.points), 3))
    out[active] = lam.reshape(-1, 3) @ spec.rotation.T
    return out


def constraint_forces(model: pin.Model, data: pin.Data, bound: tuple[Constraint, ...],
                      problem: ConstraintProblem, lam: FloatArray,
                      stats: tuple[str, int, float]) -> ConstraintForces:
    """The per-constraint forces from the rows' ``lam`` (``data`` at the solved state)."""
    values = tuple(
        _value(spec, lam[rows], active, data.oMf[model.getFrameId(spec.frame)])
        for spec, rows, active in zip(bound, problem.slices, problem.active, strict=True))
    return ConstraintForces(values, bound, stats[0], stats[1], stats[2], np.array(lam))
