"""What the IMU measures, and its derivatives: roll and pitch of ``R_WI = R_WB R_BI``.

The IMU's frame I is mounted in the vehicle frame B by ``R_BI = Rz(yaw) Ry(pitch)
Rx(roll)`` (URDF rpy). Its attitude's ZYX Euler angles (:func:`uvms_pin.sim.trajectory.euler_zyx`)

    phi = atan2(R_21, R_22),   theta = -asin(R_20),

have the derivatives ``d phi = (R_22 dR_21 - R_21 dR_22) / (R_21^2 + R_22^2)`` and
``d theta = -dR_20 / sqrt(1 - R_20^2)``, with ``dR = R_WB [delta]x R_BI`` for the
vehicle's rotation ``R_WB exp([delta]x)`` (Pinocchio's ``q (+) dq``: delta is
``dq[3:6]``, in B) and ``dR = R_WB dR_BI`` for the mounting angles (``dR_BI/d roll =
R_BI [e_x]x``, ``d/d pitch = Rz Ry [e_y]x Rx``, ``d/d yaw = [e_z]x R_BI``).

The replay starts the vehicle at the IMU's attitude at rest, through the mounting:
``R_WB0 = R_WI,rest R_BI^T``; its derivative with respect to the mounting angles is
the body rotation ``delta_0 = vee(R_BI dR_BI^T)`` (:func:`initial_attitude_derivative`).
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from uvms_pin.sim.trajectory import euler_zyx

__all__ = ["rotation_rpy", "rotation_rpy_derivatives", "roll_pitch", "roll_pitch_derivatives",
           "initial_attitude_derivative", "interpolation"]

FloatArray = NDArray[np.float64]

_E = np.eye(3)


def rotation_rpy(rpy: FloatArray) -> FloatArray:
    """``Rz(yaw) Ry(pitch) Rx(roll)`` (3, 3), as the reader makes it from a file's ``rpy``."""
    from uvms_pin.readers.rpy import rpy_to_matrix

    return np.asarray(rpy_to_matrix(tuple(float(a) for a in rpy)))


def rotation_rpy_derivatives(rpy: FloatArray) -> FloatArray:
    """``d R / d (roll, pitch, yaw)``, shape (3, 3, 3) (last index: the angle)."""
    r, p, y = (float(a) for a in rpy)
    Rx = np.asarray(pin.rpy.rpyToMatrix(r, 0.0, 0.0))
    Ry = np.asarray(pin.rpy.rpyToMatrix(0.0, p, 0.0))
    Rz = np.asarray(pin.rpy.rpyToMatrix(0.0, 0.0, y))
    out = np.empty((3, 3, 3))
    out[:, :, 0] = Rz @ Ry @ Rx @ pin.skew(_E[0])
    out[:, :, 1] = Rz @ Ry @ pin.skew(_E[1]) @ Rx
    out[:, :, 2] = pin.skew(_E[2]) @ Rz @ Ry @ Rx
    return out


def roll_pitch(R_WB: FloatArray, R_BI: FloatArray) -> FloatArray:
    """Roll and pitch [rad] of ``R_WB R_BI`` for rotations (N, 3, 3): shape (N, 2)."""
    return euler_zyx(np.einsum("nij,jk->nik", R_WB, R_BI))[:, :2]


def _angle_rows(R: FloatArray, dR: FloatArray) -> FloatArray:
    """d(roll, pitch) from dR (N, 3, 3, K) at R (N, 3, 3): shape (N, 2, K)."""
    r21, r22, r20 = R[:, 2, 1, None], R[:, 2, 2, None], R[:, 2, 0, None]
    d_roll = (r22 * dR[:, 2, 1] - r21 * dR[:, 2, 2]) / (r21 ** 2 + r22 ** 2)
    d_pitch = -dR[:, 2, 0] / np.sqrt(np.maximum(1.0 - r20 ** 2, 1e-300))
    return np.stack([d_roll, d_pitch], axis=1)


def roll_pitch_derivatives(R_WB: FloatArray, rpy: FloatArray
                           ) -> tuple[FloatArray, FloatArray, FloatArray]:
    """(angles (N, 2), d/d delta (N, 2, 3), d/d rpy (N, 2, 3)) of the IMU's roll, pitch."""
    R_BI = rotation_rpy(rpy)
    R = np.einsum("nij,jk->nik", R_WB, R_BI)
    hats = np.stack([pin.skew(_E[i]) for i in range(3)], axis=-1)  # (3, 3, 3)
    d_delta = np.einsum("nij,jkc,kl->nilc", R_WB, hats, R_BI)
    d_rpy = np.einsum("nij,jkc->nikc", R_WB, rotation_rpy_derivatives(rpy))
    return euler_zyx(R)[:, :2], _angle_rows(R, d_delta), _angle_rows(R, d_rpy)


def initial_attitude_derivative(rpy: FloatArray) -> FloatArray:
    """``d delta_0 / d rpy`` (3, 3) of ``R_WB0 = R_WI,rest R_BI(rpy)^T`` (module docstring)."""
    R_BI = rotation_rpy(rpy)
    dR = rotation_rpy_derivatives(rpy)
    out = np.empty((3, 3))
    for k in range(3):
        S = R_BI @ dR[:, :, k].T
        out[:, k] = (S[2, 1], S[0, 2], S[1, 0])
    return out


def interpolation(t_sim: FloatArray, t: FloatArray) -> tuple[NDArray[np.intp], FloatArray]:
    """``np.interp``'s segments and weights: ``y(t) = (1 - w) y[k] + w y[k + 1]``."""
    k = np.clip(np.searchsorted(t_sim, t, side="right") - 1, 0, len(t_sim) - 2)
    w = (t - t_sim[k]) / (t_sim[k + 1] - t_sim[k])
    return k, w
