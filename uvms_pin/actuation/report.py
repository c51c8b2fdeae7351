"""Reports of cylinder requirements: the peak table, CSV files and a plot.

Files are SI (column names carry the unit); the printed table and the plot use
mm, MPa, L/min and degrees for reading. Every file is written atomically.
"""

from __future__ import annotations

import csv
import io
from pathlib import Path
from typing import Any

import numpy as np

from uvms_pin._files import atomic_write_bytes, atomic_write_text
from uvms_pin.actuation.requirements import ActuationRequirements

__all__ = [
    "format_peak_table",
    "write_history_csv",
    "write_peaks_csv",
    "plot_requirements",
    "requirements_figure",
]

_HISTORY_COLUMNS = (
    ("angle", "angle_rad"),
    ("angle_rate", "angle_rate_rad_s"),
    ("torque", "torque_N_m"),
    ("stroke", "stroke_m"),
    ("stroke_rate", "stroke_rate_m_s"),
    ("force", "force_N"),
    ("pressure", "pressure_Pa"),
    ("flow", "flow_m3_s"),
    ("power", "power_W"),
)
_LITERS_PER_MINUTE = 60.0e3  # (m^3/s) -> (L/min)


_ROUND_OFF = 1e-9
"""Magnitudes below this (in the printed unit) are printed as 0: round-off, not load."""


def _num(x: float, width: int) -> str:
    """``x`` in ``width`` characters: 4 significant digits, fixed point where it fits."""
    if abs(x) < _ROUND_OFF:
        return f"{0:>{width}}"
    text = f"{x:.4g}"
    if "e" in text:
        text = f"{x:.2e}"
    return f"{text:>{width}}"


def format_peak_table(requirements: ActuationRequirements) -> str:
    """The peak values of every cylinder as a fixed-width text table (mm, MPa, L/min)."""
    header = (f"{'joint':<16} {'cylinder':<18}{'D/d mm':>7} {'|tau| N m':>10} {'push N':>9} "
              f"{'pull N':>9} {'stroke mm':>15} {'|s_dot| mm/s':>12} {'p MPa':>9} "
              f"{'p/supply':>8} {'Q L/min':>9} {'P W':>9}")
    lines = [header, "-" * len(header)]
    for row in requirements.peak_rows():
        bore_rod = f"{1e3 * row['bore_m']:g}/{1e3 * row['rod_m']:g}"
        stroke = (f"{1e3 * row['stroke_min_m']:.1f}-{1e3 * row['stroke_max_m']:.1f}"
                  f"/{1e3 * row['stroke_available_m']:g}")
        lines.append(
            f"{row['joint']:<16} {row['cylinder']:<18}{bore_rod:>7} "
            f"{_num(row['max_abs_torque_N_m'], 10)} {_num(row['max_push_N'], 9)} "
            f"{_num(row['max_pull_N'], 9)} {stroke:>15} "
            f"{_num(1e3 * row['max_abs_stroke_rate_m_s'], 12)} "
            f"{_num(1e-6 * row['max_pressure_Pa'], 9)} {row['pressure_ratio']:>8.2f} "
            f"{_num(_LITERS_PER_MINUTE * row['max_flow_m3_s'], 9)} "
            f"{_num(row['max_power_W'], 9)}")
    lines.append(f"supply pressure {1e-6 * requirements.supply_pressure:g} MPa; push/pull: "
                 "largest cylinder force each way; stroke: used range / available")
    lines.extend(requirements.notes)
    over = [r["joint"] for r in requirements.peak_rows() if r["pressure_ratio"] > 1.0]
    if over:
        lines.append(f"WARNING: the pressure exceeds the supply for {over}")
    return "\n".join(lines)


def write_history_csv(requirements: ActuationRequirements, path: Path) -> Path:
    """Every cylinder's history, one row per sample (SI); returns the path."""
    header = ["t_s"]
    columns = [requirements.t]
    for h in requirements.histories:
        for attr, suffix in _HISTORY_COLUMNS:
            header.append(f"{h.joint}_{suffix}")
            columns.append(getattr(h, attr))
    lines = [",".join(header)]
    lines += [",".join(f"{c[i]:.9g}" for c in columns) for i in range(requirements.t.size)]
    return atomic_write_text(Path(path), "\n".join(lines) + "\n")


def write_peaks_csv(requirements: ActuationRequirements, path: Path) -> Path:
    """The peak values, one row per cylinder (SI); returns the path."""
    rows = requirements.peak_rows()
    buffer = io.StringIO()
    writer = csv.DictWriter(buffer, fieldnames=list(rows[0]), lineterminator="\n")
    writer.writeheader()
    for row in rows:
        writer.writerow({k: (f"{v:.9g}" if isinstance(v, float) else v) for k, v in row.items()})
    return atomic_write_text(Path(path), buffer.getvalue())


def _save(fig: Any, path: Path) -> Path:
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=110)
    return atomic_write_bytes(Path(path), buffer.getvalue())


def plot_requirements(requirements: ActuationRequirements, path: Path, title: str = "") -> Path:
    """Force, stroke, stroke rate, pressure and power of every cylinder (PNG).

    Over time for a motion; as bars per cylinder for a single (static) sample.
    """
    import matplotlib.pyplot as plt

    fig = requirements_figure(requirements, title)
    try:
        return _save(fig, path)
    finally:
        plt.close(fig)


def requirements_figure(requirements: ActuationRequirements, title: str = "") -> Any:
    """The matplotlib figure of :func:`plot_requirements`."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    hs = requirements.histories
    supply = 1e-6 * requirements.supply_pressure
    quantities = (
        ("force", 1.0, "force [N] (+ push)"),
        ("stroke", 1e3, "stroke [mm]"),
        ("stroke_rate", 1e3, "stroke rate [mm/s]"),
        ("pressure", 1e-6, "pressure [MPa]"),
        ("power", 1.0, "hydraulic power [W]"),
    )
    if requirements.t.size > 1:
        fig, axes = plt.subplots(len(quantities), 1, figsize=(9, 11), sharex=True)
        for ax, (attr, scale, label) in zip(axes, quantities):
            for h in hs:
                ax.plot(h.t, scale * getattr(h, attr), label=f"{h.joint} ({h.cylinder_name})")
            ax.set_ylabel(label)
            ax.grid(True, alpha=0.3)
        axes[3].axhline(supply, color="k", ls="--", lw=0.8, label="supply")
        axes[-1].set_xlabel("time [s]")
        axes[0].legend(fontsize=7, ncol=2)
    else:
        fig, axes = plt.subplots(1, 3, figsize=(12, 4.5))
        names = [h.joint for h in hs]
        x = np.arange(len(hs))
        for ax, (attr, scale, label) in zip(axes, (quantities[0], quantities[1], quantities[3])):
            values = [scale * float(getattr(h, attr)[0]) for h in hs]
            ax.bar(x, values, color="tab:blue")
            if attr == "stroke":
                ax.bar(x, [1e3 * h.drive.cylinder.stroke for h in hs], fill=False,
                       edgecolor="k", label="available")
                ax.legend(fontsize=8)
            if attr == "pressure":
                ax.axhline(supply, color="k", ls="--", lw=0.8, label="supply")
                ax.legend(fontsize=8)
            ax.set_xticks(x, names, rotation=30, ha="right", fontsize=8)
            ax.set_ylabel(label)
            ax.grid(True, axis="y", alpha=0.3)
    fig.suptitle(title or f"Hydraulic cylinders: {requirements.source}")
    fig.tight_layout()
    return fig
