"""Bad input: a trajectory of another model, unwritable output, bad options."""

from __future__ import annotations

import numpy as np
import pytest
from viz_support import kinematic_trajectory

import uvms_pin._files
from uvms_pin import UVMS
from uvms_pin.errors import ExportError, ModelMismatchError, StateError, UVMSError
from uvms_pin.viz import VisualizationError, export_html

import models


@pytest.fixture(scope="module")
def bundled():
    return models.uvms()


@pytest.fixture(scope="module")
def trajectory(bundled):
    t = np.linspace(0.0, 1.0, 11)
    joints = np.outer(np.linspace(0.0, 1.0, 11), [0.5, 0.5, 0.5, 0.5])
    return kinematic_trajectory(bundled, t, joints)


def leftovers(folder):
    return sorted(p.name for p in folder.iterdir())


def test_nq_mismatch(trajectory, tmp_path):
    with_claw = models.uvms(locked_joints=())  # nq = 12, the trajectory has 11
    out = tmp_path / "x.html"
    with pytest.raises(ModelMismatchError, match="nq=11"):
        export_html(with_claw, trajectory, out)
    assert leftovers(tmp_path) == []


def test_configuration_columns_mismatch(bundled, trajectory, tmp_path):
    bad = kinematic_trajectory(bundled, trajectory.t, trajectory.q[:, 7:])
    bad.q = bad.q[:, :-1]
    with pytest.raises(ModelMismatchError):
        export_html(bundled, bad, tmp_path / "x.html")
    assert leftovers(tmp_path) == []


@pytest.mark.parametrize("where", ["missing_folder", "a_directory"])
def test_unwritable_output(bundled, trajectory, tmp_path, where):
    if where == "missing_folder":
        out = tmp_path / "no" / "such" / "folder" / "x.html"
    else:
        out = tmp_path / "existing"
        out.mkdir()
    with pytest.raises(ExportError, match="cannot write"):
        export_html(bundled, trajectory, out)
    assert leftovers(tmp_path) == ([] if where == "missing_folder" else ["existing"])
    if where == "a_directory":
        assert leftovers(out) == []


def test_failed_write_leaves_no_partial_file(bundled, trajectory, tmp_path, monkeypatch):
    out = tmp_path / "motion.html"
    out.write_text("previous export")

    def disk_full(fd):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(uvms_pin._files.os, "fsync", disk_full)
    with pytest.raises(ExportError, match="No space left"):
        export_html(bundled, trajectory, out)
    assert out.read_text() == "previous export"  # untouched
    assert leftovers(tmp_path) == ["motion.html"]  # no temporary file left


def test_failed_scene_leaves_the_old_file(tmp_path, trajectory):
    urdf = (tmp_path / "m.urdf")
    text = models.uvms().description.source.text.replace(
        '<box size="0.7 0.5 0.5" />', '<mesh filename="hull.stl" />', 1)
    urdf.write_text(text)
    uvms = UVMS.from_urdf(urdf)
    out = tmp_path / "motion.html"
    out.write_text("previous export")
    with pytest.raises(VisualizationError, match=r"link 'vehicle'.*hull\.stl.*not found"):
        export_html(uvms, trajectory, out)
    assert out.read_text() == "previous export"
    assert leftovers(tmp_path) == ["m.urdf", "motion.html"]


@pytest.mark.parametrize("fps", [0.0, -5.0, float("nan"), float("inf"), "fast"])
def test_bad_fps(bundled, trajectory, tmp_path, fps):
    with pytest.raises(VisualizationError, match="fps"):
        export_html(bundled, trajectory, tmp_path / "x.html", fps=fps)
    assert leftovers(tmp_path) == []


def test_bad_camera(bundled, trajectory, tmp_path):
    with pytest.raises(VisualizationError, match="camera"):
        export_html(bundled, trajectory, tmp_path / "x.html", camera="drone")


def test_non_finite_or_backwards_trajectory(bundled, trajectory, tmp_path):
    bad = kinematic_trajectory(bundled, trajectory.t, trajectory.q[:, 7:])
    bad.q[4, 8] = np.nan
    with pytest.raises(StateError, match="sample 4"):
        export_html(bundled, bad, tmp_path / "x.html")
    back = kinematic_trajectory(bundled, trajectory.t[::-1], trajectory.q[:, 7:])
    with pytest.raises(StateError, match="non-decreasing"):
        export_html(bundled, back, tmp_path / "x.html")
    assert leftovers(tmp_path) == []


def test_errors_are_project_errors():
    for error in (ExportError, ModelMismatchError, StateError, VisualizationError):
        assert issubclass(error, UVMSError)
    assert issubclass(ExportError, OSError) and issubclass(VisualizationError, ValueError)
