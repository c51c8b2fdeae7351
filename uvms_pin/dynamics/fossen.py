"""One body's terms of Fossen's equation of motion, as matrices (a result dataclass).

Fossen (2011), *Handbook of Marine Craft Hydrodynamics and Motion Control*, eq.
8.1 / 6.x for a body with current (all at the body origin, body axes, linear
first):

    M_RB nu_dot + C_RB(nu) nu + M_A nu_r_dot + C_A(nu_r) nu_r + D(nu_r) nu_r + g(eta)
        = tau,

with ``nu_r = nu - [R^T v_c; 0]`` and ``nu_r_dot = nu_dot + [w x R^T v_c; 0]``
(:func:`hydrodynamics.relative_twist_rate_offset`). Signs are Fossen's
left-hand-side ones: each term is the negative of the applied wrench of
:meth:`uvms_pin.UVMS.body_wrenches`. The body frame is this project's link frame
(FLU for the vehicle); :mod:`hydrodynamics.conventions` converts to FRD.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

__all__ = ["FossenMatrices"]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class FossenMatrices:
    """Fossen's matrices of one body at one state (body origin, body axes, linear first).

    Attributes:
        body: Link name.
        nu: Body twist ``[u, v, w, p, q, r]`` [m/s, rad/s], shape (6,).
        nu_r: Twist relative to the current [m/s, rad/s], shape (6,).
        nu_r_rate_offset: ``nu_r_dot - nu_dot = [w x R^T v_c; 0]`` [m/s^2], shape (6,).
        M_RB: Rigid-body inertia of the link alone (its ``<inertial>`` and lumped
            loads), or of the body Gazebo merges when the link's plugin block
            describes the links fixed to it (:mod:`uvms_pin.readers.merged_bodies`;
            ``damping`` and ``g`` then are that body's too), Fossen eq. 3.44, shape
            (6, 6) [kg, kg m, kg m^2].
        M_A: Added mass, positive ``M_A = -[X_udot ...]`` (Fossen eq. 6.x), (6, 6).
        C_RB: Rigid-body Coriolis-centripetal matrix C_RB(nu), Fossen eq. 3.46, (6, 6).
        C_A: Added-mass Coriolis-centripetal matrix C_A(nu_r), Fossen eq. 6.43, (6, 6).
        D: Damping-law matrix ``D_L + u_r D_LFS + Q diag(|nu_r|)``
            (:mod:`hydrodynamics.damping`; Fossen eqs. 6.57-6.62), (6, 6).
        damping: The whole damping force on the left-hand side, ``D(nu_r) nu_r``
            plus the strips' and lines' drag (which has no matrix form) [N, N m],
            shape (6,): the negative of the body's ``drag`` wrench.
        g: Restoring forces g(eta) (gravity and buoyancy, left-hand side, Fossen
            eq. 4.6) [N, N m], shape (6,).
    """

    body: str
    nu: FloatArray
    nu_r: FloatArray
    nu_r_rate_offset: FloatArray
    M_RB: FloatArray
    M_A: FloatArray
    C_RB: FloatArray
    C_A: FloatArray
    D: FloatArray
    damping: FloatArray
    g: FloatArray

    def residual(self, nu_dot: FloatArray, tau: FloatArray) -> FloatArray:
        """``M_RB nu_dot + C_RB nu + M_A nu_r_dot + C_A nu_r + damping + g - tau`` (6,)."""
        nu_r_dot = np.asarray(nu_dot) + self.nu_r_rate_offset
        return (self.M_RB @ nu_dot + self.C_RB @ self.nu + self.M_A @ nu_r_dot
                + self.C_A @ self.nu_r + self.damping + self.g - np.asarray(tau))
