"""``uvms plan`` (uvms_pin/studies/plan): a run writes every file, its report from its numbers.

The quick run (``--quick``: 1.5 s, 30 knots, a 0.2 m reach, a 0.2 s MPC horizon at 50 Hz)
is the CI-sized version of the issue's 3 s, 100-knot task; it checks what the full run
reports: the plan converges and reaches the target with the vehicle on station, the
open-loop replay in the simulator follows the plan, and both MPC runs are reported.
"""

from __future__ import annotations

import json

import numpy as np
import pytest

pytest.importorskip("crocoddyl")

from uvms_pin.cli import main  # noqa: E402
from uvms_pin.sim import Trajectory  # noqa: E402
from uvms_pin.studies.plan import PlanConfig, PlanError  # noqa: E402

pytestmark = [pytest.mark.slow, pytest.mark.xdist_group("plan")]


@pytest.fixture(scope="module")
def quick_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("plan")
    assert main(["plan", "--quick", "--quiet", "--out", str(out)]) == 0
    return out, json.loads((out / "summary.json").read_text())


@pytest.mark.slow
@pytest.mark.cli
def test_quick_run_writes_every_file(quick_run):
    out, summary = quick_run
    for name in ("plan.npz", "plan_replay.npz", "mpc_current.npz", "mpc_still.npz",
                 "mpc_switch.npz", "plan.png", "mpc.png", "plan.html", "summary.json", "report.md"):
        assert (out / name).is_file() and (out / name).stat().st_size > 0, name
    assert set(summary["files"].values()) == {
        "plan.npz", "plan_replay.npz", "mpc_current.npz", "mpc_still.npz", "mpc_switch.npz",
        "plan.png", "mpc.png", "plan.html", "summary.json", "report.md"}
    replay = Trajectory.load(out / "plan_replay.npz")
    assert replay.meta["fluid"]["current"] == [-0.3, 0.0, 0.0]
    assert Trajectory.load(out / "mpc_still.npz").meta["fluid"]["current"] == [0.0, 0.0, 0.0]


@pytest.mark.cli
def test_the_plan_reaches_the_target_on_station(quick_run):
    _, summary = quick_run
    plan = summary["plan"]
    assert plan["converged"] and plan["iterations"] <= 50
    assert plan["final_tip_error_m"] < 5e-3
    assert plan["station_within_tolerance"] and plan["max_station_error_m"] < 0.05
    assert plan["thrust_within_limits"]
    offset = np.subtract(plan["target_m"], plan["tip_start_m"])
    np.testing.assert_allclose(offset, [0.2, 0.0, -0.2], atol=1e-12)


@pytest.mark.cli
def test_the_open_loop_replay_follows_the_plan(quick_run):
    _, summary = quick_run
    assert summary["replay"]["tip_error_max_m"] <= 0.01
    assert summary["replay"]["knot_step_tip_error_max_m"] <= 0.01


@pytest.mark.cli
def test_both_mpc_runs_are_reported(quick_run):
    _, summary = quick_run
    for key in ("mpc_current", "mpc_still"):
        m = summary[key]
        assert m["steps"] == 75 and m["control_period_ms"] == pytest.approx(20.0)
        assert 0.0 <= m["tip_error_rms_m"] <= m["tip_error_max_m"] < 0.2


@pytest.mark.cli
def test_the_solve_times_and_the_switched_current_are_reported(quick_run):
    out, summary = quick_run
    switch = summary["mpc_switch"]
    assert switch["current_switch_time_s"] == 0.75 and switch["switch_settle_s"] == 2.0
    assert switch["steps"] == 162 and switch["observer"]
    assert summary["current_switch_tip_error_after_settle_m"] == (
        switch["current_switch_tip_error_after_settle_m"])
    assert 0.0 < switch["current_switch_tip_error_after_settle_m"] < 0.05
    times = np.concatenate([np.load(out / "mpc_switch.npz")["solve_s"]])
    assert summary["mpc_solves"] == 75 + 75 + 162 and summary["control_period_s"] == 0.02
    assert 0 < summary["mpc_solve_p50_s"] <= summary["mpc_solve_p95_s"] <= (
        summary["mpc_solve_max_s"])
    assert summary["mpc_solve_max_s"] >= times.max()
    for key in ("mpc_current", "mpc_still", "mpc_switch"):
        m = summary[key]
        assert m["mpc_solve_p50_s"] <= m["mpc_solve_p95_s"] <= m["mpc_solve_max_s"]
        assert m["mpc_solve_max_s"] == pytest.approx(1e-3 * m["solve_ms_max"])
    report = (out / "report.md").read_text()
    assert f"p95 {1e3 * summary['mpc_solve_p95_s']:.3g} ms" in report
    assert f"{1e3 * switch['current_switch_tip_error_at_settle_m']:.3g} mm" in report


@pytest.mark.cli
def test_the_report_is_built_from_the_summary(quick_run):
    out, summary = quick_run
    report = (out / "report.md").read_text()
    assert "`--quick` smoke run" in report
    assert f"{summary['plan']['iterations']} (converged: True)" in report
    assert f"{1e3 * summary['replay']['tip_error_max_m']:.3g} mm" in report
    assert f"{1e3 * summary['mpc_current']['tip_error_rms_m']:.3g} mm" in report


@pytest.mark.cli
def test_bad_options_are_one_line_errors(capsys):
    assert main(["plan", "--knots", "0"]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("uvms plan: error: argument --knots") and "\n" not in err
    with pytest.raises(PlanError, match="integrator must be one of"):
        PlanConfig(integrator="midpoint")
    with pytest.raises(PlanError, match="whole multiple of sim_dt"):
        PlanConfig(sim_dt=0.007)
    with pytest.raises(PlanError, match="target_offset must be 3 finite numbers"):
        PlanConfig(target_offset=(0.4, np.nan, 0.0))
    with pytest.raises(PlanError, match="mpc_horizon 0.01 s is shorter than one control period"):
        PlanConfig(mpc_horizon=0.01)
    with pytest.raises(PlanError, match="current_switch_time 3 s must be within the horizon 3 s"):
        PlanConfig(current_switch_time=3.0)
    with pytest.raises(PlanError, match="mpc_observer must be True or False, got 1"):
        PlanConfig(mpc_observer=1)
    with pytest.raises(PlanError, match="observer_time_constant must be a positive finite"):
        PlanConfig(observer_time_constant=0.0)
