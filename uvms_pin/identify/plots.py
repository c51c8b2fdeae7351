"""The identification's figures: per trial (measured, prior, identified), and the parameters."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from uvms_pin.identify.parameters import ParameterSpec

__all__ = ["plot_trials", "plot_parameters"]


def _pyplot() -> Any:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def plot_trials(session: Any, specs: Sequence[ParameterSpec], x: np.ndarray, out: Path) -> None:
    """``<trial>.png`` per trial: roll and pitch measured, with the prior and identified model."""
    plt = _pyplot()
    for group in (session.train, session.validate):
        if not group:
            continue
        problem = session.problem(specs, group)
        prior = problem.simulate(np.zeros(len(specs)), fixed=False)
        fitted = problem.simulate(x, fixed=False)
        for setup, a, b in zip(group, prior, fitted):
            fig, axes = plt.subplots(2, 1, figsize=(9, 5.5), sharex=True)
            for i, label in enumerate(("roll", "pitch")):
                ax = axes[i]
                ax.plot(a.t, a.measured[:, i], "k", lw=1.0, label="IMU")
                for res, color, name in ((a, "tab:blue", "prior model"),
                                         (b, "tab:red", "identified model")):
                    m = res.samples  # res.r is in degrees (Residuals, not divided by sigma)
                    ax.plot(res.t, res.measured[:, i] + res.r[i * m:(i + 1) * m], color,
                            lw=1.0, label=name)
                ax.set_ylabel(f"{label} [deg]")
                ax.grid(True, alpha=0.3)
            axes[0].legend(fontsize=8)
            axes[0].set_title(setup.name)
            axes[1].set_xlabel("trial time [s]")
            fig.tight_layout()
            fig.savefig(out / f"{setup.name}.png", dpi=90)
            plt.close(fig)


def plot_parameters(summary: Mapping[str, Any], path: Path) -> None:
    """Each fitted parameter's change from its prior with its 2-sigma interval.

    In units of its bound half-range.
    """
    plt = _pyplot()
    rows = [(n, p) for n, p in summary["parameters"].items() if p["fitted"]]
    fig, ax = plt.subplots(figsize=(7, 0.35 * len(rows) + 1.5))
    for i, (name, p) in enumerate(rows):
        half = 0.5 * (p["upper"] - p["lower"])
        dx = (p["value"] - p["prior"]) / half
        if p["std"] is not None:
            ax.errorbar(dx, i, xerr=2 * p["std"] / half, fmt="o", color="tab:red", capsize=3)
        else:
            ax.plot(dx, i, "x", color="gray")
    ax.axvline(0.0, color="k", lw=0.8)
    ax.set_yticks(range(len(rows)), [n for n, _ in rows], fontsize=8)
    ax.set_xlabel("(identified - prior) / bound half-range (bars: 2 standard errors; x: "
                  "undetermined)")
    ax.grid(True, axis="x", alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)
