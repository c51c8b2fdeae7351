"""Holding the Table 40.1 payload: static torques against a hand computation."""

import math

import numpy as np
import pytest

from uvms_pin import UVMS
from uvms_pin.actuation import (
    ActuationError,
    PayloadSpec,
    design_arm_preset,
    requirements_for_static_load,
    static_payload_torques,
)
from uvms_pin.presets import PAPER_PRESET, preset_to_urdf

RHO, G = 1025.0, 9.8


def _hand_torques(preset, payload):
    """Holding torques of the stretched horizontal arm, from the preset's numbers only.

    About the horizontal y axes of the lift and elbow joints, a vertical force F_z
    at a horizontal distance x ahead of the axis needs the torque x F_z.
    """
    L2, L34 = preset.link2, preset.link34
    jaw_x = preset.jaw_size[0]
    jaw_net = (RHO * np.prod(preset.jaw_size) - preset.jaw_mass) * G  # buoyancy - weight
    W = (payload.mass - RHO * payload.mass / payload.density) * G
    # positions ahead of the elbow axis
    forearm = (RHO * L34.volume - L34.mass) * G * L34.length / 2
    jaws = 2 * jaw_net * (L34.length + jaw_x / 2)
    load = -W * (L34.length + jaw_x / 2)
    elbow = forearm + jaws + load
    upper = (RHO * L2.volume - L2.mass) * G * L2.length / 2
    lift = elbow + upper + L2.length * (
        (RHO * L34.volume - L34.mass) * G + 2 * jaw_net - W)
    return lift, elbow, W


def test_hold_payload_at_full_reach_matches_hand_computation_bundled(bundled):
    payload = PayloadSpec()
    load = static_payload_torques(bundled, payload)
    lift, elbow, W = _hand_torques(PAPER_PRESET, payload)
    assert W == pytest.approx((10.0 - 1025.0 * 10.0 / 7850.0) * 9.8)  # 85.2 N
    tau = dict(zip(bundled.joint_names, load.joint_torques))
    assert tau["upper_arm_lift"] == pytest.approx(lift, rel=1e-10)
    assert tau["elbow_rotate"] == pytest.approx(elbow, rel=1e-10)
    assert abs(tau["shoulder_rotate"]) < 1e-10  # vertical axis: gravity does not load it
    assert abs(tau["wrist_rotate"]) < 1e-10  # payload on the forearm axis
    assert lift == pytest.approx(-10.156, abs=1e-3)
    np.testing.assert_allclose(load.p_W_payload, [0.35 + 0.15 + 0.02, 0.0, -0.15])


def test_hold_payload_matches_hand_computation_on_the_design_arm():
    preset = design_arm_preset()
    assert (preset.link1.length + preset.link2.length + preset.link34.length
            + preset.jaw_size[0]) == pytest.approx(0.65)
    uvms = UVMS.from_urdf_text(preset_to_urdf(preset))
    load = static_payload_torques(uvms)
    lift, elbow, _ = _hand_torques(preset, PayloadSpec())
    tau = dict(zip(uvms.joint_names, load.joint_torques))
    assert tau["upper_arm_lift"] == pytest.approx(lift, rel=1e-10)
    assert tau["elbow_rotate"] == pytest.approx(elbow, rel=1e-10)
    assert lift == pytest.approx(-46.55, abs=0.01)


def test_an_off_axis_payload_loads_the_wrist(bundled):
    y = 0.05  # from the forearm axis
    payload = PayloadSpec(offset_claw=(0.02, y - PAPER_PRESET.jaw_gap / 2, 0.0))
    load = static_payload_torques(bundled, payload)
    W = payload.net_weight(RHO, G)
    tau = dict(zip(bundled.joint_names, load.joint_torques))
    # weight (0, 0, -W) at (x, y, 0) about +x: moment -y W, held by +y W
    assert tau["wrist_rotate"] == pytest.approx(y * W, rel=1e-10)


def test_with_the_arm_pointing_up_the_payload_does_not_load_the_lift(bundled):
    q = bundled.neutral()
    q[7 + bundled.joint_names.index("upper_arm_lift")] = -math.pi / 2
    with_payload = static_payload_torques(bundled, PayloadSpec(), q)
    assert abs(with_payload.Q_payload[6 + bundled.joint_names.index("upper_arm_lift")]) < 1e-9


def test_grip_force_and_cylinder_requirements(bundled):
    payload = PayloadSpec()
    load = static_payload_torques(bundled, payload)
    W = payload.net_weight(RHO, G)
    assert load.grip_force == pytest.approx(2.0 * W / (2 * 0.3))
    req = requirements_for_static_load(load)
    lift = req.history("upper_arm_lift")
    r = 0.025  # pinion pitch radius; the cylinder extends as the arm lifts
    assert float(lift.force[0]) == pytest.approx(-float(lift.torque[0]) / r)
    assert float(lift.force[0]) > 0  # holding the load is a push
    assert float(lift.pressure[0]) == pytest.approx(float(lift.force[0])
                                                    / lift.drive.cylinder.push_area)
    claw = req.history("claw")
    assert float(claw.torque[0]) == pytest.approx(-load.grip_force * claw.drive.grip_radius)
    assert float(claw.force[0]) < 0
    assert all(float(h.power[0]) == 0.0 for h in req.histories)


def test_payload_errors(bundled):
    with pytest.raises(ActuationError, match="mass"):
        PayloadSpec(mass=-1.0)
    with pytest.raises(ActuationError, match="offset_claw"):
        PayloadSpec(offset_claw=(0.0, 0.0))
    with pytest.raises(ActuationError, match="no frame 'gripper'"):
        static_payload_torques(bundled, PayloadSpec(frame="gripper"))
    floating = PayloadSpec(density=500.0)
    assert floating.net_weight(RHO, G) < 0 and floating.grip_force(RHO, G) > 0
