"""Per-term moments on the vehicle along a capsizing run (issue 20, "mechanism").

The vehicle is passive (no thrust), so its three rotational rows of
``M_RB(q) a + C_RB(q, v) v = Q_env`` (DESIGN.md; moments about the origin of {0},
expressed in {0}) split into

* gravity + buoyancy: of every body, ``Q_gravity + Q_buoyancy`` (eq. 40.9): the
  vehicle's restoring moment ``m g BG sin(tilt)`` plus the arm's net buoyancy moment;
* added mass: ``Q_added_mass`` including its Coriolis part (eq. 40.2);
* drag: ``Q_drag``, strip theory (eqs. 40.3-40.8);
* arm reaction: ``-(M_RB[vehicle, joints] a_joints + (C_RB v)_vehicle)``, the rigid
  arm's inertial reaction (and the rigid velocity-product terms);

whose sum equals ``M_RB[vehicle, vehicle] a_vehicle``, the rigid inertia of the whole
system driven by the vehicle's own acceleration. All from the library
(:meth:`uvms_pin.system.UVMS.hydro_generalized_forces`, a rigid copy of the model for
``M_RB`` and ``C_RB v``); no physics here.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from uvms_pin.dynamics.options import HydroOptions
from uvms_pin.sim import Trajectory, model_for_trajectory
from uvms_pin.system import UVMS

__all__ = ["TERMS", "moment_series", "moment_budget"]

TERMS = ("gravity + buoyancy", "added mass", "drag", "arm reaction")


def moment_series(trajectory: Trajectory) -> dict[str, np.ndarray]:
    """Per-term vehicle moments along a trajectory.

    Args:
        trajectory: A saved case (passive vehicle, prescribed joints).

    Returns:
        ``TERMS`` and ``"inertia"`` (``M_RB[vehicle, vehicle] a_vehicle``) -> moment
        about the origin of {0} in {0}, shape (N, 3) [N m]; ``"t"`` -> times (N,) [s].
    """
    uvms = model_for_trajectory(trajectory)
    rigid = UVMS.from_urdf_text(trajectory.meta["urdf_text"], fluid=uvms.fluid,
                                hydro=HydroOptions.rigid())
    n = len(trajectory.t)
    out = {k: np.zeros((n, 3)) for k in (*TERMS, "inertia")}
    for i in range(n):
        q, v, a = trajectory.q[i], trajectory.v[i], trajectory.a[i]
        forces = uvms.hydro_generalized_forces(q, v, a)
        m_rb, c_rb_v = rigid.mass_matrix(q), rigid.nonlinear_effects(q, v)
        out["gravity + buoyancy"][i] = (forces["gravity"] + forces["buoyancy"])[3:6]
        out["added mass"][i] = forces["added_mass"][3:6]
        out["drag"][i] = forces["drag"][3:6]
        out["arm reaction"][i] = -(m_rb[3:6, 6:] @ a[6:] + c_rb_v[3:6])
        out["inertia"][i] = m_rb[3:6, :6] @ a[:6]
    out["t"] = np.asarray(trajectory.t, dtype=np.float64)
    return out


def moment_budget(path: Path, *, bg: float, ratio: float,
                  capsize_time: float | None) -> dict[str, Any]:
    """Peak and mean horizontal moment per term up to the capsize (JSON-ready).

    Args:
        path: Trajectory file of the capsizing case.
        bg: Its BG at nominal size [m].
        ratio: Its volume ratio [fraction].
        capsize_time: Time it passes 90 deg [s] (None: the whole horizon).

    Returns:
        ``peak_moment_Nm`` and ``mean_moment_Nm`` (term -> norm of the roll-pitch
        components [N m]), ``balance_residual_Nm`` (largest deviation of the sum of
        the terms from the inertia), ``series`` (the arrays, for the figure) and the
        case's ``bg``, ``ratio``, ``capsize_time``.
    """
    series = moment_series(Trajectory.load(path))
    t = series["t"]
    end = capsize_time if capsize_time is not None else float(t[-1])
    keep = t <= end
    peak, mean = {}, {}
    for k in TERMS:
        horizontal = np.linalg.norm(series[k][keep, :2], axis=1)
        peak[k], mean[k] = float(horizontal.max()), float(horizontal.mean())
    total = sum(series[k] for k in TERMS)
    residual = float(np.max(np.abs(total[keep] - series["inertia"][keep])))
    return {"bg": bg, "ratio": ratio, "capsize_time": end, "peak_moment_Nm": peak,
            "mean_moment_Nm": mean, "balance_residual_Nm": residual, "series": series}
