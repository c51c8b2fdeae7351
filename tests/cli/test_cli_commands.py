"""The uvms command line."""

import subprocess
import sys

import pytest

from uvms_pin.cli import main
from uvms_pin.presets import PAPER_PRESET, preset_to_urdf

pytestmark = pytest.mark.cli


def test_info_bundled(capsys):
    assert main(["info"]) == 0
    out = capsys.readouterr().out
    assert "nq = 11, nv = 10" in out
    for name in ("shoulder_rotate", "upper_arm_lift", "elbow_rotate", "wrist_rotate"):
        assert name in out
    assert "span 120.0 deg" in out and "span 190.0 deg" in out
    assert "span 135.0 deg" in out and "span 180.0 deg" in out
    assert "179.4" in out  # displaced mass of the vehicle [kg]
    assert "volume ratio" in out


def test_info_other_urdf(capsys):
    from conftest import TEST_URDFS

    assert main(["info", str(TEST_URDFS["branched"])]) == 0
    out = capsys.readouterr().out
    assert "prismatic" in out and "unbounded" in out


def test_urdf_to_stdout_and_file(capsys, tmp_path):
    assert main(["urdf", "--preset", "paper"]) == 0
    assert capsys.readouterr().out == preset_to_urdf(PAPER_PRESET)
    out = tmp_path / "p.urdf"
    assert main(["urdf", "--preset", "paper", "-o", str(out)]) == 0
    assert out.read_text() == preset_to_urdf(PAPER_PRESET)


@pytest.mark.slow
def test_errors_are_one_line_without_traceback(tmp_path):
    result = subprocess.run([sys.executable, "-m", "uvms_pin.cli", "info",
                             str(tmp_path / "missing.urdf")], capture_output=True, text=True)
    assert result.returncode == 2
    assert result.stderr.startswith("uvms info: error: ")
    assert "Traceback" not in result.stderr
    assert "missing.urdf" in result.stderr


@pytest.mark.parametrize("argv", [["urdf", "--preset", "nope"]])
def test_bad_preset(argv, capsys):
    assert main(argv) == 2
    assert "unknown preset 'nope'" in capsys.readouterr().err


def test_simulate_writes_a_trajectory_and_html(tmp_path, capsys):
    from uvms_pin.sim import Trajectory

    out = tmp_path / "run.npz"
    html = tmp_path / "run.html"
    argv = ["simulate", "--duration", "0.6", "--move-time", "0.2", "--motion-start", "0.1",
            "--current", "0.2", "0", "0", "--dt", "0.01", "--output-dt", "0.05", "-o", str(out),
            "--html", str(html), "--quiet"]
    assert main(argv) == 0
    printed = capsys.readouterr().out
    assert str(out) in printed and str(html) in printed
    tr = Trajectory.load(out)
    assert tr.duration == pytest.approx(0.6)
    assert tr.meta["fluid"]["current"] == [0.2, 0.0, 0.0]
    assert abs(tr.q[-1, 7:]).max() > 0.01  # the arm swept
    assert html.stat().st_size > 800_000  # the viewer script is inlined


def test_simulate_free_arm_without_motion(tmp_path):
    from uvms_pin.sim import Trajectory

    out = tmp_path / "free.npz"
    assert main(["simulate", "--motion", "none", "--duration", "0.2", "-o", str(out),
                 "--quiet"]) == 0
    tr = Trajectory.load(out)
    assert tr.q[-1, 2] > tr.q[0, 2]  # the literal bundled vehicle is buoyant: it rises


def test_simulate_bad_urdf_is_one_line(tmp_path, capsys):
    assert main(["simulate", str(tmp_path / "none.urdf"), "-o", str(tmp_path / "x.npz")]) == 2
    assert "no such URDF file" in capsys.readouterr().err
    assert not (tmp_path / "x.npz").exists()
