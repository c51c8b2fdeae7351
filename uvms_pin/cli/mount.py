"""``uvms mount``: the URDF of an arm mounted on a vehicle with a fixed joint."""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

from uvms_pin.cli.args import urdf_file

__all__ = ["add_command", "cmd_mount"]


def cmd_mount(args: argparse.Namespace) -> int:
    """Write the URDF of an arm mounted on a vehicle."""
    from uvms_pin._files import atomic_write_text
    from uvms_pin.presets import mount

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
    from uvms_pin.presets import BUNDLED_VEHICLES

    if text.strip().lower() in BUNDLED_VEHICLES and not Path(text).exists():
        return text.strip().lower()
    return urdf_file(text)


def add_command(sub: argparse._SubParsersAction) -> None:
    """Register ``uvms mount``."""
    p = sub.add_parser(
        "mount", help="write the URDF of an arm mounted on a vehicle",
        description="Write one URDF of an arm mounted on a vehicle with a fixed joint: clashing "
                    "names are renamed, a 'world' root is dropped, mesh paths are rewritten "
                    "for the output's folder (docs/urdf.md). No --lock: it writes a URDF "
                    "and builds no model; lock joints where the URDF is read (--lock on "
                    "info, check, simulate, plan, replay).",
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
