"""The fluid on the command line: --rho, --fresh-water, --g, and the URDF's plugin values."""

from __future__ import annotations

from pathlib import Path

import pytest

from uvms_pin.cli import main

from helpers import box, joint, link, robot

pytestmark = pytest.mark.cli

DATA = Path(__file__).resolve().parents[1] / "data"
REXROV = DATA / "rexrov_uuv.urdf"
TETHYS = DATA / "tethys_gz.urdf"


def fluid_line(capsys) -> str:
    out = capsys.readouterr().out
    return next(line for line in out.splitlines() if line.startswith("fluid"))


def test_info_uses_the_block_density_and_says_so(capsys):
    assert main(["info", str(REXROV)]) == 0
    line = fluid_line(capsys)
    assert "rho = 1028 kg/m^3 (UUV block <fluid_density>)" in line
    assert "g = 9.8 m/s^2 (default (paper Table 40.2))" in line


def test_info_user_density_wins(capsys):
    assert main(["info", str(TETHYS), "--rho", "1030", "--g", "9.81"]) == 0
    line = fluid_line(capsys)
    overridden = "overriding the file's 1000 kg/m^3 (gz block <uniform_fluid_density>))"
    assert f"rho = 1030 kg/m^3 (--rho, {overridden}" in line
    assert "g = 9.81 m/s^2 (--g)" in line
    assert main(["info", str(TETHYS), "--fresh-water"]) == 0
    assert f"rho = 997 kg/m^3 (--fresh-water, {overridden}" in fluid_line(capsys)
    assert main(["info", str(TETHYS), "--rho", "1000"]) == 0  # the file's: nothing overridden
    assert "rho = 1000 kg/m^3 (--rho), g" in fluid_line(capsys)
    assert main(["info", str(TETHYS)]) == 0
    assert "rho = 1000 kg/m^3 (gz block <uniform_fluid_density>)" in fluid_line(capsys)


def test_info_lists_the_source_of_each_parameter(capsys):
    assert main(["info", str(TETHYS)]) == 0
    out = capsys.readouterr().out
    table = out.split("hydrodynamic parameters from")[1].splitlines()
    assert table[1].startswith("  plugin block read: <gazebo><plugin filename='gz-sim-buoyancy")
    assert table[2].startswith("  plugin block read: <gazebo><plugin filename='gz-sim-hydro")
    assert table[3].split() == ["link", "volume", "center", "of", "buoyancy", "added", "mass",
                                "damping", "C_D"]
    assert table[4].split() == ["base_link", "shape", "shape", "gz", "block", "gz", "block", "-"]


def test_info_bundled_says_default_density(capsys):
    assert main(["info"]) == 0
    assert "rho = 1025 kg/m^3 (default (seawater, paper Table 40.2))" in fluid_line(capsys)


@pytest.mark.parametrize("argv, message", [
    (["info", "--rho", "-1"], "argument --rho: must be a finite number > 0, got '-1'"),
    (["info", "--rho", "nan"], "argument --rho: must be a finite number > 0, got 'nan'"),
    (["info", "--g", "-9.8"], "argument --g: must be a finite number >= 0, got '-9.8'"),
    (["info", "--rho", "1000", "--fresh-water"], "not allowed with argument"),
    (["check", "--rho", "0"], "argument --rho: must be a finite number > 0, got '0'"),
    (["simulate", "--g", "x"], "argument --g: not a number: 'x'"),
])
def test_bad_fluid_options(argv, message, capsys):
    assert main(argv) == 2  # one line on stderr, no SystemExit (docs/robustness.md)
    err = capsys.readouterr().err
    assert message in err and len(err.strip().splitlines()) == 1


@pytest.mark.slow
def test_check_in_the_files_fluid_and_in_fresh_water(capsys):
    assert main(["check", str(TETHYS), "--states", "2"]) == 0
    assert main(["check", str(TETHYS), "--states", "2", "--fresh-water"]) == 0


def test_simulate_takes_density_and_current_from_the_file(tmp_path, write_urdf):
    from uvms_pin.sim import Trajectory

    text = TETHYS.read_text().replace(
        "<nR>0</nR>", "<nR>0</nR><default_current>0.1 0 0</default_current>")
    urdf = write_urdf(text)
    out = tmp_path / "run.npz"
    assert main(["simulate", str(urdf), "--motion", "none", "--duration", "0.1", "-o",
                 str(out), "--quiet"]) == 0
    meta = Trajectory.load(out).meta["fluid"]
    assert meta["rho"] == 1000.0 and meta["current"] == [0.1, 0.0, 0.0]
    assert main(["simulate", str(urdf), "--motion", "none", "--duration", "0.1", "-o",
                 str(out), "--quiet", "--fresh-water", "--current", "0", "0.2", "0"]) == 0
    meta = Trajectory.load(out).meta["fluid"]
    assert meta["rho"] == 997.0 and meta["current"] == [0.0, 0.2, 0.0]


def test_a_current_alone_keeps_the_files_density_and_info_names_each_source(tmp_path,
                                                                             capsys):
    from uvms_pin.sim import Trajectory

    out = tmp_path / "run.npz"
    assert main(["simulate", "--model", "bluerov2_heavy_alpha5", "--motion", "none",
                 "--duration", "0.05", "-o", str(out), "--quiet", "--current", "0.2", "0",
                 "0"]) == 0
    meta = Trajectory.load(out).meta["fluid"]
    assert meta["rho"] == 997.0 and meta["current"] == [0.2, 0.0, 0.0]  # was 1025
    capsys.readouterr()
    assert main(["info", "--model", "bluerov2_heavy_alpha5", "--g", "9.81"]) == 0
    line = fluid_line(capsys)
    assert "rho = 997 kg/m^3 (UUV block <fluid_density>)" in line
    assert "g = 9.81 m/s^2 (--g)" in line and "(default (still water))" in line


def test_paper_fluid_options_reach_the_study_config():
    import argparse

    from uvms_pin.cli.paper import add_arguments, config_from_args
    from uvms_pin.presets import PAPER_PRESET
    from uvms_pin.studies.volume_ratio import StudyConfig

    parser = argparse.ArgumentParser()
    add_arguments(parser)
    default = config_from_args(parser.parse_args([]), "trimmed")
    assert default.fingerprint == StudyConfig().fingerprint  # earlier case files keep names
    assert default.base_preset.fluid_density == PAPER_PRESET.fluid_density
    fresh = config_from_args(parser.parse_args(["--fresh-water", "--g", "9.81"]), "literal")
    assert fresh.base_preset.fluid_density == 997.0 and fresh.base_preset.gravity == 9.81
    assert StudyConfig.from_params(fresh.params()) == fresh
    assert fresh.fingerprint != config_from_args(parser.parse_args([]), "literal").fingerprint
    rho = config_from_args(parser.parse_args(["--rho", "1030"]), "trimmed")
    assert rho.base_preset.fluid_density == 1030.0


CONFLICTING_DENSITIES = (
    '<robot name="two"><link name="body"><inertial><mass value="20"/><inertia ixx="1" ixy="0" '
    'ixz="0" iyy="1" iyz="0" izz="1"/></inertial><collision><geometry><box size="0.4 0.3 0.2"/>'
    "</geometry></collision></link>"
    '<gazebo><plugin name="uuv_plugin" filename="libuuv_underwater_object_ros_plugin.so">'
    '<fluid_density>1028</fluid_density><link name="body"><volume>0.02</volume></link>'
    "</plugin></gazebo>"
    '<gazebo><plugin filename="gz-sim-buoyancy-system" name="gz::sim::systems::Buoyancy">'
    "<uniform_fluid_density>1000</uniform_fluid_density></plugin></gazebo></robot>")


def test_rho_overrides_disagreeing_file_densities_with_one_note(write_urdf, capsys):
    urdf = write_urdf(CONFLICTING_DENSITIES)
    assert main(["info", str(urdf)]) == 1
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and err.startswith("uvms info: error: ")
    assert "fluid densities disagree: 1028 kg/m^3 (UUV block <fluid_density>" in err
    assert "give the density (--rho KG_M3" in err
    assert main(["info", str(urdf), "--rho", "1010"]) == 0
    captured = capsys.readouterr()
    line = next(x for x in captured.out.splitlines() if x.startswith("fluid"))
    assert ("rho = 1010 kg/m^3 (--rho, overriding the file's 1000 kg/m^3 (gz block "
            "<uniform_fluid_density>), 1028 kg/m^3 (UUV block <fluid_density>))") in line
    assert captured.out.count("overriding") == 1  # one note
    assert main(["info", str(urdf), "--fresh-water"]) == 0
    assert "rho = 997 kg/m^3 (--fresh-water, overriding the file's" in fluid_line(capsys)


def _gz_current(link_name: str, current: str) -> str:
    return ('<gazebo><plugin filename="gz-sim-hydrodynamics-system" '
            f'name="gz::sim::systems::Hydrodynamics"><link_name>{link_name}</link_name>'
            f"<xU>-1</xU><default_current>{current}</default_current></plugin></gazebo>")


CONFLICTING_CURRENTS = robot(link("a", box()), link("b", box()), joint("j", "a", "b"),
                             _gz_current("a", "0.1 0 0"), _gz_current("b", "0 0.2 0"))


def test_current_overrides_disagreeing_file_currents(write_urdf, tmp_path, capsys):
    urdf = write_urdf(CONFLICTING_CURRENTS)
    run = ["simulate", str(urdf), "--motion", "none", "--duration", "0.01", "--quiet",
           "-o", str(tmp_path / "run.npz")]
    assert main(run) == 1
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "currents disagree: [0.1, 0.0, 0.0] m/s" in err
    assert "give the current (--current X Y Z" in err
    assert main([*run, "--current", "0", "0", "0.1"]) == 0
