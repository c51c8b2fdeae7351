"""``uvms urdf``: write the URDF of a preset (optionally with a thruster layout)."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from uvms_pin.cli.args import UsageError, output_file

__all__ = ["add_command", "cmd_urdf"]


def cmd_urdf(args: argparse.Namespace) -> int:
    """Write a URDF from a preset."""
    from uvms_pin.presets import PresetError, get_preset, preset_to_urdf, write_urdf
    from uvms_pin.readers.model_names import canonical_model_name

    try:
        preset = get_preset(args.preset)
    except PresetError as exc:  # the value of --preset
        raise UsageError(f"argument --preset: {exc}") from exc
    shown = canonical_model_name(args.preset) or preset.name  # printed in one spelling
    if args.thrusters is not None:
        from uvms_pin._files import atomic_write_text
        from uvms_pin.presets.thruster_layouts import add_thrusters, thruster_layout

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


def _output_file_or_stdout(text: str) -> Path | str:
    return text if text == "-" else output_file(text)


def add_command(sub: argparse._SubParsersAction) -> None:
    """Register ``uvms urdf``."""
    from uvms_pin.readers.model_names import spellings

    p = sub.add_parser(
        "urdf", help="write the URDF of a preset",
        description="Write the URDF of a preset (a parametric UVMS description) to a file or "
                    "to stdout. The bundled urdf/uvms_five_function.urdf is the paper preset. "
                    "No --lock: it writes a URDF and builds no model; lock joints where the "
                    "URDF is read (--lock on info, check, simulate, plan, replay).",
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
