r"""How a trial's CSV logs map to the model: files, columns, units, quaternion order, frames.

A :class:`LogMapping` names, for the joint states, the IMU and (optionally) the mocap,
the file suffix after the trial prefix, the time column and its unit, and for the
attitude streams the quaternion columns, their order (``xyzw`` or ``wxyz``) and their
frames (``enu-flu``: z-up world and x-forward/y-port/z-up body, this project's; or
``ned-frd``: Fossen's). The joint columns carry a unit (``rad`` or ``deg``); the
column-to-joint map and the joint offsets belong to the model
(:data:`uvms_pin.presets.bluerov2_alpha5.HINSDALE_JOINT_MAP`) and can be given in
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

docs/replay.md lists every key with its default. File names are confined to the
trial's folder: a suffix or a metadata pattern is a plain file-name part (no ``/``,
``\``, ``..``, NUL or control character), and the metadata pattern's only
placeholders are ``{name}``, ``{code}`` and ``{prefix}``, replaced literally (not a
Python format string: any other brace is an error).
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from uvms_pin._text import printable
from uvms_pin.errors import UVMSError, UVMSWarning

__all__ = [
    "TrialDataError",
    "TrialDataWarning",
    "METADATA_PLACEHOLDERS",
    "MAX_MAPPING_BYTES",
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


MAX_MAPPING_BYTES = 1 << 20
"""Largest TOML mapping file read [bytes] (a mapping is a few hundred bytes)."""

METADATA_PLACEHOLDERS = ("name", "code", "prefix")
"""The placeholders of a metadata pattern: ``{name}`` and ``{prefix}`` are the trial's
name (``traj_alt_002-0``), ``{code}`` the name without a leading ``traj``."""

_PLACEHOLDER = re.compile(r"\{([^{}]*)\}")


class TrialDataError(UVMSError, ValueError):
    """A trial's files cannot be read (names the file, and the row and column)."""


class TrialDataWarning(UVMSWarning):
    """A trial's file was read after a repair the reader states (rows sorted by time)."""


def check_file_part(text: str, where: str) -> str:
    r"""``text`` if it is a plain part of a file name in the trial's folder, else refuse it.

    Refused: an empty part, a path separator (``/``, ``\``), ``..``, NUL and control
    characters: a suffix or metadata pattern never leaves the trial's folder.

    Raises:
        TrialDataError: naming ``where`` and the offending part (escaped).
    """
    bad = ("/" in text or "\\" in text or ".." in text or not text
           or not text.isprintable())
    if bad:
        raise TrialDataError(f"{where} = {printable(repr(text))}: must be a plain file-name "
                             "part (no '/', '\\', '..' or control characters): every file "
                             "of a trial is read from the trial's own folder")
    return text


def check_metadata_pattern(pattern: str, where: str) -> str:
    """``pattern`` if its only braces are the placeholders of METADATA_PLACEHOLDERS.

    Raises:
        TrialDataError: for an unknown placeholder or a stray brace, or a pattern that
            is not a plain file name (:func:`check_file_part`).
    """
    check_file_part(pattern, where)
    for match in _PLACEHOLDER.finditer(pattern):
        if match.group(1) not in METADATA_PLACEHOLDERS:
            raise TrialDataError(
                f"{where} = {printable(repr(pattern))}: unknown placeholder "
                f"{printable(match.group(0))!r} (the placeholders are "
                f"{', '.join('{' + k + '}' for k in METADATA_PLACEHOLDERS)}, replaced "
                "literally)")
    if "{" in _PLACEHOLDER.sub("", pattern) or "}" in _PLACEHOLDER.sub("", pattern):
        raise TrialDataError(f"{where} = {printable(repr(pattern))}: a brace that is not "
                             "part of a placeholder ({name}, {code}, {prefix})")
    return pattern


def substitute_placeholders(pattern: str, name: str) -> str:
    """The metadata file name of trial ``name``: each placeholder replaced by its value.

    One pass, literal replacement (a value that contains braces is not expanded again).
    """
    values = {"name": name, "prefix": name,
              "code": name[4:] if name.startswith("traj") else name}
    return _PLACEHOLDER.sub(lambda m: values[m.group(1)], pattern)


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

    def __post_init__(self) -> None:
        check_file_part(self.suffix, "suffix")

    def path(self, prefix: Path) -> Path:
        """The stream's file for the trial at ``prefix`` (in the prefix's folder)."""
        return prefix.parent / (prefix.name + self.suffix)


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
        metadata: Metadata file name pattern with the placeholders ``{name}``,
            ``{code}`` and ``{prefix}`` (METADATA_PLACEHOLDERS, replaced literally), or
            None. ``{code}`` is the name without a leading ``traj``.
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

    def __post_init__(self) -> None:
        if self.metadata is not None:
            check_metadata_pattern(self.metadata, "metadata")

    def metadata_name(self, name: str) -> str | None:
        """The metadata file name of the trial ``name``, or None without a pattern."""
        if self.metadata is None:
            return None
        return substitute_placeholders(self.metadata, name)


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
        raise TrialDataError(f"{where}: key {key!r} has the wrong type ({_shown(value)})")
    return value


def _shown(value: Any, limit: int = 80) -> str:
    """``repr(value)``, shortened to ``limit`` characters, control characters escaped."""
    text = repr(value)
    return printable(text if len(text) <= limit else text[: limit - 3] + "...")


def _choice(value: str, allowed: Any, where: str, key: str) -> str:
    if value not in allowed:
        raise TrialDataError(f"{where}: {key} = {_shown(value)} is not one of "
                             f"{sorted(allowed)}")
    return value


def _stream(table: Any, where: str, attitude: bool) -> StreamMapping:
    if not isinstance(table, dict):
        raise TrialDataError(f"{where}: must be a table")
    known = {"suffix", "time", "time_unit", "time_offset"} | (
        {"quaternion", "order", "frame"} if attitude else {"columns", "unit", "map"})

    extra = sorted(set(table) - known)
    if extra:
        raise TrialDataError(f"{where}: unknown key {_shown(extra[0])} (known: "
                             f"{sorted(known)})")
    unit = _choice(_get(table, "time_unit", str, where, "s"), _TIME_UNITS, where, "time_unit")
    offset = float(_get(table, "time_offset", (int, float), where, 0.0))
    if not math.isfinite(offset):
        raise TrialDataError(f"{where}: time_offset must be finite")
    quat: tuple[str, ...] = ()
    if attitude:
        quat = tuple(_get(table, "quaternion", list, where))
        if len(quat) != 4 or not all(isinstance(c, str) for c in quat):
            raise TrialDataError(f"{where}: quaternion must be 4 column names, got "
                                 f"{_shown(quat)}")
    return StreamMapping(
        suffix=check_file_part(_get(table, "suffix", str, where), f"{where} suffix"),
        time=_get(table, "time", str, where),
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
    shown = printable(path)
    if not path.is_file():
        raise TrialDataError(f"{shown}: no such mapping file")
    try:
        with path.open("rb") as handle:
            data = handle.read(MAX_MAPPING_BYTES + 1)
        if len(data) > MAX_MAPPING_BYTES:
            raise TrialDataError(f"{shown}: larger than {MAX_MAPPING_BYTES} bytes, not a "
                                 "mapping file")
        doc = tomllib.loads(data.decode("utf-8"))
    except RecursionError:
        raise TrialDataError(f"{shown}: not a readable TOML file: arrays or tables nested "
                             "too deeply") from None
    except (OSError, UnicodeDecodeError, tomllib.TOMLDecodeError) as exc:
        raise TrialDataError(f"{shown}: not a readable TOML file: {printable(exc)}") from exc
    top = ["imu", "joints", "metadata", "mocap"]
    extra = sorted(set(doc) - set(top))
    if extra:
        raise TrialDataError(f"{shown}: unknown key {_shown(extra[0])} (known: {top})")
    if "joints" not in doc or "imu" not in doc:
        raise TrialDataError(f"{shown}: the sections [joints] and [imu] are required")
    joints = doc["joints"]
    where = f"{shown} [joints]"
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
                raise TrialDataError(f"{where}: map.{printable(joint)} must be [column of "
                                     f"`columns`, offset], got {_shown(entry)}")
            joint_map[joint] = (entry[0], float(entry[1]) * scale)
    mocap = _stream(doc["mocap"], f"{shown} [mocap]", True) if "mocap" in doc else None
    metadata = _get(doc, "metadata", str, shown, None)
    if metadata is not None:
        check_metadata_pattern(metadata, f"{shown}: metadata")
    return LogMapping(name=path.stem, joints=js, joint_columns=tuple(columns),
                      joint_scales=(scale,) * len(columns),
                      imu=_stream(doc["imu"], f"{shown} [imu]", True), mocap=mocap,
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
    raise TrialDataError(f"unknown trial format {_shown(key)}; built-in: {sorted(FORMATS)}, "
                         "or give a TOML mapping file")

