"""The study's figures: Fig. 40.6 (attitude against time per ratio) and the critical search."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from uvms_pin.sim import euler_zyx
from uvms_pin.studies.volume_ratio.config import PAPER_CRITICAL_RATIO
from uvms_pin.studies.volume_ratio.run import StudyResult, case_trajectory

__all__ = ["fig40_6_figure", "search_figure"]


def plot_fig40_6(result: StudyResult, path: Path) -> Path:
    """phi(t), theta(t) for each ratio: the equivalent of the paper's Fig. 40.6."""
    import matplotlib.pyplot as plt

    fig = fig40_6_figure(result)
    save_figure(fig, path)
    plt.close(fig)
    return path


def fig40_6_figure(result: StudyResult) -> Any:
    """The matplotlib figure of :func:`plot_fig40_6` (roll wrapped into [-180, 180] deg)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(2, 1, figsize=(8, 6.5), sharex=True)
    nominal = result.config.nominal_ratio
    for ratio in sorted(result.sweep):
        tr = case_trajectory(result, ratio)
        euler = np.degrees(euler_zyx(tr.R_WB))
        label = f"{100 * ratio:.3f} % ({100 * (ratio / nominal - 1):+.0f} %)"
        axes[0].plot(tr.t, euler[:, 0], label=label)
        axes[1].plot(tr.t, euler[:, 1], label=label)
    axes[0].set_ylabel("roll phi [deg]")
    axes[1].set_ylabel("pitch theta [deg]")
    axes[1].set_xlabel("time [s]")
    axes[0].set_title(f"Vehicle attitude while the arm moves ({result.config.variant} variant)")
    axes[0].legend(title="V_manip / V_vehicle", fontsize=8)
    for ax in axes:
        ax.grid(True, alpha=0.3)
    fig.tight_layout()
    return fig


def plot_search(results: Sequence[StudyResult], path: Path) -> Path:
    """Peak |phi|, |theta| (and tilt) against the volume ratio."""
    import matplotlib.pyplot as plt

    fig = search_figure(results)
    save_figure(fig, path)
    plt.close(fig)
    return path


def _log_axis_ticks(axis: Any, lo: float, hi: float) -> None:
    """Labelled ticks on a log axis from ``lo`` to ``hi`` (> 0).

    1-2-5 per decade, or every integer mantissa when the range spans less than a
    decade (a single label, "1", is not a scale).
    """
    import matplotlib.ticker

    subs = (1.0, 2.0, 5.0) if hi / lo > 10.0 else tuple(float(k) for k in range(1, 10))
    axis.set_major_locator(matplotlib.ticker.LogLocator(base=10.0, subs=subs))
    axis.set_major_formatter(matplotlib.ticker.FuncFormatter(lambda x, _: f"{x:g}"))
    axis.set_minor_locator(matplotlib.ticker.LogLocator(base=10.0, subs="all"))
    axis.set_minor_formatter(matplotlib.ticker.NullFormatter())


def search_figure(results: Sequence[StudyResult]) -> Any:
    """The matplotlib figure of :func:`plot_search`: one panel per variant."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, len(results), figsize=(6.5 * len(results), 4.5), squeeze=False)
    for ax, result in zip(axes[0], results):
        search = result.search
        assert search is not None
        ratios = np.array(sorted(search.evaluated))
        rows = [search.evaluated[r] for r in ratios]
        pct = 100 * ratios
        ax.plot(pct, [r["max_abs_phi_deg"] for r in rows], "o-", label="max |phi|")
        ax.plot(pct, [r["max_abs_theta_deg"] for r in rows], "s-", label="max |theta|")
        ax.plot(pct, [r["max_tilt_deg"] for r in rows], "^:", label="max tilt", alpha=0.7)
        ax.axhline(result.config.threshold_deg, color="k", lw=0.8, ls="--")
        ax.axvline(100 * PAPER_CRITICAL_RATIO, color="grey", lw=0.8, ls=":",
                   label="paper: 2.5 %")
        if search.critical is not None:
            ax.axvline(100 * search.critical, color="r", lw=1.0,
                       label=f"critical: {100 * search.critical:.3g} %")
        ax.set_xscale("log")
        lo, hi = ax.get_xlim()
        _log_axis_ticks(ax.xaxis, lo, hi)
        ax.set_xlabel("volume ratio V_manipulator / V_vehicle [%]")
        ax.set_ylabel("peak attitude [deg]")
        ax.set_title(f"{result.config.variant} variant, {result.config.duration:g} s horizon")
        ax.grid(True, which="both", alpha=0.3)
        ax.set_ylim(bottom=0.0, top=max(ax.get_ylim()[1], result.config.threshold_deg * 1.1))
        ax.legend(fontsize=8)
    fig.tight_layout()
    return fig


def save_figure(fig: Any, path: Path) -> None:
    import io

    from uvms_pin._files import atomic_write_bytes

    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=120)
    atomic_write_bytes(path, buffer.getvalue())
