"""The checks of a batch of N states, at the API's boundary (before the compiled batch).

A batch is a stack of rows, one state per row: configurations ``Q`` (N, nq),
velocities ``V``, forces ``TAU`` or accelerations ``A`` (N, nv). Each stack is
checked once as a whole (shape, row count, finiteness, unit quaternions) and
handed to the compiled core as one C-contiguous float64 array; the core then
trusts it (:mod:`uvms_pin.dynamics.fast`) and returns one status per row, which
:func:`raise_for_status` turns into the project's one-line errors.

Used by the batch methods of :class:`uvms_pin.UVMS` (:class:`BatchMethods`) and by
:func:`uvms_pin.sim.rollout`.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike, NDArray

from uvms_pin._arrays import QUATERNION_TOLERANCE, UNIT_EXACT, as_float_array
from uvms_pin._finite import too_large_message
from uvms_pin._threads import check_threads
from uvms_pin.errors import StateError, UVMSError
from uvms_pin.native import NOT_FINITE, NOT_POSITIVE_DEFINITE

if TYPE_CHECKING:
    from uvms_pin.dynamics.fast import FastDynamics

__all__ = [
    "BatchMethods",
    "check_rows",
    "check_configurations",
    "check_states",
    "raise_for_status",
]

FloatArray = NDArray[np.float64]


def check_rows(name: str, value: ArrayLike, width: int, rows: int | None = None,
               rows_of: str = "Q") -> FloatArray:
    """A stack of N rows (N, width) as a C-contiguous float64 array, checked as a whole.

    Args:
        name: The argument's name in the messages (``"V"``, ``"TAU"``).
        value: The stack, any array-like that converts exactly.
        width: Entries per row (nq or nv).
        rows: Required row count (that of ``rows_of``); None: any.
        rows_of: Name of the argument that sets ``rows``.

    Raises:
        StateError: for a bad shape, a row count that differs from ``rows_of``'s, or
            non-finite entries (naming up to ten rows).
    """
    arr = as_float_array(name, value, f"an (N, {width}) array of numbers")  # C-contiguous
    if arr.ndim != 2 or arr.shape[1] != width:
        raise StateError(f"{name} must have shape (N, {width}), got {arr.shape}")
    if rows is not None and arr.shape[0] != rows:
        raise StateError(f"{rows_of} has {rows} rows but {name} has {arr.shape[0]}")
    if not np.all(np.isfinite(arr)):
        bad = np.flatnonzero(~np.all(np.isfinite(arr), axis=1))[:10].tolist()
        raise StateError(f"{name} has non-finite entries in rows {bad}")
    return arr


def check_configurations(Q: ArrayLike, nq: int, name: str = "Q") -> FloatArray:
    """Rows checked like :meth:`uvms_pin.UVMS.check_configuration`, each normalized as it would be.

    A quaternion ``Q[k, 3:7]`` off unit norm by more than
    :data:`~uvms_pin._arrays.QUATERNION_TOLERANCE` is refused; one off by more than
    :data:`~uvms_pin._arrays.UNIT_EXACT` is normalized (in a copy), with the single
    call's arithmetic, so that a batch row equals the single call bit for bit.
    """
    Q = check_rows(name, Q, nq)
    x, y, z, w = Q[:, 3], Q[:, 4], Q[:, 5], Q[:, 6]
    norm2 = x * x + y * y + z * z + w * w  # the single call's arithmetic, row by row
    norms = np.sqrt(norm2)
    bad = np.abs(norms - 1.0) > QUATERNION_TOLERANCE
    if np.any(bad):
        rows = np.flatnonzero(bad)[:10].tolist()
        raise StateError(f"{name}[:, 3:7] (vehicle quaternions) must have unit norm; "
                         f"rows {rows} "
                         f"have norms {norms[rows].tolist()}")
    off = np.abs(norm2 - 1.0) > UNIT_EXACT
    if np.any(off):
        Q = Q.copy()
        Q[off, 3:7] /= norms[off, None]
    return Q


def check_states(Q: ArrayLike, V: ArrayLike, nq: int, nv: int, name: str = "V",
                 q_name: str = "Q") -> tuple[FloatArray, FloatArray]:
    """``(Q, V)``: configurations by :func:`check_configurations`, velocities of as many rows."""
    Q = check_configurations(Q, nq, q_name)
    return Q, check_rows(name, V, nv, rows=Q.shape[0], rows_of=q_name)


def raise_for_status(status: NDArray[np.int64], **inputs: FloatArray) -> None:
    """Raise for the rows the compiled batch refused; nothing when every row is OK.

    Rows whose results overflow (status NOT_FINITE) raise StateError naming the
    first such row and its largest input; other refusals cannot happen after
    the checks.

    Args:
        status: One status per row (N,), from the compiled batch.
        **inputs: The checked stacks by argument name (``Q=Q, V=V``), (N, ...) each.
    """
    bad = np.flatnonzero(status)
    if not bad.size:
        return
    if np.any(status[bad] == NOT_POSITIVE_DEFINITE):
        rows = bad[status[bad] == NOT_POSITIVE_DEFINITE][:10].tolist()
        raise UVMSError(f"the mass matrix is not positive-definite in rows {rows}")
    overflow = bad[status[bad] == NOT_FINITE]
    if overflow.size:
        row = int(overflow[0])
        message = too_large_message(**{name: x[row] for name, x in inputs.items()})
        raise StateError(f"row {row} (of {overflow.size} such rows): {message}")
    raise UVMSError(  # pragma: no cover - the batch checks above raise first
        f"internal: the compiled batch refused rows {bad[:10].tolist()} "
        f"(status {status[bad[:10]].tolist()})")


class BatchMethods:
    """The batch methods of :class:`uvms_pin.UVMS` (mixed into it).

    Written against the system's public interface only: ``core`` (the compiled
    :class:`~uvms_pin.dynamics.fast.FastDynamics`), ``nq`` and ``nv``.
    """

    # provided by uvms_pin.UVMS (its public interface); annotations only
    core: FastDynamics
    nq: int
    nv: int

    def forward_dynamics_batch(self, Q: ArrayLike, V: ArrayLike, TAU: ArrayLike, *,
                               threads: int | None = None) -> FloatArray:
        """:meth:`forward_dynamics` for N states: rows of Q (N, nq), V, TAU (N, nv).

        The inputs are checked once for the whole batch
        (:mod:`uvms_pin.dynamics.batch`); the states are then split over ``threads``
        worker threads (None: one per core; an integer from 1 to the cores this
        process may use, :func:`uvms_pin._threads.max_threads`), each running the
        compiled dynamics with its own workspace. Returns A (N, nv), equal to the
        single calls state by state for any ``threads``.
        """
        workers = check_threads(threads)
        Q, V = check_states(Q, V, self.nq, self.nv)
        TAU = check_rows("TAU", TAU, self.nv, rows=Q.shape[0])
        A, status = self.core.forward_batch(Q, V, TAU, threads=workers)
        raise_for_status(status, Q=Q, V=V, TAU=TAU)
        return A

    def inverse_dynamics_batch(self, Q: ArrayLike, V: ArrayLike, A: ArrayLike, *,
                               threads: int | None = None) -> FloatArray:
        """:meth:`inverse_dynamics` for N states; returns TAU (N, nv).

        ``threads`` as in :meth:`forward_dynamics_batch`.
        """
        workers = check_threads(threads)
        Q, V = check_states(Q, V, self.nq, self.nv)
        A = check_rows("A", A, self.nv, rows=Q.shape[0])
        TAU, status = self.core.inverse_batch(Q, V, A, threads=workers)
        raise_for_status(status, Q=Q, V=V, A=A)
        return TAU

    def mass_matrix_batch(self, Q: ArrayLike, *, threads: int | None = None) -> FloatArray:
        """:meth:`mass_matrix` for N configurations; returns (N, nv, nv).

        ``threads`` as in :meth:`forward_dynamics_batch`.
        """
        workers = check_threads(threads)
        Q = check_configurations(Q, self.nq)
        M, _, status = self.core.terms_batch(Q, np.zeros((Q.shape[0], self.nv)),
                                              threads=workers)
        raise_for_status(status, Q=Q)
        return M

    def nonlinear_effects_batch(self, Q: ArrayLike, V: ArrayLike, *,
                                threads: int | None = None) -> FloatArray:
        """:meth:`nonlinear_effects` for N states; returns H (N, nv).

        ``threads`` as in :meth:`forward_dynamics_batch`.
        """
        workers = check_threads(threads)
        Q, V = check_states(Q, V, self.nq, self.nv)
        _, H, status = self.core.terms_batch(Q, V, threads=workers)
        raise_for_status(status, Q=Q, V=V)
        return H
