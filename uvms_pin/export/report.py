"""The report beside an exported file: every term, its value, where it went, what is lost.

One document (:func:`report_document`, a dict) written as JSON and as markdown
(:func:`report_markdown`); the numbers come from the export itself.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from uvms_pin.export.fit import FitRange
from uvms_pin.export.plan import ExportedBody

__all__ = ["body_entries", "report_markdown"]


def _vec(x: object) -> list[float]:
    return [float(v) for v in np.ravel(x)]


def body_entries(bodies: Sequence[ExportedBody], where: dict[str, str]) -> list[dict[str, Any]]:
    """Per body: its terms, values (project convention) and where each went."""
    out = []
    for item in bodies:
        b, f = item.body, item.fit
        out.append({
            "link": b.link,
            "members": list(b.members),
            "terms": {
                "volume [m^3]": {"value": b.volume, "to": where["volume"]},
                "center_of_buoyancy [m]": {"value": _vec(b.center_of_buoyancy_L),
                                           "to": where["center_of_buoyancy"]},
                "added_mass (6x6, FLU, positive)": {"value": _vec(b.added_mass_L),
                                                    "to": where["added_mass"]},
                "linear_damping held exactly (6x6)": {"value": _vec(b.linear_damping_L),
                                                      "to": where["linear_damping"]},
                "quadratic diagonal held exactly": {"value": _vec(b.quadratic_diagonal_L),
                                                    "to": where["quadratic_damping"]},
                "forward_speed_damping (6x6)": {"value": _vec(b.forward_speed_L),
                                                "to": where["forward_speed"]},
            },
            "fit": {
                "linear d (diagonal)": _vec(f.linear),
                "quadratic q (diagonal)": _vec(f.quadratic),
                "residual rms(y - fit)/rms(y) per axis": _vec(f.residual),
                "target rms per axis [N, N m]": _vec(f.target_rms),
                "couplings dropped, rms per axis [N, N m]": _vec(f.coupling_rms),
            },
        })
    return out


def fit_range_entry(fit_range: FitRange) -> dict[str, Any]:
    """The fit's velocity range, as stated in the report."""
    return {"linear [m/s]": fit_range.linear, "angular [rad/s]": fit_range.angular,
            "points per axis": fit_range.points,
            "method": "per axis, motions s e_i, nnls on [s, |s| s] (uvms_pin/export/fit.py)"}


def _fmt(x: object) -> str:
    if isinstance(x, float):
        return f"{x:.6g}"
    if isinstance(x, list):
        return "[" + ", ".join(_fmt(v) for v in x) + "]"
    return str(x)


def report_markdown(doc: dict[str, Any]) -> str:
    """The report as markdown (the same document as the JSON)."""
    lines = [f"# Export of '{doc['model']}' to {doc['target']}", "",
             f"File: `{doc['file']}`", "", "## Fit", ""]
    lines += [f"- {k}: {_fmt(v)}" for k, v in doc["fit_range"].items()]
    lines += ["", "## Terms per body", ""]
    for body in doc["bodies"]:
        lines += [f"### {body['link']} (links {', '.join(body['members'])})", "",
                  "| term | value | written to |", "|---|---|---|"]
        lines += [f"| {name} | {_fmt(t['value'])} | {t['to']} |"
                  for name, t in body["terms"].items()]
        lines += [""] + [f"- fit {k}: {_fmt(v)}" for k, v in body["fit"].items()] + [""]
    lines += ["## Model-wide", ""] + [f"- {k}: {_fmt(v)}" for k, v in doc["model_terms"].items()]
    if doc.get("thrusters"):
        lines += ["", "## Thrusters", ""]
        lines += [f"- {t['name']}: " + "; ".join(f"{k}: {_fmt(v)}" for k, v in t.items()
                                                  if k != "name") for t in doc["thrusters"]]
    lines += ["", "## What the target cannot express", ""]
    lines += [f"- {item}" for item in doc["lost"]]
    lines += ["", "## Difference on the reference motion", ""]
    lines += [f"- {k}: {_fmt(v)}" for k, v in doc["reference_motion"].items()]
    return "\n".join(lines) + "\n"
