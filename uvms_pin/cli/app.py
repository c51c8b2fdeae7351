"""The ``uvms`` parser and entry point: the commands registered in :data:`COMMANDS`."""

from __future__ import annotations

import argparse
import os
import sys
import warnings
from collections.abc import Callable, Sequence

from hydrodynamics import HydrodynamicsError
from uvms_pin.cli import (
    actuation,
    bench,
    check,
    export_html,
    export_model,
    identify,
    info,
    mount,
    paper,
    plan,
    replay,
    simulate,
    urdf,
)
from uvms_pin.cli.args import UsageError
from uvms_pin.cli.exits import (
    EXIT_ERROR,
    EXIT_INTERNAL,
    EXIT_INTERRUPTED,
    EXIT_OK,
    EXIT_USAGE,
    CommandParser,
    VersionAction,
    WarningDisplay,
    one_line,
    print_traceback,
    write_crash_file,
)
from uvms_pin.errors import UVMSError

__all__ = ["COMMANDS", "build_parser", "main"]

Handler = Callable[[argparse.Namespace], int]

_NUMPY_FLOAT_WARNINGS = r"(overflow|invalid value|divide by zero|underflow) encountered"

COMMANDS = (info, urdf, simulate, mount, paper, check, export_html, actuation, bench, replay,
            identify, plan, export_model)
"""The commands' modules, in the order ``uvms --help`` lists them: the one place a command
is registered. Each module's ``add_command(sub)`` adds its sub-parser; its handler imports
the code it runs when it runs."""


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of ``uvms``."""
    parser = CommandParser(
        prog="uvms",
        description="Dynamics of an underwater vehicle-manipulator system (uvms-pin).",
    )
    parser.add_argument("--version", action=VersionAction,
                        help="print the installed version of uvms-pin and exit")
    parser.add_argument("--debug", action="store_true",
                        help="after an error's one line, print its traceback too")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")

    for command in COMMANDS:
        command.add_command(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``uvms`` console script; returns the exit status.

    Args:
        argv: Arguments without the program name (default: ``sys.argv[1:]``).

    Returns:
        0 (done; ``uvms check``: 1 above the tolerance), 1 (:data:`EXIT_ERROR`, a
        project error while the command ran), 2 (:data:`EXIT_USAGE`), 3 (internal
        error: one line and the crash file), 130 (Ctrl-C); each error one line on
        stderr, followed by the traceback with ``--debug``.
    """
    argv = list(sys.argv[1:] if argv is None else argv)
    command, debug = "uvms", False
    try:
        parser = build_parser()
        try:
            args, extra = parser.parse_known_args(argv)
        except SystemExit as exc:  # --help (0) or a bad argument (2, already printed)
            return exc.code if isinstance(exc.code, int) else EXIT_USAGE
        command, debug = f"uvms {args.command}", args.debug
        if extra:  # reported by the command, not by the top-level parser
            print(f"{command}: error: unrecognized arguments: {one_line(' '.join(extra))}",
                  file=sys.stderr)
            return EXIT_USAGE
        handler: Handler = args.handler
        with warnings.catch_warnings():
            # numpy's floating-point warnings are not the answer: a value that overflows
            # ends in a project error (one line), not in warning lines around it
            warnings.filterwarnings("ignore", category=RuntimeWarning,
                                    message=_NUMPY_FLOAT_WARNINGS)
            warnings.showwarning = WarningDisplay()  # one line each, each once
            return handler(args)
    except (UVMSError, HydrodynamicsError) as exc:
        print(f"{command}: error: {one_line(exc)}", file=sys.stderr)
        print_traceback(debug)
        return EXIT_USAGE if isinstance(exc, UsageError) else EXIT_ERROR
    except KeyboardInterrupt:
        print(f"{command}: interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED
    except BrokenPipeError:  # e.g. `uvms info | head`
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return EXIT_OK
    except Exception as exc:  # noqa: BLE001 - any other exception is a bug: say where it is
        crash = write_crash_file(command, argv)
        where = (f"the traceback is in {crash}" if crash is not None
                 else "the traceback could not be written")
        print(f"{command}: internal error (a bug, please report it): {type(exc).__name__}: "
              f"{one_line(exc)[:300]}; {where}", file=sys.stderr)
        print_traceback(debug)
        return EXIT_INTERNAL

