"""The exported page, decoded without a browser: geometry, animation, no network."""

from __future__ import annotations

import math
import re
import xml.etree.ElementTree as ET

import numpy as np
import pinocchio as pin
import pytest
from viz_support import (
    URL,
    animation_tracks,
    bundled_with_current,
    commands_by_type,
    decode_commands,
    kinematic_trajectory,
    leading_comment,
    parse_page,
    set_objects,
    simulated_trajectory,
    transforms,
)

from uvms_pin.readers import rpy_to_matrix
from uvms_pin.viz import export_html
from uvms_pin.viz.page import viewer_script

import models

WORLD = "/meshcat/world"


def link_node(link):
    return f"{WORLD}/links/{link}"


@pytest.fixture(scope="module")
def page(tmp_path_factory):
    path = tmp_path_factory.mktemp("viz") / "motion.html"
    uvms = bundled_with_current()
    traj = simulated_trajectory()
    export_html(uvms, traj, path)
    text = path.read_text(encoding="utf-8")
    return {"uvms": uvms, "traj": traj, "path": path, "text": text,
            "commands": decode_commands(text)}


def urdf_visuals(uvms):
    """link -> [(geometry element, origin T_LV, rgba)] read straight from the URDF text."""
    root = ET.fromstring(uvms.description.source.text)
    materials = {m.get("name"): m.find("color").get("rgba")
                 for m in root.findall("material") if m.find("color") is not None}
    out = {}
    for link in root.findall("link"):
        items = []
        for visual in link.findall("visual"):
            origin = visual.find("origin")
            T = np.eye(4)
            T[:3, :3] = rpy_to_matrix([float(x) for x in origin.get("rpy", "0 0 0").split()])
            T[:3, 3] = [float(x) for x in origin.get("xyz", "0 0 0").split()]
            rgba = [float(x) for x in materials[visual.find("material").get("name")].split()]
            items.append((visual.find("geometry")[0], T, rgba))
        if items:
            out[link.get("name")] = items
    return out


@pytest.mark.cli
def test_every_visual_is_drawn_with_its_shape_pose_and_color(page):
    objects = set_objects(page["commands"])
    static = transforms(page["commands"])
    visuals = urdf_visuals(page["uvms"])
    assert set(visuals) == {"vehicle", "shoulder_link", "upper_arm_link", "wrist_link",
                            "jaw_moving", "jaw_fixed"}
    for link, items in visuals.items():
        for i, (geo, T_LV, rgba) in enumerate(items):
            node = f"{link_node(link)}/visual_{i}"
            obj = objects[node]
            (geometry,) = obj["geometries"]
            (material,) = obj["materials"]
            assert obj["object"]["geometry"] == geometry["uuid"]
            color = round(255 * rgba[0]) << 16 | round(255 * rgba[1]) << 8 | round(255 * rgba[2])
            assert material["color"] == color, link
            M = static[node]
            np.testing.assert_allclose(M[:3, 3], T_LV[:3, 3], atol=1e-12)
            if geo.tag == "box":
                size = [float(x) for x in geo.get("size").split()]
                assert geometry["type"] == "BoxGeometry"
                assert [geometry["width"], geometry["height"], geometry["depth"]] == size
                np.testing.assert_allclose(M[:3, :3], T_LV[:3, :3], atol=1e-12)
            elif geo.tag == "cylinder":
                assert geometry["type"] == "CylinderGeometry"
                assert geometry["height"] == float(geo.get("length"))
                assert geometry["radiusTop"] == geometry["radiusBottom"] == float(
                    geo.get("radius"))
                # three.js cylinders lie along their y axis; the URDF's along z of T_LV
                np.testing.assert_allclose(M[:3, 1], T_LV[:3, 2], atol=1e-12)
            else:  # pragma: no cover - the bundled model has boxes and cylinders only
                pytest.fail(f"unexpected geometry {geo.tag}")


def test_one_animation_as_long_as_the_trajectory(page):
    anims = commands_by_type(page["commands"], "set_animation")
    assert len(anims) == 1
    tracks = animation_tracks(anims[0])
    traj = page["traj"]
    for path, track in tracks.items():
        assert track["fps"] == 30.0
        assert track["times"][0] == 0.0
        assert track["times"][-1] == pytest.approx(traj.duration, rel=1e-6), path
        assert np.all(np.diff(track["times"]) > 0.0)
        assert len(track["times"]) == math.floor(traj.duration * 30 + 1e-9) + 1
    assert anims[0]["options"] == {"play": True, "repetitions": 1}
    # the animation comes after every object it moves
    index = page["commands"].index(anims[0])
    assert not commands_by_type(page["commands"][index + 1:], "set_object")


def _world_poses(uvms, q, link):
    data = uvms.model.createData()
    fid = uvms.model.getFrameId(link, pin.FrameType.BODY)
    pin.framesForwardKinematics(uvms.model, data, q)
    return data.oMf[fid]


@pytest.mark.cli
def test_every_body_track_moves_with_the_model(page):
    uvms, traj = page["uvms"], page["traj"]
    tracks = animation_tracks(commands_by_type(page["commands"], "set_animation")[0])
    links = ["vehicle", "shoulder_link", "upper_arm_link", "wrist_link", "jaw_moving",
             "jaw_fixed"]
    assert {link_node(name) for name in links} <= set(tracks)
    # the whole robot moves: the vehicle floats up and the arm swings
    for link in links:
        track = tracks[link_node(link)]
        moved = np.ptp(track["position"], axis=0).max()
        turned = 1.0 - np.abs(track["quaternion"] @ track["quaternion"][0]).min()
        assert moved > 1e-2 or turned > 1e-3, f"{link} does not move"
        np.testing.assert_allclose(np.linalg.norm(track["quaternion"], axis=1), 1.0, atol=1e-6)
    # the arm turns relative to the vehicle (not only carried along)
    q_wrist = tracks[link_node("wrist_link")]["quaternion"]
    q_vehicle = tracks[link_node("vehicle")]["quaternion"]
    rel = [pin.Quaternion(*np.roll(a, 1)).inverse() * pin.Quaternion(*np.roll(b, 1))
           for a, b in zip(q_vehicle, q_wrist)]
    angles = [2 * math.acos(min(1.0, abs(r.w))) for r in rel]
    assert max(angles) > 1.0
    # frames at sample times (every 0.1 s = 3 frames at 30 fps, one sample in 2)
    # carry exactly the forward kinematics of the sample
    for k in range(0, len(traj.t), 2):
        frame = 3 * (k // 2)
        for link in links:
            oMf = _world_poses(uvms, traj.q[k], link)
            track = tracks[link_node(link)]
            np.testing.assert_allclose(track["position"][frame], oMf.translation, atol=2e-6)
            quat = pin.Quaternion(oMf.rotation).coeffs()
            assert abs(float(track["quaternion"][frame] @ quat)) == pytest.approx(1.0, abs=1e-6)


@pytest.mark.cli
def test_initial_transforms_put_links_where_the_model_does(page):
    uvms, traj = page["uvms"], page["traj"]
    static = transforms(page["commands"])
    for link in ("vehicle", "wrist_link", "jaw_moving", "jaw_fixed"):
        oMf = _world_poses(uvms, traj.q[0], link)
        np.testing.assert_allclose(static[link_node(link)][:3, :3], oMf.rotation, atol=1e-9)
        np.testing.assert_allclose(static[link_node(link)][:3, 3], oMf.translation, atol=1e-9)


def test_locked_claw_rides_on_the_wrist_and_jaws_differ(page):
    tracks = animation_tracks(commands_by_type(page["commands"], "set_animation")[0])
    wrist = tracks[link_node("wrist_link")]["position"]
    for jaw, side in (("jaw_moving", 0.015), ("jaw_fixed", -0.015)):
        distance = np.linalg.norm(tracks[link_node(jaw)]["position"] - wrist, axis=1)
        np.testing.assert_allclose(distance, math.hypot(0.05, side), atol=1e-5)


def test_moving_claw_opens_in_the_animation(tmp_path):
    uvms = models.uvms(locked_joints=())
    assert "claw" in uvms.joint_names
    t = np.linspace(0.0, 2.0, 21)
    joints = np.zeros((len(t), 5))
    joints[:, 4] = np.linspace(0.0, 0.7, len(t))  # the claw opens
    path = export_html(uvms, kinematic_trajectory(uvms, t, joints), tmp_path / "claw.html")
    tracks = animation_tracks(commands_by_type(decode_commands(path.read_text()),
                                               "set_animation")[0])
    fixed = tracks[link_node("jaw_fixed")]
    moving = tracks[link_node("jaw_moving")]
    np.testing.assert_allclose(np.ptp(fixed["position"], axis=0), 0.0, atol=1e-6)
    turned = 2 * np.arccos(np.clip(np.abs(moving["quaternion"] @ moving["quaternion"][0]), 0, 1))
    assert turned[-1] == pytest.approx(0.7, abs=1e-5)


def test_page_references_nothing_outside(page):
    text = page["text"]
    parsed = parse_page(text)
    assert parsed.links == [], parsed.links  # no src=, href=, data= ... at all
    for attrs, _ in parsed.scripts:
        assert "src" not in attrs
    # only these elements (no link, img, iframe, object, base...); script text is not markup
    assert parsed.tags <= {"html", "head", "meta", "title", "style", "body", "div", "script"}
    assert not re.search(r"""(src|href)\s*=\s*["']?\s*(https?:)?//""", text, re.IGNORECASE)
    assert not re.search(r"""url\(\s*["']?\s*(https?:)?//""", text, re.IGNORECASE)
    assert not re.search(r"@import|importScripts|new\s+WebSocket\s*\(\s*['\"]", text)
    comment, rest = leading_comment(text)
    assert "license" in comment.lower()
    # the only URLs left are XML namespace names in three.js (never fetched)
    assert set(URL.findall(rest)) <= {"http://www.w3.org"}
    # the viewer is meshcat's bundled script, inlined as it is
    scripts = [body for attrs, body in parsed.scripts if not attrs]
    assert any(viewer_script() in body for body in scripts)


def test_current_arrow_and_path_line(page, tmp_path):
    objects = set_objects(page["commands"])
    frames = len(animation_tracks(commands_by_type(page["commands"],
                                                   "set_animation")[0])[link_node("vehicle")]
                 ["times"])
    line = objects[f"{WORLD}/path"]
    assert line["object"]["type"] == "Line"
    (geometry,) = line["geometries"]
    assert len(geometry["data"]["attributes"]["position"]["array"].data) == 12 * frames
    arrow = [p for p in objects if p.startswith("/meshcat/current/")]
    assert len(arrow) == 2
    T = transforms(page["commands"])["/meshcat/current"]
    direction = np.array([0.3, 0.2, 0.0]) / math.hypot(0.3, 0.2)
    np.testing.assert_allclose(T[:3, 1], direction, atol=1e-12)  # the arrow's axis
    # no current: no arrow
    uvms = models.uvms()
    t = np.linspace(0, 1, 11)
    path = export_html(uvms, kinematic_trajectory(uvms, t, np.zeros((11, 4))),
                       tmp_path / "still.html", show_path=False)
    objects = set_objects(decode_commands(path.read_text()))
    assert not [p for p in objects if "current" in p or p.startswith(f"{WORLD}/path")]


@pytest.mark.cli
def test_animation_is_compact_and_the_export_reproducible(page, tmp_path):
    anim = commands_by_type(page["commands"], "set_animation")[0]
    tracks = animation_tracks(anim)
    frames = len(tracks[link_node("vehicle")]["times"])
    import umsgpack

    size = len(umsgpack.packb(anim))
    # 36 bytes per body and frame (float32 times, positions, quaternions) + headers
    assert size < len(tracks) * (36 * frames + 200)
    again = export_html(page["uvms"], page["traj"], tmp_path / "again.html")
    assert again.read_bytes() == page["path"].read_bytes()


@pytest.mark.cli
def test_follow_and_fixed_camera(page, tmp_path):
    # the simulated vehicle rises far more than its size: auto follows it, W moves
    tracks = animation_tracks(commands_by_type(page["commands"], "set_animation")[0])
    world = tracks[WORLD]
    vehicle = tracks[link_node("vehicle")]
    offset = world["position"] + vehicle["position"]
    np.testing.assert_allclose(offset, np.broadcast_to(offset[0], offset.shape), atol=1e-5)
    assert np.ptp(vehicle["position"][:, 2]) > 1.0
    fixed = export_html(page["uvms"], page["traj"], tmp_path / "fixed.html", camera="fixed")
    commands = decode_commands(fixed.read_text())
    assert WORLD not in animation_tracks(commands_by_type(commands, "set_animation")[0])
    camera = [c for c in commands if c["path"] == "/Cameras/default/rotated/<object>"
              and c["property"] == "position"]
    assert len(camera) == 1


def test_background_is_dark_blue_without_grid(page):
    props = {(c["path"], c["property"]): c["value"]
             for c in commands_by_type(page["commands"], "set_property")}
    for key in ("top_color", "bottom_color"):
        r, g, b = props[("/Background", key)]
        assert 0.0 <= r < g < b <= 1.0  # blue, in the viewer's 0..1 scale
    assert props[("/Grid", "visible")] is False


def test_play_options(tmp_path):
    uvms = models.uvms()
    t = np.linspace(0, 1, 11)
    traj = kinematic_trajectory(uvms, t, np.outer(t, [0.2, 0.2, 0.2, 0.2]))
    path = export_html(uvms, traj, tmp_path / "loop.html", autoplay=False, loop=True, fps=10)
    (anim,) = commands_by_type(decode_commands(path.read_text()), "set_animation")
    assert anim["options"] == {"play": False, "repetitions": math.inf}
    assert len(animation_tracks(anim)[link_node("vehicle")]["times"]) == 11


def test_animation_duration_and_recorder_size():
    from uvms_pin.viz.animation import TransformAnimation
    from uvms_pin.viz.recorder import CommandRecorder

    assert TransformAnimation(np.array([0.0, 15.0, 60.0]), fps=30.0).duration == 2.0
    recorder = CommandRecorder()
    recorder.packets += [b"abc", b"de"]
    assert recorder.size == 5 and len(recorder) == 2
