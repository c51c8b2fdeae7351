from pathlib import Path

import pytest

from uvms_pin.errors import ExportError
from uvms_pin.presets import PAPER_PRESET, preset_to_urdf, write_urdf
from uvms_pin.readers import bundled_urdf_path, parse_urdf_text

REPO_URDF = Path(__file__).resolve().parents[2] / "urdf" / "uvms_five_function.urdf"


def test_committed_urdf_is_the_generator_output():
    assert REPO_URDF.read_text() == preset_to_urdf(PAPER_PRESET), (
        "urdf/uvms_five_function.urdf drifted from the generator; regenerate it with "
        "`uvms urdf --preset paper -o urdf/uvms_five_function.urdf`"
    )


def test_installed_bundled_urdf_is_the_generator_output():
    assert bundled_urdf_path().read_text() == preset_to_urdf(PAPER_PRESET)


def test_generator_is_deterministic_and_valid_xml():
    text = preset_to_urdf(PAPER_PRESET)
    assert text == preset_to_urdf(PAPER_PRESET)
    root = parse_urdf_text(text).root
    assert {j.get("name") for j in root.findall("joint")} == {
        "shoulder_rotate", "upper_arm_lift", "elbow_rotate", "wrist_rotate", "claw",
        "jaw_fixed_mount",
    }


def test_write_urdf_atomic(tmp_path):
    out = write_urdf(PAPER_PRESET, tmp_path / "x.urdf")
    assert out.read_text() == preset_to_urdf(PAPER_PRESET)
    with pytest.raises(ExportError, match="cannot write"):
        write_urdf(PAPER_PRESET, tmp_path / "missing" / "x.urdf")
    assert list(tmp_path.iterdir()) == [out]
