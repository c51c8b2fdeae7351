"""Frames on the manifold, link poses, and URDF visuals (meshes, materials, fallback)."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
from viz_support import (
    commands_by_type,
    decode_commands,
    kinematic_trajectory,
    mesh_stl,
    set_objects,
    transforms,
)

from uvms_pin import UVMS
from uvms_pin.viz import VisualizationError, export_html
from uvms_pin.viz.poses import link_poses
from uvms_pin.viz.sampling import check_samples, frame_times, sample_configurations
from uvms_pin.viz.visuals import DEFAULT_RGBA, link_visuals

import models


@pytest.fixture(scope="module")
def bundled():
    return models.uvms()


def test_frame_times_cover_the_trajectory_exactly():
    t = np.linspace(0.0, 3.0, 61)
    frames = frame_times(t, 30.0)
    assert len(frames) == 91 and frames[0] == 0.0 and frames[-1] == 3.0
    np.testing.assert_allclose(np.diff(frames), 1 / 30, rtol=1e-12)
    odd = frame_times(t + 10.0, 12.5)  # 3 s * 12.5 = 37.5 frames: a short last one
    assert len(odd) == 39 and odd[0] == 10.0 and odd[-1] == 13.0
    assert odd[-1] - odd[-2] == pytest.approx(0.04)
    assert len(frame_times(np.array([2.0]), 30.0)) == 1


def test_interpolation_on_the_manifold(bundled, rng):
    model = bundled.model
    t = np.array([0.0, 0.1, 0.25])
    q = np.array([pin.randomConfiguration(model, -np.ones(model.nq), np.ones(model.nq))
                  for _ in t])
    q[:, :3] = rng.uniform(-1, 1, (3, 3))
    t, q = check_samples(t, q, model.nq)
    times = np.array([0.0, 0.04, 0.1, 0.2, 0.25])
    out = sample_configurations(model, t, q, times)
    np.testing.assert_array_equal(out[0], q[0])  # on a sample: the sample itself
    np.testing.assert_array_equal(out[2], q[1])
    np.testing.assert_array_equal(out[4], q[2])
    np.testing.assert_allclose(out[1], pin.interpolate(model, q[0], q[1], 0.4), atol=1e-15)
    s = (0.2 - 0.1) / 0.15
    np.testing.assert_allclose(out[3], pin.interpolate(model, q[1], q[2], s), atol=1e-15)
    # joints linear, quaternion unit, and the pose on the screw motion (not a lerp)
    np.testing.assert_allclose(out[1, 7:], 0.6 * q[0, 7:] + 0.4 * q[1, 7:], atol=1e-12)
    np.testing.assert_allclose(np.linalg.norm(out[:, 3:7], axis=1), 1.0, atol=1e-12)
    dv = pin.difference(model, q[0], out[1])
    np.testing.assert_allclose(dv, 0.4 * pin.difference(model, q[0], q[1]), atol=1e-12)


def test_link_poses_use_the_body_frames(bundled):
    q = bundled.neutral()[None, :].repeat(2, axis=0)
    q[1, 7:] = [0.3, -0.4, 0.5, 0.6]
    poses = link_poses(bundled.model, ["vehicle", "jaw_fixed", "jaw_moving"], q)
    assert poses.p_WL.shape == (2, 3, 3) and poses.quat_WL.shape == (2, 3, 4)
    # at rest the jaws sit 50 mm ahead of the wrist, +-15 mm aside (URDF joint origins)
    wrist = link_poses(bundled.model, ["wrist_link"], q).p_WL[:, 0]
    np.testing.assert_allclose(poses.p_WL[0, 1] - wrist[0], [0.05, -0.015, 0.0], atol=1e-12)
    np.testing.assert_allclose(poses.p_WL[0, 2] - wrist[0], [0.05, 0.015, 0.0], atol=1e-12)
    assert np.linalg.norm(poses.p_WL[1, 1] - poses.p_WL[0, 1]) > 0.01
    # quaternion signs kept continuous
    assert np.all(np.einsum("kli,kli->kl", poses.quat_WL[1:], poses.quat_WL[:-1]) >= 0)


URDF = """<?xml version="1.0"?>
<robot name="meshy">
  <material name="red"><color rgba="1 0 0 1"/></material>
  <link name="base">
    <inertial><mass value="10"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/>
    </inertial>
    <visual><origin xyz="0.1 0 0" rpy="0 0 0.5"/>
      <geometry><mesh filename="{mesh}" scale="2 3 4"/></geometry>
      <material name="red"/></visual>
    <visual><geometry><sphere radius="0.2"/></geometry>
      <material name="inline"><color rgba="0 0.5 1 0.5"/></material></visual>
    <collision><geometry><box size="0.4 0.4 0.4"/></geometry></collision>
  </link>
  <link name="arm">
    <inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/>
    </inertial>
    <collision><origin xyz="0 0 0.15"/>
      <geometry><cylinder radius="0.05" length="0.3"/></geometry></collision>
  </link>
  <joint name="j" type="revolute"><parent link="base"/><child link="arm"/>
    <origin xyz="0 0 0.3"/><axis xyz="1 0 0"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
</robot>
"""


def meshy(tmp_path, mesh="parts/hull.stl"):
    (tmp_path / "parts").mkdir(exist_ok=True)
    data = mesh_stl(tmp_path / "parts" / "hull.stl")
    urdf = tmp_path / "meshy.urdf"
    urdf.write_text(URDF.format(mesh=mesh))
    return UVMS.from_urdf(urdf), data


def test_mesh_materials_and_collision_fallback(tmp_path):
    uvms, data = meshy(tmp_path)
    visuals = link_visuals(uvms.description)
    (mesh, sphere) = visuals["base"]
    assert mesh.kind == "mesh" and mesh.rgba == (1.0, 0.0, 0.0, 1.0)
    assert mesh.mesh_file == tmp_path / "parts" / "hull.stl"
    assert sphere.rgba == (0.0, 0.5, 1.0, 0.5)
    # the camera frames meshes by their (scaled, placed) vertices
    c, s = np.cos(0.5), np.sin(0.5)
    corners = np.array([[0.0, 0, 0], [0.2, 0, 0], [0, 0.3, 0]])  # scaled (2, 3, 4)
    placed = corners @ np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]]).T + [0.1, 0, 0]
    assert mesh.radius == pytest.approx(np.linalg.norm(placed, axis=1).max(), rel=1e-6)
    assert sphere.radius == pytest.approx(0.2)
    (arm,) = visuals["arm"]
    assert arm.origin == "collision" and arm.rgba == DEFAULT_RGBA
    assert "arm" not in link_visuals(uvms.description, collision_fallback=False)

    t = np.linspace(0, 1, 5)
    traj = kinematic_trajectory(uvms, t, np.linspace(0, 0.5, 5)[:, None])
    page = export_html(uvms, traj, tmp_path / "meshy.html")
    commands = decode_commands(page.read_text())
    objects = set_objects(commands)
    geometry = objects["/meshcat/world/links/base/visual_0"]["geometries"][0]
    assert geometry["type"] == "_meshfile_geometry" and geometry["format"] == "stl"
    assert geometry["data"].type == 0x12 and geometry["data"].data == data
    T = transforms(commands)["/meshcat/world/links/base/visual_0"]
    np.testing.assert_allclose(np.linalg.norm(T[:3, :3], axis=0), [2, 3, 4], atol=1e-12)
    np.testing.assert_allclose(T[:3, 3], [0.1, 0, 0])
    sphere_obj = objects["/meshcat/world/links/base/visual_1"]
    assert sphere_obj["materials"][0]["opacity"] == 0.5
    assert sphere_obj["materials"][0]["transparent"] is True
    assert "/meshcat/world/links/arm/collision_0" in objects
    (anim,) = commands_by_type(commands, "set_animation")
    assert {a["path"] for a in anim["animations"]} >= {"/meshcat/world/links/base",
                                                       "/meshcat/world/links/arm"}


def test_mesh_lookup_by_package_and_mesh_dirs(tmp_path):
    uvms, _ = meshy(tmp_path, mesh="package://my_robot/hull.stl")
    with pytest.raises(VisualizationError, match="pass mesh_dirs"):
        link_visuals(uvms.description)
    (mesh, _) = link_visuals(uvms.description, mesh_dirs=[tmp_path / "parts"])["base"]
    assert mesh.mesh_file == tmp_path / "parts" / "hull.stl"


def test_unreadable_mesh_formats_are_refused(tmp_path):
    uvms, _ = meshy(tmp_path, mesh="parts/hull.ply")
    (tmp_path / "parts" / "hull.ply").write_text("ply")
    with pytest.raises(VisualizationError, match=r"link 'base'.*hull\.ply.*formats"):
        link_visuals(uvms.description)


def test_malformed_visual_names_the_link(tmp_path):
    urdf = tmp_path / "bad.urdf"
    urdf.write_text(URDF.format(mesh="x.stl").replace(
        '<mesh filename="x.stl" scale="2 3 4"/>', '<box size="0.1 -2 0.1"/>'))
    uvms = UVMS.from_urdf(urdf)
    with pytest.raises(VisualizationError, match=r"link 'base' <visual> 0: box size"):
        link_visuals(uvms.description)


DAE = """<?xml version="1.0"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <library_images><image id="skin"><init_from>skin.png</init_from></image></library_images>
  <library_geometries/>
</COLLADA>
"""


def test_collada_textures_are_not_embedded(tmp_path):
    uvms, _ = meshy(tmp_path, mesh="parts/hull.dae")
    (tmp_path / "parts" / "hull.dae").write_text(DAE)
    t = np.linspace(0, 1, 3)
    page = export_html(uvms, kinematic_trajectory(uvms, t, np.zeros((3, 1))),
                       tmp_path / "dae.html")
    geometry = set_objects(decode_commands(page.read_text()))[
        "/meshcat/world/links/base/visual_0"]["geometries"][0]
    assert geometry["format"] == "dae"
    assert "<library_geometries/>" in geometry["data"]
    assert "skin.png" not in geometry["data"] and "library_images" not in geometry["data"]
