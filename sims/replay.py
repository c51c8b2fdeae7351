"""Replay recorded pool trials on a model, run as ``uvms replay TRIAL...``.

``uvms replay --sample`` replays the sample trial installed with the package
(:func:`uvms_pin.data.sample_trial`); without a trial or ``--sample`` the command says
how to name one.

Per trial (a path prefix, e.g. ``tests/data/hinsdale/traj_alt_002-0``): read the
logs (:func:`uvms_pin.data.read_trial`), start the vehicle at rest at the measured
attitude (IMU quaternion averaged over ``rest_window`` seconds from the start), make
the joints follow the measured positions (:class:`uvms_pin.sim.SampledJointMotion`,
partial dynamics), let the vehicle float (no thrust) and compare the simulated roll
and pitch with the IMU (and the mocap where present) over the window: from the start
of the simulation to the end of the joint data, unless ``--window`` says otherwise.

Output in ``--out DIR``: per trial ``<trial>.png`` (measured vs simulated roll and
pitch, and the joint angles) and ``<trial>.csv``; ``summary.json`` (per trial under
``trials``: ``pitch_rmse_deg``, ``roll_rmse_deg`` against the IMU, the same against
the mocap, the window, the time shift, the resting attitude against the model's
equilibrium; and the means); ``report.md`` built from ``summary.json``. Trials run in
parallel (processes, or ``--dask``), each saved as it finishes in ``DIR/cases``; an
interrupted run resumes. The physics is the library's; this module sets up cases,
runs them through :func:`uvms_pin.sweep.run_sweep` and writes files.
"""

from __future__ import annotations

import argparse
import csv
import io
import json
import math
import sys
import time
import warnings
from collections.abc import Sequence
from contextlib import nullcontext
from dataclasses import asdict, dataclass
from functools import lru_cache
from pathlib import Path
from typing import Any

import numpy as np

from uvms_pin._files import atomic_write_bytes, atomic_write_text
from uvms_pin._text import printable
from uvms_pin.cli_args import (
    UsageError,
    count,
    existing_folder,
    finite_float,
    input_file,
    output_folder,
    positive_float,
    scheduler_address,
)
from uvms_pin.cli_description import add_model_source_arguments
from uvms_pin.data.mapping import TrialDataWarning
from uvms_pin.data.packaged import SAMPLE_NAME
from uvms_pin.errors import UVMSError
from uvms_pin.sweep import Case, CaseResult, dask_executor, default_executor, run_sweep

__all__ = [
    "PUBLISHED_PITCH_RMSE_DEG",
    "ReplayConfig",
    "ReplayError",
    "load_model",
    "simulate_trial",
    "attitude_errors",
    "run_case",
    "run_replay",
    "write_report",
    "add_replay_command",
    "main",
]

PUBLISHED_PITCH_RMSE_DEG = 2.44
"""Kolano et al.'s own simulations of the 13 ``traj_alt_*`` trials
(``data/sim_trajs/``): mean pitch RMSE against the IMU over the IMU span [deg]."""


class ReplayError(UVMSError, ValueError):
    """A replay cannot run (bad option, model without a joint map...)."""


@dataclass(frozen=True)
class ReplayConfig:
    """Every option of a replay (SI units; the defaults are the documented ones).

    Attributes:
        model: Bundled model name or URDF path (default ``bluerov2_heavy_alpha5``).
        mapping: Trial format name (``hinsdale-2023``) or TOML mapping file.
        window: (start, end) of the comparison [s] on the trial clock, or None for
            the start of the simulation to the end of the joint data.
        time_shift: Delay of the IMU/mocap clock behind the joint clock [s], or
            ``"auto"``: the shift in [-1, 1] s that minimizes the pitch RMSE.
        cutoff_hz: Smoothing cutoff of the measured joint positions [Hz].
        rest_window: Duration averaged for the initial attitude [s].
        dt: RK4 step [s].
        output_dt: Sampling interval of the simulation [s].
        package_paths: ``(NAME, DIR)`` pairs of the model's ``package://`` meshes and
            ``$(find NAME)`` (``--package-path``).
        xacro_args: ``(name, value)`` arguments of a ``.xacro`` model (``--arg``).
        trust_xacro: Evaluate a ``.xacro`` model's expressions with Python
            (``--trust-xacro``; default: the safe evaluator).
    """

    model: str = "bluerov2_heavy_alpha5"
    mapping: str = "hinsdale-2023"
    window: tuple[float, float] | None = None
    time_shift: float | str = 0.0
    cutoff_hz: float = 2.0
    rest_window: float = 0.5
    dt: float = 0.01
    output_dt: float = 0.05
    package_paths: tuple[tuple[str, str], ...] = ()
    xacro_args: tuple[tuple[str, str], ...] = ()
    trust_xacro: bool = False

    def __post_init__(self) -> None:
        for name in ("package_paths", "xacro_args"):  # lists when read back from JSON
            object.__setattr__(self, name, tuple((str(k), str(v))
                                                 for k, v in getattr(self, name)))
        if self.window is not None:
            lo, hi = (float(x) for x in self.window)
            if not (math.isfinite(lo) and math.isfinite(hi) and lo < hi):
                raise ReplayError(f"--window needs START < END, got {self.window!r}")
            object.__setattr__(self, "window", (lo, hi))
        if isinstance(self.time_shift, str):
            if self.time_shift != "auto":
                try:
                    object.__setattr__(self, "time_shift", float(self.time_shift))
                except ValueError:
                    raise ReplayError("--time-shift must be 'auto' or a number of seconds, "
                                      f"got {self.time_shift!r}") from None
        if not isinstance(self.time_shift, str) and not math.isfinite(self.time_shift):
            raise ReplayError(f"--time-shift must be finite, got {self.time_shift!r}")
        for name in ("cutoff_hz", "rest_window", "dt", "output_dt"):
            x = float(getattr(self, name))
            if not (math.isfinite(x) and x > 0.0):
                raise ReplayError(f"{name} must be finite and > 0, got {x!r}")


@lru_cache(maxsize=4)
def load_model(model: str, package_paths: tuple[tuple[str, str], ...] = (),
               xacro_args: tuple[tuple[str, str], ...] = (), trust_xacro: bool = False) -> Any:
    """The UVMS of ``model``: a bundled name or a URDF path (its fluid from the file)."""
    from uvms_pin.description.bundled import resolve_model
    from uvms_pin.system import UVMS

    return UVMS.from_urdf(resolve_model(model), package_paths=dict(package_paths),
                          xacro_args=dict(xacro_args), trust_xacro=trust_xacro)


def _joint_map(uvms: Any, mapping: Any) -> dict[str, tuple[str, float]]:
    from uvms_pin.description.bluerov2_alpha5 import HINSDALE_JOINT_MAP

    if mapping.joint_map is not None:
        return dict(mapping.joint_map)
    if set(uvms.joint_names) <= set(HINSDALE_JOINT_MAP):
        return HINSDALE_JOINT_MAP
    raise ReplayError(f"no column-to-joint map for the joints {list(uvms.joint_names)}: give "
                      "one in the TOML mapping file ([joints.map])")


def _mean_quaternion(quat: np.ndarray) -> np.ndarray:
    """Average of nearby unit quaternions (x, y, z, w): sign-aligned mean, normalized."""
    signs = np.sign(quat @ quat[0])
    mean = (quat * signs[:, None]).mean(axis=0)
    return mean / np.linalg.norm(mean)


def simulate_trial(trial: Any, config: ReplayConfig) -> tuple[Any, Any]:
    """Simulate ``trial`` on ``config.model``; return (trajectory, motion).

    Raises:
        ReplayError: when the IMU does not cover the start of the joint data.
    """
    from uvms_pin.sim import SampledJointMotion, simulate

    uvms = load_model(config.model, config.package_paths, config.xacro_args,
                      config.trust_xacro)
    from uvms_pin.data import get_mapping

    mapping = get_mapping(config.mapping)
    motion = SampledJointMotion.from_columns(
        trial.joint_times, trial.joint_columns, _joint_map(uvms, mapping), uvms.joint_names,
        cutoff_hz=config.cutoff_hz)
    t0 = max(motion.start, float(trial.imu_times[0]))
    rest = (trial.imu_times >= t0) & (trial.imu_times <= t0 + config.rest_window)
    if not rest.any():
        raise ReplayError(f"trial {trial.name}: no IMU sample in the rest window "
                          f"[{t0:.3g}, {t0 + config.rest_window:.3g}] s")
    q0 = uvms.neutral()
    q0[3:7] = _mean_quaternion(trial.imu_quat_xyzw[rest])
    # the motion's clock starts at t0: shift its breaks so that simulation time 0 = t0
    motion = SampledJointMotion.from_columns(
        trial.joint_times - t0, trial.joint_columns, _joint_map(uvms, mapping),
        uvms.joint_names, cutoff_hz=config.cutoff_hz)
    q0[7:] = motion.positions(0.0)
    duration = motion.end
    start = time.perf_counter()
    trajectory = simulate(uvms, q0, None, duration, motion=motion, dt=config.dt,
                          output_dt=config.output_dt,
                          notes={"trial": trial.name, "t0": t0})
    trajectory.meta["notes"]["simulate_wall_s"] = time.perf_counter() - start
    return trajectory, motion


def _rmse(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.sqrt(np.mean((a - b) ** 2)))


def attitude_errors(t_sim: np.ndarray, roll_sim: np.ndarray, pitch_sim: np.ndarray,
                    t_meas: np.ndarray, roll_meas: np.ndarray, pitch_meas: np.ndarray,
                    window: tuple[float, float], shift: float) -> dict[str, float]:
    """Roll and pitch RMSE [deg] of a simulation against a measurement over ``window``.

    Args:
        t_sim: Simulation times on the trial clock [s], shape (N,).
        roll_sim: Simulated roll [deg], shape (N,).
        pitch_sim: Simulated pitch [deg], shape (N,).
        t_meas: Measurement times [s], shape (M,).
        roll_meas: Measured roll [deg], shape (M,).
        pitch_meas: Measured pitch [deg], shape (M,).
        window: (start, end) on the trial clock [s].
        shift: The measurement's clock runs ``shift`` seconds behind [s]: the sample
            at ``t_meas`` is compared with the simulation at ``t_meas - shift``.

    Returns:
        ``{"roll_rmse_deg", "pitch_rmse_deg", "samples"}``.

    Raises:
        ReplayError: when no measurement falls in the window.
    """
    t = t_meas - shift
    inside = (t >= max(window[0], t_sim[0])) & (t <= min(window[1], t_sim[-1]))
    if inside.sum() < 2:
        raise ReplayError(f"fewer than 2 measurements in the window {window} s")
    r = np.interp(t[inside], t_sim, roll_sim)
    p = np.interp(t[inside], t_sim, pitch_sim)
    return {"roll_rmse_deg": _rmse(r, roll_meas[inside]),
            "pitch_rmse_deg": _rmse(p, pitch_meas[inside]), "samples": int(inside.sum())}


def _best_shift(t_sim: np.ndarray, roll_sim: np.ndarray, pitch_sim: np.ndarray, trial: Any,
                window: tuple[float, float]) -> float:
    """The IMU shift in [-1, 1] s (0.01 s grid) with the smallest pitch RMSE."""
    roll, pitch = trial.imu_roll_pitch_deg
    shifts = np.round(np.arange(-1.0, 1.0 + 1e-9, 0.01), 2)
    costs = [attitude_errors(t_sim, roll_sim, pitch_sim, trial.imu_times, roll, pitch, window,
                             s)["pitch_rmse_deg"] for s in shifts]
    return float(shifts[int(np.argmin(costs))])


def run_case(case: Case) -> CaseResult:
    """One trial (the sweep's case function; module level so that it pickles)."""
    from uvms_pin.data import read_trial
    from uvms_pin.trim import equilibrium

    params = case.params
    config = ReplayConfig(**{**params["config"],
                             "window": tuple(params["config"]["window"])
                             if params["config"]["window"] is not None else None})
    start = time.perf_counter()
    with warnings.catch_warnings():  # run_replay read the trial first and showed them
        warnings.simplefilter("ignore", TrialDataWarning)
        trial = read_trial(params["prefix"], config.mapping)
    trajectory, motion = simulate_trial(trial, config)
    wall = time.perf_counter() - start
    t0 = float(trajectory.meta["notes"]["t0"])
    t_sim = trajectory.t + t0
    euler = np.degrees(trajectory.euler_zyx)
    window = config.window or (t0, t0 + motion.end)
    shift = (_best_shift(t_sim, euler[:, 0], euler[:, 1], trial, window)
             if config.time_shift == "auto" else float(config.time_shift))
    roll, pitch = trial.imu_roll_pitch_deg
    summary: dict[str, Any] = {"trial": trial.name, "window": list(window),
                               "time_shift": shift, "case_wall_s": wall,
                               "wall_time_s": trajectory.meta["notes"]["simulate_wall_s"],
                               "simulated_s": float(trajectory.duration),
                               "dropped": trial.dropped}
    summary.update(attitude_errors(t_sim, euler[:, 0], euler[:, 1], trial.imu_times, roll,
                                   pitch, window, shift))
    mocap = trial.mocap_roll_pitch_deg
    if mocap is not None:
        err = attitude_errors(t_sim, euler[:, 0], euler[:, 1], trial.mocap_times, *mocap,
                              window, shift)
        summary.update({"mocap_roll_rmse_deg": err["roll_rmse_deg"],
                        "mocap_pitch_rmse_deg": err["pitch_rmse_deg"]})
    uvms = load_model(config.model, config.package_paths, config.xacro_args,
                      config.trust_xacro)
    eq = equilibrium(uvms, trajectory.q[0, 7:])
    rest = (trial.imu_times >= t0) & (trial.imu_times <= t0 + config.rest_window)
    summary.update({
        "rest_roll_deg": float(np.mean(roll[rest])), "rest_pitch_deg": float(np.mean(pitch[rest])),
        "equilibrium_roll_deg": eq.roll_deg, "equilibrium_pitch_deg": eq.pitch_deg,
        "net_force_N": eq.net_force, "depth_drift_m_s": eq.depth_drift,
    })
    return CaseResult(summary=summary, trajectory=trajectory)


def _case_key(prefix: str) -> str:
    return "".join(c if c.isascii() and (c.isalnum() or c in "_.+-") else "_"
                   for c in Path(prefix).name)


def _plot_trial(trial: Any, trajectory: Any, summary: dict[str, Any], path: Path) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    t0 = float(trajectory.meta["notes"]["t0"])
    t_sim = trajectory.t + t0
    euler = np.degrees(trajectory.euler_zyx)
    shift = summary["time_shift"]
    roll, pitch = trial.imu_roll_pitch_deg
    fig, axes = plt.subplots(3, 1, figsize=(8, 8), sharex=True)
    for ax, k, meas, label in ((axes[0], 0, roll, "roll"), (axes[1], 1, pitch, "pitch")):
        ax.plot(trial.imu_times - shift, meas, color="0.2", lw=1.2, label="IMU")
        mocap = trial.mocap_roll_pitch_deg
        if mocap is not None:
            ax.plot(trial.mocap_times - shift, mocap[k], color="tab:green", lw=0.8,
                    alpha=0.7, label="mocap")
        ax.plot(t_sim, euler[:, k], color="tab:red", lw=1.2, label="simulated")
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


def _write_trial_csv(trial: Any, trajectory: Any, summary: dict[str, Any], path: Path) -> Path:
    t0 = float(trajectory.meta["notes"]["t0"])
    t_sim = trajectory.t + t0
    euler = np.degrees(trajectory.euler_zyx)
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
        row = [ti, r, p, np.interp(ti, t_sim, euler[:, 0]), np.interp(ti, t_sim, euler[:, 1])]
        row += [np.interp(ti, t_sim, joints[:, j]) for j in range(len(names))]
        writer.writerow([f"{x:.6g}" for x in row])
    atomic_write_text(path, out.getvalue())
    return path


def _mean(trials: dict[str, dict[str, Any]], key: str) -> float | None:
    values = [s[key] for s in trials.values() if key in s]
    return float(np.mean(values)) if values else None


def write_summary(trials: dict[str, dict[str, Any]], config: ReplayConfig, out: Path,
                  wall_time: float) -> Path:
    """``summary.json``: per trial results and the means."""
    doc = {
        "config": asdict(config),
        "trials": trials,
        "mean_pitch_rmse_deg": _mean(trials, "pitch_rmse_deg"),
        "mean_roll_rmse_deg": _mean(trials, "roll_rmse_deg"),
        "mean_mocap_pitch_rmse_deg": _mean(trials, "mocap_pitch_rmse_deg"),
        "mean_mocap_roll_rmse_deg": _mean(trials, "mocap_roll_rmse_deg"),
        "published_mean_pitch_rmse_deg": PUBLISHED_PITCH_RMSE_DEG,
        "wall_time_s": wall_time,
    }
    path = out / "summary.json"
    atomic_write_text(path, json.dumps(doc, indent=2, sort_keys=True) + "\n")
    return path


def _fmt(x: Any, digits: int = 2) -> str:
    return "-" if x is None else f"{x:.{digits}f}"


def write_report(summary_path: Path) -> Path:
    """``report.md`` next to ``summary.json``, built from it (no numbers typed in)."""
    doc = json.loads(summary_path.read_text(encoding="utf-8"))
    trials = doc["trials"]
    lines = [
        "# Replay of recorded trials",
        "",
        f"Model `{doc['config']['model']}`, format `{doc['config']['mapping']}`, joint "
        f"smoothing cutoff {doc['config']['cutoff_hz']:g} Hz, RK4 step "
        f"{doc['config']['dt']:g} s; time shift {doc['config']['time_shift']}.",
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


def run_replay(prefixes: Sequence[str], config: ReplayConfig, out: Path, *,
               workers: int | None = None, dask: str | None = None,
               progress: bool = True) -> dict[str, dict[str, Any]]:
    """Replay every trial (resuming from ``out/cases``), write the files; return summaries.

    Every trial is read here first (its warnings shown once, a bad file refused before
    any simulation starts), then simulated in the workers.

    Raises:
        TrialDataError: for a trial that cannot be read (the file, row and column named).
    """
    from uvms_pin.data import read_trial
    from uvms_pin.sweep import load_case

    read = [read_trial(prefix, config.mapping) for prefix in prefixes]
    out.mkdir(parents=True, exist_ok=True)
    start = time.perf_counter()
    params_config = asdict(config)
    cases = [Case(_case_key(p), {"prefix": str(Path(p).resolve()), "config": params_config})
             for p in prefixes]
    context = dask_executor(dask) if dask else nullcontext(default_executor(workers))
    with context as executor:
        try:
            summaries = run_sweep(cases, run_case, out / "cases", executor=executor,
                                  progress=progress, desc="replay")
        finally:
            if not dask:
                executor.shutdown(wait=True, cancel_futures=True)
    from uvms_pin.sim import Trajectory

    trials: dict[str, dict[str, Any]] = {}
    for case, trial in zip(cases, read):
        summary = summaries[case.key]
        trajectory = Trajectory.load(out / "cases" / f"{case.key}.npz")
        _plot_trial(trial, trajectory, summary, out / f"{trial.name}.png")
        _write_trial_csv(trial, trajectory, summary, out / f"{trial.name}.csv")
        trials[trial.name] = summary
        assert load_case(out / "cases", case) is not None
    write_summary(trials, config, out, time.perf_counter() - start)
    write_report(out / "summary.json")
    return trials


def _trial_format(text: str) -> str:
    """``--format``: a built-in trial format (an unknown name is a usage error, exit 2)."""
    from uvms_pin.data.mapping import FORMATS

    if text not in FORMATS:
        raise argparse.ArgumentTypeError(f"unknown trial format {text!r}; built-in: "
                                         f"{sorted(FORMATS)} (--map FILE.toml for another log)")
    return text


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """The options of ``uvms replay``."""
    parser.add_argument("trials", nargs="*", metavar="TRIAL",
                        help="trial path prefix, e.g. DIR/traj_alt_002-0 (the reader finds "
                             "_imu.csv, _joint_states.csv, _mocap.csv, metadata_*.yml)")
    parser.add_argument("--sample", action="store_true",
                        help=f"replay the sample trial installed with the package "
                             f"({SAMPLE_NAME}: 5.5 s of Kolano et al.'s traj_alt_002-0)")
    add_model_source_arguments(parser, default="bluerov2_heavy_alpha5")
    fmt = parser.add_mutually_exclusive_group()
    fmt.add_argument("--format", type=_trial_format, default="hinsdale-2023",
                     help="built-in trial format (default: %(default)s)")
    fmt.add_argument("--map", type=input_file, default=None, metavar="FILE.toml",
                     help="TOML mapping file for other CSV logs")
    parser.add_argument("--data", type=existing_folder, default=None, metavar="DIR",
                        help="folder the TRIAL names are relative to (e.g. a checkout's "
                             "data/hinsdale-data-2023)")
    parser.add_argument("--out", type=output_folder(), default=Path("replay_results"),
                        help="output folder (default: %(default)s)")
    parser.add_argument("--window", type=finite_float, nargs=2, metavar=("START", "END"),
                        default=None, help="comparison window on the trial clock [s]")
    parser.add_argument("--time-shift", default="0", metavar="auto|S",
                        help="IMU/mocap clock delay behind the joints [s], or auto "
                             "(default: %(default)s)")
    parser.add_argument("--cutoff", type=positive_float, default=2.0,
                        help="joint smoothing cutoff [Hz] (default: %(default)s)")
    parser.add_argument("--dt", type=positive_float, default=0.01,
                        help="RK4 step [s] (default: %(default)s)")
    parser.add_argument("--workers", type=count(1, 1024), default=None,
                        help="processes (default: CPU count; 1 runs inline)")
    parser.add_argument("--dask", metavar="SCHEDULER_ADDRESS", type=scheduler_address,
                        default=None,
                        help="run the trials on a Dask cluster ('local' for this machine)")
    parser.add_argument("--quiet", action="store_true", help="no progress bar")


def _prefixes(args: argparse.Namespace, mapping: Any) -> list[str]:
    """The trial prefixes the command line names (TRIAL... with --data, or --sample)."""
    from uvms_pin.data import sample_trial
    from uvms_pin.data.packaged import SAMPLE_ORIGIN

    if args.sample:
        if args.trials or args.data is not None or args.map is not None:
            raise UsageError("argument --sample: replays the installed sample trial alone; "
                             "give either --sample or TRIAL... (with --data, --map)")
        prefix = sample_trial()
        print(f"sample trial {SAMPLE_NAME}: {SAMPLE_ORIGIN}")
        return [str(prefix)]
    if not args.trials:
        example = "DIR/traj_alt_002-0"
        files = f"{example}{mapping.joints.suffix} and {example}{mapping.imu.suffix}"
        optional = [f"{example}{mapping.mocap.suffix}"] if mapping.mocap is not None else []
        meta = mapping.metadata_name("traj_alt_002-0")
        optional += [f"DIR/{meta}"] if meta is not None else []
        files += f" (optional: {', '.join(optional)})" if optional else ""
        raise UsageError(printable(
            f"name a trial: a path prefix such as {example}, for the files {files} in the "
            f"format '{mapping.name}', or a trial name with --data DIR; or use --sample to "
            "replay the sample trial installed with the package"))

    return [str(args.data / t) if args.data else t for t in args.trials]


def run_from_args(args: argparse.Namespace) -> int:
    """Run ``uvms replay`` as the command line asked."""
    from uvms_pin.data import get_mapping

    try:
        config = ReplayConfig(model=str(args.model),
                              mapping=str(args.map) if args.map else args.format,
                              window=tuple(args.window) if args.window else None,
                              time_shift=args.time_shift, cutoff_hz=args.cutoff, dt=args.dt,
                              package_paths=tuple((k, str(v)) for k, v in args.package_path),
                              xacro_args=tuple(args.xacro_arg), trust_xacro=args.trust_xacro)
    except ReplayError as exc:  # an option's value (--window, --time-shift)
        raise UsageError(str(exc)) from exc
    prefixes = _prefixes(args, get_mapping(config.mapping))
    try:
        trials = run_replay(prefixes, config, args.out, workers=args.workers,
                            dask=args.dask, progress=not args.quiet)
    except KeyboardInterrupt:
        print(f"uvms replay: interrupted; finished trials are saved in {args.out / 'cases'}; "
              "run the same command again to continue", file=sys.stderr)
        return 130
    doc = json.loads((args.out / "summary.json").read_text(encoding="utf-8"))
    print(f"{'trial':<20}{'pitch RMSE':>12}{'roll RMSE':>12}   (deg, vs IMU)")
    for name in sorted(trials):
        s = trials[name]
        print(f"{printable(name):<20}{s['pitch_rmse_deg']:>12.2f}{s['roll_rmse_deg']:>12.2f}")
    print(f"{'mean':<20}{doc['mean_pitch_rmse_deg']:>12.2f}{doc['mean_roll_rmse_deg']:>12.2f}"
          f"   (published mean pitch: {PUBLISHED_PITCH_RMSE_DEG:.2f})")
    print(f"wrote {args.out / 'summary.json'}, {args.out / 'report.md'} and per-trial "
          "plots and CSV files")
    return 0


def add_replay_command(subparsers: Any) -> None:
    """Register ``uvms replay`` on the ``uvms`` command line."""
    parser = subparsers.add_parser(
        "replay", help="replay recorded trials on a model and compare the attitude",
        description="Replay recorded pool trials on a model: the measured joint motion is "
                    "prescribed, the vehicle floats, and its roll and pitch are compared with "
                    "the IMU (and mocap) of each trial (docs/replay.md).",
        epilog="examples: uvms replay --sample; uvms replay traj_alt_002-0 --data "
               "tests/data/hinsdale --out replay")
    add_arguments(parser)
    parser.set_defaults(handler=run_from_args)


def main(argv: Sequence[str] | None = None) -> int:
    """Run ``uvms replay`` (``python sims/replay.py TRIAL...``)."""
    from uvms_pin.cli import main as uvms_main

    return uvms_main(["replay", *(argv if argv is not None else sys.argv[1:])])


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
