"""Command line: ``uvms COMMAND ...`` (``uvms --help`` lists the commands).

Every command answers with one line, never a traceback (``uvms --debug COMMAND ...``
prints the traceback too). ``uvms --version`` prints the installed distribution's
version. Every command that reads a model takes ``--model NAME|PATH`` (a bundled model,
``uvms info --list``, or a file) with ``--package-path NAME=DIR`` and ``--arg
NAME:=VALUE`` (:mod:`uvms_pin.cli.description`). Exit status:

* 0 (:data:`EXIT_OK`): done (``uvms check``: 1 when a difference exceeds the tolerance);
* 1 (:data:`EXIT_ERROR`): a project error while the command ran (:class:`UVMSError`,
  :class:`HydrodynamicsError`: a file's content, a diverging simulation), one line
  ``uvms <command>: error: <file, link or value>: <what is wrong>``;
* 2 (:data:`EXIT_USAGE`): a usage error: an argument argparse refuses (the typed
  arguments of :mod:`uvms_pin.cli.args` are checked when parsed, before any work
  starts) or values that do not fit together (:class:`UsageError`), one line of the
  same form;
* 3 (:data:`EXIT_INTERNAL`): an internal error (any other exception: a bug). One line
  names it and the file where the full traceback was written (a new file
  ``$TMPDIR/uvms-crash-<random>.txt``, mode 0600);
* 130 (:data:`EXIT_INTERRUPTED`): interrupted (Ctrl-C), one line.

The package: :mod:`~uvms_pin.cli.app` (the parser, :data:`~uvms_pin.cli.app.COMMANDS`
and :func:`main`), the shared options (:mod:`~uvms_pin.cli.args`,
:mod:`~uvms_pin.cli.model`, :mod:`~uvms_pin.cli.fluid`, :mod:`~uvms_pin.cli.description`),
how a command ends (:mod:`~uvms_pin.cli.exits`) and one module per command. Nothing
outside this package imports it (the domain code raises project errors; a command turns
them into its one line).
"""

from __future__ import annotations

import argparse
from collections.abc import Sequence

from uvms_pin.cli.args import UsageError
from uvms_pin.cli.exits import (
    EXIT_ERROR,
    EXIT_INTERNAL,
    EXIT_INTERRUPTED,
    EXIT_OK,
    EXIT_USAGE,
    CommandParser,
)

__all__ = [
    "EXIT_OK",
    "EXIT_USAGE",
    "EXIT_ERROR",
    "EXIT_INTERNAL",
    "EXIT_INTERRUPTED",
    "CommandParser",
    "UsageError",
    "main",
    "build_parser",
]


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``uvms`` console script (:func:`uvms_pin.cli.app.main`).

    Importing :mod:`uvms_pin.cli` (or one command's module) does not import the commands;
    this does, when it builds the parser.
    """
    from uvms_pin.cli.app import main as run

    return run(argv)


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of ``uvms`` (:func:`uvms_pin.cli.app.build_parser`)."""
    from uvms_pin.cli.app import build_parser as build

    return build()
