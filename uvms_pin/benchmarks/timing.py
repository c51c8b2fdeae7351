"""Timing harness: median time per call over repeated batches after warm-up."""

from __future__ import annotations

import statistics
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass

__all__ = ["Timing", "time_call"]


@dataclass(frozen=True)
class Timing:
    """Median seconds per call and the spread of the batches.

    Attributes:
        median: Median over batches of the mean time per call [s].
        low: Fastest batch [s per call].
        high: Slowest batch [s per call].
        calls: Calls per batch.
        batches: Number of batches.
    """

    median: float
    low: float
    high: float
    calls: int
    batches: int

    @property
    def us(self) -> float:
        """Median in microseconds."""
        return self.median * 1e6


def time_call(fn: Callable[[], object], *, repeat: int = 15, target: float = 0.02,
              warmup: int = 20) -> Timing:
    """Time ``fn()``: ``repeat`` batches of about ``target`` seconds each.

    Args:
        fn: The call to time (no arguments).
        repeat: Number of batches; the median batch is reported.
        target: Wanted duration of one batch [s] (sets the calls per batch).
        warmup: Calls before timing (caches, JIT).
    """
    for _ in range(warmup):
        fn()
    calls = 1
    while True:
        start = time.perf_counter()
        for _ in range(calls):
            fn()
        elapsed = time.perf_counter() - start
        if elapsed >= target / 4 or calls >= 1 << 20:
            break
        calls *= 2
    calls = max(1, int(calls * target / max(elapsed, 1e-9)))
    per_call = []
    for _ in range(max(1, repeat)):
        start = time.perf_counter()
        for _ in range(calls):
            fn()
        per_call.append((time.perf_counter() - start) / calls)
    return Timing(statistics.median(per_call), min(per_call), max(per_call), calls,
                  len(per_call))


def median_of_runs(fn: Callable[[], object], runs: int) -> Timing:
    """``fn()`` timed once per run over ``runs`` runs after one warm-up run [s per run].

    The median and the extremes of the runs, one call per run (for calls long enough to
    time alone: a batch, a rollout, an FDDP iteration).
    """
    fn()
    times = []
    for _ in range(runs):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return Timing(statistics.median(times), min(times), max(times), 1, runs)


def median_of_interleaved_runs(fns: Sequence[Callable[[], object]], runs: int) -> list[Timing]:
    """Each of ``fns`` timed once per run, alternating within each run, after one warm-up.

    For a ratio of two long calls on a shared machine: a change of the machine's load
    during the measurement then falls on both alike.
    """
    for fn in fns:
        fn()
    times: list[list[float]] = [[] for _ in fns]
    for _ in range(runs):
        for fn, kept in zip(fns, times, strict=True):
            start = time.perf_counter()
            fn()
            kept.append(time.perf_counter() - start)
    return [Timing(statistics.median(t), min(t), max(t), 1, runs) for t in times]
