"""``uvms export-html TRAJECTORY_FILE -o OUT.html``: output and one-line errors."""

from __future__ import annotations

import argparse
import json

import numpy as np
import pytest
from viz_support import decode_commands, simulated_trajectory

import uvms_pin.cli
from uvms_pin.cli.export_html import add_command as add_export_html_command
from uvms_pin.sim import Trajectory


def _has_export_html() -> bool:
    parser = uvms_pin.cli.build_parser()
    sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    return "export-html" in sub.choices


@pytest.fixture
def uvms_main(monkeypatch):
    """``uvms``'s main (export-html is registered: uvms_pin.cli.app.COMMANDS)."""
    assert _has_export_html()
    return uvms_pin.cli.main


@pytest.fixture(scope="module")
def trajectory_file(tmp_path_factory):
    path = tmp_path_factory.mktemp("traj") / "run.npz"
    simulated_trajectory().save(path)
    return path


@pytest.mark.cli
def test_parser_registration(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "t.npz").write_bytes(b"")  # the parser checks that the input file exists
    parser = argparse.ArgumentParser()
    sub = parser.add_subparsers(dest="command")
    add_export_html_command(sub)
    args = parser.parse_args(["export-html", "t.npz", "-o", "o.html", "--fps", "12"])
    assert args.fps == 12.0 and str(args.output) == "o.html" and callable(args.handler)
    with pytest.raises(SystemExit):
        parser.parse_args(["export-html", "t.npz"])  # -o is required


@pytest.mark.cli
def test_export_html_command(uvms_main, trajectory_file, tmp_path, capsys):
    out = tmp_path / "run.html"
    assert uvms_main(["export-html", str(trajectory_file), "-o", str(out), "--fps", "20"]) == 0
    printed = capsys.readouterr().out.strip()
    assert printed.startswith(f"wrote {out} (") and "MB" in printed
    assert "61 frames at 20 fps" in printed
    assert f"= {out.stat().st_size} bytes" in printed
    commands = decode_commands(out.read_text())
    (anim,) = [c for c in commands if c["type"] == "set_animation"]
    assert anim["animations"][0]["clip"]["fps"] == 20.0


def one_line_error(capsys):
    captured = capsys.readouterr()
    lines = captured.err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("uvms export-html: error: "), captured.err
    assert "Traceback" not in captured.err
    return lines[0]


@pytest.mark.cli
def test_trajectory_of_another_model(uvms_main, trajectory_file, tmp_path, capsys):
    traj = Trajectory.load(trajectory_file)
    traj.meta["locked_joints"] = {}  # the rebuilt model keeps the claw: nq = 12, q has 11
    bad = tmp_path / "bad.npz"
    traj.save(bad)
    out = tmp_path / "bad.html"
    assert uvms_main(["export-html", str(bad), "-o", str(out)]) == uvms_pin.cli.EXIT_ERROR
    assert "nq=11" in one_line_error(capsys)
    assert not out.exists()


@pytest.mark.cli
@pytest.mark.parametrize("target, code", [("missing/dir/out.html", uvms_pin.cli.EXIT_ERROR),
                                          (".", 2)])  # found when writing / when parsed
def test_unwritable_output(uvms_main, trajectory_file, tmp_path, capsys, target, code):
    out = tmp_path / target
    assert uvms_main(["export-html", str(trajectory_file), "-o", str(out)]) == code
    assert "cannot write" in one_line_error(capsys)
    assert sorted(p.name for p in tmp_path.iterdir()) == []


@pytest.mark.cli
@pytest.mark.parametrize("argv, words", [
    (["--fps", "0"], "fps"),
    (["--fps", "nan"], "fps"),
])
def test_bad_options(uvms_main, trajectory_file, tmp_path, capsys, argv, words):
    out = tmp_path / "x.html"
    assert uvms_main(["export-html", str(trajectory_file), "-o", str(out), *argv]) == 2
    assert words in one_line_error(capsys)
    assert not out.exists()


@pytest.mark.cli
def test_not_a_trajectory(uvms_main, tmp_path, capsys):
    fake = tmp_path / "fake.npz"
    np.savez(fake, meta=np.array(json.dumps({"format": "something else"})))
    assert uvms_main(["export-html", str(fake), "-o", str(tmp_path / "x.html")]
                     ) == uvms_pin.cli.EXIT_ERROR  # the file's content
    assert "fake.npz" in one_line_error(capsys)
    assert uvms_main(["export-html", str(tmp_path / "none.npz"), "-o",
                      str(tmp_path / "x.html")]) == 2
    assert "none.npz" in one_line_error(capsys)
