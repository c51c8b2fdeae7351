r"""Added mass of an ellipsoid in an ideal fluid (Lamb's coefficients).

For an ellipsoid with semi-axes ``a, b, c`` along x, y, z, Lamb (Hydrodynamics,
6th ed. 1932, sections 114 and 373) gives the added mass through the integrals

    alpha0 = a b c \\int_0^inf dl / ((a^2 + l) D(l)),  D = sqrt((a^2+l)(b^2+l)(c^2+l))

(``beta0`` and ``gamma0`` with b and c in the first factor). They are Carlson's
symmetric elliptic integral R_D (Carlson 1995, Numer. Algorithms 10),
``alpha0 = 2/3 a b c R_D(b^2, c^2, a^2)``, evaluated by
:func:`scipy.special.elliprd`. Then (Imlay 1961, DTMB Report 1528, eqs. for the
ellipsoid) with V the ellipsoid volume:

    m_11 = alpha0 / (2 - alpha0) rho V                       (and cyclic)
    I_44 = rho V / 5 (b^2 - c^2)^2 (gamma0 - beta0)
           / (2 (b^2 - c^2) + (b^2 + c^2)(beta0 - gamma0))   (and cyclic)

Checks: a sphere has alpha0 = beta0 = gamma0 = 2/3, m_ii = rho V / 2 and no
rotational added inertia; alpha0 + beta0 + gamma0 = 2 for every ellipsoid.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray
from scipy.special import elliprd

from hydrodynamics._checks import positive

__all__ = ["lamb_integrals", "ellipsoid_added_mass"]


def lamb_integrals(a: float, b: float, c: float) -> tuple[float, float, float]:
    """Lamb's ``(alpha0, beta0, gamma0)`` for semi-axes ``a, b, c`` [m] (dimensionless)."""
    a = positive("a", a, "ellipsoid: ")
    b = positive("b", b, "ellipsoid: ")
    c = positive("c", c, "ellipsoid: ")
    abc = a * b * c
    alpha0 = 2.0 / 3.0 * abc * float(elliprd(b * b, c * c, a * a))
    beta0 = 2.0 / 3.0 * abc * float(elliprd(c * c, a * a, b * b))
    gamma0 = 2.0 / 3.0 * abc * float(elliprd(a * a, b * b, c * c))
    return alpha0, beta0, gamma0


def _rotational(rho_v: float, s2: float, t2: float, g_s: float, g_t: float) -> float:
    """Rotational added inertia about the axis normal to semi-axes s and t.

    ``rho V / 5 (s^2 - t^2)^2 (g_t - g_s) / (2 (s^2 - t^2) + (s^2 + t^2)(g_s - g_t))``,
    which tends to 0 when s = t (axisymmetric rotation displaces no fluid).
    """
    d = s2 - t2
    if abs(d) <= 1e-10 * (s2 + t2):
        return 0.0
    return rho_v / 5.0 * d * d * (g_t - g_s) / (2.0 * d + (s2 + t2) * (g_s - g_t))


def ellipsoid_added_mass(a: float, b: float, c: float, rho: float) -> NDArray[np.float64]:
    """Diagonal 6x6 added mass of an ellipsoid about its center, in its principal axes.

    Args:
        a: Semi-axis along x [m].
        b: Semi-axis along y [m].
        c: Semi-axis along z [m].
        rho: Fluid density [kg/m^3].

    Returns:
        Added-mass matrix, shape (6, 6), linear first: [kg] on the first three
        diagonal entries, [kg m^2] on the last three.
    """
    rho = positive("rho", rho, "ellipsoid: ")
    alpha0, beta0, gamma0 = lamb_integrals(a, b, c)
    rho_v = rho * 4.0 / 3.0 * math.pi * a * b * c
    a2, b2, c2 = a * a, b * b, c * c
    diag = [
        alpha0 / (2.0 - alpha0) * rho_v,
        beta0 / (2.0 - beta0) * rho_v,
        gamma0 / (2.0 - gamma0) * rho_v,
        _rotational(rho_v, b2, c2, beta0, gamma0),
        _rotational(rho_v, c2, a2, gamma0, alpha0),
        _rotational(rho_v, a2, b2, alpha0, beta0),
    ]
    return np.diag(diag)
