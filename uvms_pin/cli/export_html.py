"""The ``uvms export-html`` command: a trajectory file to an HTML animation.

``add_command(subparsers)`` registers::

    uvms export-html TRAJECTORY_FILE -o OUT.html [--fps 30] [--loop] [--paused]
                     [--no-path] [--no-current] [--camera auto|fixed|follow|arm]
                     [--mesh-dir DIR ...]

The model is rebuilt from the trajectory file's metadata
(:func:`uvms_pin.sim.model_for_trajectory`). Errors are raised as
:class:`uvms_pin.errors.UVMSError` subclasses, which ``uvms``'s ``main`` prints as
one line. Heavy modules (Pinocchio, meshcat) are imported when the command runs,
not when the parser is built.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from uvms_pin.cli.args import float_range, output_file, trajectory_file
from uvms_pin.cli.description import parse_package_path

__all__ = ["MAX_FPS", "add_command", "cmd_export_html"]

MAX_FPS = 240.0
"""Largest ``--fps`` [1/s] (a browser shows at most a few hundred frames per second)."""


def _folder(text: str) -> Path:
    """An existing folder (``--mesh-dir``)."""
    path = Path(text)
    if not text.strip():
        raise argparse.ArgumentTypeError("an empty path is not accepted")
    try:
        found = path.is_dir()
    except OSError as exc:  # e.g. a name too long
        raise argparse.ArgumentTypeError(f"cannot use '{text[:80]}': {exc.strerror}") from None
    if not found:
        raise argparse.ArgumentTypeError(f"no such folder: '{path}'")
    return path


def _format_size(size: int) -> str:
    return f"{size / 1e6:.2f} MB = {size} bytes"


def cmd_export_html(args: argparse.Namespace) -> int:
    """Load the trajectory, rebuild its model, write the HTML and say where."""
    from uvms_pin.sim import Trajectory, model_for_trajectory
    from uvms_pin.viz.export import export_html
    from uvms_pin.viz.sampling import frame_times

    trajectory = Trajectory.load(args.trajectory)
    packages = dict(args.package_path)
    uvms = model_for_trajectory(trajectory, package_paths=packages, mesh_dirs=args.mesh_dir)
    path = export_html(
        uvms, trajectory, args.output, fps=args.fps, autoplay=not args.paused, loop=args.loop,
        show_path=not args.no_path, show_current=not args.no_current, camera=args.camera,
        mesh_dirs=args.mesh_dir, package_paths=packages,
    )
    frames = len(frame_times(trajectory.t, args.fps))
    print(f"wrote {path} ({_format_size(path.stat().st_size)}, {frames} frames at "
          f"{args.fps:g} fps, {trajectory.duration:g} s)")
    return 0


def add_command(subparsers: argparse._SubParsersAction) -> argparse.ArgumentParser:
    """Register ``export-html`` on the ``uvms`` sub-command parsers; return its parser."""
    p = subparsers.add_parser(
        "export-html",
        help="write a self-contained HTML animation (meshcat) of a trajectory file",
        description="Write one HTML file that plays the trajectory in a browser, with no "
                    "Python, server or network (meshcat's viewer is inlined). The model is "
                    "the one stored in the trajectory file (the literal or the --trim "
                    "model, as simulated). No --lock: the joints the trajectory records as "
                    "locked (uvms simulate --lock, the file's own locks) stay locked.",
        epilog="example: uvms export-html trajectory.npz -o run.html --camera arm",
    )
    p.add_argument("trajectory", type=trajectory_file, metavar="TRAJECTORY_FILE",
                   help="trajectory file (.npz) written by uvms simulate / Trajectory.save")
    p.add_argument("-o", "--output", type=output_file, required=True, metavar="OUT.html",
                   help="HTML file to write")
    p.add_argument("--fps", type=float_range(0.0, MAX_FPS, lo_open=True), default=30.0,
                   help=f"animation frame rate [1/s], at most {MAX_FPS:g} (default: %(default)s)")
    p.add_argument("--loop", action="store_true", help="repeat the animation forever")
    p.add_argument("--paused", action="store_true", help="do not start playing on opening")
    p.add_argument("--no-path", action="store_true", help="do not draw the vehicle's path")
    p.add_argument("--no-current", action="store_true", help="do not draw the current arrow")
    p.add_argument("--camera", choices=("auto", "fixed", "follow", "arm"), default="auto",
                   help="fixed view of the whole motion, follow the vehicle, or arm (follow "
                        "the vehicle, framing the manipulator); auto follows when the vehicle "
                        "travels farther than the robot is wide (default: %(default)s)")
    p.add_argument("--mesh-dir", type=_folder, action="append", default=[], metavar="DIR",
                   help="folder where the URDF's mesh files are looked up (repeatable)")
    p.add_argument("--package-path", type=parse_package_path, action="append", default=[],
                   metavar="NAME=DIR",
                   help="folder of the package NAME of package://NAME/... mesh paths "
                        "(repeatable; example-robot-data is found when installed)")
    p.set_defaults(handler=cmd_export_html)
    return p
