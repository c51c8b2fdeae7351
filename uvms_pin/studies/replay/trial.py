"""One trial replayed (joints prescribed, vehicle floating), and every trial of a run.

:func:`simulate_trial` and :func:`attitude_errors` for one trial, set up by
:func:`uvms_pin.studies.replay.setup.replay_setup`; :func:`run_replay` runs every trial
through :func:`uvms_pin.sweep.run_sweep`.
"""

from __future__ import annotations

import hashlib
import time
import warnings
from collections.abc import Sequence
from contextlib import nullcontext
from dataclasses import asdict
from functools import lru_cache
from pathlib import Path
from typing import Any

import numpy as np

from uvms_pin.data.mapping import TrialDataWarning
from uvms_pin.studies.replay.config import ReplayConfig, ReplayError
from uvms_pin.studies.replay.report import plot_trial, write_report, write_summary, write_trial_csv
from uvms_pin.studies.replay.setup import (
    ReplaySetup,
    equilibrium_roll_pitch_deg,
    imu_roll_pitch_deg,
    replay_setup,
)
from uvms_pin.sweep import Case, CaseResult, dask_executor, default_executor, run_sweep

__all__ = ["load_model", "simulate_trial", "attitude_errors", "run_case", "run_replay"]


@lru_cache(maxsize=4)
def load_model(model: str, package_paths: tuple[tuple[str, str], ...] = (),
               xacro_args: tuple[tuple[str, str], ...] = (), trust_xacro: bool = False,
               locked_joints: tuple[str, ...] | None = None) -> Any:
    """The UVMS of ``model``: a bundled name or a URDF path (its fluid from the file).

    ``locked_joints`` as for :meth:`uvms_pin.system.UVMS.from_urdf` (None: the defaults).
    """
    from uvms_pin.presets.bundled import resolve_model
    from uvms_pin.system import UVMS

    return UVMS.from_urdf(resolve_model(model), package_paths=dict(package_paths),
                          xacro_args=dict(xacro_args), trust_xacro=trust_xacro,
                          locked_joints=locked_joints)


def _config_model(config: ReplayConfig) -> Any:
    """The UVMS of a replay's configuration (:func:`load_model`, cached)."""
    return load_model(config.model, config.package_paths, config.xacro_args,
                      config.trust_xacro, config.locked_joints)


def simulate_trial(trial: Any, config: ReplayConfig, setup: ReplaySetup | None = None
                   ) -> tuple[Any, Any]:
    """Simulate ``trial`` on ``config.model``; return (trajectory, motion).

    Args:
        trial: The recorded trial.
        config: The replay's options.
        setup: The trial's setup on the model (:func:`replay_setup`); made here when None.

    Raises:
        ReplayError: when the IMU does not cover the start of the joint data.
    """
    from uvms_pin.sim import simulate

    uvms = _config_model(config)
    if setup is None:
        setup = replay_setup(trial, config, uvms)
    start = time.perf_counter()
    trajectory = simulate(uvms, setup.q0, None, setup.duration, motion=setup.motion,
                          dt=config.dt, output_dt=config.output_dt,
                          notes={"trial": trial.name, "t0": setup.t0})
    trajectory.meta["notes"]["simulate_wall_s"] = time.perf_counter() - start
    return trajectory, setup.motion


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
    uvms = _config_model(config)
    setup = replay_setup(trial, config, uvms)
    trajectory, _ = simulate_trial(trial, config, setup)
    wall = time.perf_counter() - start
    t_sim = trajectory.t + setup.t0
    R_BI = setup.R_BI if setup.has_imu_rotation else None
    sim_imu = imu_roll_pitch_deg(trajectory.q, R_BI)
    window = setup.window
    shift = (_best_shift(t_sim, *sim_imu, trial, window)
             if setup.time_shift == "auto" else float(setup.time_shift))
    roll, pitch = trial.imu_roll_pitch_deg
    summary: dict[str, Any] = {"trial": trial.name, "window": list(window),
                               "time_shift": shift,
                               "time_shift_source": setup.time_shift_source,
                               "imu_link": setup.imu_link,
                               "imu_rotation_B": None if R_BI is None else R_BI.tolist(),
                               "case_wall_s": wall,
                               "wall_time_s": trajectory.meta["notes"]["simulate_wall_s"],
                               "simulated_s": float(trajectory.duration),
                               "dropped": trial.dropped}
    summary.update(attitude_errors(t_sim, *sim_imu, trial.imu_times, roll, pitch, window,
                                   shift))
    mocap = trial.mocap_roll_pitch_deg
    if mocap is not None:  # the mocap tracks the body: compared with the body's attitude
        body = imu_roll_pitch_deg(trajectory.q)
        err = attitude_errors(t_sim, *body, trial.mocap_times, *mocap, window, shift)
        summary.update({"mocap_roll_rmse_deg": err["roll_rmse_deg"],
                        "mocap_pitch_rmse_deg": err["pitch_rmse_deg"]})
    eq = equilibrium(uvms, trajectory.q[0, 7:])
    eq_roll, eq_pitch = equilibrium_roll_pitch_deg(eq.roll, eq.pitch, R_BI)
    summary.update({
        "rest_roll_deg": float(np.mean(roll[setup.rest])),
        "rest_pitch_deg": float(np.mean(pitch[setup.rest])),
        "equilibrium_roll_deg": eq_roll, "equilibrium_pitch_deg": eq_pitch,
        "net_force_N": eq.net_force, "depth_drift_m_s": eq.depth_drift,
    })
    return CaseResult(summary=summary, trajectory=trajectory)


def _data_digest(trial: Any) -> str:
    """A digest of the files a trial was read from: a saved case is reused only for them."""
    digest = hashlib.sha256()
    for name in trial.files:
        digest.update(Path(name).read_bytes())
    return digest.hexdigest()


def _case_key(prefix: str) -> str:
    return "".join(c if c.isascii() and (c.isalnum() or c in "_.+-") else "_"
                   for c in Path(prefix).name)


def run_replay(prefixes: Sequence[str], config: ReplayConfig, out: Path, *,
               workers: int | None = None, dask: str | None = None,
               progress: bool = True) -> dict[str, dict[str, Any]]:
    """Replay every trial (resuming from ``out/cases``), write the files; return summaries.

    Every trial and the model are read here first (the trials' warnings shown once, a
    bad file or lock refused before any simulation starts), then simulated in the
    workers. A saved trial is reused only when it was made with the same configuration
    (:attr:`uvms_pin.sweep.Case.fingerprint`), the locked joints included, from the same
    files (a digest of the trial's files and of the model's text): one made with other
    locks, or before a file changed, is computed again.

    Raises:
        TrialDataError: for a trial that cannot be read (the file, row and column named).
        URDFError: for a model that cannot be read or a joint that cannot be locked.
    """
    from uvms_pin.data import read_trial
    from uvms_pin.sweep import load_case

    read = [read_trial(prefix, config.mapping) for prefix in prefixes]
    locked = _config_model(config).locked_joints
    out.mkdir(parents=True, exist_ok=True)
    start = time.perf_counter()
    params_config = asdict(config)
    if config.locked_joints is None:  # the default locks: the cases saved before the option
        del params_config["locked_joints"]
    if config.time_shift is None:  # not given: the model's clock shift, else 0
        del params_config["time_shift"]
    model_digest = hashlib.sha256(
        _config_model(config).description.source.text.encode()).hexdigest()
    cases = [Case(_case_key(p), {"prefix": str(Path(p).resolve()), "config": params_config,
                                 "data": _data_digest(trial), "model": model_digest})
             for p, trial in zip(prefixes, read)]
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
        plot_trial(trial, trajectory, summary, out / f"{trial.name}.png")
        write_trial_csv(trial, trajectory, summary, out / f"{trial.name}.csv")
        trials[trial.name] = summary
        assert load_case(out / "cases", case) is not None
    write_summary(trials, config, out, time.perf_counter() - start, locked_joints=locked)
    write_report(out / "summary.json")
    return trials
