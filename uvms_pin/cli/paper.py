"""``uvms paper``: the paper's volume-ratio study (:mod:`uvms_pin.studies.volume_ratio`)."""

from __future__ import annotations

import argparse
from dataclasses import replace
from typing import Any

import uvms_pin.studies.volume_ratio as study
from uvms_pin.cli.args import (
    count,
    finite_float,
    float_range,
    nonnegative_float,
    output_folder,
    positive_float,
    scheduler_address,
)
from uvms_pin.cli.fluid import add_fluid_arguments
from uvms_pin.fluid_choice import FRESH_WATER_DENSITY
from uvms_pin.studies.volume_ratio.config import VARIANTS, StudyConfig

__all__ = ["add_arguments", "add_command", "config_from_args", "run_from_args"]

NO_LOCK = (" No --lock: the study builds its models from the paper's presets, with the "
           "default locks (the claw: the paper's 10 DOF).")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """The study's options (each assumption, with the paper's value where it has one)."""
    d = StudyConfig()
    parser.add_argument("--out", type=output_folder("cases"), default="uvms-results/paper",
                        help="results folder (default: %(default)s)")
    parser.add_argument("--variants", nargs="+", choices=VARIANTS, default=list(VARIANTS),
                        help="variants to run, trimmed and/or literal; the first is the "
                             f"primary (default: {' '.join(VARIANTS)})")
    parser.add_argument("--bg", type=nonnegative_float, default=d.bg,
                        help="trimmed: BG at nominal size [m] (default: %(default)s)")
    parser.add_argument("--duration", type=positive_float, default=d.duration,
                        help="horizon [s] (default: %(default)s)")
    parser.add_argument("--dt", type=positive_float, default=d.dt,
                        help="RK4 step [s] (default: %(default)s)")
    parser.add_argument("--motion-fraction", type=float_range(0.0, 1.0, lo_open=True),
                        default=d.motion_fraction,
                        help="joint excursion as a fraction of each half-range, in (0, 1] [-] "
                             "(default: %(default)s)")
    parser.add_argument("--move-time", type=positive_float, default=d.move_time,
                        help="duration of each quintic segment [s] (default: %(default)s)")
    parser.add_argument("--repeats", type=count(1, 10_000), default=d.repeats,
                        help="back-and-forth cycles, 1 to 10000 (default: %(default)s)")
    parser.add_argument("--drag-method", choices=("two_axis", "face_integral"),
                        default=d.cuboid_drag,
                        help="vehicle drag: two_axis (the paper's strip scheme, eq. "
                             "40.5-40.7) or face_integral (exact integral over the faces) "
                             "(default: %(default)s)")
    parser.add_argument("--drag-order", type=count(1, 64), default=d.drag_order,
                        help="Gauss-Legendre points per strip, 1 to 64 (default: %(default)s)")
    parser.add_argument("--gauss-lines", action="store_true",
                        help="two-axis vehicle lines by Gauss-Legendre strips, not in closed form")
    parser.add_argument("--vehicle-cd", type=nonnegative_float,
                        default=d.vehicle_drag_coefficient,
                        help="vehicle drag coefficient C_D [-] (not in the paper; default: "
                             "%(default)s)")
    parser.add_argument("--link-cd", type=nonnegative_float, default=d.link_drag_coefficient,
                        help="link cross-flow drag coefficient C_D [-] (not in the paper; "
                             "default: %(default)s)")
    parser.add_argument("--mount-point", type=finite_float, nargs=3, default=list(d.mount_point),
                        metavar=("X", "Y", "Z"),
                        help="arm mount point d in {0} [m] (not in the paper; default: "
                             f"{' '.join(map(str, d.mount_point))})")
    parser.add_argument("--vehicle-mass", type=positive_float, default=d.vehicle_mass,
                        help="literal: vehicle mass [kg] (default: %(default)s, Table 40.2)")
    parser.add_argument("--threshold", type=float_range(0.0, 180.0, lo_open=True),
                        default=d.threshold_deg,
                        help="capsize tilt [deg] (default: %(default)s, the paper's)")
    parser.add_argument("--tolerance", type=float_range(0.0, 1.0, lo_open=True),
                        default=d.tolerance,
                        help="relative width of the critical-ratio bracket [-] "
                             "(default: %(default)s)")
    parser.add_argument("--no-critical", action="store_true", help="skip the critical search")
    parser.add_argument("--sensitivity", action=argparse.BooleanOptionalAction, default=True,
                        help="sweep the unstated assumptions and search the values that give "
                             "the paper's 2.5 %% (uvms_pin/studies/sensitivity; default: "
                             "%(default)s)")
    parser.add_argument("--sensitivity-tolerance", type=float_range(0.0, 1.0, lo_open=True),
                        default=0.05,
                        help="relative bracket width of each sensitivity search [-] "
                             "(default: %(default)s)")
    parser.add_argument("--no-html", action="store_true",
                        help="do not write the HTML animation of the nominal case")
    parser.add_argument("--workers", type=count(1, 1024), default=None,
                        help="local worker processes, 1 to 1024 (default: CPU count; "
                             "1: serial)")
    parser.add_argument("--dask", metavar="SCHEDULER_ADDRESS", type=scheduler_address,
                        default=None,
                        help="run the cases on a Dask cluster ('local' for a LocalCluster; "
                             "default: local processes)")
    parser.add_argument("--quiet", action="store_true", help="no progress bars")
    add_fluid_arguments(parser)


def config_from_args(args: argparse.Namespace, variant: str) -> StudyConfig:
    """The StudyConfig of one variant from parsed options."""
    d = StudyConfig()
    return StudyConfig(
        variant=variant, bg=args.bg, duration=args.duration, dt=args.dt,
        motion_fraction=args.motion_fraction, move_time=args.move_time,
        repeats=args.repeats, cuboid_drag=args.drag_method, drag_order=args.drag_order,
        exact_line_drag=not args.gauss_lines, vehicle_drag_coefficient=args.vehicle_cd,
        link_drag_coefficient=args.link_cd,
        mount_point=tuple(args.mount_point), vehicle_mass=args.vehicle_mass,
        threshold_deg=args.threshold, tolerance=args.tolerance,
        fluid_density=(FRESH_WATER_DENSITY if args.fresh_water else
                       args.rho if args.rho is not None else d.fluid_density),
        gravity=args.g if args.g is not None else d.gravity,
    )


def run_from_args(args: argparse.Namespace) -> int:
    """Run the study as the command line asked (:func:`.volume_ratio.paper.run_paper`)."""
    from uvms_pin.studies.volume_ratio.paper import PaperRun, run_paper

    sensitivity = None
    if args.sensitivity and not args.no_critical and "trimmed" in args.variants:
        sensitivity = replace(config_from_args(args, "trimmed"),
                              tolerance=args.sensitivity_tolerance)
    return run_paper(PaperRun(
        configs=[config_from_args(args, v) for v in dict.fromkeys(args.variants)],
        out=args.out, critical=not args.no_critical, sensitivity=sensitivity,
        html=not args.no_html, workers=args.workers, dask=args.dask, progress=not args.quiet))


def add_command(subparsers: Any) -> None:
    """Register ``uvms paper`` on the ``uvms`` command line."""
    parser = subparsers.add_parser(
        "paper", help="run the paper's volume-ratio study (Fig. 40.6, critical ratio)",
        description=(study.__doc__.split("\n\n")[0] if study.__doc__ else "") + NO_LOCK,
        epilog="example: uvms paper --variants trimmed --duration 10 --out results",
    )
    add_arguments(parser)
    parser.set_defaults(handler=run_from_args)
