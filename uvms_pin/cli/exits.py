"""How a ``uvms`` command ends: one-line messages, the crash file, warnings, the version.

:func:`one_line` folds a message onto one line; :class:`WarningDisplay` shows each
distinct warning of a command once, as one line; :func:`write_crash_file` writes an
internal error's traceback to a new private file; :class:`VersionAction` is
``uvms --version``. The exit statuses (:mod:`uvms_pin.cli` lists them) are
:data:`EXIT_OK`, :data:`EXIT_ERROR`, :data:`EXIT_USAGE`, :data:`EXIT_INTERNAL` and
:data:`EXIT_INTERRUPTED`.
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
import traceback
from collections.abc import Sequence
from pathlib import Path
from typing import NoReturn

from uvms_pin._text import printable

__all__ = ["CommandParser", "EXIT_ERROR", "EXIT_INTERNAL", "EXIT_INTERRUPTED", "EXIT_OK",
           "EXIT_USAGE", "VersionAction", "WarningDisplay", "one_line", "print_traceback",
           "release", "write_crash_file"]


EXIT_OK = 0
EXIT_ERROR = 1
"""A project error while the command ran (a file's content, a diverging run)."""
EXIT_USAGE = 2
"""A usage error: an argument argparse refuses, or a :class:`UsageError`."""
EXIT_INTERNAL = 3
"""An exception that is not a project error: a bug (the traceback goes to a file)."""
EXIT_INTERRUPTED = 130
"""Ctrl-C (128 + SIGINT, the shell's convention)."""


def one_line(text: str) -> str:
    """``text`` (a message, an exception) on one line, safe for a terminal.

    Whitespace runs are folded to one space, and control characters that came from a
    file (an escape sequence in a CSV header or a link name) are shown escaped
    (:func:`uvms_pin._text.printable`).
    """
    return printable(" ".join(str(text).split()))


def release() -> str | None:
    """The installed distribution's version, or None (a source tree without metadata)."""
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version("uvms-pin")
    except PackageNotFoundError:
        return None


class VersionAction(argparse.Action):
    """``uvms --version``: print the installed distribution's version and exit 0."""

    def __init__(self, option_strings: Sequence[str], dest: str = argparse.SUPPRESS,
                 default: str = argparse.SUPPRESS, help: str | None = None) -> None:
        super().__init__(option_strings, dest=dest, default=default, nargs=0, help=help)

    def __call__(self, parser: argparse.ArgumentParser, namespace: argparse.Namespace,
                 values: object, option_string: str | None = None) -> NoReturn:
        """Print ``uvms (uvms-pin) VERSION`` (or why there is none) and exit 0."""
        installed = release()
        if installed is None:
            print("uvms (uvms-pin): version unknown: no installed distribution metadata (a "
                  "source tree; 'pip install .' records it)")
        else:
            print(f"uvms (uvms-pin) {installed}")
        parser.exit(0)


def write_crash_file(command: str, argv: Sequence[str]) -> Path | None:
    """Write the current exception's traceback to a new ``$TMPDIR/uvms-crash-*.txt``.

    The file gets a random name, is created with ``O_EXCL`` (never an existing file,
    never through a planted symbolic link) and mode 0600 (:func:`tempfile.mkstemp`).
    """
    try:
        fd, name = tempfile.mkstemp(prefix="uvms-crash-", suffix=".txt")
    except OSError:
        return None
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as fh:
            fh.write(f"{command}: internal error (uvms-pin {release() or 'unknown'}, Python "
                     f"{sys.version.split()[0]})\nargv: {list(argv)!r}\n\n")
            fh.write(traceback.format_exc())
    except OSError:
        return None
    return Path(name)


class WarningDisplay:
    """``warnings.showwarning`` of a command: each distinct warning once, as one line.

    A warning is ``uvms: warning: <message>`` (no source line). A model read twice by
    one command (the fluid's plugin blocks, then the model; the Kane path, then
    Pinocchio's in ``uvms check``) would warn each time; this registry of the command
    prints each (category, message) once.
    """

    def __init__(self) -> None:
        self.seen: set[tuple[type[Warning], str]] = set()

    def __call__(self, message: Warning | str, category: type[Warning], filename: str,
                 lineno: int, file: object = None, line: str | None = None) -> None:
        """Print ``uvms: warning: <message>`` unless this warning was shown already."""
        text = one_line(str(message))
        if (category, text) in self.seen:
            return
        self.seen.add((category, text))
        print(f"uvms: warning: {text}", file=sys.stderr)


def print_traceback(debug: bool) -> None:
    """With ``uvms --debug``, the current exception's traceback after its one line."""
    if debug:
        traceback.print_exc(file=sys.stderr)


class CommandParser(argparse.ArgumentParser):
    """An argument parser whose errors are one line (no usage block) and exit status 2.

    Sub-command parsers inherit the class, so a bad value of ``uvms paper`` prints
    ``uvms paper: error: argument --workers: must be an integer in [1, 1024], got '-3'``.
    """

    def error(self, message: str) -> NoReturn:
        """Print ``<prog>: error: <message>`` on one line and exit with status 2."""
        self.exit(EXIT_USAGE, f"{self.prog}: error: {one_line(message)}\n")
