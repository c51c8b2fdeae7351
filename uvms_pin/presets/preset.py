"""Parameter presets of the five-function UVMS.

The paper gives the simulation parameters in Table 40.2 and the design ranges in
Table 40.1; everything else (mount point d, joint zeros, link inertias, claw
geometry, vehicle center of gravity...) is a documented choice here, listed in
``docs/model.md``. All values SI: [m], [kg], [rad], [kg/m^3], [m/s^2].
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, fields, replace
from typing import Any

from uvms_pin.errors import UVMSError

__all__ = [
    "PresetError",
    "JointRange",
    "CylinderLink",
    "UVMSPreset",
    "PAPER_PRESET",
    "PRESETS",
]


class PresetError(UVMSError, ValueError):
    """A preset parameter is invalid (names the field and the value)."""


def _positive(owner: str, name: str, value: float) -> float:
    try:
        x = float(value)
    except (TypeError, ValueError) as exc:
        raise PresetError(f"{owner}.{name} must be a number, got {value!r}") from exc
    if not math.isfinite(x) or x <= 0.0:
        raise PresetError(f"{owner}.{name} must be finite and > 0, got {value!r}")
    return x


def _vector(owner: str, name: str, value: Any, size: int) -> tuple[float, ...]:
    try:
        vec = tuple(float(x) for x in value)
    except (TypeError, ValueError) as exc:
        raise PresetError(f"{owner}.{name} must be {size} numbers, got {value!r}") from exc
    if len(vec) != size or not all(math.isfinite(x) for x in vec):
        raise PresetError(f"{owner}.{name} must be {size} finite numbers, got {value!r}")
    return vec


@dataclass(frozen=True)
class JointRange:
    """Joint limits [rad].

    Attributes:
        lower: Lower limit [rad].
        upper: Upper limit [rad], > lower.
    """

    lower: float
    upper: float

    def __post_init__(self) -> None:
        lo, hi = _vector("JointRange", "(lower, upper)", (self.lower, self.upper), 2)
        if not lo < hi:
            raise PresetError(f"JointRange needs lower < upper, got ({lo}, {hi})")
        object.__setattr__(self, "lower", lo)
        object.__setattr__(self, "upper", hi)

    @staticmethod
    def symmetric_deg(span_deg: float) -> JointRange:
        """A range of ``span_deg`` degrees centered on zero."""
        half = math.radians(span_deg) / 2.0
        return JointRange(-half, half)

    @property
    def span(self) -> float:
        """Upper - lower [rad]."""
        return self.upper - self.lower


@dataclass(frozen=True)
class CylinderLink:
    """A manipulator link modeled as a solid cylinder along its x axis (Table 40.2).

    Attributes:
        length: Length along the link's x axis [m].
        radius: Radius [m].
        mass: Mass [kg], uniformly distributed.
    """

    length: float
    radius: float
    mass: float

    def __post_init__(self) -> None:
        for name in ("length", "radius", "mass"):
            object.__setattr__(self, name, _positive("CylinderLink", name, getattr(self, name)))

    @property
    def volume(self) -> float:
        """Pi r^2 L [m^3]."""
        return math.pi * self.radius**2 * self.length


@dataclass(frozen=True)
class UVMSPreset:
    """All parameters the URDF generator needs (see docs/model.md for sources).

    Attributes:
        name: Preset name.
        vehicle_size: Vehicle cuboid (length l along x, width along y, height h
            along z) [m]; Table 40.2: 700 x 500 x 500 mm.
        vehicle_mass: Vehicle rigid mass [kg]; Table 40.2: 70 kg.
        vehicle_com: Vehicle center of gravity in its body frame {0} [m]
            (chosen: the box center; the paper gives none).
        vehicle_cob: Vehicle center of buoyancy in {0} [m], or None for the box
            centroid (chosen).
        vehicle_drag_coefficient: C_D of the vehicle's faces (chosen: 1.05,
            Hoerner's cube face-on; the paper gives none).
        mount_point: Manipulator mount point d in {0} [m] (chosen: front face,
            0.15 m below the center).
        link1: Shoulder link (Link-1), Table 40.2.
        link2: Upper-arm link (Link-2), Table 40.2.
        link34: Forearm and wrist (Link-3 and Link-4, one cylinder), Table 40.2.
        link_drag_coefficient: C_D of the cylinders in cross-flow (chosen: 1.1,
            DNV-RP-C205).
        shoulder_range: Shoulder rotating, 120 deg (Table 40.1).
        lift_range: Upper-arm lifting, 190 deg (Table 40.1).
        elbow_range: Elbow rotating, 135 deg (Table 40.1).
        wrist_range: Wrist rotating, 180 deg (Table 40.1).
        claw_range: Claw opening of the moving jaw (chosen: 0 to 45 deg).
        jaw_size: Each jaw's box (length along the claw's x, thickness, height) [m]
            (chosen).
        jaw_mass: Each jaw's mass [kg] (chosen).
        jaw_gap: Distance between the two jaws' hinge lines [m] (chosen).
        joint_effort: Effort limit written into the URDF [N m] (chosen).
        joint_velocity: Velocity limit written into the URDF [rad/s] (chosen).
        payload_mass: Design payload [kg], Table 40.1 (not attached to the model).
        arm_length: Design length of the manipulator [m], Table 40.1 (the
            simulation's links of Table 40.2 are much shorter).
        fluid_density: Seawater density [kg/m^3], Table 40.2.
        gravity: Gravity [m/s^2], Table 40.2.
    """

    name: str = "paper"
    vehicle_size: tuple[float, float, float] = (0.7, 0.5, 0.5)
    vehicle_mass: float = 70.0
    vehicle_com: tuple[float, float, float] = (0.0, 0.0, 0.0)
    vehicle_cob: tuple[float, float, float] | None = None
    vehicle_drag_coefficient: float = 1.05
    mount_point: tuple[float, float, float] = (0.35, 0.0, -0.15)
    link1: CylinderLink = field(default_factory=lambda: CylinderLink(0.05, 0.04, 0.16))
    link2: CylinderLink = field(default_factory=lambda: CylinderLink(0.05, 0.04, 0.16))
    link34: CylinderLink = field(default_factory=lambda: CylinderLink(0.05, 0.04, 0.16))
    link_drag_coefficient: float = 1.1
    shoulder_range: JointRange = field(default_factory=lambda: JointRange.symmetric_deg(120.0))
    lift_range: JointRange = field(default_factory=lambda: JointRange.symmetric_deg(190.0))
    elbow_range: JointRange = field(default_factory=lambda: JointRange.symmetric_deg(135.0))
    wrist_range: JointRange = field(default_factory=lambda: JointRange.symmetric_deg(180.0))
    claw_range: JointRange = field(default_factory=lambda: JointRange(0.0, math.radians(45.0)))
    jaw_size: tuple[float, float, float] = (0.04, 0.01, 0.02)
    jaw_mass: float = 0.02
    jaw_gap: float = 0.03
    joint_effort: float = 200.0
    joint_velocity: float = 2.0
    payload_mass: float = 10.0
    arm_length: float = 0.65
    fluid_density: float = 1025.0
    gravity: float = 9.8

    def __post_init__(self) -> None:
        owner = f"UVMSPreset '{self.name}'"
        size = _vector(owner, "vehicle_size", self.vehicle_size, 3)
        for axis, x in zip("xyz", size):
            _positive(owner, f"vehicle_size[{axis}]", x)
        object.__setattr__(self, "vehicle_size", size)
        jaw = _vector(owner, "jaw_size", self.jaw_size, 3)
        for axis, x in zip("xyz", jaw):
            _positive(owner, f"jaw_size[{axis}]", x)
        object.__setattr__(self, "jaw_size", jaw)
        for name in ("vehicle_com", "mount_point"):
            object.__setattr__(self, name, _vector(owner, name, getattr(self, name), 3))
        if self.vehicle_cob is not None:
            object.__setattr__(
                self, "vehicle_cob", _vector(owner, "vehicle_cob", self.vehicle_cob, 3)
            )
        for name in (
            "vehicle_mass",
            "vehicle_drag_coefficient",
            "link_drag_coefficient",
            "jaw_mass",
            "jaw_gap",
            "joint_effort",
            "joint_velocity",
            "payload_mass",
            "arm_length",
            "fluid_density",
            "gravity",
        ):
            object.__setattr__(self, name, _positive(owner, name, getattr(self, name)))
        for name in ("link1", "link2", "link34"):
            if not isinstance(getattr(self, name), CylinderLink):
                raise PresetError(f"{owner}.{name} must be a CylinderLink")
        for name in ("shoulder_range", "lift_range", "elbow_range", "wrist_range", "claw_range"):
            if not isinstance(getattr(self, name), JointRange):
                raise PresetError(f"{owner}.{name} must be a JointRange")

    @property
    def vehicle_volume(self) -> float:
        """Vehicle displaced volume [m^3]."""
        lx, ly, lz = self.vehicle_size
        return lx * ly * lz

    @property
    def manipulator_volume(self) -> float:
        """Displaced volume of the arm links and the two jaws [m^3]."""
        jx, jy, jz = self.jaw_size
        return self.link1.volume + self.link2.volume + self.link34.volume + 2.0 * jx * jy * jz

    @property
    def volume_ratio(self) -> float:
        """V_manipulator / V_vehicle (dimensionless), the paper's study variable."""
        return self.manipulator_volume / self.vehicle_volume

    def replace(self, **changes: Any) -> UVMSPreset:
        """A copy with some fields changed (validated again)."""
        return replace(self, **changes)

    def with_vehicle_scale(self, scale: float) -> UVMSPreset:
        """Scale the vehicle geometrically by ``scale`` (its mass unchanged).

        The box dimensions and the points on the vehicle (mount point d, center of
        gravity, center of buoyancy) scale together, so the arm stays on the same
        spot of the vehicle's surface. The volume ratio is divided by ``scale**3``;
        this is how the paper varies it (section 40.4).
        """
        s = _positive(f"UVMSPreset '{self.name}'", "scale", scale)

        def scaled(v: tuple[float, ...] | None) -> tuple[float, ...] | None:
            return None if v is None else tuple(s * x for x in v)

        return self.replace(
            vehicle_size=scaled(self.vehicle_size),
            mount_point=scaled(self.mount_point),
            vehicle_com=scaled(self.vehicle_com),
            vehicle_cob=scaled(self.vehicle_cob),
        )

    @staticmethod
    def field_names() -> tuple[str, ...]:
        """Names of all preset fields."""
        return tuple(f.name for f in fields(UVMSPreset))


PAPER_PRESET = UVMSPreset()
"""The paper's system: Tables 40.1 and 40.2, with the documented choices."""

PRESETS: dict[str, UVMSPreset] = {"paper": PAPER_PRESET}
