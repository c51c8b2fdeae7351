"""The overlay table of the HTML animation: the numbers of each frame (issue 18)."""

from __future__ import annotations

import json

import numpy as np
import pinocchio as pin
import pytest

from uvms_pin.viz.overlay import overlay_table

import models


def test_overlay_rows_are_the_frames_attitude_depth_and_joints():
    uvms = models.uvms()
    q = np.tile(uvms.neutral(), (3, 1))
    roll_deg = np.array([0.0, 30.0, 200.0])  # 200 deg is shown as -160 deg
    for k, r in enumerate(np.radians(roll_deg)):
        q[k, 3:7] = pin.Quaternion(pin.utils.rpyToMatrix(r, np.radians(10.0), 0.0)).coeffs()
    q[:, 2] = [0.0, -2.0, 1.5]  # z up: depth 0, 2, -1.5 m
    q[:, 7] = [0.0, 0.5, -0.25]
    table = overlay_table(uvms, np.array([3.0, 3.5, 4.0]), q)
    np.testing.assert_allclose(table.t_s, [0.0, 0.5, 1.0])
    np.testing.assert_allclose(table.roll_deg, [0.0, 30.0, -160.0], atol=1e-9)
    np.testing.assert_allclose(table.pitch_deg, 10.0, atol=1e-9)
    np.testing.assert_allclose(table.depth_m, [0.0, 2.0, -1.5])
    assert table.joint_names == tuple(uvms.joint_names) and set(table.joint_units) == {"deg"}
    np.testing.assert_allclose(table.joints[:, 0], np.degrees([0.0, 0.5, -0.25]))
    doc = json.loads(table.to_json())
    assert doc["roll"][1] == pytest.approx(30.0) and doc["joint_names"][0] == "shoulder_rotate"


def test_arm_camera_frames_the_arm_and_axes_sit_outside_the_vehicle():
    """Issue 18: the 150 mm arm was small next to the 700 mm vehicle, W's axes inside it."""
    from uvms_pin.viz.scene import axes_origin, frame_camera

    rng = np.random.default_rng(7)
    F = 5
    p_WL = np.zeros((F, 3, 3))
    p_WL[:, 0] = rng.normal(scale=0.2, size=(F, 3))           # vehicle origin
    p_WL[:, 1] = p_WL[:, 0] + [0.35, 0.0, -0.15]               # arm links near the front
    p_WL[:, 2] = p_WL[:, 0] + [0.50, 0.05, -0.15]
    radii = [0.43, 0.04, 0.04]                                 # vehicle half-diagonal, links
    whole = frame_camera(p_WL, radii, "fixed")
    arm = frame_camera(p_WL, radii, "arm")
    assert arm.mode == "arm" and arm.radius < 0.5 * whole.radius
    np.testing.assert_allclose(arm.center_W - p_WL[:, 0], np.tile([0.425, 0.025, -0.15], (F, 1)),
                               atol=1e-12)
    origin = axes_origin(p_WL, radii)
    vehicle_box = (p_WL[0, 0] - radii[0], p_WL[0, 0] + radii[0])
    inside = np.all((origin >= vehicle_box[0]) & (origin <= vehicle_box[1]))
    assert not inside
