"""The development fleet loads as shipped and behaves as in its home simulator (issue 33).

The five vehicles of tests/data/fleet (UUV Simulator's RexROV, ECA A9 and LAUV; DAVE's
Smilodon and Caldus; Apache-2.0, unchanged copies) are read the way a user reads them:
``uvms info TOP.xacro --package-path NAME=DIR ...`` and nothing else. Each must load,
pass ``uvms check --states 3`` (Pinocchio against Kane) and simulate 2 s from rest to a
plausible state. The RexROV's is checked against its file's own numbers: its UUV block
gives mass, volume, heave added mass and heave damping, and so the terminal heave speed
w_t of ``(B - W) = D_l w_t + D_q w_t^2`` (0.2273 m/s) and the heave of the 1-DOF model
``(m + M_A,33) w' = (B - W) - D_l w - D_q w |w|`` after 2 s.
"""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest
from fleet_files import FINS, FLEET, PACKAGES, THRUSTERS, VEHICLES, load, package_arguments
from scipy.integrate import solve_ivp

from uvms_pin.cli import main
from uvms_pin.errors import UVMSWarning
from uvms_pin.sim import Trajectory

pytestmark = [pytest.mark.cli, pytest.mark.slow]  # 1.5-4 s each: xacro, meshes, runs

@pytest.mark.parametrize("vehicle", VEHICLES)
def test_the_vehicle_loads_with_its_package_paths_only(vehicle, capsys):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UVMSWarning)
        assert main(["info", str(FLEET / VEHICLES[vehicle]), *package_arguments()]) == 0
    out = capsys.readouterr().out
    assert "nq = 7, nv = 6" in out  # every rotor, fin and sensor joint locked
    uvms = load(vehicle)
    assert len(uvms.thrusters) == THRUSTERS[vehicle]
    assert len(uvms.fins) == FINS[vehicle]


@pytest.mark.parametrize("vehicle", VEHICLES)
def test_the_vehicle_passes_check_and_simulates_from_rest(vehicle, tmp_path, capsys):
    top = str(FLEET / VEHICLES[vehicle])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UVMSWarning)
        assert main(["check", top, *package_arguments(), "--states", "3"]) == 0
        out = tmp_path / "run.npz"
        assert main(["simulate", top, *package_arguments(), "--duration", "2", "--quiet",
                     "-o", str(out)]) == 0
    run = Trajectory.load(out)
    assert run.t[-1] == pytest.approx(2.0)
    assert np.all(np.isfinite(run.q)) and np.all(np.isfinite(run.v))
    # from rest, a vehicle that is neutral to 0.3 % of its weight drifts slowly
    assert np.max(np.abs(run.v[:, :3])) < 0.1
    assert np.max(np.abs(run.v[:, 3:6])) < 0.01


def test_rexrov_values_are_its_files(capsys):
    uvms = load("rexrov")
    # base 1862.87 kg, 8 rotors of 1 g, 16 sensor links: 0.3635 kg together
    assert uvms.total_mass == pytest.approx(1862.87 + 0.3640, abs=1e-9)
    assert uvms.fluid.rho == 1028.0
    assert uvms.total_volume == pytest.approx(1.83826, rel=1e-12, abs=1e-15)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UVMSWarning)
        assert main(["info", str(FLEET / VEHICLES["rexrov"]), *package_arguments()]) == 0
    out = capsys.readouterr().out
    assert "depth drift +0.227 m/s" in out
    assert ("mass only, no buoyancy or added mass (no collision geometry, as in Gazebo): "
            "rexrov/imu_link, rexrov/gps_link, rexrov/pose_sensor_link_default") in out


def test_rexrov_rises_toward_its_terminal_heave_speed(tmp_path):
    uvms = load("rexrov")
    m, g = uvms.total_mass, uvms.fluid.g
    net = (uvms.fluid.rho * uvms.total_volume - m) * g  # B - W [N]
    added, linear, quadratic = 3659.9, 728.4, 1821.01  # the block's heave entries
    terminal = (-linear + math.sqrt(linear**2 + 4 * quadratic * net)) / (2 * quadratic)
    assert terminal == pytest.approx(0.2273, abs=5e-4)

    def heave(_t, w):
        return [(net - linear * w[0] - quadratic * w[0] * abs(w[0])) / (m + added)]

    expected = solve_ivp(heave, (0.0, 2.0), [0.0], rtol=1e-10, atol=1e-12).y[0, -1]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UVMSWarning)
        out = tmp_path / "run.npz"
        assert main(["simulate", str(FLEET / VEHICLES["rexrov"]), *package_arguments(),
                     "--duration", "2", "--quiet", "-o", str(out)]) == 0
    run = Trajectory.load(out)
    w = run.v[:, 2]
    assert np.all(np.diff(w) > 0.0) and w[-1] < terminal  # rising toward it
    # the 1-DOF model leaves out the block's couplings (M_A,31, M_A,35): within 2 %
    assert w[-1] == pytest.approx(expected, rel=0.02)
    assert run.q[-1, 2] - run.q[0, 2] > 0.0  # z up: it rose


TOP_FILES = [*VEHICLES.values(),
             "uuv_simulator/uuv_descriptions/robots/rexrov_default_noisy_pose.xacro",
             "uuv_simulator/uuv_descriptions/robots/rexrov_sonar.xacro",
             "dave/urdf/robots/smilodon_description/urdf/smilodon_gazebo_transient_current.xacro"]


@pytest.mark.parametrize("top", TOP_FILES)
def test_the_safe_evaluator_expands_the_fleet_as_xacro_does(top):
    """Every expression of the real files is one the safe evaluator allows, with xacro's
    own value: the expansion is the text xacro's eval gives (``trust_xacro=True``)."""
    from uvms_pin.readers.xacro_source import expand_xacro

    packages = {k: FLEET / v for k, v in PACKAGES.items()}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UVMSWarning)
        safe = expand_xacro(FLEET / top, package_paths=packages)
        assert safe == expand_xacro(FLEET / top, package_paths=packages, trust_xacro=True)
    assert safe.count("<link ") > 5
