"""The chosen drives cover Table 40.1; the preset checks itself and a model's limits."""

import dataclasses
import math

import numpy as np
import pytest

from uvms_pin.actuation import PAPER_ACTUATION, ActuationError, ActuationPreset

P = PAPER_ACTUATION
TABLE_40_1_SPANS_DEG = {  # Table 40.1, as printed
    "shoulder_rotate": 120.0,
    "upper_arm_lift": 190.0,
    "elbow_rotate": 135.0,
    "wrist_rotate": 180.0,
}


@pytest.mark.parametrize("joint, span_deg", sorted(TABLE_40_1_SPANS_DEG.items()))
def test_each_joints_range_from_the_cylinder_limits_covers_table_40_1(joint, span_deg):
    drive = P.drive(joint)
    lo, hi = drive.usable_range()
    half = math.radians(span_deg) / 2.0  # the model's ranges are symmetric about zero
    assert lo <= -half + 1e-9 and hi >= half - 1e-9
    # the usable range is where the cylinder is between its end stops
    strokes = drive.stroke(np.linspace(-half, half, 501))
    assert strokes.min() >= -1e-12 and strokes.max() <= drive.cylinder.stroke + 1e-12


def test_the_wrist_lead_gives_180_degrees_over_the_stroke():
    w = P.wrist
    assert w.lead == pytest.approx(2.0 * w.cylinder.stroke)
    turn = float(w.angle(w.cylinder.stroke) - w.angle(0.0))
    assert math.degrees(turn) == pytest.approx(180.0, abs=1e-9)
    assert math.degrees(w.angle_per_stroke) == pytest.approx(180.0)
    assert float(w.angle(w.stroke_at_zero)) == 0.0


def test_the_claw_opens_its_45_degrees():
    lo, hi = P.claw.usable_range()
    assert lo <= 0.0 and hi >= math.radians(45.0)


def test_the_bundled_models_limits_are_within_the_drives(bundled):
    P.check_joint_limits(bundled.joint_names, bundled.joint_lower_limits,
                         bundled.joint_upper_limits)


def test_model_limits_beyond_a_drive_are_reported_with_the_joint():
    with pytest.raises(ActuationError, match=r"joint 'elbow_rotate'.*exceed"):
        P.check_joint_limits(["elbow_rotate"], [-1.5], [1.5])
    with pytest.raises(ActuationError, match=r"joint 'gripper_yaw'.*no actuator model"):
        P.check_joint_limits(["gripper_yaw"], [-1.0], [1.0])


def test_preset_validation():
    with pytest.raises(ActuationError, match="several drives"):
        ActuationPreset(elbow=dataclasses.replace(P.elbow, joint="shoulder_rotate"))
    with pytest.raises(ActuationError, match="supply_pressure"):
        ActuationPreset(supply_pressure=-1.0)
    with pytest.raises(ActuationError, match="must be a JointDrive"):
        ActuationPreset(lift=P.lift.cylinder)
    with pytest.raises(ActuationError, match="must be a ClawDrive"):
        ActuationPreset(claw=P.wrist)


def test_rated_design_loads_fit_under_the_supply_pressure():
    # docs/actuation.md: rated torques held over the whole required range at 10 MPa
    rated = {"shoulder_rotate": 40.0, "upper_arm_lift": 100.0, "elbow_rotate": 50.0,
             "wrist_rotate": 10.0}
    for joint, torque in rated.items():
        d = P.drive(joint)
        theta = np.linspace(*d.required_range, 721)
        pos, neg = d.torque_capacity(theta, P.supply_pressure)
        assert min(pos.min(), neg.min()) >= torque, joint
    theta = np.linspace(*P.claw.required_range, 91)
    force = P.claw.grip_cylinder_force(300.0, theta)
    assert np.all(P.claw.cylinder.pressure(force) <= P.supply_pressure)
