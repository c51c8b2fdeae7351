"""The bundled BlueROV2 Heavy + Reach Alpha 5: generated, loadable, its numbers, its checks."""

from pathlib import Path

import numpy as np
import pytest

from uvms_pin import bundled_urdf_path
from uvms_pin.cli import main
from uvms_pin.errors import URDFFileNotFoundError
from uvms_pin.presets import PresetError, get_preset, preset_to_urdf
from uvms_pin.presets.bluerov2_alpha5 import (
    BLUEROV2_HEAVY_ALPHA5,
    HINSDALE_JOINT_MAP,
    PointLoad,
)

import models

REPO_URDF = Path(__file__).resolve().parents[2] / "urdf" / "bluerov2_heavy_alpha5.urdf"


@pytest.fixture(scope="module")
def rov():
    return models.uvms("bluerov2_heavy_alpha5")


def test_committed_urdf_is_the_generator_output():
    assert REPO_URDF.read_text() == preset_to_urdf(get_preset("bluerov2-heavy-alpha5")), (
        "urdf/bluerov2_heavy_alpha5.urdf drifted from the generator; regenerate it with "
        "`uvms urdf --preset bluerov2-heavy-alpha5 -o urdf/bluerov2_heavy_alpha5.urdf`")
    assert bundled_urdf_path("bluerov2_heavy_alpha5").read_text() == REPO_URDF.read_text()


def test_unknown_bundled_name_is_an_error():
    with pytest.raises(URDFFileNotFoundError, match="no bundled model named 'nope'"):
        bundled_urdf_path("nope")


def test_masses_volumes_and_water(rov):
    p = BLUEROV2_HEAVY_ALPHA5
    assert rov.fluid.rho == 997.0
    arm = 0.341 + 0.194 + 0.429 + 0.115 + 0.333 + 0.05
    loads = (3.24 + 1.62 + 1.62 + 0.69 + 1.01) / 9.81
    assert rov.total_mass == pytest.approx(13.17 + arm + loads, rel=1e-12)
    foam = (8.46 + 8.86) / (997.0 * 9.81)
    arm_volume = (0.202 + 0.018 + 0.203 + 0.025 + 0.155 + 0.02) * 1e-3
    assert rov.total_volume == pytest.approx(13.082 / 997.0 + foam + arm_volume, rel=1e-12)
    assert p.vehicle_volume == pytest.approx(13.082 / 997.0)
    assert set(rov.joint_names) == set(HINSDALE_JOINT_MAP)


def test_vehicle_added_mass_and_damping_are_wu_2018_linear_first(rov):
    q = rov.neutral()
    vehicle = rov.bodies.rows[0].hydro
    np.testing.assert_array_equal(vehicle.added_mass_L, np.diag([5.5, 12.7, 14.57, 0.12, 0.12,
                                                                 0.12]))
    np.testing.assert_array_equal(np.diag(vehicle.linear_damping_L),
                                  [4.03, 6.22, 5.18, 0.07, 0.07, 0.07])
    assert not vehicle.strips  # the damping law replaces the vehicle's strip drag
    # in M: the vehicle's plus the arm cylinders' (strip theory, rho pi r^2 L each)
    M_A = rov.added_mass_matrix(q)
    assert 5.5 < M_A[0, 0] < 5.5 + 997 * np.pi * 0.02**2 * 0.6
    # D(nu) of the vehicle body: surge damping on surge, roll damping on roll (not
    # Kolano's angular-first slip, where 4.03 multiplied the roll rate)
    v = np.zeros(rov.nv)
    v[0], v[3] = 0.1, 0.1
    D = rov.fossen_matrices(q, v).D
    np.testing.assert_allclose(np.diag(D), [4.03 + 18.18 * 0.1, 6.22, 5.18, 0.07 + 1.55 * 0.1,
                                            0.07, 0.07], rtol=1e-12)


def test_equilibrium_is_near_the_measured_rest(rov):
    from uvms_pin.trim import equilibrium

    # baseline arm pose (tests/data/hinsdale/baseline1: b 1.61, c 0.027, d 0.078, e 3.10)
    joints = {"alpha_axis_e": 3.10 - 3.07, "alpha_axis_d": 0.078, "alpha_axis_c": 0.027,
              "alpha_axis_b": 1.61 - 2.879}
    eq = equilibrium(rov, [joints[n] for n in rov.joint_names])
    assert abs(eq.pitch_deg - 1.8) < 1.5  # baselines: IMU pitch 1.7 .. 2.0 deg at rest
    assert abs(eq.roll_deg - 4.0) < 2.0   # IMU roll 3.9 .. 4.1 deg
    assert abs(eq.net_force) < 3.0        # near neutral (Kolano's trim)


@pytest.mark.slow
@pytest.mark.cli
def test_pinocchio_path_equals_kane_path():
    # by name: a bundled model name works wherever a URDF path does
    assert main(["check", "bluerov2_heavy_alpha5", "--states", "10"]) == 0


def test_preset_validation():
    with pytest.raises(PresetError, match="vehicle_mass"):
        BLUEROV2_HEAVY_ALPHA5.replace(vehicle_mass=-1.0)
    with pytest.raises(PresetError, match="added_mass"):
        BLUEROV2_HEAVY_ALPHA5.replace(added_mass=(1, 2, 3))
    with pytest.raises(PresetError, match="PointLoad 'x'.mass"):
        PointLoad("x", -1.0, 0.0, (0, 0, 0))
    assert PointLoad.water_weight("f", -9.81 * 997 * 1e-3, (0, 0, 0)).volume == \
        pytest.approx(1e-3)


@pytest.mark.cli
def test_cli_urdf_and_info(capsys, tmp_path):
    assert main(["urdf", "--preset", "bluerov2-heavy-alpha5", "-o",
                 str(tmp_path / "b.urdf")]) == 0
    assert (tmp_path / "b.urdf").read_text() == REPO_URDF.read_text()
    assert main(["info", "--model", "bluerov2_heavy_alpha5"]) == 0
    out = capsys.readouterr().out
    assert "rho = 997" in out and "equilibrium" in out and "alpha_axis_d" in out


def test_compiled_kernel_equals_numpy_reference(rng):
    from uvms_pin import Fluid

    from helpers import random_state

    rov = models.uvms("bluerov2_heavy_alpha5", fluid=Fluid(rho=997.0, current=(0.2, -0.1, 0.05)))
    for _ in range(4):
        q, v, a = random_state(rov, rng, speed=1.0)
        M_ref, h_ref, forces_ref = rov.reference_terms(q, v, a)
        np.testing.assert_allclose(rov.mass_matrix(q), M_ref, rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(rov.nonlinear_effects(q, v), h_ref, rtol=1e-12,
                                   atol=1e-11 * (1 + np.abs(h_ref).max()))
        forces = rov.hydro_generalized_forces(q, v, a)
        for term, ref in forces_ref.items():
            np.testing.assert_allclose(forces[term], ref, rtol=1e-12,
                                       atol=1e-11 * (1 + np.abs(ref).max()), err_msg=term)
