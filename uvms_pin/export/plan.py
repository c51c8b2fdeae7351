"""What goes out per body: the exactly held terms plus the fitted diagonal damping.

``D_L,out = D_L + diag(d)``, ``q_out = q + q_fit`` (:mod:`uvms_pin.export.bodies`,
:mod:`uvms_pin.export.fit`); the forward-speed matrix D_LFS goes out as it is.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from hydrodynamics import damping_wrench
from uvms_pin.export.bodies import ExportBody, export_bodies
from uvms_pin.export.fit import DiagonalFit, FitRange, fit_diagonal
from uvms_pin.system import UVMS

__all__ = ["ExportedBody", "plan_bodies"]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class ExportedBody:
    """A body and its fit: the damping law that goes into the file.

    Attributes:
        body: The merged body and its exactly held terms.
        fit: The diagonal fitted to the rest of its drag.
    """

    body: ExportBody
    fit: DiagonalFit

    @property
    def linear_damping_L(self) -> FloatArray:
        """D_L written [N s/m ...], (6, 6), positive = dissipative, FLU."""
        return self.body.linear_damping_L + np.diag(self.fit.linear)

    @property
    def quadratic_diagonal_L(self) -> FloatArray:
        """Quadratic diagonal written [N s^2/m^2 ...], (6,)."""
        return self.body.quadratic_diagonal_L + self.fit.quadratic

    def wrench(self, nu_r_L: FloatArray) -> FloatArray:
        """The exported law's wrench ``-D(nu_r) nu_r`` [N, N m], (6,)."""
        return damping_wrench(self.linear_damping_L, np.diag(self.quadratic_diagonal_L),
                              self.body.forward_speed_L, nu_r_L)


def plan_bodies(uvms: UVMS, fit_range: FitRange, *, holds_forward_speed: bool = True,
                merge_fixed: bool = True) -> tuple[ExportedBody, ...]:
    """Every merged body of ``uvms`` with its fit (none where all drag is held exactly).

    Args:
        uvms: The model.
        fit_range: The fit's speeds.
        holds_forward_speed: The target holds D_LFS (UUV Simulator); else it is fitted.
        merge_fixed: As :func:`~uvms_pin.export.bodies.export_bodies`.
    """
    out = []
    for body in export_bodies(uvms, merge_fixed=merge_fixed):
        if not holds_forward_speed and np.any(body.forward_speed_L):
            body = dataclasses.replace(body, forward_speed_L=np.zeros((6, 6)),
                                       has_fitted_drag=True)
        fit = (fit_diagonal(body.fitted_part, fit_range) if body.has_fitted_drag
               else DiagonalFit.zero())
        out.append(ExportedBody(body, fit))
    return tuple(out)
