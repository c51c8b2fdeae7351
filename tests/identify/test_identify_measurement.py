"""The IMU's roll and pitch and their derivatives (uvms_pin.identify.measurement)."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from uvms_pin.identify.measurement import (
    initial_attitude_derivative,
    interpolation,
    roll_pitch,
    roll_pitch_derivatives,
    rotation_rpy,
    rotation_rpy_derivatives,
)
from uvms_pin.identify.model_at import com_inertia_direction
from uvms_pin.sim.trajectory import euler_zyx

RNG = np.random.default_rng(7)


def _rotations(n: int) -> np.ndarray:
    return np.array([pin.exp3(RNG.normal(scale=0.3, size=3)) for _ in range(n)])


def test_roll_pitch_is_the_replays_euler_angles_of_the_imu_frame() -> None:
    R_WB, rpy = _rotations(5), np.array([0.02, -0.03, 0.4])
    R_BI = rotation_rpy(rpy)
    expected = euler_zyx(np.einsum("nij,jk->nik", R_WB, R_BI))[:, :2]
    np.testing.assert_allclose(roll_pitch(R_WB, R_BI), expected, atol=1e-15)


def test_rpy_rotation_is_urdfs_convention() -> None:
    r, p, y = 0.1, -0.2, 0.3
    Rx, Ry, Rz = pin.exp3(np.array([r, 0, 0])), pin.exp3(np.array([0, p, 0])), \
        pin.exp3(np.array([0, 0, y]))
    np.testing.assert_allclose(rotation_rpy(np.array([r, p, y])), Rz @ Ry @ Rx, atol=1e-15)


def test_rpy_derivatives_equal_central_differences() -> None:
    rpy, h = np.array([0.1, -0.2, 0.3]), 1e-6
    d = rotation_rpy_derivatives(rpy)
    for k in range(3):
        e = np.zeros(3)
        e[k] = h
        fd = (rotation_rpy(rpy + e) - rotation_rpy(rpy - e)) / (2 * h)
        np.testing.assert_allclose(d[:, :, k], fd, atol=1e-9)


def test_angle_derivatives_equal_central_differences() -> None:
    R_WB, rpy, h = _rotations(4), np.array([0.02, -0.05, 0.3]), 1e-6
    _, d_delta, d_rpy = roll_pitch_derivatives(R_WB, rpy)
    for k in range(3):
        e = np.zeros(3)
        e[k] = h
        plus = np.array([R @ pin.exp3(e) for R in R_WB])
        minus = np.array([R @ pin.exp3(-e) for R in R_WB])
        fd = (roll_pitch(plus, rotation_rpy(rpy)) - roll_pitch(minus, rotation_rpy(rpy))) / (2 * h)
        np.testing.assert_allclose(d_delta[:, :, k], fd, atol=1e-9)
        fd = (roll_pitch(R_WB, rotation_rpy(rpy + e)) - roll_pitch(R_WB, rotation_rpy(rpy - e))
              ) / (2 * h)
        np.testing.assert_allclose(d_rpy[:, :, k], fd, atol=1e-9)


def test_initial_attitude_derivative_equals_differences() -> None:
    rpy, h = np.array([0.03, -0.02, 0.5]), 1e-6
    R_WI = _rotations(1)[0]
    R0 = R_WI @ rotation_rpy(rpy).T
    d = initial_attitude_derivative(rpy)
    for k in range(3):
        e = np.zeros(3)
        e[k] = h
        Rp, Rm = R_WI @ rotation_rpy(rpy + e).T, R_WI @ rotation_rpy(rpy - e).T
        fd = (pin.log3(R0.T @ Rp) - pin.log3(R0.T @ Rm)) / (2 * h)
        np.testing.assert_allclose(d[:, k], fd, atol=1e-9)


def test_interpolation_is_numpys() -> None:
    t_sim = np.linspace(0.0, 2.0, 41)
    y = np.sin(3 * t_sim)
    t = np.concatenate([RNG.uniform(0, 2, 50), [0.0, 2.0, 0.05]])
    k, w = interpolation(t_sim, t)
    np.testing.assert_allclose((1 - w) * y[k] + w * y[k + 1], np.interp(t, t_sim, y),
                               atol=1e-15)


@pytest.mark.parametrize("axis", [0, 1, 2])
def test_com_inertia_direction_equals_pinocchios_inertia_difference(axis: int) -> None:
    m, c, Ic = 3.2, np.array([0.03, -0.01, 0.05]), np.diag([0.1, 0.2, 0.25])
    h = 1e-6
    e = np.zeros(3)
    e[axis] = h
    fd = (pin.Inertia(m, c + e, Ic).matrix() - pin.Inertia(m, c - e, Ic).matrix()) / (2 * h)
    np.testing.assert_allclose(com_inertia_direction(m, c, axis), fd, atol=1e-8)
