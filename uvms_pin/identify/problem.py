"""The least-squares problem: residuals of every trial and their exact Jacobian.

:class:`Problem` maps the fit coordinates ``x`` of the fitted parameters (the others
held at their priors) to the stacked residuals of every trial (degrees, divided by the
IMU noise ``sigma_deg``) and their Jacobian, chained exactly:

* a dynamic parameter's column is ``d r / d(vehicle state) S``, with ``S`` the
  trajectory's sensitivity to the parameter
  (:func:`uvms_pin.sim.sensitivities.replay_sensitivities`, the step derivatives
  chained with the compiled derivative of the dynamics with respect to the
  parameter's direction, :mod:`uvms_pin.identify.model_at`);
* the IMU mounting angles move the initial attitude (the sensitivity's initial
  value, :func:`uvms_pin.identify.measurement.initial_attitude_derivative`) and the
  compared angles (:attr:`Residuals.d_mounting`);
* the clock shift moves the comparison times (:attr:`Residuals.d_shift`).

The trials are evaluated in a thread pool (``workers``): the compiled runs release
the GIL.
"""

from __future__ import annotations

import time
from collections.abc import Mapping, Sequence
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from uvms_pin.identify.model_at import ParametrizedModel
from uvms_pin.identify.parameters import ParameterSpec
from uvms_pin.identify.trials import Residuals, TrialSetup, initial_state, trial_residuals

__all__ = ["Problem", "Counters", "measurement_values"]

FloatArray = NDArray[np.float64]


@dataclass
class Counters:
    """How much work a fit did: residual-only and residual + Jacobian evaluations."""

    residuals: int = 0
    jacobians: int = 0
    wall_s: float = 0.0
    per_call: list[float] = field(default_factory=list)


def measurement_values(values: Mapping[str, float]) -> tuple[FloatArray, float]:
    """(IMU mounting rpy [rad], clock shift [s]) from a full set of values."""
    rpy = np.array([values.get(f"imu_{a}", 0.0) for a in ("roll", "pitch", "yaw")])
    return rpy, float(values.get("clock_shift", 0.0))


class Problem:
    """Residuals and Jacobian of an identification (module docstring).

    Args:
        model: The parametrized model.
        catalog: Every parameter, by name (the priors of those not fitted).
        fitted: The parameters the fit moves, in the order of ``x``.
        setups: The trials.
        dt: RK4 step [s]; output_dt: the simulation's sampling [s] (as the replay).
        sigma_deg: The IMU's noise [deg]: residuals are divided by it.
        mocap_weight: Weight of the mocap's attitude rows (0: the IMU alone).
        workers: Threads over trials (None: Python's default thread pool; 1: inline).
    """

    def __init__(self, model: ParametrizedModel, catalog: Mapping[str, ParameterSpec],
                 fitted: Sequence[ParameterSpec], setups: Sequence[TrialSetup], *, dt: float,
                 output_dt: float, sigma_deg: float = 1.0, mocap_weight: float = 0.0,
                 workers: int | None = None):
        self.model = model
        self.catalog = dict(catalog)
        self.fitted = list(fitted)
        self.setups = list(setups)
        self.dt, self.output_dt, self.sigma = dt, output_dt, sigma_deg
        self.mocap_weight = float(mocap_weight)
        self.workers = workers
        self.counters = Counters()

    @property
    def names(self) -> list[str]:
        """The fitted parameters' names (the order of ``x``)."""
        return [s.name for s in self.fitted]

    def values(self, x: Sequence[float]) -> dict[str, float]:
        """Every parameter's physical value: the fitted ones at ``x``, the others at their prior."""
        out = {name: spec.prior for name, spec in self.catalog.items()}
        out.update({s.name: s.value(float(xi)) for s, xi in zip(self.fitted, x)})
        return out

    def _map(self, fn: Any, items: Sequence[Any]) -> list[Any]:
        if self.workers == 1 or len(items) == 1:
            return [fn(i) for i in items]
        with ThreadPoolExecutor(max_workers=self.workers) as pool:
            return list(pool.map(fn, items))

    @property
    def shift_range(self) -> tuple[float, float] | None:
        """The clock shift's bounds [s] when it is fitted, else None."""
        for s in self.fitted:
            if s.target.quantity == "clock_shift":
                return s.lower, s.upper
        return None

    def simulate(self, x: Sequence[float], *, fixed: bool = True) -> list[Residuals]:
        """Each trial's residuals at ``x`` (plain compiled simulations, no Jacobian).

        ``fixed``: the samples compared are the fit's fixed set
        (:func:`trial_residuals`' ``shift_range``); False: the replay's at the shift.
        """
        from uvms_pin.sim import simulate

        start = time.perf_counter()
        values = self.values(x)
        uvms = self.model.model_at(values)
        rpy, shift = measurement_values(values)

        def one(setup: TrialSetup) -> Residuals:
            q0, _ = initial_state(setup, uvms, rpy)
            trajectory = simulate(uvms, q0, None, setup.duration, motion=setup.motion,
                                  dt=self.dt, output_dt=self.output_dt, progress=False)
            return trial_residuals(setup, trajectory.t, trajectory.q, rpy, shift,
                                   shift_range=self.shift_range if fixed else None,
                                   mocap_weight=self.mocap_weight)

        out = self._map(one, self.setups)
        self.counters.residuals += 1
        self.counters.wall_s += time.perf_counter() - start
        return out

    def evaluate(self, x: Sequence[float]) -> tuple[FloatArray, FloatArray]:
        """(r, J) at ``x``: stacked residuals / sigma and their Jacobian (module docstring)."""
        from uvms_pin.sim.sensitivities import ParameterDirection, replay_sensitivities

        start = time.perf_counter()
        x = np.asarray(x, dtype=np.float64)
        values = self.values(x)
        uvms = self.model.model_at(values)
        xs = dict(zip(self.names, x))
        dynamic = {d.name: d for d in self.model.directions(values, xs)}
        rpy, shift = measurement_values(values)
        state_params = [s for s in self.fitted if not s.target.measurement
                        or s.target.quantity == "imu_rotation"]
        directions = [dynamic.get(s.name) or ParameterDirection(s.name) for s in state_params]

        def one(setup: TrialSetup) -> tuple[FloatArray, FloatArray]:
            q0, d0 = initial_state(setup, uvms, rpy)
            S0 = np.zeros((12, len(state_params)))
            for j, s in enumerate(state_params):
                if s.target.quantity == "imu_rotation":
                    S0[3:6, j] = d0[:, s.target.index] * s.slope(xs[s.name])
            run = replay_sensitivities(uvms, q0, setup.motion, setup.duration, directions,
                                       dt=self.dt, output_dt=self.output_dt, S0=S0)
            res = trial_residuals(setup, run.t, run.q, rpy, shift, run.dq,
                                  shift_range=self.shift_range,
                                  mocap_weight=self.mocap_weight)
            J = np.zeros((res.r.size, len(self.fitted)))
            column = {s.name: j for j, s in enumerate(state_params)}
            for j, s in enumerate(self.fitted):
                slope = s.slope(xs[s.name])
                if s.name in column:
                    J[:, j] = res.d_state[:, column[s.name]]  # type: ignore[index]
                if s.target.quantity == "imu_rotation":
                    J[:, j] += res.d_mounting[:, s.target.index] * slope
                elif s.target.quantity == "clock_shift":
                    J[:, j] = res.d_shift * slope
            return res.r, J

        parts = self._map(one, self.setups)
        r = np.concatenate([p[0] for p in parts]) / self.sigma
        J = np.vstack([p[1] for p in parts]) / self.sigma
        elapsed = time.perf_counter() - start
        self.counters.jacobians += 1
        self.counters.wall_s += elapsed
        self.counters.per_call.append(elapsed)
        return r, J

    def rmse(self, x: Sequence[float]) -> dict[str, dict[str, float]]:
        """Per trial: ``pitch_rmse_deg``, ``roll_rmse_deg``, ``samples`` at ``x``."""
        out = {}
        for setup, res in zip(self.setups, self.simulate(x, fixed=False)):
            m = res.samples
            out[setup.name] = {"roll_rmse_deg": float(np.sqrt(np.mean(res.r[:m] ** 2))),
                               "pitch_rmse_deg": float(np.sqrt(np.mean(res.r[m:] ** 2))),
                               "samples": m}
        return out


def stacked_residuals(problem: Problem, x: Sequence[float]) -> FloatArray:
    """Every trial's residuals at ``x``, stacked and divided by sigma (no Jacobian)."""
    return np.concatenate([res.r for res in problem.simulate(x)]) / problem.sigma
