"""The stated reference motion and the size of what an export changes on it.

``q_ref``: the model's neutral configuration (vehicle at the origin, level; joints at 0
clipped into their limits); ``v_ref``: vehicle twist ``[0.5, 0.2, 0.1 m/s, 0.1, 0.1,
0.3 rad/s]`` in its body frame, every joint at 0.5 rad/s. The exported law's generalized
damping force is ``D_out(q, v) = -sum_b J_b^T F_b(J_b v)`` (J_b the LOCAL Jacobian of the
body's top link, F_b the exported wrench), in still water.
"""

from __future__ import annotations

import dataclasses
import warnings
from collections.abc import Callable, Sequence
from pathlib import Path

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from uvms_pin.system import UVMS

__all__ = ["REFERENCE_VEHICLE_TWIST", "REFERENCE_JOINT_RATE", "reference_state",
           "generalized_damping", "still_water", "read_back", "reference_entry"]

FloatArray = NDArray[np.float64]

REFERENCE_VEHICLE_TWIST = (0.5, 0.2, 0.1, 0.1, 0.1, 0.3)
"""The reference motion's vehicle twist [m/s, rad/s], body frame, linear first."""
REFERENCE_JOINT_RATE = 0.5
"""The reference motion's rate of every joint [rad/s or m/s]."""


def reference_state(uvms: UVMS) -> tuple[FloatArray, FloatArray]:
    """``(q_ref, v_ref)`` of the module docstring."""
    v = np.full(uvms.nv, REFERENCE_JOINT_RATE)
    v[:6] = REFERENCE_VEHICLE_TWIST
    return uvms.neutral(), v


def generalized_damping(uvms: UVMS, q: FloatArray, v: FloatArray,
                        laws: Sequence[tuple[int, Callable[[FloatArray], FloatArray]]]
                        ) -> FloatArray:
    """``-sum_b J_b^T F_b(J_b v)`` [N, N m], (nv,), for ``(frame id, wrench law)`` pairs."""
    model = uvms.model
    data = model.createData()
    pin.computeJointJacobians(model, data, q)
    pin.updateFramePlacements(model, data)
    out = np.zeros(uvms.nv)
    for frame_id, law in laws:
        J = pin.getFrameJacobian(model, data, frame_id, pin.LOCAL)
        out -= J.T @ law(J @ v)
    return out


def still_water(uvms: UVMS) -> UVMS:
    """``uvms`` without its current (the reference motion is in still water)."""
    if not uvms.hydro.current:
        return uvms
    return uvms.with_options(hydro=dataclasses.replace(uvms.hydro, current=False))


def read_back(uvms: UVMS, urdf_text: str, path: Path) -> UVMS:
    """The exported model as this project reads it back.

    ``urdf_text`` (a URDF, or an SDF made one) with ``uvms``'s fluid, its meshes from
    ``path``'s folder. The read-back's notes are silenced: what they say is in the
    report's 'lost' list.
    """
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return UVMS.from_urdf_text(urdf_text, fluid=uvms.fluid,
                                   mesh_dirs=(str(Path(path).parent.resolve()),),
                                   package_paths=uvms.description.package_paths,
                                   allow_massless=True)


def reference_entry(uvms: UVMS, back: UVMS, bodies: Sequence[object]) -> dict[str, object]:
    """The report's ``reference_motion`` of a target read back as ``back``.

    At the reference state: the read-back's M and g against the project's, its damping
    against the exported law's ``D_out`` (both in still water), and ``D_out`` against the
    project's damping ``D v`` (the size of what the export changes).
    """
    q, v = reference_state(uvms)
    D_project = still_water(uvms).damping_forces(q, v)
    D_out = generalized_damping(uvms, q, v, [(b.body.frame_id, b.wrench)  # type: ignore[attr-defined]
                                             for b in bodies])
    M, g = uvms.mass_matrix(q), uvms.restoring_forces(q)
    diff = float(np.linalg.norm(D_out - D_project))
    return {
        "q_ref": "neutral", "v_ref": [float(x) for x in v],
        "max |M_back - M| / max |M| (read back)": float(
            np.max(np.abs(back.mass_matrix(q) - M)) / np.max(np.abs(M))),
        "max |g_back - g| [N, N m] (read back)": float(
            np.max(np.abs(back.restoring_forces(q) - g))),
        "max |D_back - D_exported| [N, N m] (read back)": float(
            np.max(np.abs(still_water(back).damping_forces(q, v) - D_out))),
        "D v of the project [N, N m]": [float(x) for x in D_project],
        "D v exported [N, N m]": [float(x) for x in D_out],
        "|D_exported - D_project| [N, N m]": diff,
        "|D_exported - D_project| / |D_project|": diff / max(
            float(np.linalg.norm(D_project)), 1e-300),
    }
