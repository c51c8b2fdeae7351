"""``--model NAME|PATH`` on every command that reads a model, one spelling of names (issue 27)."""

from __future__ import annotations

import argparse
import json
import shutil
from pathlib import Path

import pytest

from uvms_pin import UVMS
from uvms_pin.cli import EXIT_ERROR, EXIT_USAGE, build_parser, main
from uvms_pin.readers import bundled_urdf_path
from uvms_pin.readers.model_names import CATALOG, canonical_model_name
from uvms_pin.readers.safe_xml import BUNDLED_MODELS

pytestmark = pytest.mark.cli

HINSDALE = Path(__file__).resolve().parents[1] / "data" / "hinsdale"
ROV = "bluerov2_heavy_alpha5"
MODEL_COMMANDS = ("info", "simulate", "check", "plan", "replay")
"""The commands that read a model (export-html and actuation read the trajectory's)."""


@pytest.fixture
def rov_file(tmp_path: Path) -> Path:
    """The BlueROV2 + Alpha 5 as a URDF file of the user's (not a bundled name)."""
    return Path(shutil.copy(bundled_urdf_path(ROV), tmp_path / "my_rov.urdf"))


def _options(command: str) -> dict[str, argparse.Action]:
    (sub,) = [a for a in build_parser()._actions if isinstance(a, argparse._SubParsersAction)]
    return {s: a for a in sub.choices[command]._actions for s in a.option_strings}


def test_every_model_command_spells_the_model_options_the_same():
    reference = _options("info")
    for command in MODEL_COMMANDS:
        options = _options(command)
        for name in ("--model", "--package-path", "--arg"):
            assert name in options, f"uvms {command} has no {name}"
            assert options[name].type is reference[name].type, (command, name)
            assert options[name].metavar == reference[name].metavar, (command, name)


def test_both_spellings_are_one_model_printed_in_one_form():
    assert canonical_model_name("bluerov2-heavy-alpha5") == ROV
    assert canonical_model_name("BlueROV2_Heavy_Alpha5") == ROV
    assert canonical_model_name("paper") == "uvms_five_function"
    assert canonical_model_name("nosuch") is None
    assert [e.name for e in CATALOG] == list(BUNDLED_MODELS)
    hyphen = UVMS.from_urdf("bluerov2-heavy-alpha5")  # the API reads both spellings too
    assert hyphen.path == bundled_urdf_path(ROV) and hyphen.fluid.rho == 997.0


def test_info_list_has_one_line_per_model(capsys):
    assert main(["info", "--list"]) == 0
    out = capsys.readouterr().out
    for entry in CATALOG:
        assert sum(line.split()[0].rstrip(",") == entry.name
                   for line in out.splitlines()[1:]) == 1, out
    assert "paper" in out and "bluerov2_heavy_alpha5" in out


def test_urdf_preset_reads_either_spelling_and_prints_the_canonical(tmp_path, capsys):
    hyphen, underscore = tmp_path / "a.urdf", tmp_path / "b.urdf"
    assert main(["urdf", "--preset", "bluerov2-heavy-alpha5", "-o", str(hyphen)]) == 0
    assert main(["urdf", "--preset", "bluerov2_heavy_alpha5", "-o", str(underscore)]) == 0
    assert hyphen.read_text() == underscore.read_text() == bundled_urdf_path(ROV).read_text()
    err = capsys.readouterr().err
    assert err.count(f"(preset '{ROV}')") == 2 and "bluerov2-heavy" not in err


@pytest.mark.parametrize("spelling", ["bluerov2-heavy-alpha5", ROV, "PATH"])
def test_info_model(spelling, rov_file, capsys):
    model = str(rov_file) if spelling == "PATH" else spelling
    assert main(["info", "--model", model]) == 0
    out = capsys.readouterr().out
    assert "rho = 997" in out and "alpha_axis_d" in out
    which = "the URDF file" if spelling == "PATH" else f"the bundled model {ROV}"
    assert f"which      {which}" in out


@pytest.mark.parametrize("spelling", ["bluerov2-heavy-alpha5", "PATH"])
def test_simulate_model(spelling, rov_file, tmp_path):
    from uvms_pin.sim import Trajectory

    model = str(rov_file) if spelling == "PATH" else spelling
    out = tmp_path / "run.npz"
    assert main(["simulate", "--model", model, "--motion", "none", "--duration", "0.05",
                 "-o", str(out), "--quiet"]) == 0
    trajectory = Trajectory.load(out)
    assert trajectory.joint_names == ("alpha_axis_e", "alpha_axis_d", "alpha_axis_c",
                                      "alpha_axis_b")


@pytest.mark.slow
@pytest.mark.parametrize("spelling", ["bluerov2-heavy-alpha5", "PATH"])
def test_check_model(spelling, rov_file, capsys):
    model = str(rov_file) if spelling == "PATH" else spelling
    assert main(["check", "--model", model, "--states", "1"]) == 0
    assert "alpha_axis" in capsys.readouterr().out


@pytest.mark.slow
def test_plan_model_path_and_name(rov_file, tmp_path, capsys):
    pytest.importorskip("crocoddyl")
    out = tmp_path / "plan"
    assert main(["plan", "--model", str(rov_file), "--quick", "--no-mpc", "--no-html",
                 "--out", str(out), "--quiet"]) == 0
    assert json.loads((out / "summary.json").read_text())["model"] == str(rov_file)
    # a bundled model without the Alpha 5's jaw: one line naming the model and the link
    assert main(["plan", "--model", "paper", "--quick", "--no-mpc", "--no-html", "--out",
                 str(tmp_path / "p2"), "--quiet"]) == EXIT_ERROR
    err = capsys.readouterr().err.strip()
    assert err.startswith("uvms plan: error: model 'uvms_five_function': no link "
                          "'alpha_wrist_link'") and "\n" not in err


@pytest.mark.slow
@pytest.mark.parametrize("spelling", ["bluerov2-heavy-alpha5", "PATH"])
def test_replay_model(spelling, rov_file, tmp_path):
    model = str(rov_file) if spelling == "PATH" else spelling
    out = tmp_path / "replay"
    assert main(["replay", "baseline1", "--data", str(HINSDALE), "--model", model,
                 "--out", str(out), "--workers", "1", "--quiet"]) == 0
    config = json.loads((out / "summary.json").read_text())["config"]
    assert config["model"] == (str(rov_file) if spelling == "PATH" else ROV)


def test_mount_on_a_model_name_or_file(rov_file, tmp_path):
    arm = Path(__file__).resolve().parents[1] / "data" / "arm6.urdf"
    by_name, by_file = tmp_path / "a.urdf", tmp_path / "b.urdf"
    assert main(["mount", str(arm), "--on", "bluerov2-heavy-alpha5", "-o", str(by_name)]) == 0
    assert main(["mount", str(arm), "--on", str(rov_file), "-o", str(by_file)]) == 0
    for path in (by_name, by_file):
        assert "alpha_axis_e" in UVMS.from_urdf(path).joint_names
    assert main(["mount", str(arm), "--on", "PAPER", "-o", str(by_name)]) == 0  # the vehicle
    assert UVMS.from_urdf(by_name).description.root_link == "vehicle"


@pytest.mark.parametrize("command", ["info", "simulate", "check"])
def test_positional_and_model_together_are_a_usage_error(command, rov_file, tmp_path, capsys):
    argv = [command, str(rov_file), "--model", ROV]
    if command == "simulate":
        argv += ["-o", str(tmp_path / "x.npz"), "--quiet"]
    assert main(argv) == EXIT_USAGE
    err = capsys.readouterr().err.strip()
    assert err.startswith(f"uvms {command}: error: argument --model: the model is given twice")
    assert "\n" not in err
    assert main([command, str(rov_file), *argv[4:], *(["--states", "1"]
                                                      if command == "check" else [])]) == 0


def test_unknown_model_name_lists_the_bundled_ones(capsys):
    assert main(["info", "--model", "bluerov3"]) == EXIT_USAGE
    err = capsys.readouterr().err.strip()
    assert "bluerov3" in err and "uvms_five_function (paper), bluerov2_heavy_alpha5" in err
