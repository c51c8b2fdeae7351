"""``--lock JOINT`` on every command that builds a model from a description (issue 33).

``info``, ``check`` and ``simulate`` take it (``uvms_pin.cli.description``); ``export-html``
rebuilds the model of a trajectory file with the locks it records. The file's own locks
(``lower == upper``) apply in every case; ``info`` says why each joint is locked.
"""

from __future__ import annotations

import argparse

import pytest

from uvms_pin.cli import EXIT_ERROR, build_parser, main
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

COMMANDS = ("info", "check", "simulate")


@pytest.fixture
def path(write_urdf):
    return write_urdf(TEXT)


def test_every_model_command_has_the_lock_option():
    (sub,) = [a for a in build_parser()._actions if isinstance(a, argparse._SubParsersAction)]
    for command in COMMANDS:
        actions = {s: a for a in sub.choices[command]._actions for s in a.option_strings}
        assert isinstance(actions["--lock"], argparse._AppendAction), command
        assert actions["--lock"].metavar == "JOINT"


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
    extra = {"check": ["--states", "1"],
             "simulate": ["--duration", "0.05", "--quiet", "-o", str(tmp_path / "t.npz")]}
    code = main([command, str(path), "--lock", "nope", *extra.get(command, [])])
    err = capsys.readouterr().err.strip()
    assert code == EXIT_ERROR
    assert len(err.splitlines()) == 1 and "joint 'nope'" in err and "cannot lock it" in err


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
