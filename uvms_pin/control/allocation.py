"""Thrust allocation: thruster forces for a wanted vehicle wrench, within their limits.

``allocate(uvms, wrench, q)`` solves the bounded least-squares problem

    min_f  ||T(q) f - w||^2 + eps ||f||^2     s.t.  f_min <= f <= f_max

with ``T(q)`` the thrust configuration matrix (:meth:`uvms_pin.UVMS.thruster_matrix`,
6 x n, vehicle frame {0}), ``w = [R_C0; T_C0]`` the wanted wrench (eq. 40.11) and
the per-thruster force limits of the model (:class:`~uvms_pin.readers.thrusters.ThrusterSpec`).
``eps = 1e-9 * trace(T^T T) / n`` makes the problem strictly convex (with 8 thrusters
for 6 directions, or 4 for 4, the exact solutions form a set; eps picks the one of
least force, as the pseudo-inverse does, to a relative wrench error of ~1e-9).

Method (a documented closed form plus an active set, no QP library), in the
compiled core (``uvms_pin/native/src/allocation.hpp``, one call per allocation):

1. the unconstrained minimizer ``f* = (T^T T + eps I)^-1 T^T w`` (a Cholesky solve of
   the n x n matrix); when f* is within the limits it is the answer (the usual case);
2. otherwise block principal pivoting for bounds (Júdice & Pires 1994; a few
   small solves), and, should it cycle (after ``3 n`` passes), the primal active-set
   method for a strictly convex QP with bounds (Nocedal & Wright 2006, *Numerical
   Optimization*, Algorithm 16.3), which cannot: solve for the free thrusters with the
   others fixed, step to the first bound met, free a thruster whose multiplier has the
   wrong sign. Both end at the exact optimum (KKT to round-off), not an approximation.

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

from uvms_pin import native
from uvms_pin._arrays import as_vector
from uvms_pin.errors import StateError, UVMSError
from uvms_pin.readers.thrusters import ThrusterBank, ThrusterSpec
from uvms_pin.system import UVMS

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
        self._constant = uvms.thruster_geometry.constant_matrix is not None
        self._T = (np.ascontiguousarray(uvms.thruster_matrix(uvms.neutral()), dtype=np.float64)
                   if self._constant else None)
        self._curves = _packed_curves(self.specs)
        self._command_limits = (np.ascontiguousarray(self.bank.min_command, dtype=np.float64),
                                np.ascontiguousarray(self.bank.max_command, dtype=np.float64))
        self._pivot_passes = 3 * len(self.specs)

    def allocate(self, wrench: ArrayLike, q: ArrayLike | None = None) -> Allocation:
        """Forces for ``wrench`` ([R_C0; T_C0] in {0} [N, N m], (6,)) at configuration q.

        ``q`` is needed only when a thruster is on an arm link (default: the
        neutral configuration).
        """
        w = as_vector("wrench", wrench, 6)
        T = self._T
        if T is None:
            T = np.ascontiguousarray(
                self.uvms.thruster_matrix(self.uvms.neutral() if q is None else q),
                dtype=np.float64)
        n = len(self.specs)
        forces, commands, achieved = np.empty(n), np.empty(n), np.empty(6)
        at_limit = np.empty(n, dtype=np.int8)
        status = native.allocate(T, w, self.lower, self.upper, REGULARIZATION,
                                 self._pivot_passes, *self._curves, *self._command_limits,
                                 forces, commands, achieved, at_limit)
        if status == native.NOT_FINITE:  # w and T are finite: the forces overflowed
            raise StateError(f"wrench {w.tolist()} is too large: the thruster forces that "
                             f"give it overflow (largest component {np.abs(w).max():.3g}; "
                             "unbounded thrusters follow any wrench up to that)")
        if status != native.OK:
            raise UVMSError(f"internal: the compiled allocation returned status "
                            f"{native.STATUS[status]} for the wrench {w.tolist()}")
        limited = at_limit.astype(bool)
        return Allocation(forces, commands, achieved, w.copy(), bool(limited.any()), limited)

    def commands(self, forces: FloatArray) -> FloatArray:
        """Commands of thruster forces [N] (inverse thrust curves), within the limits."""
        return self.bank.commands(forces)


def _packed_curves(specs: tuple[ThrusterSpec, ...]) -> tuple[NDArray[np.int64], FloatArray,
                                                              FloatArray]:
    """The inverse thrust curves for the core: (starts (n + 1,), thrusts, commands).

    Thruster k's table is entries ``starts[k] .. starts[k + 1] - 1`` of the thrusts [N]
    and commands; an empty range is a thruster without a curve (command = force).
    """
    starts = [0]
    thrust: list[float] = []
    command: list[float] = []
    for spec in specs:
        if spec.curve is not None:
            thrust += spec.curve.thrust
            command += spec.curve.command
        starts.append(len(thrust))
    return (np.array(starts, dtype=np.int64), np.array(thrust, dtype=np.float64),
            np.array(command, dtype=np.float64))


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
        StateError: for a wrench that is not 6 finite numbers, or one so large that the
            forces giving it overflow (unbounded thrusters).
    """
    allocator = _ALLOCATORS.get(uvms)
    if allocator is None:
        with _LOCK:
            allocator = _ALLOCATORS.get(uvms)
            if allocator is None:
                allocator = Allocator(uvms)
                _ALLOCATORS[uvms] = allocator
    return allocator.allocate(wrench, q)
