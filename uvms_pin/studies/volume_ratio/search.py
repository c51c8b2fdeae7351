"""The bracketing search of the critical volume ratio (the smallest ratio that capsizes)."""

from __future__ import annotations

from concurrent.futures import Executor
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from uvms_pin.studies.volume_ratio import cases
from uvms_pin.studies.volume_ratio.config import StudyConfig

__all__ = ["CriticalSearch"]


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
        evaluated.update(cases.evaluate_ratios(config, ratios, folder, executor, progress, desc))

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
