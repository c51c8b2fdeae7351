"""The ``mjcf`` target: the MJCF with fitted fluid coefficients, and its report document.

The reference motion (:mod:`uvms_pin.export.reference`) is evaluated in MuJoCo itself: its
drag is ``qfrc_fluid`` with the fitted coefficients minus ``qfrc_fluid`` with all
coefficients 0 (MuJoCo's added-mass velocity terms, which no coefficient scales, reported
apart); at ``q_ref`` (identity attitude) MuJoCo's free-joint velocity equals the project's.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from uvms_pin.export.fit import FitRange
from uvms_pin.export.mjcf import to_mjcf
from uvms_pin.export.mjcf_fit import FLUIDCOEF_NAMES, fit_fluid_coefficients
from uvms_pin.export.reference import reference_state, still_water
from uvms_pin.export.report import fit_range_entry
from uvms_pin.system import UVMS

__all__ = ["export_mjcf", "mujoco_dof_order", "mujoco_fluid_force"]

LOST = [
    "added-mass acceleration: MuJoCo's ellipsoid model has no acceleration term (its "
    "virtual mass enters only velocity terms); the project's M_A is not in MuJoCo's M",
    "added mass as given (6x6 per link): MuJoCo derives its own from each geom's ellipsoid",
    "buoyancy: MuJoCo's ellipsoid fluid model applies none (its qfrc_fluid at rest is 0, "
    "measured below); the project's buoyancy is lost whole",
    "the damping laws (D_L, Q, D_LFS) and strip drag: replaced by the fitted ellipsoid "
    "coefficients (residual per link above)",
    "thrusters: not written (no actuators); joint limits: not written",
]


def mujoco_dof_order(uvms: UVMS, model) -> np.ndarray:  # noqa: ANN001 - mujoco.MjModel
    """Index into the project's v of each MuJoCo dof (free joint first, joints by name)."""
    import mujoco

    order = list(range(6))
    names = uvms.joint_names
    for j in range(1, model.njnt):
        name = mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_JOINT, j)
        order.append(6 + names.index(name))
    return np.array(order)


def mujoco_fluid_force(uvms: UVMS, text: str, q: np.ndarray, v: np.ndarray,
                       zero_coefficients: bool = False) -> np.ndarray:
    """MuJoCo's ``qfrc_fluid`` at (q, v) in the project's order [N, N m] (needs q level)."""
    import mujoco

    model = mujoco.MjModel.from_xml_string(text)
    data = mujoco.MjData(model)
    if zero_coefficients:
        model.geom_fluid[:, 1:6] = 0.0
    order = mujoco_dof_order(uvms, model)
    x, y, z, w = q[3:7]
    data.qpos[:7] = [*q[:3], w, x, y, z]
    data.qpos[7:] = q[7:][order[6:] - 6]
    data.qvel[:] = v[order]
    mujoco.mj_forward(model, data)
    out = np.zeros(uvms.nv)
    out[order] = data.qfrc_fluid
    return out


def export_mjcf(uvms: UVMS, fit_range: FitRange, header: str) -> tuple[str, dict[str, Any]]:
    """The MJCF text and the report document (without file and model)."""
    fits = fit_fluid_coefficients(uvms, fit_range)
    text = to_mjcf(uvms, fluidcoef={f.link: f.coefficients for f in fits})
    text = text.replace(">", "><!--" + header.replace("--", "- -") + "-->", 1)
    q, v = reference_state(uvms)
    D_project = still_water(uvms).damping_forces(q, v)
    base = mujoco_fluid_force(uvms, text, q, v, zero_coefficients=True)
    D_mujoco = -(mujoco_fluid_force(uvms, text, q, v) - base)
    diff = float(np.linalg.norm(D_mujoco - D_project))
    doc = {
        "target": "mjcf", "fit_range": fit_range_entry(fit_range),
        "bodies": [{"link": f.link, "members": [f.link], "terms": {
            f"fluidcoef of geom {g} ({', '.join(FLUIDCOEF_NAMES)})": {
                "value": list(c), "to": "<geom fluidcoef>"}
            for g, c in enumerate(f.coefficients)},
            "fit": {"residual ||B c - F|| / ||F||": f.residual,
                    "drag rms over the samples [N, N m]": f.drag_rms}} for f in fits],
        "model_terms": {"fluid density [kg/m^3]": f"{uvms.fluid.rho:g} -> <option density>",
                        "rigid inertials": "<inertial> per body (fullinertia)",
                        "current": "<option wind> when the current is on"},
        "lost": LOST,
        "reference_motion": {
            "q_ref": "neutral", "v_ref": [float(x) for x in v],
            "D v of the project [N, N m]": [float(x) for x in D_project],
            "D v in MuJoCo (fitted coefficients) [N, N m]": [float(x) for x in D_mujoco],
            "|D_mujoco - D_project| [N, N m]": diff,
            "|D_mujoco - D_project| / |D_project|": diff / max(
                float(np.linalg.norm(D_project)), 1e-300),
            "MuJoCo's added-mass velocity terms, |qfrc_fluid(c = 0)| [N, N m]": float(
                np.linalg.norm(base)),
            "MuJoCo's buoyancy at rest, |qfrc_fluid(q_ref, 0)| [N, N m]": float(
                np.linalg.norm(mujoco_fluid_force(uvms, text, q, 0.0 * v))),
            "project's buoyancy lost, |Q_buoyancy(q_ref)| [N, N m]": float(np.linalg.norm(
                uvms.hydro_generalized_forces(q, 0.0 * v, 0.0 * v)["buoyancy"])),
            "added mass lost from M, max |M_A entry| [kg, kg m, kg m^2]": float(
                np.max(np.abs(uvms.added_mass_matrix(q)))),
        },
    }
    return text, doc
