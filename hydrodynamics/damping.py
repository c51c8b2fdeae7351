"""The Fossen-form damping law: linear, forward-speed and quadratic damping per body.

For one body with relative twist ``nu_r = [u, v, w, p, q, r]`` (link origin, link
axes, linear first; :func:`hydrodynamics.relative_twist`), the damping force on
the left-hand side of Fossen's equation of motion is

    D(nu_r) nu_r = D_L nu_r + u_r D_LFS nu_r + D_Q(|nu_r|) nu_r,
    D_Q(|nu_r|)[i, j] = Q[i, j] |nu_r,j|,

and the wrench applied to the body is ``-D(nu_r) nu_r`` [N, N m], in the link
frame about its origin. Sources: Fossen, *Handbook of Marine Craft Hydrodynamics
and Motion Control* (2011), eqs. 6.57-6.62 (linear plus quadratic damping, the
nonlinear part ``D_n(nu) = -[X_|u|u |u| ...]``); UUV Simulator's
``HMFossen::ComputeDampingMatrix`` (uuv_gazebo_plugins, HydrodynamicModel.cc),
``D = -DLin - u DLinForwardSpeed - DNonLin |nu|`` and force ``-D nu``, where
``u`` is the signed relative surge speed (``_vel[0]``) and the coefficients are
given with SNAME sign (negative = dissipative) in Fossen's FRD body axes.

Here the coefficients are "positive = dissipative" (``D_L = -DLin`` of UUV after
the FLU/FRD change of :mod:`hydrodynamics.conventions`), and the body axes are the
link's (FLU for the vehicle). The coefficients come from the URDF's
``<hydrodynamics><linear_damping/><quadratic_damping/>`` (docs/urdf.md); the
power ``-nu_r . D(nu_r) nu_r`` of the D_L and D_Q parts is never positive (checked
by :class:`hydrodynamics.HydroOverride`); the D_LFS part changes sign with u_r.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

__all__ = ["damping_wrench", "damping_wrenches", "damping_wrench_jacobian"]

FloatArray = NDArray[np.float64]


def damping_wrench(
    linear_L: FloatArray,
    quadratic_L: FloatArray,
    forward_speed_L: FloatArray,
    nu_r_L: FloatArray,
) -> FloatArray:
    """Damping wrench ``-D(nu_r) nu_r`` on one body.

    Args:
        linear_L: D_L [N s/m ...], shape (6, 6), link axes about the link origin.
        quadratic_L: Q [N s^2/m^2 ...] of ``D_Q[i, j] = Q[i, j] |nu_j|``, shape (6, 6).
        forward_speed_L: D_LFS [N s^2/m^2 ...], multiplied by the signed u_r, (6, 6).
        nu_r_L: Relative twist ``[v - R^T v_c; w]`` [m/s, rad/s], shape (6,).

    Returns:
        Wrench [N, N m], shape (6,), link frame about its origin (linear first).
    """
    nu = np.asarray(nu_r_L, dtype=np.float64)
    return -(linear_L @ nu + nu[0] * (forward_speed_L @ nu) + quadratic_L @ (np.abs(nu) * nu))


def damping_wrenches(
    linear_L: FloatArray,
    quadratic_L: FloatArray,
    forward_speed_L: FloatArray,
    nu_r_L: FloatArray,
) -> FloatArray:
    """:func:`damping_wrench` for n bodies at once.

    Args:
        linear_L: D_L per body, shape (n, 6, 6).
        quadratic_L: Q per body, shape (n, 6, 6).
        forward_speed_L: D_LFS per body, shape (n, 6, 6).
        nu_r_L: Relative twists, shape (n, 6) [m/s, rad/s].

    Returns:
        Wrenches [N, N m], shape (n, 6), each in its link frame about its origin.
    """
    nu = np.asarray(nu_r_L, dtype=np.float64)
    lin = np.einsum("bij,bj->bi", linear_L, nu)
    fwd = nu[:, :1] * np.einsum("bij,bj->bi", forward_speed_L, nu)
    quad = np.einsum("bij,bj->bi", quadratic_L, np.abs(nu) * nu)
    return -(lin + fwd + quad)


def damping_wrench_jacobian(
    linear_L: FloatArray,
    quadratic_L: FloatArray,
    forward_speed_L: FloatArray,
    nu_r_L: FloatArray,
) -> FloatArray:
    """Derivative of :func:`damping_wrench` with respect to nu_r, shape (6, 6).

    ``d(-D nu)/d nu = -(D_L + u_r D_LFS + (D_LFS nu) e_0^T + 2 Q diag(|nu|))``
    [N s/m, ...]; ``|nu_j| nu_j`` has the derivative ``2 |nu_j|``, continuous at 0.
    """
    nu = np.asarray(nu_r_L, dtype=np.float64)
    fwd = nu[0] * forward_speed_L
    fwd[:, 0] += forward_speed_L @ nu
    return -(linear_L + fwd + 2.0 * quadratic_L * np.abs(nu)[None, :])
