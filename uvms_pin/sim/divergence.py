"""Why a simulation diverged: the step, the term and body that dominate, a step to try.

When a run blows up, :func:`explain_divergence` looks at the last finite state it
has (the state the failing step started from, or the last recorded sample) and says:

* the step: its number and size ``dt`` [s];
* the term: of the environment's generalized forces (``added_mass``, ``drag``,
  ``buoyancy``, ``gravity``, :meth:`uvms_pin.system.UVMS.hydro_generalized_forces`),
  the one with the largest entry, and the body whose wrench of that term is largest
  (:meth:`~uvms_pin.system.UVMS.body_wrenches`);
* a step: the fastest rate of the linearized dynamics, ``lambda_max``, the largest
  eigenvalue modulus of ``A = [[0, I], [da/dq, da/dv]]`` (exact derivatives,
  :meth:`~uvms_pin.system.UVMS.forward_dynamics_derivatives`). Classical RK4 is stable
  for ``|lambda| dt`` up to about 2.78 on the negative real axis and 2.83 on the
  imaginary axis (Hairer and Wanner, *Solving ODEs II*, section IV.2): ``dt < 2.78 /
  lambda_max``; the suggestion is half of it, rounded down to 1, 2 or 5 times a power
  of ten. The adaptive method adapts its step; it is suggested when the fixed step
  cannot be made small enough (a step under 1e-6 s).

The explanation is best effort: a state where the model cannot be evaluated says so.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from hydrodynamics import HydrodynamicsError
from uvms_pin.errors import UVMSError

if TYPE_CHECKING:
    from uvms_pin.system import UVMS

__all__ = ["RK4_STABILITY_LIMIT", "explain_divergence", "fastest_rate", "suggested_step"]

FloatArray = NDArray[np.float64]

RK4_STABILITY_LIMIT = 2.78
"""|lambda dt| up to which classical RK4 is stable on the negative real axis (2.785)."""

SMALLEST_SUGGESTED_STEP = 1e-6
"""Below this step [s] the fixed-step method is not suggested (the adaptive one is)."""

_TERMS = ("added_mass", "drag", "buoyancy", "gravity")


def fastest_rate(uvms: UVMS, q: FloatArray, v: FloatArray, tau: FloatArray) -> float:
    """``lambda_max`` [1/s]: the largest eigenvalue modulus of the linearized dynamics.

    Args:
        uvms: The system.
        q: Configuration (nq,).
        v: Generalized velocity (nv,) [m/s, rad/s].
        tau: Generalized force (nv,) [N, N m].
    """
    da_dq, da_dv, _ = uvms.forward_dynamics_derivatives(q, v, tau)
    nv = uvms.nv
    A = np.zeros((2 * nv, 2 * nv))
    A[:nv, nv:] = np.eye(nv)
    A[nv:, :nv] = da_dq
    A[nv:, nv:] = da_dv
    return float(np.max(np.abs(np.linalg.eigvals(A))))


def suggested_step(rate: float) -> float:
    """Half the RK4 stability limit ``2.78 / rate``, rounded down to 1, 2 or 5 x 10^k [s]."""
    if not (math.isfinite(rate) and rate > 0.0):
        return math.inf
    step = 0.5 * RK4_STABILITY_LIMIT / rate
    decade = 10.0 ** math.floor(math.log10(step))
    for mantissa in (5.0, 2.0, 1.0):
        if mantissa * decade <= step:
            return mantissa * decade
    return decade  # pragma: no cover - step >= decade by construction


def _largest_term(uvms: UVMS, q: FloatArray, v: FloatArray, tau: FloatArray) -> str:
    """``"'drag' (... on v[i]), largest on body 'link'"`` at the state."""
    a = uvms.forward_dynamics(q, v, tau)
    forces = uvms.hydro_generalized_forces(q, v, a)
    size = {term: float(np.max(np.abs(forces[term]))) for term in _TERMS}
    term = max(size, key=size.__getitem__)
    index = int(np.argmax(np.abs(forces[term])))
    text = f"the largest force is '{term}' ({size[term]:.3g} N or N m on v[{index}])"
    if len(uvms.bodies):
        wrenches = uvms.body_wrenches(q, v, a)[term]
        row = int(np.argmax(np.max(np.abs(wrenches), axis=1)))
        text += f", most of it on body '{uvms.bodies.rows[row].name}'"
    return text


def explain_divergence(uvms: UVMS, q: FloatArray, v: FloatArray, tau: FloatArray | None,
                       *, t: float, dt: float, step: int | None = None,
                       method: str = "rk4") -> str:
    """One clause on why a run diverged, to append to its error message.

    Args:
        uvms: The system.
        q: The last finite configuration (nq,).
        v: The last finite velocity (nv,) [m/s, rad/s].
        tau: The generalized force applied there (nv,) [N, N m]; None for zero.
        t: Time of that state [s].
        dt: The step [s] (the adaptive method: its largest step).
        step: The failing step's number (1-based), if known.
        method: ``"rk4"`` or ``"adaptive"``.

    Returns:
        E.g. ``"step 12 (dt = 0.01 s); at t = 0.11 s the largest force is 'drag'
        (...), most of it on body 'arm'; the fastest mode's rate is 834 1/s: RK4 is
        stable for dt < 0.00333 s, try dt = 0.001 s"``.
    """
    q = np.asarray(q, dtype=np.float64)
    v = np.asarray(v, dtype=np.float64)
    tau = np.zeros(uvms.nv) if tau is None else np.asarray(tau, dtype=np.float64)
    if method == "adaptive":
        where = f"largest step {dt:g} s"
    else:
        where = f"step {step} (dt = {dt:g} s)" if step is not None else f"dt = {dt:g} s"
    if not (np.all(np.isfinite(q)) and np.all(np.isfinite(v)) and np.all(np.isfinite(tau))):
        return f"{where}; no finite state to explain it from"
    try:
        term = _largest_term(uvms, q, v, tau)
        rate = fastest_rate(uvms, q, v, tau)
    except (UVMSError, HydrodynamicsError, FloatingPointError, np.linalg.LinAlgError) as exc:
        return f"{where}; the model cannot be evaluated at t = {t:.6g} s either ({exc})"
    text = f"{where}; at t = {t:.6g} s {term}"
    suggestion = suggested_step(rate)
    limit = RK4_STABILITY_LIMIT / rate if rate > 0.0 else math.inf
    text += f"; the fastest mode's rate is {rate:.3g} 1/s"
    if method == "adaptive":
        return text + ": the adaptive method needs steps of about 1/rate there; check the " \
                      "model's values (a stiff or unphysical term)"
    if suggestion < SMALLEST_SUGGESTED_STEP:
        return text + (f": RK4 would need dt < {limit:.3g} s; the model is stiff there, "
                       "use method='adaptive' (--method adaptive) or check its values")
    if dt > limit:
        return text + f": RK4 is stable for dt < {limit:.3g} s, try dt = {suggestion:g} s"
    return text + (f": dt is within RK4's stability limit ({limit:.3g} s), so the cause is "
                   "not the step: check the model's values and the inputs (tau, motion)")
