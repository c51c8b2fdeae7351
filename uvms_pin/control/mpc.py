"""Model predictive control on a Crocoddyl shooting problem: one solve per control period.

``mpc = MPC(problem, control_period=0.02, iterations=2)``; each period
``u = mpc.solve(x, t)``:

1. with a :class:`~uvms_pin.control.DisturbanceObserver`, its estimate from the
   previous state, the control returned then and the measured x, set as the
   ``disturbance`` of every running and the terminal differential model (what the plant
   did not apply of that control, its thrust limits, is estimated with the rest);
2. the user's ``before_solve(t, x)`` (new references: a tip path, a station);
3. ``problem.x0 = x``; the initial guess: the previous solution shifted by ``shift``
   knots (default one: knots of one period), its last knot repeated, and ``xs[0] = x``
   (the first solve: x at every knot and the controls ``problem.quasiStatic`` gives,
   unless :meth:`MPC.warm_start` set a guess);
4. the solver (``crocoddyl.SolverFDDP``, or ``crocoddyl.SolverBoxFDDP`` with
   ``bounds=True``: the models' ``u_lb``/``u_ub``) for at most ``iterations``
   iterations (its stopping test ``stop_threshold`` may end it sooner);
5. the first control ``us[0]`` is returned; the wall time of the whole call (steps
   1 to 4) goes into :attr:`MPC.solve_times`.

Only Crocoddyl's interface is used (the problem, the solver, ``xs``/``us``, the
models' ``calc``), plus the ``disturbance`` attribute when an observer is given.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from uvms_pin.control.crocoddyl import OptimalControlError, crocoddyl
from uvms_pin.control.observer import DisturbanceObserver

__all__ = ["MPC", "MPCStats"]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class MPCStats:
    """Solve times of an MPC run against its period [s].

    Attributes:
        solves: Number of solves.
        p50_s: Median wall time of a solve [s].
        p95_s: 95th percentile [s].
        max_s: Largest [s].
        period_s: The control period [s].
        over_period: Solves longer than the period.
    """

    solves: int
    p50_s: float
    p95_s: float
    max_s: float
    period_s: float
    over_period: int


def _positive_int(name: str, value: object) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < 1:
        raise OptimalControlError(f"{name} must be a positive integer, got {value!r}")
    return int(value)


def _positive(name: str, value: object) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float, np.floating)) or not (
            np.isfinite(value) and value > 0):
        raise OptimalControlError(f"{name} must be a positive finite number, got {value!r}")
    return float(value)


def _vector(name: str, value: ArrayLike, size: int) -> FloatArray:
    x = np.asarray(value, dtype=np.float64)
    if x.shape != (size,) or not np.all(np.isfinite(x)):
        raise OptimalControlError(f"{name} must be {size} finite numbers, got shape {x.shape}")
    return x.copy()


class MPC:
    """Receding-horizon control on a ``crocoddyl.ShootingProblem`` (module docstring).

    Args:
        problem: The shooting problem (its running models' step is normally the period).
        control_period: Time between solves [s].
        iterations: Solver iterations per solve, at most (the fixed budget).
        bounds: Use ``crocoddyl.SolverBoxFDDP`` (the models' control bounds) instead of
            ``crocoddyl.SolverFDDP``.
        stop_threshold: The solver's ``th_stop`` (> 0, Crocoddyl's rule; a tiny one,
            1e-300, spends the whole budget every solve).
        shift: Knots the previous solution is shifted by per solve (< the knots).
        before_solve: Called as ``before_solve(t, x)`` before each solve (references).
        observer: A :class:`DisturbanceObserver` whose model has the step
            ``control_period``; its estimate is set on every model before each solve.

    Attributes:
        problem: The problem.
        solver: The solver (its ``xs``/``us`` the last solution).
        control_period: The period [s].
        iterations: The budget.
        observer: The observer or None.
        guess: The initial guess (xs, us) of the last solve (lists of copies).
    """

    def __init__(self, problem: Any, control_period: float, *, iterations: int = 2,
                 bounds: bool = False, stop_threshold: float = 1e-9, shift: int = 1,
                 before_solve: Callable[[float, FloatArray], None] | None = None,
                 observer: DisturbanceObserver | None = None):
        if not isinstance(problem, crocoddyl.ShootingProblem):
            raise OptimalControlError("problem must be a crocoddyl.ShootingProblem, got "
                                      f"{type(problem).__name__}")
        self.control_period = _positive("control_period", control_period)
        self.iterations = _positive_int("iterations", iterations)
        self.shift = _positive_int("shift", shift)
        if self.shift >= problem.T:
            raise OptimalControlError(f"shift must be below the problem's {problem.T} knots, "
                                      f"got {shift!r}")
        if not isinstance(bounds, bool):
            raise OptimalControlError(f"bounds must be True or False, got {bounds!r}")
        if isinstance(stop_threshold, bool) or not isinstance(stop_threshold, (int, float)) or (
                not np.isfinite(stop_threshold) or stop_threshold <= 0):
            raise OptimalControlError(f"stop_threshold must be a positive finite number, got "
                                      f"{stop_threshold!r}")
        if before_solve is not None and not callable(before_solve):
            raise OptimalControlError(f"before_solve must be callable, got {before_solve!r}")
        self._check_observer(problem, observer)
        self.problem = problem
        self.solver = (crocoddyl.SolverBoxFDDP if bounds else crocoddyl.SolverFDDP)(problem)
        self.solver.th_stop = float(stop_threshold)
        self.before_solve = before_solve
        self.observer = observer
        self.guess: tuple[list[FloatArray], list[FloatArray]] | None = None
        self._models = [*problem.runningModels, problem.terminalModel]
        self._nx = problem.nx
        self.reset()

    def _check_observer(self, problem: Any, observer: object) -> None:
        if observer is None:
            return
        if not isinstance(observer, DisturbanceObserver):
            raise OptimalControlError("observer must be a DisturbanceObserver, got "
                                      f"{type(observer).__name__}")
        if abs(observer.period - self.control_period) > 1e-9 * self.control_period:
            raise OptimalControlError(f"observer: its model's step {observer.period:g} s is not "
                                      f"the control period {self.control_period:g} s")
        for k, model in enumerate([*problem.runningModels, problem.terminalModel]):
            if not hasattr(getattr(model, "differential", None), "disturbance"):
                raise OptimalControlError(f"observer: knot {k}'s model has no differential "
                                          "model with a 'disturbance'")

    def reset(self) -> None:
        """Forget the previous solution, the solve times and the observer's estimate."""
        self._xs: list[FloatArray] | None = None
        self._us: list[FloatArray] | None = None
        self._last: tuple[FloatArray, FloatArray] | None = None
        self._times: list[float] = []
        self._iterations: list[int] = []
        self._t_next = 0.0
        if self.observer is not None:
            self.observer.reset()
            self.set_disturbance(np.zeros(self.observer.uvms.nv))

    def warm_start(self, xs: list[ArrayLike], us: list[ArrayLike]) -> None:
        """The initial guess of the next solve (knots + 1 states, knots controls)."""
        T = self.problem.T
        if len(xs) != T + 1 or len(us) != T:
            raise OptimalControlError(f"warm_start: {T + 1} states and {T} controls expected, "
                                      f"got {len(xs)} and {len(us)}")
        self._xs = [_vector(f"xs[{k}]", x, self._nx) for k, x in enumerate(xs)]
        self._us = [_vector(f"us[{k}]", u, m.nu)
                    for k, (u, m) in enumerate(zip(us, self.problem.runningModels, strict=True))]

    def set_disturbance(self, d: ArrayLike) -> None:
        """Set ``disturbance = d`` on every running and the terminal differential model."""
        for model in self._models:
            model.differential.disturbance = d

    def _initial_guess(self, x: FloatArray) -> tuple[list[FloatArray], list[FloatArray]]:
        if self._xs is None or self._us is None:
            xs = [x.copy() for _ in range(self.problem.T + 1)]
            # copies (np.array) while the list lives: the arrays Crocoddyl returns view
            # memory that goes with the list
            us = [np.array(u) for u in self.problem.quasiStatic(xs[:-1])]
        else:
            s = self.shift
            xs = [*self._xs[s:], *([self._xs[-1]] * s)]
            us = [*self._us[s:], *([self._us[-1]] * s)]
        xs[0] = x.copy()
        return xs, us

    def solve(self, x: ArrayLike, t: float | None = None) -> FloatArray:
        """One period: the control to apply now (module docstring), (nu,)."""
        start = time.perf_counter()
        x = _vector("x", x, self._nx)
        if t is None:
            t = self._t_next
        elif isinstance(t, bool) or not isinstance(t, (int, float)) or not np.isfinite(t):
            raise OptimalControlError(f"t must be a finite number [s], got {t!r}")
        if self.observer is not None and self._last is not None:
            self.set_disturbance(self.observer.update(*self._last, x))
        if self.before_solve is not None:
            self.before_solve(float(t), x.copy())
        self.problem.x0 = x
        xs, us = self._initial_guess(x)
        self.guess = ([a.copy() for a in xs], [a.copy() for a in us])
        self.solver.solve(xs, us, self.iterations, False)
        self._xs = [np.array(a) for a in self.solver.xs]
        self._us = [np.array(a) for a in self.solver.us]
        u = self._us[0].copy()
        self._last = (x, u.copy())
        self._t_next = float(t) + self.control_period
        self._iterations.append(int(self.solver.iter))
        self._times.append(time.perf_counter() - start)
        return u

    @property
    def solve_times(self) -> FloatArray:
        """Wall time of each :meth:`solve` [s] (a copy)."""
        return np.array(self._times)

    @property
    def solve_iterations(self) -> NDArray[np.int64]:
        """Solver iterations of each solve (at most ``iterations``)."""
        return np.array(self._iterations, dtype=np.int64)

    def stats(self) -> MPCStats:
        """p50 / p95 / max of the solve times against the period."""
        if not self._times:
            raise OptimalControlError("stats: no solve yet")
        times = self.solve_times
        return MPCStats(solves=len(times), p50_s=float(np.percentile(times, 50)),
                        p95_s=float(np.percentile(times, 95)), max_s=float(times.max()),
                        period_s=self.control_period,
                        over_period=int(np.sum(times > self.control_period)))
