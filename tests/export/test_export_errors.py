"""Bad input to the export: one-line errors, exit 2, nothing (half-)written (issue 32)."""

from __future__ import annotations

import pytest

from uvms_pin import UVMS
from uvms_pin.cli import main
from uvms_pin.export.errors import ExportModelError
from uvms_pin.export.targets import export_model

import models


def test_unknown_target_is_refused(tmp_path):
    with pytest.raises(ExportModelError, match="target 'sdf' is not one of"):
        export_model(models.uvms(), "sdf", tmp_path / "x")
    assert list(tmp_path.iterdir()) == []


def test_existing_file_needs_force(tmp_path, capsys):
    out = tmp_path / "x.urdf"
    out.write_text("keep")
    assert main(["export-model", str(models.model_path()), "--to", "uuv-urdf", "-o",
                 str(out)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "exists; pass --force" in err and out.read_text() == "keep"
    assert main(["export-model", str(models.model_path()), "--to", "uuv-urdf", "-o",
                 str(out), "--force"]) == 0
    assert out.read_text().startswith("<?xml")


def test_unknown_target_on_the_command_line_exits_2(tmp_path, capsys):
    assert main(["export-model", str(models.model_path()), "--to", "sdf", "-o",
                 str(tmp_path / "x")]) == 2
    assert "invalid choice: 'sdf'" in capsys.readouterr().err


TIP = ('<link name="tip"><inertial><mass value="0.1"/><inertia ixx="1e-4" ixy="0" ixz="0" '
       'iyy="1e-4" iyz="0" izz="1e-4"/></inertial></link><joint name="tip_mount" type="fixed">'
       '<parent link="elbow_link"/><child link="tip"/><origin xyz="0.1 0 0"/></joint></robot>')


def test_a_term_the_target_cannot_hold_is_refused_and_nothing_written(tmp_path, capsys):
    """MuJoCo refuses a massless moving body; one with two children cannot be folded."""
    src = tmp_path / "massless.urdf"
    src.write_text(models.model_path().read_text().replace("</robot>", TIP))
    with pytest.raises(ExportModelError, match="link 'elbow_link' has no mass and is moved"):
        export_model(UVMS.from_urdf(src), "mjcf", tmp_path / "o.xml")
    assert main(["export-model", str(src), "--to", "mjcf", "-o", str(tmp_path / "o.xml")]) == 2
    assert capsys.readouterr().err.count("\n") == 1
    assert sorted(p.name for p in tmp_path.iterdir()) == ["massless.urdf"]


def test_collisions_on_the_command_line(tmp_path, capsys):
    """--collisions is gz-sdf's only: refused with another target, nothing written."""
    assert main(["export-model", str(models.model_path()), "--to", "mjcf", "--collisions",
                 "source", "-o", str(tmp_path / "x.xml")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "--collisions: only for --to gz-sdf, not mjcf" in err
    assert list(tmp_path.iterdir()) == []
    out = tmp_path / "x.sdf"
    assert main(["export-model", str(models.model_path()), "--to", "gz-sdf", "--collisions",
                 "source", "-o", str(out)]) == 0
    assert "_buoyancy" not in out.read_text() and "<collision" in out.read_text()
