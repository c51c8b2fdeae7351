"""The unstated assumptions the sensitivity study sweeps (:data:`PARAMETERS`)."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, replace

from uvms_pin.presets import PAPER_PRESET
from uvms_pin.studies.volume_ratio import StudyConfig

__all__ = ["PAPER_TOLERANCE", "SweepParameter", "PARAMETERS", "PAIR_PARTNERS"]


PAPER_TOLERANCE = 0.001
"""An assumption set reproduces the paper when its critical ratio is 2.5 % +- 0.1 %."""


_NOMINAL_LINK_DENSITY = PAPER_PRESET.link1.mass / PAPER_PRESET.link1.volume
"""Table 40.2's links: 0.16 kg in a 50 mm x r40 mm cylinder, 637 kg/m^3."""


@dataclass(frozen=True)
class SweepParameter:
    """One assumption of the sensitivity study.

    Attributes:
        name: Name in ``sensitivity.csv`` (``bg``, ``mount_z``, ...).
        unit: Unit of the values (SI).
        label: Axis label of its figure.
        values: The one-at-a-time sweep values.
        nominal: Its value in the nominal configuration (computed from it).
        apply: ``(config, value) -> config`` with this assumption set to ``value``.
        log_axis: Plot the values on a log axis (0 shown at the left end).
    """

    name: str
    unit: str
    label: str
    values: tuple[float, ...]
    nominal: Callable[[StudyConfig], float]
    apply: Callable[[StudyConfig, float], StudyConfig]
    log_axis: bool = False


def _mount(config: StudyConfig, axis: int, value: float) -> StudyConfig:
    point = list(config.mount_point)
    point[axis] = value
    return replace(config, mount_point=tuple(point))


PARAMETERS: dict[str, SweepParameter] = {p.name: p for p in (
    SweepParameter("bg", "m", "BG at nominal size [mm]",
                   (0.0, 0.0005, 0.001, 0.002, 0.005, 0.02, 0.05),
                   lambda c: c.bg, lambda c, x: replace(c, bg=x), log_axis=True),
    SweepParameter("mount_z", "m", "mount point height d_z in {0} [m]",
                   (-0.25, -0.15, -0.05, 0.05),
                   lambda c: c.mount_point[2], lambda c, x: _mount(c, 2, x)),
    SweepParameter("mount_x", "m", "mount point fore-aft d_x in {0} [m]",
                   (0.0, 0.15, 0.35, 0.5),
                   lambda c: c.mount_point[0], lambda c, x: _mount(c, 0, x)),
    SweepParameter("vehicle_cd", "1", "vehicle C_D [-]", (0.5, 1.05, 2.0),
                   lambda c: c.vehicle_drag_coefficient,
                   lambda c, x: replace(c, vehicle_drag_coefficient=x)),
    SweepParameter("link_cd", "1", "link C_D [-]", (0.6, 1.1, 2.0),
                   lambda c: c.link_drag_coefficient,
                   lambda c, x: replace(c, link_drag_coefficient=x)),
    SweepParameter("motion_fraction", "1", "motion amplitude (fraction of each range) [-]",
                   (0.25, 0.5, 1.0),
                   lambda c: c.motion_fraction, lambda c, x: replace(c, motion_fraction=x)),
    SweepParameter("move_time", "s", "segment time [s]", (1.0, 2.5, 5.0),
                   lambda c: c.move_time, lambda c, x: replace(c, move_time=x)),
    SweepParameter("arm_density", "kg/m^3", "link density [kg/m^3]",
                   (400.0, round(_NOMINAL_LINK_DENSITY, 1), 1025.0, 1500.0),
                   lambda c: (c.link_density if c.link_density is not None
                              else round(_NOMINAL_LINK_DENSITY, 1)),
                   lambda c, x: replace(c, link_density=x)),
)}
"""The one-at-a-time sweeps of issue 20. BG 0 is neutral stability (no restoring
moment; the capsize criterion still applies); the nominal value of every parameter
is in its sweep (the nominal run is shared)."""


PAIR_PARTNERS: dict[str, tuple[float, ...]] = {
    "mount_z": (-0.25, -0.05),
    "motion_fraction": (0.5,),
    "arm_density": (1025.0,),
}
"""Two-parameter table: for each partner value, the BG that gives 2.5 % (root search
in BG with the partner fixed), kept when its bracket midpoint is within
:data:`PAPER_TOLERANCE`."""


def percent(x: float | None) -> str:
    """A volume ratio as a percentage (``"open"`` for none)."""
    return "open" if x is None else f"{100 * x:.3g} %"
