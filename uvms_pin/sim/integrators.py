"""Time integration on the configuration manifold.

The configuration space of a floating-base UVMS is SE(3) x R^n. Both integrators
move q only through Pinocchio's ``integrate`` (``q (+) dv``, the SE(3) exponential
of the body twist for the free flyer), so the quaternion stays on the unit sphere
by construction, not by renormalization.

* :func:`rkmk4_step`: the classical 4-stage Runge-Kutta method in the
  Munthe-Kaas form (RKMK4). Stage i evaluates the dynamics at ``q0 (+) theta_i``
  and maps the stage velocity back to the tangent space at q0 with the inverse of
  ``dIntegrate/d(dv)`` (the right Jacobian of the exponential), which keeps the
  method of order 4 on the group.
* :class:`ChartIntegrator`: scipy's error-controlled ``solve_ivp`` (DOP853 by
  default) on ``y = (theta, v)`` in the chart ``q = q_c (+) theta``; the chart is
  re-centered whenever its rotation grows past ``chart_limit``.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray
from scipy.integrate import solve_ivp

__all__ = ["Dynamics", "rkmk4_step", "ChartIntegrator"]

FloatArray = NDArray[np.float64]

Dynamics = Callable[[float, FloatArray, FloatArray], tuple[FloatArray, FloatArray, FloatArray]]
"""``f(t, q, v) -> (q, v, a)``: the (possibly constrained) state and its acceleration.

A prescribed-motion dynamics overwrites the joint part of q and v with the
prescription at time t; free dynamics returns q and v unchanged.
"""


def _tangent(model: pin.Model, q0: FloatArray, theta: FloatArray, v: FloatArray) -> FloatArray:
    """``d theta / dt`` that moves ``q0 (+) theta`` with generalized velocity v.

    ``v = dIntegrate/d(dv)(q0, theta) theta_dot``. For the free-flyer root that
    Jacobian is the right Jacobian of the SE(3) exponential, ``Jexp6(theta_b)``,
    whose inverse is ``Jlog6(exp6(theta_b))``; every other joint of a UVMS model
    has one Euclidean coordinate (identity block).
    """
    out = v.copy()
    out[:6] = pin.Jlog6(pin.exp6(theta[:6])) @ v[:6]
    return out


def rkmk4_step(
    model: pin.Model, f: Dynamics, t: float, q: FloatArray, v: FloatArray, h: float
) -> tuple[FloatArray, FloatArray]:
    """One RKMK4 step of size h from (q, v) at time t.

    Args:
        model: Pinocchio model (for ``integrate`` and ``dIntegrate``).
        f: The dynamics.
        t: Time [s].
        q: Configuration (nq,), already consistent with any prescription.
        v: Velocity (nv,).
        h: Step [s].

    Returns:
        (q, v) at t + h.
    """
    q1, v1, a1 = f(t, q, v)
    k1 = h * v1
    q2, v2, a2 = f(t + 0.5 * h, pin.integrate(model, q1, 0.5 * k1), v1 + 0.5 * h * a1)
    k2 = h * _tangent(model, q1, 0.5 * k1, v2)
    q3, v3, a3 = f(t + 0.5 * h, pin.integrate(model, q1, 0.5 * k2), v1 + 0.5 * h * a2)
    k3 = h * _tangent(model, q1, 0.5 * k2, v3)
    q4, v4, a4 = f(t + h, pin.integrate(model, q1, k3), v1 + h * a3)
    k4 = h * _tangent(model, q1, k3, v4)
    theta = (k1 + 2.0 * k2 + 2.0 * k3 + k4) / 6.0
    return pin.integrate(model, q1, theta), v1 + h * (a1 + 2.0 * a2 + 2.0 * a3 + a4) / 6.0


@dataclass
class ChartIntegrator:
    """Error-controlled integration with scipy in re-centered charts.

    Attributes:
        model: Pinocchio model.
        f: The dynamics.
        rtol: Relative tolerance of ``solve_ivp``.
        atol: Absolute tolerance of ``solve_ivp``.
        method: ``solve_ivp`` method (an explicit Runge-Kutta pair).
        max_step: Largest step [s].
        chart_limit: Largest rotation [rad] of the chart offset before re-centering.
    """

    model: pin.Model
    f: Dynamics
    rtol: float = 1e-8
    atol: float = 1e-10
    method: str = "DOP853"
    max_step: float = np.inf
    chart_limit: float = 0.5
    n_evaluations: int = 0

    def advance(
        self, t0: float, q0: FloatArray, v0: FloatArray, t_out: FloatArray
    ) -> tuple[float, FloatArray, FloatArray, list[tuple[float, FloatArray, FloatArray]]]:
        """Integrate from t0 towards t_out[-1] within one chart.

        Returns:
            ``(t_end, q_end, v_end, samples)``: where this chart ended (``t_out[-1]``
            or earlier when the chart was left) and the (t, q, v) samples at the
            output times reached, in order.
        """
        nv = self.model.nv
        model = self.model

        def rhs(t: float, y: FloatArray) -> FloatArray:
            theta, v = y[:nv], y[nv:]
            q, v, a = self.f(t, pin.integrate(model, q0, theta), v)
            self.n_evaluations += 1
            return np.concatenate([_tangent(model, q0, theta, v), a])

        def leave_chart(t: float, y: FloatArray) -> float:
            return self.chart_limit - float(np.linalg.norm(y[3:6]))

        leave_chart.terminal = True  # type: ignore[attr-defined]
        sol = solve_ivp(
            rhs,
            (t0, float(t_out[-1])),
            np.concatenate([np.zeros(nv), v0]),
            method=self.method,
            rtol=self.rtol,
            atol=self.atol,
            max_step=self.max_step,
            dense_output=True,
            events=leave_chart,
        )
        if sol.status == -1:
            raise FloatingPointError(sol.message)
        t_end = float(sol.t[-1])
        samples = []
        for t in t_out:
            if t > t_end + 1e-12:
                break
            y = sol.sol(t)
            samples.append((float(t), pin.integrate(model, q0, y[:nv]), y[nv:]))
        y_end = sol.y[:, -1]
        return t_end, pin.integrate(model, q0, y_end[:nv]), y_end[nv:], samples
