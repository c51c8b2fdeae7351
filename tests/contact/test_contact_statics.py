"""Closed-form statics: a welded vehicle in a current, a vehicle resting on skids."""

from __future__ import annotations

import numpy as np
import pytest

from hydrodynamics import Fluid
from uvms_pin.contact import PlaneContact, Weld

import models

#: A fluid lighter than the bundled vehicle (neutrally buoyant in water), so it sinks.
LIGHT = Fluid(rho=500.0)


def _holding(uvms, q):
    """q, v = 0 and the joint torques that hold the arm still (the vehicle's rows 0)."""
    v = np.zeros(uvms.nv)
    tau = uvms.nonlinear_effects(q, v)
    tau[:6] = 0.0
    return v, tau


def test_a_welded_vehicle_at_rest_in_a_current_balances_the_fluid_wrench():
    uvms = models.uvms("bluerov2_heavy_alpha5", fluid=Fluid(current=(0.3, 0.0, 0.0)))
    q = uvms.neutral()
    v, tau = _holding(uvms, q)
    frame = uvms.model.frames[uvms.model.getFrameId("vehicle")]
    assert frame.parentJoint == 1 and frame.placement.isIdentity()
    a, forces = uvms.constrained_forward_dynamics(q, v, tau, [Weld("vehicle")])
    h = uvms.nonlinear_effects(q, v)
    np.testing.assert_allclose(a, 0.0, atol=1e-12)
    # the weld holds the vehicle against drag, gravity and buoyancy: F = h[:6] (LOCAL)
    np.testing.assert_allclose(forces[0], h[:6], rtol=1e-12, atol=1e-12)
    assert forces[0][0] < -1.0  # the current's drag pushes along +x: the weld pulls back


def _resting(uvms, offsets):
    """The level vehicle at z = -4 on points around its load's centre, and the plane."""
    q = uvms.neutral()
    q[2] = -4.0
    v, tau = _holding(uvms, q)
    h = uvms.nonlinear_effects(q, v)
    centre = np.array([-h[4] / h[2], h[3] / h[2], -0.15])
    points = centre + np.asarray(offsets, dtype=float)
    return q, v, tau, h, points, float(q[2] + points[0, 2])


def test_resting_on_four_skids_carries_the_weight_in_water():
    uvms = models.uvms("bluerov2_heavy_alpha5", fluid=LIGHT)
    offsets = [(0.2, 0.15, 0.0), (0.2, -0.15, 0.0), (-0.2, 0.15, 0.0), (-0.2, -0.15, 0.0)]
    q, v, tau, h, points, height = _resting(uvms, offsets)
    skids = PlaneContact("vehicle", points, offset=height, mu=0.5)
    a, forces = uvms.constrained_forward_dynamics(q, v, tau, [skids])
    weight_in_water = (uvms.total_mass - LIGHT.rho * uvms.total_volume) * LIGHT.g
    assert weight_in_water > 50.0
    f = forces[0]
    assert forces.solver == "admm" and f.shape == (4, 3)
    np.testing.assert_allclose(f[:, 2].sum(), weight_in_water, rtol=1e-8)
    # four coplanar points are statically indeterminate: the rigid model fixes the sum
    # and the two moments (about the load's centre: zero), not the split
    np.testing.assert_allclose([points[:, 1] @ f[:, 2], points[:, 0] @ f[:, 2]],
                               [h[3], -h[4]], atol=1e-8)
    np.testing.assert_allclose(f[:, 2], weight_in_water / 4, rtol=5e-3)
    np.testing.assert_allclose(f[:, :2], 0.0, atol=1e-7)
    np.testing.assert_allclose(a, 0.0, atol=1e-8)


def test_three_skids_split_the_weight_by_the_lever_rule():
    uvms = models.uvms("bluerov2_heavy_alpha5", fluid=LIGHT)
    offsets = [(0.25, 0.0, 0.0), (-0.1, 0.2, 0.0), (-0.15, -0.1, 0.0)]
    q, v, tau, h, points, height = _resting(uvms, offsets)
    _, forces = uvms.constrained_forward_dynamics(
        q, v, tau, [PlaneContact("vehicle", points, offset=height)])
    # sum f = h_z, sum y f = h_p, -sum x f = h_q: three equations, three normal forces
    A = np.vstack([np.ones(3), points[:, 1], -points[:, 0]])
    expected = np.linalg.solve(A, h[2:5])
    assert np.ptp(expected) > 5.0  # the geometry splits them unequally
    np.testing.assert_allclose(forces[0][:, 2], expected, rtol=1e-7)


def test_a_point_above_the_plane_carries_nothing():
    uvms = models.uvms("bluerov2_heavy_alpha5", fluid=LIGHT)
    offsets = [(0.25, 0.0, 0.0), (-0.1, 0.2, 0.0), (-0.15, -0.1, 0.0), (0.0, 0.0, 0.05)]
    q, v, tau, h, points, height = _resting(uvms, offsets)
    _, forces = uvms.constrained_forward_dynamics(
        q, v, tau, [PlaneContact("vehicle", points, offset=height)])
    np.testing.assert_array_equal(forces[0][3], 0.0)
    assert forces[0][:3, 2].min() > 1.0


@pytest.mark.parametrize("ratio", [0.6, 1.5], ids=["stick", "slip"])
def test_a_push_sticks_below_mu_n_and_slips_on_the_cone_above(ratio):
    uvms = models.uvms("bluerov2_heavy_alpha5", fluid=LIGHT)
    mu = 0.4
    offsets = [(0.2, 0.15, 0.0), (0.2, -0.15, 0.0), (-0.2, 0.15, 0.0), (-0.2, -0.15, 0.0)]
    q, v, tau, h, points, height = _resting(uvms, offsets)
    weight_in_water = h[2]
    tau[1] = ratio * mu * weight_in_water  # sideways (y): no pitch from the skids' height
    a, forces = uvms.constrained_forward_dynamics(
        q, v, tau, [PlaneContact("vehicle", points, offset=height, mu=mu)])
    f = forces[0]
    tangential = np.linalg.norm(f[:, :2], axis=1)
    if ratio < 1:
        np.testing.assert_allclose(a, 0.0, atol=1e-7)  # every point stays: sticking
        np.testing.assert_allclose(f[:, 1].sum(), -tau[1] + h[1], rtol=1e-7)
        assert tangential.sum() < mu * f[:, 2].sum() - 1.0
    else:
        assert a[1] > 0.1  # slides along the push
        np.testing.assert_allclose(tangential, mu * f[:, 2], rtol=1e-6)
        assert np.all(f[:, 1] < 0)  # friction opposes the slide
