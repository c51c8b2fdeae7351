"""Batch rollouts: B independent RK4 runs under constant generalized forces.

``uvms_pin.sim.rollout(uvms, Q0, V0, TAU, dt, n_steps)`` integrates
``M a + h = TAU[b]`` from ``(Q0[b], V0[b])`` for ``n_steps`` RKMK4 steps of ``dt``
(the method of :func:`uvms_pin.sim.simulate`, :func:`uvms_pin.sim.integrators.rkmk4_step`)
and returns every state, like ``mujoco.rollout``. Row b equals
``simulate(uvms, Q0[b], V0[b], n_steps * dt, controller=lambda t, q, v: TAU[b],
dt=dt)`` when ``n_steps * dt / n_steps == dt`` (simulate's step is
``duration / n_steps``).

The runs are one call of the compiled core (:attr:`uvms_pin.UVMS.core`,
:meth:`uvms_pin.dynamics.fast.FastDynamics.rollout`: the RKMK4 stepper of
``stepper.hpp``, every step recorded, the rows split over C++ threads with a
workspace each). A row the compiled stepper stops (a state it refuses, or a
diverging run) continues from that step with simulate's Python step, which
normalizes a drifting quaternion or raises simulate's errors naming the row.
"""

from __future__ import annotations

import math
import numbers
import operator

import numpy as np
from numpy.typing import ArrayLike, NDArray

from uvms_pin._threads import check_threads
from uvms_pin.dynamics.batch import check_rows, check_states
from uvms_pin.errors import SimulationArgumentError, SimulationError, UVMSError
from uvms_pin.limits import MAX_SAMPLES
from uvms_pin.sim.drive import Drive
from uvms_pin.sim.fin_drive import warn_without_fins
from uvms_pin.sim.integrators import rkmk4_step
from uvms_pin.system import UVMS

__all__ = ["rollout", "MAX_SPEED"]

FloatArray = NDArray[np.float64]

MAX_SPEED = 1.0e3
"""Largest accepted |v| entry [m/s or rad/s] of a rollout: simulate's default ``max_speed``."""


def _check_step(dt: object) -> float:
    h = float(dt) if isinstance(dt, numbers.Real) and not isinstance(dt, bool) else math.nan
    if not (math.isfinite(h) and h > 0.0):
        raise SimulationArgumentError(f"dt must be finite and > 0 [s], got {dt!r}")
    return h


def _check_count(n_steps: object) -> int:
    try:
        if isinstance(n_steps, bool):
            raise TypeError
        n = operator.index(n_steps)  # type: ignore[call-overload]
    except TypeError:
        raise SimulationArgumentError(f"n_steps must be an integer >= 1, got {n_steps!r}") from None
    if n < 1:
        raise SimulationArgumentError(f"n_steps must be an integer >= 1, got {n}")
    return int(n)


def _run_row(uvms: UVMS, row: int, tau: FloatArray, h: float, Q: FloatArray,
             V: FloatArray, start: int = 0) -> None:
    """Fill Q[start + 1:], V[start + 1:] of one row ((n_steps + 1, nq), (n_steps + 1, nv)).

    Step by step from (Q[start], V[start]): the compiled step, or simulate's Python
    step where the compiled one refuses.
    """
    fast = uvms.core
    thrust = np.zeros(6)
    times, points = np.zeros(0), np.zeros((0, uvms.nv - 6))
    run: Drive | None = None
    for k in range(start, Q.shape[0] - 1):
        q, v = Q[k + 1], V[k + 1]  # contiguous rows: the compiled step works in place
        q[:] = Q[k]
        v[:] = V[k]
        status, _ = fast.rk4_run(q, v, k, h, 1, tau, thrust, times, points, MAX_SPEED)
        if status == 0:
            continue
        # simulate's Python step for a step the compiled loop refused: it normalizes
        # a drifting quaternion, or raises simulate's error for a diverging run
        if run is None:
            run = Drive(uvms, lambda t, q, v: tau, None, None, MAX_SPEED)
        try:
            q1, v1 = rkmk4_step(uvms.model, run.f, k * h, Q[k], V[k], h)
            run.check((k + 1) * h, q1, v1)
        except (UVMSError, FloatingPointError, np.linalg.LinAlgError) as exc:
            raise SimulationError(f"rollout row {row} failed in step {k + 1} "
                                  f"(t = {(k + 1) * h:.6g} s): {' '.join(str(exc).split())}",
                                  time=(k + 1) * h) from None
        q[:] = q1
        v[:] = v1


def rollout(uvms: UVMS, Q0: ArrayLike, V0: ArrayLike, TAU: ArrayLike, dt: float,
            n_steps: int, *, threads: int | None = None) -> tuple[FloatArray, FloatArray]:
    """B independent RK4 runs from (Q0[b], V0[b]) under the constant forces TAU[b].

    Args:
        uvms: The system.
        Q0: Initial configurations (B, nq), checked and normalized like
            :meth:`uvms_pin.UVMS.forward_dynamics_batch` does.
        V0: Initial velocities (B, nv) [m/s, rad/s].
        TAU: Constant generalized forces (B, nv) [N, N m], one per run.
        dt: RK4 step [s], finite and > 0.
        n_steps: Steps per run, an integer >= 1.
        threads: Worker threads, an integer from 1 to the cores this process may use
            (:func:`uvms_pin._threads.max_threads`); None: one per core, at most B.

    Returns:
        ``(Q, V)`` of shapes (B, n_steps + 1, nq) and (B, n_steps + 1, nv): every
        state, ``Q[:, 0] = Q0`` (normalized), ``Q[:, k]`` at ``t = k dt``.

    Raises:
        StateError: for bad Q0, V0, TAU or threads.
        SimulationError: for a bad dt or n_steps, more than ``UVMS_MAX_SAMPLES``
            states in all, or a run that diverges (|v| above :data:`MAX_SPEED` or not
            finite), naming the row and the step.
    """
    Q0, V0 = check_states(Q0, V0, uvms.nq, uvms.nv, "V0", "Q0")
    TAU = check_rows("TAU", TAU, uvms.nv, rows=Q0.shape[0], rows_of="Q0").copy()  # writeable
    warn_without_fins(uvms, "rollout")
    h = _check_step(dt)
    n = _check_count(n_steps)
    workers = check_threads(threads)
    B = Q0.shape[0]
    MAX_SAMPLES.check(B * (n + 1), SimulationError,
                      f"a rollout of {B} runs x {n + 1} states: ")
    Q, V, status, done = uvms.core.rollout(Q0, V0, TAU, h, n, MAX_SPEED, threads=workers)
    for b in np.flatnonzero(status):  # in row order: the lowest failing row's error
        _run_row(uvms, int(b), TAU[b], h, Q[b], V[b], start=int(done[b]))
    return Q, V
