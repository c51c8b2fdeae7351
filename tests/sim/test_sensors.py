"""Sensors against closed forms: IMU specific force and rate, depth, encoders, noise."""

import numpy as np
import pytest

from uvms_pin import Fluid
from uvms_pin.readers import rpy_to_matrix
from uvms_pin.sim import Noise, SensorConfig, Sensors, Simulator
from uvms_pin.sim.sensors import ATMOSPHERE, SensorError

import models


@pytest.fixture(scope="module")
def uvms():
    return models.uvms(fluid=Fluid(rho=1025.0, g=9.81))


def _q(uvms, rpy=(0.0, 0.0, 0.0), z=0.0):
    from scipy.spatial.transform import Rotation

    q = uvms.neutral()
    q[2] = z
    q[3:7] = Rotation.from_matrix(rpy_to_matrix(rpy)).as_quat()  # x, y, z, w
    return q


def test_imu_at_rest_reads_plus_g_up_and_gravity_when_tilted(uvms):
    zero = np.zeros(uvms.nv)
    level = Sensors(uvms).read(0.0, _q(uvms), zero, zero)
    np.testing.assert_allclose(level.specific_force, [0, 0, 9.81], atol=1e-12)
    np.testing.assert_allclose(level.angular_rate, 0.0)
    roll = 0.4
    tilted = Sensors(uvms).read(0.0, _q(uvms, (roll, 0, 0)), zero, zero)
    np.testing.assert_allclose(tilted.specific_force,
                               [0, 9.81 * np.sin(roll), 9.81 * np.cos(roll)], atol=1e-12)


def test_imu_offset_feels_centripetal_and_tangential_acceleration(uvms):
    r, w, w_dot = 0.3, 2.0, 1.5
    config = SensorConfig(imu_xyz=(r, 0.0, 0.0), imu_rpy=(0.0, 0.0, np.pi / 2))
    v = np.zeros(uvms.nv)
    v[5] = w  # yaw rate
    a = np.zeros(uvms.nv)
    a[5] = w_dot
    reading = Sensors(uvms, config).read(0.0, _q(uvms), v, a)
    # in {0}: (-w^2 r, w_dot r, g); the IMU frame is yawed by 90 deg: x_I = y_0, y_I = -x_0
    np.testing.assert_allclose(reading.specific_force, [w_dot * r, w * w * r, 9.81],
                               atol=1e-12)
    np.testing.assert_allclose(reading.angular_rate, [0, 0, w], atol=1e-15)


def test_depth_from_pressure_uses_the_fluid(uvms):
    config = SensorConfig(depth_xyz=(0.0, 0.0, -0.2))
    zero = np.zeros(uvms.nv)
    reading = Sensors(uvms, config).read(0.0, _q(uvms, z=-12.0), zero, zero)
    assert reading.depth == pytest.approx(12.2, rel=1e-12)
    assert reading.pressure == pytest.approx(ATMOSPHERE + 1025.0 * 9.81 * 12.2, rel=1e-12)


@pytest.mark.slow
def test_encoders_and_seeded_noise_and_bias(uvms):
    q = _q(uvms)
    q[7:] = [0.1, -0.2, 0.3, 0.4]
    v = np.zeros(uvms.nv)
    v[6:] = [1.0, 2.0, 3.0, 4.0]
    exact = Sensors(uvms).read(0.0, q, v, np.zeros(uvms.nv))
    np.testing.assert_array_equal(exact.joint_positions, q[7:])
    np.testing.assert_array_equal(exact.joint_velocities, v[6:])
    noisy = SensorConfig(encoder=Noise(std=0.01, bias=0.05), pressure=Noise(std=10.0), seed=5)
    a = [Sensors(uvms, noisy).read(0.0, q, v, np.zeros(uvms.nv)) for _ in range(2)]
    np.testing.assert_array_equal(a[0].joint_positions, a[1].joint_positions)  # seeded
    sensors = Sensors(uvms, noisy)
    samples = np.array([sensors.read(0.0, q, v, np.zeros(uvms.nv)).joint_positions - q[7:]
                        for _ in range(2000)])
    assert samples.mean() == pytest.approx(0.05, abs=0.001)
    assert samples.std() == pytest.approx(0.01, rel=0.05)


def test_simulator_sensors_see_the_motion(uvms):
    sim = Simulator(uvms, dt=0.005, control_dt=0.05)
    reading = sim.sensors()  # at rest at t = 0: zero tau, the model sinks or rises
    a = uvms.forward_dynamics(sim.q, sim.v, np.zeros(uvms.nv))
    np.testing.assert_allclose(reading.specific_force, a[:3] + [0, 0, 9.81], atol=1e-12)


def test_bad_sensor_config():
    with pytest.raises(SensorError, match="std must be >= 0"):
        Noise(std=-1.0)
    with pytest.raises(SensorError, match="imu_xyz"):
        SensorConfig(imu_xyz=(0.0, 1.0))
