"""Thrust allocation: thruster forces for a wanted vehicle wrench, within their limits.

``allocate(uvms, wrench, q)`` solves the bounded least-squares problem

    min_f  ||T(q) f - w||^2 + eps ||f||^2     s.t.  f_min <= f <= f_max

with ``T(q)`` the thrust configuration matrix (:meth:`uvms_pin.UVMS.thruster_matrix`,
6 x n, vehicle frame {0}), ``w = [R_C0; T_C0]`` the wanted wrench (eq. 40.11) and
the per-thruster force limits of the model (:class:`~uvms_pin.urdf.thrusters.ThrusterSpec`).
``eps = 1e-9 * trace(T^T T) / n`` makes the problem strictly convex (with 8 thrusters
for 6 directions, or 4 for 4, the exact solutions form a set; eps picks the one of
least force, as the pseudo-inverse does, to a relative wrench error of ~1e-9).

Method (a documented closed form plus an active set, no QP library):

1. the unconstrained minimizer ``f* = (T^T T + eps I)^-1 T^T w`` (for thrusters on the
   vehicle the matrix ``K = (T^T T + eps I)^-1 T^T`` is computed once); when f* is
   within the limits it is the answer (the usual case, a 6-column matrix product);
2. otherwise block principal pivoting for bounds (Júdice & Pires 1994; a few
   small solves), and, should it cycle, the primal active-set method for a strictly
   convex QP with bounds (Nocedal & Wright 2006, *Numerical Optimization*, Algorithm
   16.3), which cannot: solve for the free thrusters with the others fixed, step to
   the first bound met, free a thruster whose multiplier has the wrong sign. Both
   end at the exact optimum (KKT to round-off), not an approximation.

The result (:class:`Allocation`) gives the forces [N], the commands through the
thrust curves where given, the achieved wrench ``T f`` and whether a limit bound.
A thruster on an arm link also pushes the joints; allocation only asks for the
vehicle wrench (the first six rows of the generalized matrix).
"""

from __future__ import annotations

import threading
import weakref
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from uvms_pin._arrays import as_vector
from uvms_pin.errors import UVMSError
from uvms_pin.system import UVMS
from uvms_pin.urdf.thrusters import ThrusterBank

__all__ = ["Allocation", "Allocator", "AllocationError", "allocate"]

FloatArray = NDArray[np.float64]

REGULARIZATION = 1e-9
"""eps / (trace(T^T T) / n): the least-force tie-break of the allocation."""


class AllocationError(UVMSError, ValueError):
    """Allocation is asked of a model without thrusters, or with a bad wrench."""


@dataclass(frozen=True)
class Allocation:
    """Thruster forces for a wrench.

    Attributes:
        forces: Force of each thruster [N], (n,), within its limits.
        commands: Command of each thruster (through its thrust curve; the force
            itself without one), (n,).
        wrench: Achieved wrench ``T(q) forces`` in {0} [N, N m], (6,).
        requested: The wanted wrench in {0} [N, N m], (6,).
        saturated: True when a thruster ends on a force limit: the least-force
            solution was outside the limits. With spare thrusters (8 for 6
            directions) the wrench may still be met exactly by another split;
            otherwise ``wrench`` is the closest reachable one (see ``residual``).
        at_limit: Which thrusters end on a limit, (n,) bool.
    """

    forces: FloatArray
    commands: FloatArray
    wrench: FloatArray
    requested: FloatArray
    saturated: bool
    at_limit: NDArray[np.bool_]

    @property
    def residual(self) -> float:
        """``||wrench - requested||`` [mixed N and N m]."""
        return float(np.linalg.norm(self.wrench - self.requested))


class Allocator:
    """Allocation for one model (precomputes what does not depend on q).

    Safe to share between threads: it holds read-only arrays.

    Args:
        uvms: A model with thrusters.
    """

    def __init__(self, uvms: UVMS):
        if not uvms.thrusters:
            raise AllocationError(f"model '{uvms.description.robot_name}' has no thrusters "
                                  "(add <thruster> elements, docs/control.md)")
        self.uvms = uvms
        self.specs = uvms.thrusters
        self.bank = ThrusterBank(self.specs)
        self.lower = self.bank.min_force
        self.upper = self.bank.max_force
        self._constant = uvms._thruster_table()[1] is not None
        if self._constant:
            self._T = uvms.thruster_matrix(uvms.neutral())
            self._H, self._K = self._factors(self._T)
        self._bits = 1 << np.arange(len(self.specs), dtype=np.int64)
        self._passes: dict[int, tuple[FloatArray, FloatArray]] = {}

    @staticmethod
    def _factors(T: FloatArray) -> tuple[FloatArray, FloatArray]:
        n = T.shape[1]
        H = T.T @ T
        H += (REGULARIZATION * max(np.trace(H), 1e-300) / n) * np.eye(n)
        return H, np.linalg.solve(H, T.T)

    def allocate(self, wrench: ArrayLike, q: ArrayLike | None = None) -> Allocation:
        """Forces for ``wrench`` ([R_C0; T_C0] in {0} [N, N m], (6,)) at configuration q.

        ``q`` is needed only when a thruster is on an arm link (default: the
        neutral configuration).
        """
        w = as_vector("wrench", wrench, 6)
        if self._constant:
            T, H, K = self._T, self._H, self._K
        else:
            T = self.uvms.thruster_matrix(self.uvms.neutral() if q is None else q)
            H, K = self._factors(T)
        f = K @ w
        lo, hi = self.lower, self.upper
        if (f < lo).any() or (f > hi).any():
            g = T.T @ w
            solved = (self._pivot_constant(g, f) if self._constant
                      else _block_pivoting(H, g, lo, hi, f))
            if solved is None:  # no convergence in its pass limit: the monotone method
                solved = _box_qp(H, g, lo, hi, f)
            f = solved
            at_limit = (f <= lo) | (f >= hi)
        else:
            at_limit = np.zeros(f.shape[0], dtype=bool)
        return Allocation(f, self.bank.commands(f), T @ f, w.copy(), bool(at_limit.any()),
                          at_limit)

    def _pass_matrices(self, at_bound: NDArray[np.bool_]) -> tuple[FloatArray, FloatArray]:
        """The pass matrices of a set of thrusters fixed on their bounds.

        ``f = A g + B b`` solves the QP with the thrusters ``at_bound`` fixed at the
        values ``b`` (zero elsewhere); built once per set (2^n sets at most).
        """
        key = int(at_bound @ self._bits)
        found = self._passes.get(key)
        if found is not None:
            return found
        H = self._H
        n = H.shape[0]
        free = ~at_bound
        A = np.zeros((n, n))
        B = np.diag(at_bound.astype(np.float64))
        if free.any():
            inv = np.linalg.inv(H[np.ix_(free, free)])
            A[np.ix_(free, free)] = inv
            B[np.ix_(free, at_bound)] = -inv @ H[np.ix_(free, at_bound)]
        self._passes[key] = (A, B)  # a benign race between threads: equal values
        return A, B

    def _pivot_constant(self, g: FloatArray, f_free: FloatArray) -> FloatArray | None:
        """:func:`_block_pivoting` with the per-set matrices cached (constant T)."""
        H, lo, hi = self._H, self.lower, self.upper
        at_lo = f_free < lo
        at_hi = f_free > hi
        for _ in range(3 * g.shape[0]):
            A, B = self._pass_matrices(at_lo | at_hi)
            f = A @ g + B @ np.where(at_lo, lo, np.where(at_hi, hi, 0.0))
            grad = H @ f - g
            free = ~(at_lo | at_hi)
            below = free & (f < lo)
            above = free & (f > hi)
            release = (at_lo & (grad < 0.0)) | (at_hi & (grad > 0.0))
            if not (below.any() or above.any() or release.any()):
                return f
            at_lo = (at_lo & ~release) | below
            at_hi = (at_hi & ~release) | above
        return None

    def commands(self, forces: FloatArray) -> FloatArray:
        """Commands of thruster forces [N] (inverse thrust curves), within the limits."""
        return self.bank.commands(forces)


def _block_pivoting(H: FloatArray, g: FloatArray, lo: FloatArray, hi: FloatArray,
                    f_free: FloatArray) -> FloatArray | None:
    """The box QP by block principal pivoting, or None after ``3 n`` passes.

    Júdice & Pires (1994), "A block principal pivoting algorithm for large-scale
    strictly monotone linear complementarity problems", for bounds: guess which
    thrusters sit on which bound, solve for the others, then move every free one
    outside its limits onto it and free every bound one whose multiplier has the
    wrong sign, all at once. A few passes as a rule; it can cycle, hence the limit (the
    caller then runs :func:`_box_qp`, which cannot).
    """
    at_lo = f_free < lo
    at_hi = f_free > hi
    f = np.empty_like(g)
    for _ in range(3 * g.shape[0]):
        free = ~(at_lo | at_hi)
        f[at_lo] = lo[at_lo]
        f[at_hi] = hi[at_hi]
        if free.any():
            fixed = ~free
            rhs = g[free] - H[np.ix_(free, fixed)] @ f[fixed]
            f[free] = np.linalg.solve(H[np.ix_(free, free)], rhs)
        grad = H @ f - g
        below = free & (f < lo)
        above = free & (f > hi)
        release = (at_lo & (grad < 0.0)) | (at_hi & (grad > 0.0))
        if not (below.any() or above.any() or release.any()):
            return f
        at_lo = (at_lo & ~release) | below
        at_hi = (at_hi & ~release) | above
    return None


def _box_qp(H: FloatArray, g: FloatArray, lo: FloatArray, hi: FloatArray,
            f_free: FloatArray) -> FloatArray:
    """``argmin 1/2 f^T H f - g^T f`` on ``lo <= f <= hi`` (H positive-definite).

    The primal active-set method (Nocedal & Wright 2006, Algorithm 16.3) specialized
    to bounds, started at ``clip(f_free)`` with the clipped entries in the working set.
    """
    n = g.shape[0]
    f = np.clip(f_free, lo, hi)
    fixed = (f_free < lo) | (f_free > hi)
    scale = 1e-12 * (1.0 + float(np.abs(g).max()) + float(np.abs(H).max()))
    for _ in range(10 * n + 10):
        grad = H @ f - g
        free = ~fixed
        p = np.zeros(n)
        if free.any():
            p[free] = -np.linalg.solve(H[np.ix_(free, free)], grad[free])
        if np.abs(p).max() <= scale * (1.0 + np.abs(f).max()):
            # multipliers of the fixed bounds: >= 0 at an optimum
            lam = np.where(f <= lo, grad, -grad)
            lam[free] = np.inf
            k = int(np.argmin(lam))
            if lam[k] >= -scale:
                return f
            fixed[k] = False
            continue
        with np.errstate(divide="ignore", invalid="ignore"):
            room = np.where(p > 0.0, (hi - f) / p, np.where(p < 0.0, (lo - f) / p, np.inf))
        room[fixed] = np.inf
        k = int(np.argmin(room))
        alpha = min(1.0, float(room[k]))
        f = f + alpha * p
        if alpha < 1.0:
            f[k] = hi[k] if p[k] > 0.0 else lo[k]
            fixed[k] = True
    raise UVMSError("internal: the allocation's active-set method did not converge")


_ALLOCATORS: weakref.WeakKeyDictionary[UVMS, Allocator] = weakref.WeakKeyDictionary()
_LOCK = threading.Lock()


def allocate(uvms: UVMS, wrench: ArrayLike, q: ArrayLike | None = None) -> Allocation:
    """Thruster forces for a vehicle wrench (see the module docstring).

    Args:
        uvms: A model with thrusters.
        wrench: Wanted ``[R_C0; T_C0]`` in {0} [N, N m], (6,).
        q: Configuration (nq,), needed when a thruster is on an arm link.

    Returns:
        The :class:`Allocation` (forces [N], commands, achieved wrench, saturation).

    Raises:
        AllocationError: for a model without thrusters.
        StateError: for a wrench that is not 6 finite numbers.
    """
    allocator = _ALLOCATORS.get(uvms)
    if allocator is None:
        with _LOCK:
            allocator = _ALLOCATORS.get(uvms)
            if allocator is None:
                allocator = Allocator(uvms)
                _ALLOCATORS[uvms] = allocator
    return allocator.allocate(wrench, q)
