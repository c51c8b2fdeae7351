"""Per-body kinematics from Pinocchio: poses, LOCAL twists, bias accelerations, Jacobians."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from uvms_pin.dynamics.body_arrays import BodyArrays

__all__ = ["BodyKinematics", "body_kinematics"]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class BodyKinematics:
    """Kinematics of the n bodies at one state (each in its own link frame L).

    Attributes:
        R_WL: Orientation of each link in W, shape (n, 3, 3).
        p_WL: Origin of each link in W [m], shape (n, 3).
        nu_L: LOCAL twist [v; w] at the link origin [m/s, rad/s], shape (n, 6).
        a_bias_L: LOCAL spatial acceleration at zero joint acceleration, the
            ``J_dot v`` term [m/s^2, rad/s^2], shape (n, 6).
        J_L: LOCAL frame Jacobian, shape (n, 6, nv): ``nu_L = J_L v``.
    """

    R_WL: FloatArray
    p_WL: FloatArray
    nu_L: FloatArray
    a_bias_L: FloatArray
    J_L: FloatArray


def body_kinematics(
    model: pin.Model, data: pin.Data, bodies: BodyArrays, q: FloatArray, v: FloatArray
) -> BodyKinematics:
    """Evaluate :class:`BodyKinematics` at (q, v).

    Runs ``computeJointJacobians`` and ``forwardKinematics(q, v, 0)`` on ``data``.
    """
    n, nv = bodies.n, model.nv
    pin.computeJointJacobians(model, data, q)
    pin.forwardKinematics(model, data, q, v, np.zeros(nv))
    R = np.empty((n, 3, 3))
    p = np.empty((n, 3))
    nu = np.empty((n, 6))
    acc = np.empty((n, 6))
    J = np.empty((n, 6, nv))
    for i, fid in enumerate(bodies.frame_ids):
        oMf = pin.updateFramePlacement(model, data, fid)
        R[i] = oMf.rotation
        p[i] = oMf.translation
        nu[i] = pin.getFrameVelocity(model, data, fid, pin.LOCAL).vector
        acc[i] = pin.getFrameAcceleration(model, data, fid, pin.LOCAL).vector
        J[i] = pin.getFrameJacobian(model, data, fid, pin.LOCAL)
    return BodyKinematics(R_WL=R, p_WL=p, nu_L=nu, a_bias_L=acc, J_L=J)
