"""The bundled URDF in Pinocchio and in yourdfpy: same model, the paper's numbers."""

import math

import numpy as np
import pinocchio as pin
import pytest
import yourdfpy

from uvms_pin.readers import bundled_urdf_path

import models

ARM_JOINTS = ("shoulder_rotate", "upper_arm_lift", "elbow_rotate", "wrist_rotate")


@pytest.fixture(scope="module")
def urdfpy_model():
    return yourdfpy.URDF.load(str(bundled_urdf_path()), build_scene_graph=False,
                              load_meshes=False)


def test_sizes_follow_eq_40_1(bundled):
    assert bundled.nq == 11
    assert bundled.nv == 10
    assert bundled.joint_names == ARM_JOINTS
    assert bundled.locked_joints == {"claw": 0.0}
    assert isinstance(bundled.model.joints[1].extract(), pin.JointModelFreeFlyer) or (
        bundled.model.joints[1].shortname() == "JointModelFreeFlyer"
    )


def test_claw_can_be_kept():
    uvms = models.uvms(locked_joints=())
    assert uvms.nv == 11
    assert uvms.joint_names == (*ARM_JOINTS, "claw")


def test_pinocchio_and_yourdfpy_agree(urdfpy_model):
    full = models.uvms(locked_joints=()).model
    for name in (*ARM_JOINTS, "claw"):
        yj = urdfpy_model.joint_map[name]
        jid = full.getJointId(name)
        assert full.lowerPositionLimit[full.joints[jid].idx_q] == pytest.approx(yj.limit.lower)
        assert full.upperPositionLimit[full.joints[jid].idx_q] == pytest.approx(yj.limit.upper)
        # axis: Pinocchio's joint motion subspace in the joint frame
        S = full.joints[jid].shortname()
        axis = {"JointModelRX": (1, 0, 0), "JointModelRY": (0, 1, 0), "JointModelRZ": (0, 0, 1)}
        np.testing.assert_allclose(axis[S], yj.axis)
        # joint placement
        np.testing.assert_allclose(full.jointPlacements[jid].homogeneous, yj.origin, atol=1e-15)
    total_urdfpy = sum(
        link.inertial.mass for link in urdfpy_model.link_map.values() if link.inertial is not None
    )
    total_pin = sum(inertia.mass for inertia in full.inertias)
    assert total_pin == pytest.approx(total_urdfpy)


def test_ranges_equal_table_40_1(bundled):
    spans = np.degrees(bundled.joint_upper_limits - bundled.joint_lower_limits)
    np.testing.assert_allclose(spans, [120.0, 190.0, 135.0, 180.0])


def test_masses_and_dimensions_equal_table_40_2(bundled):
    vehicle = bundled.bodies["vehicle"]
    assert vehicle.mass == 70.0
    assert vehicle.hydro.shapes[0].shape.size == (0.7, 0.5, 0.5)
    assert vehicle.volume == pytest.approx(0.175)
    links = [bundled.bodies[name] for name in ("shoulder_link", "upper_arm_link", "wrist_link")]
    for row in links:
        cyl = row.hydro.shapes[0].shape
        assert (cyl.radius, cyl.length) == (0.04, 0.05)
        assert row.mass == 0.16
        assert row.volume == pytest.approx(math.pi * 0.04**2 * 0.05)
    # Link-3 and Link-4 share one cylinder: the elbow link carries no body
    assert "elbow_link" not in bundled.bodies.names
    assert bundled.bodies["wrist_link"].joint_name == "wrist_rotate"


def test_body_table_columns(bundled):
    row = bundled.bodies["upper_arm_link"]
    assert row.joint_name == "upper_arm_lift"
    np.testing.assert_allclose(row.center_of_buoyancy_L, [0.025, 0.0, 0.0], atol=1e-15)
    np.testing.assert_allclose(row.com_L, [0.025, 0.0, 0.0])
    assert row.hydro.drag_coefficients == (1.1,)
    assert row.added_mass_L.shape == (6, 6)
    # locked claw: both jaws ride on the wrist joint
    assert bundled.bodies["jaw_moving"].joint_name == "wrist_rotate"
    assert bundled.bodies["jaw_fixed"].joint_name == "wrist_rotate"


def test_zero_configuration_geometry(bundled):
    """Arm stretched forward along x of {0} from the mount point d."""
    q = bundled.neutral()
    kin = bundled.body_kinematics(q, np.zeros(bundled.nv))
    names = bundled.bodies.names
    d = np.array([0.35, 0.0, -0.15])
    np.testing.assert_allclose(kin.p_WL[names.index("shoulder_link")], d)
    np.testing.assert_allclose(kin.p_WL[names.index("upper_arm_link")], d + [0.05, 0, 0])
    np.testing.assert_allclose(kin.p_WL[names.index("wrist_link")], d + [0.10, 0, 0])


def test_displaced_mass_and_total_mass_of_the_bundled_model(bundled):
    vehicle = bundled.bodies["vehicle"]
    assert vehicle.hydro.displaced_mass(1000.0) == pytest.approx(1000.0 * vehicle.volume)
    assert bundled.bodies.total_mass == pytest.approx(sum(row.mass for row in bundled.bodies))
    assert bundled.bodies.total_mass == pytest.approx(bundled.total_mass)
