"""A disturbance observer: the generalized force the controller's model does not have.

The controller's model (a Crocoddyl integrated action model whose differential model has
the settable ``disturbance`` d, :class:`uvms_pin.control.DifferentialActionModelUVMS`)
predicts the velocity one period ahead; the plant's measured velocity differs by what
the model lacks (an unknown current, a tether, a mis-identified drag). Over one period h
a constant generalized force d changes the velocity by ``h M(q)^-1 d`` to first order in
h, so the mismatch, scaled back by ``M(q) / h``, is the disturbance the model misses:

    e_k     = P M(q_{k-1}) (v_k - v_pred,k) / h
    d_hat_k = d_hat_{k-1} + alpha e_k,          alpha = h / (T + h)

with ``v_pred,k`` the model's step (its ``calc``: ``xnext``) from the measured state
``x_{k-1}`` under the applied control ``u_{k-1}`` and the estimate ``d_hat_{k-1}``, ``M``
the mass matrix with added mass (:meth:`uvms_pin.UVMS.mass_matrix`), ``P`` the selection
of the estimated rows (all nv by default; ``rows`` picks e.g. the vehicle's six) and T
the time constant [s] of the first-order low-pass (the backward-Euler discretization of
``T dd_hat/dt = d - d_hat``). For a constant d the error contracts by ``1 - alpha`` per
period (``e^{-t/T}`` for h << T), up to the O(h) of the first-order model.

d is in the coordinates of tau: the vehicle wrench in the vehicle frame {0} [N, N m]
(eq. 40.11), then the joint torques [N m]. A current enters as a velocity-dependent
drag, so the estimate follows it with the lag T; the model's own discretization error
(its RK4 against the plant's fine steps) is estimated with it, which is what the same
model needs to predict the plant.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from uvms_pin.control.crocoddyl import OptimalControlError
from uvms_pin.system import UVMS

__all__ = ["DisturbanceObserver"]

FloatArray = NDArray[np.float64]


def _rows(rows: Sequence[int] | None, nv: int) -> NDArray[np.intp]:
    if rows is None:
        return np.arange(nv)
    try:
        out = np.array([int(r) for r in rows], dtype=np.intp)
    except (TypeError, ValueError):
        raise OptimalControlError(f"rows must be indices in [0, {nv}), got {rows!r}") from None
    if out.size == 0 or np.any(out < 0) or np.any(out >= nv) or len(set(out)) != out.size:
        raise OptimalControlError(f"rows must be distinct indices in [0, {nv}), got {rows!r}")
    return np.sort(out)


class DisturbanceObserver:
    """Estimate of a generalized disturbance from measured states (module docstring).

    Args:
        uvms: The controller's system (its mass matrix scales the velocity mismatch).
        model: The controller's Crocoddyl integrated action model of one period (its
            ``dt`` is h; its ``differential`` has the ``disturbance`` attribute).
        time_constant: T of the low-pass [s] (default 0.1 s: five 50 Hz periods).
        rows: The estimated rows of d (default all nv; e.g. ``range(6)`` for the
            vehicle wrench only); the others stay 0.

    Attributes:
        period: h, the model's step [s].
        time_constant: T [s].
        gain: alpha = h / (T + h).
        rows: The estimated rows.
    """

    def __init__(self, uvms: UVMS, model: Any, time_constant: float = 0.1,
                 rows: Sequence[int] | None = None):
        if not isinstance(uvms, UVMS):
            raise OptimalControlError(f"uvms must be a uvms_pin.UVMS, got {type(uvms).__name__}")
        differential = getattr(model, "differential", None)
        if differential is None or not hasattr(differential, "disturbance"):
            raise OptimalControlError(
                "model must be a Crocoddyl integrated action model of a differential model "
                f"with a 'disturbance' (DifferentialActionModelUVMS), got {type(model).__name__}")
        period = float(getattr(model, "dt", 0.0))
        if not (np.isfinite(period) and period > 0.0):
            raise OptimalControlError(f"model: its step dt must be > 0 [s], got {period!r}")
        if model.state.nv != uvms.nv:
            raise OptimalControlError(f"model: nv = {model.state.nv}, uvms has nv = {uvms.nv}")
        if isinstance(time_constant, bool) or not isinstance(time_constant, (int, float)) or not (
                np.isfinite(time_constant) and time_constant > 0.0):
            raise OptimalControlError(f"time_constant must be a positive finite number [s], "
                                      f"got {time_constant!r}")
        self.uvms = uvms
        self.model = model
        self.period = period
        self.time_constant = float(time_constant)
        self.gain = period / (self.time_constant + period)
        self.rows = _rows(rows, uvms.nv)
        self._data = model.createData()
        self._nq = model.state.nq
        self._estimate = np.zeros(uvms.nv)

    @property
    def estimate(self) -> FloatArray:
        """d_hat (nv,) [N, N m] (a copy)."""
        return self._estimate.copy()

    def reset(self, estimate: ArrayLike | None = None) -> None:
        """Start again from ``estimate`` (default 0)."""
        d = np.zeros(self.uvms.nv) if estimate is None else np.asarray(estimate, np.float64)
        if d.shape != (self.uvms.nv,) or not np.all(np.isfinite(d)):
            raise OptimalControlError(f"estimate must be {self.uvms.nv} finite numbers, got "
                                      f"{estimate!r}")
        self._estimate = d.copy()

    def update(self, x_previous: FloatArray, u_previous: FloatArray, x: FloatArray
               ) -> FloatArray:
        """One period: the new d_hat from ``x_{k-1}``, ``u_{k-1}`` and the measured ``x_k``.

        The model's ``disturbance`` is set to the old estimate for the prediction (and
        left at the new one).
        """
        self.model.differential.disturbance = self._estimate
        self.model.calc(self._data, np.asarray(x_previous, np.float64),
                        np.asarray(u_previous, np.float64))
        nq = self._nq
        v_predicted = np.asarray(self._data.xnext)[nq:]
        M = self.uvms.mass_matrix(np.asarray(x_previous)[:nq])
        mismatch = M @ (np.asarray(x)[nq:] - v_predicted) / self.period
        self._estimate[self.rows] += self.gain * mismatch[self.rows]
        self.model.differential.disturbance = self._estimate
        return self._estimate.copy()
