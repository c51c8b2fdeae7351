"""The constrained dynamics' derivatives against central differences, with the fluid on.

Every derivative of ``constrained_forward_dynamics_derivatives`` is compared with the
central difference of ``constrained_forward_dynamics`` (the accelerations and the
multipliers) along ``uvms.integrate(q, h e_k)``, ``v + h e_k`` and ``tau + h e_k``, on the
BlueROV2 Heavy with its Alpha 5 arm in a 0.3 m/s current, moving, with the targets off the
frames (the Baumgarte position and velocity terms on). The rule is the project's
derivative rule (tests/derivatives/derivative_support.py): per row,
``|D_ij - F_ij| <= RTOL max_j |F_ij| + 10 (h^2 + eps / h) f_i``, ``f_i`` the row's largest
|value| over the evaluations (at least 1e-2 of the largest row's), RTOL = 1e-6; a missing
term (the fluid's, the kinematic Hessian's, the turning of the force) is off by O(1).
``a`` and ``lambda`` are affine in tau (bilateral rows): their differences by tau have no
truncation error, take the step ``TAU_STEP`` = 1e-3 and are held to their round-off alone,
``e_i = 10 eps / h max_i f_i`` for every row: a row of ``a`` the constraints fix (a weld
and an anchor leave the wrist's joint alone free) is a cancellation of terms of the
largest row's size, its derivative by tau exactly 0, its difference that round-off.
The ``f_i`` of ``a``'s rows include the free acceleration's ``M^-1 (tau - h)``: ``a`` is
the sum of it and ``M^-1 J^T lambda``, both far larger than ``a`` where the constraints
hold the body a light link pulls on.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
from contact_states import random_state

from hydrodynamics import Fluid
from uvms_pin.contact import (
    ContactError,
    ContactSettings,
    PlaneContact,
    PointAnchor,
    Weld,
    bind_constraints,
    constrained_forward_dynamics,
)
from uvms_pin.contact.derivatives import constrained_forward_dynamics_derivatives
from uvms_pin.errors import StateError

import models
from helpers import FD_STEP, central_difference_tolerance

CURRENT = Fluid(current=(0.3, 0.0, 0.0))
RTOL = 1e-6
TAU_STEP = 1e-3
NAMES = ("da_dq", "da_dv", "da_dtau", "dlambda_dq", "dlambda_dv", "dlambda_dtau")


def _constraints(uvms, q, case):
    """A weld of the wrist 1 cm and 0.02 rad off its target, an anchor of a wrist point
    5 mm off, a weld of the forearm with an anchor of the vehicle, a weld of the vehicle
    (targets where they are)."""
    data = uvms.model.createData()
    pin.framesForwardKinematics(uvms.model, data, q)
    wrist = data.oMf[uvms.model.getFrameId("alpha_wrist_link")]
    point = np.array([0.0, 0.01, 0.05])
    off = pin.SE3(pin.utils.rotate("z", 0.02) @ pin.utils.rotate("x", -0.01),
                  np.array([0.01, 0.0, -0.005]))
    return {"weld": [Weld("alpha_wrist_link", wrist * off)],
            "anchor": [PointAnchor("alpha_wrist_link", point, wrist.act(point) + 0.005)],
            "weld+anchor": [Weld("alpha_forearm_link"),
                            PointAnchor("vehicle", (0.1, 0.0, 0.0))],
            "vehicle weld": [Weld("vehicle")]}[case]


def _differences(uvms, q, v, tau, bound, settings):
    """Central differences of ``(a, lambda)`` by q (on the manifold), v and tau, and the
    largest |value| of each row over the evaluations (for ``a``, also of the free
    acceleration ``M^-1 (tau - h)``, the size of the terms ``a`` sums)."""
    def evaluate(qs, vs, ts):
        a, forces = constrained_forward_dynamics(uvms, qs, vs, ts, bound, settings)
        return np.concatenate([a, forces.multipliers])

    def free(qs, vs, ts):  # a = a_free + M^-1 J^T lambda: its terms' size
        return np.abs(uvms.forward_dynamics(qs, vs, ts))

    sizes, out = 0.0, []
    for arg, step in enumerate((FD_STEP, FD_STEP, TAU_STEP)):
        columns = []
        for k in range(uvms.nv):
            e = np.zeros(uvms.nv)
            e[k] = step
            sides = []
            for s in (1.0, -1.0):
                args = [uvms.integrate(q, s * e) if arg == 0 else q,
                        v + s * e if arg == 1 else v, tau + s * e if arg == 2 else tau]
                sides.append(evaluate(*args))
                sizes = np.maximum(sizes, np.abs(sides[-1]))
                sizes[:uvms.nv] = np.maximum(sizes[:uvms.nv], free(*args))
            columns.append((sides[0] - sides[1]) / (2.0 * step))
        out.append(np.stack(columns, axis=1))
    return out, sizes


def _relative_error(D, F, f, affine):
    """The largest ``|D - F| / (s_i + e_i / RTOL)`` (the module docstring's rule; by tau,
    affine, ``e_i`` is its round-off part alone, ``10 eps / h max_i f_i``)."""
    if affine:
        own = np.full(f.shape, 10.0 * np.finfo(float).eps / TAU_STEP * f.max())
    else:
        own = central_difference_tolerance(FD_STEP, np.maximum(f, 1e-2 * f.max()))
    scale = np.abs(F).max(axis=1) + own / RTOL + 1e-300
    return float((np.abs(D - F) / scale[:, None]).max())


def _check(uvms, q, v, tau, constraints, settings):
    bound = bind_constraints(uvms, constraints, q)
    got = constrained_forward_dynamics_derivatives(uvms, q, v, tau, bound, settings)
    (fq, fv, ft), sizes = _differences(uvms, q, v, tau, bound, settings)
    nv = uvms.nv
    expected = (fq[:nv], fv[:nv], ft[:nv], fq[nv:], fv[nv:], ft[nv:])
    errors = {}
    for name, D, F in zip(NAMES, got, expected, strict=True):
        assert D.shape == F.shape, (name, D.shape, F.shape)
        assert np.all(np.isfinite(D)), name
        f = sizes[:nv] if name.startswith("da") else sizes[nv:]
        errors[name] = _relative_error(D, F, f, affine=name.endswith("tau"))
    assert max(errors.values()) <= RTOL, errors
    return got, errors


@pytest.mark.parametrize("case", ["weld", "anchor", "weld+anchor", "vehicle weld"])
def test_derivatives_equal_central_differences_with_the_current(case, rng):
    uvms = models.uvms("bluerov2_heavy_alpha5", fluid=CURRENT)
    for settings in (ContactSettings(), ContactSettings(kp=400.0, kd=40.0)):
        q, v, tau = random_state(uvms, rng)
        got, _ = _check(uvms, q, v, tau, _constraints(uvms, q, case), settings)
        # the current is in: in still water the force's derivatives differ
        still = models.uvms("bluerov2_heavy_alpha5")
        bound = bind_constraints(uvms, _constraints(uvms, q, case), q)
        other = constrained_forward_dynamics_derivatives(still, q, v, tau, bound, settings)
        assert max(np.abs(other[k] - got[k]).max() / np.abs(got[k]).max()
                   for k in (3, 4)) > 1e-2


def test_the_method_delegates_and_no_constraint_is_the_free_dynamics(rng):
    uvms = models.uvms("bluerov2_heavy_alpha5", fluid=CURRENT)
    q, v, tau = random_state(uvms, rng)
    constraints = _constraints(uvms, q, "weld+anchor")  # targets None: bound at q
    got = uvms.constrained_forward_dynamics_derivatives(q, v, tau, constraints)
    bound = bind_constraints(uvms, constraints, q)
    for mine, theirs in zip(got, constrained_forward_dynamics_derivatives(uvms, q, v, tau,
                                                                          bound), strict=True):
        np.testing.assert_array_equal(mine, theirs)
    free = uvms.constrained_forward_dynamics_derivatives(q, v, tau, [])
    for mine, theirs in zip(free[:3], uvms.forward_dynamics_derivatives(q, v, tau),
                            strict=True):
        np.testing.assert_allclose(mine, theirs, rtol=1e-9, atol=1e-9 * np.abs(theirs).max())
    assert [x.shape for x in free[3:]] == [(0, uvms.nv)] * 3


def test_a_plane_contact_is_refused_in_one_line():
    uvms = models.uvms("bluerov2_heavy_alpha5")
    q, zero = uvms.neutral(), np.zeros(uvms.nv)
    contact = PlaneContact("vehicle", [(0.2, 0.0, -0.15)], offset=float(q[2] - 0.15))
    with pytest.raises(ContactError) as caught:
        uvms.constrained_forward_dynamics_derivatives(q, zero, zero, [Weld("alpha_wrist_link"),
                                                                       contact])
    message = str(caught.value)
    assert "PlaneContact on frame 'vehicle' is unilateral" in message and "\n" not in message


def test_a_bad_state_is_a_one_line_error_not_a_nan():
    uvms = models.uvms("bluerov2_heavy_alpha5")
    q, zero = uvms.neutral(), np.zeros(uvms.nv)
    with pytest.raises(StateError) as caught:
        uvms.constrained_forward_dynamics_derivatives(q, np.full(uvms.nv, np.nan), zero,
                                                      [Weld("alpha_wrist_link")])
    assert "\n" not in str(caught.value)
