"""The files of an identification: ``identified.urdf``, ``summary.json``, ``report.md``, plots.

``summary.json`` holds ``parameters`` (per name: ``value``, ``std``, ``unit``,
``prior``, ``determined``, ``fitted``, bounds and meaning; ``std`` is null for a
parameter the data do not determine or that was not fitted), ``derived`` (the net
buoyancy), ``train`` and ``validation`` (per trial ``pitch_rmse_deg`` and
``roll_rmse_deg`` of the identified model and ``prior_*`` of the model as given, and
their means), ``cross_validation`` (per fold and the held-out means) and ``fit``
(iterations, cost, wall time, evaluations, singular values, correlations).
``held_at_prior`` marks a parameter the data do not determine, held at its prior: one
the default selection left out at the prior, or one the fit tried and found undetermined
(the fit is then repeated without it). ``report.md`` is written from
``summary.json`` alone.
"""

from __future__ import annotations

import json
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from uvms_pin._files import atomic_write_text
from uvms_pin.identify.parameters import ParameterSpec

__all__ = ["write_outputs", "write_report", "trial_table"]


def _means(trials: Mapping[str, Mapping[str, float]], prefix: str = "") -> dict[str, float]:
    if not trials:
        return {}
    return {f"mean_{prefix}{k}": float(np.mean([t[f"{prefix}{k}"] for t in trials.values()]))
            for k in ("pitch_rmse_deg", "roll_rmse_deg")}


def trial_table(prior: Mapping[str, Any], identified: Mapping[str, Any]) -> dict[str, Any]:
    """``{"trials": {name: {...}}, "mean_...": ...}`` of a set of trials."""
    trials = {name: {**identified[name], **{f"prior_{k}": v for k, v in prior[name].items()
                                              if k != "samples"}} for name in identified}
    return {"trials": trials, **_means(trials), **_means(trials, "prior_")}


def _parameters(session: Any, specs: Sequence[ParameterSpec], doc: Mapping[str, Any]
                ) -> dict[str, Any]:
    fitted = dict(zip(doc["names"], range(len(doc["names"]))))
    undetermined = set(doc.get("undetermined", ())) | set(doc.get("not_chosen", ()))
    out = {}
    for name, spec in session.catalog.items():
        entry: dict[str, Any] = {"value": spec.prior, "std": None, "unit": spec.unit,
                                 "prior": spec.prior, "determined": False, "fitted": False,
                                 "held_at_prior": name in undetermined,
                                 "lower": spec.lower, "upper": spec.upper,
                                 "meaning": spec.meaning}
        if name in fitted:
            k = fitted[name]
            x = float(doc["x"][k])
            entry.update(value=spec.value(x), fitted=True, determined=bool(doc["determined"][k]))
            if entry["determined"]:
                entry["std"] = abs(spec.slope(x)) * float(doc["std"][k])
        out[name] = entry
    return out


def write_outputs(session: Any, specs: Sequence[ParameterSpec], doc: Mapping[str, Any],
                  folds: Sequence[Mapping[str, Any]], out: Path, wall_s: float) -> dict[str, Any]:
    """Write every file of the run in ``out``; return the summary."""
    x = np.array(doc["x"])
    train_problem = session.problem(specs, session.train)
    values = train_problem.values(x)
    model = train_problem.model
    identified = model.model_at(values)
    zero = np.zeros(len(specs))
    summary: dict[str, Any] = {
        "model": session.config.replay.model,
        "parameters": _parameters(session, specs, doc),
        "derived": {"net_buoyancy_kg": identified.fluid.rho * identified.total_volume
                    - identified.total_mass,
                    "prior_net_buoyancy_kg": session.uvms.fluid.rho * session.uvms.total_volume
                    - session.uvms.total_mass},
        "train": trial_table(train_problem.rmse(zero), train_problem.rmse(x)),
        "validation": {},
        "cross_validation": {},
        "fit": {k: doc[k] for k in ("iterations", "evaluations", "cost", "wall_s", "status",
                                    "jacobian_evaluations", "mean_jacobian_s",
                                    "singular_values", "sigma", "residuals")},
        "wall_time_s": wall_s,
    }
    summary["fit"]["correlation"] = {"names": doc["names"], "matrix": doc["correlation"]}
    if session.validate:
        vp = session.problem(specs, session.validate)
        summary["validation"] = trial_table(vp.rmse(zero), vp.rmse(x))
    if folds:
        held: dict[str, Any] = {}
        for f in folds:
            held.update({n: {**f["identified"][n], **{f"prior_{k}": v for k, v in
                                                      f["prior"][n].items() if k != "samples"}}
                         for n in f["held_out"]})
        summary["cross_validation"] = {
            "folds": [{"held_out": f["held_out"], "names": f["fit"]["names"],
                       "x": f["fit"]["x"]} for f in folds],
            "trials": held, **_means(held), **_means(held, "prior_")}
    # every number computed: the files are written last (a failure above writes nothing)
    model.write(out / "identified.urdf", values)
    atomic_write_text(out / "summary.json", json.dumps(summary, indent=2, allow_nan=False))
    from uvms_pin.identify.plots import plot_parameters, plot_trials

    plot_trials(session, specs, x, out)
    plot_parameters(summary, out / "parameters.png")
    write_report(out / "summary.json")
    return summary


def _rows(table: Mapping[str, Any]) -> list[str]:
    lines = ["| trial | pitch (prior) | pitch (identified) | roll (prior) | roll (identified) |",
             "|---|---|---|---|---|"]
    for name, t in sorted(table.get("trials", {}).items()):
        lines.append(f"| {name} | {t['prior_pitch_rmse_deg']:.3f} | {t['pitch_rmse_deg']:.3f} "
                     f"| {t['prior_roll_rmse_deg']:.3f} | {t['roll_rmse_deg']:.3f} |")
    if table.get("trials"):
        lines.append(f"| **mean** | {table['mean_prior_pitch_rmse_deg']:.3f} | "
                     f"{table['mean_pitch_rmse_deg']:.3f} | {table['mean_prior_roll_rmse_deg']:.3f}"
                     f" | {table['mean_roll_rmse_deg']:.3f} |")
    return lines


def write_report(summary_path: Path) -> Path:
    """``report.md`` beside ``summary.json``, from its numbers alone."""
    s = json.loads(Path(summary_path).read_text(encoding="utf-8"))
    lines = [f"# Identification of {s['model']}", "",
             f"{s['fit']['evaluations']} simulations of the training trials, "
             f"{s['fit']['jacobian_evaluations']} with exact sensitivities, "
             f"{s['wall_time_s']:.1f} s in all; residual standard deviation "
             + (f"{s['fit']['sigma']:.3g}" if s["fit"]["sigma"] is not None else "-")
             + " (the residuals divided by --sigma).", "",
             "## Parameters", "",
             "| name | value | std | prior | unit | determined |", "|---|---|---|---|---|---|"]
    for name, p in s["parameters"].items():
        std = f"{p['std']:.3g}" if p["std"] is not None else "-"
        det = ("yes" if p["determined"] else "no: held at the prior" if p["held_at_prior"]
               else "no" if p["fitted"] else "not fitted")
        lines.append(f"| {name} | {p['value']:.6g} | {std} | {p['prior']:.6g} | {p['unit']} "
                     f"| {det} |")
    lines += ["", f"Net buoyancy: {s['derived']['net_buoyancy_kg']:.4f} kg (prior "
              f"{s['derived']['prior_net_buoyancy_kg']:.4f} kg).", "",
              "## Training trials (RMSE vs IMU, deg)", "", *_rows(s["train"])]
    if s["cross_validation"]:
        lines += ["", "## Cross-validation: each trial predicted by the fit without its fold",
                  "", *_rows(s["cross_validation"])]
    if s["validation"]:
        lines += ["", "## Validation trials", "", *_rows(s["validation"])]
    path = Path(summary_path).with_name("report.md")
    atomic_write_text(path, "\n".join(lines) + "\n")
    return path
