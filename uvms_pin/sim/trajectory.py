"""Simulated trajectories: arrays of time, state, forces and energy, in one file.

File format: NumPy ``.npz`` (``numpy.savez_compressed``), written atomically. It
holds the arrays ``t, q, v, a, tau, kinetic_energy, potential_energy`` and one
``force_<term>`` array per environment term, plus ``meta``: a JSON document with
the format name and version, the model's joint names, nq, nv, the URDF text the
trajectory was computed with (so that a trajectory file is self-contained, e.g.
for ``uvms export-html``), the fluid, the hydrodynamic options, the locked joints
and free-form notes.
"""

from __future__ import annotations

import io
import json
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from uvms_pin._files import atomic_write_bytes
from uvms_pin.errors import ModelMismatchError, UVMSError

__all__ = [
    "TRAJECTORY_FORMAT",
    "Trajectory",
    "TrajectoryFileError",
    "euler_zyx",
    "tilt_angle",
    "quaternion_to_rotation",
]

FloatArray = NDArray[np.float64]

TRAJECTORY_FORMAT = "uvms-pin-trajectory"
TRAJECTORY_VERSION = 1
_ARRAYS = ("t", "q", "v", "a", "tau", "kinetic_energy", "potential_energy")


class TrajectoryFileError(UVMSError, ValueError):
    """A trajectory file is missing, not a trajectory, or inconsistent."""


def quaternion_to_rotation(quat_xyzw: FloatArray) -> FloatArray:
    """Rotation matrices of unit quaternions (x, y, z, w), shape (..., 3, 3)."""
    x, y, z, w = np.moveaxis(np.asarray(quat_xyzw, dtype=np.float64), -1, 0)
    return np.stack(
        [
            np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)], -1),
            np.stack([2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)], -1),
            np.stack([2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)], -1),
        ],
        -2,
    )


def euler_zyx(R_WB: FloatArray) -> FloatArray:
    """ZYX Euler angles (roll phi, pitch theta, yaw psi) [rad] of rotations, (..., 3).

    ``R = Rz(psi) Ry(theta) Rx(phi)``; theta in [-pi/2, pi/2].
    """
    R = np.asarray(R_WB, dtype=np.float64)
    phi = np.arctan2(R[..., 2, 1], R[..., 2, 2])
    theta = -np.arcsin(np.clip(R[..., 2, 0], -1.0, 1.0))
    psi = np.arctan2(R[..., 1, 0], R[..., 0, 0])
    return np.stack([phi, theta, psi], axis=-1)


def tilt_angle(R_WB: FloatArray) -> FloatArray:
    """Angle between the body's z axis and W's z axis [rad], in [0, pi].

    Above pi/2 the vehicle is upside down ("dips over 90 degrees").
    """
    R = np.asarray(R_WB, dtype=np.float64)
    return np.arccos(np.clip(R[..., 2, 2], -1.0, 1.0))


@dataclass
class Trajectory:
    """A simulated motion sampled at N instants.

    Attributes:
        t: Times [s], shape (N,).
        q: Configurations, shape (N, nq): [p_W, quaternion xyzw, joints].
        v: Generalized velocities, shape (N, nv): [vehicle twist in {0}, joint rates].
        a: Generalized accelerations, shape (N, nv).
        tau: Generalized forces applied (thrust in {0}, joint torques), shape (N, nv).
        forces: Environment generalized forces per term (applied-force sign),
            term -> (N, nv); keys as :meth:`uvms_pin.UVMS.hydro_generalized_forces`.
        kinetic_energy: ``1/2 v^T M v`` [J], shape (N,).
        potential_energy: Gravity minus buoyancy potential [J], shape (N,).
        meta: JSON-serializable description (joint names, URDF text, fluid, options...).
    """

    t: FloatArray
    q: FloatArray
    v: FloatArray
    a: FloatArray
    tau: FloatArray
    forces: dict[str, FloatArray] = field(default_factory=dict)
    kinetic_energy: FloatArray = field(default_factory=lambda: np.zeros(0))
    potential_energy: FloatArray = field(default_factory=lambda: np.zeros(0))
    meta: dict[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        n = len(self.t)
        for name in ("q", "v", "a", "tau"):
            arr = getattr(self, name)
            if arr.ndim != 2 or arr.shape[0] != n:
                raise TrajectoryFileError(f"trajectory {name} must have {n} rows, got {arr.shape}")
        for name in ("kinetic_energy", "potential_energy"):
            if getattr(self, name).shape != (n,):
                raise TrajectoryFileError(f"trajectory {name} must have shape ({n},)")
        for term, arr in self.forces.items():
            if arr.shape != self.v.shape:
                raise TrajectoryFileError(f"trajectory force '{term}' must have shape "
                                          f"{self.v.shape}, got {arr.shape}")

    # ---------------------------------------------------------------- derived
    def __len__(self) -> int:
        return len(self.t)

    @property
    def nq(self) -> int:
        """Configuration size."""
        return int(self.q.shape[1])

    @property
    def nv(self) -> int:
        """Velocity size."""
        return int(self.v.shape[1])

    @property
    def duration(self) -> float:
        """t[-1] - t[0] [s] (0 for fewer than two samples)."""
        return float(self.t[-1] - self.t[0]) if len(self.t) > 1 else 0.0

    @property
    def joint_names(self) -> tuple[str, ...]:
        """Joint names of q[7:] (from meta)."""
        return tuple(self.meta.get("joint_names", ()))

    @property
    def position_W(self) -> FloatArray:
        """Vehicle position in W [m], shape (N, 3)."""
        return self.q[:, :3]

    @property
    def R_WB(self) -> FloatArray:
        """Vehicle orientation in W, shape (N, 3, 3)."""
        return quaternion_to_rotation(self.q[:, 3:7])

    @property
    def euler_zyx(self) -> FloatArray:
        """Vehicle roll phi, pitch theta, yaw psi [rad], shape (N, 3); phi and psi unwrapped."""
        angles = euler_zyx(self.R_WB)
        angles[:, 0] = np.unwrap(angles[:, 0])
        angles[:, 2] = np.unwrap(angles[:, 2])
        return angles

    @property
    def tilt(self) -> FloatArray:
        """Angle of the vehicle's z axis from the vertical [rad], shape (N,)."""
        return tilt_angle(self.R_WB)

    @property
    def joint_positions(self) -> FloatArray:
        """q[:, 7:] [rad or m], shape (N, n)."""
        return self.q[:, 7:]

    @property
    def joint_velocities(self) -> FloatArray:
        """v[:, 6:] [rad/s or m/s], shape (N, n)."""
        return self.v[:, 6:]

    @property
    def energy(self) -> FloatArray:
        """Kinetic plus potential energy [J], shape (N,)."""
        return self.kinetic_energy + self.potential_energy

    def check_model(self, nq: int, nv: int, joint_names: tuple[str, ...] | None = None) -> None:
        """Raise ModelMismatchError unless the trajectory fits a model of that size."""
        if (self.nq, self.nv) != (nq, nv):
            raise ModelMismatchError(
                f"the trajectory has nq={self.nq}, nv={self.nv} but the model has nq={nq}, "
                f"nv={nv}"
            )
        if joint_names is not None and self.joint_names and self.joint_names != joint_names:
            raise ModelMismatchError(
                f"the trajectory's joints {list(self.joint_names)} are not the model's "
                f"{list(joint_names)}"
            )

    # ----------------------------------------------------------------- files
    def to_bytes(self) -> bytes:
        """The ``.npz`` file content."""
        buffer = io.BytesIO()
        arrays = {name: getattr(self, name) for name in _ARRAYS}
        arrays.update({f"force_{term}": arr for term, arr in self.forces.items()})
        meta = {"format": TRAJECTORY_FORMAT, "version": TRAJECTORY_VERSION, **self.meta}
        arrays["meta"] = np.array(json.dumps(meta))
        np.savez_compressed(buffer, **arrays)
        return buffer.getvalue()

    def save(self, path: str | Path) -> Path:
        """Write the trajectory to ``path`` (``.npz``) atomically and return the path.

        Raises:
            ExportError: when the file cannot be written.
        """
        return atomic_write_bytes(Path(path), self.to_bytes())

    @classmethod
    def load(cls, path: str | Path) -> Trajectory:
        """Read a file written by :meth:`save`.

        Raises:
            TrajectoryFileError: for a missing file, another format or inconsistent arrays.
        """
        path = Path(path)
        if not path.is_file():
            raise TrajectoryFileError(f"no trajectory file '{path}'")
        try:
            with np.load(path, allow_pickle=False) as npz:
                data = {k: npz[k] for k in npz.files}
        except (OSError, ValueError) as exc:
            raise TrajectoryFileError(f"'{path}' is not a trajectory file (.npz): {exc}") from exc
        try:
            meta = json.loads(str(data.pop("meta")))
        except (KeyError, json.JSONDecodeError) as exc:
            raise TrajectoryFileError(f"'{path}' has no trajectory metadata") from exc
        if meta.get("format") != TRAJECTORY_FORMAT:
            raise TrajectoryFileError(f"'{path}' is not a {TRAJECTORY_FORMAT} file")
        missing = [name for name in _ARRAYS if name not in data]
        if missing:
            raise TrajectoryFileError(f"'{path}' lacks the arrays {missing}")
        forces = {k[len("force_"):]: v for k, v in data.items() if k.startswith("force_")}
        try:
            return cls(**{name: data[name] for name in _ARRAYS}, forces=forces, meta=meta)
        except TrajectoryFileError as exc:
            raise TrajectoryFileError(f"'{path}': {exc}") from exc

    # ------------------------------------------------------------- building
    @staticmethod
    def from_samples(
        samples: list[Mapping[str, Any]], meta: dict[str, Any], terms: tuple[str, ...]
    ) -> Trajectory:
        """Stack per-instant samples (dicts with t, q, v, a, tau, forces, energies)."""
        if not samples:
            raise TrajectoryFileError("a trajectory needs at least one sample")

        def stack(key: str) -> FloatArray:
            return np.array([s[key] for s in samples], dtype=np.float64)

        return Trajectory(
            t=stack("t"),
            q=stack("q"),
            v=stack("v"),
            a=stack("a"),
            tau=stack("tau"),
            forces={term: np.array([s["forces"][term] for s in samples]) for term in terms},
            kinetic_energy=stack("kinetic_energy"),
            potential_energy=stack("potential_energy"),
            meta=meta,
        )
