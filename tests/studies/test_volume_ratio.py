"""The paper's study: trend, critical-ratio search, and `uvms paper` end to end."""

import json

import numpy as np
import pytest

import uvms_pin.studies.volume_ratio as study
from uvms_pin.cli import main
from uvms_pin.sim import Trajectory
from uvms_pin.sweep import CaseResult, InlineExecutor

from helpers import check_figure_reads

SHORT = dict(duration=4.0, dt=0.02, output_dt=0.1, move_time=1.0, repeats=1, motion_start=0.5)


@pytest.mark.parametrize("variant", study.VARIANTS)
def test_larger_ratio_larger_peak_attitude(variant):
    config = study.StudyConfig(variant=variant, **SHORT)
    peaks = []
    for ratio in (config.sweep_ratios()[0], config.nominal_ratio, config.sweep_ratios()[-1]):
        summary = study.run_case(config.case(ratio)).summary
        peaks.append((summary["max_tilt_deg"], summary["max_abs_phi_deg"],
                      summary["max_abs_theta_deg"]))
    tilt = [p[0] for p in peaks]
    assert tilt[0] < tilt[1] < tilt[2]
    assert peaks[2][2] > peaks[0][2]  # pitch too
    assert not any(s > 90 for s in tilt)


def test_trimmed_case_starts_in_equilibrium():
    config = study.StudyConfig(variant="trimmed", **SHORT)
    uvms, preset = study.build_case_model(config, config.nominal_ratio)
    assert uvms.total_mass == pytest.approx(uvms.fluid.rho * uvms.total_volume, rel=1e-12)
    h = uvms.nonlinear_effects(uvms.neutral(), np.zeros(uvms.nv))
    np.testing.assert_allclose(h[:6], 0.0, atol=1e-9)
    assert preset.vehicle_com[2] < 0  # ballast low


def test_vehicle_scaling_gives_the_ratio():
    config = study.StudyConfig()
    for ratio in (0.003, 0.01, 0.2):
        uvms, preset = study.build_case_model(config, ratio)
        vehicle = uvms.bodies["vehicle"].volume
        assert (uvms.total_volume - vehicle) / vehicle == pytest.approx(ratio, rel=1e-12)


def fake_case(case):
    """Capsizes above a volume ratio of 3.1 %, with a peak growing with the ratio."""
    ratio = case.params["ratio"]
    t = np.array([0.0, 1.0])
    q = np.zeros((2, 11))
    q[:, 6] = 1.0
    z = np.zeros((2, 10))
    tr = Trajectory(t=t, q=q, v=z, a=z, tau=z, kinetic_energy=np.zeros(2),
                    potential_energy=np.zeros(2))
    peak = 90.0 * ratio / 0.031
    return CaseResult({"ratio": ratio, "max_tilt_deg": peak, "max_abs_phi_deg": peak,
                       "max_abs_theta_deg": peak, "capsized": ratio > 0.031}, tr)


def test_critical_search_brackets_to_tolerance(tmp_path, monkeypatch):
    monkeypatch.setattr(study.cases, "run_case", fake_case)
    config = study.StudyConfig(tolerance=0.01)
    result = study.run_study(config, tmp_path, InlineExecutor(), progress=False)
    search = result.search
    assert search.converged
    assert search.lower < 0.031 < search.upper
    assert search.upper / search.lower - 1 <= 0.01
    # every evaluated ratio is a saved case
    assert len(list((tmp_path / "cases").glob("*.npz"))) == len(search.evaluated)


def test_critical_search_reports_no_capsize(tmp_path, monkeypatch):
    monkeypatch.setattr(study.cases, "run_case", fake_case)
    config = study.StudyConfig(max_ratio=0.02)
    search = study.run_study(config, tmp_path, InlineExecutor(), progress=False).search
    assert search.upper is None
    assert max(search.evaluated) == pytest.approx(0.02)


@pytest.mark.slow
@pytest.mark.cli
def test_paper_command_end_to_end_and_rerun_resumes(tmp_path, capsys):
    out = tmp_path / "paper"
    argv = ["paper", "--out", str(out), "--duration", "3", "--dt", "0.02", "--move-time", "0.8",
            "--repeats", "1", "--tolerance", "0.25", "--workers", "1", "--quiet",
            "--no-sensitivity"]  # the sensitivity part has its own test (test_sensitivity.py)
    assert main(argv) == 0
    printed = capsys.readouterr().out
    assert "critical volume ratio" in printed
    for name in ("fig40_6_trimmed.png", "fig40_6_literal.png", "attitude_trimmed.csv",
                 "critical_search.png", "critical_search_literal.csv", "report.md",
                 "summary.json"):
        assert (out / name).is_file(), name
    header = (out / "attitude_trimmed.csv").read_text().splitlines()[0].split(",")
    assert header[0] == "t_s" and len(header) == 11
    summary = json.loads((out / "summary.json").read_text())
    assert set(summary["variants"]) == {"trimmed", "literal"}
    report = (out / "report.md").read_text()
    assert "2.5 %" in report and "trimmed" in report and "literal" in report
    cases = sorted(p.name for p in (out / "cases").glob("*.npz"))
    stamps = {p: p.stat().st_mtime_ns for p in (out / "cases").glob("*.npz")}
    assert main(argv) == 0  # rerun: everything is loaded, nothing recomputed
    assert sorted(p.name for p in (out / "cases").glob("*.npz")) == cases
    assert all(p.stat().st_mtime_ns == stamps[p] for p in stamps)


# ------------------------------------------------------------------ figures (issue 18)
def rolling_over(case):
    """A vehicle that rolls over past 180 deg above 1.1 % (the literal panel's narrow range)."""
    import pinocchio as pin

    ratio = case.params["ratio"]
    roll_deg = np.linspace(0.0, 195.0 if ratio > 0.011 else 10.0, 40)
    q = np.zeros((roll_deg.size, 11))
    for k, r in enumerate(np.radians(roll_deg)):
        q[k, 3:7] = pin.Quaternion(pin.utils.rpyToMatrix(r, 0.0, 0.0)).coeffs()
    z = np.zeros((roll_deg.size, 10))
    tr = Trajectory(t=np.linspace(0, 1, roll_deg.size), q=q, v=z, a=z, tau=z,
                    kinetic_energy=np.zeros(roll_deg.size),
                    potential_energy=np.zeros(roll_deg.size))
    summary = {"ratio": ratio, **study.attitude_peaks(tr)}
    summary["capsized"] = summary["max_tilt_deg"] > 90.0
    return CaseResult(summary, tr)


def test_attitude_peaks_stay_in_their_ranges():
    """Issue 18: max |phi| was 195 deg (unwrapped) while the tilt stayed <= 180 deg."""
    tr = rolling_over(study.StudyConfig().case(0.02)).trajectory
    assert np.degrees(tr.euler_zyx[:, 0]).max() == pytest.approx(195.0)  # unwrapped
    peaks = study.attitude_peaks(tr)
    assert peaks["max_abs_phi_deg"] == pytest.approx(180.0, abs=1e-6)
    assert peaks["max_tilt_deg"] == pytest.approx(180.0, abs=1e-6)
    assert 0.0 <= peaks["max_abs_theta_deg"] <= 90.0


@pytest.mark.slow
def test_search_figure_reads(tmp_path, monkeypatch):
    """Both panels have more than one labelled tick on each axis, and no angle > 180 deg."""
    monkeypatch.setattr(study.cases, "run_case", rolling_over)
    results = [study.run_study(study.StudyConfig(variant=v, tolerance=0.05, min_ratio=0.008,
                                                 max_ratio=0.02), tmp_path / v,
                               InlineExecutor(), progress=False) for v in study.VARIANTS]
    fig = study.search_figure(results)
    check_figure_reads(fig)
    for ax in fig.axes:
        for line in ax.get_lines():
            y = np.asarray(line.get_ydata(), dtype=float)
            if line.get_label().startswith("max"):
                assert np.all((y >= 0) & (y <= 180)), line.get_label()


@pytest.mark.slow
def test_fig40_6_figure_reads(tmp_path, monkeypatch):
    monkeypatch.setattr(study.cases, "run_case", rolling_over)
    config = study.StudyConfig(ratio_changes=(-0.2, 0.0, 3.0))  # the last one rolls over
    result = study.run_study(config, tmp_path, InlineExecutor(), critical=False,
                             progress=False)
    fig = study.fig40_6_figure(result)
    check_figure_reads(fig)
    roll = np.concatenate([line.get_ydata() for line in fig.axes[0].get_lines()])
    pitch = np.concatenate([line.get_ydata() for line in fig.axes[1].get_lines()])
    assert np.all(np.abs(roll) <= 180.0) and roll.max() > 170.0
    assert np.all(np.abs(pitch) <= 90.0)
