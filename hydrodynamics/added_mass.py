"""Added-mass wrench, paper eq. 40.2.

    [R_A*; T_A*] = -I_A [dv_rel; dw_rel] - [[w~, 0], [v~, w~]] I_A [v_rel; w_rel]

with the relative twist ``nu_r = [v_rel; w_rel]`` taken about the point where the
6x6 matrix ``I_A`` (here ``M_A``) is given and its rate ``nu_r_dot`` the time
derivative of its body-frame components. The operator is ``nu_r x*``
(:func:`hydrodynamics.spatial.force_cross`); its velocity term yields the Munk
moment ``(m22 - m11) u v`` on an elongated body and does no work on ``nu_r``.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hydrodynamics.spatial import force_cross

__all__ = ["added_mass_wrench", "added_mass_velocity_wrench"]

FloatArray = NDArray[np.float64]


def added_mass_velocity_wrench(M_A: ArrayLike, nu_r: ArrayLike) -> FloatArray:
    """Velocity-product part of eq. 40.2: ``-nu_r x* (M_A nu_r)``.

    Args:
        M_A: Added mass about the reference point, shape (..., 6, 6), body axes.
        nu_r: Relative twist [m/s, rad/s], shape (..., 6), body frame.

    Returns:
        Wrench about the reference point [N, N m], shape (..., 6), body frame.
    """
    nu_r = np.asarray(nu_r, dtype=np.float64)
    momentum = np.einsum("...ij,...j->...i", np.asarray(M_A, dtype=np.float64), nu_r)
    return -force_cross(nu_r, momentum)


def added_mass_wrench(M_A: ArrayLike, nu_r: ArrayLike, nu_r_dot: ArrayLike) -> FloatArray:
    """Added-mass wrench of eq. 40.2, ``-M_A nu_r_dot - nu_r x* (M_A nu_r)``.

    Args:
        M_A: Added mass about the reference point, shape (..., 6, 6), body axes.
        nu_r: Relative twist [m/s, rad/s], shape (..., 6), body frame.
        nu_r_dot: Rate of ``nu_r``'s body-frame components [m/s^2, rad/s^2],
            shape (..., 6).

    Returns:
        Wrench about the reference point [N, N m], shape (..., 6), body frame.
    """
    M_A = np.asarray(M_A, dtype=np.float64)
    accel = np.einsum("...ij,...j->...i", M_A, np.asarray(nu_r_dot, dtype=np.float64))
    return -accel + added_mass_velocity_wrench(M_A, nu_r)
