"""`uvms replay` on the vendored Hinsdale subset: files, numbers, resume, errors."""

import fnmatch
import json
import random
import shutil
import subprocess
import time
from importlib import resources
from pathlib import Path

import numpy as np
import pytest
import tomllib

from uvms_pin.cli import EXIT_ERROR, EXIT_USAGE, main

pytestmark = [pytest.mark.slow, pytest.mark.xdist_group("replay")]

REPLAY = __import__("importlib").import_module("uvms_pin.studies.replay")
ROOT = Path(__file__).resolve().parents[2]
HINSDALE = ROOT / "tests" / "data" / "hinsdale"


@pytest.fixture(scope="module")
def replayed(tmp_path_factory):
    out = tmp_path_factory.mktemp("replay")
    status = main(["replay", "traj_alt_002-0", "baseline1", "--data", str(HINSDALE),
                   "--out", str(out), "--workers", "1", "--quiet"])
    assert status == 0
    return out


@pytest.mark.slow
@pytest.mark.cli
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


@pytest.mark.cli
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


@pytest.mark.slow
@pytest.mark.cli
def test_resumes_without_recomputing(replayed, monkeypatch, capsys):
    def fail(case):
        raise AssertionError(f"recomputed {case.key}")

    monkeypatch.setattr(REPLAY.trial, "run_case", fail)
    assert main(["replay", str(HINSDALE / "traj_alt_002-0"), str(HINSDALE / "baseline1"),
                 "--out", str(replayed), "--workers", "1", "--quiet"]) == 0
    assert "traj_alt_002-0" in capsys.readouterr().out


@pytest.mark.cli
def test_a_saved_trial_is_computed_again_when_its_files_change(tmp_path, capsys):
    data = tmp_path / "data"
    data.mkdir()
    for f in HINSDALE.glob("baseline1*"):
        shutil.copy(f, data)
    out = tmp_path / "out"
    args = ["replay", "baseline1", "--data", str(data), "--out", str(out), "--workers", "1",
            "--quiet"]
    assert main(args) == 0
    before = json.loads((out / "summary.json").read_text())["trials"]["baseline1"]
    imu = data / "baseline1_imu.csv"
    lines = imu.read_text().splitlines()
    imu.write_text("\n".join(lines[:-40]) + "\n")  # the log's last 40 samples gone
    capsys.readouterr()
    assert main(args) == 0
    assert "computing it again" in capsys.readouterr().err
    after = json.loads((out / "summary.json").read_text())["trials"]["baseline1"]
    assert after["samples"] < before["samples"]


@pytest.mark.slow
@pytest.mark.cli
def test_window_and_auto_time_shift(tmp_path):
    assert main(["replay", str(HINSDALE / "traj_alt_002-0"), "--out", str(tmp_path),
                 "--workers", "1", "--quiet", "--window", "5", "15", "--time-shift",
                 "auto"]) == 0
    s = json.loads((tmp_path / "summary.json").read_text())["trials"]["traj_alt_002-0"]
    assert s["window"] == [5.0, 15.0]
    assert -1.0 <= s["time_shift"] <= 1.0
    assert s["samples"] == pytest.approx(10 * 20, abs=3)  # 20 Hz IMU over 10 s


@pytest.mark.cli
@pytest.mark.parametrize("args, message, code", [
    (["nowhere/traj_x"], "the folder '", EXIT_ERROR),  # found when the trial is read
    (["traj_alt_002-0", "--time-shift", "soon"], "--time-shift must be 'auto' or a number", 2),
    (["traj_alt_002-0", "--window", "5", "1"], "--window needs START < END", 2),
    (["traj_alt_002-0", "--format", "csv9"], "unknown trial format 'csv9'", 2),
])
def test_bad_input_is_one_line(tmp_path, capsys, args, message, code):
    assert main(["replay", *args, "--data", str(HINSDALE), "--out", str(tmp_path),
                 "--workers", "1", "--quiet"]) == code
    err = capsys.readouterr().err.strip()
    assert err.startswith("uvms replay: error:") and message in err and "\n" not in err


@pytest.mark.slow
@pytest.mark.cli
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


def _run(capsys, *args):
    status = main(["replay", *args, "--workers", "1", "--quiet"])
    out, err = capsys.readouterr()
    return status, out, err.strip()


@pytest.mark.slow
@pytest.mark.cli
def test_the_sample_trial_replays_with_no_other_argument(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    status, out, err = _run(capsys, "--sample")
    assert status == 0, err
    first = out.splitlines()[0]
    assert first.startswith("sample trial sample_alt_002-0: Kolano et al.'s Hinsdale 2023 "
                            "pool trial traj_alt_002-0")
    assert "MIT licence" in first and "hkolano/UVMS-SysID-with-EAs" in first
    assert "installed with the package in uvms_pin/data/sample/" in first
    doc = json.loads((tmp_path / "replay_results" / "summary.json").read_text())
    sample = doc["trials"]["sample_alt_002-0"]
    assert sample["window"][1] - sample["window"][0] > 5.0  # 5.5 s of joint data
    assert sample["pitch_rmse_deg"] < 2.0 and "mocap_pitch_rmse_deg" in sample


def test_the_sample_files_are_package_data_that_the_wheel_ships():
    """importlib.resources finds them; no exclude pattern of pyproject.toml or .gitignore
    (scikit-build-core applies both to wheel.packages) drops them from the wheel."""
    from uvms_pin.data.packaged import SAMPLE_FILES, sample_trial

    folder = resources.files("uvms_pin.data") / "sample"
    for name in SAMPLE_FILES:
        assert (folder / name).is_file(), name
    assert "MIT License" in (folder / "LICENSE").read_text()
    assert sample_trial() == Path(str(folder)) / "sample_alt_002-0"
    build = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["scikit-build"]
    assert "uvms_pin" in build["wheel"]["packages"]
    rel = [f"uvms_pin/data/sample/{name}" for name in SAMPLE_FILES]
    for pattern in build["wheel"]["exclude"] + build["sdist"]["exclude"]:
        for path in rel:
            assert not fnmatch.fnmatch(path, pattern) and not any(
                fnmatch.fnmatch(part, pattern) for part in Path(path).parts), (path, pattern)
    if shutil.which("git") is None or not (ROOT / ".git").exists():
        pytest.skip("not a git checkout: .gitignore not checked")
    ignored = subprocess.run(["git", "-C", str(ROOT), "check-ignore", *rel],
                             capture_output=True, text=True)
    assert ignored.returncode == 1 and not ignored.stdout, ignored.stdout


@pytest.mark.cli
def test_no_trial_says_how_to_name_one_or_use_the_sample(tmp_path, capsys):
    status, _, err = _run(capsys, "--out", str(tmp_path))
    assert status == EXIT_USAGE and "\n" not in err
    assert err == (
        "uvms replay: error: name a trial: a path prefix such as DIR/traj_alt_002-0, for the "
        "files DIR/traj_alt_002-0_joint_states.csv and DIR/traj_alt_002-0_imu.csv (optional: "
        "DIR/traj_alt_002-0_mocap.csv, DIR/metadata__alt_002-0.yml) in the format "
        "'hinsdale-2023', or a trial name with --data DIR; or use --sample to replay the "
        "sample trial installed with the package")


@pytest.mark.cli
def test_the_sample_goes_alone(tmp_path, capsys):
    status, _, err = _run(capsys, "--sample", "traj_alt_002-0", "--out", str(tmp_path))
    assert status == EXIT_USAGE and "give either --sample or TRIAL..." in err


@pytest.mark.cli
@pytest.mark.parametrize("args, message", [
    (["traj_alt_02-0"], "no trial 'traj_alt_02-0' in the folder '{data}' (no file "
                        "'traj_alt_02-0_joint_states.csv'); the trials there (files "
                        "'*_joint_states.csv'): baseline1, traj_alt_002-0, traj_alt_009-0"),
    (["traj_alt_002"], "trial 'traj_alt_002': no joint-state file "
                       "'traj_alt_002_joint_states.csv' in the folder '{data}'; the files there "
                       "that start with 'traj_alt_002': traj_alt_002-0_imu.csv"),
])
def test_a_wrong_prefix_or_a_missing_file_says_what_is_there(tmp_path, capsys, args, message):
    data = tmp_path / "data"
    data.mkdir()
    for path in HINSDALE.glob("*_joint_states.csv"):
        (data / path.name).write_text("time_secs\n")
    (data / "traj_alt_002-0_imu.csv").write_text("time_secs\n")
    status, _, err = _run(capsys, *args, "--data", str(data), "--out", str(tmp_path / "o"))
    assert status == EXIT_ERROR
    assert err.startswith("uvms replay: error: " + message.format(data=data)), err


def _trial_copy(folder):
    folder.mkdir(exist_ok=True)
    for path in HINSDALE.glob("traj_alt_002-0*"):
        shutil.copy(path, folder / path.name)
    shutil.copy(HINSDALE / "metadata__alt_002-0.yml", folder)
    return folder


@pytest.mark.slow
@pytest.mark.cli
def test_shuffled_imu_rows_replay_as_the_ordered_ones_with_one_warning(replayed, tmp_path,
                                                                      capsys):
    """The audit's case: 392 of 401 IMU rows were dropped, pitch RMSE 0.41 instead of 1.19."""
    data = _trial_copy(tmp_path / "data")
    path = data / "traj_alt_002-0_imu.csv"
    header, *rows = path.read_text().splitlines()
    random.Random(3).shuffle(rows)
    path.write_text("\n".join([header, *rows]) + "\n")
    out = tmp_path / "out"
    status, _, err = _run(capsys, "traj_alt_002-0", "--data", str(data), "--out", str(out))
    assert status == 0, err
    assert len(err.splitlines()) == 1 and "rows were out of time order" in err
    got = json.loads((out / "summary.json").read_text())["trials"]["traj_alt_002-0"]
    want = json.loads((replayed / "summary.json").read_text())["trials"]["traj_alt_002-0"]
    assert got["pitch_rmse_deg"] == pytest.approx(want["pitch_rmse_deg"], abs=1e-9)
    assert got["samples"] == want["samples"]


@pytest.mark.cli
def test_an_outlier_time_stamp_is_refused_before_any_simulation(tmp_path, capsys):
    """The audit's case: one 30,000 s time stamp made a replay run 97 s and write 322 MB."""
    data = _trial_copy(tmp_path / "data")
    path = data / "traj_alt_002-0_joint_states.csv"
    lines = path.read_text().splitlines()
    lines[57] = "30000" + lines[57][lines[57].index(","):]
    path.write_text("\n".join(lines) + "\n")
    start = time.perf_counter()
    status, _, err = _run(capsys, "traj_alt_002-0", "--data", str(data), "--out",
                          str(tmp_path / "out"))
    assert status == EXIT_ERROR and time.perf_counter() - start < 20.0
    assert "row 58: time stamp 'time_secs' = 30000 s" in err and "outlier" in err
    assert not (tmp_path / "out").exists()


@pytest.mark.cli
@pytest.mark.parametrize("text, message", [
    ('suffix = "/../x.csv"', "must be a plain file-name part"),  # was an internal error
    ("a = " + "[" * 3000 + "]" * 3000, "nested too deeply"),       # was an internal error
    ('metadata = "{trial}.yml"', "unknown placeholder '{trial}'"),  # was "case failed"
])
def test_bad_map_files_are_one_line_project_errors(tmp_path, capsys, text, message):
    mapping = tmp_path / "m.toml"
    example = (HINSDALE / "hinsdale-2023.toml").read_text()
    if text.startswith("suffix"):
        example = example.replace('suffix = "_imu.csv"', text)
    else:
        example = example.replace('metadata = "metadata_{code}.yml"', text)
    assert example != (HINSDALE / "hinsdale-2023.toml").read_text()
    mapping.write_text(example)
    status, _, err = _run(capsys, "traj_alt_002-0", "--data", str(HINSDALE), "--map",
                          str(mapping), "--out", str(tmp_path / "o"))
    assert status == EXIT_ERROR and message in err and "\n" not in err, err
