"""``uvms export-model``: a model out to UUV Simulator or MuJoCo (:mod:`uvms_pin.export`)."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from uvms_pin.cli.args import UsageError, output_file, positive_float, urdf_file

__all__ = ["add_command", "run_from_args"]

TARGETS = ("uuv-urdf", "gz-sdf", "mjcf")  # uvms_pin.export.targets.TARGETS, without importing it


def run_from_args(args: argparse.Namespace) -> int:
    """Run ``uvms export-model`` as the command line asked."""
    from uvms_pin.export.errors import ExportModelError
    from uvms_pin.export.fit import FitRange
    from uvms_pin.export.targets import export_model
    from uvms_pin.system import UVMS

    if args.collisions is not None and args.to != "gz-sdf":
        raise UsageError(f"argument --collisions: only for --to gz-sdf, not {args.to}")
    out = Path(args.output)
    if out.exists() and not args.force:  # before the model is read: no work for nothing
        raise UsageError(f"argument -o: {out} exists; pass --force to replace it")
    uvms = UVMS.from_urdf(args.model)
    try:
        result = export_model(uvms, args.to, out, force=args.force,
                              fit_range=FitRange(args.fit_linear, args.fit_angular),
                              collisions=args.collisions)
    except ExportModelError as exc:
        raise UsageError(str(exc)) from exc
    ref = result.report["reference_motion"]
    key = next(k for k in ref if k.endswith("/ |D_project|"))
    print(f"wrote {result.path} ({args.to}), report {result.report_md} and "
          f"{result.report_json.name}; drag on the reference motion: {key} = {ref[key]:.3g}")
    return 0


def add_command(subparsers: Any) -> None:
    """Register ``uvms export-model`` on the ``uvms`` command line."""
    parser = subparsers.add_parser(
        "export-model",
        help="export a model to UUV Simulator (URDF), gz-sim (SDF) or MuJoCo (MJCF)",
        description="Write MODEL for another simulator, with a report beside it "
                    "(FILE.report.md, FILE.report.json): every term, where it went, what the "
                    "target cannot express and by how much (docs/export.md). No --lock: the "
                    "file keeps every joint of the source, and the locks of the source (its "
                    "lower == upper limits, the default claw lock) apply again when it is "
                    "read.",
        epilog="example: uvms export-model urdf/bluerov2_heavy_alpha5.urdf --to uuv-urdf "
               "-o bluerov_uuv.urdf")
    parser.add_argument("model", type=urdf_file,
                        help="the URDF (or .xacro) to export, or a bundled model's name")
    parser.add_argument("--to", required=True, choices=TARGETS, help="the target dialect")
    parser.add_argument("-o", "--output", required=True, type=output_file, metavar="FILE",
                        help="file to write (FILE.report.md and FILE.report.json beside it)")
    parser.add_argument("--force", action="store_true", help="replace existing files")
    parser.add_argument("--fit-linear", type=positive_float, default=1.0, metavar="M_S",
                        help="largest linear speed of the drag fit [m/s] (default: %(default)s)")
    parser.add_argument("--fit-angular", type=positive_float, default=1.0, metavar="RAD_S",
                        help="largest angular speed of the drag fit [rad/s] (default: "
                             "%(default)s)")
    parser.add_argument("--collisions", choices=("buoyancy", "source"), default=None,
                        help="gz-sdf only: 'buoyancy' (default) writes per link one sphere "
                             "that holds its volume and centre of buoyancy for gz's Buoyancy "
                             "and collides with nothing, the source's collisions dropped; "
                             "'source' keeps the source's collisions (gz's buoyancy is then "
                             "theirs)")
    parser.set_defaults(handler=run_from_args)
