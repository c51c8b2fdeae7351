"""Simulated trajectories: arrays of time, state, forces and energy, in one file.

File format: NumPy ``.npz`` (``numpy.savez_compressed``), written atomically. It
holds the arrays ``t, q, v, a, tau, kinetic_energy, potential_energy`` and one
``force_<term>`` array per environment term, one ``constraint_<i>`` array per
constraint of a run with contacts (its forces, (N, ...) as
:class:`~uvms_pin.contact.ConstraintForces` gives them; files without them, of
before, load with none), with environment bodies ``environment_theta``,
``environment_theta_dot`` and ``environment_friction`` (N, n), plus ``meta``: a JSON document with
the format name and version, the model's joint names, nq, nv, the URDF text the
trajectory was computed with (so that a trajectory file is self-contained, e.g.
for ``uvms export-html``), the fluid, the hydrodynamic options, the locked joints
and free-form notes.

:meth:`Trajectory.load` trusts nothing in the file: sizes are read from the zip
directory and the ``.npy`` headers before anything is decompressed, and every
member's name, dtype, shape, values and the metadata's types are checked
(docs/robustness.md, "Resource limits").
"""

from __future__ import annotations

import hashlib
import io
import json
import math
import re
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from uvms_pin._files import atomic_write_bytes
from uvms_pin._npz import read_npz
from uvms_pin.errors import ModelMismatchError, UVMSError

if TYPE_CHECKING:
    from uvms_pin.system import UVMS

__all__ = [
    "TRAJECTORY_FORMAT",
    "Trajectory",
    "TrajectoryFileError",
    "euler_zyx",
    "tilt_angle",
    "quaternion_to_rotation",
    "trajectory_meta",
]

FloatArray = NDArray[np.float64]

TRAJECTORY_FORMAT = "uvms-pin-trajectory"
TRAJECTORY_VERSION = 1
_ARRAYS = ("t", "q", "v", "a", "tau", "kinetic_energy", "potential_energy")
_FORCE = re.compile(r"^force_[A-Za-z0-9_]+$")
_CONSTRAINT = re.compile(r"^constraint_[0-9]+$")
_ENVIRONMENT = ("theta", "theta_dot", "friction")
_META_TYPES: dict[str, tuple[type, ...]] = {
    "format": (str,), "version": (int,), "model": (str, type(None)),
    "urdf_path": (str, type(None)), "urdf_sha256": (str,), "urdf_text": (str,),
    "joint_names": (list,), "locked_joints": (dict,), "nq": (int,), "nv": (int,),
    "fluid": (dict,), "hydro": (dict,), "notes": (dict,), "method": (str,),
    "dt": (int, float), "sweep": (dict,), "control_dt": (int, float), "joint_limits": (str,),
    "joint_limit_events": (list,), "constraints": (list,), "environment": (list,),
}
"""Types of the metadata entries the library reads (others are kept as they are)."""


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


def _no_constant(name: str) -> float:
    raise ValueError(f"{name} is not a finite number")


def _parse_meta(path: Path, member: np.ndarray) -> dict[str, Any]:
    """The ``meta`` member as a dict, its known entries type-checked."""
    label = f"'{path}', member 'meta'"
    if member.dtype.kind != "U" or member.shape != ():
        raise TrajectoryFileError(f"{label}: expected one text (JSON), got {member.dtype} of "
                                  f"shape {member.shape}")
    try:
        meta = json.loads(str(member), parse_constant=_no_constant)
    except (ValueError, RecursionError) as exc:
        raise TrajectoryFileError(f"{label}: not valid JSON: {exc}") from exc
    if not isinstance(meta, dict):
        raise TrajectoryFileError(f"{label}: expected a JSON object, got "
                                  f"{type(meta).__name__}")
    if meta.get("format") != TRAJECTORY_FORMAT:
        raise TrajectoryFileError(f"'{path}' is not a {TRAJECTORY_FORMAT} file (meta format "
                                  f"{meta.get('format')!r})")
    for key, types in _META_TYPES.items():
        if key in meta and (not isinstance(meta[key], types)
                            or (isinstance(meta[key], bool) and bool not in types)):
            raise TrajectoryFileError(f"{label}: entry '{key}' is a "
                                      f"{type(meta[key]).__name__}, expected "
                                      f"{' or '.join(t.__name__ for t in types)}")
    if meta.get("version", TRAJECTORY_VERSION) > TRAJECTORY_VERSION:
        raise TrajectoryFileError(f"{label}: version {meta['version']} is newer than this "
                                  f"library reads ({TRAJECTORY_VERSION})")
    if not all(isinstance(name, str) for name in meta.get("joint_names", [])):
        raise TrajectoryFileError(f"{label}: entry 'joint_names' must be a list of texts")
    for name, value in meta.get("locked_joints", {}).items():
        if not _is_number(value):
            raise TrajectoryFileError(f"{label}: locked joint '{name}' has position {value!r}, "
                                      "expected a finite number")
    fluid = meta.get("fluid", {})
    unknown = sorted(set(fluid) - {"rho", "g", "current"})
    if unknown:
        raise TrajectoryFileError(f"{label}: fluid entry '{unknown[0]}' is not one of rho, g, "
                                  "current")
    for key in ("rho", "g"):
        if key in fluid and not _is_number(fluid[key]):
            raise TrajectoryFileError(f"{label}: fluid '{key}' is {fluid[key]!r}, expected a "
                                      "finite number")
    current = fluid.get("current", [0.0, 0.0, 0.0])
    if not (isinstance(current, list) and len(current) == 3 and all(map(_is_number, current))):
        raise TrajectoryFileError(f"{label}: fluid 'current' is {current!r}, expected three "
                                  "finite numbers [m/s]")
    for k, event in enumerate(meta.get("joint_limit_events", [])):
        if not (isinstance(event, dict) and set(event) == {"joint", "side", "time"}
                and isinstance(event["joint"], str) and event["side"] in ("upper", "lower")
                and _is_number(event["time"])):
            raise TrajectoryFileError(f"{label}: joint_limit_events[{k}] is {event!r}, expected "
                                      "{'joint': name, 'side': 'upper' or 'lower', 'time': s}")
    return meta


def _is_number(value: object) -> bool:
    """A JSON number (not a bool) that is finite as a float."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return False
    try:
        return math.isfinite(float(value))
    except OverflowError:
        return False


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
        meta: JSON-serializable description (joint names, URDF text, fluid, options...;
            with contacts ``constraints``: per constraint its index, kind and frame).
        constraint_forces: With contacts, per constraint index ``"0", "1", ...`` its
            forces (N, ...) (a weld's wrench (N, 6), an anchor's force (N, 3), a plane
            contact's point forces (N, n, 3); docs/contact.md).
        environment: With environment bodies (n, ``meta["environment"]`` names them),
            ``"theta"`` their angles [rad], ``"theta_dot"`` their speeds [rad/s] and
            ``"friction"`` the friction torque on each [N m], each (N, n).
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
    constraint_forces: dict[str, FloatArray] = field(default_factory=dict)
    environment: dict[str, FloatArray] = field(default_factory=dict)

    def __post_init__(self) -> None:
        n = len(self.t)
        for key, arr in self.environment.items():
            if key not in _ENVIRONMENT or arr.ndim != 2 or arr.shape[0] != n:
                raise TrajectoryFileError(f"trajectory environment array '{key}' must be one "
                                          f"of {_ENVIRONMENT} with {n} rows, got {arr.shape}")
        for key, arr in self.constraint_forces.items():
            if not (key.isdigit() and arr.ndim >= 2 and arr.shape[0] == n):
                raise TrajectoryFileError(f"trajectory constraint force '{key}' must have "
                                          f"{n} rows and a numeric key, got {arr.shape}")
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
    def joint_limit_events(self) -> list[tuple[str, str, float]]:
        """Joint-limit contact onsets ``(joint, side, time [s])`` (from meta).

        Empty for files written before joint limits were simulated.
        """
        return [(e["joint"], e["side"], float(e["time"]))
                for e in self.meta.get("joint_limit_events", [])]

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
    def stored_meta(self) -> dict[str, Any]:
        """The metadata as the file stores it (format and version first, JSON types)."""
        return json.loads(json.dumps({"format": TRAJECTORY_FORMAT, "version": TRAJECTORY_VERSION,
                                      **self.meta}))

    def to_bytes(self) -> bytes:
        """The ``.npz`` file content."""
        buffer = io.BytesIO()
        arrays = {name: np.asarray(getattr(self, name), dtype=np.float64) for name in _ARRAYS}
        arrays.update({f"force_{term}": np.asarray(arr, dtype=np.float64)
                       for term, arr in self.forces.items()})
        arrays.update({f"constraint_{key}": np.asarray(arr, dtype=np.float64)
                       for key, arr in self.constraint_forces.items()})
        arrays.update({f"environment_{key}": np.asarray(arr, dtype=np.float64)
                       for key, arr in self.environment.items()})
        arrays["meta"] = np.array(json.dumps(self.stored_meta()))
        np.savez_compressed(buffer, **arrays)
        return buffer.getvalue()

    def save(self, path: str | Path) -> Path:
        """Write the trajectory to ``path`` (``.npz``) atomically and return the path.

        Raises:
            ExportError: when the file cannot be written.
        """
        return atomic_write_bytes(Path(path), self.to_bytes())

    @classmethod
    def load(cls, path: str | Path, *, max_bytes: int | None = None) -> Trajectory:
        """Read a file written by :meth:`save`, checking every member first.

        The zip directory and the ``.npy`` headers are read before anything is
        decompressed (:func:`uvms_pin._npz.read_npz`: no pickles, at most
        ``max_bytes``); then the members must be exactly the arrays of the format
        (``t, q, v, a, tau, kinetic_energy, potential_energy``, ``force_<term>``
        and ``meta``), each float64 with the shapes of the format (N samples,
        ``nq`` and ``nv`` as the metadata say), all finite, with strictly
        increasing times; ``meta`` must be a JSON object (no NaN or Infinity) of
        this format and version whose known entries have the right types.

        Args:
            path: The ``.npz`` file.
            max_bytes: Most decompressed bytes; default
                :data:`uvms_pin.limits.MAX_NPZ_BYTES` (``UVMS_MAX_NPZ_BYTES``).

        Raises:
            TrajectoryFileError: naming the file, the member and the problem, for a
                missing, damaged, oversized or inconsistent file.
        """
        path = Path(path)
        if not path.is_file():
            raise TrajectoryFileError(f"no trajectory file '{path}'")
        data = read_npz(path, TrajectoryFileError, max_bytes=max_bytes)
        if "meta" not in data:
            raise TrajectoryFileError(f"'{path}' has no trajectory metadata (no member 'meta')")
        meta = _parse_meta(path, data.pop("meta"))
        env_names = {f"environment_{key}" for key in _ENVIRONMENT}
        unknown = sorted(k for k in data if k not in _ARRAYS and not _FORCE.match(k)
                         and not _CONSTRAINT.match(k) and k not in env_names)
        if unknown:
            raise TrajectoryFileError(f"'{path}', member '{unknown[0]}': not an array of the "
                                      f"{TRAJECTORY_FORMAT} format")
        missing = [name for name in _ARRAYS if name not in data]
        if missing:
            raise TrajectoryFileError(f"'{path}' lacks the arrays {missing}")
        for name, array in data.items():
            if array.dtype.kind != "f" or array.dtype.itemsize != 8:
                raise TrajectoryFileError(f"'{path}', member '{name}': dtype {array.dtype}, "
                                          "expected float64")
            data[name] = array.astype(np.float64, copy=False)
        t = data["t"]
        if t.ndim != 1 or t.size == 0:
            raise TrajectoryFileError(f"'{path}', member 't': shape {t.shape}, expected (N,) "
                                      "with N >= 1")
        n = t.size
        nq = meta.get("nq", data["q"].shape[-1] if data["q"].ndim == 2 else 7)
        nv = meta.get("nv", data["v"].shape[-1] if data["v"].ndim == 2 else 6)
        if nq < 7 or nv < 6:
            raise TrajectoryFileError(f"'{path}': nq = {nq}, nv = {nv}; a floating base needs "
                                      "nq >= 7 and nv >= 6")
        expected = {"q": (n, nq), "v": (n, nv), "a": (n, nv), "tau": (n, nv),
                    "kinetic_energy": (n,), "potential_energy": (n,)}
        expected.update({k: (n, nv) for k in data if _FORCE.match(k)})
        expected.update({k: (n, *data[k].shape[1:]) for k in data if _CONSTRAINT.match(k)
                         and data[k].ndim >= 2})
        n_env = len(meta.get("environment", []))
        expected.update({k: (n, n_env) for k in data if k in env_names})
        for name in data:
            if _CONSTRAINT.match(name) and name not in expected:
                expected[name] = (n, 1)  # a constraint array of one dimension: refused
        for name, shape in expected.items():
            if data[name].shape != shape:
                raise TrajectoryFileError(f"'{path}', member '{name}': shape "
                                          f"{data[name].shape}, expected {shape} (N = {n} "
                                          f"samples, nq = {nq}, nv = {nv})")
        for name, array in data.items():
            bad = np.flatnonzero(~np.isfinite(array.reshape(n, -1)).all(axis=1))
            if bad.size:
                raise TrajectoryFileError(f"'{path}', member '{name}': not finite at sample "
                                          f"{int(bad[0])}")
        steps = np.diff(t)
        if np.any(steps <= 0.0):
            k = int(np.flatnonzero(steps <= 0.0)[0])
            raise TrajectoryFileError(f"'{path}', member 't': times must increase strictly, "
                                      f"but t[{k + 1}] = {t[k + 1]:g} s follows t[{k}] = "
                                      f"{t[k]:g} s")
        forces = {k[len("force_"):]: v for k, v in data.items() if _FORCE.match(k)}
        constraints = {k[len("constraint_"):]: v for k, v in data.items()
                       if _CONSTRAINT.match(k)}
        environment = {k[len("environment_"):]: v for k, v in data.items() if k in env_names}
        return cls(**{name: data[name] for name in _ARRAYS}, forces=forces, meta=meta,
                   constraint_forces=constraints, environment=environment)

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


def trajectory_meta(uvms: UVMS, **extra: Any) -> dict[str, Any]:
    """The metadata a trajectory of ``uvms`` carries (model, fluid, options)."""
    text = uvms.description.source.text
    hydro = uvms.hydro
    return {
        "model": uvms.description.robot_name,
        # the file's name only: a trajectory that travels says nothing of the folders
        # it was made in (the model is the urdf_text; no reader opens this name)
        "urdf_path": uvms.path.name if uvms.path is not None else None,
        "urdf_sha256": hashlib.sha256(text.encode()).hexdigest(),
        "urdf_text": text,
        "joint_names": list(uvms.joint_names),
        "locked_joints": uvms.locked_joints,
        "nq": uvms.nq,
        "nv": uvms.nv,
        "fluid": {"rho": uvms.fluid.rho, "g": uvms.fluid.g,
                  "current": [float(x) for x in uvms.fluid.current]},
        "hydro": {"added_mass": hydro.added_mass, "drag": hydro.drag,
                  "buoyancy": hydro.buoyancy, "gravity": hydro.gravity,
                  "current": hydro.current, "cuboid_drag": hydro.cuboid_drag,
                  "drag_order": hydro.drag_order, "exact_line_drag": hydro.exact_line_drag},
        # how the description was read (no paths: a trajectory names no file to be read)
        "description": {"mesh_volume": uvms.description.mesh_volume,
                        "continuous_unlimited": uvms.description.continuous_unlimited},
        **extra,
    }
