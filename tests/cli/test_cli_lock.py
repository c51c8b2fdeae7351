"""``--lock JOINT`` on every command that builds a model from a description (issue 33).

``info``, ``check``, ``simulate``, ``plan``, ``replay`` and ``identify`` take it
(``uvms_pin.cli.description``); ``export-html`` rebuilds the model of a trajectory file with
the locks it records, and every other command says in its help why it has no ``--lock``.
The file's own locks (``lower == upper``) apply in every case; ``info`` says why each joint
is locked; ``plan`` and ``replay`` record the locks in ``summary.json``, and a replay resumed
with other locks computes its trials again.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import pytest

from uvms_pin.cli import EXIT_ERROR, build_parser, main
from uvms_pin.cli.app import COMMANDS as COMMAND_MODULES
from uvms_pin.readers.implied_locks import LIMIT_LOCK_REASON
from uvms_pin.readers.locking import REASON_ASKED, REASON_DEFAULT

from helpers import box, joint, link, robot

pytestmark = pytest.mark.cli

TEXT = robot(
    link("vehicle", box("0.6 0.4 0.3"), mass=40.0),
    link("imu", mass=0.05),
    joint("imu_joint", "vehicle", "imu", xyz="0.1 0 0.1", limits="0 0"),
    link("arm", box("0.1 0.1 0.3"), mass=2.0),
    joint("arm_joint", "vehicle", "arm", xyz="0.3 0 -0.1", axis="0 1 0"),
    link("jaw", box("0.05 0.05 0.1"), mass=0.2),
    joint("claw", "arm", "jaw", xyz="0 0 0.3", axis="1 0 0", limits="-0.5 0.5"))
"""A sensor the file locks (lower == upper) with mass and no collision, an arm, a claw."""

COMMANDS = ("info", "check", "simulate", "plan", "replay", "identify")
"""The commands that build a model from a user's description."""

HINSDALE = Path(__file__).resolve().parents[1] / "data" / "hinsdale"


@pytest.fixture
def path(write_urdf):
    return write_urdf(TEXT)


def _parsers() -> dict[str, argparse.ArgumentParser]:
    (sub,) = [a for a in build_parser()._actions if isinstance(a, argparse._SubParsersAction)]
    return dict(sub.choices)


def test_every_model_command_has_the_lock_option():
    parsers = _parsers()
    for command in COMMANDS:
        actions = {s: a for a in parsers[command]._actions for s in a.option_strings}
        assert isinstance(actions["--lock"], argparse._AppendAction), command
        assert actions["--lock"].metavar == "JOINT"
        assert actions["--lock"].help.startswith("lock JOINT at 0 clipped into its limits")


def test_every_other_command_says_why_it_has_no_lock_option():
    parsers = _parsers()
    assert len(parsers) == len(COMMAND_MODULES)
    for name, parser in parsers.items():
        if name not in COMMANDS:
            options = {s for a in parser._actions for s in a.option_strings}
            assert "--lock" not in options, name
            assert "No --lock: " in (parser.description or ""), name


def _info(path, capsys, *options: str) -> str:
    assert main(["info", str(path), *options]) == 0
    return capsys.readouterr().out


def test_info_says_why_each_joint_is_locked(path, capsys):
    out = _info(path, capsys)
    assert f"locked     {REASON_DEFAULT}: claw at 0\n" in out
    assert f"locked     {LIMIT_LOCK_REASON}: imu_joint at 0\n" in out
    assert "nq = 8, nv = 7" in out
    assert ("mass only, no buoyancy or added mass (no collision geometry, as in Gazebo): imu"
            in out)


def test_lock_adds_to_the_file_locks_and_replaces_the_default(path, capsys):
    out = _info(path, capsys, "--lock", "arm_joint")
    assert f"locked     {REASON_ASKED}: arm_joint at 0\n" in out
    assert f"locked     {LIMIT_LOCK_REASON}: imu_joint at 0\n" in out
    assert "claw at" not in out and "nq = 8, nv = 7" in out  # the claw moves now
    out = _info(path, capsys, "--lock", "arm_joint", "--lock", "claw")
    assert f"locked     {REASON_ASKED}: arm_joint at 0, claw at 0\n" in out
    assert "nq = 7, nv = 6" in out
    out = _info(path, capsys, "--keep-claw")
    assert f"locked     {LIMIT_LOCK_REASON}: imu_joint at 0\n" in out and "nv = 8" in out


@pytest.mark.parametrize("command", COMMANDS)
def test_an_unknown_joint_is_a_one_line_error_naming_it(path, capsys, tmp_path, command):
    extra = {"check": [str(path), "--states", "1"],
             "simulate": [str(path), "--duration", "0.05", "--quiet", "-o",
                          str(tmp_path / "t.npz")],
             "plan": ["--model", str(path), "--quick", "--no-mpc", "--no-html", "--quiet",
                      "--out", str(tmp_path / "plan")],
             "replay": ["baseline1", "--data", str(HINSDALE), "--model", str(path),
                        "--workers", "1", "--quiet", "--out", str(tmp_path / "replay")],
             "identify": ["baseline1", "--data", str(HINSDALE), "--model", str(path),
                          "--quiet", "--out", str(tmp_path / "identify")]}
    code = main([command, *extra.get(command, [str(path)]), "--lock", "nope"])
    err = capsys.readouterr().err.strip()
    assert code == EXIT_ERROR
    assert len(err.splitlines()) == 1 and "joint 'nope'" in err and "cannot lock it" in err
    assert err.startswith(f"uvms {command}: error: file '{path}'")
    assert not (tmp_path / "replay" / "cases").exists()  # refused before any trial ran


def test_simulate_records_the_locks_and_export_rebuilds_them(path, tmp_path, capsys):
    from uvms_pin.sim import Trajectory, model_for_trajectory

    out = tmp_path / "t.npz"
    assert main(["simulate", str(path), "--lock", "arm_joint", "--duration", "0.05",
                 "--quiet", "-o", str(out)]) == 0
    trajectory = Trajectory.load(out)
    assert trajectory.meta["locked_joints"] == {"arm_joint": 0.0, "imu_joint": 0.0}
    uvms = model_for_trajectory(trajectory)
    assert tuple(uvms.joint_names) == ("claw",)
    assert main(["export-html", str(out), "-o", str(tmp_path / "t.html")]) == 0
    capsys.readouterr()


def test_check_compares_the_locked_model(path, capsys):
    assert main(["check", str(path), "--lock", "claw", "--lock", "arm_joint",
                 "--states", "2"]) == 0
    table = capsys.readouterr().out
    assert "arm_joint" not in table and "claw" not in table
    assert main(["check", str(path), "--states", "2"]) == 0
    assert "arm_joint" in capsys.readouterr().out


@pytest.mark.slow
def test_plan_locks_the_joint_and_records_it(tmp_path, capsys):
    pytest.importorskip("crocoddyl")
    out = tmp_path / "plan"
    assert main(["plan", "--quick", "--no-mpc", "--no-html", "--quiet", "--out", str(out),
                 "--lock", "alpha_axis_e"]) == 0
    assert "  locked joints: alpha_axis_e at 0\n" in capsys.readouterr().out
    summary = json.loads((out / "summary.json").read_text())
    assert summary["config"]["locked_joints"] == ["alpha_axis_e"]
    assert summary["locked_joints"] == {"alpha_axis_e": 0.0}
    assert summary["joint_names"] == ["alpha_axis_d", "alpha_axis_c", "alpha_axis_b"]
    assert len(summary["plan"]["final_joints_rad"]) == 3  # the joints, not a velocity
    assert summary["plan"]["final_tip_error_m"] < 1e-3  # the three others reach it
    assert ("Joints alpha_axis_d, alpha_axis_c, alpha_axis_b; locked: alpha_axis_e at 0 "
            "(asked: alpha_axis_e; the file's own locks apply too).") in (
                out / "report.md").read_text()
    from uvms_pin.sim import Trajectory

    replay = Trajectory.load(out / "plan_replay.npz")  # export-html rebuilds these locks
    assert replay.meta["locked_joints"] == {"alpha_axis_e": 0.0}
    assert replay.joint_names == ("alpha_axis_d", "alpha_axis_c", "alpha_axis_b")


def _replay(out: Path, *lock: str) -> int:
    options = [x for name in lock for x in ("--lock", name)]
    return main(["replay", "baseline1", "--data", str(HINSDALE), "--out", str(out),
                 "--workers", "1", "--quiet", *options])


@pytest.mark.slow
def test_replay_locks_the_joint_and_a_resume_with_other_locks_recomputes(tmp_path, capsys):
    from uvms_pin.sim import Trajectory

    out = tmp_path / "replay"
    assert _replay(out, "alpha_axis_b") == 0
    assert "\nlocked joints: alpha_axis_b at 0\n" in capsys.readouterr().out
    summary = json.loads((out / "summary.json").read_text())
    assert summary["config"]["locked_joints"] == ["alpha_axis_b"]
    assert summary["locked_joints"] == {"alpha_axis_b": 0.0}
    assert "Locked joints: alpha_axis_b at 0 (asked: alpha_axis_b;" in (
        out / "report.md").read_text()
    case = Trajectory.load(out / "cases" / "baseline1.npz")
    assert case.joint_names == ("alpha_axis_e", "alpha_axis_d", "alpha_axis_c")
    assert case.meta["locked_joints"] == {"alpha_axis_b": 0.0}
    locked_pitch = summary["trials"]["baseline1"]["pitch_rmse_deg"]

    assert _replay(out, "alpha_axis_b") == 0  # the same locks: resumed, nothing recomputed
    assert "computing it again" not in capsys.readouterr().err

    assert _replay(out) == 0  # the default locks: the saved trial is not reused
    captured = capsys.readouterr()
    assert ("case file '" + str(out / "cases" / "baseline1.npz") + "': made with other "
            'parameters (config.locked_joints: ["alpha_axis_b"] then, null now); computing it '
            "again") in captured.err
    assert "locked joints" not in captured.out
    summary = json.loads((out / "summary.json").read_text())
    assert summary["config"]["locked_joints"] is None and summary["locked_joints"] == {}
    assert Trajectory.load(out / "cases" / "baseline1.npz").joint_names[-1] == "alpha_axis_b"
    assert summary["trials"]["baseline1"]["pitch_rmse_deg"] != locked_pitch
