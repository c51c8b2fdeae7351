"""Per-body environment wrenches and their projection through the body Jacobians.

For body i with LOCAL Jacobian ``J_i`` the generalized force of a wrench ``F_i``
(link frame, about the link origin) is ``J_i^T F_i``: Kane's
``sum_i (dv_i/du_r . R_i + dw_i/du_r . T_i)`` of eq. 40.13 in matrix form.

The ``drag`` term is the strips' (eqs. 40.3-40.8) plus the per-body damping law
``-D(nu_r) nu_r`` of :mod:`hydrodynamics.damping` (Fossen 2011, eqs. 6.57-6.62).

Added mass (eq. 40.2) is split: ``-M_A,i J_i a`` goes into the mass matrix,
``M = M_RB + sum_i J_i^T M_A,i J_i``, never as a force from a previous step's
acceleration; the rest, ``-M_A,i (J_dot_i v + [w x R^T v_c; 0]) - nu_r x* M_A,i
nu_r``, goes into ``h``.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from hydrodynamics import (
    Fluid,
    added_mass_velocity_wrench,
    buoyancy_wrench,
    damping_wrenches,
    drag_wrenches,
    gravity_wrench,
    relative_twist,
    relative_twist_rate_offset,
)
from hydrodynamics.line_drag import segment_wrenches
from uvms_pin.dynamics.body_arrays import BodyArrays
from uvms_pin.dynamics.kinematics import BodyKinematics
from uvms_pin.dynamics.options import TERMS, HydroOptions

__all__ = ["environment_wrenches", "project"]

FloatArray = NDArray[np.float64]


def _current(fluid: Fluid, options: HydroOptions) -> FloatArray:
    return np.asarray(fluid.current) if options.current else np.zeros(3)


def environment_wrenches(
    bodies: BodyArrays,
    kin: BodyKinematics,
    fluid: Fluid,
    options: HydroOptions,
    a: FloatArray | None = None,
) -> dict[str, FloatArray]:
    """Wrench of each environment term on each body.

    Args:
        bodies: Packed bodies.
        kin: Their kinematics at the state.
        fluid: Fluid (density, gravity, current in W).
        options: Which terms are on (off terms are zero).
        a: Generalized acceleration (nv,) for the added-mass term; None for its
            velocity-dependent part only (as if a = 0).

    Returns:
        Term name -> wrenches (n, 6) [N, N m] in the link frames about their
        origins, with keys ``added_mass``, ``drag``, ``buoyancy``, ``gravity``.
    """
    n = bodies.n
    zero = np.zeros((n, 6))
    out = {t: zero.copy() for t in TERMS}
    v_c = _current(fluid, options)
    nu_r = relative_twist(kin.nu_L, kin.R_WL, v_c)
    if options.added_mass:
        rate = kin.a_bias_L + relative_twist_rate_offset(kin.nu_L, kin.R_WL, v_c)
        if a is not None:
            rate = rate + np.einsum("bkj,j->bk", kin.J_L, a)
        out["added_mass"] = -np.einsum("bij,bj->bi", bodies.added_mass_L, rate) + (
            added_mass_velocity_wrench(bodies.added_mass_L, nu_r)
        )
    if options.drag:
        out["drag"] = drag_wrenches(bodies.strips, bodies.strip_body, nu_r) + (
            segment_wrenches(bodies.segments, bodies.segment_body, nu_r))
        if bodies.has_damping_law:
            out["drag"] += damping_wrenches(
                bodies.linear_damping_L,
                bodies.quadratic_damping_L,
                bodies.forward_speed_damping_L,
                nu_r,
            )
    if options.buoyancy:
        out["buoyancy"] = buoyancy_wrench(kin.R_WL, bodies.volume, bodies.cob_L, fluid.rho, fluid.g)
    if options.gravity:
        out["gravity"] = gravity_wrench(kin.R_WL, bodies.mass, bodies.com_L, fluid.g)
    return out


def project(kin: BodyKinematics, wrenches: FloatArray) -> FloatArray:
    """Generalized force ``sum_i J_i^T F_i`` of per-body wrenches.

    Args:
        kin: Kinematics (LOCAL Jacobians).
        wrenches: Wrenches (n, 6) in the link frames about their origins.

    Returns:
        Generalized force, shape (nv,): [R_C0-like (3), T_C0-like (3), joints].
    """
    return np.einsum("bki,bk->i", kin.J_L, wrenches)
