"""A recorded trial as time-aligned arrays: joint positions, IMU attitude, mocap attitude.

:func:`read_trial` reads a trial from its path prefix (``.../traj_alt_002-0``): the
files named by a :class:`~uvms_pin.data.mapping.LogMapping` (the built-in
``hinsdale-2023`` format, or a TOML mapping file). It

* parses every CSV strictly (a cell that is not a plain decimal number is an error
  naming the file, the row and the column: :mod:`uvms_pin.data.timestamps`);
* drops rows with a NaN data cell and rows repeated word for word (counted in
  :attr:`Trial.dropped`, never silently), sorts rows that are out of time order (with
  a warning), refuses one time stamp with two sets of values and outlier time stamps;
* reads every file from the trial's folder only
  (:mod:`uvms_pin.data.trial_files`), and says which file is missing and what is there;
* rejects mocap tracking flips: samples whose roll or pitch is more than
  ``flip_threshold_deg`` from the running median (1 s) of the mocap attitude;
* converts quaternions to xyzw in the model's frames (FLU body, z-up world) and
  aligns the clocks: ``t = 0`` is the first joint-state sample, every stream shifted
  by the same amount plus its mapping's ``time_offset`` (relative to the joint
  stream's), and each attitude stream must overlap the joint-state span.
"""

from __future__ import annotations

import csv
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from uvms_pin._text import printable
from uvms_pin.data.mapping import LogMapping, StreamMapping, TrialDataError, get_mapping
from uvms_pin.data.timestamps import order_rows, parse_cell
from uvms_pin.data.trial_files import check_trial_files, trial_file

__all__ = ["Trial", "read_trial", "read_csv_columns", "roll_pitch_deg", "trial_name"]

FloatArray = NDArray[np.float64]


def roll_pitch_deg(quat_xyzw: FloatArray) -> tuple[FloatArray, FloatArray]:
    """ZYX Euler roll and pitch [deg] of unit quaternions (x, y, z, w), shape (N, 4)."""
    x, y, z, w = (quat_xyzw[:, k] for k in range(4))
    roll = np.arctan2(2.0 * (w * x + y * z), 1.0 - 2.0 * (x * x + y * y))
    pitch = np.arcsin(np.clip(2.0 * (w * y - z * x), -1.0, 1.0))
    return np.degrees(roll), np.degrees(pitch)


def read_csv_columns(path: Path, needed: list[str], *,
                     time: str | None = None) -> dict[str, FloatArray]:
    """The ``needed`` columns of a CSV file with a header row, as float arrays.

    Every cell is parsed strictly (:func:`uvms_pin.data.timestamps.parse_cell`): empty
    cells and ``nan`` read as NaN (the caller drops those rows), except in the column
    ``time``, where they are refused.

    Raises:
        TrialDataError: for a missing file, a missing column or a cell that is not a
            number (file, row and column named; rows count from 1 = the header; text
            from the file escaped).
    """
    shown = printable(path)
    if not path.is_file():
        raise TrialDataError(f"{shown}: no such file")
    try:
        with path.open(newline="", encoding="utf-8") as handle:
            rows = list(csv.reader(handle))
    except (OSError, UnicodeDecodeError, csv.Error) as exc:
        raise TrialDataError(f"{shown}: cannot read the file: {printable(exc)}") from exc
    if not rows:
        raise TrialDataError(f"{shown}: the file is empty (no header row)")
    header = [h.strip() for h in rows[0]]
    missing = [c for c in needed if c not in header]
    if missing:
        raise TrialDataError(f"{shown}: column {printable(repr(missing[0]))} is missing (the "
                             f"columns: {', '.join(printable(repr(h)) for h in header)})")
    index = [header.index(c) for c in needed]
    out = np.empty((len(rows) - 1, len(needed)))
    for r, row in enumerate(rows[1:], start=2):
        for k, (col, i) in enumerate(zip(needed, index)):
            out[r - 2, k] = parse_cell(row[i] if i < len(row) else "",
                                       f"{shown}: row {r}, column {printable(repr(col))}",
                                       time=col == time)
    if out.shape[0] < 2:
        raise TrialDataError(f"{shown}: fewer than 2 data rows")
    return {c: out[:, k] for k, c in enumerate(needed)}


def _read_stream(prefix: Path, stream: StreamMapping, columns: list[str], what: str,
                 dropped: dict[str, int], key: str) -> tuple[Path, dict[str, FloatArray]]:
    """A stream's file (in the trial's folder) and its cleaned columns in time order."""
    path = trial_file(prefix, prefix.name + stream.suffix, what)
    data = read_csv_columns(path, [stream.time, *columns], time=stream.time)
    return path, order_rows(path, stream.time, data, dropped, key, stream.time_scale)


def _aligned(stream: StreamMapping, t_file: FloatArray, t0: float,
             joints: StreamMapping) -> FloatArray:
    """A stream's times on the trial clock [s]: the joint stream's offset cancels."""
    return (t_file * stream.time_scale - t0) + (stream.time_offset - joints.time_offset)


def _check_overlap(path: Path, t: FloatArray, joint_end: float) -> None:
    """Refuse an attitude stream whose times miss the joint-state span [0, joint_end]."""
    if t[-1] < 0.0 or t[0] > joint_end:
        raise TrialDataError(
            f"{printable(path)}: its time stamps span [{t[0]:.6g}, {t[-1]:.6g}] s on the "
            f"trial clock, outside the joint states' [0, {joint_end:.6g}] s: check the "
            "mapping's time_unit and time_offset")



def _quaternions(stream: StreamMapping, data: dict[str, FloatArray], path: Path) -> FloatArray:
    """Unit quaternions (x, y, z, w) in FLU body / z-up world axes, shape (N, 4)."""
    cols = stream.quaternion
    raw = np.stack([data[c] for c in cols], axis=1)
    if stream.quaternion_order == "wxyz":
        raw = raw[:, [1, 2, 3, 0]]
    norm = np.linalg.norm(raw, axis=1)
    bad = np.flatnonzero(np.abs(norm - 1.0) > 0.05)
    if bad.size:
        raise TrialDataError(f"{path}: row {int(bad[0]) + 2}: quaternion "
                             f"({', '.join(cols)}) has norm {norm[bad[0]]:.4g}, not 1")
    quat = raw / norm[:, None]
    if stream.frame == "ned-frd":
        # R_NWU_FLU = D R_NED_FRD D with D = diag(1, -1, -1), the half turn about x
        # (NWU is a z-up world, heading aside); conjugating a quaternion by the half
        # turn about x maps (x, y, z, w) -> (x, -y, -z, w)
        quat = quat * np.array([1.0, -1.0, -1.0, 1.0])
    return quat


def _reject_flips(t: FloatArray, quat: FloatArray, threshold_deg: float
                  ) -> tuple[FloatArray, FloatArray, int]:
    """Drop samples whose roll or pitch leaves the 1 s running median by > threshold."""
    roll, pitch = roll_pitch_deg(quat)
    keep = np.ones(t.size, dtype=bool)
    half = 0.5
    lo = np.searchsorted(t, t - half)
    hi = np.searchsorted(t, t + half)
    for i in range(t.size):
        r_med = np.median(roll[lo[i]:hi[i]])
        p_med = np.median(pitch[lo[i]:hi[i]])
        if abs(roll[i] - r_med) > threshold_deg or abs(pitch[i] - p_med) > threshold_deg:
            keep[i] = False
    return t[keep], quat[keep], int((~keep).sum())


@dataclass(frozen=True)
class Trial:
    """One trial, all times on one clock (t = 0: the first joint-state sample) [s].

    Attributes:
        name: Trial name (the prefix's file name, e.g. ``traj_alt_002-0``).
        joint_times: Joint-state sample times [s], shape (Nj,).
        joint_columns: Column name -> measured joint positions [rad], shape (Nj,).
        imu_times: IMU sample times [s], shape (Ni,).
        imu_quat_xyzw: IMU attitude, FLU body in z-up world, shape (Ni, 4).
        mocap_times: Mocap sample times [s] (None when the trial has no mocap file).
        mocap_quat_xyzw: Mocap attitude, shape (Nm, 4), or None.
        motion_start: Start of the arm motion [s] on this clock (metadata), or None.
        dropped: What was dropped and why (counts per stream), e.g.
            ``{"imu_nan_rows": 0, "mocap_flip_samples": 4}``.
        files: The files read.
    """

    name: str
    joint_times: FloatArray
    joint_columns: dict[str, FloatArray]
    imu_times: FloatArray
    imu_quat_xyzw: FloatArray
    mocap_times: FloatArray | None = None
    mocap_quat_xyzw: FloatArray | None = None
    motion_start: float | None = None
    dropped: dict[str, int] = field(default_factory=dict)
    files: tuple[str, ...] = ()

    @property
    def imu_roll_pitch_deg(self) -> tuple[FloatArray, FloatArray]:
        """IMU roll and pitch [deg] (ZYX Euler angles), each shape (Ni,)."""
        return roll_pitch_deg(self.imu_quat_xyzw)

    @property
    def mocap_roll_pitch_deg(self) -> tuple[FloatArray, FloatArray] | None:
        """Mocap roll and pitch [deg], or None without mocap."""
        if self.mocap_quat_xyzw is None:
            return None
        return roll_pitch_deg(self.mocap_quat_xyzw)

    @property
    def joint_end(self) -> float:
        """Last joint-state time [s]."""
        return float(self.joint_times[-1])


def trial_name(prefix: str | Path) -> str:
    """The trial's name: the last component of its path prefix."""
    return Path(prefix).name


def read_trial(
    prefix: str | Path,
    mapping: LogMapping | str = "hinsdale-2023",
    *,
    flip_threshold_deg: float = 10.0,
) -> Trial:
    """Read the trial at ``prefix`` with ``mapping`` (a name or a :class:`LogMapping`).

    Warns:
        TrialDataWarning: once per file whose rows were sorted by time.

    Args:
        prefix: Path prefix of the trial's files (``DIR/traj_alt_002-0``).
        mapping: ``"hinsdale-2023"``, a path to a TOML mapping file, or a mapping.
        flip_threshold_deg: Mocap samples further than this from the running median
            attitude are rejected as tracking flips [deg].

    Raises:
        TrialDataError: for missing files or columns, unreadable cells, too few rows,
            one time stamp with two sets of values, outlier time stamps, an attitude
            stream that misses the joint-state span, non-unit quaternions, a file that
            leads outside the trial's folder (file, row and column named).
    """
    if isinstance(mapping, str):
        mapping = get_mapping(mapping)
    prefix = Path(prefix)
    check_trial_files(prefix, mapping)
    dropped: dict[str, int] = {}
    js, imu = mapping.joints, mapping.imu
    js_path, js_data = _read_stream(prefix, js, list(mapping.joint_columns),
                                    "the joint-state file", dropped, "joints")
    t0 = float(js_data[js.time][0] * js.time_scale)  # the joint clock's first time [s]
    joint_t = js_data[js.time] * js.time_scale - t0
    imu_path, imu_data = _read_stream(prefix, imu, list(imu.quaternion), "the IMU file",
                                      dropped, "imu")
    imu_t = _aligned(imu, imu_data[imu.time], t0, js)
    _check_overlap(imu_path, imu_t, float(joint_t[-1]))
    files = [str(js_path), str(imu_path)]

    mocap_t = mocap_q = None
    mo = mapping.mocap
    if mo is not None and trial_file(prefix, prefix.name + mo.suffix, "the mocap file").is_file():
        mo_path, mo_data = _read_stream(prefix, mo, list(mo.quaternion), "the mocap file",
                                        dropped, "mocap")
        files.append(str(mo_path))
        mocap_t = _aligned(mo, mo_data[mo.time], t0, js)
        _check_overlap(mo_path, mocap_t, float(joint_t[-1]))
        mocap_t, mocap_q, flips = _reject_flips(
            mocap_t, _quaternions(mo, mo_data, mo_path), flip_threshold_deg)
        dropped["mocap_flip_samples"] = flips
        if mocap_t.size < 4:
            raise TrialDataError(f"{printable(mo_path)}: fewer than 4 samples left after "
                                 "rejecting tracking flips")

    scale = {c: s for c, s in zip(mapping.joint_columns, mapping.joint_scales)}
    columns = {c: js_data[c] * scale[c] for c in mapping.joint_columns}
    motion_start = None
    meta_name = mapping.metadata_name(prefix.name)
    if meta_name is not None:
        meta_path = trial_file(prefix, meta_name, "the metadata file")
        if meta_path.is_file():
            motion_start = _read_start_time(meta_path) - t0 - js.time_offset
            files.append(str(meta_path))
    return Trial(name=trial_name(prefix), joint_times=joint_t, joint_columns=columns,
                 imu_times=imu_t, imu_quat_xyzw=_quaternions(imu, imu_data, imu_path),
                 mocap_times=mocap_t, mocap_quat_xyzw=mocap_q, motion_start=motion_start,
                 dropped=dropped, files=tuple(files))


def _read_start_time(path: Path) -> float:
    """``start_time: <s>`` of a Hinsdale metadata file (a one-key YAML mapping)."""
    shown = printable(path)
    try:
        lines = path.read_text(encoding="utf-8").splitlines()
    except (OSError, UnicodeDecodeError) as exc:
        raise TrialDataError(f"{shown}: cannot read the file: {printable(exc)}") from exc
    for r, line in enumerate(lines, start=1):
        key, sep, value = line.partition(":")
        if sep and key.strip() == "start_time":
            return parse_cell(value, f"{shown}: line {r}, key 'start_time'", time=True)
    raise TrialDataError(f"{shown}: key 'start_time' is missing")
