"""Where a trial's files are: its folder only, and what to say when one is missing.

A trial is a path prefix ``DIR/NAME``; its files are ``DIR/NAME + suffix`` (one per
stream of the :class:`~uvms_pin.data.mapping.LogMapping`) and the metadata file the
mapping's pattern names. Every one of them is read from ``DIR`` only: the suffixes and
the pattern are plain file-name parts (checked when the mapping is made), and the real
path of each file (symbolic links followed) must lie inside the real ``DIR``, so that
neither a mapping file nor a planted link reads a file elsewhere.

The messages for a trial that is not there say which file and which folder, and list
what is there: the files that start with the trial's name, or the trials found in the
folder (the names of its joint-state files).
"""

from __future__ import annotations

import difflib
import os
from pathlib import Path

from uvms_pin._text import printable
from uvms_pin.data.mapping import LogMapping, TrialDataError

__all__ = ["trial_file", "trial_names", "check_trial_files"]

_LISTED = 12
"""At most this many names are listed in a message."""


def _listing(names: list[str]) -> str:
    shown = ", ".join(printable(n) for n in names[:_LISTED])
    return shown + (f", ... ({len(names)} in all)" if len(names) > _LISTED else "")


def _is_file(path: Path) -> bool:
    """``path.is_file()``, False for a name the system cannot look up (too long...)."""
    try:
        return path.is_file()
    except OSError:
        return False


def trial_file(prefix: Path, file_name: str, what: str) -> Path:
    """The real path of ``file_name`` in the trial's folder, refused if it leads outside.

    Args:
        prefix: The trial's path prefix (``DIR/NAME``).
        file_name: A file name without a folder (``NAME_imu.csv``).
        what: The stream, for the message (``"the IMU file"``).

    Returns:
        The resolved path (it need not exist).

    Raises:
        TrialDataError: when the name has a folder part or its real path (symbolic links
            followed) lies outside the trial's real folder. The message does not say
            where a link points.
    """
    folder = prefix.parent
    if Path(file_name).name != file_name or file_name in (".", ".."):
        raise TrialDataError(f"{what} {printable(repr(file_name))} is not a plain file name in "
                             f"the trial's folder '{printable(folder)}'; refused")
    real = Path(os.path.realpath(folder / file_name))
    root = Path(os.path.realpath(folder))
    if root not in real.parents:
        raise TrialDataError(f"{what} '{printable(folder / file_name)}' leads outside the "
                             f"trial's folder '{printable(folder)}' (a symbolic link); "
                             "refused: every file of a trial is read from the trial's own "
                             "folder")
    return real


def trial_names(folder: Path, mapping: LogMapping) -> list[str]:
    """The trials in ``folder``: the names of its joint-state files, sorted."""
    suffix = mapping.joints.suffix
    try:
        entries = [e.name for e in folder.iterdir()]
    except OSError:
        return []
    return sorted(e[: -len(suffix)] for e in entries
                  if e.endswith(suffix) and len(e) > len(suffix))


def check_trial_files(prefix: Path, mapping: LogMapping) -> None:
    """Refuse a trial whose folder, joint-state file or IMU file is missing.

    Raises:
        TrialDataError: one line naming the file and the folder, with the files that
            start with the trial's name (a missing file) or the trials found in the
            folder and the closest names (a wrong prefix).
    """
    folder, name = prefix.parent, prefix.name
    where = f"folder '{printable(folder)}'"
    if not folder.is_dir():
        raise TrialDataError(f"trial '{printable(prefix)}': the {where} does not exist")
    if not name:
        raise TrialDataError(f"trial '{printable(prefix)}' names a folder, not a trial: give "
                             f"a path prefix such as DIR/traj_alt_002-0 (the files "
                             f"DIR/traj_alt_002-0{printable(mapping.joints.suffix)}, ...)")
    try:
        related = sorted(e.name for e in folder.iterdir() if e.name.startswith(name))
    except OSError as exc:
        raise TrialDataError(f"{where}: cannot list it: {printable(exc.strerror)}") from None
    streams = [(mapping.joints.suffix, "joint-state"), (mapping.imu.suffix, "IMU")]
    for suffix, what in streams:
        if _is_file(trial_file(prefix, name + suffix, f"the {what} file")):
            continue
        file = printable(name + suffix)
        if related:
            raise TrialDataError(f"trial '{printable(name)}': no {what} file '{file}' in the "
                                 f"{where}; the files there that start with "
                                 f"'{printable(name)}': {_listing(related)}")
        trials = trial_names(folder, mapping)
        if not trials:
            raise TrialDataError(
                f"no trial '{printable(name)}' in the {where}: no file '{file}', and no "
                f"'*{printable(mapping.joints.suffix)}' file there (format "
                f"'{printable(mapping.name)}'; another logger needs --map FILE.toml)")
        close = difflib.get_close_matches(name, trials, n=3, cutoff=0.6)
        hint = f"; closest: {', '.join(printable(c) for c in close)}" if close else ""
        raise TrialDataError(
            f"no trial '{printable(name)}' in the {where} (no file '{file}'); the trials "
            f"there (files '*{printable(mapping.joints.suffix)}'): {_listing(trials)}{hint}")
