"""The replay's files: per-trial plots and CSV files, ``summary.json`` and ``report.md``."""

from __future__ import annotations

import csv
import io
import json
from collections.abc import Mapping
from dataclasses import asdict
from pathlib import Path
from typing import Any

import numpy as np

from uvms_pin._files import atomic_write_bytes, atomic_write_text, json_text
from uvms_pin.studies.locks import locks_text
from uvms_pin.studies.replay.config import PUBLISHED_PITCH_RMSE_DEG, ReplayConfig
from uvms_pin.studies.replay.setup import imu_roll_pitch_deg

__all__ = ["write_report"]


def _simulated_imu_deg(trajectory: Any, summary: dict[str, Any]) -> tuple[Any, Any]:
    """The simulated roll and pitch [deg] the IMU reads (``summary["imu_rotation_B"]``)."""
    return imu_roll_pitch_deg(trajectory.q, summary.get("imu_rotation_B"))


def plot_trial(trial: Any, trajectory: Any, summary: dict[str, Any], path: Path) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    t0 = float(trajectory.meta["notes"]["t0"])
    t_sim = trajectory.t + t0
    simulated = _simulated_imu_deg(trajectory, summary)
    mounted = summary.get("imu_rotation_B") is not None
    body = imu_roll_pitch_deg(trajectory.q) if mounted else simulated
    shift = summary["time_shift"]
    roll, pitch = trial.imu_roll_pitch_deg
    fig, axes = plt.subplots(3, 1, figsize=(8, 8), sharex=True)
    for ax, k, meas, label in ((axes[0], 0, roll, "roll"), (axes[1], 1, pitch, "pitch")):
        ax.plot(trial.imu_times - shift, meas, color="0.2", lw=1.2, label="IMU")
        mocap = trial.mocap_roll_pitch_deg
        if mocap is not None:
            ax.plot(trial.mocap_times - shift, mocap[k], color="tab:green", lw=0.8,
                    alpha=0.7, label="mocap")
        ax.plot(t_sim, simulated[k], color="tab:red", lw=1.2,
                label="simulated (IMU frame)" if mounted else "simulated")
        if mounted and mocap is not None:  # the mocap is compared with the body's attitude
            ax.plot(t_sim, body[k], color="tab:red", lw=0.8, ls="--",
                    label="simulated (body frame)")
        ax.set_ylabel(f"{label} [deg]")
        ax.grid(True, alpha=0.3)
        ax.axvspan(*summary["window"], color="tab:blue", alpha=0.04)
    axes[0].legend(fontsize=8, loc="best")
    axes[0].set_title(f"{trial.name}: pitch RMSE {summary['pitch_rmse_deg']:.2f} deg, "
                      f"roll RMSE {summary['roll_rmse_deg']:.2f} deg (vs IMU)")
    joints = np.degrees(trajectory.joint_positions)
    for j, name in enumerate(trajectory.joint_names):
        axes[2].plot(t_sim, joints[:, j], label=name)
    axes[2].set_ylabel("joint [deg]")
    axes[2].set_xlabel("time [s]")
    axes[2].legend(fontsize=7, ncol=2)
    axes[2].grid(True, alpha=0.3)
    fig.tight_layout()
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=110)
    plt.close(fig)
    atomic_write_bytes(path, buffer.getvalue())
    return path


def write_trial_csv(trial: Any, trajectory: Any, summary: dict[str, Any], path: Path) -> Path:
    t0 = float(trajectory.meta["notes"]["t0"])
    t_sim = trajectory.t + t0
    sim_roll, sim_pitch = _simulated_imu_deg(trajectory, summary)
    roll, pitch = trial.imu_roll_pitch_deg
    t = trial.imu_times - summary["time_shift"]
    inside = (t >= t_sim[0]) & (t <= t_sim[-1])
    joints = trajectory.joint_positions
    out = io.StringIO()
    writer = csv.writer(out, lineterminator="\n")
    names = list(trajectory.joint_names)
    writer.writerow(["t_s", "imu_roll_deg", "imu_pitch_deg", "sim_roll_deg", "sim_pitch_deg",
                     *[f"{n}_rad" for n in names]])
    for ti, r, p in zip(t[inside], roll[inside], pitch[inside]):
        row = [ti, r, p, np.interp(ti, t_sim, sim_roll), np.interp(ti, t_sim, sim_pitch)]
        row += [np.interp(ti, t_sim, joints[:, j]) for j in range(len(names))]
        writer.writerow([f"{x:.6g}" for x in row])
    atomic_write_text(path, out.getvalue())
    return path


def _mean(trials: dict[str, dict[str, Any]], key: str) -> float | None:
    values = [s[key] for s in trials.values() if key in s]
    return float(np.mean(values)) if values else None


def write_summary(trials: dict[str, dict[str, Any]], config: ReplayConfig, out: Path,
                  wall_time: float, *, locked_joints: Mapping[str, float] | None = None
                  ) -> Path:
    """``summary.json``: per trial results and the means.

    ``locked_joints``: the model's locked joints and positions [rad or m] (what
    ``config.locked_joints`` and the file's own locks gave), recorded as ``locked_joints``.
    """
    doc = {
        "config": asdict(config),
        "locked_joints": dict(locked_joints or {}),
        "trials": trials,
        "mean_pitch_rmse_deg": _mean(trials, "pitch_rmse_deg"),
        "mean_roll_rmse_deg": _mean(trials, "roll_rmse_deg"),
        "mean_mocap_pitch_rmse_deg": _mean(trials, "mocap_pitch_rmse_deg"),
        "mean_mocap_roll_rmse_deg": _mean(trials, "mocap_roll_rmse_deg"),
        "published_mean_pitch_rmse_deg": PUBLISHED_PITCH_RMSE_DEG,
        "wall_time_s": wall_time,
    }
    path = out / "summary.json"
    atomic_write_text(path, json_text(doc, what=str(path), sort_keys=True))
    return path


def _fmt(x: Any, digits: int = 2) -> str:
    return "-" if x is None else f"{x:.{digits}f}"


def _shift_text(doc: dict[str, Any]) -> str:
    """The time shift asked, and where the trials' shifts came from."""
    asked = doc["config"].get("time_shift")
    sources = sorted({s.get("time_shift_source", "given") for s in doc["trials"].values()})
    if asked is None:
        return "not given: " + "; ".join(sources)
    if asked == "auto":
        return "; ".join(sources)
    return f"{asked:g} s ({'; '.join(sources)})"


def write_report(summary_path: Path) -> Path:
    """``report.md`` next to ``summary.json``, built from it (no numbers typed in)."""
    doc = json.loads(summary_path.read_text(encoding="utf-8"))
    trials = doc["trials"]
    lines = [
        "# Replay of recorded trials",
        "",
        f"Model `{doc['config']['model']}`, format `{doc['config']['mapping']}`, joint "
        f"smoothing cutoff {doc['config']['cutoff_hz']:g} Hz, RK4 step "
        f"{doc['config']['dt']:g} s; time shift {_shift_text(doc)}.",
        "",
        "Locked joints: "
        f"{locks_text(doc.get('locked_joints', {}), doc['config'].get('locked_joints'))}.",
        "",
        "| trial | pitch RMSE IMU [deg] | roll RMSE IMU [deg] | pitch RMSE mocap [deg] | "
        "roll RMSE mocap [deg] | rest roll/pitch [deg] | equilibrium roll/pitch [deg] | "
        "shift [s] | simulate wall [s] / simulated [s] |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for name in sorted(trials):
        s = trials[name]
        lines.append(
            f"| {name} | {_fmt(s['pitch_rmse_deg'])} | {_fmt(s['roll_rmse_deg'])} | "
            f"{_fmt(s.get('mocap_pitch_rmse_deg'))} | {_fmt(s.get('mocap_roll_rmse_deg'))} | "
            f"{s['rest_roll_deg']:.2f} / {s['rest_pitch_deg']:.2f} | "
            f"{s['equilibrium_roll_deg']:.2f} / {s['equilibrium_pitch_deg']:.2f} | "
            f"{s['time_shift']:+.2f} | {s['wall_time_s']:.2f} / {s['simulated_s']:.1f} |")
    lines.append(
        f"| **mean** | **{_fmt(doc['mean_pitch_rmse_deg'])}** | "
        f"**{_fmt(doc['mean_roll_rmse_deg'])}** | {_fmt(doc['mean_mocap_pitch_rmse_deg'])} | "
        f"{_fmt(doc['mean_mocap_roll_rmse_deg'])} | | | | |")
    mean = doc["mean_pitch_rmse_deg"]
    published = doc["published_mean_pitch_rmse_deg"]
    lines += [
        "",
        f"Published (Kolano et al.'s simulations of the 13 `traj_alt_*` trials, pitch RMSE "
        f"against the IMU): {published:.2f} deg. Here, over these {len(trials)} trial(s): "
        f"{_fmt(mean)} deg ({'lower' if mean < published else 'not lower'}).",
        "",
        "Static equilibrium of the model at the first trial's initial joint positions: net "
        f"force {trials[sorted(trials)[0]]['net_force_N']:+.3g} N (buoyancy minus weight), "
        f"depth drift {trials[sorted(trials)[0]]['depth_drift_m_s']:+.3g} m/s.",
        "",
        "The resting attitude (IMU, first "
        f"{doc['config']['rest_window']:g} s) against the model's static equilibrium "
        "(`uvms_pin.trim.equilibrium` at the initial joint positions) bounds the "
        "achievable error: the simulated vehicle settles to the model's equilibrium.",
        "",
    ]
    path = summary_path.with_name("report.md")
    atomic_write_text(path, "\n".join(lines))
    return path
