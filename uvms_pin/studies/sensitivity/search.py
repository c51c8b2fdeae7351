"""The sensitivity searches: the critical ratio per swept value, the value giving 2.5 %."""

from __future__ import annotations

import math
import sys
import time
from collections.abc import Callable, Sequence
from concurrent.futures import Executor
from dataclasses import dataclass
from pathlib import Path

from uvms_pin.errors import UVMSError
from uvms_pin.studies.sensitivity.parameters import (
    PAIR_PARTNERS,
    PARAMETERS,
    SweepParameter,
    percent,
)
from uvms_pin.studies.volume_ratio import PAPER_CRITICAL_RATIO, StudyConfig, search_critical_ratio

__all__ = [
    "SensitivityPoint",
    "RootResult",
    "SensitivityResult",
    "critical_bracket",
    "find_root",
    "run_sensitivity",
]


@dataclass(frozen=True)
class SensitivityPoint:
    """One value of one assumption and its critical-ratio bracket.

    Attributes:
        parameter: Name (:data:`PARAMETERS`).
        value: Its value [unit].
        lower: Largest ratio that stays below 90 deg (None: none found).
        upper: Smallest ratio that passes it (None: none up to max_ratio).
        cases: Cases the search evaluated.
        note: Why the bracket is open (empty when it is closed).
    """

    parameter: str
    value: float
    lower: float | None
    upper: float | None
    cases: int
    note: str = ""

    @property
    def midpoint(self) -> float | None:
        """Geometric midpoint of the bracket [fraction], None when it is open."""
        if self.lower is None or self.upper is None:
            return None
        return math.sqrt(self.lower * self.upper)


@dataclass(frozen=True)
class RootResult:
    """The value of one assumption at which the critical ratio equals the target.

    Attributes:
        parameter: Name.
        value: The root [unit] (None: the midpoints never cross the target).
        point: The bracket computed at the root (None without a root).
        iterations: Root-search evaluations after the sweep.
        between: The two sweep values that bracket the root (None without one).
    """

    parameter: str
    value: float | None
    point: SensitivityPoint | None
    iterations: int
    between: tuple[float, float] | None


@dataclass
class SensitivityResult:
    """Everything the sensitivity study produced.

    Attributes:
        nominal: The nominal configuration.
        points: The one-at-a-time sweeps, parameter -> points in value order.
        roots: parameter -> root of the inverse question.
        pairs: Two-parameter sets (partner name, partner value, BG root result).
        wall_time: Wall time of the sensitivity runs [s].
        cpu_time: CPU time of this process and its finished children [s].
    """

    nominal: StudyConfig
    points: dict[str, list[SensitivityPoint]]
    roots: dict[str, RootResult]
    pairs: list[tuple[str, float, RootResult]]
    wall_time: float = 0.0
    cpu_time: float = 0.0


def critical_bracket(config: StudyConfig, parameter: str, value: float, folder: Path,
                     executor: Executor, *, start: Sequence[float] = ()) -> SensitivityPoint:
    """Bracket the critical ratio of ``config`` (the study's search, no progress bars).

    Args:
        config: The assumptions (``parameter`` already set to ``value``).
        parameter: Name recorded in the point.
        value: Value recorded in the point.
        folder: The study's case folder.
        executor: Where the cases run.
        start: Ratios to evaluate first (a guess of the bracket saves rounds).

    Returns:
        The point; a search that cannot run (e.g. an arm too heavy to trim) gives an
        open bracket with the one-line reason in ``note``.
    """
    from uvms_pin.studies.volume_ratio.cases import evaluate_ratios

    try:
        known = evaluate_ratios(config, list(start) or [config.nominal_ratio], folder, executor,
                          False, parameter)
        search = search_critical_ratio(config, known, folder, executor, progress=False)
    except UVMSError as exc:
        return SensitivityPoint(parameter, float(value), None, None, 0,
                                str(exc).splitlines()[0])
    note = ""
    if search.upper is None:
        note = f"no capsize up to a ratio of {config.max_ratio:g}"
    elif search.lower is None:
        note = f"capsizes down to a ratio of {config.min_ratio:g}"
    return SensitivityPoint(parameter, float(value),
                            None if search.lower is None else float(search.lower),
                            None if search.upper is None else float(search.upper),
                            len(search.evaluated), note)


def find_root(points: Sequence[SensitivityPoint],
              evaluate: Callable[[float], SensitivityPoint], *,
              target: float = PAPER_CRITICAL_RATIO, rtol: float = 0.02,
              max_iterations: int = 4) -> RootResult:
    """Value at which the critical ratio equals ``target``: regula falsi on midpoints.

    The function solved is ``f(x) = log(midpoint(x) / target)`` with ``midpoint`` the
    geometric center of the bracket at ``x``. The first sign change of ``f`` between
    consecutive swept values (closed brackets only) starts a false-position search
    (Illinois variant) that calls ``evaluate`` at each new estimate, until
    ``|midpoint / target - 1| <= rtol`` or ``max_iterations`` evaluations.

    Args:
        points: The sweep of one parameter, in value order.
        evaluate: Value -> its bracket (runs a critical-ratio search).
        target: Critical ratio sought [fraction] (paper: 0.025).
        rtol: Relative tolerance on the midpoint (use the bracket's own width).
        max_iterations: Largest number of ``evaluate`` calls.

    Returns:
        The root, its bracket and the two sweep values around it; no root (value
        None) when no two consecutive closed brackets straddle the target.
    """
    name = points[0].parameter if points else ""
    closed = [p for p in points if p.midpoint is not None]

    def f(p: SensitivityPoint) -> float:
        return math.log(p.midpoint / target)  # type: ignore[operator]

    for p in closed:
        if abs(f(p)) <= math.log1p(rtol):
            return RootResult(name, p.value, p, 0, (p.value, p.value))
    for a, b in zip(closed, closed[1:]):
        if f(a) * f(b) < 0:
            break
    else:
        return RootResult(name, None, None, 0, None)
    between = (a.value, b.value)
    fa, fb = f(a), f(b)
    best, side, iterations = a if abs(fa) < abs(fb) else b, 0, 0
    while iterations < max_iterations:
        x = (a.value * fb - b.value * fa) / (fb - fa)
        p = evaluate(x)
        iterations += 1
        if p.midpoint is None:
            break
        fx = f(p)
        if abs(fx) < abs(f(best)):
            best = p
        if abs(fx) <= math.log1p(rtol):
            break
        if fx * fb > 0:
            b, fb = p, fx
            if side == -1:
                fa /= 2.0
            side = -1
        else:
            a, fa = p, fx
            if side == 1:
                fb /= 2.0
            side = 1
    return RootResult(name, best.value, best, iterations, between)


def _progress(message: str, enabled: bool) -> None:
    if enabled:
        print(f"uvms paper: sensitivity: {message}", file=sys.stderr, flush=True)


def run_sensitivity(nominal: StudyConfig, out: Path, executor: Executor, *,
                    parameters: Sequence[str] | None = None,
                    pairs: dict[str, tuple[float, ...]] | None = None,
                    progress: bool = True) -> SensitivityResult:
    """Run the sweeps, the inverse question and the two-parameter table.

    Args:
        nominal: The nominal assumptions (trimmed variant).
        out: Results folder (cases in ``out / "cases"``).
        executor: Where the cases run (local pool, inline or Dask).
        parameters: Names to sweep (default: all of :data:`PARAMETERS`).
        pairs: Partner values for the BG root search (default :data:`PAIR_PARTNERS`;
            empty to skip).
        progress: One line per search on stderr.

    Returns:
        The result (write it with :func:`write_sensitivity_csv` and
        :func:`write_sensitivity_report`).
    """
    if nominal.variant != "trimmed":
        raise UVMSError(f"the sensitivity study varies the trimmed variant, got "
                        f"variant={nominal.variant!r}")
    folder = Path(out) / "cases"
    names = list(parameters) if parameters is not None else list(PARAMETERS)
    pairs = PAIR_PARTNERS if pairs is None else pairs
    start_wall, start_cpu = time.perf_counter(), _cpu_time()
    base = critical_bracket(nominal, "nominal", 0.0, folder, executor)
    guess = [base.lower, base.upper] if base.midpoint is not None else []
    points: dict[str, list[SensitivityPoint]] = {}
    roots: dict[str, RootResult] = {}
    total = sum(len(PARAMETERS[n].values) for n in names)
    done = 0
    for name in names:
        spec = PARAMETERS[name]
        row = []
        for value in spec.values:
            row.append(critical_bracket(spec.apply(nominal, value), name, value, folder,
                                        executor, start=guess))
            done += 1
            p = row[-1]
            _progress(f"{done}/{total} {name} = {value:g} {spec.unit}: critical ratio "
                      f"{percent(p.lower)} - {percent(p.upper)} ({p.cases} cases)", progress)
        points[name] = row

        def evaluate(x: float, spec: SweepParameter = spec) -> SensitivityPoint:
            p = critical_bracket(spec.apply(nominal, x), spec.name, x, folder, executor,
                                 start=guess)
            _progress(f"root search {spec.name} = {x:.4g} {spec.unit}: {percent(p.lower)} - "
                      f"{percent(p.upper)}", progress)
            return p

        roots[name] = find_root(row, evaluate, rtol=nominal.tolerance)
    pair_results: list[tuple[str, float, RootResult]] = []
    bg = PARAMETERS["bg"]
    for partner, values in pairs.items():
        for pv in values:
            fixed = PARAMETERS[partner].apply(nominal, pv)

            def evaluate_bg(x: float, fixed: StudyConfig = fixed) -> SensitivityPoint:
                return critical_bracket(bg.apply(fixed, x), "bg", x, folder, executor,
                                        start=guess)

            sweep = [evaluate_bg(x) for x in bg.values if x <= 0.005]
            root = find_root(sweep, evaluate_bg, rtol=nominal.tolerance)
            _progress(f"pair {partner} = {pv:g}: BG for 2.5 % = "
                      f"{'none' if root.value is None else f'{1000 * root.value:.3g} mm'}",
                      progress)
            pair_results.append((partner, pv, root))
    return SensitivityResult(nominal, points, roots, pair_results,
                             time.perf_counter() - start_wall, _cpu_time() - start_cpu)


def _cpu_time() -> float:
    import resource

    own = resource.getrusage(resource.RUSAGE_SELF)
    children = resource.getrusage(resource.RUSAGE_CHILDREN)
    return own.ru_utime + own.ru_stime + children.ru_utime + children.ru_stime
