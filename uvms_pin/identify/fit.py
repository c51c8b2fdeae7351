"""The fit and what the data determine: least squares, identifiability, standard errors.

:func:`fit` minimizes ``1/2 |r(x)|^2 (+ 1/2 w^2 |(x - x_prior) / s|^2)`` with scipy's
trust-region-reflective ``least_squares`` inside the parameters' bounds, the Jacobian
exact (:meth:`uvms_pin.identify.problem.Problem.evaluate`), one evaluation giving both.

:func:`identifiability` at a point: with the columns scaled by each parameter's prior
scale ``s`` (a quarter of its bound range in the fit coordinate), the Jacobian's
singular values, the Gauss-Newton covariance ``C = sigma^2 (J^T J)^+`` with ``sigma^2 =
|r|^2 / (m - n)`` (the residual variance), the standard errors ``sqrt(C_kk)`` and the
correlations ``C_ij / sqrt(C_ii C_jj)``. A parameter is *determined* when its standard
error is below half its prior scale and it lies outside the Jacobian's numerical null
space (its share of the singular directions below ``NULL_RATIO`` of the largest at most
10 %); else the data do not fix it, and it is held at its prior.

:func:`choose_determined` picks, at the prior, the default set: a column-pivoted QR of
the scaled Jacobian (the most informative parameters first) keeps the parameters whose
pivot is above ``PIVOT_RATIO`` of the first and that the analysis calls determined.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import scipy.linalg
import scipy.optimize
from numpy.typing import NDArray

from uvms_pin.identify.parameters import ParameterSpec

__all__ = ["FitResult", "Identifiability", "fit", "identifiability", "choose_determined",
           "NULL_RATIO", "PIVOT_RATIO", "FTOL", "XTOL"]

FloatArray = NDArray[np.float64]

NULL_RATIO = 1e-6
"""Singular values below this fraction of the largest span the null space."""

PIVOT_RATIO = 1e-3
"""Pivots of the default selection's QR below this fraction of the first are dropped."""

FTOL = 1e-3
"""The fit stops when a step lowers the cost by less than this fraction: the model's own
error, not the residuals' round-off, limits the fit (on the pool trials a fit run to 1e-6
crawls for tens of evaluations after the first few, for a fraction of a percent)."""

XTOL = 1e-4
"""... or moves the scaled parameters by less than this fraction of their norm."""


def prior_scale(spec: ParameterSpec) -> float:
    """A quarter of the parameter's bound range, in its fit coordinate."""
    lo, hi = spec.bounds
    return (hi - lo) / 4.0


@dataclass(frozen=True)
class Identifiability:
    """What the data determine at a point (module docstring).

    Attributes:
        names: The parameters analysed.
        singular_values: Of the prior-scaled Jacobian, largest first.
        std: Standard errors in the fit coordinates.
        correlation: (n, n).
        determined: Per parameter.
        sigma: Residual standard deviation (in units of the residuals).
    """

    names: tuple[str, ...]
    singular_values: FloatArray
    std: FloatArray
    correlation: FloatArray
    determined: tuple[bool, ...]
    sigma: float


def identifiability(specs: Sequence[ParameterSpec], r: FloatArray, J: FloatArray
                    ) -> Identifiability:
    """The analysis of :func:`fit`'s module docstring at residuals ``r``, Jacobian ``J``."""
    m, n = J.shape
    scale = np.array([prior_scale(s) for s in specs])
    Js = J * scale
    U, sv, Vt = np.linalg.svd(Js, full_matrices=False)
    dof = max(m - n, 1)
    sigma = float(np.sqrt(r @ r / dof))
    keep = sv > NULL_RATIO * sv[0] if sv.size else np.zeros(0, dtype=bool)
    inv = np.where(keep, 1.0 / np.where(keep, sv, 1.0) ** 2, 0.0)
    cov_s = (Vt.T * inv) @ Vt * sigma ** 2
    std_s = np.sqrt(np.maximum(np.diag(cov_s), 0.0))
    null_share = np.sum(Vt[~keep] ** 2, axis=0) if (~keep).any() else np.zeros(n)
    with np.errstate(invalid="ignore", divide="ignore"):
        corr = cov_s / np.outer(std_s, std_s)
    corr = np.where(np.isfinite(corr), corr, 0.0)
    determined = tuple(bool(std_s[k] < 0.5 and null_share[k] <= 0.1) for k in range(n))
    return Identifiability(tuple(s.name for s in specs), sv, std_s * scale, corr, determined,
                           sigma)


def choose_determined(specs: Sequence[ParameterSpec], r: FloatArray, J: FloatArray
                      ) -> list[ParameterSpec]:
    """The default fitted set at the prior (module docstring), in the catalog's order."""
    scale = np.array([prior_scale(s) for s in specs])
    _, R, piv = scipy.linalg.qr(J * scale, mode="economic", pivoting=True)
    diag = np.abs(np.diag(R))
    chosen = [int(piv[i]) for i in range(len(diag)) if diag[i] > PIVOT_RATIO * diag[0]]
    while chosen:
        sub = [specs[k] for k in sorted(chosen)]
        ident = identifiability(sub, r, J[:, sorted(chosen)])
        weak = [k for k, ok in zip(sorted(chosen), ident.determined) if not ok]
        if not weak:
            return sub
        # drop the least informative undetermined parameter (the last pivot among them)
        order = [k for k in chosen if k in weak]
        chosen.remove(order[-1])
    return []


@dataclass(frozen=True)
class FitResult:
    """The outcome of :func:`fit`.

    Attributes:
        x: Fit coordinates at the solution.
        cost: ``1/2 |r|^2`` at the solution (without the prior's rows).
        iterations: Jacobian evaluations of the trust region.
        evaluations: Residual evaluations.
        wall_s: Wall time [s].
        status: scipy's message.
        r: Residuals at the solution; J: the Jacobian there.
    """

    x: FloatArray
    cost: float
    iterations: int
    evaluations: int
    wall_s: float
    status: str
    r: FloatArray
    J: FloatArray


def fit(specs: Sequence[ParameterSpec], residuals: Callable[[FloatArray], FloatArray],
        evaluate: Callable[[FloatArray], tuple[FloatArray, FloatArray]], *,
        x0: FloatArray | None = None, prior_weight: float = 0.0, max_evaluations: int = 40,
        callback: Callable[[int, float], None] | None = None) -> FitResult:
    """Minimize the residuals over the parameters ``specs`` (module docstring).

    Args:
        specs: The fitted parameters.
        residuals: ``x -> r`` (the trials simulated, no Jacobian: a trial step).
        evaluate: ``x -> (r, J)`` (at the accepted points).
        x0: Start (default: the priors, x = 0).
        prior_weight: ``w`` of the regularization toward the priors (0: none).
        max_evaluations: Largest number of residual evaluations.
        callback: Called with (evaluation number, cost) after each evaluation.
    """
    start = time.perf_counter()
    n = len(specs)
    lo = np.array([s.bounds[0] for s in specs])
    hi = np.array([s.bounds[1] for s in specs])
    x_start = np.zeros(n) if x0 is None else np.clip(np.asarray(x0, dtype=np.float64), lo, hi)
    scale = np.array([prior_scale(s) for s in specs])
    last: dict[str, Any] = {}
    calls = [0]

    def with_prior(x: FloatArray, r: FloatArray) -> FloatArray:
        return np.concatenate([r, prior_weight * x / scale]) if prior_weight > 0.0 else r

    def fun(x: FloatArray) -> FloatArray:
        key = np.asarray(x, dtype=np.float64).tobytes()
        if last.get("key") != key:
            last.clear()
            last.update(key=key, r=with_prior(x, residuals(np.array(x, dtype=np.float64))))
            calls[0] += 1
            if callback is not None:
                callback(calls[0], 0.5 * float(last["r"] @ last["r"]))
        return last["r"]  # type: ignore[no-any-return]

    def jac(x: FloatArray) -> FloatArray:
        r, J = evaluate(np.array(x, dtype=np.float64))
        if prior_weight > 0.0:
            J = np.vstack([J, np.diag(prior_weight / scale)])
        last.update(key=np.asarray(x, dtype=np.float64).tobytes(), r=with_prior(x, r), J=J)
        return J

    result = scipy.optimize.least_squares(
        fun, x_start, jac=jac, bounds=(lo, hi), method="trf", x_scale=scale,
        max_nfev=max_evaluations, xtol=XTOL, ftol=FTOL, gtol=1e-8)
    r, J = evaluate(np.asarray(result.x, dtype=np.float64))
    return FitResult(result.x, 0.5 * float(r @ r), int(result.njev or 0) + 1,
                     int(result.nfev), time.perf_counter() - start, str(result.message), r, J)


def fmt_value(x: float) -> str:
    """A number for a report: 4 significant digits."""
    return f"{x:.4g}" if math.isfinite(x) else str(x)
