"""``uvms plan`` without its parser: plan, replay, MPC, and every file (:func:`run_plan`)."""

from __future__ import annotations

import sys
import time
from dataclasses import asdict
from pathlib import Path
from typing import Any

import numpy as np

from uvms_pin._files import atomic_write_bytes, atomic_write_text, json_text
from uvms_pin.studies.plan import report as plan_report
from uvms_pin.studies.plan.closed_loop import MPCRun, replay_open_loop, run_mpc
from uvms_pin.studies.plan.config import FloatArray, PlanConfig, PlanError
from uvms_pin.studies.plan.problem import PlanSolution, build_plant, solve_plan

__all__ = ["run_plan"]


# ------------------------------------------------------------------ the run
def _bound(limit: float) -> float | None:
    """A force limit for JSON: None (``null``) for an unbounded thruster's infinite one."""
    return float(limit) if np.isfinite(limit) else None


def _plan_summary(config: PlanConfig, plan: PlanSolution, nq: int) -> dict[str, Any]:
    n = len(plan.force_limits[0])
    forces, torques = plan.us[:, :n], plan.us[:, n:]
    station = np.linalg.norm(plan.xs[:, :3] - plan.xs[0, :3], axis=1)
    lower, upper = plan.force_limits
    return {
        "iterations": plan.iterations,
        "converged": plan.converged,
        "solve_s": plan.solve_s,
        "iteration_ms": 1e3 * plan.iteration_s,
        "cost": plan.cost,
        "tip_start_m": plan.tip[0].tolist(),
        "target_m": plan.target.tolist(),
        "final_tip_error_m": float(np.linalg.norm(plan.tip[-1] - plan.target)),
        "max_station_error_m": float(station.max()),
        "station_within_tolerance": bool(station.max() <= config.station_tolerance),
        "max_abs_thrust_n": float(np.abs(forces).max()),
        "thrust_within_limits": bool(np.all(forces >= lower) and np.all(forces <= upper)),
        "force_limits_n": [_bound(lower.min()), _bound(upper.max())],
        "max_abs_joint_torque_nm": float(np.abs(torques).max()),
        "thrust_impulse_ns": float(np.abs(forces).sum() * config.dt),
        "final_joints_rad": plan.xs[-1, 7:nq].tolist(),
    }


def _mpc_summary(run: MPCRun, config: PlanConfig) -> dict[str, Any]:
    return {
        "tip_error_rms_m": float(np.sqrt(np.mean(run.tip_error ** 2))),
        "tip_error_max_m": float(run.tip_error.max()),
        "tip_error_final_m": float(run.tip_error[-1]),
        "max_station_error_m": float(run.station_error.max()),
        "station_within_tolerance": bool(run.station_error.max() <= config.station_tolerance),
        "solve_ms_median": float(1e3 * np.median(run.solve_s)),
        "solve_ms_max": float(1e3 * run.solve_s.max()),
        "control_period_ms": 1e3 * config.control_dt,
        "mpc_solve_p50_s": run.stats.p50_s,
        "mpc_solve_p95_s": run.stats.p95_s,
        "mpc_solve_max_s": run.stats.max_s,
        "steps": len(run.solve_s),
        "saturated_steps": run.saturated_steps,
        "observer": config.mpc_observer,
        "final_disturbance_estimate": run.disturbance[-1].tolist(),
    }


def _switch_summary(run: MPCRun, config: PlanConfig) -> dict[str, Any]:
    """The switched-current run: its MPC numbers and the tip error after the settle time."""
    if run.switch_time is None:
        raise PlanError("internal: _switch_summary of a run without a switch")
    after = run.t >= run.switch_time + config.switch_settle - 1e-9
    return {
        **_mpc_summary(run, config),
        "current_switch_time_s": run.switch_time,
        "switch_settle_s": config.switch_settle,
        "current_switch_tip_error_after_settle_m": run.error_after(config.switch_settle),
        "current_switch_tip_error_at_settle_m": float(run.tip_error[after][0]),
        "current_switch_tip_error_max_m": float(
            run.tip_error[run.t >= run.switch_time - 1e-9].max()),
        "duration_s": float(run.t[-1]),
    }


def _solve_summary(runs: list[MPCRun], config: PlanConfig) -> dict[str, Any]:
    """p50 / p95 / max of every MPC solve of the run (all closed-loop runs pooled)."""
    times = np.concatenate([run.solve_s for run in runs])
    return {"mpc_solve_p50_s": float(np.percentile(times, 50)),
            "mpc_solve_p95_s": float(np.percentile(times, 95)),
            "mpc_solve_max_s": float(times.max()), "control_period_s": config.control_dt,
            "mpc_solves": int(times.size),
            "mpc_solves_over_period": int(np.sum(times > config.control_dt))}


def _save_arrays(path: Path, **arrays: FloatArray) -> Path:
    import io

    buffer = io.BytesIO()
    np.savez(buffer, **arrays)
    return atomic_write_bytes(path, buffer.getvalue())


def run_plan(config: PlanConfig, out: Path, *, mpc: bool = True, html: bool = True,
             quick: bool = False, progress: bool = True) -> dict[str, Any]:
    """Plan, replay, run the MPC; write every file into ``out``; the summary.

    Files: ``plan.npz`` (t, xs, us, tip, target), ``plan_replay.npz`` (the replay in
    the project's Trajectory format), ``mpc_current.npz`` and ``mpc_still.npz`` (the
    MPC runs, Trajectory format), ``mpc_switch.npz`` (the run with the current switched
    on mid-reach: t, tip_error, station_error, solve_s, disturbance; its plant is two
    Simulators, so it is not one Trajectory), ``plan.png``, ``mpc.png``, ``plan.html`` (offline
    animation of the replay), ``summary.json``, ``report.md``. ``summary.json`` records
    the configuration (``locked_joints`` as asked), the model's free joints
    (``joint_names``) and its locked joints with their positions (``locked_joints``, the
    file's own included).
    """
    def say(text: str) -> None:
        if progress:
            print(f"uvms plan: {text}", file=sys.stderr, flush=True)

    out.mkdir(parents=True, exist_ok=True)
    wall = time.perf_counter()
    plant = build_plant(config)
    say(f"planning {config.horizon:g} s, {config.knots} knots (FDDP)")
    plan = solve_plan(config, plant)
    files = {"plan": _save_arrays(out / "plan.npz", t=plan.t, xs=plan.xs, us=plan.us,
                                  tip=plan.tip, target=plan.target).name}
    say(f"plan: {plan.iterations} iterations, {1e3 * plan.iteration_s:.1f} ms each; replaying")
    replay, replay_error = replay_open_loop(config, plan, plant, config.sim_dt)
    _, replay_error_knot = replay_open_loop(config, plan, plant, config.dt)
    files["replay"] = replay.save(out / "plan_replay.npz").name
    summary: dict[str, Any] = {
        "config": {k: v for k, v in asdict(config).items() if k != "notes"},
        "quick": quick,
        "model": config.model,
        "joint_names": list(plant.joint_names),
        "locked_joints": plant.locked_joints,
        "dt_s": config.dt,
        "plan": _plan_summary(config, plan, plant.nq),
        "replay": {
            "sim_dt_s": config.sim_dt,
            "tip_error_max_m": float(replay_error.max()),
            "tip_error_final_m": float(replay_error[-1]),
            "knot_step_tip_error_max_m": float(replay_error_knot.max()),
        },
    }
    runs: list[MPCRun] = []
    if mpc:
        for plant_current in (True, False):
            say(f"MPC at {config.mpc_rate:g} Hz, plant {'with' if plant_current else 'without'}"
                " the current")
            run = run_mpc(config, plan, plant_current=plant_current)
            runs.append(run)
            key = "mpc_current" if plant_current else "mpc_still"
            files[key] = run.trajectory.save(out / f"{key}.npz").name
            summary[key] = _mpc_summary(run, config)
        say(f"MPC, the current switched on at {config.current_switch_time:g} s")
        run = run_mpc(config, plan, plant_current=True, switch_time=config.current_switch_time)
        runs.append(run)
        files["mpc_switch"] = _save_arrays(
            out / "mpc_switch.npz", t=run.t, tip_error=run.tip_error,
            station_error=run.station_error, solve_s=run.solve_s,
            disturbance=run.disturbance).name
        summary["mpc_switch"] = _switch_summary(run, config)
        summary.update(_solve_summary(runs, config))
        summary["current_switch_tip_error_after_settle_m"] = summary["mpc_switch"][
            "current_switch_tip_error_after_settle_m"]
    files["plan_plot"] = plan_report.plot_plan(plan, replay_error, config,
                                               out / "plan.png").name
    if runs:
        files["mpc_plot"] = plan_report.plot_mpc(runs, config, out / "mpc.png").name
    if html:
        from uvms_pin.viz import export_html

        files["html"] = export_html(plant, replay, out / "plan.html",
                                    title="uvms plan: planned reach (open-loop replay)").name
    summary["wall_s"] = time.perf_counter() - wall
    summary["files"] = {**files, "summary": "summary.json", "report": "report.md"}
    atomic_write_text(out / "summary.json", json_text(summary, what="summary.json"))
    plan_report.write_report(out)
    return summary
