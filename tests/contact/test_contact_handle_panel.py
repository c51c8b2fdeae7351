"""Closed-form checks of docs/contact.md's examples: a gripper on a handle, a pushed panel."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from hydrodynamics import Fluid
from uvms_pin.contact import ContactError, PlaneContact, Weld
from uvms_pin.dynamics.options import HydroOptions

import models

GRIP = "alpha_wrist_link"
MU = 0.4
PRESS = 20.0  # [N] the thrust pressing the pads onto the panel
#: Four pads on the vehicle's bow, against a panel at world x = 0.3 m (normal -x).
PADS = np.array([(0.3, y, z) for y in (0.15, -0.15) for z in (0.1, -0.1)])


def _holding_the_handle(uvms, q):
    """v = 0, the arm's joint torques that keep a = 0 with the vehicle's rows free, the
    handle's wrench at the gripper (LOCAL) that this needs, and the gripper's frame data."""
    model, data = uvms.model, uvms.model.createData()
    grip = model.getFrameId(GRIP)
    pin.framesForwardKinematics(model, data, q)
    J = pin.computeFrameJacobian(model, data, q, grip, pin.LOCAL)
    v = np.zeros(uvms.nv)
    h = uvms.nonlinear_effects(q, v)
    wrench = np.linalg.solve(J[:, :6].T, h[:6])
    tau = np.zeros(uvms.nv)
    tau[6:] = h[6:] - J[:, 6:].T @ wrench
    return v, tau, wrench, data.oMf[grip].inverse() * data.oMi[1]


def test_the_handle_wrench_is_minus_the_fluid_gravity_and_buoyancy_wrench_at_the_gripper():
    uvms = models.uvms("bluerov2_heavy_alpha5", fluid=Fluid(current=(0.3, 0.0, 0.0)))
    q = uvms.neutral()
    v, tau, wrench, gripper_from_vehicle = _holding_the_handle(uvms, q)
    a, forces = uvms.constrained_forward_dynamics(q, v, tau, [Weld(GRIP)])
    np.testing.assert_allclose(a, 0.0, atol=1e-10)
    np.testing.assert_allclose(forces[0], wrench, rtol=1e-12, atol=1e-12)
    Q = uvms.hydro_generalized_forces(q, v, v)
    expected = -gripper_from_vehicle.act(pin.Force(Q["total"][:6])).vector
    np.testing.assert_allclose(forces[0], expected, rtol=1e-12, atol=1e-12)
    # the force alone, in the (level) vehicle's frame: minus the whole robot's drag,
    # buoyancy and gravity; the current's 3.7 N drag along x is what the handle takes
    world_force = gripper_from_vehicle.rotation.T @ forces[0][:3]
    np.testing.assert_allclose(world_force, -(Q["drag"] + Q["buoyancy"] + Q["gravity"])[:3],
                               rtol=1e-12, atol=1e-12)
    assert forces[0][0] < -3.0 and abs(Q["drag"][0] - 3.696) < 1e-3
    # at rest in a steady current the added mass gives only the relative flow's moments
    assert np.abs(Q["added_mass"]).max() < 1e-6


def test_the_current_adds_its_drag_to_the_hydrostatic_residual_the_handle_carries():
    uvms = models.uvms("bluerov2_heavy_alpha5", fluid=Fluid(current=(0.3, 0.0, 0.0)))
    still = models.uvms("bluerov2_heavy_alpha5", fluid=Fluid(current=(0.3, 0.0, 0.0)),
                        hydro=HydroOptions(current=False))
    q = uvms.neutral()
    _, forces = uvms.constrained_forward_dynamics(q, *_holding_the_handle(uvms, q)[:2],
                                                  [Weld(GRIP)])
    _, still_forces = still.constrained_forward_dynamics(q, *_holding_the_handle(still, q)[:2],
                                                         [Weld(GRIP)])
    Q = uvms.hydro_generalized_forces(q, np.zeros(uvms.nv), np.zeros(uvms.nv))
    flow = Q["drag"] + Q["added_mass"]  # the current's share; buoyancy and gravity cancel
    gripper_from_vehicle = _holding_the_handle(uvms, q)[3]
    np.testing.assert_allclose(forces[0] - still_forces[0],
                               -gripper_from_vehicle.act(pin.Force(flow[:6])).vector,
                               rtol=1e-10, atol=1e-12)


def _pushed(uvms, push, mu=MU):
    """The vehicle pressed onto the panel, pushed sideways at its pads' centre."""
    q, v = uvms.neutral(), np.zeros(uvms.nv)
    tau = uvms.nonlinear_effects(q, v)  # the arm held, the hydrostatic residual balanced
    tau[:6] += [PRESS, push, 0.0, 0.0, 0.0, PADS[:, 0].mean() * push]
    panel = PlaneContact("vehicle", PADS, normal=(-1.0, 0.0, 0.0), offset=-0.3, mu=mu)
    a, forces = uvms.constrained_forward_dynamics(q, v, tau, [panel])
    f = forces[0]
    return a, f, -f[:, 0], np.linalg.norm(f[:, 1:], axis=1)


@pytest.mark.parametrize("ratio", [0.75, 1 - 1e-4], ids=["stick", "stick-near-threshold"])
def test_a_push_below_mu_n_against_the_panel_sticks(ratio):
    uvms = models.uvms("bluerov2_heavy_alpha5", fluid=Fluid(rho=1000.0))
    a, f, normal, tangential = _pushed(uvms, ratio * MU * PRESS)
    np.testing.assert_allclose(a, 0.0, atol=1e-8)
    np.testing.assert_allclose(normal.sum(), PRESS, rtol=1e-9)
    np.testing.assert_allclose(f[:, 1].sum(), -ratio * MU * PRESS, rtol=1e-9)
    assert np.all(tangential <= MU * normal + 1e-8)  # every pad inside its cone


@pytest.mark.parametrize("ratio", [1 + 1e-3, 1.25], ids=["slip-near-threshold", "slip"])
def test_a_push_above_mu_n_against_the_panel_slips_on_the_cone(ratio):
    uvms = models.uvms("bluerov2_heavy_alpha5", fluid=Fluid(rho=1000.0))
    a, f, normal, tangential = _pushed(uvms, ratio * MU * PRESS)
    assert a[1] > 0.0  # slides along the push
    np.testing.assert_allclose(tangential, MU * normal, rtol=1e-8, atol=1e-9)
    assert np.all(f[:, 1] < 0)  # friction opposes the slide
    if ratio > 1.1:
        assert a[1] > 0.05


@pytest.mark.parametrize("ratio", [1 - 1e-6, 1 + 1e-6])
def test_a_push_within_1e_6_of_mu_n_is_reported_unsolved_not_answered(ratio):
    # the ADMM (to 1e-10 in 2000 iterations) resolves the threshold to between 1 - 1e-4
    # and 1 + 1e-3 of mu N; closer, it says it did not converge
    uvms = models.uvms("bluerov2_heavy_alpha5", fluid=Fluid(rho=1000.0))
    with pytest.raises(ContactError, match="not solved"):
        _pushed(uvms, ratio * MU * PRESS)
