"""The parameter catalog, its bounds, the fit coordinates, the folds and the model at values."""

from __future__ import annotations

import math

import numpy as np
import pytest
from synthetic import ROV2, catalog

from uvms_pin import UVMS
from uvms_pin.identify import IdentifyError, fold_split
from uvms_pin.identify.model_at import ParametrizedModel
from uvms_pin.identify.parameters import select, with_bounds
from uvms_pin.presets.bundled import resolve_model


@pytest.fixture(scope="module")
def bundled() -> UVMS:
    return UVMS.from_urdf(resolve_model("bluerov2_heavy_alpha5"))


def test_the_bundled_model_offers_every_parameter_of_the_issue(bundled) -> None:
    cat = catalog(bundled)
    for name in ("cob_x", "cob_y", "cob_z", "com_x", "com_y", "com_z", "volume",
                 "linear_damping_roll", "linear_damping_pitch", "linear_damping_yaw",
                 "quadratic_damping_roll", "quadratic_damping_pitch", "quadratic_damping_yaw",
                 "added_inertia_roll", "added_inertia_pitch", "added_inertia_yaw",
                 "arm_volume_scale", "imu_roll", "imu_pitch", "imu_yaw", "clock_shift"):
        assert name in cat, name
    drags = [n for n in cat if n.startswith("drag_")]
    assert len(drags) == 5 and "drag_alpha_wrist_link" in drags
    assert cat["cob_z"].prior == pytest.approx(0.02)
    assert cat["quadratic_damping_pitch"].prior == pytest.approx(1.55)
    for spec in cat.values():
        assert spec.lower <= spec.prior <= spec.upper and spec.unit and spec.meaning


def test_positive_parameters_stay_positive_for_every_coordinate(bundled) -> None:
    cat = catalog(bundled)
    for spec in cat.values():
        if spec.scale == "log":
            for x in (-50.0, -3.0, 0.0, 3.0):
                assert spec.value(x) > 0.0
        assert spec.value(spec.coordinate(spec.prior)) == pytest.approx(spec.prior)
        x, h = 0.3, 1e-6
        slope = (spec.value(x + h) - spec.value(x - h)) / (2 * h)
        assert spec.slope(x) == pytest.approx(slope, rel=1e-8)


@pytest.mark.parametrize("bounds, message", [
    ({"cob_q": (0.0, 1.0)}, "unknown parameter 'cob_q'"),
    ({"cob_z": (0.03, 0.05)}, "excludes the prior"),
    ({"volume": (0.0, 1.0)}, "must be > 0"),
    ({"cob_z": (0.05, 0.01)}, "LOW < HIGH"),
    ({"cob_z": (-math.inf, 1.0)}, "LOW < HIGH"),
])
def test_bad_bounds_are_refused(bundled, bounds, message) -> None:
    with pytest.raises(IdentifyError, match=message):
        with_bounds(catalog(bundled), bounds)


def test_bounds_replace_the_defaults_and_select_keeps_the_catalog_order(bundled) -> None:
    cat = with_bounds(catalog(bundled), {"cob_z": (0.0, 0.04)})
    assert (cat["cob_z"].lower, cat["cob_z"].upper) == (0.0, 0.04)
    assert [s.name for s in select(cat, ["volume", "cob_z"])] == ["cob_z", "volume"]
    with pytest.raises(IdentifyError, match="it offers: cob_x"):
        select(cat, ["drag_nothing"])


def test_a_model_offers_only_what_it_has_and_what_can_be_written() -> None:
    data = ROV2.parents[1]
    rexrov = catalog(UVMS.from_urdf(data / "rexrov_uuv.urdf"))  # a vehicle alone
    assert not [n for n in rexrov if n.startswith("drag_") or n == "arm_volume_scale"]
    assert "volume" in rexrov and "cob_z" in rexrov  # the UUV block holds them
    tethys = UVMS.from_urdf(data / "tethys_gz.urdf")
    cat = catalog(tethys)
    model = ParametrizedModel(tethys, list(cat.values()))
    # gz-sim takes a link's volume and centre of buoyancy from its shapes: not writable,
    # so the identification does not offer them (identify.run.Session)
    assert not model.writable(cat["volume"]) and not model.writable(cat["cob_z"])
    assert model.writable(cat["added_inertia_pitch"]) and model.writable(cat["clock_shift"])


def test_folds_deal_the_sorted_trials_and_refuse_bad_k() -> None:
    assert fold_split(["c", "a", "b", "d"], 2) == [["a", "c"], ["b", "d"]]
    for k in (1, 5):
        with pytest.raises(IdentifyError, match=f"--folds {k}"):
            fold_split(["a", "b", "c", "d"], k)


def test_the_model_at_values_is_the_written_description_read_again() -> None:
    uvms = UVMS.from_urdf(ROV2)
    cat = catalog(uvms)
    model = ParametrizedModel(uvms, list(cat.values()))
    values = {n: s.prior for n, s in cat.items()}
    values.update(cob_z=0.041, volume=0.0221, drag_fore=1.5, com_x=0.004,
                  added_inertia_pitch=0.5, quadratic_damping_roll=3.1, arm_volume_scale=1.2,
                  imu_pitch=0.01, clock_shift=0.1)
    at = model.model_at(values)
    again = UVMS.from_urdf_text(model.text_at(values))
    q = uvms.integrate(uvms.neutral(), np.linspace(-0.2, 0.3, uvms.nv))
    v = np.linspace(0.3, -0.2, uvms.nv)
    np.testing.assert_allclose(again.mass_matrix(q), at.mass_matrix(q), rtol=0, atol=1e-13)
    np.testing.assert_allclose(again.nonlinear_effects(q, v), at.nonlinear_effects(q, v),
                               rtol=0, atol=1e-12)
    assert again.bodies["hull"].center_of_buoyancy_L[2] == pytest.approx(0.041)
    assert again.bodies["upper"].volume == pytest.approx(0.00055 * 1.2)
    assert again.measurement.clock_shift == pytest.approx(0.1)
    assert not np.allclose(at.nonlinear_effects(q, v), uvms.nonlinear_effects(q, v))


def test_a_volume_from_the_shapes_is_offered_and_written() -> None:
    """arm6's links have shapes and no <volume>: the identified volume is written in
    <hydrodynamics> and read back."""
    uvms = UVMS.from_urdf(ROV2.parents[1] / "arm6.urdf")
    cat = catalog(uvms)
    assert cat["volume"].prior == pytest.approx(uvms.bodies["base"].volume)
    model = ParametrizedModel(uvms, list(cat.values()))
    values = {n: s.prior for n, s in cat.items()}
    at = model.model_at({**values, "volume": 1.1 * cat["volume"].prior,
                         "arm_volume_scale": 1.5})
    assert at.bodies["base"].volume == pytest.approx(1.1 * uvms.bodies["base"].volume)
    assert at.bodies["l2"].volume == pytest.approx(1.5 * uvms.bodies["l2"].volume)
