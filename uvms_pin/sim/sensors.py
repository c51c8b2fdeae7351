"""Simulated sensors: an IMU, a pressure depth sensor and joint encoders.

Frames and conventions (docs/control.md, "Sensors"):

* **IMU** mounted on the vehicle at ``imu_xyz`` [m] in {0}, its frame I turned by
  ``imu_rpy`` [rad] (``R_0I = Rz(yaw) Ry(pitch) Rx(roll)``, URDF order). It reads,
  in I,

      specific force  f_I = R_0I^T (a_P - R_W0^T g_W),
      angular rate    w_I = R_0I^T w_0,

  with ``a_P = v_dot + w x v + w_dot x r + w x (w x r)`` the acceleration of the
  mounting point P (r = imu_xyz) in W expressed in {0}, from the body twist
  ``[v; w]`` and its derivative (the generalized acceleration's first six
  entries), and ``g_W = (0, 0, -g)``. At rest and level it reads ``+g`` along z
  (an accelerometer measures the support force, not gravity).
* **Depth** from pressure at ``depth_xyz`` in {0}: ``p = p_atm + rho g d`` with
  ``d = surface_z - z_W`` of the sensor point (W has z up; the surface is the plane
  ``z = surface_z``), ``rho`` and ``g`` the model's Fluid; the reported depth is
  ``(p - p_atm) / (rho g)`` of the (noisy) pressure.
* **Encoders**: the joint positions q[7:] [rad or m] and rates v[6:].

Noise: each channel gets ``bias + std * N(0, 1)`` (a constant bias and white
noise per reading) from one ``numpy.random.Generator`` seeded with ``seed``, so a
run is reproducible; readings from several threads take turns on its lock.
"""

from __future__ import annotations

import math
import threading
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike, NDArray

from uvms_pin._arrays import as_vector
from uvms_pin.errors import UVMSError
from uvms_pin.readers import rpy_to_matrix
from uvms_pin.sim.trajectory import quaternion_to_rotation
from uvms_pin.system import UVMS

__all__ = ["ATMOSPHERE", "Noise", "SensorConfig", "SensorReading", "Sensors", "SensorError"]

FloatArray = NDArray[np.float64]

ATMOSPHERE = 101325.0
"""Standard atmosphere [Pa] (ISO 2533), the default pressure at the surface."""


class SensorError(UVMSError, ValueError):
    """A sensor configuration value is invalid."""


@dataclass(frozen=True)
class Noise:
    """Bias and white noise of one sensor channel (same unit as the channel).

    Attributes:
        std: Standard deviation of the white noise per reading, >= 0.
        bias: Constant offset added to every reading.
    """

    std: float = 0.0
    bias: float = 0.0

    def __post_init__(self) -> None:
        for name in ("std", "bias"):
            x = getattr(self, name)
            if isinstance(x, bool) or not isinstance(x, (int, float)) or not math.isfinite(x):
                raise SensorError(f"Noise.{name} must be a finite number, got {x!r}")
        if self.std < 0.0:
            raise SensorError(f"Noise.std must be >= 0, got {self.std!r}")


@dataclass(frozen=True)
class SensorConfig:
    """Where the sensors sit and how noisy they are (module docstring).

    Attributes:
        imu_xyz: IMU position in {0} [m].
        imu_rpy: IMU frame orientation relative to {0} [rad] (roll, pitch, yaw).
        depth_xyz: Pressure sensor position in {0} [m].
        atmosphere: Pressure at the surface [Pa].
        surface_z: Height of the free surface in W [m] (depth 0 there).
        accelerometer: Noise of each specific-force axis [m/s^2].
        gyroscope: Noise of each angular-rate axis [rad/s].
        pressure: Noise of the pressure [Pa].
        encoder: Noise of each joint position [rad or m].
        encoder_rate: Noise of each joint rate [rad/s or m/s].
        seed: Seed of the noise generator.
    """

    imu_xyz: tuple[float, float, float] = (0.0, 0.0, 0.0)
    imu_rpy: tuple[float, float, float] = (0.0, 0.0, 0.0)
    depth_xyz: tuple[float, float, float] = (0.0, 0.0, 0.0)
    atmosphere: float = ATMOSPHERE
    surface_z: float = 0.0
    accelerometer: Noise = field(default_factory=Noise)
    gyroscope: Noise = field(default_factory=Noise)
    pressure: Noise = field(default_factory=Noise)
    encoder: Noise = field(default_factory=Noise)
    encoder_rate: Noise = field(default_factory=Noise)
    seed: int = 0

    def __post_init__(self) -> None:
        for name in ("imu_xyz", "imu_rpy", "depth_xyz"):
            try:
                vec = as_vector(f"SensorConfig.{name}", getattr(self, name), 3)
            except UVMSError as exc:
                raise SensorError(str(exc)) from None
            object.__setattr__(self, name, tuple(float(x) for x in vec))
        for name in ("atmosphere", "surface_z"):
            x = getattr(self, name)
            if isinstance(x, bool) or not isinstance(x, (int, float)) or not math.isfinite(x):
                raise SensorError(f"SensorConfig.{name} must be a finite number, got {x!r}")
        if self.atmosphere < 0.0:
            raise SensorError(f"SensorConfig.atmosphere must be >= 0 Pa, got {self.atmosphere!r}")
        for name in ("accelerometer", "gyroscope", "pressure", "encoder", "encoder_rate"):
            if not isinstance(getattr(self, name), Noise):
                raise SensorError(f"SensorConfig.{name} must be a Noise, got "
                                  f"{getattr(self, name)!r}")
        if isinstance(self.seed, bool) or not isinstance(self.seed, int) or self.seed < 0:
            raise SensorError(f"SensorConfig.seed must be an integer >= 0, got {self.seed!r}")


@dataclass(frozen=True)
class SensorReading:
    """One reading of every sensor.

    Attributes:
        t: Time [s].
        specific_force: IMU specific force in its frame I [m/s^2], (3,).
        angular_rate: IMU angular rate in I [rad/s], (3,).
        pressure: Absolute pressure at the depth sensor [Pa].
        depth: Depth below the surface from the pressure [m].
        joint_positions: Encoder positions [rad or m], (n_joints,).
        joint_velocities: Encoder rates [rad/s or m/s], (n_joints,).
    """

    t: float
    specific_force: FloatArray
    angular_rate: FloatArray
    pressure: float
    depth: float
    joint_positions: FloatArray
    joint_velocities: FloatArray


class Sensors:
    """The sensors of one model (module docstring), read from a state and acceleration.

    Args:
        uvms: The system (its fluid gives rho and g).
        config: Mounting and noise.
    """

    def __init__(self, uvms: UVMS, config: SensorConfig | None = None):
        self.uvms = uvms
        self.config = config if config is not None else SensorConfig()
        c = self.config
        self._r = np.array(c.imu_xyz)
        self._R_0I = rpy_to_matrix(np.array(c.imu_rpy))
        self._p_depth = np.array(c.depth_xyz)
        self._rng = np.random.default_rng(c.seed)
        self._lock = threading.Lock()

    def _noisy(self, noise: Noise, x: FloatArray | float) -> FloatArray:
        if noise.std == 0.0:
            return np.asarray(x, dtype=np.float64) + noise.bias
        with self._lock:
            white = self._rng.standard_normal(np.shape(x))
        return np.asarray(x, dtype=np.float64) + noise.bias + noise.std * white

    def read(self, t: float, q: ArrayLike, v: ArrayLike, a: ArrayLike) -> SensorReading:
        """The sensors at state (q, v) with generalized acceleration a.

        Args:
            t: Time [s].
            q: Configuration (nq,).
            v: Velocity (nv,), the vehicle twist in {0} first.
            a: Generalized acceleration (nv,) at (q, v) [m/s^2, rad/s^2].
        """
        uvms = self.uvms
        q = uvms.check_configuration(q)
        v = as_vector("v", v, uvms.nv)
        a = as_vector("a", a, uvms.nv)
        R_W0 = quaternion_to_rotation(q[3:7])
        v_0, w_0 = v[:3], v[3:6]
        r = self._r
        a_P = a[:3] + np.cross(w_0, v_0) + np.cross(a[3:6], r) + np.cross(w_0, np.cross(w_0, r))
        g_W = np.array([0.0, 0.0, -uvms.fluid.g])
        c = self.config
        f_I = self._R_0I.T @ (a_P - R_W0.T @ g_W)
        w_I = self._R_0I.T @ w_0
        z = float(q[2] + R_W0[2] @ self._p_depth)
        rho_g = uvms.fluid.rho * uvms.fluid.g
        pressure = float(self._noisy(c.pressure, c.atmosphere + rho_g * (c.surface_z - z)))
        return SensorReading(
            t=float(t),
            specific_force=self._noisy(c.accelerometer, f_I),
            angular_rate=self._noisy(c.gyroscope, w_I),
            pressure=pressure,
            depth=(pressure - c.atmosphere) / rho_g,
            joint_positions=self._noisy(c.encoder, q[7:]),
            joint_velocities=self._noisy(c.encoder_rate, v[6:]),
        )
