"""One case of the study: the model at a volume ratio, the arm's sweep, the run, its peaks.

:func:`evaluate_ratios` runs ratios through :func:`uvms_pin.sweep.run_sweep`.
"""

from __future__ import annotations

from collections.abc import Sequence
from concurrent.futures import Executor
from pathlib import Path
from typing import Any

import numpy as np

from hydrodynamics import Fluid
from uvms_pin.dynamics.options import HydroOptions
from uvms_pin.errors import SimulationError
from uvms_pin.presets import UVMSPreset, preset_to_urdf
from uvms_pin.sim import QuinticWaypoints, Trajectory, euler_zyx, simulate
from uvms_pin.studies.inertia_scaling import scale_rigid_inertia
from uvms_pin.studies.volume_ratio.config import SUMMARY_KEYS, StudyConfig
from uvms_pin.sweep import Case, CaseResult, run_sweep
from uvms_pin.system import UVMS
from uvms_pin.trim import trim_preset

__all__ = ["build_case_model", "run_case", "attitude_peaks"]


def build_case_model(config: StudyConfig, ratio: float) -> tuple[UVMS, UVMSPreset]:
    """The UVMS of one case: scaled vehicle, trimmed or literal, with the term switches."""
    scale = config.scale_for(ratio)
    preset = config.base_preset.with_vehicle_scale(scale)
    if config.variant == "trimmed":
        preset = trim_preset(preset, bg=config.bg * scale).preset
    fluid = Fluid(rho=preset.fluid_density, g=preset.gravity)
    hydro = HydroOptions(cuboid_drag=config.cuboid_drag, drag_order=config.drag_order,
                         exact_line_drag=config.exact_line_drag,
                         added_mass=config.added_mass, drag=config.drag)
    urdf_text = preset_to_urdf(preset)
    if config.arm_inertia_scale != 1.0 or config.vehicle_inertia_scale != 1.0:
        urdf_text = scale_rigid_inertia(urdf_text, fluid_density=fluid.rho,
                                        arm=config.arm_inertia_scale,
                                        vehicle_rotational=config.vehicle_inertia_scale)
    return UVMS.from_urdf_text(urdf_text, fluid=fluid, hydro=hydro), preset


def arm_motion(config: StudyConfig, uvms: UVMS) -> QuinticWaypoints:
    """The prescribed arm motion: back and forth through the joint ranges.

    Each joint moves from the middle of its range to ``motion_fraction`` of the way
    to its upper limit, then to its lower limit, then back, in rest-to-rest quintic
    segments of ``move_time`` seconds (continuous acceleration), ``repeats`` times,
    starting at ``motion_start``; all joints together.
    """
    lower, upper = uvms.joint_lower_limits, uvms.joint_upper_limits
    center = 0.5 * (lower + upper)
    amplitude = config.motion_fraction * 0.5 * (upper - lower)
    return QuinticWaypoints.back_and_forth(
        amplitude, center=center, start=config.motion_start, move_time=config.move_time,
        repeats=config.repeats,
    )


def run_case(case: Case) -> CaseResult:
    """Simulate one case (picklable: runs in worker processes or on a Dask cluster)."""
    config = StudyConfig.from_params(case.params["config"])
    ratio = float(case.params["ratio"])
    uvms, preset = build_case_model(config, ratio)
    motion = arm_motion(config, uvms)
    q0 = uvms.neutral()
    q0[7:] = motion.positions(0.0)
    status, message = "ok", ""
    try:
        trajectory = simulate(uvms, q0, None, config.duration, motion=motion, dt=config.dt,
                              output_dt=config.output_dt, notes={"ratio": ratio})
    except SimulationError as exc:
        if exc.trajectory is None:
            raise
        trajectory = exc.trajectory  # type: ignore[assignment]
        status, message = "diverged", str(exc)
    tilt = np.degrees(trajectory.tilt)
    over = np.flatnonzero(tilt > config.threshold_deg)
    summary = {
        "variant": config.variant,
        "ratio": ratio,
        "scale": config.scale_for(ratio),
        "vehicle_size": list(preset.vehicle_size),
        "vehicle_mass": preset.vehicle_mass,
        "vehicle_com": list(preset.vehicle_com),
        "net_buoyancy_kg": uvms.fluid.rho * uvms.total_volume - uvms.total_mass,
        **attitude_peaks(trajectory),
        "capsized": bool(over.size),
        "capsize_time": float(trajectory.t[over[0]]) if over.size else None,
        "final_depth_change_m": float(trajectory.q[-1, 2] - trajectory.q[0, 2]),
        "status": status,
        "message": message,
    }
    return CaseResult(summary=summary, trajectory=trajectory)


def attitude_peaks(trajectory: Trajectory) -> dict[str, float]:
    """Peak roll, pitch and tilt of a trajectory [deg], each within its range.

    Roll phi is the ZYX angle wrapped into [-180, 180] deg (not the unwrapped
    ``Trajectory.euler_zyx``, whose roll passes 180 deg when the vehicle turns over:
    an attitude, not a count of turns), pitch theta is in [-90, 90] deg and the tilt
    of the vehicle's z axis from the vertical in [0, 180] deg.

    Returns:
        ``max_abs_phi_deg`` in [0, 180], ``max_abs_theta_deg`` in [0, 90],
        ``max_tilt_deg`` in [0, 180].
    """
    euler = np.degrees(euler_zyx(trajectory.R_WB))
    return {
        "max_abs_phi_deg": float(np.max(np.abs(euler[:, 0]))),
        "max_abs_theta_deg": float(np.max(np.abs(euler[:, 1]))),
        "max_tilt_deg": float(np.max(np.degrees(trajectory.tilt))),
    }


def evaluate_ratios(config: StudyConfig, ratios: Sequence[float], folder: Path, executor: Executor,
              progress: bool, desc: str) -> dict[float, dict[str, Any]]:
    cases = [config.case(r) for r in ratios]
    summaries = run_sweep(cases, run_case, folder, executor=executor, progress=progress,
                          desc=desc, summary_keys=SUMMARY_KEYS)
    return {r: summaries[c.key] for r, c in zip(ratios, cases)}
