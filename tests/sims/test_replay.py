"""`uvms replay` on the vendored Hinsdale subset: files, numbers, resume, errors."""

import json
from pathlib import Path

import numpy as np
import pytest

from uvms_pin.cli import main

REPLAY = __import__("importlib").import_module("uvms_sims.replay")
HINSDALE = Path(__file__).resolve().parents[1] / "data" / "hinsdale"


@pytest.fixture(scope="module")
def replayed(tmp_path_factory):
    out = tmp_path_factory.mktemp("replay")
    status = main(["replay", "traj_alt_002-0", "baseline1", "--data", str(HINSDALE),
                   "--out", str(out), "--workers", "1", "--quiet"])
    assert status == 0
    return out


def test_writes_plots_csv_summary_and_report(replayed):
    for name in ("traj_alt_002-0", "baseline1"):
        assert (replayed / f"{name}.png").stat().st_size > 10_000
        header = (replayed / f"{name}.csv").read_text().splitlines()[0]
        assert header.startswith("t_s,imu_roll_deg,imu_pitch_deg,sim_roll_deg,sim_pitch_deg")
    doc = json.loads((replayed / "summary.json").read_text())
    trials = doc["trials"]
    assert set(trials) == {"traj_alt_002-0", "baseline1"}
    for key in ("pitch_rmse_deg", "roll_rmse_deg"):
        assert doc[f"mean_{key}"] == pytest.approx(np.mean([t[key] for t in trials.values()]))
    assert "mocap_pitch_rmse_deg" in trials["traj_alt_002-0"]
    report = (replayed / "report.md").read_text()
    assert "| traj_alt_002-0 |" in report and "2.44 deg" in report


def test_the_bundled_model_follows_the_measured_attitude(replayed):
    trials = json.loads((replayed / "summary.json").read_text())["trials"]
    moving = trials["traj_alt_002-0"]
    # the arm swings the pitch through 16 deg; the simulation tracks it (regression bound)
    assert moving["pitch_rmse_deg"] < 1.4 and moving["roll_rmse_deg"] < 0.8
    assert moving["mocap_pitch_rmse_deg"] < 1.4
    assert moving["window"] == pytest.approx([0.0, 19.99], abs=0.02)
    still = trials["baseline1"]
    assert still["pitch_rmse_deg"] < 0.5 and still["roll_rmse_deg"] < 0.5
    # resting attitude against the model's equilibrium (the error floor), within 1 deg
    for s in trials.values():
        assert abs(s["rest_pitch_deg"] - s["equilibrium_pitch_deg"]) < 1.0
        assert abs(s["rest_roll_deg"] - s["equilibrium_roll_deg"]) < 1.0


def test_resumes_without_recomputing(replayed, monkeypatch, capsys):
    def fail(case):
        raise AssertionError(f"recomputed {case.key}")

    monkeypatch.setattr(REPLAY, "run_case", fail)
    assert main(["replay", str(HINSDALE / "traj_alt_002-0"), str(HINSDALE / "baseline1"),
                 "--out", str(replayed), "--workers", "1", "--quiet"]) == 0
    assert "traj_alt_002-0" in capsys.readouterr().out


def test_window_and_auto_time_shift(tmp_path):
    assert main(["replay", str(HINSDALE / "traj_alt_002-0"), "--out", str(tmp_path),
                 "--workers", "1", "--quiet", "--window", "5", "15", "--time-shift",
                 "auto"]) == 0
    s = json.loads((tmp_path / "summary.json").read_text())["trials"]["traj_alt_002-0"]
    assert s["window"] == [5.0, 15.0]
    assert -1.0 <= s["time_shift"] <= 1.0
    assert s["samples"] == pytest.approx(10 * 20, abs=3)  # 20 Hz IMU over 10 s


@pytest.mark.parametrize("args, message", [
    (["nowhere/traj_x"], "no file"),
    (["traj_alt_002-0", "--time-shift", "soon"], "--time-shift must be 'auto' or a number"),
    (["traj_alt_002-0", "--window", "5", "1"], "--window needs START < END"),
    (["traj_alt_002-0", "--format", "csv9"], "unknown trial format 'csv9'"),
])
def test_bad_input_is_one_line(tmp_path, capsys, args, message):
    assert main(["replay", *args, "--data", str(HINSDALE), "--out", str(tmp_path),
                 "--workers", "1", "--quiet"]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("uvms: error:") and message in err and "\n" not in err
