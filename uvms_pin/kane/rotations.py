"""Rotation matrices of the Kane path: quaternions, Euler angles, axis-angle.

Written out here so that the Kane formulation owes nothing to Pinocchio's
``Quaternion``/``exp3`` (the two paths share only the laws of :mod:`hydrodynamics`).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hydrodynamics.spatial import cross, skew  # vector algebra shared with the laws

__all__ = [
    "quaternion_to_matrix",
    "euler_zyx_to_quaternion",
    "axis_angle_matrix",
    "skew",
    "cross",
]

FloatArray = NDArray[np.float64]


def quaternion_to_matrix(quat_xyzw: ArrayLike) -> FloatArray:
    """Rotation matrix of a unit quaternion ``(x, y, z, w)`` (Hamilton, scalar last).

    Args:
        quat_xyzw: Unit quaternion, shape (4,), scalar part last as in ``q[3:7]``.

    Returns:
        ``R_W0``: orientation of the vehicle frame {0} in W, shape (3, 3), so that
        ``p_W = R_W0 @ p_0``.
    """
    x, y, z, w = (float(c) for c in np.asarray(quat_xyzw, dtype=np.float64))
    return np.array(
        [
            [1.0 - 2.0 * (y * y + z * z), 2.0 * (x * y - z * w), 2.0 * (x * z + y * w)],
            [2.0 * (x * y + z * w), 1.0 - 2.0 * (x * x + z * z), 2.0 * (y * z - x * w)],
            [2.0 * (x * z - y * w), 2.0 * (y * z + x * w), 1.0 - 2.0 * (x * x + y * y)],
        ]
    )


def euler_zyx_to_quaternion(roll: float, pitch: float, yaw: float) -> FloatArray:
    """Quaternion ``(x, y, z, w)`` of ZYX Euler angles, ``R = Rz(yaw) Ry(pitch) Rx(roll)``.

    Args:
        roll: Roll phi about x [rad].
        pitch: Pitch theta about y [rad].
        yaw: Yaw psi about z [rad].

    Returns:
        Unit quaternion, shape (4,), scalar last (the layout of ``q[3:7]``).
    """
    cr, sr = math.cos(0.5 * roll), math.sin(0.5 * roll)
    cp, sp = math.cos(0.5 * pitch), math.sin(0.5 * pitch)
    cy, sy = math.cos(0.5 * yaw), math.sin(0.5 * yaw)
    return np.array(
        [
            sr * cp * cy - cr * sp * sy,
            cr * sp * cy + sr * cp * sy,
            cr * cp * sy - sr * sp * cy,
            cr * cp * cy + sr * sp * sy,
        ]
    )


def axis_angle_matrix(axis: ArrayLike, angle: float) -> FloatArray:
    """Rotation by ``angle`` about a unit ``axis`` (Rodrigues' formula).

    Args:
        axis: Unit rotation axis, shape (3,), in the frame the rotation acts in.
        angle: Rotation angle [rad], right-handed about ``axis``.

    Returns:
        ``I + sin(angle) K + (1 - cos(angle)) K^2`` with ``K = skew(axis)``, shape (3, 3).
    """
    K = skew(axis)
    return np.eye(3) + math.sin(angle) * K + (1.0 - math.cos(angle)) * (K @ K)


