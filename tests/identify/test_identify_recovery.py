"""Synthetic recovery: trials simulated with known parameters plus IMU noise are identified
back to within 3 standard errors, on the bundled model and on a second model; an
undetermined parameter is reported as such."""

from __future__ import annotations

import numpy as np
import pytest
from synthetic import ROV2, measure, problem_for, synthetic_setup

from uvms_pin import UVMS
from uvms_pin.identify.fit import fit, identifiability
from uvms_pin.identify.problem import stacked_residuals
from uvms_pin.presets.bundled import resolve_model

pytestmark = pytest.mark.slow


def _recover(uvms: UVMS, truth_factor: dict[str, float], extra: tuple[str, ...] = ()):
    from synthetic import catalog

    cat = catalog(uvms)
    truth = {}
    for name, f in truth_factor.items():
        spec = cat[name]
        truth[name] = spec.prior * f if spec.scale == "log" else spec.prior + f
    names = [*truth_factor, *extra]
    setups = [synthetic_setup(uvms, f"synthetic-{k}", 12.0, seed=k) for k in range(3)]
    problem = problem_for(uvms, [n for n in names if n in truth], setups)
    measured = measure(problem, truth, seed=11)
    problem = problem_for(uvms, names, measured)
    result = fit(problem.fitted, lambda x: stacked_residuals(problem, x), problem.evaluate)
    ident = identifiability(problem.fitted, result.r, result.J)
    return problem, truth, result, ident


def _check_within_3_se(problem, truth, result, ident) -> None:
    for k, spec in enumerate(problem.fitted):
        if spec.name not in truth:
            continue
        x_true = spec.coordinate(truth[spec.name])
        assert ident.determined[k], spec.name
        assert abs(result.x[k] - x_true) <= 3.0 * ident.std[k], (
            spec.name, result.x[k], x_true, ident.std[k])


def test_bundled_model_is_recovered_within_3_standard_errors() -> None:
    uvms = UVMS.from_urdf(resolve_model("bluerov2_heavy_alpha5"))
    truth = {"cob_x": 0.003, "cob_z": 0.006, "volume": 1.15, "linear_damping_pitch": 1.4,
             "quadratic_damping_roll": 0.7, "imu_pitch": 0.01}
    _check_within_3_se(*_recover(uvms, truth))


def test_second_model_is_recovered_and_an_undetermined_parameter_is_reported() -> None:
    uvms = UVMS.from_urdf(ROV2)
    truth = {"cob_z": 0.012, "com_x": -0.004, "added_inertia_pitch": 1.3,
             "linear_damping_pitch": 0.6, "drag_upper": 1.4}
    problem, truth_values, result, ident = _recover(uvms, truth, extra=("added_inertia_yaw",))
    _check_within_3_se(problem, truth_values, result, ident)
    k = problem.names.index("added_inertia_yaw")
    assert not ident.determined[k]
    assert np.isfinite(ident.std).all()
