"""Command line: ``uvms info``, ``uvms urdf``, and the commands of later modules.

Every command answers with one line, never a traceback (``uvms --debug COMMAND ...``
prints the traceback too). ``uvms --version`` prints the installed distribution's
version. Every command that reads a model takes ``--model NAME|PATH`` (a bundled model,
``uvms info --list``, or a file) with ``--package-path NAME=DIR`` and ``--arg
NAME:=VALUE`` (:mod:`uvms_pin.cli_description`). Exit status:

* 0 (:data:`EXIT_OK`): done (``uvms check``: 1 when a difference exceeds the tolerance);
* 1 (:data:`EXIT_ERROR`): a project error while the command ran (:class:`UVMSError`,
  :class:`HydrodynamicsError`: a file's content, a diverging simulation), one line
  ``uvms <command>: error: <file, link or value>: <what is wrong>``;
* 2 (:data:`EXIT_USAGE`): a usage error: an argument argparse refuses (the typed
  arguments of :mod:`uvms_pin.cli_args` are checked when parsed, before any work
  starts) or values that do not fit together (:class:`UsageError`), one line of the
  same form;
* 3 (:data:`EXIT_INTERNAL`): an internal error (any other exception: a bug). One line
  names it and the file where the full traceback was written (a new file
  ``$TMPDIR/uvms-crash-<random>.txt``, mode 0600);
* 130 (:data:`EXIT_INTERRUPTED`): interrupted (Ctrl-C), one line.
"""

from __future__ import annotations

import argparse
import math
import os
import sys
import warnings
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, NoReturn

from hydrodynamics import HydrodynamicsError
from uvms_pin._text import printable
from uvms_pin.cli_args import (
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
from uvms_pin.cli_description import add_description_arguments
from uvms_pin.cli_exit import (
    VersionAction,
    WarningDisplay,
    one_line,
    print_traceback,
    write_crash_file,
)
from uvms_pin.cli_fluid import add_fluid_arguments, fluid_from_arguments
from uvms_pin.cli_model import ModelChoice, add_model_arguments, model_from_arguments
from uvms_pin.errors import UVMSError

if TYPE_CHECKING:
    from uvms_pin.system import UVMS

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

EXIT_OK = 0
EXIT_ERROR = 1
"""A project error while the command ran (a file's content, a diverging run)."""
EXIT_USAGE = 2
"""A usage error: an argument argparse refuses, or a :class:`UsageError`."""
EXIT_INTERNAL = 3
"""An exception that is not a project error: a bug (the traceback goes to a file)."""
EXIT_INTERRUPTED = 130
"""Ctrl-C (128 + SIGINT, the shell's convention)."""

Handler = Callable[[argparse.Namespace], int]

_NUMPY_FLOAT_WARNINGS = r"(overflow|invalid value|divide by zero|underflow) encountered"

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


def _format_range(lo: float, hi: float, kind: str) -> str:
    if not (math.isfinite(lo) and math.isfinite(hi)):
        return "unbounded"
    if kind == "prismatic":
        return f"[{lo:+.3f}, {hi:+.3f}] m (span {hi - lo:.3f} m)"
    lo_deg, hi_deg = math.degrees(lo), math.degrees(hi)
    return f"[{lo_deg:+.1f}, {hi_deg:+.1f}] deg (span {hi_deg - lo_deg:.1f} deg)"


def _load_model(model: ModelChoice, **kwargs: object) -> UVMS:
    """The UVMS of a :class:`ModelChoice` (keyword arguments of ``UVMS.from_urdf``)."""
    from uvms_pin.system import UVMS

    if model.urdf_text is not None:  # a preset's text: no xacro to expand
        kwargs = {k: v for k, v in kwargs.items() if k not in ("xacro_args", "trust_xacro")}
        return UVMS.from_urdf_text(model.urdf_text, **kwargs)  # type: ignore[arg-type]
    return UVMS.from_urdf(model.path, **kwargs)  # type: ignore[arg-type]


def _print_table(header: Sequence[str] | None, rows: Sequence[Sequence[str]],
                 right: Sequence[bool] = ()) -> None:
    """Print an indented table: each column as wide as its widest cell, two spaces apart.

    Args:
        header: Column titles, or None for a table without a title row.
        rows: The cells, one sequence per row, as many as ``header``.
        right: Per column, True to align it right (numbers); default left.
    """
    # names read from a file reach the terminal: bidirectional overrides and other
    # control characters are shown escaped (uvms_pin._text.printable)
    lines = ([] if header is None else [tuple(header)]) + [tuple(map(printable, r))
                                                           for r in rows]
    if not lines:
        return
    widths = [max(len(line[i]) for line in lines) for i in range(len(lines[0]))]
    for line in lines:
        cells = [f"{cell:>{w}}" if i < len(right) and right[i] else f"{cell:<{w}}"
                 for i, (cell, w) in enumerate(zip(line, widths))]
        print(("  " + "  ".join(cells)).rstrip())


def cmd_info(args: argparse.Namespace) -> int:
    """Print the model summary."""
    from uvms_pin.cli_description import description_kwargs, model_source

    if args.list:
        return _print_model_list()
    args.urdf = model_source(args)
    command_fluid = fluid_from_arguments(args)
    model = model_from_arguments(args, command_fluid.fluid)
    uvms = _load_model(model, fluid=command_fluid.fluid,
                       locked_joints=() if args.keep_claw else None,
                       **description_kwargs(args))
    rho = uvms.fluid.rho
    desc = uvms.description
    print(printable(f"model      {desc.robot_name}  "
                    f"({uvms.path or 'built from the bundled preset'})"))
    print(f"which      {model.label}")
    print(f"nq = {uvms.nq}, nv = {uvms.nv}   (q = [p_W(3), quat xyzw(4), joints]; "
          f"v = [u v w p q r, joint rates])")
    if uvms.locked_joints:
        locked = ", ".join(f"{k} at {v:g}" for k, v in uvms.locked_joints.items())
        print(f"locked     {locked}")
    source = command_fluid.sources(uvms.fluid_sources)
    print(f"fluid      rho = {rho:g} kg/m^3 ({source['rho']}), g = {uvms.fluid.g:g} m/s^2 "
          f"({source['g']}), current = {uvms.fluid.current.tolist()} m/s "
          f"({source['current']})")
    print("\njoints")
    _print_table(("name", "type", "range"),
                 [(n, desc.joints[n].type, _format_range(desc.joints[n].lower,
                                                          desc.joints[n].upper,
                                                          desc.joints[n].type))
                  for n in uvms.joint_names])
    print("\nbodies")
    rows = []
    for row in uvms.bodies:
        cds = sorted(set(row.hydro.drag_coefficients))
        rows.append((row.name, row.joint_name, row.shape_summary, f"{row.mass:.4g}",
                     f"{row.volume:.4e}", f"{rho * row.volume:.4g}",
                     "/".join(f"{c:g}" for c in cds) if cds else "-"))
    _print_table(("link", "joint", "shape", "mass kg", "volume m^3", "displaced kg", "C_D"),
                 rows, right=(False, False, False, True, True, True, True))
    print("\nrigid bodies as simulated (Pinocchio, fixed and locked links lumped; checked "
          "against the file)")
    inertias = [(uvms.model.names[jid], uvms.model.inertias[jid])
                for jid in range(1, uvms.model.njoints)]
    _print_table(("joint", "mass kg", "center of mass in the joint frame m"),
                 [(name, f"{inertia.mass:.4g}", " ".join(f"{x:+.4g}" for x in inertia.lever))
                  for name, inertia in inertias], right=(False, True, False))
    print("\nhydrodynamic parameters from")
    for block in desc.hydro_parameters.blocks:
        print(f"  plugin block read: {block}")
    _print_parameter_sources(uvms)
    inferred = [(row.name, quantity, source) for row in uvms.bodies
                for placed in row.hydro.shapes if placed.shape.kind == "mesh"
                for quantity, source in placed.shape.sources]  # type: ignore[attr-defined]
    if inferred:
        print("\ninferred from collision meshes (docs/urdf.md)")
        _print_table(None, inferred)
    total_v = uvms.total_volume
    net = rho * total_v - uvms.total_mass
    print(f"\ntotal      mass {uvms.total_mass:.4g} kg, volume {total_v:.4e} m^3, "
          f"displaced {rho * total_v:.4g} kg, net buoyancy {net:+.4g} kg")
    root = uvms.bodies.rows[0] if len(uvms.bodies) else None
    if root is not None and root.name == desc.root_link and total_v > root.volume:
        ratio = (total_v - root.volume) / root.volume
        print(f"volume ratio V_manipulator / V_vehicle = {100 * ratio:.3f} %")
    _print_equilibrium(uvms)
    return 0


def _print_model_list() -> int:
    """``uvms info --list``: one line per bundled model and preset."""
    from uvms_pin.urdf.model_names import CATALOG

    print("bundled models and presets (--model NAME, uvms urdf --preset NAME; '-' and '_' "
          "are alike)")
    _print_table(("name", "what"), [(e.name + "".join(f", {a}" for a in e.aliases), e.summary)
                                    for e in CATALOG])
    return EXIT_OK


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
        rows.append(tuple(map(printable, (row.name, src["volume"], src["center_of_buoyancy"],
                                          src["added_mass"], src["damping"],
                                          src["drag_coefficient"]))))
        hints[rows[-1][0]] = entry.hints
    widths = [max(len(r[i]) for r in [header, *rows]) + 2 for i in range(len(header))]
    for r in [header, *rows]:
        print("  " + "".join(f"{cell:<{w}}" for cell, w in zip(r, widths)).rstrip())
        for hint in hints.get(r[0], {}).values():
            print(f"  {'':<{widths[0]}}read, no effect: {printable(hint)}")


def _print_equilibrium(uvms: object) -> None:
    """The static attitude at the neutral joint positions (:func:`uvms_pin.trim.equilibrium`)."""
    from uvms_pin.trim import TrimError, equilibrium

    try:
        eq = equilibrium(uvms)  # type: ignore[arg-type]
    except TrimError as exc:
        print(f"equilibrium  none: {exc}")
        return
    print(f"equilibrium  (joints at zero) roll {eq.roll_deg:+.2f} deg, pitch "
          f"{eq.pitch_deg:+.2f} deg, net force {eq.net_force:+.3g} N, depth drift "
          f"{eq.depth_drift:+.3g} m/s, |c_B - c_G| = {1000 * eq.righting_arm:.1f} mm")


def cmd_urdf(args: argparse.Namespace) -> int:
    """Write a URDF from a preset."""
    from uvms_pin.description import PresetError, get_preset, preset_to_urdf, write_urdf
    from uvms_pin.urdf.model_names import canonical_model_name

    try:
        preset = get_preset(args.preset)
    except PresetError as exc:  # the value of --preset
        raise UsageError(f"argument --preset: {exc}") from exc
    shown = canonical_model_name(args.preset) or preset.name  # printed in one spelling
    if args.thrusters is not None:
        from uvms_pin._files import atomic_write_text
        from uvms_pin.description.thruster_layouts import add_thrusters, thruster_layout

        text = add_thrusters(preset_to_urdf(preset), thruster_layout(args.thrusters))
        if args.output in (None, "-"):
            sys.stdout.write(text)
        else:
            path = atomic_write_text(Path(args.output), text)
            print(f"wrote {path} (preset '{shown}', thrusters '{args.thrusters}')",
                  file=sys.stderr)
        return 0
    if args.output in (None, "-"):
        sys.stdout.write(preset_to_urdf(preset))
    else:
        path = write_urdf(preset, args.output)
        print(f"wrote {path} (preset '{shown}')", file=sys.stderr)
    return 0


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
    from uvms_pin.cli_description import description_kwargs, model_source

    args.urdf = model_source(args)
    fluid = fluid_from_arguments(args).fluid
    uvms = _load_model(model_from_arguments(args, fluid), fluid=fluid, hydro=hydro,
                       **description_kwargs(args))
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


def _add_simulate(sub: argparse._SubParsersAction) -> None:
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


def _vehicle(text: str) -> Path | str:
    """``--on``: ``paper`` (the bundled vehicle, either case), else as ``--model``."""
    from uvms_pin.description import BUNDLED_VEHICLES

    if text.strip().lower() in BUNDLED_VEHICLES and not Path(text).exists():
        return text.strip().lower()
    return urdf_file(text)


def _add_mount(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "mount", help="write the URDF of an arm mounted on a vehicle",
        description="Write one URDF of an arm mounted on a vehicle with a fixed joint: clashing "
                    "names are renamed, a 'world' root is dropped, mesh paths are rewritten "
                    "for the output's folder (docs/urdf.md).",
        epilog='example: uvms mount ur5.urdf --on paper --at "0.3 0 -0.25 0 0 0" -o uvms.urdf')
    p.add_argument("arm", type=urdf_file, help="the arm's URDF file")
    p.add_argument("--on", type=_vehicle, default="paper", metavar="paper|NAME|PATH",
                   help="vehicle: 'paper' (the bundled paper vehicle's link alone), a "
                        "bundled model name (uvms info --list) or a URDF file "
                        "(default: %(default)s)")
    p.add_argument("--at", type=_pose, default="0 0 0 0 0 0",  # argparse parses it with _pose
                   metavar='"X Y Z ROLL PITCH YAW"',
                   help="pose of the arm's base in the vehicle link [m, rad] "
                        "(default: %(default)s)")
    p.add_argument("--parent-link", default=None, help="vehicle link (default: its root)")
    p.add_argument("-o", "--output", default=None, help="output URDF (default: stdout)")
    p.set_defaults(handler=cmd_mount)


def _registered_commands() -> list[Callable[[argparse._SubParsersAction], None]]:
    """Commands defined next to the code they run (imported when the parser is built)."""
    from uvms_benchmarks.suite import add_bench_command
    from uvms_pin.actuation.cli import add_actuation_command
    from uvms_pin.kane.check import add_check_command
    from uvms_pin.viz.cli import add_export_html_command
    from uvms_sims.plan import add_plan_command
    from uvms_sims.replay import add_replay_command
    from uvms_sims.volume_ratio import add_paper_command

    commands: list[Callable[[argparse._SubParsersAction], None]] = [
        _add_simulate,
        _add_mount,
        add_paper_command,
        add_check_command,
        add_export_html_command,
        add_actuation_command,
        add_bench_command,
        add_replay_command,
        add_plan_command,
    ]
    return commands


class CommandParser(argparse.ArgumentParser):
    """An argument parser whose errors are one line (no usage block) and exit status 2.

    Sub-command parsers inherit the class, so a bad value of ``uvms paper`` prints
    ``uvms paper: error: argument --workers: must be an integer in [1, 1024], got '-3'``.
    """

    def error(self, message: str) -> NoReturn:
        """Print ``<prog>: error: <message>`` on one line and exit with status 2."""
        self.exit(EXIT_USAGE, f"{self.prog}: error: {one_line(message)}\n")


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

    p = sub.add_parser(
        "info", help="print the model summary of a URDF (default: bundled UVMS)",
        description="Print a model's joints, bodies (shapes, masses, volumes, C_D), rigid "
                    "bodies as simulated, where each hydrodynamic parameter came from, and "
                    "the net buoyancy; says which model it is (literal Table 40.2, trimmed, "
                    "or a URDF file).",
        epilog="example: uvms info --trim --fresh-water")
    p.add_argument("urdf", nargs="?", type=urdf_file, default=None,
                   help="URDF file or bundled model name, as --model (default: bundled model)")
    add_model_arguments(p)
    p.add_argument("--keep-claw", action="store_true", help="do not lock the claw joint")
    p.add_argument("--list", action="store_true",
                   help="list the bundled models and presets (one line each) and exit")
    add_fluid_arguments(p)
    add_description_arguments(p)
    p.set_defaults(handler=cmd_info)

    from uvms_pin.urdf.model_names import spellings

    p = sub.add_parser(
        "urdf", help="write the URDF of a preset",
        description="Write the URDF of a preset (a parametric UVMS description) to a file or "
                    "to stdout. The bundled urdf/uvms_five_function.urdf is the paper preset.",
        epilog="example: uvms urdf --preset paper -o my_uvms.urdf")
    p.add_argument("--preset", default="paper",  # checked by get_preset (names the presets)
                   help=f"preset name, one of: {spellings()} ('-' and '_' alike; "
                        f"uvms info --list) (default: %(default)s)")
    p.add_argument("--thrusters", default=None, choices=("paper-4", "bluerov2-heavy-8"),
                   help="add a thruster layout on the vehicle link, one of: paper-4 (an "
                        "assumed 4-T200 layout for the paper's box vehicle), bluerov2-heavy-8 "
                        "(docs/control.md; default: the preset's own thrusters)")
    p.add_argument("-o", "--output", type=_output_file_or_stdout, default=None,
                   help="output file (default: stdout; '-': stdout)")
    p.set_defaults(handler=cmd_urdf)

    for add in _registered_commands():
        add(sub)
    return parser


def _output_file_or_stdout(text: str) -> Path | str:
    return text if text == "-" else output_file(text)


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


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
