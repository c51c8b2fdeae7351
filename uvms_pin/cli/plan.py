"""``uvms plan``: a reach planned with Crocoddyl, closed by MPC (:mod:`uvms_pin.studies.plan`)."""

from __future__ import annotations

import argparse
from typing import Any

import uvms_pin.studies.plan as study
from uvms_pin._text import printable
from uvms_pin.cli.args import (
    UsageError,
    count,
    current_component,
    finite_float,
    float_range,
    output_folder,
    positive_float,
)
from uvms_pin.cli.description import (
    add_lock_argument,
    add_model_source_arguments,
    locked_joints_argument,
)
from uvms_pin.studies.locks import locked_list
from uvms_pin.studies.plan.config import INTEGRATORS, MODEL, QUICK, PlanConfig, PlanError

__all__ = ["add_arguments", "add_command", "config_from_args", "run_from_args"]


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """The study's options."""
    d = PlanConfig()
    parser.add_argument("--out", type=output_folder(), default="uvms-results/plan",
                        help="results folder (default: %(default)s)")
    add_model_source_arguments(parser, default=MODEL)
    add_lock_argument(parser, note="; a locked joint drops out of the start pose and the "
                                   "plan (summary.json records the locks)")
    parser.add_argument("--current", type=current_component, nargs=3, default=list(d.current),
                        metavar=("X", "Y", "Z"),
                        help="current in the world frame [m/s] (default: "
                             f"{' '.join(map(str, d.current))}, 0.3 m/s from ahead)")
    parser.add_argument("--horizon", type=positive_float, default=d.horizon,
                        help="planned duration [s] (default: %(default)s)")
    parser.add_argument("--knots", type=count(1, 10_000), default=d.knots,
                        help="intervals of the plan, 1 to 10000 (default: %(default)s)")
    parser.add_argument("--target-offset", type=finite_float, nargs=3,
                        default=list(d.target_offset), metavar=("DX", "DY", "DZ"),
                        help="target minus the jaw tip's start, world frame [m] (default: "
                             f"{' '.join(map(str, d.target_offset))})")
    parser.add_argument("--max-iterations", type=count(1, 10_000), default=d.max_iterations,
                        help="FDDP iterations of the plan, at most, 1 to 10000 "
                             "(default: %(default)s)")
    parser.add_argument("--sim-dt", type=positive_float, default=d.sim_dt,
                        help="simulator RKMK4 step [s] (default: %(default)s)")
    parser.add_argument("--mpc-rate", type=float_range(0.0, 1e4, lo_open=True),
                        default=d.mpc_rate, help="MPC rate [Hz] (default: %(default)s)")
    parser.add_argument("--mpc-horizon", type=positive_float, default=d.mpc_horizon,
                        help="MPC horizon [s] (default: %(default)s)")
    parser.add_argument("--mpc-iterations", type=count(1, 1000), default=d.mpc_iterations,
                        help="FDDP iterations per MPC step, 1 to 1000 (default: %(default)s)")
    parser.add_argument("--integrator", choices=INTEGRATORS, default=d.integrator,
                        help="Crocoddyl integrator of the knots: rk4, or euler (a quarter "
                             "of the evaluations; for comparison) (default: %(default)s)")
    parser.add_argument("--no-observer", action="store_true",
                        help="MPC without the disturbance observer of the unknown current "
                             "(default: with it)")
    parser.add_argument("--no-mpc", action="store_true",
                        help="plan and replay only (no closed-loop runs; default: run them)")
    parser.add_argument("--no-html", action="store_true",
                        help="do not write the HTML animation (default: write plan.html)")
    parser.add_argument("--quick", action="store_true",
                        help="a smoke run in seconds: horizon 1.5 s, 30 knots, a 0.2 m "
                             "reach, 0.2 s MPC horizon, 1 iteration per MPC step; the "
                             "report says so (default: off)")
    parser.add_argument("--quiet", action="store_true", help="no progress lines (default: off)")


def config_from_args(args: argparse.Namespace) -> PlanConfig:
    """The PlanConfig of parsed options (``--quick`` overrides the values it names)."""
    values: dict[str, Any] = {
        "current": tuple(args.current), "horizon": args.horizon, "knots": args.knots,
        "target_offset": tuple(args.target_offset), "max_iterations": args.max_iterations,
        "sim_dt": args.sim_dt, "mpc_rate": args.mpc_rate, "mpc_horizon": args.mpc_horizon,
        "mpc_iterations": args.mpc_iterations, "integrator": args.integrator,
        "mpc_observer": not args.no_observer,
        "model": str(args.model), "xacro_args": tuple(args.xacro_arg),
        "trust_xacro": args.trust_xacro,
        "package_paths": tuple((k, str(v)) for k, v in args.package_path),
        "locked_joints": locked_joints_argument(args),
    }
    if args.quick:
        values.update(QUICK)
    try:
        return PlanConfig(**values)
    except PlanError as exc:  # options that do not fit together: a usage error
        raise UsageError(str(exc)) from exc


def run_from_args(args: argparse.Namespace) -> int:
    """Run the study as the command line asked."""
    from uvms_pin.studies.plan.run import run_plan

    config = config_from_args(args)
    summary = run_plan(config, args.out, mpc=not args.no_mpc, html=not args.no_html,
                       quick=args.quick, progress=not args.quiet)
    print(f"uvms plan: wrote {args.out.resolve()} in {summary['wall_s']:.0f} s")
    for name in sorted(set(summary["files"].values())):
        print(f"  {args.out / name}")
    plan = summary["plan"]
    print(f"  plan: {plan['iterations']} FDDP iterations ({plan['iteration_ms']:.1f} ms each), "
          f"final tip error {1e3 * plan['final_tip_error_m']:.2f} mm, vehicle within "
          f"{1e3 * plan['max_station_error_m']:.1f} mm; open-loop replay tip error "
          f"{1e3 * summary['replay']['tip_error_max_m']:.2f} mm")
    if summary["locked_joints"]:
        print("  locked joints: " + locked_list(summary["locked_joints"], printable))
    return 0


def add_command(subparsers: Any) -> None:
    """Register ``uvms plan`` on the ``uvms`` command line."""
    parser = subparsers.add_parser(
        "plan", help="plan a reach with Crocoddyl (FDDP), replay it, close it by MPC",
        description=study.__doc__.split("\n\n")[0] if study.__doc__ else None,
        epilog="example: uvms plan --out results/plan")
    add_arguments(parser)
    parser.set_defaults(handler=run_from_args)
