"""URDF roll-pitch-yaw angles and rotation matrices, both ways.

URDF's ``rpy`` (an ``<origin>``'s, a ``<measurement><imu>``'s) is the rotation
``Rz(yaw) Ry(pitch) Rx(roll)``: ZYX Euler angles, the attitude convention of the
project's reports (roll phi, pitch theta, yaw psi).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

__all__ = ["matrix_to_rpy", "rpy_to_matrix"]

FloatArray = NDArray[np.float64]


def rpy_to_matrix(rpy: FloatArray | tuple[float, float, float]) -> FloatArray:
    """URDF roll-pitch-yaw to a rotation matrix, ``Rz(yaw) Ry(pitch) Rx(roll)``."""
    r, p, y = (float(x) for x in rpy)
    cr, sr = math.cos(r), math.sin(r)
    cp, sp = math.cos(p), math.sin(p)
    cy, sy = math.cos(y), math.sin(y)
    return np.array(
        [
            [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
            [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
            [-sp, cp * sr, cp * cr],
        ]
    )


def matrix_to_rpy(R: FloatArray) -> FloatArray:
    """URDF roll-pitch-yaw [rad] of a rotation matrix: the inverse of :func:`rpy_to_matrix`.

    Pitch in [-pi/2, pi/2]; at pitch +-pi/2 (gimbal lock) the yaw is 0 and the roll
    takes the whole rotation about the vertical.
    """
    R = np.asarray(R, dtype=np.float64)
    cos_pitch = math.hypot(R[0, 0], R[1, 0])
    pitch = math.atan2(-R[2, 0], cos_pitch)
    if cos_pitch > 1e-12:
        return np.array([math.atan2(R[2, 1], R[2, 2]), pitch, math.atan2(R[1, 0], R[0, 0])])
    return np.array([math.atan2(-R[1, 2], R[1, 1]), pitch, 0.0])
