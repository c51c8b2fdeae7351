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
system driven by the vehicle's own acceleration.

The gravity + buoyancy term is further split per body (:func:`static_by_body`: each
body's wrench from :meth:`~uvms_pin.system.UVMS.body_wrenches`, projected with its
LOCAL Jacobian, ``J_i^T w_i``): the vehicle's own part (its weight and buoyancy,
including the trim ballast that balances the arm at the trim posture) and each arm
link's. Since the trimmed system is neutrally buoyant, the total is a couple, and it
splits into

* system restoring: vehicle + arm with the joints at the trim posture (the first
  sample's), i.e. ``m g BG sin(tilt)`` of the whole rigid system, nil at BG = 0;
* arm posture: the arm's static moment at its current posture minus that at the
  trim posture, the moment the arm's net weight and buoyancy exert because it moved.

All from the library (:meth:`uvms_pin.system.UVMS.hydro_generalized_forces`,
:meth:`~uvms_pin.system.UVMS.body_wrenches`, a rigid copy of the model for ``M_RB`` and
``C_RB v``); no physics here.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np

from uvms_pin.dynamics.options import HydroOptions
from uvms_pin.sim import Trajectory, model_for_trajectory
from uvms_pin.system import UVMS

__all__ = ["TERMS", "STATIC_PARTS", "DETAILED_TERMS", "static_by_body", "moment_series",
           "term_work", "rocking_periods", "moment_budget", "capsize_split", "capsize_table",
           "capsize_table_lines", "SCAN_RATIOS", "tilt_scan", "tilt_scan_lines", "WORK_LABELS",
           "work_table_lines"]

TERMS = ("gravity + buoyancy", "added mass", "drag", "arm reaction")

STATIC_PARTS = ("system restoring", "arm posture")
"""Split of the gravity + buoyancy term (module docstring); they sum to it."""

DETAILED_TERMS = ("system restoring", "arm posture", "arm reaction",
                  "vehicle added-mass inertia", "vehicle added-mass velocity",
                  "arm added mass", "vehicle drag", "arm drag")
"""The finest split (module docstring); they sum to ``M_RB[vehicle, vehicle] a_vehicle``.

* vehicle added-mass inertia: ``-(M_A,0 a_0)`` of the vehicle's own added mass, the
  fluid's inertial reaction to the vehicle's acceleration (eq. 40.2, the ``a`` part);
* vehicle added-mass velocity: the vehicle's ``-(nu_r x* M_A,0 nu_r)``, the Munk /
  Kirchhoff moments (eq. 40.2, the velocity part);
* arm added mass: both parts, on the arm's links;
* vehicle drag, arm drag: the strip drag (eqs. 40.3-40.8) on the vehicle, on the links.
"""


def static_by_body(uvms: UVMS, q: np.ndarray, v: np.ndarray) -> dict[str, np.ndarray]:
    """Gravity + buoyancy of each body on the vehicle's rotational coordinates.

    Args:
        uvms: The model.
        q: Configuration (nq,).
        v: Generalized velocity (nv,) (gravity and buoyancy do not depend on it).

    Returns:
        Body name -> ``(J_i^T (w_gravity,i + w_buoyancy,i))[3:6]``, the moment about
        the origin of {0} in {0} [N m]; they sum to the ``gravity + buoyancy`` term.
    """
    return _static_parts(uvms.body_kinematics(q, v).J_L, uvms.body_wrenches(q, v),
                         uvms.bodies.names)


def _static_parts(jac: np.ndarray, wrenches: dict[str, np.ndarray],
                  names: tuple[str, ...]) -> dict[str, np.ndarray]:
    static = wrenches["gravity"] + wrenches["buoyancy"]
    return {name: jac[i, :, 3:6].T @ static[i] for i, name in enumerate(names)}


def _projected(jac: np.ndarray, wrenches: np.ndarray, rows: range) -> np.ndarray:
    """``sum_i (J_i^T w_i)[3:6]`` over the body rows ``rows`` [N m] (LOCAL Jacobians)."""
    return sum((jac[i, :, 3:6].T @ wrenches[i] for i in rows), np.zeros(3))


def moment_series(trajectory: Trajectory) -> dict[str, np.ndarray]:
    """Per-term vehicle moments along a trajectory.

    Args:
        trajectory: A saved case (passive vehicle, prescribed joints).

    Returns:
        ``TERMS``, ``DETAILED_TERMS`` (``STATIC_PARTS`` among them), ``"vehicle
        body"`` (the vehicle's own gravity + buoyancy), ``"arm bodies"`` (the links')
        and ``"inertia"`` (``M_RB[vehicle, vehicle] a_vehicle``) -> moment about the
        origin of {0} in {0}, shape (N, 3) [N m]; ``"by body"`` -> body name -> (N, 3)
        [N m]; ``"tilt"`` -> tilt of the vehicle's z axis (N,) [rad]; ``"t"`` -> times
        (N,) [s]; ``"omega"`` -> the vehicle's angular velocity in {0} (N, 3) [rad/s].
    """
    uvms = model_for_trajectory(trajectory)
    rigid = UVMS.from_urdf_text(trajectory.meta["urdf_text"], fluid=uvms.fluid,
                                hydro=HydroOptions.rigid())
    n = len(trajectory.t)
    out: dict[str, Any] = {k: np.zeros((n, 3)) for k in
                           (*TERMS, *DETAILED_TERMS, "vehicle body", "arm bodies", "inertia")}
    names = uvms.bodies.names
    vehicle = names[0]
    on_vehicle, on_arm = range(0, 1), range(1, len(names))
    by_body = {name: np.zeros((n, 3)) for name in names}
    trim_joints = np.array(trajectory.q[0, 7:])
    for i in range(n):
        q, v, a = trajectory.q[i], trajectory.v[i], trajectory.a[i]
        forces = uvms.hydro_generalized_forces(q, v, a)
        m_rb, c_rb_v = rigid.mass_matrix(q), rigid.nonlinear_effects(q, v)
        out["gravity + buoyancy"][i] = (forces["gravity"] + forces["buoyancy"])[3:6]
        out["added mass"][i] = forces["added_mass"][3:6]
        out["drag"][i] = forces["drag"][3:6]
        out["arm reaction"][i] = -(m_rb[3:6, 6:] @ a[6:] + c_rb_v[3:6])
        out["inertia"][i] = m_rb[3:6, :6] @ a[:6]
        jac = uvms.body_kinematics(q, v).J_L
        full, velocity = uvms.body_wrenches(q, v, a), uvms.body_wrenches(q, v)
        parts = _static_parts(jac, velocity, names)
        q_trim = np.array(q)
        q_trim[7:] = trim_joints
        at_trim = static_by_body(uvms, q_trim, v)
        for name in names:
            by_body[name][i] = parts[name]
        arm = sum(parts[name] for name in names[1:])
        arm_trim = sum(at_trim[name] for name in names[1:])
        out["vehicle body"][i] = parts[vehicle]
        out["arm bodies"][i] = arm
        out["system restoring"][i] = parts[vehicle] + arm_trim
        out["arm posture"][i] = arm - arm_trim
        inertial = full["added_mass"] - velocity["added_mass"]
        out["vehicle added-mass inertia"][i] = _projected(jac, inertial, on_vehicle)
        out["vehicle added-mass velocity"][i] = _projected(jac, velocity["added_mass"],
                                                           on_vehicle)
        out["arm added mass"][i] = _projected(jac, full["added_mass"], on_arm)
        out["vehicle drag"][i] = _projected(jac, full["drag"], on_vehicle)
        out["arm drag"][i] = _projected(jac, full["drag"], on_arm)
    out["by body"] = by_body
    out["tilt"] = np.asarray(trajectory.tilt, dtype=np.float64)
    out["t"] = np.asarray(trajectory.t, dtype=np.float64)
    out["omega"] = np.asarray(trajectory.v[:, 3:6], dtype=np.float64)
    return out


def term_work(series: dict[str, Any], capsize_time: float | None) -> dict[str, float]:
    """Work of each term on the vehicle's roll-pitch rotation up to the capsize [J].

    ``W_k = int_0^T tau_k . omega dt`` with ``tau_k`` the roll-pitch (x, y in {0})
    components of the term's moment and ``omega`` the vehicle's angular velocity in
    {0} (trapezoidal rule on the trajectory's samples). Positive: the term drives the
    tilting motion; negative: it resists it.

    Args:
        series: :func:`moment_series` of the case.
        capsize_time: Time it passes 90 deg [s] (None: the whole horizon).

    Returns:
        ``DETAILED_TERMS`` and ``"inertia"`` -> work [J].
    """
    t = series["t"]
    end = capsize_time if capsize_time is not None else float(t[-1])
    keep = t <= end
    omega = series["omega"][keep, :2]
    out = {}
    for k in (*DETAILED_TERMS, "inertia"):
        power = np.sum(series[k][keep, :2] * omega, axis=1)
        out[k] = float(np.sum(0.5 * (power[1:] + power[:-1]) * np.diff(t[keep])))
    return out


_SLOWEST_MODE = (2 * math.pi / 1e6) ** 2
"""Eigenvalues below this [1/s^2] (periods above 1e6 s) are round-off of a nil stiffness."""


def rocking_periods(uvms: UVMS, q: np.ndarray, *, step: float = 1e-6) -> dict[str, float]:
    """Small-oscillation periods of the vehicle with the joints held at ``q``'s [s].

    The vehicle's six coordinates linearized about ``q`` (an equilibrium: the trim
    posture at rest): ``M_vv x'' + K x = 0`` with ``M_vv`` the vehicle block of the
    mass matrix (rigid + added mass, eq. 40.2: :meth:`~uvms_pin.system.UVMS.mass_matrix`)
    and ``K = d g / d x`` the derivative of the restoring forces (eq. 40.9:
    :meth:`~uvms_pin.system.UVMS.restoring_forces`) along the vehicle's velocity
    coordinates (central differences on the manifold, ``uvms.integrate``). Each
    positive generalized eigenvalue ``lambda`` of ``(K, M_vv)`` is a mode of period
    ``2 pi / sqrt(lambda)``, named by its largest rotational component.

    Args:
        uvms: The model.
        q: Equilibrium configuration (nq,).
        step: Finite-difference step [rad, m].

    Returns:
        ``"roll"`` and ``"pitch"`` -> period [s] (inf without restoring stiffness, as
        at BG = 0).
    """
    import scipy.linalg

    q = np.asarray(q, dtype=np.float64)
    mass = uvms.mass_matrix(q)[:6, :6]
    stiffness = np.zeros((6, 6))
    for j in range(6):
        dv = np.zeros(uvms.nv)
        dv[j] = step
        stiffness[:, j] = (uvms.restoring_forces(uvms.integrate(q, dv))[:6]
                           - uvms.restoring_forces(uvms.integrate(q, -dv))[:6]) / (2 * step)
    eigenvalues, vectors = scipy.linalg.eig(stiffness, mass)
    out = {"roll": math.inf, "pitch": math.inf}
    for value, vector in zip(eigenvalues, vectors.T):
        if abs(value.imag) <= 1e-9 * abs(value) and value.real > _SLOWEST_MODE:
            axis = ("roll", "pitch", "yaw")[int(np.argmax(np.abs(vector[3:6])))]
            if axis in out:
                out[axis] = min(out[axis], 2 * math.pi / math.sqrt(value.real))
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
        ``peak_moment_Nm`` and ``mean_moment_Nm`` (``DETAILED_TERMS`` -> norm of the
        roll-pitch components [N m]), ``work_J`` (:func:`term_work`),
        ``balance_residual_Nm`` (largest deviation of the sum of the terms from the
        inertia), ``split`` (:func:`capsize_split`), ``series`` (the arrays, for the
        figure) and the case's ``bg``, ``ratio``, ``capsize_time``.
    """
    series = moment_series(Trajectory.load(path))
    t = series["t"]
    end = capsize_time if capsize_time is not None else float(t[-1])
    keep = t <= end
    peak, mean = {}, {}
    for k in DETAILED_TERMS:
        horizontal = np.linalg.norm(series[k][keep, :2], axis=1)
        peak[k], mean[k] = float(horizontal.max()), float(horizontal.mean())
    total = sum(series[k] for k in DETAILED_TERMS)
    residual = float(np.max(np.abs(total[keep] - series["inertia"][keep])))
    return {"bg": bg, "ratio": ratio, "capsize_time": end, "peak_moment_Nm": peak,
            "mean_moment_Nm": mean, "work_J": term_work(series, end),
            "balance_residual_Nm": residual, "split": capsize_split(series, end),
            "series": series}


def capsize_split(series: dict[str, Any], capsize_time: float | None) -> dict[str, float]:
    """What acts on the vehicle up to its capsize: peak roll-pitch moment per part.

    Args:
        series: :func:`moment_series` of the case.
        capsize_time: Time it passes 90 deg [s] (None: the whole horizon).

    Returns:
        For ``STATIC_PARTS``, ``"added mass"``, ``"drag"``, ``"arm reaction"``,
        ``"vehicle body"`` and ``"arm bodies"``: the peak over ``t <= capsize_time`` of
        the norm of the roll-pitch components [N m]; ``"posture_share"``: peak arm
        posture / (peak arm posture + peak system restoring) [-], the share of the
        static moment that comes from the arm moving away from its trim posture (1 when
        BG = 0: no restoring moment at all); ``"static_excess"``: peak arm posture / peak
        system restoring [-] (the latter is ``m g BG``, the largest restoring moment, as
        the tilt reaches 90 deg; inf at BG = 0): above 1 the arm's static moment alone
        can hold the vehicle past 90 deg.
    """
    t = series["t"]
    end = capsize_time if capsize_time is not None else float(t[-1])
    keep = t <= end
    out = {k: float(np.linalg.norm(series[k][keep, :2], axis=1).max())
           for k in (*STATIC_PARTS, "added mass", "drag", "arm reaction", "vehicle body",
                     "arm bodies")}
    out["posture_share"] = out["arm posture"] / (out["arm posture"]
                                                 + out["system restoring"])
    restoring = out["system restoring"]
    nil = restoring <= 1e-9 * out["arm posture"]  # BG = 0: round-off only
    out["static_excess"] = float("inf") if nil else out["arm posture"] / restoring
    return out


def capsize_table(bgs: tuple[float, ...] = (0.0, 0.0005, 0.001, 0.002),
                  folder: Path | None = None, **config: Any) -> list[dict[str, Any]]:
    """Critical search at each BG, then :func:`capsize_split` of its capsizing case.

    Args:
        bgs: BG values at nominal size [m].
        folder: Case folder (default: a temporary one).
        **config: :class:`uvms_pin.studies.volume_ratio.StudyConfig` fields (default: the
            trimmed variant's nominal assumptions).

    Returns:
        One row per BG: ``bg`` [m], ``lower``/``upper`` critical ratio [fraction],
        ``capsize_time`` [s] of the upper case, ``lower_max_tilt_deg`` (peak tilt of
        the lower, non-capsizing case [deg]), the :func:`capsize_split` values of
        the upper case, its ``work`` (:func:`term_work` [J]), the ``periods`` of its
        model at the trim posture (:func:`rocking_periods` [s]) and ``motion_cycle``,
        the period of the arm's back-and-forth motion (three segments) [s].

    Raises:
        UVMSError: when a search finds no capsizing case.
    """
    import tempfile

    from uvms_pin.errors import UVMSError
    from uvms_pin.studies.volume_ratio import (
        StudyConfig,
        build_case_model,
        search_critical_ratio,
    )
    from uvms_pin.studies.volume_ratio.cases import evaluate_ratios
    from uvms_pin.sweep import InlineExecutor

    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        where = Path(folder) if folder is not None else Path(tmp)
        for bg in bgs:
            cfg = StudyConfig(**{**config, "bg": bg})
            known = evaluate_ratios(cfg, [cfg.nominal_ratio], where, InlineExecutor(), False, "bg")
            search = search_critical_ratio(cfg, known, where, InlineExecutor(),
                                           progress=False)
            if search.upper is None:
                raise UVMSError(f"BG = {bg:g} m: no capsize up to a ratio of "
                                f"{cfg.max_ratio:g}")
            ends = [search.upper] + ([] if search.lower is None else [search.lower])
            summary = evaluate_ratios(cfg, ends, where, InlineExecutor(), False, "bg")
            capsize_time = summary[search.upper].get("capsize_time")
            below = (None if search.lower is None
                     else summary[search.lower].get("max_tilt_deg"))
            trajectory = Trajectory.load(where / f"{cfg.case(search.upper).key}.npz")
            series = moment_series(trajectory)
            uvms, _ = build_case_model(cfg, search.upper)
            rows.append({"bg": bg, "lower": search.lower, "upper": search.upper,
                         "capsize_time": capsize_time, "lower_max_tilt_deg": below,
                         **capsize_split(series, capsize_time),
                         "work": term_work(series, capsize_time),
                         "periods": rocking_periods(uvms, trajectory.q[0]),
                         "motion_cycle": 3 * cfg.move_time})
    return rows


def capsize_table_lines(rows: list[dict[str, Any]]) -> list[str]:
    """Markdown table of :func:`capsize_table` (moments in N m, ratios in %)."""
    lines = ["| BG [mm] | critical ratio [%] | capsize t [s] | system restoring | "
             "arm posture | arm reaction | added mass | drag | posture share | "
             "posture / restoring | peak tilt below [deg] |",
             "|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        lower = "open" if r["lower"] is None else f"{100 * r['lower']:.3g}"
        tilt = r["lower_max_tilt_deg"]
        below = "" if tilt is None else f"{tilt:.3g}"
        lines.append(
            f"| {1000 * r['bg']:.3g} | {lower} - {100 * r['upper']:.3g} | "
            f"{r['capsize_time']:.3g} | {r['system restoring']:.3g} | "
            f"{r['arm posture']:.3g} | {r['arm reaction']:.3g} | {r['added mass']:.3g} | "
            f"{r['drag']:.3g} | {r['posture_share']:.3g} | {r['static_excess']:.3g} | "
            f"{below} |")
    return lines


SCAN_RATIOS = (0.019, 0.020, 0.021, 0.022, 0.023, 0.024, 0.025, 0.026, 0.027)
"""Volume ratios of :func:`tilt_scan` [fraction]: around the paper's 2.5 %."""


def tilt_scan(bg: float, ratios: tuple[float, ...] = SCAN_RATIOS,
              **config: Any) -> list[dict[str, Any]]:
    """Peak tilt and capsize time of the cases at one BG over a grid of ratios.

    The critical-ratio search brackets one transition assuming that capsizing is
    monotone in the ratio; this scan shows where it is not (a capsizing window below
    an upright band).

    Args:
        bg: BG at nominal size [m].
        ratios: Volume ratios [fraction].
        **config: Other :class:`uvms_pin.studies.volume_ratio.StudyConfig` fields.

    Returns:
        One row per ratio: ``ratio`` [fraction], ``capsized``, ``capsize_time`` [s] (None
        if upright), ``max_tilt_deg`` [deg].
    """
    from uvms_pin.studies.volume_ratio import StudyConfig
    from uvms_pin.studies.volume_ratio.cases import run_case

    cfg = StudyConfig(**{**config, "bg": bg})
    rows = []
    for ratio in ratios:
        summary = run_case(cfg.case(float(ratio))).summary
        rows.append({"bg": bg, "ratio": float(ratio), "capsized": summary["capsized"],
                     "capsize_time": summary["capsize_time"],
                     "max_tilt_deg": summary["max_tilt_deg"]})
    return rows


def tilt_scan_lines(rows: list[dict[str, Any]]) -> list[str]:
    """Markdown table of :func:`tilt_scan` rows (one column per ratio, one row per BG)."""
    ratios = sorted({r["ratio"] for r in rows})
    bgs = sorted({r["bg"] for r in rows})
    lines = ["| BG [mm] | " + " | ".join(f"{100 * x:.3g} %" for x in ratios) + " |",
             "|---" * (1 + len(ratios)) + "|"]
    for bg in bgs:
        cells = []
        for x in ratios:
            r = next(r for r in rows if r["bg"] == bg and r["ratio"] == x)
            cells.append(f"**{r['capsize_time']:.3g} s**" if r["capsized"]
                         else f"{r['max_tilt_deg']:.3g} deg")
        lines.append(f"| {1000 * bg:.3g} | " + " | ".join(cells) + " |")
    return lines


WORK_LABELS = {"system restoring": "restoring", "arm posture": "arm posture",
               "arm reaction": "arm rigid reaction",
               "vehicle added-mass inertia": "vehicle added-mass inertia",
               "vehicle added-mass velocity": "vehicle Munk/Kirchhoff",
               "arm added mass": "arm added mass", "vehicle drag": "vehicle drag",
               "arm drag": "arm drag"}
"""Column headings of :func:`work_table_lines` for ``DETAILED_TERMS``."""


def work_table_lines(rows: list[dict[str, Any]]) -> list[str]:
    """Markdown table: work of each term up to the capsize [mJ] and the rocking periods."""
    lines = ["| BG [mm] | critical ratio [%] | capsize t [s] | roll / pitch period [s] | "
             "motion cycle [s] | " + " | ".join(WORK_LABELS[k] for k in DETAILED_TERMS)
             + " | sum |",
             "|---" * (6 + len(DETAILED_TERMS)) + "|"]
    for r in rows:
        periods = r["periods"]
        work = r["work"]
        lines.append(
            f"| {1000 * r['bg']:.3g} | {100 * r['upper']:.3g} | {r['capsize_time']:.3g} | "
            f"{periods['roll']:.3g} / {periods['pitch']:.3g} | {r['motion_cycle']:.3g} | "
            + " | ".join(f"{1000 * work[k]:.3g}" for k in DETAILED_TERMS)
            + f" | {1000 * sum(work[k] for k in DETAILED_TERMS):.2g} |")
    return lines
