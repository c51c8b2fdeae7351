"""Exact derivatives (A, B) of the Simulator's integrator step and control period.

The state is ``x = (q, v)`` on the configuration manifold SE(3) x R^n x R^nv; its
tangent is ``dx = (dq, dv)`` with the perturbed configuration ``q (+) dq``
(Pinocchio's ``integrate``; the vehicle's part of dq is a twist in {0}, linear
first). One step of :func:`uvms_pin.sim.integrators.rkmk4_step` (the arithmetic of
the compiled stepper, ``uvms_pin/native/src/stepper.hpp``) maps ``x`` to
``x_next = f(x, tau)``; its derivatives are

    A = d x_next / d x   (2 nv, 2 nv), tangent at x -> tangent at x_next,
    B = d x_next / d tau (2 nv, nv),

with the output tangent ``dq_next`` measured the same way (``q_next (+) dq_next``).
They are exact (no finite differences): the chain rule through the four stages,

* the accelerations by :meth:`uvms_pin.UVMS.forward_dynamics_derivatives` (the
  derivative of ``a = M^-1 (tau - h)`` along ``q (+) dq``);
* ``q0 (+) theta`` by Pinocchio's ``dIntegrate`` with respect to both arguments;
* the stage map ``_tangent(theta, w) = Jlog6(exp6(theta_b)) w_b`` (the inverse right
  Jacobian of SE(3)'s exponential applied to the vehicle twist) by its Bernoulli
  series ``Jr^-1(theta) = sum_n (-1)^n B_n / n! ad_theta^n`` (B_n the Bernoulli
  numbers, ``ad_theta = [[w^, v^], [0, w^]]`` the motion cross product) and the
  series of its derivative ``d(ad_theta^n w) = ad_theta d(ad_theta^(n-1) w) -
  ad_(ad_theta^(n-1) w) dtheta``, both summed until the terms are below round-off
  (:func:`inverse_right_jacobian_se3`, checked against ``pin.Jlog6(pin.exp6(theta))``).

A control period of the :class:`~uvms_pin.sim.simulator.Simulator` chains
``control_dt / dt`` steps with tau held (a zero-order hold):
:func:`control_period_derivatives`. Where a joint stop acts (``joint_limits="stop"``)
the map is not differentiable; the nominal states follow the stop, as the simulator
does, but the derivatives are those of the steps *without* the stop, and
:attr:`StepDerivatives.stopped` names the joints the stop acted on (empty: the
derivatives are exact).
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass
from fractions import Fraction

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from uvms_pin._arrays import as_float_array, as_vector
from uvms_pin.errors import SimulationArgumentError, SimulationError
from uvms_pin.readers.thrusters import ThrusterSpec
from uvms_pin.system import UVMS

__all__ = [
    "StepDerivatives",
    "inverse_right_jacobian_se3",
    "tangent_derivatives",
    "rkmk4_step_derivatives",
    "rkmk4_step_derivatives_reference",
    "control_period_derivatives",
    "thrust_slopes",
    "thrust_configuration_derivative",
]

FloatArray = NDArray[np.float64]

#: Largest rotation [rad] of a stage's vehicle increment theta for which the series
#: is summed (it converges for |omega| < 2 pi; a stage turning the vehicle by 1 rad
#: means a step far too large for RK4 anyway).
MAX_STAGE_ROTATION = 2.0

def _series_coefficients(n: int) -> FloatArray:
    """``c_k = (-1)^k B_k / k!`` for k < n: the coefficients of x / (1 - exp(-x)).

    In exact rational arithmetic: ``x / (exp(x) - 1) = sum b_k x^k`` with
    ``sum_{k<=m} b_k / (m + 1 - k)! = 0`` for m >= 1, ``b_0 = 1``.
    """
    b = [Fraction(1)]
    for m in range(1, n):
        b.append(-sum(b[k] / math.factorial(m + 1 - k) for k in range(m)))
    return np.array([float(x) * (-1.0) ** k for k, x in enumerate(b)])


_C = _series_coefficients(64)



@functools.cache
def _shifted_coefficients(N: int) -> FloatArray:
    """``[j, m] -> c_(j+1+m)`` for ``j + 1 + m <= N``, else 0, shape (N, N)."""
    j, m = np.indices((N, N))
    return np.where(j + 1 + m <= N, _C[np.minimum(j + 1 + m, _C.size - 1)], 0.0)


# ad_theta's nonzero entries: (row, column, index into theta = [x, y, z, a, b, c], sign)
_AD_ENTRIES = ((0, 1, 5, -1), (0, 2, 4, 1), (1, 0, 5, 1), (1, 2, 3, -1), (2, 0, 4, -1),
               (2, 1, 3, 1), (3, 4, 5, -1), (3, 5, 4, 1), (4, 3, 5, 1), (4, 5, 3, -1),
               (5, 3, 4, -1), (5, 4, 3, 1), (0, 4, 2, -1), (0, 5, 1, 1), (1, 3, 2, 1),
               (1, 5, 0, -1), (2, 3, 1, -1), (2, 4, 0, 1))
_AD_FLAT = np.array([6 * r + c for r, c, _, _ in _AD_ENTRIES])
_AD_SOURCE = np.array([k for _, _, k, _ in _AD_ENTRIES])
_AD_SIGN = np.array([float(g) for _, _, _, g in _AD_ENTRIES])


def _ad(theta: FloatArray) -> FloatArray:
    """Motion cross-product matrix ``ad_theta = [[w^, v^], [0, w^]]`` of ``theta = [v; w]``."""
    out = np.zeros(36)
    out[_AD_FLAT] = _AD_SIGN * theta[_AD_SOURCE]
    return out.reshape(6, 6)


def _check_rotation(theta: FloatArray) -> None:
    angle = float(np.linalg.norm(theta[3:6]))
    if not angle < MAX_STAGE_ROTATION:
        raise SimulationError(
            f"step derivatives: a stage turns the vehicle by {angle:.3g} rad (>= "
            f"{MAX_STAGE_ROTATION:g} rad, MAX_STAGE_ROTATION); use a smaller dt")


def _terms(theta: FloatArray, w: FloatArray | None) -> int:
    """Number N of terms after which the rest of both series is below round-off.

    With ``r = |w_theta|`` (the rotation), ``|c_n| <= 4 / (2 pi)^n`` (n >= 2),
    ``|ad^n| <= r^n + n |v_theta| r^(n-1)`` (ad is block-triangular with the rotation's
    hat on its diagonal) and ``|d(ad^n w)| <= n |ad^(n-1)| |w|``: an N >= 3 with
    ``4 (N + 1)^2 (1 + |v_theta|)^2 (1 + |w|) (r / 2 pi)^(N - 1) < eps / 4``, taking
    (N + 1)^2 at its largest value (63^2) to solve for N by a logarithm; 3 without
    rotation (ad^2 = 0 then); at most 63 (enough for r < MAX_STAGE_ROTATION = 2).
    """
    r = math.sqrt(float(theta[3] ** 2 + theta[4] ** 2 + theta[5] ** 2))
    limit = _C.size - 1
    if r == 0.0:
        return 3
    size = 4.0 * (1.0 + float(np.abs(theta[:3]).max())) ** 2 * (
        1.0 + (0.0 if w is None else float(np.abs(w).max())))
    # (N + 1)^2 <= limit^2: N - 1 >= log(eps / (4 size limit^2)) / log(r / 2 pi)
    ratio = r / (2.0 * math.pi)
    n = 1.0 + math.log(0.25 * np.finfo(float).eps / (size * limit**2)) / math.log(ratio)
    return min(limit, max(3, math.ceil(n)))


def _series(theta: FloatArray, w: FloatArray | None) -> tuple[FloatArray, FloatArray | None]:
    """``(Jr^-1(theta), d(Jr^-1(theta) w)/d theta)`` (the second None without w).

    ``Jr^-1 = sum_{n<=N} c_n ad^n`` and, from ``d(ad^n w) = ad d(ad^(n-1) w) -
    ad_(ad^(n-1) w)``, ``d(Jr^-1 w) = -sum_j P_j ad_(y_j)`` with ``y_j = ad^j w`` and
    ``P_j = sum_m c_(j+1+m) ad^m`` (N from :func:`_terms`), in a few array operations.
    """
    _check_rotation(theta)
    ad = _ad(theta)
    N = _terms(theta, w)
    powers = np.empty((N + 1, 6, 6))
    powers[0] = np.eye(6)
    for n in range(1, N + 1):
        powers[n] = ad @ powers[n - 1]
    flat = powers.reshape(N + 1, 36)
    J = (_C[: N + 1] @ flat).reshape(6, 6)
    if w is None:
        return J, None
    Y = powers[:N] @ w  # y_j = ad^j w, j < N
    L = np.zeros((N, 36))
    L[:, _AD_FLAT] = _AD_SIGN * Y[:, _AD_SOURCE]  # ad_(y_j)
    P = (_shifted_coefficients(N) @ flat[:N]).reshape(N, 6, 6)
    # sum_j P_j L_j as one product: [P_0 ... P_(N-1)] (6, 6N) by [L_0; ...; L_(N-1)] (6N, 6)
    return J, -(P.transpose(1, 0, 2).reshape(6, 6 * N) @ L.reshape(6 * N, 6))


def inverse_right_jacobian_se3(theta: FloatArray) -> FloatArray:
    """``Jr^-1(theta) = Jlog6(exp6(theta))`` by its Bernoulli series, (6, 6).

    Args:
        theta: Twist increment ``[v; w]`` (6,) [m, rad], ``|w| < MAX_STAGE_ROTATION``.
    """
    return _series(np.asarray(theta, dtype=np.float64), None)[0]


def tangent_derivatives(theta: FloatArray, w: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Derivatives of the stage map ``T(theta, w) = Jr^-1(theta) w`` (free-flyer block).

    Args:
        theta: Twist increment ``[v; w]`` (6,) [m, rad] in the chart at the step's start.
        w: Vehicle twist (6,) [m/s, rad/s] in {0}.

    Returns:
        ``(dT/dw, dT/dtheta)``, each (6, 6): ``Jr^-1(theta)`` and the derivative of
        ``Jr^-1(theta) w`` with w held.
    """
    w = np.asarray(w, dtype=np.float64)
    J, D = _series(np.asarray(theta, dtype=np.float64), w)
    return J, D if D is not None else np.zeros((6, 6))


@dataclass(frozen=True)
class StepDerivatives:
    """Derivatives of ``x_next = f(x, u)`` at one state (module docstring).

    Attributes:
        A: ``d x_next / d x`` (2 nv, 2 nv): rows and columns ``[dq (nv); dv (nv)]``,
            dq in the tangent space (``q (+) dq``, the vehicle part a twist in {0}).
        B: ``d x_next / d u`` (2 nv, n_controls) [per N, N m or command unit].
        q: Nominal next configuration (nq,).
        v: Nominal next velocity (nv,) [m/s, rad/s].
        stopped: Joints a stop acted on during the steps (A and B ignore the stop
            there; empty: exact).
    """

    A: FloatArray
    B: FloatArray
    q: FloatArray
    v: FloatArray
    stopped: tuple[str, ...] = ()


def _step_size(dt: float) -> float:
    try:
        h = float(dt)
    except (TypeError, ValueError):
        raise SimulationArgumentError(f"dt must be a number [s], got {dt!r}") from None
    if not (math.isfinite(h) and h > 0.0):
        raise SimulationArgumentError(f"dt must be finite and > 0 [s], got {dt!r}")
    return h


def rkmk4_step_derivatives(uvms: UVMS, q: FloatArray, v: FloatArray, tau: FloatArray,
                           dt: float) -> StepDerivatives:
    """One RKMK4 step of size dt from (q, v) with tau held, and its exact derivatives.

    One call of the compiled core (``uvms_pin/native/src/step_derivatives.hpp``), the
    port of :func:`rkmk4_step_derivatives_reference` (the specification; the two agree
    to round-off, tests/derivatives).

    Args:
        uvms: The system.
        q: Configuration (nq,).
        v: Velocity (nv,) [m/s, rad/s].
        tau: Generalized force (nv,) [N, N m], held over the step.
        dt: Step [s].

    Returns:
        :class:`StepDerivatives` with ``B = d x_next / d tau`` (2 nv, nv).

    Raises:
        StateError: for q, v or tau of the wrong size or not finite.
        SimulationError: for a dt that is not a finite positive number, or a stage
            that turns the vehicle by MAX_STAGE_ROTATION or more.
    """
    nv = uvms.nv
    q = uvms.check_configuration(q)
    v = as_vector("v", v, nv)
    tau = as_vector("tau", tau, nv)
    h = _step_size(dt)
    out = uvms.core.step_derivatives_unguarded(q, v, tau, h, _C)
    if isinstance(out, int):  # a stage turned too far: the reference says by how much
        return rkmk4_step_derivatives_reference(uvms, q, v, tau, h)
    if out is None:  # pragma: no cover - the checks above leave nothing to refuse
        raise SimulationError("internal: the compiled step derivatives refused a checked state")
    q_next, v_next, D = out
    return StepDerivatives(A=D[:, : 2 * nv], B=D[:, 2 * nv:], q=q_next, v=v_next)


def rkmk4_step_derivatives_reference(uvms: UVMS, q: FloatArray, v: FloatArray,
                                     tau: FloatArray, dt: float) -> StepDerivatives:
    """:func:`rkmk4_step_derivatives` in Python: the specification of the compiled one.

    The same arguments, result and errors (the chain rule of the module docstring,
    with Pinocchio's Python ``integrate``/``dIntegrate`` and the series of
    :func:`tangent_derivatives`).
    """
    model = uvms.model
    nv = uvms.nv
    q = uvms.check_configuration(q)
    v = np.array(as_vector("v", v, nv))
    tau = np.array(as_vector("tau", tau, nv))
    h = _step_size(dt)
    width = 3 * nv  # derivatives with respect to (dq, dv, dtau)
    eye = np.eye(nv)
    zero = np.zeros((nv, nv))
    d_v0 = np.hstack([zero, eye, zero])  # columns (dq, dv, dtau); d_q0 = [I, 0, 0]

    def stage(theta: FloatArray, d_theta: FloatArray, w: FloatArray, d_w: FloatArray
              ) -> tuple[FloatArray, FloatArray]:
        """Acceleration at ``(q (+) theta, w)`` and its derivative (nv, width)."""
        q_s = pin.integrate(model, q, theta)
        d_qs = pin.dIntegrate(model, q, theta, pin.ARG1) @ d_theta
        d_qs[:, :nv] += pin.dIntegrate(model, q, theta, pin.ARG0)  # d_q0 = [I, 0, 0]
        a = uvms.forward_dynamics(q_s, w, tau)
        da_dq, da_dv, da_dtau = uvms.forward_dynamics_derivatives(q_s, w, tau)
        da = da_dq @ d_qs + da_dv @ d_w
        da[:, 2 * nv:] += da_dtau  # d_tau = [0, 0, I]
        return a, da

    def rate(theta: FloatArray, d_theta: FloatArray, w: FloatArray, d_w: FloatArray
             ) -> tuple[FloatArray, FloatArray]:
        """``h _tangent(theta, w)`` and its derivative (only the free flyer's block)."""
        T_w, T_theta = tangent_derivatives(theta[:6], w[:6])
        out, d_out = w.copy(), d_w.copy()
        out[:6] = T_w @ w[:6]
        d_out[:6] = T_theta @ d_theta[:6] + T_w @ d_w[:6]
        return h * out, h * d_out

    zeros = np.zeros(nv)
    a1, da1 = stage(zeros, np.zeros((nv, width)), v, d_v0)
    k1, dk1 = h * v, h * d_v0
    v2, dv2 = v + 0.5 * h * a1, d_v0 + 0.5 * h * da1
    a2, da2 = stage(0.5 * k1, 0.5 * dk1, v2, dv2)
    k2, dk2 = rate(0.5 * k1, 0.5 * dk1, v2, dv2)
    v3, dv3 = v + 0.5 * h * a2, d_v0 + 0.5 * h * da2
    a3, da3 = stage(0.5 * k2, 0.5 * dk2, v3, dv3)
    k3, dk3 = rate(0.5 * k2, 0.5 * dk2, v3, dv3)
    v4, dv4 = v + h * a3, d_v0 + h * da3
    a4, da4 = stage(k3, dk3, v4, dv4)
    k4, dk4 = rate(k3, dk3, v4, dv4)
    theta = (k1 + 2.0 * k2 + 2.0 * k3 + k4) / 6.0
    d_theta = (dk1 + 2.0 * dk2 + 2.0 * dk3 + dk4) / 6.0
    q_next = pin.integrate(model, q, theta)
    dq_next = pin.dIntegrate(model, q, theta, pin.ARG1) @ d_theta
    dq_next[:, :nv] += pin.dIntegrate(model, q, theta, pin.ARG0)
    v_next = v + h * (a1 + 2.0 * a2 + 2.0 * a3 + a4) / 6.0
    dv_next = d_v0 + h * (da1 + 2.0 * da2 + 2.0 * da3 + da4) / 6.0
    D = np.vstack([dq_next, dv_next])
    return StepDerivatives(A=D[:, : 2 * nv], B=D[:, 2 * nv:], q=q_next, v=v_next)


def _limits(name: str, value: FloatArray, size: int) -> FloatArray:
    out = as_float_array(name, value).reshape(-1)
    if out.size != size or np.any(np.isnan(out)):
        raise SimulationArgumentError(f"{name}: {size} joint limits [rad or m] (+-inf for none) "
                              f"expected, got {out.size} values {out.tolist()!r}")
    return out


def control_period_derivatives(uvms: UVMS, q: FloatArray, v: FloatArray, tau: FloatArray,
                               dt: float, n_steps: int, *,
                               lower: FloatArray | None = None,
                               upper: FloatArray | None = None) -> StepDerivatives:
    """``n_steps`` RKMK4 steps with tau held (a zero-order hold), chained.

    Args:
        uvms: The system.
        q: Configuration (nq,) at the period's start.
        v: Velocity (nv,) [m/s, rad/s].
        tau: Generalized force (nv,) [N, N m], held over the period.
        dt: Integrator step [s].
        n_steps: Steps per period (>= 1).
        lower: Lower joint limits (nv - 6,) [rad or m] of an inelastic stop after each
            step (None: no stop).
        upper: Upper joint limits (nv - 6,), with lower.

    Returns:
        :class:`StepDerivatives` with ``B = d x_end / d tau`` (2 nv, nv); ``stopped``
        names the joints a stop acted on (the derivatives ignore the stop there).

    Raises:
        StateError: as :func:`rkmk4_step_derivatives`.
        SimulationError: for n_steps not an integer >= 1, limits of the wrong size or
            only one of them, and as :func:`rkmk4_step_derivatives`.
    """
    from uvms_pin.sim.joint_limits import stop_at_limits

    if isinstance(n_steps, bool) or not isinstance(n_steps, int) or n_steps < 1:
        raise SimulationArgumentError(f"n_steps must be an integer >= 1, got {n_steps!r}")
    nv = uvms.nv
    if (lower is None) != (upper is None):
        raise SimulationArgumentError("lower and upper joint limits go together: got only "
                              f"{'lower' if upper is None else 'upper'}")
    if lower is not None and upper is not None:
        lower = _limits("lower", lower, nv - 6)
        upper = _limits("upper", upper, nv - 6)
    A = np.eye(2 * nv)
    B = np.zeros((2 * nv, nv))
    stopped: set[int] = set()
    for _ in range(n_steps):
        step = rkmk4_step_derivatives(uvms, q, v, tau, dt)
        A = step.A @ A
        B = step.A @ B + step.B
        q, v = step.q, step.v
        if lower is not None and upper is not None and nv > 6:
            clamped = q.copy()
            clamped[7:] = np.clip(q[7:], lower, upper)
            q_stop, v_stop, events = stop_at_limits(q, v, uvms.mass_matrix(clamped), lower,
                                                    upper)
            joints, rates = q_stop[7:], v[6:]
            changed = ((events != 0) | ((joints >= upper) & (rates > 0.0))
                       | ((joints <= lower) & (rates < 0.0)))
            stopped.update(int(j) for j in np.flatnonzero(changed))
            q, v = q_stop, v_stop
    names = tuple(uvms.joint_names[j] for j in sorted(stopped))
    return StepDerivatives(A=A, B=B, q=q, v=v, stopped=names)


def thrust_slopes(specs: tuple[ThrusterSpec, ...], commands: FloatArray) -> FloatArray:
    """``d force_k / d command_k`` of each thruster (n,) [N per command unit].

    The force is the thrust curve (linear interpolation, or the identity without a
    curve) of the command clipped to ``[min_thrust_cmd, max_thrust_cmd]``. Strictly
    outside those limits the slope is 0; inside, the slope of the curve's segment
    that starts at the command (right-sided at a knot of the curve and at
    ``min_thrust_cmd``), and at ``max_thrust_cmd`` the segment that ends there
    (the one-sided value from inside the limits).

    Args:
        specs: The thrusters, in order.
        commands: Commands (n,) [command unit].
    """
    out = np.zeros(len(specs))
    for k, (spec, c) in enumerate(zip(specs, np.asarray(commands, dtype=np.float64))):
        if c < spec.min_thrust_cmd or c > spec.max_thrust_cmd:
            continue
        if spec.curve is None:
            out[k] = 1.0
            continue
        knots = np.asarray(spec.curve.command)
        thrust = np.asarray(spec.curve.thrust)
        side = "left" if c == spec.max_thrust_cmd else "right"
        i = int(np.clip(np.searchsorted(knots, c, side=side) - 1, 0, knots.size - 2))
        out[k] = (thrust[i + 1] - thrust[i]) / (knots[i + 1] - knots[i])
    return out


def thrust_configuration_derivative(uvms: UVMS, q: FloatArray, forces: FloatArray
                                    ) -> FloatArray:
    """``d (B(q) f) / dq`` with the thruster forces f held, (nv, nv) [N or N m per unit].

    ``B(q) f = sum_k J_k(q)^T w_k f_k`` (:meth:`uvms_pin.UVMS.thruster_generalized_matrix`)
    is what the thrusters' wrenches, held in their link frames as ``fext``, take
    from Pinocchio's RNEA at v = a = 0: ``rnea(q, 0, 0, fext) = g(q) - B(q) f``; its
    derivative is ``computeGeneralizedGravityDerivatives`` less
    ``computeRNEADerivatives`` with those ``fext``. Zero when every thruster is on the
    vehicle link (B does not depend on q).

    Args:
        uvms: The system.
        q: Configuration (nq,).
        forces: Thruster forces (n_thrusters,) [N].
    """
    geometry = uvms.thruster_geometry
    nv = uvms.nv
    if not geometry.depends_on_configuration:
        return np.zeros((nv, nv))
    model = uvms.model
    data = model.createData()
    fext = geometry.external_forces(forces)
    q = uvms.check_configuration(q)
    zeros = np.zeros(nv)
    # rnea(q, 0, 0, fext) = g(q) - B(q) f: its derivative less that of g
    dtau_dq = np.array(pin.computeRNEADerivatives(model, data, q, zeros, zeros, fext)[0])
    return np.array(pin.computeGeneralizedGravityDerivatives(model, data, q)) - dtau_dq
