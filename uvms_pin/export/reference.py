"""The stated reference motion and the size of what an export changes on it.

``q_ref``: the model's neutral configuration (vehicle at the origin, level; joints at 0
clipped into their limits); ``v_ref``: vehicle twist ``[0.5, 0.2, 0.1 m/s, 0.1, 0.1,
0.3 rad/s]`` in its body frame, every joint at 0.5 rad/s. The exported law's generalized
damping force is ``D_out(q, v) = -sum_b J_b^T F_b(J_b v)`` (J_b the LOCAL Jacobian of the
body's top link, F_b the exported wrench), in still water.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Sequence

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from uvms_pin.system import UVMS

__all__ = ["REFERENCE_VEHICLE_TWIST", "REFERENCE_JOINT_RATE", "reference_state",
           "generalized_damping", "still_water"]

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
