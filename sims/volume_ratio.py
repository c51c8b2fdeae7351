"""The paper's volume-ratio study (section 40.4, Fig. 40.6), run as ``uvms paper``.

The system starts at rest in still water; the manipulator sweeps through the
Table 40.1 ranges; the vehicle floats free. The volume ratio V_manipulator /
V_vehicle is varied about its nominal value by -20 %, -10 %, 0, +10 %, +20 % by
scaling the vehicle's dimensions (as the paper does), and a bracketing search
finds the smallest ratio at which the vehicle's attitude passes 90 degrees within
the horizon. Two readings of Table 40.2 are run (docs/study.md):

* ``trimmed`` (default): the vehicle is ballasted so that the whole system is
  neutrally buoyant with its center of gravity BG below its center of buoyancy
  and in equilibrium at rest ("the system is static in still water initially");
* ``literal``: the table as printed, a 70 kg vehicle displacing 179 kg.

Every assumption is a :class:`StudyConfig` field and a command-line option. The
physics is the library's (:mod:`uvms_pin.trim`, :func:`uvms_pin.sim.simulate`);
this module only sets up cases, runs them through :func:`uvms_pin.sweep.run_sweep`
and writes plots, CSV files and the report.
"""

from __future__ import annotations

import argparse
import csv
import hashlib
import json
import math
import sys
import time
from collections.abc import Sequence
from concurrent.futures import Executor
from dataclasses import asdict, dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np

from hydrodynamics import Fluid
from uvms_pin._files import atomic_write_text
from uvms_pin.cli_args import (
    count,
    finite_float,
    float_range,
    nonnegative_float,
    output_folder,
    positive_float,
    scheduler_address,
)
from uvms_pin.cli_fluid import add_fluid_arguments
from uvms_pin.description import PAPER_PRESET, UVMSPreset, preset_to_urdf
from uvms_pin.dynamics.options import HydroOptions
from uvms_pin.errors import SimulationError, UVMSError
from uvms_pin.fluid_choice import FRESH_WATER_DENSITY
from uvms_pin.sim import QuinticWaypoints, Trajectory, euler_zyx, simulate
from uvms_pin.sweep import Case, CaseResult, dask_executor, default_executor, run_sweep
from uvms_pin.system import UVMS
from uvms_pin.trim import DEFAULT_BG, trim_preset
from uvms_sims.inertia_scaling import scale_rigid_inertia

__all__ = [
    "VARIANTS",
    "SUMMARY_KEYS",
    "StudyConfig",
    "StudyResult",
    "CriticalSearch",
    "build_case_model",
    "run_case",
    "attitude_peaks",
    "search_figure",
    "fig40_6_figure",
    "run_study",
    "add_paper_command",
    "main",
]

VARIANTS = ("trimmed", "literal")
PAPER_CRITICAL_RATIO = 0.025
"""The paper's statement: the vehicle dips over 90 degrees above a ratio of 2.5 %."""

SUMMARY_KEYS = ("ratio", "capsized", "max_tilt_deg", "max_abs_phi_deg", "max_abs_theta_deg")
"""Entries of a case summary the search and the plots read: a saved case whose
summary lacks one is computed again (resuming checks every case file, see
:mod:`uvms_pin.sweep`; the report, CSV files and summary.json are always rebuilt
from the case files)."""


@dataclass(frozen=True)
class StudyConfig:
    """Every assumption of the study (SI units; the paper's values where it gives one).

    Attributes:
        variant: ``"trimmed"`` or ``"literal"`` (module docstring).
        bg: Trimmed variant: distance of the system's center of gravity below its
            center of buoyancy at the nominal vehicle size [m]; it scales with the
            vehicle. Not in the paper (chosen: 0.02 m).
        ratio_changes: Relative changes of the volume ratio for Fig. 40.6 (paper:
            -20 %, -10 %, 0, +10 %, +20 %).
        duration: Horizon [s] (chosen: 20 s; the paper shows no time axis values).
        dt: RK4 step [s].
        output_dt: Sampling interval of the trajectories [s].
        motion_fraction: Joint excursions as a fraction of each Table 40.1
            half-range (1.0: the arm sweeps through the whole range).
        motion_start: Time the arm starts moving [s].
        move_time: Duration of each rest-to-rest quintic segment [s].
        repeats: Number of back-and-forth cycles.
        cuboid_drag: Vehicle drag scheme: ``"two_axis"`` (paper) or ``"face_integral"``.
        drag_order: Gauss-Legendre points per strip direction (the cylinder links;
            the vehicle's two-axis lines too when ``exact_line_drag`` is off).
        exact_line_drag: The vehicle's two-axis strip lines in closed form.
        vehicle_drag_coefficient: C_D of the vehicle (not in the paper; 1.05).
        link_drag_coefficient: C_D of the links (not in the paper; 1.1).
        mount_point: Arm mount point d on the nominal vehicle, frame {0} [m] (not in
            the paper); it scales with the vehicle.
        vehicle_mass: Literal variant: vehicle mass [kg] (Table 40.2: 70 kg).
        threshold_deg: Attitude that counts as capsized: tilt of the vehicle's z
            axis from the vertical [deg] (paper: 90).
        tolerance: Relative width of the final critical-ratio bracket.
        max_ratio: Largest volume ratio the search tries.
        min_ratio: Smallest volume ratio the search tries.
        fluid_density: Water density [kg/m^3] (Table 40.2: 1025; ``uvms paper --rho``).
        gravity: Gravity [m/s^2] (Table 40.2: 9.8; ``uvms paper --g``).
        link_density: Density of the three cylinder links [kg/m^3], or None for
            Table 40.2's masses (0.16 kg each: 637 kg/m^3); the jaws keep their mass.
            Not in the paper as a density (the sensitivity study varies it).
        added_mass: Added mass on (eq. 40.2); False only in the term-switching
            experiments of :mod:`uvms_sims.switching` (the mechanism of issue 20).
        drag: Drag on (eqs. 40.3-40.8); False only in those experiments.
        arm_inertia_scale: Factor on the arm links' rigid mass and inertia with their
            weight in water kept (:func:`uvms_sims.inertia_scaling.scale_rigid_inertia`):
            only the arm's inertial reaction changes (1.0: the model as described).
        vehicle_inertia_scale: Factor on the vehicle's rotational inertia about its
            center of gravity, its mass kept (1.0: the model as described).
    """

    variant: str = "trimmed"
    bg: float = DEFAULT_BG
    ratio_changes: tuple[float, ...] = (-0.2, -0.1, 0.0, 0.1, 0.2)
    duration: float = 20.0
    dt: float = 0.01
    output_dt: float = 0.05
    motion_fraction: float = 1.0
    motion_start: float = 1.0
    move_time: float = 2.5
    repeats: int = 2
    cuboid_drag: str = "two_axis"
    drag_order: int = 8
    exact_line_drag: bool = True
    vehicle_drag_coefficient: float = PAPER_PRESET.vehicle_drag_coefficient
    link_drag_coefficient: float = PAPER_PRESET.link_drag_coefficient
    mount_point: tuple[float, float, float] = PAPER_PRESET.mount_point
    vehicle_mass: float = PAPER_PRESET.vehicle_mass
    threshold_deg: float = 90.0
    tolerance: float = 0.02
    max_ratio: float = 1.0
    min_ratio: float = 1e-4
    extra: dict[str, Any] = field(default_factory=dict)
    fluid_density: float = PAPER_PRESET.fluid_density
    gravity: float = PAPER_PRESET.gravity
    link_density: float | None = None
    added_mass: bool = True
    drag: bool = True
    arm_inertia_scale: float = 1.0
    vehicle_inertia_scale: float = 1.0

    def __post_init__(self) -> None:
        if self.variant not in VARIANTS:
            raise UVMSError(f"variant must be one of {VARIANTS}, got {self.variant!r}")
        for name in ("duration", "dt", "output_dt", "move_time", "tolerance", "max_ratio",
                     "min_ratio", "vehicle_mass", "threshold_deg", "fluid_density"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0):
                raise UVMSError(f"{name} must be finite and > 0, got {value!r}")
        if not (self.gravity >= 0 and math.isfinite(self.gravity)):
            raise UVMSError(f"gravity must be finite and >= 0, got {self.gravity!r}")
        if not (self.bg >= 0 and math.isfinite(self.bg)):
            raise UVMSError(f"bg must be finite and >= 0, got {self.bg!r}")
        if self.link_density is not None and not (math.isfinite(self.link_density)
                                                  and self.link_density > 0):
            raise UVMSError(f"link_density must be finite and > 0, got {self.link_density!r}")
        for name in ("added_mass", "drag"):
            if not isinstance(getattr(self, name), bool):
                raise UVMSError(f"{name} must be True or False, got {getattr(self, name)!r}")
        for name in ("arm_inertia_scale", "vehicle_inertia_scale"):
            value = getattr(self, name)
            if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
                raise UVMSError(f"{name} must be finite and > 0, got {value!r}")
        if not 0 < self.motion_fraction <= 1:
            raise UVMSError(f"motion_fraction must be in (0, 1], got {self.motion_fraction!r}")
        object.__setattr__(self, "ratio_changes", tuple(float(x) for x in self.ratio_changes))
        object.__setattr__(self, "mount_point", tuple(float(x) for x in self.mount_point))

    # ------------------------------------------------------------------ model
    @property
    def base_preset(self) -> UVMSPreset:
        """The paper preset with this study's choices."""
        links = {}
        if self.link_density is not None:
            links = {name: replace(link, mass=self.link_density * link.volume)
                     for name in ("link1", "link2", "link34")
                     for link in [getattr(PAPER_PRESET, name)]}
        return PAPER_PRESET.replace(
            vehicle_drag_coefficient=self.vehicle_drag_coefficient,
            link_drag_coefficient=self.link_drag_coefficient,
            mount_point=self.mount_point,
            vehicle_mass=self.vehicle_mass,
            fluid_density=self.fluid_density,
            gravity=self.gravity,
            **links,
        )

    @property
    def nominal_ratio(self) -> float:
        """V_manipulator / V_vehicle of the nominal system."""
        return self.base_preset.volume_ratio

    def scale_for(self, ratio: float) -> float:
        """Vehicle scale factor that gives volume ratio ``ratio``."""
        return (self.nominal_ratio / ratio) ** (1.0 / 3.0)

    def sweep_ratios(self) -> list[float]:
        """The volume ratios of Fig. 40.6."""
        return [self.nominal_ratio * (1.0 + c) for c in self.ratio_changes]

    def params(self) -> dict[str, Any]:
        """JSON form.

        The fluid, the link density and the term switches are included only when
        they are not the defaults, so that the case files of earlier runs keep their
        names.
        """
        params = json.loads(json.dumps(asdict(self)))
        for name in ("fluid_density", "gravity"):
            if params[name] == getattr(PAPER_PRESET, name):
                del params[name]
        if params["link_density"] is None:
            del params["link_density"]
        for name, default in _SWITCH_DEFAULTS.items():
            if params[name] == default:
                del params[name]
        return params

    @staticmethod
    def from_params(params: dict[str, Any]) -> StudyConfig:
        """Inverse of :meth:`params`."""
        kwargs = dict(params)
        kwargs["ratio_changes"] = tuple(kwargs["ratio_changes"])
        kwargs["mount_point"] = tuple(kwargs["mount_point"])
        return StudyConfig(**kwargs)

    @property
    def fingerprint(self) -> str:
        """Short hash of the configuration (names the case files)."""
        return hashlib.sha256(json.dumps(self.params(), sort_keys=True).encode()).hexdigest()[:8]

    def case(self, ratio: float) -> Case:
        """The sweep case of one volume ratio."""
        return Case(
            key=f"{self.variant}-ratio{100 * ratio:.5f}pct-{self.fingerprint}",
            params={"config": self.params(), "ratio": float(ratio)},
        )


_SWITCH_DEFAULTS: dict[str, Any] = {"added_mass": True, "drag": True,
                                    "arm_inertia_scale": 1.0, "vehicle_inertia_scale": 1.0}
"""The term switches of :class:`StudyConfig` and their defaults (left out of ``params``)."""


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


# ------------------------------------------------------------- critical ratio
@dataclass
class CriticalSearch:
    """Result of the bracketing search for the critical volume ratio.

    Attributes:
        variant: Study variant.
        lower: Largest ratio found that stays below the threshold (None if none).
        upper: Smallest ratio found that passes it (None if none up to max_ratio).
        evaluated: ratio -> summary of every case run (sweep and search).
        rounds: Number of search rounds.
    """

    variant: str
    lower: float | None
    upper: float | None
    evaluated: dict[float, dict[str, Any]]
    rounds: int

    @property
    def critical(self) -> float | None:
        """The smallest ratio found to capsize (the bracket's upper end)."""
        return self.upper

    @property
    def converged(self) -> bool:
        """Both ends found."""
        return self.lower is not None and self.upper is not None


def _evaluate(config: StudyConfig, ratios: Sequence[float], folder: Path, executor: Executor,
              progress: bool, desc: str) -> dict[float, dict[str, Any]]:
    cases = [config.case(r) for r in ratios]
    summaries = run_sweep(cases, run_case, folder, executor=executor, progress=progress,
                          desc=desc, summary_keys=SUMMARY_KEYS)
    return {r: summaries[c.key] for r, c in zip(ratios, cases)}


def search_critical_ratio(
    config: StudyConfig,
    known: dict[float, dict[str, Any]],
    folder: Path,
    executor: Executor,
    *,
    points_per_round: int = 2,
    progress: bool = True,
) -> CriticalSearch:
    """Bracket the smallest volume ratio whose attitude passes the threshold.

    Assumes the peak attitude grows with the ratio (the sweep and the search points,
    all reported, show whether it does). Starting from the cases already run, the
    bracket is widened by factors of two (``points_per_round`` cases at a time, run
    in parallel) until one end capsizes and the other does not, then narrowed by
    evaluating ``points_per_round`` geometrically spaced ratios inside it per round
    until ``upper / lower - 1 <= tolerance``.
    """
    evaluated = dict(known)
    k = max(1, points_per_round)
    rounds = 0

    def bracket() -> tuple[float | None, float | None]:
        ratios = sorted(evaluated)
        first = next((r for r in ratios if evaluated[r]["capsized"]), None)
        if first is None:
            return (ratios[-1] if ratios else None), None
        below = [r for r in ratios if r < first and not evaluated[r]["capsized"]]
        return (below[-1] if below else None), first

    def run(ratios: list[float], desc: str) -> None:
        nonlocal rounds
        rounds += 1
        ratios = sorted(set(ratios) - set(evaluated))  # clamped to max/min_ratio: once
        evaluated.update(_evaluate(config, ratios, folder, executor, progress, desc))

    lower, upper = bracket()
    while upper is None and lower is not None and lower < config.max_ratio:
        run([min(lower * 2.0 ** (i + 1), config.max_ratio) for i in range(k)],
            f"{config.variant}: bracket up")
        lower, upper = bracket()
    while lower is None and upper is not None and upper > config.min_ratio:
        run([max(upper / 2.0 ** (i + 1), config.min_ratio) for i in range(k)],
            f"{config.variant}: bracket down")
        lower, upper = bracket()
    while lower is not None and upper is not None and upper / lower - 1.0 > config.tolerance:
        ratios = list(np.geomspace(lower, upper, k + 2)[1:-1])
        run(ratios, f"{config.variant}: narrow")
        lower, upper = bracket()
    return CriticalSearch(config.variant, lower, upper, evaluated, rounds)


# --------------------------------------------------------------------- study
@dataclass
class StudyResult:
    """Everything one variant produced.

    Attributes:
        config: The assumptions.
        sweep: ratio -> summary of the Fig. 40.6 cases.
        search: The critical-ratio search (None when skipped).
        folder: Where the case files are.
    """

    config: StudyConfig
    sweep: dict[float, dict[str, Any]]
    search: CriticalSearch | None
    folder: Path


def run_study(
    config: StudyConfig,
    out: Path,
    executor: Executor,
    *,
    critical: bool = True,
    points_per_round: int = 2,
    progress: bool = True,
) -> StudyResult:
    """Run the Fig. 40.6 sweep and the critical-ratio search of one variant."""
    folder = Path(out) / "cases"
    sweep = _evaluate(config, config.sweep_ratios(), folder, executor, progress,
                      f"{config.variant}: Fig. 40.6")
    search = (search_critical_ratio(config, sweep, folder, executor,
                                    points_per_round=points_per_round, progress=progress)
              if critical else None)
    return StudyResult(config, sweep, search, folder)


def _trajectory(result: StudyResult, ratio: float) -> Any:
    from uvms_pin.sim import Trajectory

    return Trajectory.load(result.folder / f"{result.config.case(ratio).key}.npz")


def write_attitude_csv(result: StudyResult, path: Path) -> Path:
    """phi(t) and theta(t) [deg] of every Fig. 40.6 case, one column each."""
    ratios = sorted(result.sweep)
    trajectories = [_trajectory(result, r) for r in ratios]
    header = ["t_s"]
    for r in ratios:
        header.append(f"phi_deg_ratio_{100 * r:.4f}pct")
    for r in ratios:
        header.append(f"theta_deg_ratio_{100 * r:.4f}pct")
    columns = [trajectories[0].t]
    columns += [np.degrees(tr.euler_zyx[:, 0]) for tr in trajectories]
    columns += [np.degrees(tr.euler_zyx[:, 1]) for tr in trajectories]
    n = min(len(c) for c in columns)
    lines = [",".join(header)]
    lines += [",".join(f"{c[i]:.6g}" for c in columns) for i in range(n)]
    return atomic_write_text(path, "\n".join(lines) + "\n")


def write_search_csv(result: StudyResult, path: Path) -> Path:
    """Every evaluated ratio with its peak attitudes."""
    assert result.search is not None
    keys = ["ratio", "scale", "vehicle_mass", "net_buoyancy_kg", "max_abs_phi_deg",
            "max_abs_theta_deg", "max_tilt_deg", "capsized", "capsize_time",
            "final_depth_change_m", "status"]
    import io

    buffer = io.StringIO()
    writer = csv.DictWriter(buffer, fieldnames=keys, extrasaction="ignore",
                            lineterminator="\n")
    writer.writeheader()
    for ratio in sorted(result.search.evaluated):
        writer.writerow(result.search.evaluated[ratio])
    return atomic_write_text(path, buffer.getvalue())


def plot_fig40_6(result: StudyResult, path: Path) -> Path:
    """phi(t), theta(t) for each ratio: the equivalent of the paper's Fig. 40.6."""
    import matplotlib.pyplot as plt

    fig = fig40_6_figure(result)
    _save_figure(fig, path)
    plt.close(fig)
    return path


def fig40_6_figure(result: StudyResult) -> Any:
    """The matplotlib figure of :func:`plot_fig40_6` (roll wrapped into [-180, 180] deg)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(2, 1, figsize=(8, 6.5), sharex=True)
    nominal = result.config.nominal_ratio
    for ratio in sorted(result.sweep):
        tr = _trajectory(result, ratio)
        euler = np.degrees(euler_zyx(tr.R_WB))
        label = f"{100 * ratio:.3f} % ({100 * (ratio / nominal - 1):+.0f} %)"
        axes[0].plot(tr.t, euler[:, 0], label=label)
        axes[1].plot(tr.t, euler[:, 1], label=label)
    axes[0].set_ylabel("roll phi [deg]")
    axes[1].set_ylabel("pitch theta [deg]")
    axes[1].set_xlabel("time [s]")
    axes[0].set_title(f"Vehicle attitude while the arm moves ({result.config.variant} variant)")
    axes[0].legend(title="V_manip / V_vehicle", fontsize=8)
    for ax in axes:
        ax.grid(True, alpha=0.3)
    fig.tight_layout()
    return fig


def plot_search(results: Sequence[StudyResult], path: Path) -> Path:
    """Peak |phi|, |theta| (and tilt) against the volume ratio."""
    import matplotlib.pyplot as plt

    fig = search_figure(results)
    _save_figure(fig, path)
    plt.close(fig)
    return path


def _log_axis_ticks(axis: Any, lo: float, hi: float) -> None:
    """Labelled ticks on a log axis from ``lo`` to ``hi`` (> 0).

    1-2-5 per decade, or every integer mantissa when the range spans less than a
    decade (a single label, "1", is not a scale).
    """
    import matplotlib.ticker

    subs = (1.0, 2.0, 5.0) if hi / lo > 10.0 else tuple(float(k) for k in range(1, 10))
    axis.set_major_locator(matplotlib.ticker.LogLocator(base=10.0, subs=subs))
    axis.set_major_formatter(matplotlib.ticker.FuncFormatter(lambda x, _: f"{x:g}"))
    axis.set_minor_locator(matplotlib.ticker.LogLocator(base=10.0, subs="all"))
    axis.set_minor_formatter(matplotlib.ticker.NullFormatter())


def search_figure(results: Sequence[StudyResult]) -> Any:
    """The matplotlib figure of :func:`plot_search`: one panel per variant."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, len(results), figsize=(6.5 * len(results), 4.5), squeeze=False)
    for ax, result in zip(axes[0], results):
        search = result.search
        assert search is not None
        ratios = np.array(sorted(search.evaluated))
        rows = [search.evaluated[r] for r in ratios]
        pct = 100 * ratios
        ax.plot(pct, [r["max_abs_phi_deg"] for r in rows], "o-", label="max |phi|")
        ax.plot(pct, [r["max_abs_theta_deg"] for r in rows], "s-", label="max |theta|")
        ax.plot(pct, [r["max_tilt_deg"] for r in rows], "^:", label="max tilt", alpha=0.7)
        ax.axhline(result.config.threshold_deg, color="k", lw=0.8, ls="--")
        ax.axvline(100 * PAPER_CRITICAL_RATIO, color="grey", lw=0.8, ls=":",
                   label="paper: 2.5 %")
        if search.critical is not None:
            ax.axvline(100 * search.critical, color="r", lw=1.0,
                       label=f"critical: {100 * search.critical:.3g} %")
        ax.set_xscale("log")
        lo, hi = ax.get_xlim()
        _log_axis_ticks(ax.xaxis, lo, hi)
        ax.set_xlabel("volume ratio V_manipulator / V_vehicle [%]")
        ax.set_ylabel("peak attitude [deg]")
        ax.set_title(f"{result.config.variant} variant, {result.config.duration:g} s horizon")
        ax.grid(True, which="both", alpha=0.3)
        ax.set_ylim(bottom=0.0, top=max(ax.get_ylim()[1], result.config.threshold_deg * 1.1))
        ax.legend(fontsize=8)
    fig.tight_layout()
    return fig


def _save_figure(fig: Any, path: Path) -> None:
    import io

    from uvms_pin._files import atomic_write_bytes

    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=120)
    atomic_write_bytes(path, buffer.getvalue())


def _fmt_pct(x: float | None) -> str:
    return "not found" if x is None else f"{100 * x:.3g} %"


def write_report(results: Sequence[StudyResult], out: Path, wall_time: float,
                 files: dict[str, str]) -> Path:
    """The study report (assumptions, findings, comparison with the paper)."""
    primary = results[0]
    cfg = primary.config
    nominal = cfg.nominal_ratio
    lines = [
        "# Volume-ratio study (paper section 40.4, Fig. 40.6)",
        "",
        f"Generated by `uvms paper` in {wall_time:.0f} s. Files: "
        + ", ".join(f"`{name}`" for name in files.values()) + ".",
        "",
        "## Setup and assumptions",
        "",
        f"* Nominal system: the bundled UVMS (Table 40.2): vehicle 0.7 x 0.5 x 0.5 m, arm of "
        f"three 50 mm x r40 mm cylinders and two jaws; volume ratio V_manipulator / V_vehicle "
        f"= {100 * nominal:.3f} %. The ratio is changed by scaling the vehicle's dimensions "
        "(mount point and centers scale with it), as in the paper.",
        "* Fig. 40.6 cases: ratio changes "
        + ", ".join(f"{100 * c:+.0f} %" for c in cfg.ratio_changes) + ".",
        f"* Motion: every joint from the middle of its Table 40.1 range to "
        f"{100 * cfg.motion_fraction:.0f} % of the way to its upper, then lower limit and "
        f"back, in rest-to-rest quintic segments of {cfg.move_time:g} s (continuous "
        f"acceleration), {cfg.repeats} cycles starting at t = {cfg.motion_start:g} s; the "
        "joints follow it exactly, the vehicle floats free (partial dynamics).",
        f"* Horizon {cfg.duration:g} s, RK4 (RKMK4 on the manifold) with dt = {cfg.dt:g} s.",
        f"* Environment: still water, rho = {cfg.fluid_density:g} kg/m^3, g = "
        f"{cfg.gravity:g} m/s^2; added mass, drag, buoyancy and gravity on; vehicle "
        f"drag by the {cfg.cuboid_drag.replace('_', '-')} scheme"
        + (" integrated in closed form" if cfg.exact_line_drag and cfg.cuboid_drag == "two_axis"
           else f" with {cfg.drag_order} points per strip")
        + f", links with {cfg.drag_order} points per strip; C_D = "
        f"{cfg.vehicle_drag_coefficient:g} (vehicle), {cfg.link_drag_coefficient:g} (links) "
        "(not in the paper).",
        f"* Mount point d = ({', '.join(f'{x:g}' for x in cfg.mount_point)}) m in {{0}} on the "
        "nominal vehicle (not in the paper).",
        f"* Capsize criterion: the tilt of the vehicle's z axis from the vertical exceeds "
        f"{cfg.threshold_deg:g} deg within the horizon (\"dips over 90 deg\"); the critical "
        f"ratio is bracketed to {100 * cfg.tolerance:g} % (relative) by a search that "
        "assumes the peak attitude grows with the ratio (check the search plot).",
        "",
        "Variants (Table 40.2 is not self-consistent: the vehicle displaces 179 kg but "
        "weighs 70 kg):",
        "",
        f"* **trimmed** (default): per case the vehicle's mass makes the whole system "
        f"neutrally buoyant and its center of gravity puts the system's G "
        f"{100 * cfg.bg:g} cm (scaled with the vehicle) below its B, vertically aligned with "
        "the arm at rest: the system is in equilibrium at t = 0, which is what the paper "
        "states (\"the system is static in still water initially\"). BG is not in the paper.",
        f"* **literal**: the {cfg.vehicle_mass:g} kg vehicle of Table 40.2 (kept as the vehicle is "
        "scaled), centers of gravity and buoyancy at the box center: far from static, it "
        "rises (or, once smaller than about 0.73 times nominal, sinks).",
        "",
        "## Findings",
        "",
    ]
    for result in results:
        c = result.config
        lines.append(f"### {c.variant} variant")
        lines.append("")
        lines.append("| ratio | change | max abs phi [deg] | max abs theta [deg] | max tilt [deg] "
                     "| net buoyancy [kg] | depth change [m] |")
        lines.append("|---|---|---|---|---|---|---|")
        for ratio in sorted(result.sweep):
            s = result.sweep[ratio]
            lines.append(
                f"| {100 * ratio:.3f} % | {100 * (ratio / nominal - 1):+.0f} % | "
                f"{s['max_abs_phi_deg']:.3g} | {s['max_abs_theta_deg']:.3g} | "
                f"{s['max_tilt_deg']:.3g} | {round(s['net_buoyancy_kg'], 6) + 0.0:+.3g} | "
                f"{s['final_depth_change_m']:+.3g} |")
        peaks = [result.sweep[r]["max_tilt_deg"] for r in sorted(result.sweep)]
        monotone = all(b >= a for a, b in zip(peaks, peaks[1:]))
        lines.append("")
        lines.append(
            "Across the Fig. 40.6 cases the peak attitude "
            + ("grows" if monotone else "does not grow monotonically")
            + f" with the volume ratio (from {peaks[0]:.3g} to {peaks[-1]:.3g} deg of tilt): "
            + ("a lower ratio is more stable, as the paper finds." if monotone else
               "see the table.")
        )
        if result.search is not None:
            s = result.search
            if s.converged:
                lines.append(
                    f"Critical ratio: the attitude passes {c.threshold_deg:g} deg from "
                    f"**{_fmt_pct(s.upper)}** (bracket {_fmt_pct(s.lower)} - {_fmt_pct(s.upper)}, "
                    f"{len(s.evaluated)} cases, {s.rounds} search rounds); the paper states "
                    f"2.5 %, a factor {s.upper / PAPER_CRITICAL_RATIO:.2g} from ours."
                )
                up = s.evaluated[s.upper]
                if up.get("capsize_time") is not None:
                    lines.append(f"At that ratio the vehicle passes {c.threshold_deg:g} deg at "
                                 f"t = {up['capsize_time']:.3g} s.")
            elif s.upper is None:
                lines.append(f"No ratio up to {_fmt_pct(c.max_ratio)} passes "
                             f"{c.threshold_deg:g} deg within the horizon.")
            else:
                lines.append(f"Even the smallest ratio tried ({_fmt_pct(c.min_ratio)}) passes "
                             f"{c.threshold_deg:g} deg.")
        lines.append("")
    lines += [
        "## Comparison with the paper, and why the numbers differ",
        "",
        "* Trend: the paper finds that the lower the volume ratio, the more stable the "
        "vehicle; both variants reproduce this over the Fig. 40.6 range (see the tables).",
        "* Magnitude: the nominal ratio of Table 40.2 is 0.44 %, so the paper's +-20 % cases "
        "span 0.35-0.53 %, far below its critical 2.5 %; the paper does not say how it "
        "reached 2.5 %. The paper gives no center of gravity, no BG, no mount point, no C_D "
        "and no arm motion, and each changes the numbers: here they are explicit options.",
        "* Mechanism, literal variant: with the centers of gravity and buoyancy at the box "
        "center there is no restoring moment. While the buoyant vehicle rises, the arm at its "
        "front-bottom trails and the attitude stays small; once the scaled vehicle is heavier "
        "than the water it displaces, it sinks arm first and turns over so that the arm "
        "trails, like a shuttlecock. Its critical ratio is set by the sign of the net "
        "buoyancy, close to the ratio at which it vanishes, and is of the same order as the "
        "paper's 2.5 %.",
        "* Mechanism, trimmed variant: the restoring moment m g BG falls with the fourth power "
        "of the vehicle's scale (mass with the cube, BG with the scale) while the arm's "
        "disturbing moments (its net buoyancy and its reaction torques) do not shrink; the "
        "vehicle capsizes when these exceed the restoring moment, at a much larger ratio.",
        "* Not modeled (docs/hydrodynamics.md): vortex shedding, the free surface, interaction "
        "between the vehicle's and the arm's flows, thruster control (the vehicle is passive).",
        "",
    ]
    return atomic_write_text(out / "report.md", "\n".join(lines))


def write_summary(results: Sequence[StudyResult], out: Path, wall_time: float) -> Path:
    """Machine-readable results."""
    doc = {"wall_time_s": wall_time, "variants": {}}
    for result in results:
        search = result.search
        doc["variants"][result.config.variant] = {
            "config": result.config.params(),
            "nominal_ratio": result.config.nominal_ratio,
            "sweep": [result.sweep[r] for r in sorted(result.sweep)],
            "critical": None if search is None else {
                "lower": search.lower, "upper": search.upper, "rounds": search.rounds,
                "evaluated": [search.evaluated[r] for r in sorted(search.evaluated)],
            },
        }
    return atomic_write_text(out / "summary.json", json.dumps(doc, indent=2) + "\n")


# ----------------------------------------------------------------------- CLI
def add_arguments(parser: argparse.ArgumentParser) -> None:
    """The study's options (each assumption, with the paper's value where it has one)."""
    d = StudyConfig()
    parser.add_argument("--out", type=output_folder("cases"), default="uvms-results/paper",
                        help="results folder (default: %(default)s)")
    parser.add_argument("--variants", nargs="+", choices=VARIANTS, default=list(VARIANTS),
                        help="variants to run, trimmed and/or literal; the first is the "
                             f"primary (default: {' '.join(VARIANTS)})")
    parser.add_argument("--bg", type=nonnegative_float, default=d.bg,
                        help="trimmed: BG at nominal size [m] (default: %(default)s)")
    parser.add_argument("--duration", type=positive_float, default=d.duration,
                        help="horizon [s] (default: %(default)s)")
    parser.add_argument("--dt", type=positive_float, default=d.dt,
                        help="RK4 step [s] (default: %(default)s)")
    parser.add_argument("--motion-fraction", type=float_range(0.0, 1.0, lo_open=True),
                        default=d.motion_fraction,
                        help="joint excursion as a fraction of each half-range, in (0, 1] [-] "
                             "(default: %(default)s)")
    parser.add_argument("--move-time", type=positive_float, default=d.move_time,
                        help="duration of each quintic segment [s] (default: %(default)s)")
    parser.add_argument("--repeats", type=count(1, 10_000), default=d.repeats,
                        help="back-and-forth cycles, 1 to 10000 (default: %(default)s)")
    parser.add_argument("--drag-method", choices=("two_axis", "face_integral"),
                        default=d.cuboid_drag,
                        help="vehicle drag: two_axis (the paper's strip scheme, eq. "
                             "40.5-40.7) or face_integral (exact integral over the faces) "
                             "(default: %(default)s)")
    parser.add_argument("--drag-order", type=count(1, 64), default=d.drag_order,
                        help="Gauss-Legendre points per strip, 1 to 64 (default: %(default)s)")
    parser.add_argument("--gauss-lines", action="store_true",
                        help="two-axis vehicle lines by Gauss-Legendre strips, not in closed form")
    parser.add_argument("--vehicle-cd", type=nonnegative_float,
                        default=d.vehicle_drag_coefficient,
                        help="vehicle drag coefficient C_D [-] (not in the paper; default: "
                             "%(default)s)")
    parser.add_argument("--link-cd", type=nonnegative_float, default=d.link_drag_coefficient,
                        help="link cross-flow drag coefficient C_D [-] (not in the paper; "
                             "default: %(default)s)")
    parser.add_argument("--mount-point", type=finite_float, nargs=3, default=list(d.mount_point),
                        metavar=("X", "Y", "Z"),
                        help="arm mount point d in {0} [m] (not in the paper; default: "
                             f"{' '.join(map(str, d.mount_point))})")
    parser.add_argument("--vehicle-mass", type=positive_float, default=d.vehicle_mass,
                        help="literal: vehicle mass [kg] (default: %(default)s, Table 40.2)")
    parser.add_argument("--threshold", type=float_range(0.0, 180.0, lo_open=True),
                        default=d.threshold_deg,
                        help="capsize tilt [deg] (default: %(default)s, the paper's)")
    parser.add_argument("--tolerance", type=float_range(0.0, 1.0, lo_open=True),
                        default=d.tolerance,
                        help="relative width of the critical-ratio bracket [-] "
                             "(default: %(default)s)")
    parser.add_argument("--no-critical", action="store_true", help="skip the critical search")
    parser.add_argument("--sensitivity", action=argparse.BooleanOptionalAction, default=True,
                        help="sweep the unstated assumptions and search the values that give "
                             "the paper's 2.5 %% (sims/sensitivity.py; default: %(default)s)")
    parser.add_argument("--sensitivity-tolerance", type=float_range(0.0, 1.0, lo_open=True),
                        default=0.05,
                        help="relative bracket width of each sensitivity search [-] "
                             "(default: %(default)s)")
    parser.add_argument("--no-html", action="store_true",
                        help="do not write the HTML animation of the nominal case")
    parser.add_argument("--workers", type=count(1, 1024), default=None,
                        help="local worker processes, 1 to 1024 (default: CPU count; "
                             "1: serial)")
    parser.add_argument("--dask", metavar="SCHEDULER_ADDRESS", type=scheduler_address,
                        default=None,
                        help="run the cases on a Dask cluster ('local' for a LocalCluster; "
                             "default: local processes)")
    parser.add_argument("--quiet", action="store_true", help="no progress bars")
    add_fluid_arguments(parser)


def config_from_args(args: argparse.Namespace, variant: str) -> StudyConfig:
    """The StudyConfig of one variant from parsed options."""
    d = StudyConfig()
    return StudyConfig(
        variant=variant, bg=args.bg, duration=args.duration, dt=args.dt,
        motion_fraction=args.motion_fraction, move_time=args.move_time,
        repeats=args.repeats, cuboid_drag=args.drag_method, drag_order=args.drag_order,
        exact_line_drag=not args.gauss_lines, vehicle_drag_coefficient=args.vehicle_cd,
        link_drag_coefficient=args.link_cd,
        mount_point=tuple(args.mount_point), vehicle_mass=args.vehicle_mass,
        threshold_deg=args.threshold, tolerance=args.tolerance,
        fluid_density=(FRESH_WATER_DENSITY if args.fresh_water else
                       args.rho if args.rho is not None else d.fluid_density),
        gravity=args.g if args.g is not None else d.gravity,
    )


def run_from_args(args: argparse.Namespace) -> int:
    """Run the study as the command line asked."""
    out: Path = args.out
    out.mkdir(parents=True, exist_ok=True)
    start = time.perf_counter()
    configs = [config_from_args(args, v) for v in dict.fromkeys(args.variants)]
    progress = not args.quiet
    workers = args.workers
    results = []
    if args.dask:
        context = dask_executor(args.dask)
    else:
        from contextlib import nullcontext

        context = nullcontext(default_executor(workers))
    with context as executor:
        try:
            for config in configs:
                results.append(run_study(config, out, executor, critical=not args.no_critical,
                                         points_per_round=max(2, workers or 2),
                                         progress=progress))
            if args.sensitivity and not args.no_critical and "trimmed" in args.variants:
                from uvms_sims.sensitivity import run_sensitivity, write_sensitivity_outputs

                nominal = replace(config_from_args(args, "trimmed"),
                                  tolerance=args.sensitivity_tolerance)
                sensitivity = run_sensitivity(nominal, out, executor, progress=progress)
                sensitivity_files = write_sensitivity_outputs(sensitivity, out, executor)
        except KeyboardInterrupt:
            done = len(list((out / "cases").glob("*.npz")))
            print(f"uvms paper: interrupted; {done} finished cases are saved in "
                  f"{out / 'cases'}; run the same command again to continue", file=sys.stderr)
            return 130
        finally:
            if not args.dask:
                executor.shutdown(wait=True, cancel_futures=True)
    wall = time.perf_counter() - start
    files: dict[str, str] = {}
    if args.sensitivity and not args.no_critical and "trimmed" in args.variants:
        files.update(sensitivity_files)
    for result in results:
        name = f"fig40_6_{result.config.variant}.png"
        files[f"fig_{result.config.variant}"] = plot_fig40_6(result, out / name).name
        csv_name = f"attitude_{result.config.variant}.csv"
        files[f"csv_{result.config.variant}"] = write_attitude_csv(result, out / csv_name).name
        if result.search is not None:
            search_csv = f"critical_search_{result.config.variant}.csv"
            files[f"search_{result.config.variant}"] = write_search_csv(
                result, out / search_csv).name
    if all(r.search is not None for r in results):
        files["search_plot"] = plot_search(results, out / "critical_search.png").name
    if not args.no_html:
        html = _write_nominal_html(results[0], out)
        if html is not None:
            files["html"] = html.name
    files["summary"] = write_summary(results, out, wall).name
    files["report"] = "report.md"
    write_report(results, out, wall, files)
    if args.sensitivity and not args.no_critical and "trimmed" in args.variants:
        from uvms_sims.sensitivity import add_headline_to_report

        add_headline_to_report(out / "report.md", sensitivity)
    print(f"uvms paper: wrote {out.resolve()} in {wall:.0f} s")
    for name in sorted(set(files.values())):
        print(f"  {out / name}")
    print(f"  {out / 'cases'}/ ({len(list((out / 'cases').glob('*.npz')))} case trajectories)")
    for result in results:
        if result.search is not None:
            print(f"  {result.config.variant}: critical volume ratio "
                  f"{_fmt_pct(result.search.critical)} (paper: 2.5 %)")
    return 0


def _write_nominal_html(result: StudyResult, out: Path) -> Path | None:
    """The nominal case as a self-contained HTML animation (needs uvms_pin.viz)."""
    try:
        from uvms_pin.viz import export_html
    except ImportError:
        return None
    from uvms_pin.sim import model_for_trajectory

    trajectory = _trajectory(result, result.config.nominal_ratio)
    return export_html(model_for_trajectory(trajectory), trajectory,
                       out / f"nominal_{result.config.variant}.html")


def add_paper_command(subparsers: Any) -> None:
    """Register ``uvms paper`` on the ``uvms`` command line."""
    parser = subparsers.add_parser(
        "paper", help="run the paper's volume-ratio study (Fig. 40.6, critical ratio)",
        description=__doc__.split("\n\n")[0] if __doc__ else None,
        epilog="example: uvms paper --variants trimmed --duration 10 --out results",
    )
    add_arguments(parser)
    parser.set_defaults(handler=run_from_args)


def main(argv: Sequence[str] | None = None) -> int:
    """Run the study (``python sims/volume_ratio.py`` or ``uvms paper``)."""
    from uvms_pin.cli import main as uvms_main

    return uvms_main(["paper", *(argv if argv is not None else sys.argv[1:])])


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
