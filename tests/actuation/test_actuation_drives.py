"""Joint drives: virtual work, stroke derivatives, ranges, dead points, errors."""

import dataclasses
import math

import numpy as np
import pytest

from uvms_pin.actuation import (
    PAPER_ACTUATION,
    ActuationError,
    ClawDrive,
    GrooveCamDrive,
    HydraulicCylinder,
    PivotCylinderDrive,
    RackPinionDrive,
    helical_groove_efficiency,
    lead_for_range,
)

P = PAPER_ACTUATION
CYL = HydraulicCylinder(bore=0.025, rod=0.012, stroke=0.1, dead_length=0.09, name="test cyl")


def _variants():
    """The paper's drives and mirrored / lossy variants of each."""
    out = {d.joint: d for d in P.drives}
    out["elbow_extending"] = dataclasses.replace(P.elbow, extends_with_angle=True)
    out["lift_extending"] = dataclasses.replace(P.lift, extends_with_angle=True)
    out["wrist_left_hand"] = dataclasses.replace(P.wrist, extends_with_angle=False)
    out["shoulder_short_lever"] = PivotCylinderDrive(
        "shoulder_rotate", CYL, a=0.25, b=0.04, offset=1.7, required_range=(-0.5, 0.5),
        min_moment_arm=0.005)
    return out


DRIVES = _variants()


def _inside(drive, rng, n):
    lo, hi = drive.usable_range()
    margin = 1e-4 * (hi - lo)
    return rng.uniform(lo + margin, hi - margin, n)


@pytest.mark.parametrize("name", sorted(DRIVES))
def test_virtual_work_on_random_states(name, rng):
    drive = DRIVES[name]
    theta = _inside(drive, rng, 300)
    theta_dot = rng.normal(scale=2.0, size=300)
    tau = rng.normal(scale=50.0, size=300)
    force = drive.cylinder_force(theta, tau, theta_dot)
    s_dot = drive.stroke_rate(theta, theta_dot)
    np.testing.assert_allclose(force * s_dot, tau * theta_dot, rtol=1e-10, atol=1e-12)
    # and the hydraulic side: pressure * flow is the same power
    c = drive.cylinder
    np.testing.assert_allclose(c.pressure(force) * c.flow(force, s_dot), tau * theta_dot,
                               rtol=1e-10, atol=1e-12)


@pytest.mark.parametrize("name", sorted(DRIVES))
def test_stroke_derivative_matches_finite_differences(name, rng):
    drive = DRIVES[name]
    h = 1e-6
    for theta in _inside(drive, rng, 20):
        fd = (drive.stroke(theta + h) - drive.stroke(theta - h)) / (2 * h)
        assert float(drive.stroke_derivative(theta)) == pytest.approx(float(fd), rel=1e-7,
                                                                      abs=1e-12)


@pytest.mark.parametrize("name", sorted(DRIVES))
def test_angle_inverts_stroke(name, rng):
    drive = DRIVES[name]
    theta = _inside(drive, rng, 25)
    np.testing.assert_allclose(drive.angle(drive.stroke(theta)), theta, atol=1e-9)
    lo, hi = drive.usable_range()
    strokes = drive.stroke(np.array([lo, hi]))
    assert np.all(strokes >= -1e-12) and np.all(strokes <= drive.cylinder.stroke + 1e-12)


def test_efficiency_costs_power_when_motoring_and_returns_less_when_braking(rng):
    lossy = dataclasses.replace(P.wrist, efficiency=0.8)
    theta = _inside(lossy, rng, 200)
    theta_dot = rng.normal(size=200)
    tau = rng.normal(scale=5.0, size=200)
    cyl_power = lossy.cylinder_force(theta, tau, theta_dot) * lossy.stroke_rate(theta, theta_dot)
    joint_power = tau * theta_dot
    motoring = joint_power > 0
    np.testing.assert_allclose(cyl_power[motoring], joint_power[motoring] / 0.8)
    np.testing.assert_allclose(cyl_power[~motoring], 0.8 * joint_power[~motoring])
    # holding still costs the motoring force (conservative)
    assert float(lossy.cylinder_force(0.1, 2.0, 0.0)) == pytest.approx(
        2.0 / (0.8 * lossy.ratio))


def test_pivot_length_and_moment_arm_from_the_pivot_points(rng):
    d = P.elbow
    for theta in _inside(d, rng, 20):
        phi = float(d.phi(theta))
        A = np.array([d.a, 0.0])
        B = d.b * np.array([math.cos(phi), math.sin(phi)])
        assert float(d.cylinder_length(theta)) == pytest.approx(np.linalg.norm(B - A))
        u = (B - A) / np.linalg.norm(B - A)
        arm = abs(A[0] * u[1] - A[1] * u[0])  # distance of O from the line AB
        assert float(d.moment_arm(theta)) == pytest.approx(arm)


def _brute_force_range(drive, valid, n=400001):
    theta = np.linspace(-math.pi, math.pi, n)
    ok = valid(theta)
    return theta[ok].min(), theta[ok].max()


@pytest.mark.parametrize("a, b, stroke, dead, offset, m", [
    (0.24, 0.0525, 0.10, 0.09, 88.0, 0.010),   # the paper elbow
    (0.25, 0.055, 0.11, 0.08, 80.0, 0.010),    # retracted below |a - b|: dead point bounds it
    (0.22, 0.06, 0.10, 0.08, 100.0, 0.020),    # extended beyond a + b
    (0.10, 0.10, 0.05, 0.06, 85.0, 0.005),     # a = b
])
def test_pivot_usable_range_matches_brute_force(a, b, stroke, dead, offset, m):
    cyl = HydraulicCylinder(0.025, 0.012, stroke, dead)
    d = PivotCylinderDrive("elbow_rotate", cyl, a, b, math.radians(offset), (-0.05, 0.05),
                           min_moment_arm=m)

    def valid(theta):
        phi = d.phi(theta)
        length = d.cylinder_length(theta)
        return ((phi > 0) & (phi < math.pi) & (length >= cyl.retracted_length)
                & (length <= cyl.extended_length) & (d.moment_arm(theta) >= m))

    lo, hi = d.usable_range()
    b_lo, b_hi = _brute_force_range(d, valid)
    step = 2 * math.pi / 400000
    assert lo == pytest.approx(b_lo, abs=step) and hi == pytest.approx(b_hi, abs=step)
    assert hi - lo < math.pi


def test_claw_usable_range_matches_brute_force():
    c = P.claw
    theta = np.linspace(-1.0, 2.0, 300001)
    ok = ((c.link_angle(theta) <= c.max_link_angle) & (c.stroke(theta) >= 0)
          & (c.stroke(theta) <= c.cylinder.stroke)
          & (np.abs(c.stroke_derivative(theta)) >= c.min_moment_arm))
    lo, hi = c.usable_range()
    step = 3.0 / 300000
    assert lo == pytest.approx(theta[ok].min(), abs=step)
    assert hi == pytest.approx(theta[ok].max(), abs=step)


def test_claw_grip_needs_the_closing_torque_and_a_pull():
    c = P.claw
    assert float(c.grip_torque(100.0)) == pytest.approx(-100.0 * c.grip_radius)
    force = c.grip_cylinder_force(300.0, np.radians([0.0, 20.0, 45.0]))
    assert np.all(force < 0)  # pulling closes
    np.testing.assert_allclose(force * c.stroke_derivative(np.radians([0.0, 20.0, 45.0])),
                               -300.0 * c.grip_radius)


def test_a_cylinder_between_two_pivots_cannot_turn_the_lift_through_190_deg():
    half = math.radians(95.0)
    with pytest.raises(ActuationError) as info:
        PivotCylinderDrive("upper_arm_lift", CYL, a=0.24, b=0.05, offset=math.pi / 2,
                           required_range=(-half, half))
    assert info.value.joint == "upper_arm_lift"
    message = str(info.value)
    assert message.startswith("joint 'upper_arm_lift'")
    assert "190.00 deg" in message and "less than 180 deg" in message


def test_no_pivot_geometry_reaches_180_deg(rng):
    for _ in range(200):
        a, b = rng.uniform(0.03, 0.4, 2)
        lo_len, hi_len = abs(a - b), a + b
        stroke = rng.uniform(0.3, 0.5) * (hi_len - lo_len)
        dead = rng.uniform(max(1e-3, lo_len - 0.5 * stroke), hi_len - stroke)
        cyl = HydraulicCylinder(0.02, 0.01, stroke, dead)
        try:
            d = PivotCylinderDrive("j", cyl, a, b, math.pi / 2, (-1e-6, 1e-6),
                                   min_moment_arm=1e-6)
        except ActuationError:
            continue
        lo, hi = d.usable_range()
        assert hi - lo < math.pi


@pytest.mark.parametrize("make, joint", [
    (lambda: dataclasses.replace(P.lift, cylinder=dataclasses.replace(P.lift.cylinder,
                                                                      stroke=0.07),
                                 stroke_at_zero=0.035), "upper_arm_lift"),
    (lambda: dataclasses.replace(P.wrist, lead=0.09), "wrist_rotate"),
    (lambda: dataclasses.replace(P.shoulder, cylinder=dataclasses.replace(
        P.shoulder.cylinder, stroke=0.09)), "shoulder_rotate"),
    (lambda: dataclasses.replace(P.elbow, offset=math.radians(60.0)), "elbow_rotate"),
    (lambda: dataclasses.replace(P.claw, link_length=0.017), "claw"),
])
def test_geometry_that_cannot_reach_the_range_names_the_joint(make, joint):
    with pytest.raises(ActuationError) as info:
        make()
    assert info.value.joint == joint
    assert f"joint '{joint}'" in str(info.value)
    assert "does not cover the required range" in str(info.value) or "does not work" in str(
        info.value)


def test_angles_outside_the_usable_range_are_refused_with_joint_value_and_time():
    with pytest.raises(ActuationError, match=r"joint 'wrist_rotate'.*\+100\.00 deg at t = 0\.2 s"):
        P.wrist.check_angles(np.radians([0.0, 10.0, 100.0]), times=[0.0, 0.1, 0.2])
    P.wrist.check_angles(np.radians([-90.0, 90.0]))  # the end stops themselves are fine


def test_torque_capacity_from_pressure_areas_and_moment_arm():
    d = P.lift  # ds/dtheta = -r: a positive torque needs a pull
    pos, neg = d.torque_capacity(0.0, 10e6)
    r = d.pitch_radius
    assert float(pos) == pytest.approx(10e6 * d.cylinder.pull_area * r)
    assert float(neg) == pytest.approx(10e6 * d.cylinder.push_area * r)


def test_lead_and_helix_efficiency():
    assert lead_for_range(0.04, math.pi) == pytest.approx(0.08)
    assert lead_for_range(0.03, math.radians(90.0)) == pytest.approx(0.12)
    assert helical_groove_efficiency(0.08, 0.03, 0.0) == pytest.approx(1.0)
    lam = math.atan(0.08 / (2 * math.pi * 0.03))
    eta = helical_groove_efficiency(0.08, 0.03, 0.1)
    assert eta == pytest.approx(math.tan(lam - math.atan(0.1)) / math.tan(lam))
    assert 0.7 < eta < helical_groove_efficiency(0.08, 0.03, 0.05) < 1.0
    with pytest.raises(ActuationError, match="self-locks"):
        helical_groove_efficiency(0.01, 0.03, 0.1)


@pytest.mark.parametrize("make, words", [
    (lambda: dataclasses.replace(P.wrist, efficiency=1.2), "efficiency"),
    (lambda: dataclasses.replace(P.wrist, stroke_at_zero=0.05), "stroke_at_zero"),
    (lambda: dataclasses.replace(P.elbow, offset=4.0), "offset"),
    (lambda: dataclasses.replace(P.elbow, min_moment_arm=0.06), "min_moment_arm"),
    (lambda: dataclasses.replace(P.elbow, a=-0.1), r"\.a must be > 0"),
    (lambda: dataclasses.replace(P.lift, required_range=(1.0, -1.0)), "lower < upper"),
    (lambda: dataclasses.replace(P.claw, max_link_angle=2.0), "max_link_angle"),
    (lambda: dataclasses.replace(P.lift, cylinder="big"), "HydraulicCylinder"),
])
def test_invalid_drive_parameters_name_the_joint(make, words):
    with pytest.raises(ActuationError, match=words) as info:
        make()
    assert info.value.joint is not None


def test_drive_types():
    assert isinstance(P.shoulder, PivotCylinderDrive)
    assert isinstance(P.lift, RackPinionDrive)
    assert isinstance(P.elbow, PivotCylinderDrive)
    assert isinstance(P.wrist, GrooveCamDrive)
    assert isinstance(P.claw, ClawDrive)


def test_a_pivot_cylinder_length_is_retracted_length_plus_stroke():
    from uvms_pin.actuation.preset import paper_lift_drive

    drive = paper_lift_drive()
    lo, hi = drive.usable_range()
    theta = np.linspace(lo, hi, 5)
    np.testing.assert_allclose(drive.cylinder_length(theta),
                               drive.cylinder.retracted_length + drive.stroke(theta))
