"""Term-switching experiments: which term sets the critical ratio (issue 20, item 3).

At BG = 0.5-1 mm the critical volume ratio stays near 2.9 % although the arm's static
moment already exceeds the largest restoring moment ``m g BG`` there
(:mod:`uvms_pin.studies.mechanism`): the limit is dynamic. To find the term that fixes it,
the critical ratio is bracketed again by the study's own search
(:func:`uvms_pin.studies.sensitivity.critical_bracket`) with one term changed at a time
(:data:`EXPERIMENTS`): added mass off, drag off or doubled (on the vehicle, the arm,
both), the arm's rigid inertia scaled with its weight in water kept
(:mod:`uvms_pin.studies.inertia_scaling`), the vehicle's rotational inertia scaled, the arm
motion twice as fast or slow, and a horizon twice as long. The term whose change moves
the limit is the mechanism; a term whose change leaves the bracket where it is does not
set it.

Every case is a trajectory file like the study's others; the physics is the library's.
"""

from __future__ import annotations

import math
import tempfile
from collections.abc import Sequence
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

from uvms_pin.studies.volume_ratio import StudyConfig
from uvms_pin.sweep import InlineExecutor

__all__ = ["Experiment", "EXPERIMENTS", "SwitchRow", "run_switching", "nominal_midpoint",
           "switching_lines"]


@dataclass(frozen=True)
class Experiment:
    """One term changed from the nominal assumptions.

    Attributes:
        name: Short label (table row).
        term: The term it changes (``nominal``, ``added mass``, ``drag``, ``arm posture
            moment``, ``arm inertia``, ``vehicle inertia``, ``motion speed``,
            ``horizon``).
        changes: :class:`~uvms_pin.studies.volume_ratio.StudyConfig` fields it sets; a value
            ``("x", k)`` multiplies the nominal field by ``k``.
    """

    name: str
    term: str
    changes: dict[str, Any]

    def apply(self, config: StudyConfig) -> StudyConfig:
        """``config`` with this experiment's changes."""
        values = {}
        for field_name, change in self.changes.items():
            if isinstance(change, tuple) and change[0] == "x":
                values[field_name] = change[1] * getattr(config, field_name)
            else:
                values[field_name] = change
        return replace(config, **values)


EXPERIMENTS: tuple[Experiment, ...] = (
    Experiment("nominal", "nominal", {}),
    Experiment("added mass off", "added mass", {"added_mass": False}),
    Experiment("drag off", "drag", {"drag": False}),
    Experiment("drag x2 (vehicle and arm)", "drag",
               {"vehicle_drag_coefficient": ("x", 2.0), "link_drag_coefficient": ("x", 2.0)}),
    Experiment("vehicle drag x2", "drag", {"vehicle_drag_coefficient": ("x", 2.0)}),
    Experiment("arm drag x2", "drag", {"link_drag_coefficient": ("x", 2.0)}),
    Experiment("links neutrally buoyant (1025 kg/m^3)", "arm posture moment",
               {"link_density": 1025.0}),
    Experiment("links' weight in water halved (831 kg/m^3)", "arm posture moment",
               {"link_density": 831.0}),
    Experiment("arm rigid inertia x0.6", "arm inertia", {"arm_inertia_scale": 0.6}),
    Experiment("arm rigid inertia x2", "arm inertia", {"arm_inertia_scale": 2.0}),
    Experiment("vehicle rotational inertia x0.5", "vehicle inertia",
               {"vehicle_inertia_scale": 0.5}),
    Experiment("vehicle rotational inertia x2", "vehicle inertia",
               {"vehicle_inertia_scale": 2.0}),
    Experiment("motion 2x faster (segments 1.25 s)", "motion speed", {"move_time": ("x", 0.5)}),
    Experiment("motion 2x slower (segments 5 s)", "motion speed", {"move_time": ("x", 2.0)}),
    Experiment("horizon 40 s", "horizon", {"duration": ("x", 2.0)}),
)
"""The one-at-a-time changes. The arm's inertia goes down to x0.6, not x0.5: its jaws
(20 g in 8 cm^3, 2,500 kg/m^3) cannot lose more mass with their weight in water kept."""


@dataclass(frozen=True)
class SwitchRow:
    """The critical-ratio bracket of one experiment at one BG.

    Attributes:
        experiment: The change.
        bg: BG at nominal size [m].
        lower: Largest ratio that stays below 90 deg [fraction] (None: none found).
        upper: Smallest ratio that passes it [fraction] (None: none up to max_ratio).
        cases: Cases its search evaluated.
        note: Why the bracket is open (empty when closed).
    """

    experiment: Experiment
    bg: float
    lower: float | None
    upper: float | None
    cases: int
    note: str = ""

    @property
    def midpoint(self) -> float | None:
        """Geometric midpoint of the bracket [fraction], None when open."""
        if self.lower is None or self.upper is None:
            return None
        return math.sqrt(self.lower * self.upper)


def run_switching(bg: float = 0.0005, experiments: Sequence[Experiment] = EXPERIMENTS,
                  folder: Path | None = None, **config: Any) -> list[SwitchRow]:
    """Bracket the critical ratio for each experiment at one BG.

    Args:
        bg: BG at nominal size [m] (default 0.5 mm, in the dynamic regime).
        experiments: The changes (default :data:`EXPERIMENTS`).
        folder: Case folder (default: a temporary one).
        **config: Other :class:`~uvms_pin.studies.volume_ratio.StudyConfig` fields (default:
            the trimmed variant's nominal assumptions).

    Returns:
        One row per experiment, in order.
    """
    from uvms_pin.studies.sensitivity import critical_bracket

    base = StudyConfig(**{**config, "bg": bg})
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        where = Path(folder) if folder is not None else Path(tmp)
        guess: list[float] = []
        for experiment in experiments:
            point = critical_bracket(experiment.apply(base), experiment.name, bg, where,
                                     InlineExecutor(), start=guess)
            if experiment.term == "nominal" and point.midpoint is not None:
                guess = [point.lower, point.upper]  # type: ignore[list-item]
            rows.append(SwitchRow(experiment, bg, point.lower, point.upper, point.cases,
                                  point.note))
    return rows


def nominal_midpoint(rows: Sequence[SwitchRow], bg: float) -> float | None:
    """Bracket midpoint of the nominal experiment at ``bg`` [fraction] (None: none)."""
    return next((r.midpoint for r in rows if r.experiment.term == "nominal" and r.bg == bg),
                None)


def _pct(x: float | None) -> str:
    return "open" if x is None else f"{100 * x:.3g}"


def switching_lines(rows: Sequence[SwitchRow]) -> list[str]:
    """Markdown table of :func:`run_switching` (ratios in %, change against nominal)."""
    lines = ["| BG [mm] | change | term | critical ratio [%] | / nominal | note |",
             "|---|---|---|---|---|---|"]
    for r in rows:
        nominal = nominal_midpoint(rows, r.bg)
        factor = ("" if nominal is None or r.midpoint is None
                  else f"{r.midpoint / nominal:.3g}")
        lines.append(f"| {1000 * r.bg:.3g} | {r.experiment.name} | {r.experiment.term} | "
                     f"{_pct(r.lower)} - {_pct(r.upper)} | {factor} | {r.note} |")
    return lines
