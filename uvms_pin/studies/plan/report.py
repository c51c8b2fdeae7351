"""Plots and report of ``uvms plan`` (:mod:`uvms_pin.studies.plan`).

The report is built from ``summary.json`` alone: every number in it is one the run
wrote there.
"""

from __future__ import annotations

import io
import json
from pathlib import Path
from typing import Any

import numpy as np

from uvms_pin._files import atomic_write_bytes, atomic_write_text
from uvms_pin.studies.locks import locks_text

__all__ = ["plot_plan", "plot_mpc", "write_report"]


def _save(fig: Any, path: Path) -> Path:
    import matplotlib.pyplot as plt

    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=110)
    plt.close(fig)
    return atomic_write_bytes(path, buffer.getvalue())


def _figure(rows: int, cols: int, size: tuple[float, float]) -> tuple[Any, Any]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt.subplots(rows, cols, figsize=size, squeeze=False)


def plot_plan(plan: Any, replay_error: np.ndarray, config: Any, path: Path) -> Path:
    """The planned reach: tip path, vehicle displacement, thrust, joint torques, replay."""
    fig, ax = _figure(2, 2, (11, 7))
    t = plan.t
    for i, name in enumerate("xyz"):
        ax[0, 0].plot(t, plan.tip[:, i], label=f"tip {name}")
        ax[0, 0].axhline(plan.target[i], ls=":", lw=0.8, color=f"C{i}")
    ax[0, 0].set(xlabel="t [s]", ylabel="jaw tip p_W [m]", title="planned tip (dotted: target)")
    ax[0, 0].legend(fontsize=8)
    station = 1e3 * np.linalg.norm(plan.xs[:, :3] - plan.xs[0, :3], axis=1)
    ax[0, 1].plot(t, station, label="plan: vehicle from its start")
    ax[0, 1].plot(t, 1e3 * replay_error, label="open-loop replay: tip from the plan")
    ax[0, 1].axhline(1e3 * config.station_tolerance, ls=":", color="k", lw=0.8,
                     label="station tolerance")
    ax[0, 1].set(xlabel="t [s]", ylabel="[mm]", yscale="symlog",
                 title="vehicle displacement and replay error")
    ax[0, 1].legend(fontsize=8)
    n = len(plan.force_limits[0])
    ax[1, 0].step(t[:-1], plan.us[:, :n], where="post")
    ax[1, 0].set(xlabel="t [s]", ylabel="thrust [N]", title=f"{n} thruster forces")
    ax[1, 1].step(t[:-1], plan.us[:, n:], where="post")
    ax[1, 1].set(xlabel="t [s]", ylabel="torque [N m]", title="joint torques")
    fig.tight_layout()
    return _save(fig, path)


def plot_mpc(runs: list[Any], config: Any, path: Path) -> Path:
    """Tip tracking error and vehicle displacement of the MPC runs, and solve times."""
    fig, ax = _figure(1, 3, (14, 4))
    for run in runs:
        ax[0, 0].plot(run.t, 1e3 * run.tip_error, label=f"plant: {run.label}")
        ax[0, 1].plot(run.t, 1e3 * run.station_error, label=f"plant: {run.label}")
        ax[0, 2].plot(run.t[:-1], 1e3 * run.solve_s, label=f"plant: {run.label}")
    ax[0, 0].set(xlabel="t [s]", ylabel="[mm]", title="tip distance from the planned path")
    ax[0, 1].axhline(1e3 * config.station_tolerance, ls=":", color="k", lw=0.8)
    ax[0, 1].set(xlabel="t [s]", ylabel="[mm]", title="vehicle distance from its start")
    ax[0, 2].axhline(1e3 * config.control_dt, ls=":", color="k", lw=0.8,
                     label="control period")
    ax[0, 2].set(xlabel="t [s]", ylabel="[ms]", title="MPC solve time per step")
    for a in ax[0]:
        a.legend(fontsize=8)
    fig.tight_layout()
    return _save(fig, path)


def _bound(limit: float | None, unbounded: str) -> str:
    """A force limit of the summary [N]; ``null`` (an unbounded thruster) as ``unbounded``."""
    return unbounded if limit is None else f"{limit:.3g}"


def _mm(x: float) -> str:
    return f"{1e3 * x:.3g} mm"


def _switch_lines(s: dict[str, Any]) -> list[str]:
    """The switched-current run and the solve times against the period."""
    lines = []
    if "mpc_switch" in s:
        w = s["mpc_switch"]
        lines += [
            f"Current switched on at {w['current_switch_time_s']:g} s (mid-reach; the plant "
            "is handed over to a Simulator with the current): largest tip error after it "
            f"{_mm(w['current_switch_tip_error_max_m'])}, "
            f"{w['switch_settle_s']:g} s after it {_mm(w['current_switch_tip_error_at_settle_m'])}"
            f", largest from then on {_mm(w['current_switch_tip_error_after_settle_m'])} "
            f"(issue 30: below 5 mm: "
            f"{'met' if w['current_switch_tip_error_after_settle_m'] < 5e-3 else 'NOT met'}).",
            ""]
    if "mpc_solve_p95_s" in s:
        lines += [
            f"MPC solve times, all {s['mpc_solves']} solves: p50 "
            f"{1e3 * s['mpc_solve_p50_s']:.3g} ms, p95 {1e3 * s['mpc_solve_p95_s']:.3g} ms, "
            f"max {1e3 * s['mpc_solve_max_s']:.3g} ms against the period "
            f"{1e3 * s['control_period_s']:.3g} ms ({s['mpc_solves_over_period']} over it; "
            "the simulation waits for the solve, so this is not a real-time run).", ""]
    return lines


def write_report(out: Path) -> Path:
    """``report.md`` from ``out/summary.json``."""
    s = json.loads((out / "summary.json").read_text(encoding="utf-8"))
    c, p, r = s["config"], s["plan"], s["replay"]
    lines = ["# uvms plan: a reach planned with Crocoddyl, closed by MPC", ""]
    if s["quick"]:
        lines += ["**A `--quick` smoke run** (shorter horizon and reach, one FDDP iteration "
                  "per MPC step): not the issue's task.", ""]
    lines += [
        f"Model `{s['model']}` (8 thrusters: all six vehicle directions). Current "
        f"{c['current']} m/s (world frame), water {c['fluid_density']} kg/m^3. Horizon "
        f"{c['horizon']} s in {c['knots']} knots of {s['dt_s']:.3g} s, Crocoddyl "
        f"{c['integrator'].upper()}, "
        "FDDP. Jaw tip start "
        f"{np.round(p['tip_start_m'], 4).tolist()} m, target "
        f"{np.round(p['target_m'], 4).tolist()} m (offset {c['target_offset']} m).",
        "",
        f"Joints {', '.join(s['joint_names'])}; locked: "
        f"{locks_text(s['locked_joints'], c['locked_joints'])}.",
        "",
        "## Plan",
        "",
        "| quantity | value |",
        "|---|---|",
        f"| FDDP iterations | {p['iterations']} (converged: {p['converged']}) |",
        f"| time per iteration | {p['iteration_ms']:.1f} ms |",
        f"| final tip error | {_mm(p['final_tip_error_m'])} |",
        f"| vehicle displacement, largest | {_mm(p['max_station_error_m'])} "
        f"(tolerance {_mm(c['station_tolerance'])}: "
        f"{'met' if p['station_within_tolerance'] else 'NOT met'}) |",
        f"| largest thruster force | {p['max_abs_thrust_n']:.3g} N (limits "
        f"{_bound(p['force_limits_n'][0], '-inf')} .. {_bound(p['force_limits_n'][1], 'inf')}"
        " N: "
        f"{'within' if p['thrust_within_limits'] else 'NOT within'}) |",
        f"| thrust impulse, sum over thrusters | {p['thrust_impulse_ns']:.3g} N s |",
        f"| largest joint torque | {p['max_abs_joint_torque_nm']:.3g} N m |",
        "",
        "## Open-loop replay in the simulator (with the current)",
        "",
        "The planned forces (as thruster commands through the inverse thrust curves) and "
        "joint torques held over each knot, `Simulator` RKMK4:",
        "",
        f"* step {r['sim_dt_s']} s: largest tip distance from the plan "
        f"{_mm(r['tip_error_max_m'])}, at the end {_mm(r['tip_error_final_m'])};",
        f"* one RKMK4 step per knot ({s['dt_s']:.3g} s, the step of the plan's integrator): "
        f"largest {_mm(r['knot_step_tip_error_max_m'])}.",
        "",
    ]
    if "mpc_current" in s:
        lines += [
            f"## MPC at {c['mpc_rate']} Hz, the current unknown to the controller",
            "",
            f"Horizon {c['mpc_horizon']} s, {c['mpc_iterations']} FDDP iteration(s) per step, "
            "warm started (`uvms_pin.control.MPC`); the controller's model has no current"
            + (f"; a disturbance observer (time constant {c['observer_time_constant']} s) "
               "estimates its generalized force." if c.get("mpc_observer") else "."),
            "",
            "| plant | tip error RMS | tip error max | at the end | vehicle max | "
            "solve median / max | saturated steps |",
            "|---|---|---|---|---|---|---|",
        ]
        for key, label in (("mpc_current", "with the current"),
                           ("mpc_still", "still water"), ("mpc_switch", "current switched on")):
            if key not in s:
                continue
            m = s[key]
            lines.append(
                f"| {label} | {_mm(m['tip_error_rms_m'])} | {_mm(m['tip_error_max_m'])} | "
                f"{_mm(m['tip_error_final_m'])} | {_mm(m['max_station_error_m'])} | "
                f"{m['solve_ms_median']:.3g} / {m['solve_ms_max']:.3g} ms (period "
                f"{m['control_period_ms']:.3g} ms) | {m['saturated_steps']} of "
                f"{m['steps']} |")
        lines.append("")
        lines += _switch_lines(s)
    lines += ["## Files", ""]
    lines += [f"* `{name}`" for name in sorted(set(s["files"].values()))]
    lines += ["", f"Wall time of the run: {s['wall_s']:.1f} s.", ""]
    return atomic_write_text(out / "report.md", "\n".join(lines))
