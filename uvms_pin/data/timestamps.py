"""The cells and time stamps of a trial's CSV stream: parsed strictly, put in time order.

The rules (docs/replay.md, "Time stamps"):

* **Numbers.** A cell is a plain decimal number: optional sign, ASCII digits with an
  optional decimal point, an optional exponent (``-1.5``, ``.25``, ``3e-2``), with
  optional spaces or tabs around it. Anything else is refused with the file, the row
  and the column: ``1_0`` (which Python's ``float`` reads as 10), hexadecimal, ``inf``,
  non-ASCII digits or spaces. A data cell may be empty or ``nan``: that row is dropped
  and counted (``Trial.dropped``); a time cell may not.
* **Order.** Rows out of time order are sorted by time (a stable sort), with one
  :class:`~uvms_pin.data.mapping.TrialDataWarning` per file saying how many rows were
  out of order (the fewest rows to move: :func:`out_of_order`). Time stamps are the
  truth of a log; the file order is not (loggers that write from several threads).
* **Repeats.** A row identical to the row before it in time order (same time, same
  values: a logger writing a message twice) is dropped and counted; two rows with the
  same time stamp and different values are refused (no order between them is right).
* **Outliers.** A gap between consecutive time stamps (in time order) of more than
  :data:`GAP_STEPS` median steps and more than :data:`GAP_MIN_S` seconds is refused,
  naming the row on the smaller side of the gap: one stray time stamp would otherwise
  stretch the replay over the whole gap.
"""

from __future__ import annotations

import bisect
import math
import re
import warnings
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from uvms_pin._text import printable
from uvms_pin.data.mapping import TrialDataError, TrialDataWarning

__all__ = ["GAP_STEPS", "GAP_MIN_S", "parse_cell", "order_rows", "out_of_order"]

FloatArray = NDArray[np.float64]

GAP_STEPS = 1000
"""A gap in the time stamps longer than this many median steps (and GAP_MIN_S) is refused."""

GAP_MIN_S = 10.0
"""A gap in the time stamps shorter than this [s] is never refused as an outlier."""

_NUMBER = re.compile(r"[+-]?(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][+-]?[0-9]+)?")
_INFINITE = {"inf", "+inf", "-inf", "infinity", "+infinity", "-infinity"}


def parse_cell(text: str, where: str, *, time: bool) -> float:
    """The number in a CSV cell (``where``: ``"FILE: row R, column 'C'"``).

    Args:
        text: The cell as read.
        where: File, row and column, for the message.
        time: True for a time cell (empty and ``nan`` refused), False for a data cell
            (empty and ``nan`` read as NaN: the caller drops the row).

    Raises:
        TrialDataError: for anything but a plain finite decimal number (module docstring).
    """
    cell = text.strip(" \t")
    if cell == "" or cell.lower() == "nan":
        if not time:
            return math.nan
        raise TrialDataError(f"{where}: {printable(repr(text))} is not a time stamp (a time "
                             "cell must be a finite number)")
    if cell.lower() in _INFINITE:
        raise TrialDataError(f"{where}: {printable(repr(text))} is infinite")
    if _NUMBER.fullmatch(cell) is None:
        raise TrialDataError(f"{where}: {printable(repr(text))} is not a number (a plain "
                             "decimal number: digits, one '.', an exponent; no '_', hex, "
                             "inf or other spaces)")
    value = float(cell)
    if math.isinf(value):
        raise TrialDataError(f"{where}: {printable(repr(text))} is out of the float range")
    return value


def order_rows(path: Path, time_col: str, data: dict[str, FloatArray], dropped: dict[str, int],
               key: str, time_scale: float) -> dict[str, FloatArray]:
    """The stream's rows without NaN rows, in time order, repeats dropped, outliers refused.

    Args:
        path: The file (for messages).
        time_col: The time column of ``data``.
        data: Column -> values, in file order (row k of the arrays is file row k + 2).
        dropped: Counts what is dropped: ``{key}_nan_rows``, ``{key}_repeated_time_rows``.
        key: The stream's name in ``dropped`` (``"imu"``).
        time_scale: Seconds per unit of the time column [s].

    Raises:
        TrialDataError: for two rows with one time stamp and different values, an
            outlier time stamp, or fewer than 4 usable rows (the rows named).
    """
    shown = printable(path)
    stacked = np.stack(list(data.values()), axis=1)
    rows = np.arange(stacked.shape[0]) + 2  # file rows: the header is row 1
    finite = np.all(np.isfinite(stacked), axis=1)
    dropped[f"{key}_nan_rows"] = int((~finite).sum())
    stacked, rows = stacked[finite], rows[finite]
    t = stacked[:, list(data).index(time_col)]
    moved = out_of_order(t)
    if moved:
        order = np.argsort(t, kind="stable")
        stacked, rows, t = stacked[order], rows[order], t[order]
    stacked, rows, t = _drop_repeats(shown, time_col, stacked, rows, t, dropped, key)
    if t.size < 4:
        raise TrialDataError(f"{shown}: fewer than 4 usable rows after dropping NaN and "
                             "repeated rows")
    _refuse_outliers(shown, time_col, rows, t * time_scale)
    if moved:  # said once the file is known to be usable
        warnings.warn(TrialDataWarning(
            f"{shown}: {moved} of {len(order)} rows were out of time order (column "
            f"{printable(repr(time_col))}); the rows were sorted by time"), stacklevel=3)
    return {c: stacked[:, k] for k, c in enumerate(data)}


def out_of_order(t: FloatArray) -> int:
    """How many rows are out of order: the fewest rows to move to put ``t`` in order.

    That is ``len(t)`` minus the longest non-decreasing subsequence: 1 for one stray row
    (wherever it is), ``len(t) - 1`` for a file written backwards.
    """
    tails: list[float] = []  # tails[k]: the smallest last value of a run of length k + 1
    for x in t.tolist():
        k = bisect.bisect_right(tails, x)
        if k == len(tails):
            tails.append(x)
        else:
            tails[k] = x
    return len(t) - len(tails)



def _drop_repeats(shown: str, time_col: str, stacked: FloatArray, rows: NDArray[np.int64],
                  t: FloatArray, dropped: dict[str, int], key: str
                  ) -> tuple[FloatArray, NDArray[np.int64], FloatArray]:
    """Drop a row identical to the one before it; refuse one time with two sets of values."""
    same_time = np.flatnonzero(np.diff(t) == 0.0) + 1
    differ = [i for i in same_time if not np.array_equal(stacked[i], stacked[i - 1])]
    if differ:
        i = differ[0]
        raise TrialDataError(
            f"{shown}: rows {rows[i - 1]} and {rows[i]} have the same time stamp "
            f"({printable(repr(time_col))} = {t[i]!r}) and different values: no order between "
            f"them is right; remove one ({len(differ)} such pair(s) in the file)")
    keep = np.ones(t.size, dtype=bool)
    keep[same_time] = False
    dropped[f"{key}_repeated_time_rows"] = int(same_time.size)
    return stacked[keep], rows[keep], t[keep]


def _refuse_outliers(shown: str, time_col: str, rows: NDArray[np.int64],
                     t_s: FloatArray) -> None:
    """Refuse a gap of more than GAP_STEPS median steps and GAP_MIN_S seconds."""
    step = np.diff(t_s)
    median = float(np.median(step))
    limit = max(GAP_STEPS * median, GAP_MIN_S)
    big = np.flatnonzero(step > limit)
    if not big.size:
        return
    i = int(big[0])  # the gap lies between sorted samples i and i + 1
    before, after = i + 1, t_s.size - i - 1
    k = i if before <= after else i + 1  # the sample next to the gap on the smaller side
    others = min(before, after) - 1
    more = f" (and {others} more row(s) beyond it)" if others else ""
    raise TrialDataError(
        f"{shown}: row {rows[k]}: time stamp {printable(repr(time_col))} = {t_s[k]:.6g} s is "
        f"{step[i]:.4g} s from the nearest other one{more}, more than {GAP_STEPS} median "
        f"steps ({median:.3g} s) and {GAP_MIN_S:g} s: an outlier time stamp; refused (fix or "
        "remove the row)")

