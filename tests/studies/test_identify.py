"""`uvms identify` on the vendored Hinsdale subset: files, the round trip through
identified.urdf and `uvms replay`, resume, bad input."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest

from uvms_pin import UVMS
from uvms_pin.cli import EXIT_USAGE, main

pytestmark = [pytest.mark.slow, pytest.mark.xdist_group("identify")]

ROOT = Path(__file__).resolve().parents[2]
HINSDALE = ROOT / "tests" / "data" / "hinsdale"
PARAMS = "cob_z,com_x,volume,quadratic_damping_pitch,imu_pitch,clock_shift"


@pytest.fixture(scope="module")
def identified(tmp_path_factory):
    out = tmp_path_factory.mktemp("identify")
    status = main(["identify", "traj_alt_002-0", "traj_alt_009-0", "--data", str(HINSDALE),
                   "--params", PARAMS, "--folds", "2", "--validate", "baseline1",
                   "--out", str(out), "--quiet", "--max-evaluations", "12"])
    assert status == 0
    return out


def test_writes_the_files_with_every_parameter(identified):
    for name in ("identified.urdf", "summary.json", "report.md", "parameters.png",
                 "traj_alt_002-0.png", "traj_alt_009-0.png", "baseline1.png"):
        assert (identified / name).stat().st_size > 500, name
    doc = json.loads((identified / "summary.json").read_text())
    tried = [n for n, p in doc["parameters"].items() if p["fitted"] or p["held_at_prior"]]
    assert tried == PARAMS.split(",")
    for p in doc["parameters"].values():
        if p["held_at_prior"]:  # undetermined by two trials: reported, held at the prior
            assert p["value"] == p["prior"] and p["std"] is None and not p["determined"]
    for name, p in doc["parameters"].items():
        assert set(p) >= {"value", "std", "unit", "prior", "determined"}
        assert (p["std"] is not None) == p["determined"], name
        assert p["lower"] <= p["value"] <= p["upper"], name
    for part in ("train", "validation", "cross_validation"):
        table = doc[part]
        assert set(table["trials"]) and "mean_pitch_rmse_deg" in table
        for t in table["trials"].values():
            assert t["pitch_rmse_deg"] >= 0.0 and t["roll_rmse_deg"] >= 0.0
    assert doc["train"]["mean_pitch_rmse_deg"] < doc["train"]["mean_prior_pitch_rmse_deg"]
    assert {"iterations", "cost", "wall_s", "evaluations"} <= set(doc["fit"])
    assert "| traj_alt_002-0 |" in (identified / "report.md").read_text()


def test_identified_urdf_loads_and_replays_the_fits_numbers(identified, tmp_path):
    doc = json.loads((identified / "summary.json").read_text())
    uvms = UVMS.from_urdf(identified / "identified.urdf")
    assert uvms.measurement.clock_shift == pytest.approx(doc["parameters"]["clock_shift"]["value"])
    out = tmp_path / "replay"
    assert main(["replay", "traj_alt_002-0", "traj_alt_009-0", "--data", str(HINSDALE),
                 "--model", str(identified / "identified.urdf"), "--out", str(out),
                 "--workers", "1", "--quiet"]) == 0
    replayed = json.loads((out / "summary.json").read_text())["trials"]
    for name, t in doc["train"]["trials"].items():
        assert replayed[name]["pitch_rmse_deg"] == pytest.approx(t["pitch_rmse_deg"], abs=1e-9)
        assert replayed[name]["roll_rmse_deg"] == pytest.approx(t["roll_rmse_deg"], abs=1e-9)


def test_the_mocap_rows_join_the_fit(tmp_path):
    out = tmp_path / "out"
    assert main(["identify", "traj_alt_002-0", "--data", str(HINSDALE), "--params", "cob_z",
                 "--mocap-weight", "1", "--out", str(out), "--quiet"]) == 0
    alone = tmp_path / "alone"
    assert main(["identify", "traj_alt_002-0", "--data", str(HINSDALE), "--params", "cob_z",
                 "--out", str(alone), "--quiet"]) == 0
    with_mocap = json.loads((out / "summary.json").read_text())
    imu_only = json.loads((alone / "summary.json").read_text())
    assert with_mocap["fit"]["residuals"] > imu_only["fit"]["residuals"]
    assert with_mocap["parameters"]["cob_z"]["value"] != imu_only["parameters"]["cob_z"]["value"]


def test_resumes_without_fitting_again(identified, monkeypatch, capsys):
    import uvms_pin.identify.run as run

    def refuse(*args, **kwargs):
        raise AssertionError("a saved fit was computed again")

    monkeypatch.setattr(run, "fit", refuse)
    copy = identified.parent / "resume"
    shutil.copytree(identified, copy)
    assert main(["identify", "traj_alt_002-0", "traj_alt_009-0", "--data", str(HINSDALE),
                 "--params", PARAMS, "--folds", "2", "--validate", "baseline1",
                 "--out", str(copy), "--quiet", "--max-evaluations", "12"]) == 0


def _short_trial(tmp_path: Path) -> Path:
    data = tmp_path / "data"
    data.mkdir()
    for f in HINSDALE.glob("traj_alt_002-0*"):
        lines = f.read_text().splitlines()
        (data / f.name).write_text("\n".join(lines[:12]) + "\n")
    shutil.copy(HINSDALE / "metadata__alt_002-0.yml", data)
    return data


def _infinite_trial(tmp_path: Path) -> Path:
    """An IMU cell 'inf' (an empty or 'nan' cell drops its row, counted, as in the replay)."""
    data = tmp_path / "data"
    shutil.copytree(HINSDALE, data)
    imu = data / "traj_alt_002-0_imu.csv"
    lines = imu.read_text().splitlines()
    cells = lines[40].split(",")
    cells[2] = "inf"
    lines[40] = ",".join(cells)
    imu.write_text("\n".join(lines) + "\n")
    return data


@pytest.mark.parametrize("extra, message", [
    (["--params", "cob_q"], "unknown parameter 'cob_q'"),
    (["--bounds", "cob_z=0.1:0.2"], "excludes the prior"),
    (["--folds", "5"], "--folds 5"),
])
def test_bad_input_is_one_line_exit_2_and_writes_nothing(tmp_path, capsys, extra, message):
    out = tmp_path / "out"
    status = main(["identify", "traj_alt_002-0", "traj_alt_009-0", "--data", str(HINSDALE),
                   "--out", str(out), "--quiet", *extra])
    err = capsys.readouterr().err.strip()
    assert status == EXIT_USAGE, err
    assert message in err and len(err.splitlines()) == 1, err
    assert not out.exists()


def test_a_parameter_the_model_does_not_have_is_one_line_exit_2(tmp_path, capsys):
    """The rov2 demo vehicle's arm has no link 'alpha_wrist_link'."""
    demo = ROOT / "tests" / "data" / "identify"
    out = tmp_path / "out"
    status = main(["identify", "rov2_demo-0", "--data", str(demo), "--model",
                   str(demo / "rov2.urdf"), "--map", str(demo / "rov2_logs.toml"),
                   "--params", "drag_alpha_wrist_link", "--out", str(out), "--quiet"])
    message = "unknown parameter 'drag_alpha_wrist_link' for this model; it offers: cob_x"
    err = capsys.readouterr().err.strip()
    assert status == EXIT_USAGE, err
    assert message in err and len(err.splitlines()) == 1, err
    assert not out.exists()


@pytest.mark.parametrize("make, message", [(_short_trial, "too short"),
                                           (_infinite_trial, "is infinite")])
def test_bad_trials_are_one_line_exit_2(tmp_path, capsys, make, message):
    data = make(tmp_path)
    out = tmp_path / "out"
    status = main(["identify", "traj_alt_002-0", "--data", str(data), "--out", str(out),
                   "--quiet", "--params", "cob_z"])
    err = capsys.readouterr().err.strip()
    assert status == EXIT_USAGE, err
    assert message in err and len(err.splitlines()) == 1, err
    assert not out.exists()


DEMO = ROOT / "tests" / "data" / "identify"


def _demo(out: Path, *extra: str) -> int:
    return main(["identify", "rov2_demo-0", "--data", str(DEMO), "--model",
                 str(DEMO / "rov2.urdf"), "--map", str(DEMO / "rov2_logs.toml"),
                 "--out", str(out), "--quiet", *extra])


def _replayed_pitch(out: Path, tmp_path: Path, *extra: str) -> float:
    replay = tmp_path / "replay"
    assert main(["replay", "rov2_demo-0", "--data", str(DEMO), "--model",
                 str(out / "identified.urdf"), "--map", str(DEMO / "rov2_logs.toml"),
                 "--out", str(replay), "--workers", "1", "--quiet", *extra]) == 0
    doc = json.loads((replay / "summary.json").read_text())
    return doc["trials"]["rov2_demo-0"]["pitch_rmse_deg"]


def test_a_given_time_shift_is_written_and_replayed(tmp_path):
    out = tmp_path / "out"
    assert _demo(out, "--params", "cob_z", "--time-shift", "0.1") == 0
    doc = json.loads((out / "summary.json").read_text())
    assert doc["parameters"]["clock_shift"]["value"] == 0.1
    assert UVMS.from_urdf(out / "identified.urdf").measurement.clock_shift == 0.1
    pitch = doc["train"]["trials"]["rov2_demo-0"]["pitch_rmse_deg"]
    assert _replayed_pitch(out, tmp_path) == pytest.approx(pitch, abs=1e-9)


def test_measurement_parameters_alone_are_fitted(tmp_path):
    out = tmp_path / "out"
    assert _demo(out, "--params", "clock_shift,imu_roll") == 0
    doc = json.loads((out / "summary.json").read_text())
    assert doc["parameters"]["clock_shift"]["fitted"]
    pitch = doc["train"]["trials"]["rov2_demo-0"]["pitch_rmse_deg"]
    assert _replayed_pitch(out, tmp_path) == pytest.approx(pitch, abs=1e-9)


def test_a_parameter_the_trials_do_not_determine_is_held_at_its_prior(tmp_path):
    out = tmp_path / "out"
    assert _demo(out, "--params", "added_inertia_yaw") == 0  # the arm swings in pitch only
    p = json.loads((out / "summary.json").read_text())["parameters"]["added_inertia_yaw"]
    assert p["held_at_prior"] and not p["determined"] and p["value"] == p["prior"]
    assert p["std"] is None


@pytest.mark.parametrize("extra, message", [
    (["--params", ""], "name at least one parameter"),
    (["--prior-weight", "-5"], "need a finite number >= 0"),
    (["--prior-weight", "inf"], "need a finite number >= 0"),
    (["--validate", "rov2_demo-0"], "given twice"),
    (["--bounds", "clock_shift=-40:40"], "narrow it with --bounds clock_shift"),
])
def test_bad_options_are_one_line_exit_2(tmp_path, capsys, extra, message):
    out = tmp_path / "out"
    status = _demo(out, *extra)
    err = capsys.readouterr().err.strip()
    assert status == EXIT_USAGE, err
    assert message in err and len(err.splitlines()) == 1, err
    assert not out.exists()


def test_the_folds_run_on_a_dask_cluster_as_in_this_process(tmp_path):
    args = ["identify", "rov2_demo-0", "rov2_demo-1", "--data", str(DEMO), "--model",
            str(DEMO / "rov2.urdf"), "--map", str(DEMO / "rov2_logs.toml"), "--params",
            "cob_z,added_inertia_pitch", "--folds", "2", "--quiet"]
    assert main([*args, "--out", str(tmp_path / "here")]) == 0
    assert main([*args, "--out", str(tmp_path / "dask"), "--dask", "local"]) == 0
    here = json.loads((tmp_path / "here" / "summary.json").read_text())["cross_validation"]
    there = json.loads((tmp_path / "dask" / "summary.json").read_text())["cross_validation"]
    assert here["folds"] == there["folds"] and here["trials"] == there["trials"]
