"""The study's assumptions (:class:`StudyConfig`), its variants and the paper's ratio."""

from __future__ import annotations

import hashlib
import json
import math
from dataclasses import asdict, dataclass, field, replace
from typing import Any

from uvms_pin.errors import UVMSError
from uvms_pin.presets import PAPER_PRESET, UVMSPreset
from uvms_pin.sweep import Case
from uvms_pin.trim import DEFAULT_BG

__all__ = ["VARIANTS", "SUMMARY_KEYS", "StudyConfig"]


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
            experiments of :mod:`uvms_pin.studies.switching` (the mechanism of issue 20).
        drag: Drag on (eqs. 40.3-40.8); False only in those experiments.
        arm_inertia_scale: Factor on the arm links' rigid mass and inertia with their
            weight in water kept (:func:`uvms_pin.studies.inertia_scaling.scale_rigid_inertia`):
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
