"""The sensitivity study's files: ``sensitivity.csv``, its report section and headline."""

from __future__ import annotations

import csv
import io
import math
from collections.abc import Sequence
from concurrent.futures import Executor
from pathlib import Path
from typing import Any

from uvms_pin._files import atomic_write_text
from uvms_pin.errors import UVMSError
from uvms_pin.studies.sensitivity.parameters import (
    PAPER_TOLERANCE,
    PARAMETERS,
    percent,
)
from uvms_pin.studies.sensitivity.search import SensitivityResult
from uvms_pin.studies.volume_ratio import PAPER_CRITICAL_RATIO

__all__ = [
    "CSV_COLUMNS",
    "write_sensitivity_csv",
    "read_sensitivity_csv",
    "headline",
    "write_sensitivity_report",
    "mechanism_lines",
    "write_sensitivity_outputs",
    "add_headline_to_report",
]


CSV_COLUMNS = ("parameter", "value", "unit", "critical_ratio_lower", "critical_ratio_upper",
               "cases")
"""Columns of ``sensitivity.csv`` (ratios as fractions; ``cases``: cases evaluated by
that value's search, loaded or computed)."""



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
    parts = [f"{_fmt_value(r.parameter, r.value)} (critical ratio {percent(r.point.midpoint)}"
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
                 f"{percent(nominal_mid)}); varying {', '.join(others)} alone does not reach it")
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
            lines.append(f"| {name} | {p.value:g} {PARAMETERS[name].unit} | {percent(p.lower)} - "
                         f"{percent(p.upper)} | {p.cases} | {p.note} |")
    lines += ["", "## The inverse question: the value that gives 2.5 %", "",
              "| parameter | value for 2.5 % | bracket there | between sweep values |",
              "|---|---|---|---|"]
    for name, root in result.roots.items():
        if root.value is None or root.point is None:
            lines.append(f"| {name} | none in the swept range | | |")
        else:
            assert root.between is not None
            lines.append(f"| {name} | {root.value:.4g} {PARAMETERS[name].unit} | "
                         f"{percent(root.point.lower)} - {percent(root.point.upper)} | "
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
                     f"{percent(pt.lower)} - {percent(pt.upper)} | {'yes' if hit else 'no'} |")
    lines.append("")
    for name, fig in figures.items():
        lines.append(f"![{name}]({fig})")
        lines.append("")
    if mechanism:
        lines += mechanism_lines(mechanism)
    return atomic_write_text(Path(out) / "sensitivity.md", "\n".join(lines) + "\n")


def mechanism_lines(mechanism: dict[str, Any]) -> list[str]:
    """Report lines of :func:`uvms_pin.studies.mechanism.moment_budget`'s result."""
    from uvms_pin.studies.mechanism import WORK_LABELS

    peaks = mechanism["peak_moment_Nm"]
    order = sorted(peaks, key=lambda k: -peaks[k])
    lines = ["## Mechanism as BG -> 0", "",
             f"Moments about the vehicle's origin, in {{0}}, along the capsizing case at the "
             f"smallest positive BG ({1000 * mechanism['bg']:.3g} mm, ratio "
             f"{percent(mechanism['ratio'])}, passes 90 deg at t = "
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
              "`python sims/mechanism.py` (docs/study.md).", ""]
    return lines


def write_sensitivity_outputs(result: SensitivityResult, out: Path,
                              executor: Executor) -> dict[str, str]:
    """CSV files, figures, the moment budget at the smallest positive BG, the report.

    Returns:
        Label -> file name (relative to ``out``) of everything written.
    """
    from uvms_pin.studies.mechanism import moment_budget
    from uvms_pin.studies.sensitivity.plots import plot_all
    from uvms_pin.studies.volume_ratio.cases import evaluate_ratios

    out = Path(out)
    files = {p.stem: p.name for p in write_sensitivity_csv(result, out)}
    budget = None
    small = [p for p in result.points.get("bg", []) if p.value > 0 and p.upper is not None]
    if small:
        point = small[0]
        config = PARAMETERS["bg"].apply(result.nominal, point.value)
        summary = evaluate_ratios(config, [point.upper], out / "cases", executor, False, "bg")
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
