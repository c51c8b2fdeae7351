"""A variant of the study: its Fig. 40.6 sweep and its critical search (:class:`StudyResult`)."""

from __future__ import annotations

from concurrent.futures import Executor
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from uvms_pin.sim import Trajectory
from uvms_pin.studies.volume_ratio import cases
from uvms_pin.studies.volume_ratio.config import StudyConfig
from uvms_pin.studies.volume_ratio.search import CriticalSearch, search_critical_ratio

__all__ = ["StudyResult", "run_study"]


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
    sweep = cases.evaluate_ratios(config, config.sweep_ratios(), folder, executor, progress,
                      f"{config.variant}: Fig. 40.6")
    search = (search_critical_ratio(config, sweep, folder, executor,
                                    points_per_round=points_per_round, progress=progress)
              if critical else None)
    return StudyResult(config, sweep, search, folder)


def case_trajectory(result: StudyResult, ratio: float) -> Any:

    return Trajectory.load(result.folder / f"{result.config.case(ratio).key}.npz")
