"""Every ``uvms`` command answers bad input with one line (issue 12): exit status 2 for a
usage error, ``EXIT_ERROR`` (1) for a project error while it runs (issue 27).

Each test here failed on the code before the fix (a traceback, an exception out of
``main``, a usage block, or nothing saved) and passes now.
"""

from __future__ import annotations

import re
import subprocess
import sys
import tempfile
import warnings
from pathlib import Path

import pytest

from uvms_pin import cli
from uvms_pin.cli import info as cli_info
from uvms_pin.cli import main

pytestmark = pytest.mark.cli

DATA = Path(__file__).resolve().parents[1] / "data"


def one_line_error(capsys: pytest.CaptureFixture[str], command: str) -> str:
    """The single stderr line of a failed command (asserts its form)."""
    err = capsys.readouterr().err
    assert "Traceback" not in err, err
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith(f"uvms {command}: error: "), err
    return lines[0]


def _files_under(folder: Path) -> set[Path]:
    return {p for p in folder.rglob("*")}


# ------------------------------------------------------------------ uvms paper --out
def _out_cases(tmp_path: Path) -> dict[str, str]:
    a_file = tmp_path / "a_file"
    a_file.write_text("not a folder")
    (tmp_path / "link_to_file").symlink_to(a_file)
    (tmp_path / "dangling").symlink_to(tmp_path / "nowhere")
    with_cases = tmp_path / "results"
    with_cases.mkdir()
    (with_cases / "cases").write_text("a file where the cases folder goes")
    return {
        "a file": str(a_file),
        "a symlink to a file": str(tmp_path / "link_to_file"),
        "a dangling symlink": str(tmp_path / "dangling"),
        "below a file": str(a_file / "sub"),
        "a file named cases inside": str(with_cases),
        "empty": "",
    }


@pytest.mark.parametrize("case", ["a file", "a symlink to a file", "a dangling symlink",
                                  "below a file", "a file named cases inside", "empty"])
def test_paper_bad_out_folder_is_one_line(case, tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)  # '' would mean the current folder
    out = _out_cases(tmp_path)[case]
    before = _files_under(tmp_path)
    assert main(["paper", "--out", out, "--workers", "1", "--no-html", "--no-critical",
                 "--quiet"]) == 2
    line = one_line_error(capsys, "paper")
    assert "argument --out: " in line
    assert _files_under(tmp_path) == before  # refused before any work


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="needs /proc")
def test_paper_unwritable_out_folder_is_one_line(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    assert main(["paper", "--out", "/proc/uvms-robust-test/out", "--workers", "1",
                 "--no-html", "--no-critical", "--quiet"]) == 2
    line = one_line_error(capsys, "paper")
    assert "argument --out: " in line and "cannot write in '/proc'" in line


@pytest.mark.parametrize("value", ["-3", "0", "2.5", "many"])
def test_paper_bad_workers_is_one_line(value, tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    assert main(["paper", "--out", str(tmp_path / "out"), "--workers", value,
                 "--no-html", "--no-critical", "--quiet"]) == 2
    line = one_line_error(capsys, "paper")
    assert f"argument --workers: must be an integer in [1, 1024], got '{value}'" in line
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize("value", ["garbage", "", "tcp://host", "host:99999", "a b:1"])
def test_paper_bad_dask_address_is_refused_before_connecting(value, tmp_path, monkeypatch,
                                                             capsys):
    monkeypatch.chdir(tmp_path)
    assert main(["paper", "--out", str(tmp_path / "out"), "--dask", value, "--no-html",
                 "--no-critical", "--quiet"]) == 2
    assert "argument --dask: must be 'local' or a scheduler address" in one_line_error(
        capsys, "paper")
    assert not (tmp_path / "out").exists()


def test_scheduler_addresses_accepted():
    from uvms_pin.cli.args import scheduler_address

    for text in ("local", "tcp://127.0.0.1:8786", "scheduler:8786", "tls://[::1]:8786"):
        assert scheduler_address(text) == text


# ------------------------------------------------------------------ uvms simulate
@pytest.mark.parametrize("value", ["nan", "inf", "-inf", "0", "-0.01", "1e-400", "x"])
def test_simulate_bad_output_dt_is_one_line(value, tmp_path, capsys):
    out = tmp_path / "t.npz"
    assert main(["simulate", "--output-dt", value, "--duration", "0.05", "-o", str(out),
                 "--quiet"]) == 2
    assert "argument --output-dt: " in one_line_error(capsys, "simulate")
    assert not out.exists()


def test_simulate_too_many_steps_is_refused_before_running(tmp_path, capsys):
    out = tmp_path / "t.npz"
    assert main(["simulate", "--dt", "1e-12", "--duration", "1", "-o", str(out),
                 "--quiet"]) == 2
    line = one_line_error(capsys, "simulate")
    assert "argument --dt: " in line and "steps, above the limit" in line
    assert not out.exists()


@pytest.mark.parametrize("option", ["-o", "--html"])
def test_simulate_empty_output_path_is_refused(option, tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    argv = ["simulate", "--duration", "0.05", "--quiet", "-o", str(tmp_path / "t.npz")]
    assert main([*argv, option, ""]) == 2
    assert "an empty path is not accepted" in one_line_error(capsys, "simulate")
    assert not list(tmp_path.iterdir())


def test_unknown_option_is_one_line_without_usage(capsys):
    assert main(["simulate", "--no-such-option"]) == 2
    line = one_line_error(capsys, "simulate")
    assert "unrecognized arguments: --no-such-option" in line


def test_diverging_simulation_saves_the_partial_trajectory(tmp_path, capsys):
    from uvms_pin.sim import Trajectory

    out = tmp_path / "diverged.npz"
    # 1 MN of surge thrust: the vehicle passes max_speed (1000 m/s) within 0.2 s
    assert main(["simulate", "--motion", "none", "--duration", "1", "--thrust", "1e6", "0",
                 "0", "0", "0", "0", "-o", str(out), "--quiet"]) == cli.EXIT_ERROR
    line = one_line_error(capsys, "simulate")
    assert "diverged" in line and f"saved the 1 samples computed to {out}" in line
    partial = Trajectory.load(out)
    assert len(partial) >= 1 and partial.t[0] == 0.0


def test_interrupted_simulation_saves_and_says_where(tmp_path, monkeypatch, capsys):
    import uvms_pin.sim as sim
    from uvms_pin.sim import SimulationInterrupted, Trajectory

    first = tmp_path / "first.npz"
    assert main(["simulate", "--duration", "0.06", "-o", str(first), "--quiet"]) == 0
    capsys.readouterr()
    partial = Trajectory.load(first)

    def interrupted(*args, **kwargs):
        raise SimulationInterrupted("interrupted at t = 0.06 s", time=0.06, trajectory=partial)

    monkeypatch.setattr(sim, "simulate", interrupted)
    out = tmp_path / "interrupted.npz"
    assert main(["simulate", "--duration", "5", "-o", str(out), "--quiet"]) == 130
    err = capsys.readouterr().err
    assert err == (f"uvms simulate: interrupted at t = 0.06 s; saved the {len(partial)} samples "
                   f"computed to {out}\n")
    assert len(Trajectory.load(out)) == len(partial)


# ------------------------------------------------------------------ uvms info / check
def _mutated(tmp_path: Path, name: str, source: str, old: str, new: str) -> Path:
    text = (DATA / source).read_text()
    assert text.count(old) >= 1, old
    path = tmp_path / f"{name}.urdf"
    path.write_text(text.replace(old, new, 1))
    return path


def test_info_on_an_overflowing_cylinder_is_one_line(tmp_path, capsys):
    path = _mutated(tmp_path, "cyl308", "shapes.urdf", 'radius="0.03"', 'radius="1e308"')
    assert main(["info", str(path)]) == cli.EXIT_ERROR  # the file's content
    line = one_line_error(capsys, "info")
    # the description's load limits refuse it before any volume is computed
    assert "link 'cyl'" in line and "radius must lie in [1e-06, 1e+06] m, got 1e+308" in line


DEGENERATE = {
    # a joint axis whose norm overflows (the Kane path's normalization gave a zero axis);
    # the description's load limits refuse it first
    "huge_axis": ("arm6.urdf", '<axis xyz="0 0 1"/>', '<axis xyz="1e308 1e308 0"/>',
                  "joint 'j1': axis [1e+308, 1e+308, 0.0] is longer than the limit"),
    # a link mass whose products overflow (the Kane mass matrix was not finite)
    "huge_mass": ("arm6.urdf", '<mass value="1.2"/>', '<mass value="1e300"/>',
                  "link 'l1': mass 1e+300 exceeds the limit"),
    # a cylinder whose added mass overflows (inf - inf in the Kane body table)
    "huge_link": ("arm6.urdf", '<cylinder radius="0.05" length="0.12"/>',
                  '<cylinder radius="1e100" length="1e100"/>', "link 'l1'"),
}


@pytest.mark.parametrize("name", sorted(DEGENERATE))
def test_check_on_a_degenerate_model_is_one_line(name, tmp_path, capsys):
    source, old, new, expected = DEGENERATE[name]
    path = _mutated(tmp_path, name, source, old, new)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # numpy's overflow warnings
        code = main(["check", str(path), "--states", "2"])
    assert code == cli.EXIT_ERROR
    assert expected in one_line_error(capsys, "check")


@pytest.mark.slow
def test_overflow_warnings_do_not_add_lines(tmp_path):
    """In a real process numpy's RuntimeWarnings printed extra lines around the error."""
    source, old, new, expected = DEGENERATE["huge_mass"]
    path = _mutated(tmp_path, "huge_mass", source, old, new)
    result = subprocess.run([sys.executable, "-m", "uvms_pin.cli", "check", str(path),
                             "--states", "1"], capture_output=True, text=True, timeout=300)
    assert result.returncode == cli.EXIT_ERROR
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("uvms check: error: "), result.stderr
    assert expected in lines[0]


@pytest.mark.slow
def test_check_samples_joints_with_huge_limits(tmp_path, capsys):
    """Limits of +-1e308 overflowed the widened sampling range (an OverflowError)."""
    path = _mutated(tmp_path, "huge_limits", "arm6.urdf",
                    '<limit lower="-2.5" upper="2.5" effort="100" velocity="2"/>',
                    '<limit lower="-1e308" upper="1e308" effort="100" velocity="2"/>')
    assert main(["check", str(path), "--states", "2"]) == 0
    captured = capsys.readouterr()
    assert "PASS" in captured.out and "Traceback" not in captured.err


# ------------------------------------------------------------------ internal errors
def test_internal_error_is_one_line_and_a_crash_file(tmp_path, monkeypatch, capsys):
    def broken(args):
        raise ZeroDivisionError("a bug deep inside")

    monkeypatch.setattr(cli_info, "cmd_info", broken)
    monkeypatch.setattr(tempfile, "tempdir", str(tmp_path))
    assert main(["info"]) == 3
    err = capsys.readouterr().err
    assert "Traceback" not in err and len(err.strip().splitlines()) == 1, err
    assert err.startswith("uvms info: internal error (a bug")
    assert "ZeroDivisionError: a bug deep inside" in err
    match = re.search(r"the traceback is in (\S+)$", err.strip())
    assert match, err
    crash = Path(match.group(1))
    assert crash.parent == tmp_path and crash.name.startswith("uvms-crash-")
    text = crash.read_text()
    assert "Traceback (most recent call last)" in text and "in broken" in text
    assert "argv: ['info']" in text


def test_ctrl_c_is_one_line_and_exit_130(monkeypatch, capsys):
    def interrupted(args):
        raise KeyboardInterrupt

    monkeypatch.setattr(cli_info, "cmd_info", interrupted)
    assert main(["info"]) == 130
    err = capsys.readouterr().err
    assert err == "uvms info: interrupted\n"
