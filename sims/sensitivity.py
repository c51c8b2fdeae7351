"""Sensitivity of the critical volume ratio to the paper's unstated assumptions (issue 20).

The paper states a critical ratio of 2.5 % but gives no BG, mount point, C_D or arm
motion. Around the nominal assumptions of the trimmed variant
(:class:`uvms_sims.volume_ratio.StudyConfig`), this module

* sweeps each assumption alone (:data:`PARAMETERS`) and brackets the critical ratio
  of every value with the study's own search
  (:func:`uvms_sims.volume_ratio.search_critical_ratio`): ``sensitivity.csv``;
* answers the inverse question: for each assumption alone, the value at which the
  critical ratio equals the paper's 2.5 % (:func:`find_root`, regula falsi on the
  log of the bracket midpoints), and for pairs of assumptions (BG with each other
  one on a coarse grid) the sets that reproduce 2.5 % +- 0.1 %:
  ``sensitivity_inverse.csv``, ``sensitivity_pairs.csv``;
* writes ``sensitivity.md`` (headline sentence, tables, figures), built from
  those files' numbers.

Every case is a trajectory file in the study's ``cases/`` folder, so an interrupted
run resumes. The physics is the library's; this module only changes assumptions.
"""

from __future__ import annotations

import csv
import io
import math
import sys
import time
from collections.abc import Callable, Sequence
from concurrent.futures import Executor
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

from uvms_pin._files import atomic_write_text
from uvms_pin.description import PAPER_PRESET
from uvms_pin.errors import UVMSError
from uvms_sims.volume_ratio import PAPER_CRITICAL_RATIO, StudyConfig, search_critical_ratio

__all__ = [
    "CSV_COLUMNS",
    "PARAMETERS",
    "PAIR_PARTNERS",
    "PAPER_TOLERANCE",
    "SweepParameter",
    "SensitivityPoint",
    "RootResult",
    "SensitivityResult",
    "critical_bracket",
    "find_root",
    "run_sensitivity",
    "write_sensitivity_csv",
    "read_sensitivity_csv",
    "headline",
    "write_sensitivity_report",
    "write_sensitivity_outputs",
    "mechanism_lines",
    "add_headline_to_report",
]

CSV_COLUMNS = ("parameter", "value", "unit", "critical_ratio_lower", "critical_ratio_upper",
               "cases")
"""Columns of ``sensitivity.csv`` (ratios as fractions; ``cases``: cases evaluated by
that value's search, loaded or computed)."""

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
    from uvms_sims.volume_ratio import _evaluate

    try:
        known = _evaluate(config, list(start) or [config.nominal_ratio], folder, executor,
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
                      f"{_pct(p.lower)} - {_pct(p.upper)} ({p.cases} cases)", progress)
        points[name] = row

        def evaluate(x: float, spec: SweepParameter = spec) -> SensitivityPoint:
            p = critical_bracket(spec.apply(nominal, x), spec.name, x, folder, executor,
                                 start=guess)
            _progress(f"root search {spec.name} = {x:.4g} {spec.unit}: {_pct(p.lower)} - "
                      f"{_pct(p.upper)}", progress)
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


def _pct(x: float | None) -> str:
    return "open" if x is None else f"{100 * x:.3g} %"


def _num(x: float | None) -> str:
    return "" if x is None else repr(float(x))


def _csv_text(header: Sequence[str], rows: Sequence[Sequence[Any]]) -> str:
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(header)
    writer.writerows(rows)
    return buffer.getvalue()


def write_sensitivity_csv(result: SensitivityResult, out: Path) -> list[Path]:
    """``sensitivity.csv`` (the sweeps), ``sensitivity_inverse.csv``, ``sensitivity_pairs.csv``.

    Open bracket ends are empty cells.
    """
    rows = [(p.parameter, repr(p.value), PARAMETERS[p.parameter].unit, _num(p.lower),
             _num(p.upper), p.cases)
            for name in result.points for p in result.points[name]]
    inverse = []
    for name, root in result.roots.items():
        pt = root.point
        inverse.append((name, _num(root.value), PARAMETERS[name].unit,
                        _num(pt.lower if pt else None), _num(pt.upper if pt else None),
                        root.iterations))
    pairs = []
    for partner, pv, root in result.pairs:
        pt = root.point
        hit = pt is not None and pt.midpoint is not None and \
            abs(pt.midpoint - PAPER_CRITICAL_RATIO) <= PAPER_TOLERANCE
        pairs.append((partner, repr(pv), PARAMETERS[partner].unit, _num(root.value),
                      _num(pt.lower if pt else None), _num(pt.upper if pt else None),
                      "yes" if hit else "no"))
    out = Path(out)
    return [
        atomic_write_text(out / "sensitivity.csv", _csv_text(CSV_COLUMNS, rows)),
        atomic_write_text(out / "sensitivity_inverse.csv", _csv_text(
            ("parameter", "value_for_2.5pct", "unit", "critical_ratio_lower",
             "critical_ratio_upper", "root_iterations"), inverse)),
        atomic_write_text(out / "sensitivity_pairs.csv", _csv_text(
            ("partner", "partner_value", "partner_unit", "bg_m", "critical_ratio_lower",
             "critical_ratio_upper", "reproduces_2.5pct"), pairs)),
    ]


def read_sensitivity_csv(path: Path) -> list[dict[str, Any]]:
    """Rows of a ``CSV_COLUMNS`` file (floats, None for open ends), checked.

    Raises:
        UVMSError: naming the file, the row and the column for a bad header or value.
    """
    path = Path(path)
    with path.open(newline="") as handle:
        reader = csv.reader(handle)
        header = next(reader, None)
        if header is None or tuple(header) != CSV_COLUMNS:
            raise UVMSError(f"{path}: header must be {','.join(CSV_COLUMNS)}, got {header!r}")
        rows = []
        for number, row in enumerate(reader, start=2):
            if len(row) != len(CSV_COLUMNS):
                raise UVMSError(f"{path}: line {number} has {len(row)} fields, "
                                f"expected {len(CSV_COLUMNS)}")
            item: dict[str, Any] = {"parameter": row[0], "unit": row[2]}
            if row[0] not in PARAMETERS:
                raise UVMSError(f"{path}: line {number}: parameter must be one of "
                                f"{tuple(PARAMETERS)}, got {row[0]!r}")
            for key, text in (("value", row[1]), ("critical_ratio_lower", row[3]),
                              ("critical_ratio_upper", row[4]), ("cases", row[5])):
                if text == "" and key.startswith("critical"):
                    item[key] = None
                    continue
                try:
                    number_value = float(text)
                except ValueError:
                    number_value = math.nan
                if not math.isfinite(number_value):
                    raise UVMSError(f"{path}: line {number}: {key} must be a finite number, "
                                    f"got {text!r}")
                item[key] = int(number_value) if key == "cases" else number_value
            rows.append(item)
    return rows


def _fmt_value(name: str, value: float) -> str:
    if name == "bg":
        return f"BG = {1000 * value:.3g} mm"
    unit = PARAMETERS[name].unit
    return f"{name} = {value:.3g}" + ("" if unit == "1" else f" {unit}")


def headline(result: SensitivityResult) -> str:
    """One sentence: which assumptions reproduce the paper's 2.5 %, with the numbers."""
    found = [r for r in result.roots.values() if r.value is not None and r.point is not None]
    pair_hits = [(partner, pv, r) for partner, pv, r in result.pairs
                 if r.point is not None and r.point.midpoint is not None
                 and abs(r.point.midpoint - PAPER_CRITICAL_RATIO) <= PAPER_TOLERANCE]
    nominal_mid = next((p.midpoint for p in result.points.get("bg", [])
                        if p.value == result.nominal.bg), None)
    parts = [f"{_fmt_value(r.parameter, r.value)} (critical ratio {_pct(r.point.midpoint)}"
             + ("" if abs(r.point.midpoint - PAPER_CRITICAL_RATIO) <= PAPER_TOLERANCE  # type: ignore[operator]
                else ", the closest the root search reached")
             + ")" for r in found]
    sentence = "The paper's 2.5 % is reproduced, one assumption at a time, only by "
    if parts:
        sentence += " or ".join(parts)
    else:
        sentence = "No single assumption swept here reproduces the paper's 2.5 %"
    others = sorted(set(result.roots) - {r.parameter for r in found})
    sentence += (f", with the others at their nominal values (nominal trimmed critical ratio "
                 f"{_pct(nominal_mid)}); varying {', '.join(others)} alone does not reach it")
    if pair_hits:
        sentence += "; with two assumptions together, " + ", ".join(
            f"{_fmt_value(partner, pv)} with {_fmt_value('bg', r.value)}"
            for partner, pv, r in pair_hits)
        sentence += " also give 2.5 % +- 0.1 %"
    return sentence + "."


def write_sensitivity_report(result: SensitivityResult, out: Path,
                             figures: dict[str, str],
                             mechanism: dict[str, Any] | None = None) -> Path:
    """``sensitivity.md``: headline, sweep table, inverse table, pairs, mechanism."""
    lines = ["# Sensitivity of the critical volume ratio (issue 20)", "",
             f"**{headline(result)}**", "",
             f"Generated by `uvms paper` (sensitivity part: {result.wall_time:.0f} s wall). "
             "Each value's critical ratio is bracketed to "
             f"{100 * result.nominal.tolerance:g} % (relative) by the study's search; every "
             "other assumption is the trimmed variant's nominal one. Files: `sensitivity.csv`, "
             "`sensitivity_inverse.csv`, `sensitivity_pairs.csv`, "
             + ", ".join(f"`{f}`" for f in figures.values()) + ".", "",
             "## One at a time", "",
             "| parameter | value | critical ratio (bracket) | cases | note |",
             "|---|---|---|---|---|"]
    for name, row in result.points.items():
        for p in row:
            lines.append(f"| {name} | {p.value:g} {PARAMETERS[name].unit} | {_pct(p.lower)} - "
                         f"{_pct(p.upper)} | {p.cases} | {p.note} |")
    lines += ["", "## The inverse question: the value that gives 2.5 %", "",
              "| parameter | value for 2.5 % | bracket there | between sweep values |",
              "|---|---|---|---|"]
    for name, root in result.roots.items():
        if root.value is None or root.point is None:
            lines.append(f"| {name} | none in the swept range | | |")
        else:
            assert root.between is not None
            lines.append(f"| {name} | {root.value:.4g} {PARAMETERS[name].unit} | "
                         f"{_pct(root.point.lower)} - {_pct(root.point.upper)} | "
                         f"{root.between[0]:g} - {root.between[1]:g} |")
    lines += ["", "## Two assumptions together (BG root for each partner value)", "",
              "| partner | BG for 2.5 % | bracket there | reproduces 2.5 % +- 0.1 % |",
              "|---|---|---|---|"]
    for partner, pv, root in result.pairs:
        pt = root.point
        if root.value is None or pt is None:
            lines.append(f"| {_fmt_value(partner, pv)} | none for BG <= 5 mm | | no |")
            continue
        hit = pt.midpoint is not None and abs(pt.midpoint - PAPER_CRITICAL_RATIO) <= \
            PAPER_TOLERANCE
        lines.append(f"| {_fmt_value(partner, pv)} | {1000 * root.value:.3g} mm | "
                     f"{_pct(pt.lower)} - {_pct(pt.upper)} | {'yes' if hit else 'no'} |")
    lines.append("")
    for name, fig in figures.items():
        lines.append(f"![{name}]({fig})")
        lines.append("")
    if mechanism:
        lines += mechanism_lines(mechanism)
    return atomic_write_text(Path(out) / "sensitivity.md", "\n".join(lines) + "\n")


def mechanism_lines(mechanism: dict[str, Any]) -> list[str]:
    """Report lines of :func:`uvms_sims.mechanism.moment_budget`'s result."""
    from uvms_sims.mechanism import WORK_LABELS

    peaks = mechanism["peak_moment_Nm"]
    order = sorted(peaks, key=lambda k: -peaks[k])
    lines = ["## Mechanism as BG -> 0", "",
             f"Moments about the vehicle's origin, in {{0}}, along the capsizing case at the "
             f"smallest positive BG ({1000 * mechanism['bg']:.3g} mm, ratio "
             f"{_pct(mechanism['ratio'])}, passes 90 deg at t = "
             f"{mechanism['capsize_time']:.3g} s), up to that time: peak and mean of the "
             "horizontal (roll-pitch) moment per term [N m], and the term's work on the "
             "roll-pitch rotation [mJ] (positive: it drives the tilt):", "",
             "| term | peak [N m] | mean [N m] | work [mJ] |", "|---|---|---|---|"]
    for k in order:
        lines.append(f"| {WORK_LABELS[k]} | {peaks[k]:.3g} | "
                     f"{mechanism['mean_moment_Nm'][k]:.3g} | "
                     f"{1000 * mechanism['work_J'][k]:.3g} |")
    split = mechanism["split"]
    lines += ["", f"The largest term is {WORK_LABELS[order[0]]}, the next "
              f"{WORK_LABELS[order[1]]}. Restoring = the vehicle and the arm at its trim "
              "posture (m g BG sin(tilt), nil at BG = 0; peak "
              f"{split['system restoring']:.3g} N m, i.e. m g BG at 90 deg); arm posture = "
              "the arm's static moment minus its value at the trim posture (peak "
              f"{split['arm posture']:.3g} N m, {split['static_excess']:.3g} times the "
              "largest restoring moment). The balance M_RB a = sum of the terms holds to "
              f"{mechanism['balance_residual_Nm']:.2g} N m. Which term sets the critical "
              "ratio (the term-switching experiments) and the other BGs: "
              "`python -m uvms_sims.mechanism` (docs/study.md).", ""]
    return lines


def write_sensitivity_outputs(result: SensitivityResult, out: Path,
                              executor: Executor) -> dict[str, str]:
    """CSV files, figures, the moment budget at the smallest positive BG, the report.

    Returns:
        Label -> file name (relative to ``out``) of everything written.
    """
    from uvms_sims.mechanism import moment_budget
    from uvms_sims.sensitivity_plots import plot_all
    from uvms_sims.volume_ratio import _evaluate

    out = Path(out)
    files = {p.stem: p.name for p in write_sensitivity_csv(result, out)}
    budget = None
    small = [p for p in result.points.get("bg", []) if p.value > 0 and p.upper is not None]
    if small:
        point = small[0]
        config = PARAMETERS["bg"].apply(result.nominal, point.value)
        summary = _evaluate(config, [point.upper], out / "cases", executor, False, "bg")
        budget = moment_budget(out / "cases" / f"{config.case(point.upper).key}.npz",
                               bg=point.value, ratio=point.upper,
                               capsize_time=summary[point.upper].get("capsize_time"))
    figures = plot_all(result, out, budget)
    files.update(figures)
    files["sensitivity_report"] = write_sensitivity_report(result, out, figures, budget).name
    return files


def add_headline_to_report(report: Path, result: SensitivityResult) -> Path:
    """Put the headline sentence under the title of the study's ``report.md``."""
    lines = Path(report).read_text().splitlines()
    lines[1:1] = ["", f"**Which assumptions give the paper's 2.5 %:** {headline(result)} "
                  "(details: `sensitivity.md`)"]
    return atomic_write_text(Path(report), "\n".join(lines) + "\n")
