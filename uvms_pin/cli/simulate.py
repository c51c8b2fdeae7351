"""``uvms simulate``: one simulation from rest, its trajectory saved (a partial one on failure)."""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path
from typing import TYPE_CHECKING, Any

from uvms_pin.cli.args import (
    UsageError,
    count,
    current_component,
    finite_float,
    fraction,
    nonnegative_float,
    output_file,
    positive_float,
    urdf_file,
)
from uvms_pin.cli.description import add_description_arguments, description_kwargs, model_source
from uvms_pin.cli.exits import EXIT_ERROR, EXIT_INTERRUPTED, one_line, print_traceback
from uvms_pin.cli.fluid import add_fluid_arguments, fluid_from_arguments
from uvms_pin.cli.model import add_model_arguments, load_model, model_from_arguments
from uvms_pin.errors import UVMSError

if TYPE_CHECKING:
    from numpy.typing import NDArray

    from uvms_pin.system import UVMS

__all__ = ["MAX_DRAG_ORDER", "MAX_REPEATS", "MAX_SAMPLES", "MAX_STEPS", "SIMULATE_DT",
           "add_command", "cmd_simulate"]

MAX_STEPS = 10**8
"""Largest number of integration steps ``uvms simulate`` accepts (duration / dt)."""
MAX_SAMPLES = 10**6
"""Largest number of trajectory samples ``uvms simulate`` accepts (duration / output dt)."""
SIMULATE_DT = 0.005
"""Default ``--dt`` [s] of ``uvms simulate``: :data:`uvms_pin.sim.defaults.DT` (a test
holds them equal; the CLI does not import the simulation package to build its parser)."""
MAX_REPEATS = 10_000
"""Largest ``--repeats`` of the sweep motion."""
MAX_DRAG_ORDER = 64
"""Largest ``--drag-order`` (Gauss-Legendre points per strip direction)."""


def _check_run_size(args: argparse.Namespace) -> None:
    """Refuse a ``uvms simulate`` run of more than MAX_STEPS steps or MAX_SAMPLES samples."""
    steps = math.ceil(args.duration / args.dt - 1e-9)
    if steps > MAX_STEPS:
        raise UsageError(f"argument --dt: --duration {args.duration:g} s at --dt {args.dt:g} s "
                         f"is {steps:.3g} steps, above the limit of {MAX_STEPS:.0e}; use a "
                         f"larger --dt or a shorter --duration")
    samples = math.ceil(args.duration / max(args.dt, args.output_dt) - 1e-9)
    if samples > MAX_SAMPLES:
        raise UsageError(f"argument --output-dt: --duration {args.duration:g} s sampled every "
                         f"{args.output_dt:g} s is {samples:.3g} samples, above the limit of "
                         f"{MAX_SAMPLES:.0e}; use a larger --output-dt or a shorter --duration")


def _save_partial(trajectory: object, path: Path) -> str:
    """Save what a failed or interrupted run computed; say where (or why not)."""
    if trajectory is None or not len(trajectory):  # type: ignore[arg-type]
        return "nothing was computed, nothing saved"
    try:
        saved = trajectory.save(path)  # type: ignore[attr-defined]
    except UVMSError as exc:
        return f"the partial trajectory could not be saved: {exc}"
    return f"saved the {len(trajectory)} samples computed to {saved}"  # type: ignore[arg-type]


def cmd_simulate(args: argparse.Namespace) -> int:
    """Run one simulation and save its trajectory (a partial one when it fails)."""
    import numpy as np

    from uvms_pin.dynamics.options import HydroOptions
    from uvms_pin.errors import SimulationError
    from uvms_pin.sim import QuinticWaypoints, SimulationInterrupted, simulate

    if args.dt is None:
        args.dt = SIMULATE_DT
    _check_run_size(args)

    hydro = HydroOptions(cuboid_drag=args.drag_method, drag_order=args.drag_order,
                         exact_line_drag=not args.gauss_lines)
    args.urdf = model_source(args)
    fluid = fluid_from_arguments(args).fluid
    uvms = load_model(model_from_arguments(args, fluid), fluid=fluid, hydro=hydro,
                       **description_kwargs(args))
    fin_angles = _fin_angles(args.fin_angles, uvms)
    q0 = uvms.neutral()
    motion = None
    if args.motion == "sweep":
        lower, upper = uvms.joint_lower_limits, uvms.joint_upper_limits
        finite = np.isfinite(lower) & np.isfinite(upper)
        center = np.where(finite, 0.5 * (lower + upper), 0.0)
        half = np.where(finite, 0.5 * (upper - lower), np.pi)
        motion = QuinticWaypoints.back_and_forth(
            args.motion_fraction * half, center=center, start=args.motion_start,
            move_time=args.move_time, repeats=args.repeats)
        q0[7:] = motion.positions(0.0)
    try:
        trajectory = simulate(uvms, q0, None, args.duration, motion=motion,
                              thrust=np.array(args.thrust), method=args.method, dt=args.dt,
                              output_dt=args.output_dt, progress=not args.quiet,
                              fin_angles=fin_angles)
    except SimulationInterrupted as exc:
        print(f"uvms simulate: interrupted at t = {exc.time:.3g} s; "
              f"{_save_partial(exc.trajectory, args.output)}", file=sys.stderr)
        return EXIT_INTERRUPTED
    except SimulationError as exc:
        print(f"uvms simulate: error: {one_line(exc)}; "
              f"{_save_partial(exc.trajectory, args.output)}", file=sys.stderr)
        print_traceback(getattr(args, "debug", False))
        return EXIT_ERROR
    path = trajectory.save(args.output)
    print(f"wrote {path} ({len(trajectory)} samples, {trajectory.duration:g} s)")
    if args.html:
        from uvms_pin.viz import export_html

        html = export_html(uvms, trajectory, args.html)
        print(f"wrote {html}")
    return 0


def _fin_angles(angles: list[float] | None, uvms: UVMS) -> NDArray[Any] | None:
    """``--fin-angles`` as an array, checked against the model's fins before the run.

    Raises:
        UsageError: for angles given to a model without fins, or a count that is not
            the model's number of fins.
    """
    import numpy as np

    if angles is None:
        return None
    name, n = uvms.description.robot_name, len(uvms.fins)
    if n == 0:
        raise UsageError(f"argument --fin-angles: model '{name}' has no fins")
    if len(angles) != n:
        raise UsageError(f"argument --fin-angles: model '{name}' has {n} fin"
                         f"{'s' if n != 1 else ''}, got {len(angles)} angle"
                         f"{'s' if len(angles) != 1 else ''}")
    return np.array(angles)


def add_command(sub: argparse._SubParsersAction) -> None:
    """Register ``uvms simulate``."""
    p = sub.add_parser(
        "simulate", help="run one simulation and save the trajectory (default ./trajectory.npz)",
        description="Simulate the UVMS from rest (the arm sweeping its joint ranges by "
                    "default, constant thrust) and save the trajectory to -o (default "
                    "./trajectory.npz in the current folder), optionally as HTML too. Without "
                    "--trim the bundled model is the literal Table 40.2 vehicle, which is "
                    "about 110 kg buoyant and rises.",
        epilog="example: uvms simulate --trim --duration 20 -o run.npz --html run.html")
    p.add_argument("urdf", nargs="?", type=urdf_file, default=None,
                   help="URDF file or bundled model name, as --model (default: bundled model)")
    add_model_arguments(p)
    p.add_argument("--duration", type=positive_float, default=10.0,
                   help="simulated time [s] (default: %(default)s)")
    p.add_argument("--motion", choices=("none", "sweep"), default="sweep",
                   help="prescribed arm motion: none (arm joints free, zero torque) or sweep "
                        "(back and forth through the joint ranges) (default: %(default)s)")
    p.add_argument("--motion-fraction", type=fraction, default=1.0,
                   help="sweep excursion as a fraction of each half-range, in [0, 1] [-] "
                        "(default: %(default)s)")
    p.add_argument("--motion-start", type=nonnegative_float, default=1.0,
                   help="sweep start time [s] (default: %(default)s)")
    p.add_argument("--move-time", type=positive_float, default=2.5,
                   help="sweep segment duration [s] (default: %(default)s)")
    p.add_argument("--repeats", type=count(1, MAX_REPEATS), default=1,
                   help=f"sweep cycles, 1 to {MAX_REPEATS} (default: %(default)s)")
    p.add_argument("--current", type=current_component, nargs=3, default=None,
                   metavar=("X", "Y", "Z"),
                   help="current in the world frame [m/s] (default: the URDF's "
                        "<default_current>, else none)")
    add_fluid_arguments(p)
    no_thrust = [0.0] * 6
    p.add_argument("--thrust", type=finite_float, nargs=6, default=no_thrust,
                   metavar=("FX", "FY", "FZ", "MX", "MY", "MZ"),
                   help="constant thruster resultant in the vehicle frame [N, N m] "
                        f"(default: {' '.join(map(str, no_thrust))})")
    p.add_argument("--fin-angles", type=finite_float, nargs="+", default=None, metavar="RAD",
                   help="constant fin angles [rad], one per fin in fin_id order, of a model "
                        "with UUV Simulator fin plugins (uvms info lists them); their lift and "
                        "drag act at every step (default: 0 for every fin)")
    p.add_argument("--method", choices=("rk4", "adaptive"), default="rk4",
                   help="integrator: rk4 (fixed step --dt) or adaptive (error-controlled, "
                        "steps up to --dt) (default: %(default)s)")
    p.add_argument("--dt", type=positive_float, default=None,
                   help=f"step [s] (adaptive: largest step) (default: {SIMULATE_DT:g}, as "
                        "simulate() and the Simulator; joint limits stop the joints, as "
                        "there: uvms_pin.sim.defaults)")
    p.add_argument("--output-dt", type=positive_float, default=0.02,
                   help="sampling interval of the saved trajectory [s] (default: %(default)s)")
    p.add_argument("--drag-method", choices=("two_axis", "face_integral"), default="two_axis",
                   help="vehicle drag: two_axis (the paper's strip scheme, eq. 40.5-40.7) or "
                        "face_integral (exact integral over the faces) (default: %(default)s)")
    p.add_argument("--drag-order", type=count(1, MAX_DRAG_ORDER), default=8,
                   help=f"Gauss-Legendre points per strip, 1 to {MAX_DRAG_ORDER} "
                        f"(default: %(default)s)")
    p.add_argument("--gauss-lines", action="store_true",
                   help="two-axis cuboid lines by Gauss-Legendre strips, not in closed form")
    p.add_argument("-o", "--output", type=output_file, default="trajectory.npz",
                   help="trajectory file (.npz) (default: ./%(default)s)")
    p.add_argument("--html", type=output_file, default=None,
                   help="also write an HTML animation here (default: none)")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    add_description_arguments(p)
    p.set_defaults(handler=cmd_simulate)
