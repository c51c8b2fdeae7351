"""Gravity and buoyancy, paper eq. 40.9.

    [R_GB; T_GB] = [f_G + f_B; r_G x f_G + r_B x f_B]

Gravity ``f_G = m g`` acts on the rigid mass only, at the center of gravity;
added mass has no weight. Buoyancy ``f_B = -rho V g`` acts at the center of
buoyancy. Both are computed in the link frame L about its origin. All functions
accept stacks of bodies (leading dimension n).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hydrodynamics.spatial import cross

__all__ = ["gravity_wrench", "buoyancy_wrench"]

FloatArray = NDArray[np.float64]


def _vertical_force_wrench(R_WL: ArrayLike, f_up: ArrayLike, r_L: ArrayLike) -> FloatArray:
    """Wrench of a force ``f_up`` along W's +z applied at ``r_L``."""
    up_L = np.asarray(R_WL, dtype=np.float64)[..., 2, :]  # W's z axis in L
    f_L = np.asarray(f_up, dtype=np.float64)[..., None] * up_L
    return np.concatenate([f_L, cross(np.asarray(r_L, dtype=np.float64), f_L)], axis=-1)


def gravity_wrench(R_WL: ArrayLike, mass: ArrayLike, com_L: ArrayLike, g: float) -> FloatArray:
    """Weight of the rigid mass, eq. 40.9 (the f_G terms).

    Args:
        R_WL: Orientation of the link in W (z up), shape (..., 3, 3).
        mass: Rigid mass [kg], shape (...).
        com_L: Center of gravity in L [m], shape (..., 3).
        g: Gravity magnitude [m/s^2], acting along -z of W.

    Returns:
        Wrench about L's origin [N, N m], shape (..., 6), link frame.
    """
    return _vertical_force_wrench(R_WL, -g * np.asarray(mass, dtype=np.float64), com_L)


def buoyancy_wrench(
    R_WL: ArrayLike, volume: ArrayLike, cob_L: ArrayLike, rho: float, g: float
) -> FloatArray:
    """Buoyancy ``rho V g`` (upward) at the center of buoyancy, eq. 40.9 (f_B terms).

    Args:
        R_WL: Orientation of the link in W (z up), shape (..., 3, 3).
        volume: Displaced volume [m^3], shape (...).
        cob_L: Center of buoyancy in L [m], shape (..., 3).
        rho: Fluid density [kg/m^3].
        g: Gravity magnitude [m/s^2].

    Returns:
        Wrench about L's origin [N, N m], shape (..., 6), link frame.
    """
    return _vertical_force_wrench(R_WL, rho * g * np.asarray(volume, dtype=np.float64), cob_L)
