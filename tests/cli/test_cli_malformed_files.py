"""Malformed and unusual inputs on every command that reads a file: one line, exit 1 or 2.

Each input (a description, a trajectory, a trial) is handed to every command that
reads that kind of file, in process (``main``), and a sample of them through a real
``uvms`` process: the answer is exactly one line ``uvms <command>: error: ...`` on
stderr, exit status 1 (the file is wrong) or 2 (the command line is wrong), never a
traceback, an internal error (3) or a crash. The audit's reproductions of issue 27 are
among the inputs (an entity bomb, deep nesting, a xacro payload, a massless link, a
nested URDF inside a trajectory, out-of-range time stamps).
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from test_cli_errors import one_line_error

from uvms_pin.cli import EXIT_ERROR, EXIT_USAGE, main

from helpers import box, joint, link, robot

pytestmark = pytest.mark.cli

DATA = Path(__file__).resolve().parents[1] / "data"
HINSDALE = DATA / "hinsdale"
GOOD_LINK = link("base", box(), mass=10.0)


def _descriptions() -> dict[str, tuple[str, str | bytes]]:
    """name -> (file name, content) of malformed or hostile descriptions."""
    return {
        "empty": ("m.urdf", b""),
        "not xml": ("m.urdf", "this is not a robot"),
        "binary": ("m.urdf", bytes(range(256)) * 4),
        "truncated": ("m.urdf", robot(GOOD_LINK)[:-20]),
        "entity bomb": ("m.urdf", '<?xml version="1.0"?><!DOCTYPE r [<!ENTITY a "aaaa">'
                        '<!ENTITY b "&a;&a;&a;&a;">]><robot name="r">&b;</robot>'),
        "deep nesting": ("m.urdf", '<robot name="r">' + "<a>" * 5000 + "</a>" * 5000
                         + "</robot>"),
        "no link": ("m.urdf", '<robot name="r"></robot>'),
        "nan mass": ("m.urdf", robot(link("base", box(), mass=float("nan")))),
        "negative box": ("m.urdf", robot(link("base", box("-1 1 1"), mass=1.0))),
        "massless moving link": ("m.urdf", robot(GOOD_LINK, link("arm", box("0.1 0.1 0.3"),
                                                                 mass=None),
                                                 joint("j", "base", "arm"))),
        "joint to nowhere": ("m.urdf", robot(GOOD_LINK, joint("j", "base", "ghost"))),
        "two roots": ("m.urdf", robot(GOOD_LINK, link("other", box(), mass=1.0))),
        "mesh outside": ("m.urdf", robot(link("base", '<collision><geometry><mesh filename='
                                              '"/etc/shadow"/></geometry></collision>',
                                              mass=1.0))),
        "xacro payload": ("m.urdf.xacro", '<robot name="r" xmlns:xacro="http://www.ros.org/'
                          'wiki/xacro"><link name="${__import__(\'os\').getcwd()}"/></robot>'),
    }


DESCRIPTIONS = list(_descriptions())


def _command_lines(path: Path, out: Path) -> dict[str, list[str]]:
    """command -> argv reading the description at ``path``."""
    return {
        "info": ["info", str(path)],
        "info --model": ["info", "--model", str(path)],
        "simulate": ["simulate", str(path), "--duration", "0.05", "--quiet", "-o",
                     str(out / "t.npz")],
        "check": ["check", str(path), "--states", "1"],
        "mount": ["mount", str(path), "--on", "paper", "-o", str(out / "mounted.urdf")],
        "mount --on": ["mount", str(DATA / "arm6.urdf"), "--on", str(path), "-o",
                       str(out / "mounted.urdf")],
        "replay --model": ["replay", "traj_alt_002-0", "--data", str(HINSDALE), "--model",
                           str(path), "--out", str(out / "r"), "--workers", "1", "--quiet"],
        "plan --model": ["plan", "--model", str(path), "--quick", "--out", str(out / "p")],
    }


COMMANDS = list(_command_lines(Path("x"), Path("y")))


@pytest.mark.slow
@pytest.mark.parametrize("command", COMMANDS)
@pytest.mark.parametrize("case", DESCRIPTIONS)
def test_a_malformed_description_is_one_line_on_every_command(case, command, tmp_path,
                                                              capsys):
    name, content = _descriptions()[case]
    path = tmp_path / name
    if isinstance(content, bytes):
        path.write_bytes(content)
    else:
        path.write_text(content, encoding="utf-8")
    argv = _command_lines(path, tmp_path)[command]
    if case == "massless moving link" and command.startswith("mount"):
        # mount joins two valid descriptions; the massless body is refused on load
        assert main(argv) == 0
        capsys.readouterr()
        assert main(["info", str(tmp_path / "mounted.urdf")]) == EXIT_ERROR
        assert "mass must be > 0" in one_line_error(capsys, "info")
        return
    status = main(argv)
    assert status in (EXIT_ERROR, EXIT_USAGE), (case, command, status)
    one_line_error(capsys, argv[0])
    assert not (tmp_path / "t.npz").exists() and not (tmp_path / "mounted.urdf").exists()


@pytest.mark.parametrize("command", ["info", "simulate", "check"])
@pytest.mark.parametrize("where", ["missing", "a folder", "a symlink loop"])
def test_a_path_that_is_no_file_is_a_usage_error(command, where, tmp_path, capsys):
    path = tmp_path / "model.urdf"
    if where == "a folder":
        path.mkdir()
    elif where == "a symlink loop":
        path.symlink_to(tmp_path / "model.urdf")
    argv = _command_lines(path, tmp_path)[command]
    assert main(argv) == EXIT_USAGE
    one_line_error(capsys, command)


def _trajectories(tmp_path: Path) -> dict[str, Path]:
    """Malformed trajectory files."""
    files = {}
    for name, content in {"empty": b"", "garbage": b"PK\x03\x04" + bytes(200),
                          "text": b"t,q\n0,1\n"}.items():
        files[name] = tmp_path / f"{name}.npz"
        files[name].write_bytes(content)
    files["no fields"] = tmp_path / "fields.npz"
    np.savez(files["no fields"], x=np.zeros(3))
    deep = '<robot name="r">' + "<a>" * 200_000 + "</a>" * 200_000 + "</robot>"
    files["nested urdf"] = tmp_path / "nested.npz"
    np.savez(files["nested urdf"], t=np.zeros(2), q=np.zeros((2, 7)), v=np.zeros((2, 6)),
             urdf_text=np.array(deep))
    return files


@pytest.mark.parametrize("command", ["export-html", "actuation"])
@pytest.mark.parametrize("case", ["empty", "garbage", "text", "no fields", "nested urdf"])
def test_a_malformed_trajectory_is_one_line(case, command, tmp_path, capsys):
    path = _trajectories(tmp_path)[case]
    argv = [command, str(path)] + (["-o", str(tmp_path / "out.html")]
                                   if command == "export-html" else [])
    assert main(argv) in (EXIT_ERROR, EXIT_USAGE)
    one_line_error(capsys, command)
    assert not (tmp_path / "out.html").exists()


def _trial(tmp_path: Path, imu_rows: list[str]) -> Path:
    """A copy of the vendored trial traj_alt_002-0 with its IMU rows replaced."""
    folder = tmp_path / "trial"
    folder.mkdir()
    for source in HINSDALE.glob("*traj_alt_002-0*"):
        (folder / source.name).write_bytes(source.read_bytes())
    imu = folder / "traj_alt_002-0_imu.csv"
    header = imu.read_text().splitlines()[0]
    imu.write_text("\n".join([header, *imu_rows]) + "\n")
    return folder


@pytest.mark.parametrize("case", ["empty", "junk", "underscore time", "outlier time"])
def test_a_malformed_trial_is_one_line(case, tmp_path, capsys):
    source = (HINSDALE / "traj_alt_002-0_imu.csv").read_text().splitlines()
    rows = source[1:]
    if case == "empty":
        rows = []
    elif case == "junk":
        rows = ["\x00\x01junk" for _ in rows[:5]]
    elif case == "underscore time":
        first = rows[0].split(",")
        first[0] = "1_0"
        rows = [",".join(first), *rows[1:]]
    else:  # one time stamp far beyond the others (the audit's 30,000 s)
        last = rows[-1].split(",")
        last[0] = "30000"
        rows = [*rows[:-1], ",".join(last)]
    folder = _trial(tmp_path, rows)
    status = main(["replay", "traj_alt_002-0", "--data", str(folder), "--out",
                   str(tmp_path / "r"), "--workers", "1", "--quiet"])
    assert status == EXIT_ERROR
    one_line_error(capsys, "replay")


@pytest.mark.slow
@pytest.mark.parametrize("case", ["entity bomb", "deep nesting", "xacro payload",
                                  "massless moving link"])
def test_a_real_process_answers_in_one_line(case, tmp_path):
    name, content = _descriptions()[case]
    path = tmp_path / name
    path.write_text(content, encoding="utf-8")
    env = {**os.environ, "TMPDIR": str(tmp_path)}
    result = subprocess.run([sys.executable, "-m", "uvms_pin.cli", "info", str(path)],
                            capture_output=True, text=True, timeout=120, env=env)
    assert result.returncode == EXIT_ERROR, result.stderr
    assert "Traceback" not in result.stderr
    assert len(result.stderr.strip().splitlines()) == 1, result.stderr
    assert not list(tmp_path.glob("uvms-crash-*")), "an internal error was reported"
