"""How a ``uvms`` command ends (issue 27): --version, exit codes, --debug, the crash file,
each warning once, bugs in sweep cases kept apart from bad input, info's column widths,
and a current too fast named as such."""

from __future__ import annotations

import importlib
import os
import re
import stat
import tempfile
import warnings
from pathlib import Path

import pytest
import trimesh

from hydrodynamics import Fluid, HydrodynamicsError
from uvms_pin import UVMS, cli
from uvms_pin.cli import EXIT_ERROR, EXIT_INTERNAL, EXIT_USAGE, main
from uvms_pin.cli import info as cli_info
from uvms_pin.errors import HydroModelWarning, SimulationError

from helpers import box, joint, link, robot

pytestmark = pytest.mark.cli

HINSDALE = Path(__file__).resolve().parents[1] / "data" / "hinsdale"

# a UUV Simulator block on a link whose center of mass is off its origin: one
# HydroModelWarning per reading of the file
WARNING_URDF = (
    '<?xml version="1.0"?>\n<robot name="test"><link name="body"><inertial><origin '
    'xyz="0.1 0 0"/><mass value="5.0"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" '
    'iyz="0" izz="0.01"/></inertial><collision><geometry><box size="0.4 0.3 0.2"/></geometry>'
    '</collision></link><gazebo><plugin name="uuv_plugin" '
    'filename="libuuv_underwater_object_ros_plugin.so"><link name="body"><hydrodynamic_model>'
    "<type>fossen</type><linear_damping>-1 -1 -1 -1 -1 -1</linear_damping></hydrodynamic_model>"
    "</link></plugin></gazebo></robot>\n")


def one_error_line(err: str, command: str) -> str:
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(f"uvms {command}: error: "), err
    assert "Traceback" not in err
    return lines[0]


# ------------------------------------------------------------------ --version
def test_version_is_the_installed_distributions(capsys):
    from importlib.metadata import version

    assert main(["--version"]) == 0
    assert capsys.readouterr().out == f"uvms (uvms-pin) {version('uvms-pin')}\n"


def test_version_of_a_source_tree_without_metadata_says_so(monkeypatch, capsys):
    import importlib.metadata as metadata

    def missing(name):
        raise metadata.PackageNotFoundError(name)

    monkeypatch.setattr(metadata, "version", missing)
    assert main(["--version"]) == 0
    assert "version unknown: no installed distribution metadata" in capsys.readouterr().out


# ------------------------------------------------------------------ exit codes
def test_exit_codes_are_distinct():
    assert (cli.EXIT_OK, EXIT_ERROR, EXIT_USAGE, EXIT_INTERNAL) == (0, 1, 2, 3)
    for code in ("0", "1", "2", "3", "130"):
        assert f"* {code} " in cli.__doc__


def test_runtime_error_is_exit_1_and_usage_error_exit_2(tmp_path, capsys):
    bad = tmp_path / "bad.urdf"
    bad.write_text("<robot name='x'><link name='a'></robot>")  # malformed XML: content
    assert main(["info", str(bad)]) == EXIT_ERROR
    assert "malformed XML" in one_error_line(capsys.readouterr().err, "info")
    assert main(["info", str(tmp_path / "missing.urdf")]) == EXIT_USAGE  # an argument
    one_error_line(capsys.readouterr().err, "info")
    good = tmp_path / "good.urdf"
    good.write_text(robot(link("base", box(), mass=30.0)))
    assert main(["info", "--trim", str(good)]) == EXIT_USAGE  # options that do not fit
    one_error_line(capsys.readouterr().err, "info")


def test_debug_prints_the_traceback_after_the_line(tmp_path, capsys):
    bad = tmp_path / "bad.urdf"
    bad.write_text("<robot name='x'><link name='a'></robot>")
    assert main(["--debug", "info", str(bad)]) == EXIT_ERROR
    err = capsys.readouterr().err
    assert err.startswith("uvms info: error: ") and "Traceback (most recent call last)" in err
    assert main(["info", str(bad)]) == EXIT_ERROR
    assert "Traceback" not in capsys.readouterr().err


# ------------------------------------------------------------------ crash file
def _crash(monkeypatch, tmp_path, capsys) -> Path:
    def broken(args):
        raise ZeroDivisionError("a bug")

    monkeypatch.setattr(cli_info, "cmd_info", broken)
    monkeypatch.setattr(tempfile, "tempdir", str(tmp_path))
    assert main(["info"]) == EXIT_INTERNAL
    match = re.search(r"the traceback is in (\S+)$", capsys.readouterr().err.strip())
    assert match
    return Path(match.group(1))


def test_crash_file_is_new_private_and_random(monkeypatch, tmp_path, capsys):
    first, second = _crash(monkeypatch, tmp_path, capsys), _crash(monkeypatch, tmp_path, capsys)
    assert first != second and first.parent == tmp_path
    for crash in (first, second):
        assert crash.name.startswith("uvms-crash-")
        assert stat.S_IMODE(crash.stat().st_mode) == 0o600
        assert "ZeroDivisionError: a bug" in crash.read_text()


def test_crash_file_never_follows_a_planted_symlink(monkeypatch, tmp_path, capsys):
    victim = tmp_path / "victim.txt"
    victim.write_text("precious\n")
    planted = tmp_path / "uvms-crash-planted.txt"
    planted.symlink_to(victim)
    names = iter(["planted", "fresh"])  # the attacker's guess is the first name tried
    monkeypatch.setattr(tempfile, "_get_candidate_names", lambda: names)
    crash = _crash(monkeypatch, tmp_path, capsys)
    assert victim.read_text() == "precious\n" and planted.is_symlink()
    assert crash == tmp_path / "uvms-crash-fresh.txt" and not crash.is_symlink()
    assert stat.S_IMODE(os.lstat(crash).st_mode) == 0o600


# ------------------------------------------------------------------ warnings once
@pytest.mark.parametrize("command", ["info", "simulate", "check"])
def test_each_warning_is_printed_once_per_command(command, tmp_path, capsys):
    path = tmp_path / "warn.urdf"
    path.write_text(WARNING_URDF)
    extra = {"simulate": ["--duration", "0.02", "-o", str(tmp_path / "t.npz"), "--quiet"],
             "check": ["--states", "1"]}.get(command, [])
    assert main([command, str(path), *extra]) in (0, 1)
    err = capsys.readouterr().err
    assert err.count("uvms: warning: ") == 1, err
    assert "r_G x f" in err


def test_each_warning_once_per_from_urdf(tmp_path):
    path = tmp_path / "warn.urdf"
    path.write_text(WARNING_URDF)
    with warnings.catch_warnings(record=True) as seen:
        warnings.simplefilter("always")
        UVMS.from_urdf(path)
    assert [issubclass(w.category, HydroModelWarning) for w in seen] == [True]


# ------------------------------------------------------------------ bugs in sweep cases
def _bug(*args, **kwargs):
    raise ZeroDivisionError("a bug in a case")


def _bad_input(*args, **kwargs):
    raise SimulationError("a diverging case")


@pytest.fixture(params=["replay", "paper"])
def case_command(request, tmp_path):
    """(argv, module, function to break) of a command that runs cases through a sweep."""
    if request.param == "replay":
        module = importlib.import_module("uvms_pin.studies.replay.trial")
        argv = ["replay", "baseline1", "--data", str(HINSDALE), "--workers", "1"]
        target = "simulate_trial"
    else:
        module = importlib.import_module("uvms_pin.studies.volume_ratio.cases")
        argv = ["paper", "--variants", "trimmed", "--no-critical", "--no-sensitivity",
                "--no-html", "--duration", "0.1", "--workers", "1"]
        target = "build_case_model"
    return request.param, [*argv, "--out", str(tmp_path / "out"), "--quiet"], module, target


def test_a_bug_in_a_case_is_an_internal_error_with_a_crash_file(case_command, monkeypatch,
                                                                tmp_path, capsys):
    command, argv, module, target = case_command
    monkeypatch.setattr(module, target, _bug)
    monkeypatch.setattr(tempfile, "tempdir", str(tmp_path))
    assert main(argv) == EXIT_INTERNAL
    err = capsys.readouterr().err.strip()
    assert err.startswith(f"uvms {command}: internal error (a bug") and "\n" not in err
    assert "ZeroDivisionError: a bug in a case" in err
    crash = Path(re.search(r"the traceback is in (\S+)$", err).group(1))
    assert "in _bug" in crash.read_text()


def test_a_project_error_in_a_case_is_bad_input(case_command, monkeypatch, tmp_path, capsys):
    command, argv, module, target = case_command
    monkeypatch.setattr(module, target, _bad_input)
    monkeypatch.setattr(tempfile, "tempdir", str(tmp_path))
    assert main(argv) == EXIT_ERROR
    assert "a diverging case" in one_error_line(capsys.readouterr().err, command)
    assert not list(tmp_path.glob("uvms-crash-*"))


# ------------------------------------------------------------------ info's columns
def test_info_columns_are_two_spaces_apart_for_long_names(tmp_path, capsys):
    long_link, long_joint = "a_link_with_a_very_long_descriptive_name", "joint_" + "x" * 30
    mesh = tmp_path / "box.stl"
    trimesh.creation.box(extents=(0.2, 0.1, 0.1)).export(mesh)
    mesh_link = link(long_link, '<collision><geometry><mesh filename="box.stl"/></geometry>'
                                '</collision>', mass=2.0)
    path = tmp_path / "long.urdf"
    path.write_text(robot(link("base", box(), mass=30.0), mesh_link,
                          joint(long_joint, "base", long_link)))
    assert main(["info", str(path)]) == 0
    out = capsys.readouterr().out
    rows = [line for line in out.splitlines() if long_link in line or long_joint in line]
    sections = {"joints", "bodies", "rigid", "hydrodynamic", "inferred"}
    assert len(rows) >= len(sections), out
    for line in rows:
        for name in (long_link, long_joint):
            if name in line and not line.rstrip().endswith(name):
                assert re.search(re.escape(name) + r"  \S", line) or re.search(
                    re.escape(name) + r"\s{2,}", line), line
    inferred = out.split("inferred from collision meshes")[1].splitlines()[1:]
    assert inferred and all(re.match(rf"  {long_link}  +\S", r) for r in inferred if r.strip()
                            and not r.startswith(("total", "volume", "equilibrium")))


# ------------------------------------------------------------------ a current too fast
def test_a_huge_current_is_named_not_blamed_on_the_added_mass(tmp_path, capsys):
    out = tmp_path / "t.npz"
    assert main(["simulate", "--current", "1e200", "0", "0", "-o", str(out), "--quiet"]) == 2
    line = one_error_line(capsys.readouterr().err, "simulate")
    assert "argument --current" in line and "added mass" not in line
    assert main(["simulate", "--current", "80", "80", "0", "-o", str(out), "--quiet"]
                ) == EXIT_ERROR  # each component allowed, the speed 113 m/s is not
    line = one_error_line(capsys.readouterr().err, "simulate")
    assert "current" in line and "physical limit of 100 m/s" in line
    with pytest.raises(HydrodynamicsError, match=r"current .* physical limit of 100 m/s"):
        Fluid(current=(1e200, 0.0, 0.0))
    assert not out.exists()
