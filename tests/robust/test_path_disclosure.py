"""Messages and saved files say nothing of the disk beyond what the user gave.

Before: refusing a mesh outside the allowed folders said where it resolved to (the
target of a symbolic link), and the export said "not found" for a missing file but
"outside the allowed folders" for an existing one, so a URDF could probe whether
``/etc/shadow`` exists; a trajectory file stored the absolute path of its URDF.
"""

from __future__ import annotations

import re

import numpy as np
import pytest

from uvms_pin import UVMS
from uvms_pin.errors import ExportError, HydroModelError
from uvms_pin.viz import export_html
from uvms_pin.viz.visuals import link_visuals

from hostile_files import MESH_URDF, SECRET, still_trajectory

COLLISION_URDF = MESH_URDF.replace('<collision><geometry><box size="0.4 0.4 0.4"/>',
                                   '<collision><geometry><mesh filename="{mesh}"/>', 1)


@pytest.fixture
def outside(tmp_path):
    """An existing and a missing file outside every folder the tests give."""
    folder = tmp_path / "elsewhere"
    folder.mkdir()
    (folder / "shadow.stl").write_bytes(SECRET)
    return folder / "shadow.stl", folder / "missing.stl"


def _names(kind: str, target) -> str:
    return {"absolute": str(target), "file_uri": f"file://{target}",
            "dotdot": "../" * 12 + str(target).lstrip("/"),
            "package": "package://pkg/" + "../" * 12 + str(target).lstrip("/")}[kind]


def _message(call) -> str:
    with pytest.raises((ExportError, HydroModelError)) as info:
        call()
    return str(info.value)


@pytest.mark.parametrize("kind", ["absolute", "file_uri", "dotdot", "package"])
def test_the_export_says_the_same_for_an_existing_and_a_missing_file(tmp_path, outside, kind):
    robot = tmp_path / "robot"
    (robot / "pkg").mkdir(parents=True)
    messages = []
    for target in outside:
        (robot / "model.urdf").write_text(MESH_URDF.format(mesh=_names(kind, target)))
        uvms = UVMS.from_urdf(robot / "model.urdf", package_paths={"pkg": robot / "pkg"})
        messages.append(_message(lambda u=uvms: link_visuals(
            u.description, mesh_dirs=[robot], package_paths={"pkg": robot / "pkg"})))
    same = [m.replace("missing", "shadow") for m in messages]
    assert same[0] == same[1], messages
    assert "outside the allowed folders" in messages[0]


@pytest.mark.parametrize("kind", ["absolute", "file_uri", "dotdot", "package"])
def test_loading_says_the_same_for_an_existing_and_a_missing_file(tmp_path, outside, kind):
    robot = tmp_path / "robot"
    (robot / "pkg").mkdir(parents=True)
    (robot / "meshes").mkdir()
    messages = []
    for target in outside:
        text = COLLISION_URDF.format(mesh=_names(kind, target))
        (robot / "model.urdf").write_text(text)
        messages.append(_message(lambda: UVMS.from_urdf(
            robot / "model.urdf", package_paths={"pkg": robot / "pkg"})))
        messages.append(_message(lambda t=text: UVMS.from_urdf_text(
            t, package_paths={"pkg": robot / "pkg"}, mesh_dirs=[robot / "meshes"])))
    same = [m.replace("missing", "shadow") for m in messages]
    assert same[0] == same[2] and same[1] == same[3], messages


def test_a_symbolic_links_target_is_not_named(tmp_path, outside):
    robot = tmp_path / "robot"
    robot.mkdir()
    (robot / "hull.stl").symlink_to(outside[0])
    (robot / "model.urdf").write_text(MESH_URDF.format(mesh="hull.stl"))
    uvms = UVMS.from_urdf(robot / "model.urdf")
    message = _message(lambda: export_html(uvms, still_trajectory(uvms), tmp_path / "p.html"))
    assert "hull.stl" in message and "outside the allowed folders" in message
    assert "elsewhere" not in message and "shadow" not in message
    (robot / "model.urdf").write_text(COLLISION_URDF.format(mesh="hull.stl"))
    message = _message(lambda: UVMS.from_urdf(robot / "model.urdf"))
    assert "hull.stl" in message and "elsewhere" not in message and "shadow" not in message


@pytest.mark.cli
def test_a_trajectory_file_stores_no_folder(tmp_path):
    from uvms_pin.cli import main
    from uvms_pin.sim import Trajectory

    folder = tmp_path / "private_folder_name"
    folder.mkdir()
    (folder / "model.urdf").write_text(MESH_URDF.replace(
        '<visual><geometry><mesh filename="{mesh}"/></geometry></visual>', ""))
    npz = tmp_path / "run.npz"
    assert main(["simulate", str(folder / "model.urdf"), "--duration", "0.05", "--quiet",
                 "-o", str(npz)]) == 0
    trajectory = Trajectory.load(npz)
    assert trajectory.meta["urdf_path"] == "model.urdf"
    with np.load(npz) as members:
        for key in members.files:
            assert "private_folder_name" not in str(members[key].tobytes()), key
    assert not re.search("private_folder_name", repr(trajectory.meta))
    assert main(["export-html", str(npz), "-o", str(tmp_path / "run.html")]) == 0


def test_a_relative_mesh_outside_every_folder_is_refused_before_it_is_looked_for(tmp_path):
    robot = tmp_path / "robot"
    near, deep = robot / "meshes", robot / "deep" / "er" / "meshes"
    near.mkdir(parents=True)
    deep.mkdir(parents=True)
    text = COLLISION_URDF.format(mesh="../secret.stl")
    messages = []
    for exists in (False, True):
        if exists:  # outside both folders, found only from the second
            (deep.parent / "secret.stl").write_bytes(SECRET)
        messages.append(_message(lambda: UVMS.from_urdf_text(text, mesh_dirs=[near, deep])))
    assert messages[0] == messages[1]
    assert "outside the allowed folders" in messages[0]
