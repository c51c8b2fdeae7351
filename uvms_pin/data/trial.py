"""A recorded trial as time-aligned arrays: joint positions, IMU attitude, mocap attitude.

:func:`read_trial` reads a trial from its path prefix (``.../traj_alt_002-0``): the
files named by a :class:`~uvms_pin.data.mapping.LogMapping` (the built-in
``hinsdale-2023`` format, or a TOML mapping file). It

* parses every CSV strictly (an unreadable number is an error naming the file, the
  row and the column);
* drops rows with a NaN and rows whose time stamp repeats or goes back (counted in
  :attr:`Trial.dropped`, never silently);
* rejects mocap tracking flips: samples whose roll or pitch is more than
  ``flip_threshold_deg`` from the running median (1 s) of the mocap attitude;
* converts quaternions to xyzw in the model's frames (FLU body, z-up world) and
  aligns the clocks: ``t = 0`` is the first joint-state sample, every stream shifted
  by the same amount plus its mapping's ``time_offset``.
"""

from __future__ import annotations

import csv
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from uvms_pin.data.mapping import LogMapping, StreamMapping, TrialDataError, get_mapping

__all__ = ["Trial", "read_trial", "read_csv_columns", "roll_pitch_deg", "trial_name"]

FloatArray = NDArray[np.float64]


def roll_pitch_deg(quat_xyzw: FloatArray) -> tuple[FloatArray, FloatArray]:
    """ZYX Euler roll and pitch [deg] of unit quaternions (x, y, z, w), shape (N, 4)."""
    x, y, z, w = (quat_xyzw[:, k] for k in range(4))
    roll = np.arctan2(2.0 * (w * x + y * z), 1.0 - 2.0 * (x * x + y * y))
    pitch = np.arcsin(np.clip(2.0 * (w * y - z * x), -1.0, 1.0))
    return np.degrees(roll), np.degrees(pitch)


def read_csv_columns(path: Path, needed: list[str]) -> dict[str, FloatArray]:
    """The ``needed`` columns of a CSV file with a header row, as float arrays.

    Empty cells and ``nan`` read as NaN (the caller drops those rows).

    Raises:
        TrialDataError: for a missing file, a missing column or a cell that is not a
            number (file, row and column named; rows count from 1 = the header).
    """
    if not path.is_file():
        raise TrialDataError(f"{path}: no such file")
    try:
        with path.open(newline="", encoding="utf-8") as handle:
            rows = list(csv.reader(handle))
    except (OSError, UnicodeDecodeError, csv.Error) as exc:
        raise TrialDataError(f"{path}: cannot read the file: {exc}") from exc
    if not rows:
        raise TrialDataError(f"{path}: the file is empty (no header row)")
    header = [h.strip() for h in rows[0]]
    missing = [c for c in needed if c not in header]
    if missing:
        raise TrialDataError(f"{path}: column {missing[0]!r} is missing (header: "
                             f"{', '.join(header)})")
    index = [header.index(c) for c in needed]
    out = np.empty((len(rows) - 1, len(needed)))
    for r, row in enumerate(rows[1:], start=2):
        for k, (col, i) in enumerate(zip(needed, index)):
            text = row[i].strip() if i < len(row) else ""
            if text == "" or text.lower() == "nan":
                out[r - 2, k] = math.nan
                continue
            try:
                out[r - 2, k] = float(text)
            except ValueError:
                raise TrialDataError(f"{path}: row {r}, column {col!r}: {text!r} is not a "
                                     "number") from None
            if math.isinf(out[r - 2, k]):
                raise TrialDataError(f"{path}: row {r}, column {col!r}: {text!r} is infinite")
    if out.shape[0] < 2:
        raise TrialDataError(f"{path}: fewer than 2 data rows")
    return {c: out[:, k] for k, c in enumerate(needed)}


def _clean(path: Path, time_col: str, data: dict[str, FloatArray],
           dropped: dict[str, int], key: str) -> dict[str, FloatArray]:
    """Drop NaN rows and rows whose time does not increase; count them in ``dropped``."""
    stacked = np.stack(list(data.values()), axis=1)
    finite = np.all(np.isfinite(stacked), axis=1)
    t = data[time_col]
    keep = finite.copy()
    last = -math.inf
    for i in np.flatnonzero(finite):  # keep a row only if its time is past the last kept
        if t[i] > last:
            last = t[i]
        else:
            keep[i] = False
    dropped[f"{key}_nan_rows"] = int((~finite).sum())
    dropped[f"{key}_repeated_time_rows"] = int((finite & ~keep).sum())
    if keep.sum() < 4:
        raise TrialDataError(f"{path}: fewer than 4 usable rows after dropping NaN and "
                             "repeated time stamps")
    return {c: v[keep] for c, v in data.items()}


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

    Args:
        prefix: Path prefix of the trial's files (``DIR/traj_alt_002-0``).
        mapping: ``"hinsdale-2023"``, a path to a TOML mapping file, or a mapping.
        flip_threshold_deg: Mocap samples further than this from the running median
            attitude are rejected as tracking flips [deg].

    Raises:
        TrialDataError: for missing files or columns, unreadable cells, too few rows,
            non-unit quaternions (file, row and column named).
    """
    if isinstance(mapping, str):
        mapping = get_mapping(mapping)
    prefix = Path(prefix)
    name = trial_name(prefix)
    dropped: dict[str, int] = {}
    files: list[str] = []

    js = mapping.joints
    js_path = js.path(prefix)
    js_cols = [js.time] + list(mapping.joint_columns)
    js_data = _clean(js_path, js.time, read_csv_columns(js_path, js_cols), dropped, "joints")
    files.append(str(js_path))
    t0 = float(js_data[js.time][0] * js.time_scale + js.time_offset)

    imu = mapping.imu
    imu_path = imu.path(prefix)
    imu_data = _clean(imu_path, imu.time,
                      read_csv_columns(imu_path, [imu.time, *imu.quaternion]), dropped, "imu")
    files.append(str(imu_path))
    imu_t = imu_data[imu.time] * imu.time_scale + imu.time_offset - t0

    mocap_t = mocap_q = None
    if mapping.mocap is not None:
        mo = mapping.mocap
        mo_path = mo.path(prefix)
        if mo_path.is_file():
            mo_data = _clean(mo_path, mo.time,
                             read_csv_columns(mo_path, [mo.time, *mo.quaternion]), dropped,
                             "mocap")
            files.append(str(mo_path))
            mocap_t = mo_data[mo.time] * mo.time_scale + mo.time_offset - t0
            mocap_t, mocap_q, flips = _reject_flips(
                mocap_t, _quaternions(mo, mo_data, mo_path), flip_threshold_deg)
            dropped["mocap_flip_samples"] = flips
            if mocap_t.size < 4:
                raise TrialDataError(f"{mo_path}: fewer than 4 samples left after rejecting "
                                     "tracking flips")

    joint_t = js_data[js.time] * js.time_scale + js.time_offset - t0
    scale = {c: s for c, s in zip(mapping.joint_columns, mapping.joint_scales)}
    columns = {c: js_data[c] * scale[c] for c in mapping.joint_columns}
    motion_start = None
    meta_path = mapping.metadata_path(prefix)
    if meta_path is not None:
        motion_start = _read_start_time(meta_path) - t0
        files.append(str(meta_path))
    return Trial(name=name, joint_times=joint_t, joint_columns=columns, imu_times=imu_t,
                 imu_quat_xyzw=_quaternions(imu, imu_data, imu_path), mocap_times=mocap_t,
                 mocap_quat_xyzw=mocap_q, motion_start=motion_start, dropped=dropped,
                 files=tuple(files))


def _read_start_time(path: Path) -> float:
    """``start_time: <s>`` of a Hinsdale metadata file (a one-key YAML mapping)."""
    try:
        lines = path.read_text(encoding="utf-8").splitlines()
    except (OSError, UnicodeDecodeError) as exc:
        raise TrialDataError(f"{path}: cannot read the file: {exc}") from exc
    for r, line in enumerate(lines, start=1):
        key, sep, value = line.partition(":")
        if sep and key.strip() == "start_time":
            try:
                x = float(value.strip())
            except ValueError:
                raise TrialDataError(f"{path}: line {r}, key 'start_time': {value.strip()!r} "
                                     "is not a number") from None
            if not math.isfinite(x):
                raise TrialDataError(f"{path}: line {r}, key 'start_time' is not finite")
            return x
    raise TrialDataError(f"{path}: key 'start_time' is missing")
