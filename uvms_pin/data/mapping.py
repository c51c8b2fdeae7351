"""How a trial's CSV logs map to the model: files, columns, units, quaternion order, frames.

A :class:`LogMapping` names, for the joint states, the IMU and (optionally) the mocap,
the file suffix after the trial prefix, the time column and its unit, and for the
attitude streams the quaternion columns, their order (``xyzw`` or ``wxyz``) and their
frames (``enu-flu``: z-up world and x-forward/y-port/z-up body, this project's; or
``ned-frd``: Fossen's). The joint columns carry a unit (``rad`` or ``deg``); the
column-to-joint map and the joint offsets belong to the model
(:data:`uvms_pin.description.bluerov2_alpha5.HINSDALE_JOINT_MAP`) and can be given in
the mapping file too. The built-in ``hinsdale-2023`` mapping reads Kolano et al.'s
pool trials; any other log is described by a TOML file::

    [joints]
    suffix = "_joints.csv"
    time = "stamp"
    time_unit = "ms"                 # s | ms | us | ns
    columns = ["j1", "j2", "j3", "j4"]
    unit = "deg"                     # rad | deg

    [joints.map]                     # optional: joint -> [column, offset in the column's unit]
    alpha_axis_e = ["j1", -176.0]

    [imu]
    suffix = "_imu.csv"
    time = "stamp"
    time_unit = "ms"
    quaternion = ["qw", "qx", "qy", "qz"]
    order = "wxyz"
    frame = "ned-frd"
    time_offset = 0.0                # [s] added to this stream's clock

    [mocap]                          # optional section
    suffix = "_mocap.csv"
    ...

    metadata = "meta_{code}.yml"     # optional, top level: file with `start_time: <s>`
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from uvms_pin.errors import UVMSError

__all__ = [
    "TrialDataError",
    "StreamMapping",
    "LogMapping",
    "HINSDALE_2023",
    "FORMATS",
    "get_mapping",
    "load_mapping",
]

_TIME_UNITS = {"s": 1.0, "ms": 1e-3, "us": 1e-6, "ns": 1e-9}
_ANGLE_UNITS = {"rad": 1.0, "deg": math.pi / 180.0}
_ORDERS = ("xyzw", "wxyz")
_FRAMES = ("enu-flu", "ned-frd")


class TrialDataError(UVMSError, ValueError):
    """A trial's files cannot be read (names the file, and the row and column)."""


@dataclass(frozen=True)
class StreamMapping:
    """One CSV stream of a trial.

    Attributes:
        suffix: File name after the trial prefix (``"_imu.csv"``).
        time: Time column.
        time_scale: Seconds per unit of the time column [s].
        time_offset: Added to the stream's times after scaling [s].
        quaternion: The four quaternion columns, in ``quaternion_order`` (attitude
            streams), else ().
        quaternion_order: ``"xyzw"`` or ``"wxyz"``.
        frame: ``"enu-flu"`` (z-up world, FLU body) or ``"ned-frd"``.
    """

    suffix: str
    time: str
    time_scale: float = 1.0
    time_offset: float = 0.0
    quaternion: tuple[str, ...] = ()
    quaternion_order: str = "xyzw"
    frame: str = "enu-flu"

    def path(self, prefix: Path) -> Path:
        """The stream's file for the trial at ``prefix``."""
        return prefix.with_name(prefix.name + self.suffix)


@dataclass(frozen=True)
class LogMapping:
    """All streams of a trial format.

    Attributes:
        name: Format name (for messages and the report).
        joints: The joint-state stream.
        joint_columns: Joint position columns read from it.
        joint_scales: Radians per unit of each column.
        imu: The IMU stream (attitude quaternion).
        mocap: The motion-capture stream, or None.
        metadata: Metadata file pattern with ``{prefix}``, ``{name}`` and ``{code}``
            fields, or None. ``{code}`` is the name without a leading ``traj``.
        joint_map: Joint -> (column, offset [rad]) given by the mapping, or None
            (then the model's map is used).
    """

    name: str
    joints: StreamMapping
    joint_columns: tuple[str, ...]
    joint_scales: tuple[float, ...]
    imu: StreamMapping
    mocap: StreamMapping | None = None
    metadata: str | None = None
    joint_map: dict[str, tuple[str, float]] | None = None

    def metadata_path(self, prefix: Path) -> Path | None:
        """The metadata file of the trial at ``prefix``, or None when there is none."""
        if self.metadata is None:
            return None
        name = prefix.name
        code = name[4:] if name.startswith("traj") else name
        path = prefix.parent / self.metadata.format(prefix=name, name=name, code=code)
        return path if path.is_file() else None


HINSDALE_2023 = LogMapping(
    name="hinsdale-2023",
    joints=StreamMapping("_joint_states.csv", "time_secs"),
    joint_columns=("axis_a_pos", "axis_b_pos", "axis_c_pos", "axis_d_pos", "axis_e_pos"),
    joint_scales=(1.0,) * 5,
    imu=StreamMapping("_imu.csv", "time_secs", quaternion=("x_ori", "y_ori", "z_ori", "w_ori")),
    mocap=StreamMapping("_mocap.csv", "time_secs",
                        quaternion=("x_ori", "y_ori", "z_ori", "w_ori")),
    metadata="metadata_{code}.yml",
)
"""Kolano et al.'s Hinsdale 2023 trials (hkolano/UVMS-SysID-with-EAs,
``data/hinsdale-data-2023``): ``<trial>_imu.csv``, ``<trial>_joint_states.csv``,
``<trial>_mocap.csv`` and ``metadata_<code>.yml``, all times in seconds on one clock,
quaternions x, y, z, w."""

FORMATS: dict[str, LogMapping] = {"hinsdale-2023": HINSDALE_2023}


def _get(table: dict[str, Any], key: str, kind: type | tuple[type, ...], where: str,
         default: Any = ...) -> Any:
    if key not in table:
        if default is ...:
            raise TrialDataError(f"{where}: key {key!r} is missing")
        return default
    value = table[key]
    if not isinstance(value, kind) or isinstance(value, bool):
        raise TrialDataError(f"{where}: key {key!r} has the wrong type ({value!r})")
    return value


def _choice(value: str, allowed: Any, where: str, key: str) -> str:
    if value not in allowed:
        raise TrialDataError(f"{where}: {key} = {value!r} is not one of {sorted(allowed)}")
    return value


def _stream(table: Any, where: str, attitude: bool) -> StreamMapping:
    if not isinstance(table, dict):
        raise TrialDataError(f"{where}: must be a table")
    known = {"suffix", "time", "time_unit", "time_offset", "quaternion", "order", "frame",
             "columns", "unit", "map"}
    extra = sorted(set(table) - known)
    if extra:
        raise TrialDataError(f"{where}: unknown key {extra[0]!r} (known: {sorted(known)})")
    unit = _choice(_get(table, "time_unit", str, where, "s"), _TIME_UNITS, where, "time_unit")
    offset = float(_get(table, "time_offset", (int, float), where, 0.0))
    if not math.isfinite(offset):
        raise TrialDataError(f"{where}: time_offset must be finite")
    quat: tuple[str, ...] = ()
    if attitude:
        quat = tuple(_get(table, "quaternion", list, where))
        if len(quat) != 4 or not all(isinstance(c, str) for c in quat):
            raise TrialDataError(f"{where}: quaternion must be 4 column names, got {quat!r}")
    return StreamMapping(
        suffix=_get(table, "suffix", str, where), time=_get(table, "time", str, where),
        time_scale=_TIME_UNITS[unit], time_offset=offset, quaternion=quat,
        quaternion_order=_choice(_get(table, "order", str, where, "xyzw"), _ORDERS, where,
                                 "order"),
        frame=_choice(_get(table, "frame", str, where, "enu-flu"), _FRAMES, where, "frame"))


def load_mapping(path: str | Path) -> LogMapping:
    """Read a TOML mapping file (format in the module docstring).

    Raises:
        TrialDataError: for a missing or malformed file, naming the file and the key.
    """
    try:
        import tomllib
    except ModuleNotFoundError:  # Python 3.10
        try:
            import tomli as tomllib  # type: ignore[no-redef]
        except ModuleNotFoundError:
            raise TrialDataError("reading a TOML mapping file needs Python >= 3.11 or the "
                                 "'tomli' package") from None
    path = Path(path)
    if not path.is_file():
        raise TrialDataError(f"{path}: no such mapping file")
    try:
        doc = tomllib.loads(path.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, tomllib.TOMLDecodeError) as exc:
        raise TrialDataError(f"{path}: not a readable TOML file: {exc}") from exc
    extra = sorted(set(doc) - {"joints", "imu", "mocap", "metadata"})
    if extra:
        raise TrialDataError(f"{path}: unknown key {extra[0]!r}")
    if "joints" not in doc or "imu" not in doc:
        raise TrialDataError(f"{path}: the sections [joints] and [imu] are required")
    joints = doc["joints"]
    where = f"{path} [joints]"
    js = _stream(joints, where, attitude=False)
    columns = _get(joints, "columns", list, where)
    if not columns or not all(isinstance(c, str) for c in columns):
        raise TrialDataError(f"{where}: columns must be a list of column names")
    scale = _ANGLE_UNITS[_choice(_get(joints, "unit", str, where, "rad"), _ANGLE_UNITS, where,
                                 "unit")]
    joint_map = None
    if "map" in joints:
        joint_map = {}
        for joint, entry in _get(joints, "map", dict, where).items():
            if (not isinstance(entry, list) or len(entry) != 2 or entry[0] not in columns
                    or not isinstance(entry[1], (int, float))):
                raise TrialDataError(f"{where}: map.{joint} must be [column of `columns`, "
                                     f"offset], got {entry!r}")
            joint_map[joint] = (entry[0], float(entry[1]) * scale)
    mocap = _stream(doc["mocap"], f"{path} [mocap]", True) if "mocap" in doc else None
    metadata = _get(doc, "metadata", str, str(path), None)
    return LogMapping(name=path.stem, joints=js, joint_columns=tuple(columns),
                      joint_scales=(scale,) * len(columns),
                      imu=_stream(doc["imu"], f"{path} [imu]", True), mocap=mocap,
                      metadata=metadata, joint_map=joint_map)


def get_mapping(name_or_path: str | Path) -> LogMapping:
    """A built-in format by name (``hinsdale-2023``) or a TOML mapping file by path.

    Raises:
        TrialDataError: for an unknown name that is not a file either.
    """
    key = str(name_or_path)
    if key in FORMATS:
        return FORMATS[key]
    if key.endswith(".toml") or Path(key).is_file():
        return load_mapping(key)
    raise TrialDataError(f"unknown trial format {key!r}; built-in: {sorted(FORMATS)}, or "
                         "give a TOML mapping file")
