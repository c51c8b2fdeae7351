"""uvms info lists the thrusters and fins read from plugins; uvms simulate --fin-angles."""

from __future__ import annotations

import numpy as np
import pytest
from uuv_plugin_files import TWO_LINES, fin_link, fin_plugin, rotor, thruster_plugin, vehicle

from uvms_pin.cli import main
from uvms_pin.sim import Trajectory

pytestmark = pytest.mark.cli

UUV_BLOCK = ('<gazebo><plugin name="uuv_plugin" filename="libuuv_underwater_object_ros_plugin.so">'
             '<fluid_density>1028.0</fluid_density><link name="base"><volume>0.05</volume>'
             '</link></plugin></gazebo>')


@pytest.fixture()
def auv(tmp_path):
    path = tmp_path / "auv.urdf"
    path.write_text(vehicle(rotor("t0", xyz="-0.6 0 0"),
                            thruster_plugin("t0", 0, "<thrustMin>-50</thrustMin>"
                                                     "<thrustMax>50</thrustMax>"),
                            rotor("t1", xyz="-0.6 0.2 0"), thruster_plugin("t1", 1),
                            fin_link("fin0", xyz="-0.5 0 0.1"), fin_plugin("fin0", 0, TWO_LINES),
                            UUV_BLOCK))
    return path


def test_info_lists_thrusters_fins_their_sources_and_locks(auv, capsys):
    assert main(["info", str(auv)]) == 0
    out = capsys.readouterr().out
    assert "nq = 7, nv = 6" in out
    thrusters = out[out.index("\nthrusters"):out.index("\nfins")]
    assert "t0    base  -0.6 +0 +0" in thrusters and "[-50, 50] N" in thrusters
    assert "unbounded" in thrusters and "UUV plugin, thrusterID 1" in thrusters
    assert "conversion Basic (rotor_constant 0.0002)" in thrusters
    assert "rotor dynamics FirstOrder (timeConstant 0.05 s): not simulated" in thrusters
    fins = out[out.index("\nfins"):out.index("\nbodies")]
    assert "fin0  0       base         [-1.4, 1.4] rad  TwoLines (area 0.04155" in fins
    assert "<cda_stall> is empty: read as 0" in fins
    assert "its fluid_density 1027 kg/m^3 differs from the model's fluid, rho = 1028" in fins
    locks = [line for line in out.splitlines() if line.startswith("locked ")]
    assert any(line.startswith("locked     rotor driven by a UUV thruster plugin")
               and "t0_joint at 0" in line for line in locks)
    assert any(line.startswith("locked     fin driven by a UUV fin plugin")
               and "fin0_joint at 0" in line for line in locks)
    assert "locked by its plugin" not in out  # once, in the locked lines


def test_info_says_the_notes_of_equal_thrusters_once(tmp_path, capsys):
    path = tmp_path / "two.urdf"
    path.write_text(vehicle(rotor("a", xyz="-0.5 0.2 0"), thruster_plugin("a", 0),
                            rotor("b", xyz="-0.5 -0.2 0"), thruster_plugin("b", 1)))
    assert main(["info", str(path)]) == 0
    out = capsys.readouterr().out
    assert out.count("rotor dynamics FirstOrder (timeConstant 0.05 s): not simulated") == 1
    assert "  a, b: <gazebo><plugin filename='libuuv_thruster_ros_plugin.so'>; gain 1" in out


def test_simulate_takes_fin_angles(auv, tmp_path, capsys):
    out = tmp_path / "run.npz"
    assert main(["simulate", str(auv), "--motion", "none", "--duration", "0.04",
                 "--fin-angles", "0.2", "--quiet", "-o", str(out)]) == 0
    trajectory = Trajectory.load(out)
    assert np.all(np.isfinite(trajectory.v))
    assert main(["simulate", str(auv), "--motion", "none", "--duration", "0.04",
                 "--fin-angles", "0.2", "0.1", "--quiet", "-o", str(out)]) == 2
    err = capsys.readouterr().err.strip()
    assert err == ("uvms simulate: error: argument --fin-angles: model 'auv' has 1 fin, "
                   "got 2 angles")


def test_simulate_refuses_fin_angles_without_fins(tmp_path, capsys):
    path = tmp_path / "rov.urdf"
    path.write_text(vehicle(rotor("a", xyz="-0.5 0 0"), thruster_plugin("a", 0), name="rov"))
    assert main(["simulate", str(path), "--motion", "none", "--duration", "0.04",
                 "--fin-angles", "0.2", "--quiet", "-o", str(tmp_path / "run.npz")]) == 2
    err = capsys.readouterr().err.strip()
    assert err == "uvms simulate: error: argument --fin-angles: model 'rov' has no fins"
    assert not (tmp_path / "run.npz").exists()
