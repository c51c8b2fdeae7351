"""``uvms bench``: the benchmark suite (:mod:`uvms_pin.benchmarks`), its table and JSON."""

from __future__ import annotations

import argparse
from typing import Any

from uvms_pin.cli.args import count, float_range, output_file

__all__ = ["add_arguments", "add_command", "run_from_args"]


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Options of the benchmark command."""
    parser.add_argument("--repeat", type=count(1, 1000), default=15,
                        help="timing batches per figure, 1 to 1000 (default: %(default)s)")
    parser.add_argument("--target", type=float_range(0.0, 10.0, lo_open=True), default=0.02,
                        help="time per timing batch, at most 10 [s] (default: %(default)s)")
    parser.add_argument("--batch", type=count(1, 10_000_000), default=10_000,
                        help="states of the batch test (default: %(default)s)")
    parser.add_argument("--quick", action="store_true", help="smoke run: fewer sizes")
    parser.add_argument("--no-paper", action="store_true", help="do not time `uvms paper`")
    parser.add_argument("-o", "--output", type=output_file,
                        default="benchmark-results.json",
                        help="JSON output (default: %(default)s)")


def run_from_args(args: argparse.Namespace) -> int:
    """Run the suite, print the table, write the JSON."""
    from uvms_pin._files import atomic_write_text, json_text
    from uvms_pin.benchmarks.suite import format_table, run_suite

    results = run_suite(repeat=args.repeat, target=args.target, batch=args.batch,
                        quick=args.quick, paper=not args.no_paper)
    print(format_table(results))
    atomic_write_text(args.output, json_text(results, what=str(args.output)))
    print(f"\nwrote {args.output}")
    return 0


def add_command(subparsers: Any) -> None:
    """Register ``uvms bench``."""
    parser = subparsers.add_parser(
        "bench", help="run the benchmarks (ratios to Pinocchio, MuJoCo, Kane)",
        description="Time the dynamics (forward and inverse dynamics, mass matrix, batch "
                    "rollouts) against plain Pinocchio, MuJoCo and the Kane path, print the "
                    "table of ratios and write it as JSON. Timings depend on the machine. "
                    "No --lock: it times the bundled models, with their default locks.",
        epilog="example: uvms bench --quick --no-paper -o bench.json")
    add_arguments(parser)
    parser.set_defaults(handler=run_from_args)
