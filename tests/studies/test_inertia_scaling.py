"""The inertia switches of the mechanism study change the inertia and nothing else."""

import numpy as np
import pytest

import uvms_pin.studies.volume_ratio as study
from uvms_pin.errors import UVMSError
from uvms_pin.studies.inertia_scaling import scale_rigid_inertia

from helpers import random_state

RATIO = 0.029  # near the critical ratio at BG = 0.5 mm


@pytest.fixture(scope="module")
def models():
    """The BG = 0.5 mm case model, its arm's rigid inertia x2 and x0.6, vehicle's x2."""
    out = {}
    for key, changes in (("base", {}), ("arm2", {"arm_inertia_scale": 2.0}),
                         ("arm06", {"arm_inertia_scale": 0.6}),
                         ("vehicle2", {"vehicle_inertia_scale": 2.0})):
        out[key] = study.build_case_model(study.StudyConfig(bg=0.0005, **changes), RATIO)[0]
    return out


@pytest.mark.parametrize("key", ["arm2", "arm06", "vehicle2"])
def test_statics_added_mass_and_drag_are_unchanged(models, key):
    base, scaled = models["base"], models[key]
    assert scaled.total_mass - scaled.fluid.rho * scaled.total_volume == pytest.approx(
        base.total_mass - base.fluid.rho * base.total_volume, abs=1e-12)
    rng = np.random.default_rng(20)
    for _ in range(5):
        q, v, _ = random_state(base, rng)
        g = base.restoring_forces(q)
        assert np.abs(g[3:]).max() > 1e-3  # the arm's posture moment
        # weight and buoyancy (~260 N each) cancel: round-off is relative to them
        np.testing.assert_allclose(scaled.restoring_forces(q), g, rtol=0,
                                   atol=1e-13 * base.total_mass * base.fluid.g)
        np.testing.assert_allclose(scaled.added_mass_matrix(q), base.added_mass_matrix(q),
                                   rtol=1e-14, atol=0)
        np.testing.assert_allclose(scaled.damping_forces(q, v), base.damping_forces(q, v),
                                   rtol=1e-14, atol=1e-14)


def test_arm_rigid_inertia_is_scaled(models):
    """M_RB = M_vehicle + k M_arm: the change is linear in k, the same arm part for both."""
    rng = np.random.default_rng(21)
    arm_mass = sum(row.mass for row in models["base"].bodies if row.name != "vehicle")
    assert models["arm2"].total_mass - models["base"].total_mass == pytest.approx(arm_mass)
    for _ in range(3):
        q, _, _ = random_state(models["base"], rng)
        base = models["base"].rigid_mass_matrix(q)
        arm_from_2 = models["arm2"].rigid_mass_matrix(q) - base
        arm_from_06 = (models["arm06"].rigid_mass_matrix(q) - base) / -0.4
        assert np.abs(arm_from_2).max() > 1e-3
        np.testing.assert_allclose(arm_from_06, arm_from_2, rtol=0, atol=1e-12)
        # the joint block is the arm's alone: it doubles
        np.testing.assert_allclose(models["arm2"].rigid_mass_matrix(q)[6:, 6:],
                                   2.0 * base[6:, 6:], rtol=1e-12)


def test_vehicle_rotational_inertia_is_scaled(models):
    rng = np.random.default_rng(22)
    assert models["vehicle2"].total_mass == pytest.approx(models["base"].total_mass, abs=1e-12)
    for _ in range(3):
        q, _, _ = random_state(models["base"], rng)
        change = models["vehicle2"].rigid_mass_matrix(q) - models["base"].rigid_mass_matrix(q)
        outside = change.copy()
        outside[3:6, 3:6] = 0.0
        assert np.abs(outside).max() < 1e-12
        # the vehicle's own inertia tensor about its G, rotated into {0}: trace unchanged
        lx, ly, lz = [float(x) for x in models["base"].description.links["vehicle"]
                      .inertia_L.diagonal()]
        assert np.trace(change[3:6, 3:6]) == pytest.approx(lx + ly + lz, rel=1e-12)


def test_bad_factors_are_refused():
    config = study.StudyConfig(bg=0.0005)
    from uvms_pin.presets import preset_to_urdf

    text = preset_to_urdf(config.base_preset)
    assert scale_rigid_inertia(text, fluid_density=1025.0) is text
    with pytest.raises(UVMSError, match="jaw_moving.*volume"):
        scale_rigid_inertia(text, fluid_density=1025.0, arm=0.5)
    with pytest.raises(UVMSError, match="arm must be finite and > 0, got nan"):
        scale_rigid_inertia(text, fluid_density=1025.0, arm=float("nan"))
    with pytest.raises(UVMSError, match="vehicle_rotational must be finite"):
        scale_rigid_inertia(text, fluid_density=1025.0, vehicle_rotational=0.0)


def test_switches_in_the_study_config():
    nominal = study.StudyConfig()
    for name in ("added_mass", "drag", "arm_inertia_scale", "vehicle_inertia_scale"):
        assert name not in nominal.params()  # old case files keep their names
    switched = study.StudyConfig(added_mass=False, arm_inertia_scale=2.0)
    assert switched.params()["added_mass"] is False
    assert switched.fingerprint != nominal.fingerprint
    assert study.StudyConfig.from_params(switched.params()) == switched
    uvms, _ = study.build_case_model(study.StudyConfig(added_mass=False, drag=False), 0.01)
    assert not uvms.hydro.added_mass and not uvms.hydro.drag
    with pytest.raises(UVMSError, match="added_mass must be True or False, got 0"):
        study.StudyConfig(added_mass=0)
    with pytest.raises(UVMSError, match="arm_inertia_scale must be finite and > 0, got -1"):
        study.StudyConfig(arm_inertia_scale=-1.0)
