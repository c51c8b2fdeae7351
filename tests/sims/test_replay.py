"""`uvms replay` on the vendored Hinsdale subset: files, numbers, resume, errors."""

import json
from pathlib import Path

import numpy as np
import pytest

from uvms_pin.cli import EXIT_ERROR, main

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


@pytest.mark.parametrize("args, message, code", [
    (["nowhere/traj_x"], "no file", EXIT_ERROR),  # found when the trial is read
    (["traj_alt_002-0", "--time-shift", "soon"], "--time-shift must be 'auto' or a number", 2),
    (["traj_alt_002-0", "--window", "5", "1"], "--window needs START < END", 2),
    (["traj_alt_002-0", "--format", "csv9"], "unknown trial format 'csv9'", 2),
])
def test_bad_input_is_one_line(tmp_path, capsys, args, message, code):
    assert main(["replay", *args, "--data", str(HINSDALE), "--out", str(tmp_path),
                 "--workers", "1", "--quiet"]) == code
    err = capsys.readouterr().err.strip()
    assert err.startswith("uvms replay: error:") and message in err and "\n" not in err


def test_another_log_through_a_toml_mapping_gives_the_same_replay(replayed, tmp_path):
    """The vendored trial rewritten as another logger would (ms, degrees, wxyz, NED/FRD)."""
    from uvms_pin.data import read_trial

    trial = read_trial(HINSDALE / "traj_alt_002-0")
    cols = [np.degrees(trial.joint_columns[f"axis_{c}_pos"]) for c in "bcde"]
    np.savetxt(tmp_path / "run7_joints.csv",
               np.column_stack([trial.joint_times * 1e3 + 5000.0, *cols]), delimiter=",",
               comments="", header="stamp,jb,jc,jd,je", fmt="%.17g")
    q = trial.imu_quat_xyzw * np.array([1.0, -1.0, -1.0, 1.0])  # z-up/FLU -> NED/FRD
    np.savetxt(tmp_path / "run7_imu.csv",
               np.column_stack([trial.imu_times * 1e3 + 5000.0, q[:, 3], q[:, :3]]),
               delimiter=",", comments="", header="stamp,qw,qx,qy,qz", fmt="%.17g")
    mapping = tmp_path / "other.toml"
    mapping.write_text(
        '[joints]\nsuffix = "_joints.csv"\ntime = "stamp"\ntime_unit = "ms"\n'
        'columns = ["jb", "jc", "jd", "je"]\nunit = "deg"\n\n[joints.map]\n'
        f'alpha_axis_e = ["je", {float(np.degrees(-3.07))!r}]\nalpha_axis_d = ["jd", 0.0]\n'
        f'alpha_axis_c = ["jc", 0.0]\nalpha_axis_b = ["jb", {float(np.degrees(-2.879))!r}]\n\n'
        '[imu]\nsuffix = "_imu.csv"\ntime = "stamp"\ntime_unit = "ms"\n'
        'quaternion = ["qw", "qx", "qy", "qz"]\norder = "wxyz"\nframe = "ned-frd"\n')
    out = tmp_path / "out"
    assert main(["replay", "run7", "--data", str(tmp_path), "--map", str(mapping), "--out",
                 str(out), "--workers", "1", "--quiet"]) == 0
    other = json.loads((out / "summary.json").read_text())["trials"]["run7"]
    same = json.loads((replayed / "summary.json").read_text())["trials"]["traj_alt_002-0"]
    assert other["pitch_rmse_deg"] == pytest.approx(same["pitch_rmse_deg"], abs=1e-6)
    assert other["roll_rmse_deg"] == pytest.approx(same["roll_rmse_deg"], abs=1e-6)
    assert "mocap_pitch_rmse_deg" not in other
