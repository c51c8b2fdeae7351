"""Typed argparse arguments of the ``uvms`` command line: every number and path checked.

Each function here is an argparse ``type=``: it turns the text of one command-line
value into a checked value or raises :class:`argparse.ArgumentTypeError`, which the
``uvms`` parser prints as one line ``uvms <command>: error: argument --x: <why>``
and exit status 2, before any work starts. Adding a validated option is one line::

    import argparse
    from uvms_pin.cli.args import positive_float

    parser = argparse.ArgumentParser(prog="demo")
    parser.add_argument("--rho", type=positive_float, default=1025.0,
                        help="fluid density [kg/m^3]")
    assert parser.parse_args(["--rho", "1000"]).rho == 1000.0

Numbers: :func:`finite_float` (any finite float), :func:`float_range` (a finite float
in an interval; :data:`positive_float`, :data:`nonnegative_float` and :data:`fraction`
are common ones), :func:`count` (an integer in an interval). Paths:
:func:`existing_file` (an existing regular file; :data:`input_file`, :data:`urdf_file`,
:data:`trajectory_file`), :func:`output_file` (a file that can be created or
replaced), :func:`output_folder` (a folder that exists or can be created, optionally
with named sub-folders). A path check walks up to the nearest
existing folder, refuses a file or a dangling symbolic link on the way, and probes
that folder with a temporary file (removed at once) so that a read-only or
permission-less place is refused too.
"""

from __future__ import annotations

import argparse
import math
import os
import re
import tempfile
from collections.abc import Callable
from pathlib import Path

from uvms_pin.errors import UVMSError

__all__ = [
    "MAX_COUNT",
    "UsageError",
    "finite_float",
    "float_range",
    "positive_float",
    "nonnegative_float",
    "fraction",
    "count",
    "current_component",
    "existing_file",
    "existing_folder",
    "input_file",
    "urdf_file",
    "trajectory_file",
    "output_file",
    "output_folder",
    "scheduler_address",
]

class UsageError(UVMSError, ValueError):
    """Command-line values that are each valid but do not fit together (exit status 2)."""


MAX_COUNT = 10**9
"""Default upper bound of :func:`count` (no command needs more of anything)."""

def _named(fn: Callable[[str], object], name: str) -> Callable[[str], object]:
    fn.__name__ = name  # argparse names the type in some of its own messages
    fn.__qualname__ = name
    return fn


def _path_checker(fn: Callable[[str], Path]) -> Callable[[str], Path]:
    """Turn an OSError of a path check (a name too long, a loop of links) into a message."""

    def parse(text: str) -> Path:
        try:
            return fn(text)
        except OSError as exc:
            shown = text if len(text) <= 80 else text[:77] + "..."
            raise argparse.ArgumentTypeError(
                f"cannot use the path '{shown}': {exc.strerror or exc}") from None

    parse.__doc__ = fn.__doc__
    return _named(parse, fn.__name__)  # type: ignore[return-value]


def _parse_float(text: str) -> float:
    try:
        return float(text)
    except (TypeError, ValueError):
        raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None


def finite_float(text: str) -> float:
    """A finite float (``nan``, ``inf`` and text that is not a number are refused).

    Args:
        text: The command-line value.

    Returns:
        The number.

    Raises:
        argparse.ArgumentTypeError: when the value is not a finite number.
    """
    x = _parse_float(text)
    if not math.isfinite(x):
        raise argparse.ArgumentTypeError(f"must be a finite number, got {text!r}")
    return x


def _interval(lo: float | None, hi: float | None, lo_open: bool, hi_open: bool) -> str:
    if lo is not None and hi is not None:
        return f"in {'(' if lo_open else '['}{lo:g}, {hi:g}{')' if hi_open else ']'}"
    if lo is not None:
        return f"{'>' if lo_open else '>='} {lo:g}"
    if hi is not None:
        return f"{'<' if hi_open else '<='} {hi:g}"
    return "finite"


def float_range(lo: float | None = None, hi: float | None = None, *, lo_open: bool = False,
                hi_open: bool = False) -> Callable[[str], float]:
    """An argparse type for a finite float in an interval.

    Args:
        lo: Lower bound, or None for none.
        hi: Upper bound, or None for none.
        lo_open: The lower bound itself is refused (``x > lo``).
        hi_open: The upper bound itself is refused (``x < hi``).

    Returns:
        The type function (text -> float), raising :class:`argparse.ArgumentTypeError`
        with the interval in its message.
    """
    where = _interval(lo, hi, lo_open, hi_open)

    def parse(text: str) -> float:
        x = _parse_float(text)
        ok = math.isfinite(x)
        if ok and lo is not None:
            ok = x > lo if lo_open else x >= lo
        if ok and hi is not None:
            ok = x < hi if hi_open else x <= hi
        if not ok:
            raise argparse.ArgumentTypeError(f"must be a finite number {where}, got {text!r}")
        return x

    return _named(parse, f"float {where}")  # type: ignore[return-value]


positive_float = float_range(0.0, lo_open=True)
"""A finite float > 0."""
nonnegative_float = float_range(0.0)
"""A finite float >= 0."""
fraction = float_range(0.0, 1.0)
"""A finite float in [0, 1]."""


def _current_component() -> Callable[[str], float]:
    from hydrodynamics.fluid import MAX_CURRENT_SPEED

    parse = float_range(-MAX_CURRENT_SPEED, MAX_CURRENT_SPEED)
    return _named(parse, f"current component in [-{MAX_CURRENT_SPEED:g}, "  # type: ignore[return-value]
                         f"{MAX_CURRENT_SPEED:g}] m/s")


current_component = _current_component()
"""One component of ``--current X Y Z`` [m/s]: finite, at most
:data:`hydrodynamics.fluid.MAX_CURRENT_SPEED` in magnitude (a larger speed is a
mistake; ``Fluid`` refuses a larger vector too)."""


def count(lo: int = 0, hi: int = MAX_COUNT) -> Callable[[str], int]:
    """An argparse type for an integer in ``[lo, hi]``.

    Args:
        lo: Smallest accepted value.
        hi: Largest accepted value.

    Returns:
        The type function (text -> int).
    """

    def parse(text: str) -> int:
        try:
            n = int(text, 10)
        except (TypeError, ValueError):
            raise argparse.ArgumentTypeError(
                f"must be an integer in [{lo}, {hi}], got {text!r}") from None
        if not lo <= n <= hi:
            raise argparse.ArgumentTypeError(f"must be an integer in [{lo}, {hi}], got {text!r}")
        return n

    return _named(parse, f"integer in [{lo}, {hi}]")  # type: ignore[return-value]


def _nonempty_path(text: str) -> Path:
    if not text or not text.strip():
        raise argparse.ArgumentTypeError("an empty path is not accepted (give a file or "
                                         "folder name; '.' for the current folder)")
    if "\x00" in text:
        raise argparse.ArgumentTypeError(f"a path cannot contain a NUL character: {text!r}")
    return Path(text)


def _check_creatable(folder: Path, failure: str) -> None:
    """Refuse when ``folder`` is not a folder that exists or can be created and written.

    Args:
        folder: The folder to check.
        failure: Start of the message, e.g. ``cannot write 'out/run.npz'``.
    """
    probe = folder
    while True:
        if probe.is_symlink() and not probe.exists():
            raise argparse.ArgumentTypeError(f"{failure}: '{probe}' is a dangling symbolic link")
        if probe.exists():
            if not probe.is_dir():
                raise argparse.ArgumentTypeError(
                    f"{failure}: '{probe}' exists and is not a folder")
            break
        parent = probe.parent
        if parent == probe:  # pragma: no cover - the root always exists
            break
        probe = parent
    try:
        fd, tmp = tempfile.mkstemp(prefix=".uvms-probe-", dir=probe)
    except OSError as exc:
        raise argparse.ArgumentTypeError(
            f"{failure}: cannot write in '{probe}' ({exc.strerror or exc})") from None
    os.close(fd)
    Path(tmp).unlink()


def existing_file(kind: str = "file") -> Callable[[str], Path]:
    """An argparse type for an existing, readable regular file (or a link to one).

    Args:
        kind: What the file is, for the messages (``"URDF file"``, ``"trajectory file"``).

    Returns:
        The type function (text -> Path), raising :class:`argparse.ArgumentTypeError`
        for an empty path, a missing file, a dangling link, a folder or another
        non-regular file, or a file that cannot be read.
    """

    def parse(text: str) -> Path:
        path = _nonempty_path(text)
        if path.is_symlink() and not path.exists():
            raise argparse.ArgumentTypeError(f"the {kind} '{path}' is a dangling symbolic link")
        if not path.exists():
            raise argparse.ArgumentTypeError(f"no such {kind}: '{path}'")
        if not path.is_file():
            raise argparse.ArgumentTypeError(f"the {kind} '{path}' is not a regular file")
        if not os.access(path, os.R_OK):
            raise argparse.ArgumentTypeError(f"the {kind} '{path}' cannot be read "
                                             f"(permission denied)")
        return path

    return _path_checker(_named(parse, kind))  # type: ignore[arg-type]


@_path_checker
def existing_folder(text: str) -> Path:
    """An existing folder (or a link to one), e.g. a data folder that is read.

    Raises:
        argparse.ArgumentTypeError: for an empty path, a missing path or a non-folder.
    """
    path = _nonempty_path(text)
    if not path.exists():
        raise argparse.ArgumentTypeError(f"no such folder: '{path}'")
    if not path.is_dir():
        raise argparse.ArgumentTypeError(f"'{path}' is not a folder")
    return path


input_file = existing_file("file")
"""An existing, readable regular file."""
_existing_urdf = existing_file("URDF file")


def urdf_file(text: str) -> Path | str:
    """An existing, readable URDF (or ``.xacro``) file, or the name of a bundled model.

    The type of every model argument (``--model NAME|PATH`` and the positional URDF):
    a name of :mod:`uvms_pin.readers.model_names` in either spelling
    (``bluerov2-heavy-alpha5`` or ``bluerov2_heavy_alpha5``, ``paper``) is returned in
    its canonical form when no file of that name exists; ``read_urdf`` resolves it.
    """
    from uvms_pin.readers.model_names import canonical_model_name

    name = canonical_model_name(text)
    if name is not None and not Path(text).exists():
        return name
    try:
        return _existing_urdf(text)
    except argparse.ArgumentTypeError as exc:
        if "/" in text or "." in text:  # a path, not a misspelt name
            raise
        from uvms_pin.readers.model_names import spellings

        raise argparse.ArgumentTypeError(f"{exc}, and no bundled model of that name "
                                         f"(bundled: {spellings()}; uvms info --list)") from None


trajectory_file = existing_file("trajectory file")
"""An existing, readable trajectory file (``.npz``)."""


@_path_checker
def output_file(text: str) -> Path:
    """A file that can be written: new, or an existing regular file to replace.

    Raises:
        argparse.ArgumentTypeError: for an empty path, a folder, a dangling symbolic
            link, a non-regular file, or a place where no file can be created.
    """
    path = _nonempty_path(text)
    failure = f"cannot write '{path}'"
    if path.is_symlink() and not path.exists():
        raise argparse.ArgumentTypeError(f"{failure}: it is a dangling symbolic link")
    if path.exists() and not path.is_file():
        raise argparse.ArgumentTypeError(f"{failure}: it exists and is not a regular file")
    _check_creatable(path.parent, failure)
    return path


def output_folder(*subfolders: str) -> Callable[[str], Path]:
    """An argparse type for a results folder that exists or can be created.

    Args:
        *subfolders: Names of folders the command creates inside it (e.g. ``cases``);
            each must not exist as anything but a folder.

    Returns:
        The type function (text -> Path).
    """

    def parse(text: str) -> Path:
        path = _nonempty_path(text)
        failure = f"cannot create the output folder '{path}'"
        _check_creatable(path, failure)
        for name in subfolders:
            inner = path / name
            if inner.is_symlink() and not inner.exists():
                raise argparse.ArgumentTypeError(f"{failure}: '{inner}' is a dangling "
                                                 f"symbolic link, not a folder")
            if inner.exists() and not inner.is_dir():
                raise argparse.ArgumentTypeError(f"{failure}: '{inner}' exists and is not "
                                                 f"a folder")
        return path

    return _path_checker(_named(parse, "output folder"))  # type: ignore[arg-type]


_ADDRESS = re.compile(r"^(?:(tcp|tls|ws|wss|inproc|ucx)://)?([A-Za-z0-9_.\-]+|\[[0-9A-Fa-f:]+\])"
                      r":([0-9]{1,5})$")


def scheduler_address(text: str) -> str:
    """A Dask scheduler address ``[tcp://]host:port`` (port 1 to 65535), or ``local``.

    Raises:
        argparse.ArgumentTypeError: for anything else (checked before connecting).
    """
    if text == "local":
        return text
    match = _ADDRESS.match(text)
    if match is None or not 1 <= int(match.group(3)) <= 65535:
        raise argparse.ArgumentTypeError(
            f"must be 'local' or a scheduler address [tcp://]host:port, got {text!r}")
    return text
