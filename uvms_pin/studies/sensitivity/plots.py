"""Figures of the sensitivity study: per parameter, tornado, moments, term switching."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from uvms_pin.studies.mechanism import DETAILED_TERMS, WORK_LABELS
from uvms_pin.studies.sensitivity import PARAMETERS, SensitivityResult
from uvms_pin.studies.volume_ratio import PAPER_CRITICAL_RATIO, save_figure

__all__ = ["plot_parameter", "plot_tornado", "plot_moments", "plot_switching", "plot_all"]


def _pyplot() -> Any:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def matplotlib_ticker() -> Any:
    """``matplotlib.ticker`` (imported with the Agg backend chosen)."""
    _pyplot()
    import matplotlib.ticker

    return matplotlib.ticker


def plot_parameter(result: SensitivityResult, name: str, path: Path) -> Path:
    """Critical ratio (bracket) against one parameter, the paper's 2.5 %, the nominal."""
    plt = _pyplot()
    spec = PARAMETERS[name]
    points = [p for p in result.points[name] if p.midpoint is not None]
    scale = 1000.0 if name == "bg" else 1.0
    fig, ax = plt.subplots(figsize=(6, 4))
    x = np.array([p.value for p in points]) * scale
    if spec.log_axis:  # BG = 0 drawn at a tenth of the smallest positive value
        positive = x[x > 0]
        x = np.where(x > 0, x, positive.min() / 10 if positive.size else 1e-3)
        ax.set_xscale("log")
    lo = np.array([100 * p.lower for p in points])  # type: ignore[operator]
    hi = np.array([100 * p.upper for p in points])  # type: ignore[operator]
    ax.fill_between(x, lo, hi, alpha=0.3, label="bracket")
    ax.plot(x, np.sqrt(lo * hi), "o-", label="critical ratio")
    ax.axhline(100 * PAPER_CRITICAL_RATIO, color="k", ls="--", lw=0.8, label="paper: 2.5 %")
    nominal = spec.nominal(result.nominal) * scale
    nominal_points = [p for p in points if np.isclose(p.value * scale, nominal)]
    if nominal_points:
        ax.plot([nominal], [100 * nominal_points[0].midpoint], "r*", ms=14, label="nominal")
    root = result.roots.get(name)
    if root is not None and root.value is not None:
        ax.axvline(root.value * scale, color="g", lw=0.8, label="2.5 % here")
    ax.set_yscale("log")
    ax.set_xlabel(spec.label + (" (0 at the left end)" if spec.log_axis else ""))
    ax.set_ylabel("critical volume ratio [%]")
    ax.set_title(f"Critical ratio against {name}")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    save_figure(fig, path)
    plt.close(fig)
    return path


def plot_tornado(result: SensitivityResult, path: Path) -> Path:
    """Range of the critical ratio per parameter over its sweep (log ratio axis)."""
    plt = _pyplot()
    nominal_point = next(p for p in result.points["bg"] if p.value == result.nominal.bg) \
        if "bg" in result.points else None
    rows = []
    for name, points in result.points.items():
        mids = [100 * p.midpoint for p in points if p.midpoint is not None]
        if mids:
            rows.append((name, min(mids), max(mids)))
    rows.sort(key=lambda r: np.log(r[2] / r[1]))
    fig, ax = plt.subplots(figsize=(7, 0.5 * len(rows) + 1.5))
    for i, (name, lo, hi) in enumerate(rows):
        ax.barh(i, hi - lo, left=lo, color="tab:blue", alpha=0.7)
        ax.text(hi, i, f" {lo:.3g}-{hi:.3g} %", va="center", fontsize=8)
    ax.set_yticks(range(len(rows)), [r[0] for r in rows])
    ax.set_xscale("log")
    ax.axvline(100 * PAPER_CRITICAL_RATIO, color="k", ls="--", lw=0.8, label="paper: 2.5 %")
    if nominal_point is not None and nominal_point.midpoint is not None:
        ax.axvline(100 * nominal_point.midpoint, color="r", lw=0.8, label="nominal")
    ax.set_xlabel("critical volume ratio over the sweep [%]")
    ax.set_title("Which assumption moves the critical ratio most")
    ax.legend(fontsize=8, loc="lower right")
    fig.tight_layout()
    save_figure(fig, path)
    plt.close(fig)
    return path


def plot_moments(budget: dict[str, Any], path: Path) -> Path:
    """Roll and pitch moment per term (``DETAILED_TERMS``) along a capsizing run."""
    plt = _pyplot()
    series = budget["series"]
    t = series["t"]
    fig, axes = plt.subplots(2, 1, figsize=(9, 7), sharex=True)
    styles = ("-", "-", "--", "--", ":", "-.", "-.", ":")
    for axis, ax in enumerate(axes):
        for term, style in zip(DETAILED_TERMS, styles):
            ax.plot(t, series[term][:, axis], ls=style, lw=1.2, label=WORK_LABELS[term])
        ax.axvline(budget["capsize_time"], color="k", ls=":", lw=0.8)
        ax.set_ylabel(f"moment about {'x' if axis == 0 else 'y'} of {{0}} [N m]")
        ax.grid(True, alpha=0.3)
    axes[0].set_title(f"Moments on the vehicle, BG = {1000 * budget['bg']:.3g} mm, ratio "
                      f"{100 * budget['ratio']:.3g} % (dotted line: passes 90 deg)")
    axes[0].legend(fontsize=7, ncol=2)
    axes[1].set_xlabel("time [s]")
    fig.tight_layout()
    save_figure(fig, path)
    plt.close(fig)
    return path


def plot_switching(rows: Sequence[Any], path: Path) -> Path:
    """Critical ratio of each term-switching experiment relative to the nominal, per BG.

    Args:
        rows: :func:`uvms_pin.studies.switching.run_switching` rows (one or more BGs).
        path: PNG file to write.
    """
    from uvms_pin.studies.switching import nominal_midpoint

    plt = _pyplot()
    bgs = sorted({r.bg for r in rows})
    names = list(dict.fromkeys(r.experiment.name for r in rows
                               if r.experiment.term != "nominal"))
    fig, ax = plt.subplots(figsize=(8, 0.42 * len(names) + 1.6))
    height = 0.8 / len(bgs)
    for j, bg in enumerate(bgs):
        nominal = nominal_midpoint(rows, bg)
        ratio = {r.experiment.name: r.midpoint for r in rows if r.bg == bg}
        y = [i + (j - (len(bgs) - 1) / 2) * height for i in range(len(names))]
        x = [(ratio.get(n) or np.nan) / nominal if nominal else np.nan for n in names]
        ax.barh(y, np.array(x) - 1.0, left=1.0, height=height,
                label=f"BG = {1000 * bg:.3g} mm (nominal {100 * nominal:.3g} %)"
                if nominal else f"BG = {1000 * bg:.3g} mm")
    ax.axvline(1.0, color="k", lw=0.8)
    ax.set_xscale("log")
    ax.set_xticks([t for t in (0.5, 0.7, 1.0, 1.5, 2.0, 3.0, 5.0)
                   if ax.get_xlim()[0] <= t <= ax.get_xlim()[1]])
    ax.xaxis.set_major_formatter(matplotlib_ticker().FormatStrFormatter("%g"))
    ax.xaxis.set_minor_formatter(matplotlib_ticker().NullFormatter())
    ax.set_yticks(range(len(names)), names, fontsize=8)
    ax.invert_yaxis()
    ax.set_xlabel("critical volume ratio / nominal critical ratio [-] (log)")
    ax.set_title("One term changed at a time: which moves the critical ratio")
    ax.grid(True, axis="x", which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    save_figure(fig, path)
    plt.close(fig)
    return path


def plot_all(result: SensitivityResult, out: Path,
             budget: dict[str, Any] | None = None) -> dict[str, str]:
    """Every figure; returns label -> file name (relative to ``out``)."""
    out = Path(out)
    files = {}
    for name in result.points:
        files[name] = plot_parameter(result, name, out / f"sensitivity_{name}.png").name
    files["tornado"] = plot_tornado(result, out / "sensitivity_tornado.png").name
    if budget is not None:
        files["moments"] = plot_moments(budget, out / "sensitivity_moments.png").name
    return files
