"""The fins in a simulate run: their generalized force as a law of (t, q, v).

A model with fins (UUV Simulator fin plugins, :mod:`uvms_pin.dynamics.fins`) feels
their lift and drag whenever it moves through the water, whatever the fin angles:
``simulate`` adds the fins' generalized force (:meth:`uvms_pin.UVMS.fin_generalized_force`)
at the commanded angles to tau at every evaluation of the dynamics (each Runge-Kutta
stage, each adaptive step), so the passive forces at zero angle act too. The angles
(``fin_angles``) are a constant (n_fins,) [rad], a law ``(t, q, v) -> (n_fins,)``, or
None (all 0). With a controller (the :class:`~uvms_pin.sim.simulator.Simulator` at the
control rate) the fin force is evaluated at the start of every ``dt`` step and held
over it, the controller's output over the whole period.
"""

from __future__ import annotations

import warnings
from collections.abc import Callable

import numpy as np
from numpy.typing import ArrayLike, NDArray

from uvms_pin._arrays import as_float_array, as_vector
from uvms_pin.errors import SimulationArgumentError, StateError, UVMSWarning
from uvms_pin.system import UVMS

__all__ = ["FinAngles", "fin_force_law", "warn_without_fins"]

FloatArray = NDArray[np.float64]
FinAngles = Callable[[float, FloatArray, FloatArray], ArrayLike] | ArrayLike | None
"""Commanded fin angles [rad]: a law ``(t, q, v) -> (n_fins,)``, a constant, or None (0)."""


def fin_force_law(uvms: UVMS, fin_angles: FinAngles
                  ) -> Callable[[float, FloatArray, FloatArray], FloatArray] | None:
    """The fins' generalized force ``(t, q, v) -> (nv,)`` [N, N m], or None without fins.

    Args:
        uvms: The system.
        fin_angles: The commanded angles (module docstring).

    Raises:
        SimulationArgumentError: for angles given to a model without fins.
        StateError: for a constant of the wrong size or not finite.
    """
    n = len(uvms.fins)
    if n == 0:
        if fin_angles is not None:
            raise SimulationArgumentError(f"fin_angles given, but model "
                                          f"'{uvms.description.robot_name}' has no fins")
        return None
    if fin_angles is None or not callable(fin_angles):
        constant = np.zeros(n) if fin_angles is None else as_vector("fin_angles", fin_angles,
                                                                    n).copy()
        return lambda t, q, v: uvms.fin_generalized_force(q, v, constant)
    law = fin_angles

    def force(t: float, q: FloatArray, v: FloatArray) -> FloatArray:
        angles = as_float_array("fin_angles(t, q, v)", law(t, q, v))
        if angles.shape != (n,):
            raise StateError(f"fin_angles(t, q, v) must return {n} angles, got shape "
                             f"{angles.shape}")
        return uvms.fin_generalized_force(q, v, angles)

    return force


def warn_without_fins(uvms: UVMS, what: str) -> None:
    """Warn that ``what`` (a batch rollout, an optimal-control model) leaves the fins out.

    Their force depends on the state and the angles, which these compiled paths do not
    take; ``simulate`` and the :class:`~uvms_pin.sim.simulator.Simulator` include them.
    """
    if uvms.fins:
        warnings.warn(f"{what} leaves out the lift and drag of the {len(uvms.fins)} fin(s) of "
                      f"model '{uvms.description.robot_name}' (simulate and Simulator include "
                      "them)", UVMSWarning, stacklevel=3)
