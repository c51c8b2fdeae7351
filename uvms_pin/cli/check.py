"""``uvms check``: the Pinocchio path against the Kane path (:mod:`uvms_pin.kane.check`)."""

from __future__ import annotations

import argparse
from collections.abc import Callable

from uvms_pin.cli.args import count, nonnegative_float, urdf_file
from uvms_pin.cli.description import add_description_arguments, description_kwargs, model_source
from uvms_pin.cli.fluid import add_fluid_arguments, fluid_from_arguments
from uvms_pin.kane.check import MAX_STATES
from uvms_pin.kane.tolerance import DEFAULT_RTOL

__all__ = ["add_command", "cmd_check"]


def cmd_check(args: argparse.Namespace) -> int:
    """Handler of ``uvms check``: print the table; 1 above the tolerance, else 0."""
    from uvms_pin.kane.check import run_check

    urdf = model_source(args)
    report = run_check(
        urdf, args.states, args.seed, args.tolerance,
        fluid=fluid_from_arguments(args).fluid,
        **description_kwargs(args),
    )
    print(report.format_table())
    return 0 if report.passed else 1


def add_command(subparsers: argparse._SubParsersAction) -> None:
    """Register the ``check`` subcommand on the ``uvms`` parser.

    ``uvms check [URDF | --model NAME|PATH] [--states N] [--seed S] [--tolerance T]
    [--keep-claw] [--lock JOINT]...`` prints the table of
    :meth:`uvms_pin.kane.check.CheckReport.format_table` and exits with status 1
    when a difference exceeds the tolerance, 0 otherwise (the CLI's error handling: 1
    for a project error while it runs, 2 for a usage error).

    Args:
        subparsers: The object returned by ``ArgumentParser.add_subparsers``.
    """
    p = subparsers.add_parser(
        "check",
        help="compare the Pinocchio path with the independent Kane formulation",
        description="Compare mass matrix, nonlinear effects, accelerations and each "
        "hydrodynamic term's generalized force between the Pinocchio path and the Kane "
        "path on random states (exit status 1 above the tolerance).",
        epilog="example: uvms check --states 200 --seed 1",
    )
    p.add_argument("urdf", nargs="?", type=urdf_file, default=None,
                   help="URDF file or bundled model name, as --model (default: bundled model)")
    p.add_argument("--states", type=count(1, MAX_STATES), default=50, metavar="N",
                   help=f"number of random states, 1 to {MAX_STATES} (default: %(default)s)")
    p.add_argument("--seed", type=count(0, 2**63 - 1), default=0,
                   help="random seed, >= 0 (default: %(default)s)")
    p.add_argument("--tolerance", type=nonnegative_float, default=DEFAULT_RTOL, metavar="T",
                   help="largest relative difference [-] (default: %(default)s)")
    p.add_argument("--keep-claw", action="store_true", help="do not lock the claw joint")
    add_fluid_arguments(p)
    add_description_arguments(p)
    handler: Callable[[argparse.Namespace], int] = cmd_check
    p.set_defaults(handler=handler)
