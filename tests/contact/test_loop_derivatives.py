"""The closed loop's derivatives against central differences, with the fluid on.

Every derivative of ``environment_forward_dynamics_derivatives`` is compared with the
central difference of ``environment_forward_dynamics`` (the augmented accelerations
``[a; theta_ddot]`` and the multipliers) along ``(uvms.integrate(q, h e_k), theta)``,
``theta + h``, ``v + h e_k``, ``theta_dot + h``, ``tau + h e_k`` and the valve torque
``+ h``, on the BlueROV2 Heavy with its Alpha 5 in a 0.3 m/s current, moving, the wrist
grasping a valve whose axis is not the wrist's, the grasp 1 cm and 0.03 rad off its
handle (the Baumgarte terms act). The rule is test_constrained_derivatives.py's (the
project's derivative rule, RTOL = 1e-6 per row); leaving out a piece (the turning of the
handle's frame, the turning of the wrenches, the fluid) is off by far more.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
from contact_states import random_state

import uvms_pin.contact.loop_derivatives as loop
from hydrodynamics import Fluid
from uvms_pin.contact import (
    ContactError,
    Grasp,
    Hatch,
    PlaneContact,
    PointAnchor,
    Valve,
    Weld,
    augmented_model,
    bind_constraints,
    environment_forward_dynamics,
)
from uvms_pin.contact.loop_derivatives import environment_forward_dynamics_derivatives

import models
from helpers import FD_STEP, central_difference_tolerance

CURRENT = Fluid(current=(0.3, 0.0, 0.0))
RTOL = 1e-6
TAU_STEP = 1e-3
OFFSET = pin.SE3(pin.utils.rotate("z", 0.03) @ pin.utils.rotate("y", 0.02),
                 np.array([0.01, -0.005, 0.0]))
NAMES = ("da_dx", "da_dv", "da_dtau", "dlambda_dx", "dlambda_dv", "dlambda_dtau")


def _setup(uvms, q, case):
    """The valve near the wrist, tilted; the constraints, the valves and their state."""
    data = uvms.model.createData()
    pin.framesForwardKinematics(uvms.model, data, q)
    wrist = data.oMf[uvms.model.getFrameId("alpha_wrist_link")]
    placement = wrist * pin.SE3(pin.utils.rotate("x", 0.3), np.array([0.0, 0.02, 0.01]))
    friction = 0.0 if case == "frictionless still" else 1.0
    if case == "a hatch":  # its weight in water about a tilted hinge, frictionless
        valve = Hatch("valve", placement, axis=(1.0, 0.2, 0.1), inertia=0.2, mass=3.0,
                      com=(0.0, 0.25, 0.05), volume=1e-3)
    else:
        valve = Valve("valve", placement, axis=(0.2, 0.1, 1.0), inertia=0.05,
                      friction=friction, breakaway=1.5 * friction)
    constraints = [Grasp("alpha_wrist_link", "valve", OFFSET)]
    if case == "with an anchor":
        anchor = PointAnchor("vehicle", (0.1, 0.0, 0.0))
        constraints = [*bind_constraints(uvms, [anchor], q), *constraints]
    theta_dot = 0.0 if case == "frictionless still" else 0.7
    torque = 0.3 if case == "with an anchor" else 0.0
    return constraints, [valve], (0.2, theta_dot), torque


def _differences(uvms, q, v, tau, constraints, valves, env_state, torque):
    """Central differences of ``([a; theta_ddot], lambda)`` by x, v and the generalized
    force, and each row's largest |value| over the evaluations (a's: also the free
    acceleration's)."""
    nv = uvms.nv

    def evaluate(dq, dv, dtau):
        qs = uvms.integrate(q, dq[:nv])
        state = (env_state[0] + dq[nv], env_state[1] + dv[nv])
        a, theta_ddot, forces = environment_forward_dynamics(
            uvms, qs, v + dv[:nv], tau + dtau[:nv], constraints, valves, state,
            valve_torque=[torque + dtau[nv]])
        free = np.abs(uvms.forward_dynamics(qs, v + dv[:nv], tau + dtau[:nv]))
        return np.concatenate([a, theta_ddot, forces.constraints.multipliers]), free

    sizes, out = 0.0, []
    for arg, step in enumerate((FD_STEP, FD_STEP, TAU_STEP)):
        columns = []
        for k in range(nv + 1):
            sides = []
            for s in (1.0, -1.0):
                e = [np.zeros(nv + 1) for _ in range(3)]
                e[arg][k] = s * step
                value, free = evaluate(*e)
                sides.append(value)
                sizes = np.maximum(sizes, np.abs(value))
                sizes[:nv] = np.maximum(sizes[:nv], free)
            columns.append((sides[0] - sides[1]) / (2.0 * step))
        out.append(np.stack(columns, axis=1))
    return out, sizes


def _errors(uvms, q, v, tau, constraints, valves, env_state, torque):
    got = environment_forward_dynamics_derivatives(uvms, q, v, tau, constraints, valves,
                                                   env_state, valve_torque=[torque])
    (fx, fv, ft), sizes = _differences(uvms, q, v, tau, constraints, valves, env_state, torque)
    n = uvms.nv + 1
    expected = (fx[:n], fv[:n], ft[:n], fx[n:], fv[n:], ft[n:])
    errors = {}
    for name, D, F in zip(NAMES, got, expected, strict=True):
        assert D.shape == F.shape, (name, D.shape, F.shape)
        f = sizes[:n] if name.startswith("da") else sizes[n:]
        if name.endswith("tau"):  # affine: the round-off alone
            own = np.full(f.shape, 10.0 * np.finfo(float).eps / TAU_STEP * f.max())
        else:
            own = central_difference_tolerance(FD_STEP, np.maximum(f, 1e-2 * f.max()))
        scale = np.abs(F).max(axis=1) + own / RTOL + 1e-300
        errors[name] = float((np.abs(D - F) / scale[:, None]).max())
    return errors


@pytest.mark.parametrize("case", ["turning", "frictionless still", "with an anchor",
                                  "a hatch"])
def test_derivatives_equal_central_differences_with_the_current(case, rng):
    uvms = models.uvms("bluerov2_heavy_alpha5", fluid=CURRENT)
    q, v, tau = random_state(uvms, rng)
    errors = _errors(uvms, q, v, tau, *_setup(uvms, q, case))
    assert max(errors.values()) <= RTOL, errors


@pytest.mark.parametrize("piece", ["handle_turning", "force_turning", "fluid",
                                   "weight_torque_derivatives"])
def test_leaving_a_piece_out_fails(piece, rng, monkeypatch):
    uvms = models.uvms("bluerov2_heavy_alpha5", fluid=CURRENT)
    q, v, tau = random_state(uvms, rng)
    setup = _setup(uvms, q, "a hatch" if piece == "weight_torque_derivatives" else "turning")
    if piece == "fluid":  # the still water's derivatives at the current's solution
        still = models.uvms("bluerov2_heavy_alpha5")
        monkeypatch.setattr(uvms, "inverse_dynamics_derivatives",
                            still.inverse_dynamics_derivatives)
    else:
        original = getattr(loop, piece)
        monkeypatch.setattr(loop, piece, lambda *args: 0.0 * original(*args))
    errors = _errors(uvms, q, v, tau, *setup)
    assert max(errors.values()) > 1e-3, errors


def test_the_grasp_rows_are_pinocchios(rng):
    """The module's rows: ``J v = Ad(oMc1^-1)(V_2 - V_1)`` and the drift
    ``Ad(oMc1^-1)(A_2 - A_1) - v_1 x J v`` of Pinocchio's FrameAnchorConstraintModel."""
    uvms = models.uvms("bluerov2_heavy_alpha5")
    q, _, _ = random_state(uvms, rng)
    (grasp,), (valve,), _, _ = _setup(uvms, q, "turning")
    model = augmented_model(uvms.model, [valve])
    data = model.createData()
    q_aug, v_aug = np.concatenate([q, [0.4]]), rng.normal(size=model.nv)
    pin.forwardKinematics(model, data, q_aug, v_aug, np.zeros(model.nv))
    pin.computeJointJacobians(model, data, q_aug)
    frame = model.frames[model.getFrameId(grasp.frame)]
    j1, j2 = model.getJointId("valve"), frame.parentJoint
    constraint = pin.FrameAnchorConstraintModel(model, j1, valve.handle * OFFSET, j2,
                                                frame.placement)
    cdata = constraint.createData()
    constraint.calc(model, data, cdata)
    oMc1 = data.oMi[j1] * valve.handle * OFFSET
    Ad = oMc1.inverse().action
    V = [data.oMi[j].act(data.v[j]).vector for j in (j1, j2)]
    A = [data.oMi[j].act(data.a[j]).vector for j in (j1, j2)]
    Yv = Ad @ (V[1] - V[0])
    v1 = oMc1.actInv(data.oMi[j1].act(data.v[j1])).vector
    drift = Ad @ (A[1] - A[0]) - pin.Motion(v1).cross(pin.Motion(Yv)).vector
    np.testing.assert_allclose(cdata.constraint_velocity_error, Yv, atol=1e-12)
    np.testing.assert_allclose(cdata.constraint_acceleration_error, drift, atol=1e-10)
    assert np.abs(pin.Motion(v1).cross(pin.Motion(Yv)).vector).max() > 1e-2  # it is there


def _one_line_error(call, *words):
    with pytest.raises(ContactError) as caught:
        call()
    message = str(caught.value)
    assert "\n" not in message and all(word in message for word in words), message


def test_unsmooth_and_bad_input_is_a_one_line_error():
    uvms = models.uvms("bluerov2_heavy_alpha5")
    q, zero = uvms.neutral(), np.zeros(uvms.nv)
    q[7:] = [0.0, 0.5, 0.8, 0.0]  # the arm bent: the grasp's rows are independent
    constraints, valves, _, _ = _setup(uvms, q, "turning")
    still = (0.0, 0.0)  # the valve at rest, breakaway 1.5 N m: held by its box
    _one_line_error(lambda: environment_forward_dynamics_derivatives(
        uvms, q, zero, zero, constraints, valves, still), "valve 'valve' is still", "breakaway")
    contact = PlaneContact("vehicle", [(0.2, 0.0, -0.15)], offset=float(q[2] - 0.15))
    _one_line_error(lambda: environment_forward_dynamics_derivatives(
        uvms, q, zero, zero, [contact, *constraints], valves, (0.0, 1.0)),
        "PlaneContact on frame 'vehicle' is unilateral")
    _one_line_error(lambda: environment_forward_dynamics_derivatives(
        uvms, q, zero, zero, constraints, valves, (0.0, 1.0), valve_torque=[1.0, 2.0]),
        "valve_torque must be finite of shape (1,)")
    # 12 rows on 11 degrees of freedom: the vehicle welded and the wrist grasping
    _one_line_error(lambda: environment_forward_dynamics(
        uvms, q, zero, zero, [Weld("vehicle"), *constraints], valves, (0.0, 1.0)),
        "redundant constraints", "rank < 12")
