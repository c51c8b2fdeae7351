"""Constrained accelerations against an independent KKT solve with the project's M and h.

The Jacobian, drift and errors of the KKT side come from frame Jacobians and frame
accelerations (``pin.getFrameJacobian``, ``pin.getFrameAcceleration``), not from the
constraint models the package uses, so a wrong frame, sign or drift is seen.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
from contact_states import random_state

from hydrodynamics import Fluid
from uvms_pin.contact import DEFAULT_SETTINGS, PointAnchor, Weld, bind_constraints

import models

CURRENT = Fluid(current=(0.3, 0.0, 0.0))
KP, KD = DEFAULT_SETTINGS.kp, DEFAULT_SETTINGS.kd


def _frame_rows(uvms, q, v, spec):
    """(J, drift, error) of one bound constraint from frame kinematics."""
    model = uvms.model.copy()
    frame = model.frames[model.getFrameId(spec.frame)]
    point = spec.point if isinstance(spec, PointAnchor) else np.zeros(3)
    placement = frame.placement * pin.SE3(np.eye(3), point)
    fid = model.addFrame(pin.Frame("kkt_probe", frame.parentJoint, 0, placement, pin.OP_FRAME))
    data = model.createData()
    pin.forwardKinematics(model, data, q, v, np.zeros(model.nv))
    pin.computeJointJacobians(model, data, q)
    pin.updateFramePlacements(model, data)
    if isinstance(spec, Weld):
        c1Mc2 = spec.placement.actInv(data.oMf[fid])
        J = c1Mc2.action @ pin.getFrameJacobian(model, data, fid, pin.LOCAL)
        drift = c1Mc2.action @ pin.getFrameAcceleration(model, data, fid, pin.LOCAL).vector
        return J, drift, pin.log6(c1Mc2).vector
    J = pin.getFrameJacobian(model, data, fid, pin.LOCAL_WORLD_ALIGNED)[:3]
    drift = pin.getFrameClassicalAcceleration(model, data, fid, pin.LOCAL_WORLD_ALIGNED).linear
    return J, drift, data.oMf[fid].translation - spec.anchor


def _kkt(M, h, tau, rows, v):
    J = np.vstack([r[0] for r in rows])
    rhs_c = -np.concatenate([r[1] + KD * (r[0] @ v) + KP * r[2] for r in rows])
    n, m = M.shape[0], J.shape[0]
    K = np.block([[M, J.T], [J, np.zeros((m, m))]])
    sol = np.linalg.solve(K, np.concatenate([tau - h, rhs_c]))
    return sol[:n], -sol[n:]


def _constraints(uvms, q):
    """A weld of the vehicle 1 cm and 0.01 rad off, and an anchor of the wrist 5 mm off."""
    data = uvms.model.createData()
    pin.framesForwardKinematics(uvms.model, data, q)
    off = pin.SE3(pin.utils.rotate("z", 0.01), np.array([0.01, 0.0, -0.005]))
    wrist = uvms.model.getFrameId("alpha_wrist_link")
    point = np.array([0.0, 0.01, 0.05])
    return [[Weld("vehicle", data.oMf[uvms.model.getFrameId("vehicle")] * off)],
            [PointAnchor("alpha_wrist_link", point, data.oMf[wrist].act(point) + 0.005)],
            [Weld("alpha_forearm_link"), PointAnchor("vehicle", (0.1, 0.0, 0.0))]]


@pytest.mark.parametrize("case", [0, 1, 2], ids=["weld", "anchor", "weld+anchor"])
def test_accelerations_equal_the_kkt_solve_with_the_fluid(case, rng):
    uvms = models.uvms("bluerov2_heavy_alpha5", fluid=CURRENT)
    for _ in range(3):
        q, v, tau = random_state(uvms, rng)
        bound = bind_constraints(uvms, _constraints(uvms, q)[case], q)
        a, forces = uvms.constrained_forward_dynamics(q, v, tau, bound)
        rows = [_frame_rows(uvms, q, v, spec) for spec in bound]
        a_kkt, lam = _kkt(uvms.mass_matrix(q), uvms.nonlinear_effects(q, v), tau, rows, v)
        np.testing.assert_allclose(a, a_kkt, rtol=1e-9, atol=1e-9 * np.abs(a_kkt).max())
        np.testing.assert_allclose(forces.multipliers, lam, rtol=1e-9,
                                   atol=1e-9 * np.abs(lam).max())
        assert forces.solver == "exact"
        # the fluid is in: without the current the constraint forces differ
        still = models.uvms("bluerov2_heavy_alpha5")
        _, without = still.constrained_forward_dynamics(q, v, tau, bound)
        assert np.abs(without.multipliers - forces.multipliers).max() > 1e-3


@pytest.mark.parametrize("case", [0, 1], ids=["weld", "anchor"])
def test_accelerations_equal_the_kkt_solve_with_the_kane_path(case, rng):
    uvms = models.uvms("bluerov2_heavy_alpha5", fluid=CURRENT)
    kane = models.kane("bluerov2_heavy_alpha5", fluid=CURRENT)
    q, v, tau = random_state(uvms, rng)
    bound = bind_constraints(uvms, _constraints(uvms, q)[case], q)
    a, _ = uvms.constrained_forward_dynamics(q, v, tau, bound)
    rows = [_frame_rows(uvms, q, v, spec) for spec in bound]
    a_kane, _ = _kkt(kane.mass_matrix(q), kane.nonlinear_effects(q, v), tau, rows, v)
    np.testing.assert_allclose(a, a_kane, rtol=1e-9, atol=1e-9 * np.abs(a_kane).max())
