"""Fossen's diagonal damping fitted to a body's drag by least squares.

A simulator's Fossen model (UUV Simulator, gz-sim) holds per body a linear and a
quadratic diagonal, ``D(nu) nu = diag(d) nu + diag(q) |nu| nu`` (Fossen 2011, eqs.
6.57-6.62). The project's strip drag (eqs. 40.3-40.8), closed-form lines and couplings
are not of that form, so each axis i is fitted on motions along that axis alone,
``nu = s e_i``, s on ``points`` equally spaced speeds in ``[-s_max, s_max]``:

    min_{d_i, q_i >= 0}  sum_s ( y_i(s) - d_i s - q_i |s| s )^2,   y_i(s) = -F_i(s e_i)

with ``scipy.optimize.nnls`` (d, q >= 0: the fitted law dissipates). The fit's residual
is ``rms(y_i - fit) / rms(y_i)`` (0 for a law of that form); the couplings a diagonal
cannot hold are the other components ``F_j(s e_i)``, j != i, reported as their rms.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy.optimize import nnls

from uvms_pin.export.errors import ExportModelError

__all__ = ["FitRange", "DiagonalFit", "fit_diagonal"]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class FitRange:
    """The velocity range of the fit.

    Attributes:
        linear: Largest linear speed s_max of axes u, v, w [m/s].
        angular: Largest angular speed of axes p, q, r [rad/s].
        points: Speeds per axis (odd: 0 included).
    """

    linear: float = 1.0
    angular: float = 1.0
    points: int = 41

    def __post_init__(self) -> None:
        for name in ("linear", "angular"):
            value = getattr(self, name)
            if not (isinstance(value, (int, float)) and np.isfinite(value) and value > 0):
                raise ExportModelError(f"fit range {name} must be a finite number > 0, "
                                       f"got {value!r}")
        if not isinstance(self.points, int) or self.points < 3:
            raise ExportModelError(f"fit range points must be an integer >= 3, "
                                   f"got {self.points!r}")

    def speeds(self, axis: int) -> FloatArray:
        """The speeds of ``axis`` (0-5) [m/s or rad/s], shape (points,)."""
        top = self.linear if axis < 3 else self.angular
        return np.linspace(-top, top, self.points)


@dataclass(frozen=True)
class DiagonalFit:
    """A fitted Fossen diagonal, positive = dissipative, the body's frame.

    Attributes:
        linear: d [N s/m, N s/m, N s/m, N m s, N m s, N m s], shape (6,).
        quadratic: q [N s^2/m^2 ..., N m s^2], shape (6,).
        residual: rms(y_i - fit) / rms(y_i) per axis (0 where y_i is 0), (6,).
        target_rms: rms(y_i) per axis [N or N m], (6,).
        coupling_rms: rms over the axis' motions of the other five components, which a
            diagonal drops [N or N m], (6,).
    """

    linear: FloatArray
    quadratic: FloatArray
    residual: FloatArray
    target_rms: FloatArray
    coupling_rms: FloatArray

    @staticmethod
    def zero() -> DiagonalFit:
        """No fitted drag."""
        z = np.zeros(6)
        return DiagonalFit(z, z, z, z, z)


def fit_diagonal(wrench: Callable[[FloatArray], FloatArray], fit_range: FitRange
                 ) -> DiagonalFit:
    """Fit ``diag(d) nu + diag(q) |nu| nu`` to ``-wrench(nu)`` axis by axis.

    Args:
        wrench: The drag wrench [N, N m] of a twist nu [m/s, rad/s], both (6,), one frame.
        fit_range: The speeds.

    Returns:
        The fit, its residuals and the couplings it drops.
    """
    d, q, res, rms, coupling = (np.zeros(6) for _ in range(5))
    for i in range(6):
        s = fit_range.speeds(i)
        F = np.array([wrench(x * np.eye(6)[i]) for x in s])  # (points, 6)
        y = -F[:, i]
        A = np.column_stack([s, np.abs(s) * s])
        (d[i], q[i]), _ = nnls(A, y)
        rms[i] = float(np.sqrt(np.mean(y**2)))
        err = float(np.sqrt(np.mean((y - A @ np.array([d[i], q[i]]))**2)))
        res[i] = err / rms[i] if rms[i] > 0.0 else 0.0
        others = np.delete(F, i, axis=1)
        coupling[i] = float(np.sqrt(np.mean(np.sum(others**2, axis=1))))
    return DiagonalFit(d, q, res, rms, coupling)
