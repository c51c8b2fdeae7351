"""Loading URDFs with every supported feature."""

import numpy as np
import pinocchio as pin
import pytest
import yourdfpy

from uvms_pin import UVMS

from conftest import TEST_URDFS


@pytest.mark.parametrize("name", sorted(TEST_URDFS))
def test_test_urdfs_load_with_one_coordinate_per_joint(name):
    uvms = UVMS.from_urdf(TEST_URDFS[name])
    y = yourdfpy.URDF.load(str(TEST_URDFS[name]), build_scene_graph=False, load_meshes=False)
    assert set(uvms.joint_names) == set(y.actuated_joint_names)
    assert uvms.nv == 6 + len(y.actuated_joint_names)
    assert uvms.nq == uvms.nv + 1


def test_branched_model_features():
    uvms = UVMS.from_urdf(TEST_URDFS["branched"])
    assert uvms.joint_names == ("left_yaw", "left_pitch", "left_extend", "right_yaw", "right_roll")
    # continuous joint: unbounded, one coordinate
    assert uvms.joint_lower_limits[-1] == -np.inf
    assert uvms.joint_upper_limits[-1] == np.inf
    # prismatic joint limits in metres
    assert uvms.joint_lower_limits[2] == 0.0
    assert uvms.joint_upper_limits[2] == 0.15
    # fixed joint lumped: the pod is a body on the root joint with its own frame
    pod = uvms.bodies["sensor_pod"]
    assert pod.joint_name == "root_joint"
    placement = uvms.model.frames[pod.frame_id].placement
    np.testing.assert_allclose(placement.translation, [0.2, 0.0, 0.22])
    # total mass includes the lumped pod
    assert uvms.total_mass == pytest.approx(55 + 2 + 0.8 + 0.9 + 0.4 + 0.7 + 0.5)


def test_unaligned_axis_moves_child_about_that_axis():
    uvms = UVMS.from_urdf(TEST_URDFS["branched"])
    q = uvms.neutral()
    v = np.zeros(uvms.nv)
    v[6 + 1] = 1.0  # left_pitch rate
    kin = uvms.body_kinematics(q, v)
    omega = kin.nu_L[uvms.bodies.names.index("left_2"), 3:]
    np.testing.assert_allclose(omega, [0.0, 0.6, 0.8], atol=1e-15)


def test_shapes_offset_from_joint_frames():
    uvms = UVMS.from_urdf(TEST_URDFS["shapes"])
    ball = uvms.bodies["ball"]
    assert [s.shape.kind for s in ball.hydro.shapes] == ["sphere", "cylinder"]
    v_sphere = 4 / 3 * np.pi * 0.05**3
    v_cyl = np.pi * 0.015**2 * 0.04
    assert ball.volume == pytest.approx(v_sphere + v_cyl)
    expected = (v_sphere * np.array([0.05, 0, 0.01]) + v_cyl * np.array([-0.01, 0, 0])) / (
        v_sphere + v_cyl
    )
    np.testing.assert_allclose(ball.center_of_buoyancy_L, expected)
    body = uvms.bodies["body"]
    assert body.volume == 0.05  # <volume> override
    np.testing.assert_allclose(body.center_of_buoyancy_L, [0.05, 0.0, 0.03])
    assert body.hydro.drag_coefficients == (0.9,)
    tool = uvms.bodies["tool"]
    assert tool.added_mass_L[1, 5] == 0.002  # <added_mass> override
    assert tool.hydro.drag_coefficients == (1.3,)


def test_pinocchio_frames_match_our_kinematics_for_rpy_origins():
    """Joint origins with rpy: compare the link pose with yourdfpy's forward kinematics."""
    path = TEST_URDFS["branched"]
    uvms = UVMS.from_urdf(path)
    y = yourdfpy.URDF.load(str(path), build_scene_graph=True, load_meshes=False)
    rng = np.random.default_rng(3)
    joints = rng.uniform(-0.5, 0.5, len(uvms.joint_names))
    joints[2] = 0.1
    q = uvms.neutral()
    q[7:] = joints
    y.update_cfg(dict(zip(uvms.joint_names, joints)))
    data = uvms.model.createData()
    pin.framesForwardKinematics(uvms.model, data, q)
    for row in uvms.bodies:
        T = y.get_transform(row.name, y.base_link)
        np.testing.assert_allclose(data.oMf[row.frame_id].homogeneous, T, atol=1e-12)
