"""Fossen's 6x6 rigid-body inertia and Coriolis-centripetal matrices of one body.

For a body with (symmetric) 6x6 inertia ``M`` about its origin, linear first,
Fossen (2011), *Handbook of Marine Craft Hydrodynamics and Motion Control*,
Theorem 3.2 / eq. 3.46 (rigid body) and eq. 6.43 (added mass, with ``M = M_A``
and ``nu = nu_r``), gives the skew-symmetric parametrization

    C(nu) = [[0_3,           -S(M11 v + M12 w)],
             [-S(M11 v + M12 w), -S(M21 v + M22 w)]],

with ``nu = [v; w]`` and ``S(a) b = a x b``, so that ``C(nu) nu = nu x* (M nu)``
(the force cross product, :func:`hydrodynamics.force_cross`). The rigid-body
inertia about the body origin (Fossen 2011 eq. 3.44) is

    M_RB = [[m I_3, -m S(r_g)], [m S(r_g), I_g - m S(r_g)^2]],

with ``r_g`` the center of gravity and ``I_g`` the inertia about it. Both hold in
any right-handed body frame (FLU here, FRD in Fossen), as the cross product does.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hydrodynamics.spatial import skew

__all__ = ["coriolis_matrix", "rigid_body_inertia"]

FloatArray = NDArray[np.float64]


def coriolis_matrix(M: ArrayLike, nu: ArrayLike) -> FloatArray:
    """Fossen's ``C(nu)`` of a 6x6 inertia (eq. 3.46 for M_RB, eq. 6.43 for M_A).

    Args:
        M: Inertia about the body origin, body axes, linear first, shape (6, 6)
            [kg, kg m, kg m^2].
        nu: Twist ``[v; w]`` (``nu_r`` for added mass) [m/s, rad/s], shape (6,).

    Returns:
        C [kg/s, kg m/s, kg m^2/s], shape (6, 6), skew-symmetric for symmetric M.
    """
    M = np.asarray(M, dtype=np.float64)
    nu = np.asarray(nu, dtype=np.float64)
    p = M @ nu
    out = np.zeros((6, 6))
    out[:3, 3:] = -skew(p[:3])
    out[3:, :3] = -skew(p[:3])
    out[3:, 3:] = -skew(p[3:])
    return out


def rigid_body_inertia(mass: float, com: ArrayLike, inertia_com: ArrayLike) -> FloatArray:
    """``M_RB`` about the body origin (Fossen 2011 eq. 3.44), shape (6, 6).

    Args:
        mass: Rigid mass [kg].
        com: Center of gravity r_g in body axes [m], shape (3,).
        inertia_com: Inertia about r_g in body axes [kg m^2], shape (3, 3).
    """
    S = skew(np.asarray(com, dtype=np.float64))
    out = np.zeros((6, 6))
    out[:3, :3] = mass * np.eye(3)
    out[:3, 3:] = -mass * S
    out[3:, :3] = mass * S
    out[3:, 3:] = np.asarray(inertia_com, dtype=np.float64) - mass * S @ S
    return out
