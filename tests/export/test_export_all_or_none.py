"""The export writes its three files together or not at all (the old ones kept)."""

from __future__ import annotations

from pathlib import Path

import pytest

from uvms_pin._files import atomic_write_texts
from uvms_pin.errors import ExportError
from uvms_pin.export.targets import export_model

import models


def test_a_model_path_that_is_a_folder_keeps_the_old_reports(tmp_path):
    model = tmp_path / "m.xml"
    model.mkdir()
    old = {p: "OLD" for p in (tmp_path / "m.xml.report.md", tmp_path / "m.xml.report.json")}
    for path, text in old.items():
        path.write_text(text)
    with pytest.raises(ExportError, match="m.xml': Is a directory") as error:
        export_model(models.uvms(), "mjcf", model, force=True)
    assert "\n" not in str(error.value)
    assert all(path.read_text() == "OLD" for path in old)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["m.xml", "m.xml.report.json",
                                                           "m.xml.report.md"]


def test_a_rename_failing_midway_restores_every_file(tmp_path, monkeypatch):
    paths = [tmp_path / name for name in ("a", "b", "c")]
    for path in paths[:2]:
        path.write_text("OLD")
    real_replace, calls = Path.replace, []

    def replace(self, target):  # the third file's rename fails
        calls.append(Path(target))
        if Path(target) == paths[2]:
            raise OSError(28, "No space left on device")
        return real_replace(self, target)

    monkeypatch.setattr(Path, "replace", replace)
    with pytest.raises(ExportError, match="No space left on device"):
        atomic_write_texts([(path, "NEW") for path in paths])
    monkeypatch.undo()
    assert [p.read_text() for p in paths[:2]] == ["OLD", "OLD"] and not paths[2].exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a", "b"]  # no temporary left
    atomic_write_texts([(path, "NEW") for path in paths])
    assert [p.read_text() for p in paths] == ["NEW"] * 3
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a", "b", "c"]
