"""Sensitivity study (issue 20): BG sweep regression, root search, CSV, moment balance."""

import math

import numpy as np
import pytest

import uvms_pin.studies.sensitivity as sens
import uvms_pin.studies.volume_ratio as study
from uvms_pin.errors import UVMSError
from uvms_pin.sim import Trajectory
from uvms_pin.studies.mechanism import TERMS, moment_series
from uvms_pin.sweep import CaseResult, InlineExecutor

# Short horizon so the test is fast: 4 s, dt 0.02 s, one 1 s-segment cycle from 0.5 s,
# search bracket to 10 %; everything else the trimmed variant's nominal assumptions.
SHORT = dict(duration=4.0, dt=0.02, output_dt=0.1, move_time=1.0, repeats=1,
             motion_start=0.5, tolerance=0.1)

# Measured on this branch (2026-12-16) with SHORT: BG -> (lower, upper) of the critical
# ratio. The search is deterministic (fixed RK4 steps), so the ends are reproduced to
# round-off; 1e-6 relative allows for a different BLAS.
BG_REGRESSION = {
    0.0: (0.05587522801329612, 0.06034858417858867),
    0.002: (0.08212174987490507, 0.08869639572726927),
    0.02: (0.24139433671435473, 0.2607203042817874),
}


@pytest.mark.slow
def test_bg_sweep_critical_ratios_regression(tmp_path):
    config = study.StudyConfig(**SHORT)
    mids = []
    for bg, (lower, upper) in BG_REGRESSION.items():
        point = sens.critical_bracket(sens.PARAMETERS["bg"].apply(config, bg), "bg", bg,
                                      tmp_path / "cases", InlineExecutor())
        assert point.lower == pytest.approx(lower, rel=1e-6)
        assert point.upper == pytest.approx(upper, rel=1e-6)
        assert point.upper / point.lower - 1 <= config.tolerance
        mids.append(point.midpoint)
    assert mids[0] < mids[1] < mids[2]  # a larger BG rights the vehicle more


def _fake_point(value, critical):
    """A bracket of 2 % width around ``critical(value)``, as the search would give."""
    c = critical(value)
    return sens.SensitivityPoint("bg", value, c / 1.01, c * 1.01, 4)


@pytest.mark.parametrize("critical", [
    lambda x: 0.01 * math.exp(40.0 * x),         # crosses 2.5 % at x = ln(2.5)/40
    lambda x: 0.05 / (1.0 + 100.0 * x) + 0.01,   # decreasing, crosses at x = 0.0233
])
def test_root_search_lands_inside_the_bracketing_sweep_values(critical):
    values = [0.0, 0.005, 0.02, 0.05]
    points = [_fake_point(x, critical) for x in values]
    calls = []

    def evaluate(x):
        calls.append(x)
        return _fake_point(x, critical)

    root = sens.find_root(points, evaluate, rtol=0.02, max_iterations=8)
    assert root.value is not None
    lo, hi = root.between
    assert lo <= root.value <= hi
    mids = [p.midpoint for p in points]
    i = values.index(lo)
    assert (mids[i] - 0.025) * (mids[i + 1] - 0.025) < 0  # the sweep brackets the root
    assert root.point.midpoint == pytest.approx(0.025, rel=0.02)
    assert all(lo <= x <= hi for x in calls)


def test_root_search_reports_no_root():
    points = [_fake_point(x, lambda x: 0.2 + x) for x in (0.0, 0.01, 0.02)]
    root = sens.find_root(points, lambda x: pytest.fail("no evaluation expected"))
    assert root.value is None and root.between is None


def _never_capsizes(case):
    ratio = case.params["ratio"]
    q = np.zeros((2, 11))
    q[:, 6] = 1.0
    z = np.zeros((2, 10))
    tr = Trajectory(t=np.array([0.0, 1.0]), q=q, v=z, a=z, tau=z,
                    kinetic_energy=np.zeros(2), potential_energy=np.zeros(2))
    return CaseResult({"ratio": ratio, "max_tilt_deg": 1.0, "max_abs_phi_deg": 1.0,
                       "max_abs_theta_deg": 1.0, "capsized": False}, tr)


def test_search_widening_past_max_ratio_runs_it_once(tmp_path, monkeypatch):
    # Regression: from 0.6, both widening points clamp to max_ratio 1.0; the search
    # sent the same case twice and the sweep refused the duplicate key.
    monkeypatch.setattr(study.cases, "run_case", _never_capsizes)
    config = study.StudyConfig()
    known = study.evaluate_ratios(config, [0.6], tmp_path, InlineExecutor(), False, "t")
    search = study.search_critical_ratio(config, known, tmp_path, InlineExecutor(),
                                         progress=False)
    assert search.upper is None and max(search.evaluated) == pytest.approx(1.0)


def test_sensitivity_csv_columns_and_reader(tmp_path):
    config = study.StudyConfig(**SHORT)
    points = {"bg": [sens.SensitivityPoint("bg", 0.0, 0.05, 0.06, 9),
                     sens.SensitivityPoint("bg", 0.05, None, None, 0, "why")]}
    result = sens.SensitivityResult(config, points, {}, [])
    path = sens.write_sensitivity_csv(result, tmp_path)[0]
    assert path.read_text().splitlines()[0] == \
        "parameter,value,unit,critical_ratio_lower,critical_ratio_upper,cases"
    rows = sens.read_sensitivity_csv(path)
    assert rows[0]["critical_ratio_upper"] == 0.06 and rows[1]["critical_ratio_lower"] is None
    path.write_text(path.read_text().replace("bg,0.0,m", "bg,nan,m"))
    with pytest.raises(UVMSError, match=r"sensitivity.csv: line 2: value .* 'nan'"):
        sens.read_sensitivity_csv(path)


def test_sensitivity_needs_the_trimmed_variant(tmp_path):
    with pytest.raises(UVMSError, match="variant='literal'"):
        sens.run_sensitivity(study.StudyConfig(variant="literal"), tmp_path, InlineExecutor())


def test_link_density_sets_the_link_masses():
    config = study.StudyConfig(link_density=1025.0)
    link = config.base_preset.link1
    assert link.mass == pytest.approx(1025.0 * link.volume)
    assert "link_density" not in study.StudyConfig().params()  # old case names kept
    with pytest.raises(UVMSError, match="link_density"):
        study.StudyConfig(link_density=-1.0)


def test_moment_terms_balance_the_vehicle_inertia():
    config = study.StudyConfig(**{**SHORT, "bg": 0.0005})
    trajectory = study.run_case(config.case(0.06)).trajectory
    series = moment_series(trajectory)
    total = sum(series[k] for k in TERMS)
    scale = max(np.abs(series[k]).max() for k in TERMS)
    assert scale > 1e-3
    np.testing.assert_allclose(total, series["inertia"], atol=1e-6 * scale)


@pytest.mark.slow
@pytest.mark.cli
def test_paper_command_writes_the_sensitivity_outputs(tmp_path):
    from uvms_pin.cli import main

    out = tmp_path / "paper"
    argv = ["paper", "--out", str(out), "--variants", "trimmed", "--duration", "3", "--dt",
            "0.02", "--move-time", "0.8", "--repeats", "1", "--tolerance", "0.25",
            "--sensitivity-tolerance", "0.25", "--workers", "1", "--quiet", "--no-html"]
    assert main(argv) == 0
    rows = sens.read_sensitivity_csv(out / "sensitivity.csv")
    assert {r["parameter"] for r in rows} == set(sens.PARAMETERS)
    assert sum(r["parameter"] == "bg" for r in rows) == len(sens.PARAMETERS["bg"].values)
    for name in (*sens.PARAMETERS, "tornado", "moments"):
        assert (out / f"sensitivity_{name}.png").stat().st_size > 1000, name
    report = (out / "report.md").read_text()
    assert "Which assumptions give the paper's 2.5 %" in report
    assert "Mechanism as BG -> 0" in (out / "sensitivity.md").read_text()
    assert main([*argv[:-1], "--no-sensitivity", "--out", str(tmp_path / "skip")]) == 0
    assert not (tmp_path / "skip" / "sensitivity.csv").exists()
