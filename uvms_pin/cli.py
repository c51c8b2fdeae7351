"""Command line: ``uvms info``, ``uvms urdf``, and the commands of later modules.

Every command reports bad input as one line ``uvms: error: ...`` and exit status 2,
never a traceback.
"""

from __future__ import annotations

import argparse
import math
import sys
import warnings
from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING

from hydrodynamics import HydrodynamicsError
from uvms_pin.cli_fluid import add_fluid_arguments, fluid_from_arguments
from uvms_pin.errors import UVMSError
from uvms_pin.urdf.cli_args import add_description_arguments

if TYPE_CHECKING:
    from uvms_pin.system import UVMS

__all__ = ["main", "build_parser"]

Handler = Callable[[argparse.Namespace], int]


def _format_range(lo: float, hi: float, kind: str) -> str:
    if not (math.isfinite(lo) and math.isfinite(hi)):
        return "unbounded"
    if kind == "prismatic":
        return f"[{lo:+.3f}, {hi:+.3f}] m (span {hi - lo:.3f} m)"
    lo_deg, hi_deg = math.degrees(lo), math.degrees(hi)
    return f"[{lo_deg:+.1f}, {hi_deg:+.1f}] deg (span {hi_deg - lo_deg:.1f} deg)"


def cmd_info(args: argparse.Namespace) -> int:
    """Print the model summary."""
    from uvms_pin.system import UVMS
    from uvms_pin.urdf.cli_args import description_kwargs

    choice = fluid_from_arguments(args, args.urdf)
    uvms = UVMS.from_urdf(args.urdf, fluid=choice.fluid,
                          locked_joints=() if args.keep_claw else None,
                          **description_kwargs(args))
    rho = uvms.fluid.rho
    desc = uvms.description
    print(f"model      {desc.robot_name}  ({uvms.path})")
    print(f"nq = {uvms.nq}, nv = {uvms.nv}   (q = [p_W(3), quat xyzw(4), joints]; "
          f"v = [u v w p q r, joint rates])")
    if uvms.locked_joints:
        locked = ", ".join(f"{k} at {v:g}" for k, v in uvms.locked_joints.items())
        print(f"locked     {locked}")
    print(f"fluid      rho = {rho:g} kg/m^3 ({choice.rho_source}), g = {uvms.fluid.g:g} m/s^2 "
          f"({choice.g_source}), current = {uvms.fluid.current.tolist()} m/s "
          f"({choice.current_source})")
    print("\njoints")
    print(f"  {'name':<18}{'type':<12}{'range':<44}")
    for name in uvms.joint_names:
        j = desc.joints[name]
        print(f"  {name:<18}{j.type:<12}{_format_range(j.lower, j.upper, j.type):<44}")
    print("\nbodies")
    print(f"  {'link':<16}{'joint':<18}{'shape':<28}{'mass kg':>10}{'volume m^3':>13}"
          f"{'displaced kg':>14}{'C_D':>7}")
    for row in uvms.bodies:
        cds = sorted(set(row.hydro.drag_coefficients))
        cd = "/".join(f"{c:g}" for c in cds) if cds else "-"
        print(f"  {row.name:<16}{row.joint_name:<18}{row.shape_summary:<28}{row.mass:>10.4g}"
              f"{row.volume:>13.4e}{rho * row.volume:>14.4g}{cd:>7}")
    print("\nrigid bodies as simulated (Pinocchio, fixed and locked links lumped; checked "
          "against the file)")
    print(f"  {'joint':<18}{'mass kg':>10}  {'center of mass in the joint frame m':<36}")
    for jid in range(1, uvms.model.njoints):
        inertia = uvms.model.inertias[jid]
        com = " ".join(f"{x:+.4g}" for x in inertia.lever)
        print(f"  {uvms.model.names[jid]:<18}{inertia.mass:>10.4g}  {com:<36}")
    print("\nhydrodynamic parameters from")
    for block in desc.hydro_parameters.blocks:
        print(f"  plugin block read: {block}")
    _print_parameter_sources(uvms)
    inferred = [(row.name, placed.shape) for row in uvms.bodies for placed in row.hydro.shapes
                if placed.shape.kind == "mesh"]
    if inferred:
        print("\ninferred from collision meshes (docs/urdf.md)")
        for link, shape in inferred:
            for quantity, source in shape.sources:  # type: ignore[attr-defined]
                print(f"  {link:<16}{quantity:<20}{source}")
    total_v = uvms.total_volume
    net = rho * total_v - uvms.total_mass
    print(f"\ntotal      mass {uvms.total_mass:.4g} kg, volume {total_v:.4e} m^3, "
          f"displaced {rho * total_v:.4g} kg, net buoyancy {net:+.4g} kg")
    root = uvms.bodies.rows[0] if len(uvms.bodies) else None
    if root is not None and root.name == desc.root_link and total_v > root.volume:
        ratio = (total_v - root.volume) / root.volume
        print(f"volume ratio V_manipulator / V_vehicle = {100 * ratio:.3f} %")
    return 0


def _print_parameter_sources(uvms: UVMS) -> None:
    """The table of where each body's hydrodynamic parameters came from."""
    params = uvms.description.hydro_parameters
    header = ("link", "volume", "center of buoyancy", "added mass", "damping", "C_D")
    rows, hints = [], {}
    for row in uvms.bodies:
        entry = params.links.get(row.name)
        if entry is None:
            continue
        src = entry.parameter_sources(has_shapes=bool(row.hydro.shapes))
        rows.append((row.name, src["volume"], src["center_of_buoyancy"], src["added_mass"],
                     src["damping"], src["drag_coefficient"]))
        hints[row.name] = entry.hints
    widths = [max(len(r[i]) for r in [header, *rows]) + 2 for i in range(len(header))]
    for r in [header, *rows]:
        print("  " + "".join(f"{cell:<{w}}" for cell, w in zip(r, widths)).rstrip())
        for hint in hints.get(r[0], {}).values():
            print(f"  {'':<{widths[0]}}read, no effect: {hint}")


def cmd_urdf(args: argparse.Namespace) -> int:
    """Write a URDF from a preset."""
    from uvms_pin.description import get_preset, preset_to_urdf, write_urdf

    preset = get_preset(args.preset)
    if args.output in (None, "-"):
        sys.stdout.write(preset_to_urdf(preset))
    else:
        path = write_urdf(preset, args.output)
        print(f"wrote {path} (preset '{preset.name}')", file=sys.stderr)
    return 0


def cmd_simulate(args: argparse.Namespace) -> int:
    """Run one simulation and save its trajectory."""
    import numpy as np

    from uvms_pin.dynamics.options import HydroOptions
    from uvms_pin.sim import QuinticWaypoints, SimulationInterrupted, simulate
    from uvms_pin.system import UVMS

    hydro = HydroOptions(cuboid_drag=args.drag_method, drag_order=args.drag_order,
                         exact_line_drag=not args.gauss_lines)
    from uvms_pin.urdf.cli_args import description_kwargs

    uvms = UVMS.from_urdf(args.urdf, fluid=fluid_from_arguments(args, args.urdf).fluid,
                          hydro=hydro, **description_kwargs(args))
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
                              output_dt=args.output_dt, progress=not args.quiet)
    except SimulationInterrupted as exc:
        if exc.trajectory is not None:
            exc.trajectory.save(args.output)
            print(f"uvms simulate: interrupted at t = {exc.time:.3g} s; saved what was "
                  f"computed to {args.output}", file=sys.stderr)
        return 130
    path = trajectory.save(args.output)
    print(f"wrote {path} ({len(trajectory)} samples, {trajectory.duration:g} s)")
    if args.html:
        from uvms_pin.viz import export_html

        html = export_html(uvms, trajectory, args.html)
        print(f"wrote {html}")
    return 0


def _add_simulate(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("simulate", help="run one simulation and save the trajectory (.npz)")
    p.add_argument("urdf", nargs="?", default=None, help="URDF file (default: bundled model)")
    p.add_argument("--duration", type=float, default=10.0, help="simulated time [s]")
    p.add_argument("--motion", choices=("none", "sweep"), default="sweep",
                   help="prescribed arm motion: none (arm joints free, zero torque) or sweep "
                        "(back and forth through the joint ranges); default sweep")
    p.add_argument("--motion-fraction", type=float, default=1.0,
                   help="sweep excursion as a fraction of each half-range")
    p.add_argument("--motion-start", type=float, default=1.0, help="sweep start time [s]")
    p.add_argument("--move-time", type=float, default=2.5, help="sweep segment duration [s]")
    p.add_argument("--repeats", type=int, default=1, help="sweep cycles")
    p.add_argument("--current", type=float, nargs=3, default=None,
                   metavar=("X", "Y", "Z"),
                   help="current in the world frame [m/s] (default: the URDF's "
                        "<default_current>, else none)")
    add_fluid_arguments(p)
    p.add_argument("--thrust", type=float, nargs=6, default=[0.0] * 6,
                   metavar=("FX", "FY", "FZ", "MX", "MY", "MZ"),
                   help="constant thruster resultant in the vehicle frame [N, N m]")
    p.add_argument("--method", choices=("rk4", "adaptive"), default="rk4")
    p.add_argument("--dt", type=float, default=0.01, help="step [s] (adaptive: largest step)")
    p.add_argument("--output-dt", type=float, default=0.02, help="sampling interval [s]")
    p.add_argument("--drag-method", choices=("two_axis", "face_integral"), default="two_axis")
    p.add_argument("--drag-order", type=int, default=8)
    p.add_argument("--gauss-lines", action="store_true",
                   help="two-axis cuboid lines by Gauss-Legendre strips, not in closed form")
    p.add_argument("-o", "--output", default="trajectory.npz", help="trajectory file (.npz)")
    p.add_argument("--html", default=None, help="also write an HTML animation here")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    add_description_arguments(p)
    p.set_defaults(handler=cmd_simulate)


def cmd_mount(args: argparse.Namespace) -> int:
    """Write the URDF of an arm mounted on a vehicle."""
    from pathlib import Path

    from uvms_pin._files import atomic_write_text
    from uvms_pin.description import mount

    out = None if args.output in (None, "-") else Path(args.output)
    text = mount(args.arm, on=args.on, at=args.at,
                 parent_link=args.parent_link, output_dir=out.parent if out else None)
    if out is None:
        sys.stdout.write(text)
    else:
        atomic_write_text(out, text)
        print(f"wrote {out} ({args.arm} on {args.on})", file=sys.stderr)
    return 0


def _pose(text: str) -> tuple[float, ...]:
    try:
        values = tuple(float(x) for x in text.replace(",", " ").split())
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected 6 numbers 'x y z roll pitch yaw', "
                                         f"got {text!r}") from None
    if len(values) != 6 or not all(math.isfinite(v) for v in values):
        raise argparse.ArgumentTypeError(f"expected 6 finite numbers 'x y z roll pitch yaw', "
                                         f"got {text!r}")
    return values


def _add_mount(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("mount", help="write the URDF of an arm mounted on a vehicle")
    p.add_argument("arm", help="the arm's URDF file")
    p.add_argument("--on", default="paper",
                   help="vehicle URDF file, or 'paper' for the bundled paper vehicle")
    p.add_argument("--at", type=_pose, default=(0.0,) * 6, metavar='"X Y Z ROLL PITCH YAW"',
                   help="pose of the arm's base in the vehicle link [m, rad]")
    p.add_argument("--parent-link", default=None, help="vehicle link (default: its root)")
    p.add_argument("-o", "--output", default=None, help="output URDF (default: stdout)")
    p.set_defaults(handler=cmd_mount)


def _registered_commands() -> list[Callable[[argparse._SubParsersAction], None]]:
    """Commands defined next to the code they run (imported when the parser is built)."""
    from uvms_benchmarks.suite import add_bench_command
    from uvms_pin.actuation.cli import add_actuation_command
    from uvms_pin.kane.check import add_check_command
    from uvms_pin.viz.cli import add_export_html_command
    from uvms_sims.volume_ratio import add_paper_command

    commands: list[Callable[[argparse._SubParsersAction], None]] = [
        _add_simulate,
        _add_mount,
        add_paper_command,
        add_check_command,
        add_export_html_command,
        add_actuation_command,
        add_bench_command,
    ]
    return commands


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of ``uvms``."""
    parser = argparse.ArgumentParser(
        prog="uvms",
        description="Dynamics of an underwater vehicle-manipulator system (uvms-pin).",
    )
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")

    p = sub.add_parser("info", help="print the model summary of a URDF (default: bundled UVMS)")
    p.add_argument("urdf", nargs="?", default=None, help="URDF file (default: bundled model)")
    p.add_argument("--keep-claw", action="store_true", help="do not lock the claw joint")
    add_fluid_arguments(p)
    add_description_arguments(p)
    p.set_defaults(handler=cmd_info)

    p = sub.add_parser("urdf", help="write the URDF of a preset")
    p.add_argument("--preset", default="paper", help="preset name (default: paper)")
    p.add_argument("-o", "--output", default=None, help="output file (default: stdout)")
    p.set_defaults(handler=cmd_urdf)

    for add in _registered_commands():
        add(sub)
    return parser


def _show_warning(message: Warning | str, category: type[Warning], filename: str, lineno: int,
                  file: object = None, line: str | None = None) -> None:
    """Print a warning as one line ``uvms: warning: ...`` (no source line)."""
    print(f"uvms: warning: {message}", file=sys.stderr)


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``uvms`` console script."""
    parser = build_parser()
    args = parser.parse_args(argv)
    handler: Handler = args.handler
    try:
        with warnings.catch_warnings():
            warnings.showwarning = _show_warning
            return handler(args)
    except (UVMSError, HydrodynamicsError) as exc:
        print(f"uvms: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("uvms: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:  # e.g. `uvms info | head`
        import os

        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
