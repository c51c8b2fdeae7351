"""The ``uvms actuation`` command: cylinder requirements of a trajectory or of a task.

``uvms actuation TRAJECTORY_FILE [-o OUT_DIR]`` maps the joint torques of a
simulated trajectory (``uvms simulate``) to the hydraulic cylinders;
``uvms actuation --task hold-payload [--arm bundled|design] [-o OUT_DIR]`` does
the same for holding the 10 kg payload of Table 40.1 at full reach in water. Both
print the peak table and write ``<name>.csv`` (histories), ``<name>_peaks.csv``
and ``<name>.png`` into OUT_DIR. Registered in :data:`uvms_pin.cli.app.COMMANDS`.
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from uvms_pin.cli.args import (
    UsageError,
    nonnegative_float,
    output_folder,
    positive_float,
    trajectory_file,
)
from uvms_pin.errors import ExportError
from uvms_pin.presets.preset import PAPER_PRESET

__all__ = ["ARMS", "TASKS", "add_command", "run_actuation"]

TASKS = ("hold-payload",)
ARMS = ("bundled", "design")
DEFAULT_OUT = Path("uvms-results/actuation")


def _hold_payload(args: argparse.Namespace) -> tuple[Any, str, str]:
    from hydrodynamics import Fluid
    from uvms_pin.actuation.design_arm import design_arm_preset
    from uvms_pin.actuation.payload import PayloadSpec, static_payload_torques
    from uvms_pin.actuation.requirements import requirements_for_static_load
    from uvms_pin.presets.urdf_writer import preset_to_urdf
    from uvms_pin.system import UVMS

    if args.arm == "design":
        preset = design_arm_preset()
        fluid = Fluid(rho=preset.fluid_density, g=preset.gravity)
        uvms = UVMS.from_urdf_text(preset_to_urdf(preset), fluid=fluid)
        what = f"the {1e3 * preset.arm_length:g} mm design arm (Table 40.1)"
    else:
        uvms = UVMS.from_urdf()
        what = "the bundled model (Table 40.2 links)"
    payload = PayloadSpec(mass=args.payload_mass, density=args.payload_density)
    load = static_payload_torques(uvms, payload)
    requirements = requirements_for_static_load(load, grip_force=args.grip_force)
    title = (f"holding {payload.mass:g} kg (density {payload.density:g} kg/m^3) at full reach "
             f"in water, {what}")
    return requirements, title, f"actuation_hold_payload_{args.arm}"


def _trajectory(args: argparse.Namespace) -> tuple[Any, str, str]:
    from uvms_pin.actuation.requirements import requirements_from_trajectory
    from uvms_pin.sim.trajectory import Trajectory

    path = Path(args.trajectory)
    trajectory = Trajectory.load(path)
    grip = 0.0 if args.grip_force is None else args.grip_force
    requirements = requirements_from_trajectory(trajectory, grip_force=grip)
    title = f"trajectory {path.name} ({len(trajectory)} samples, {trajectory.duration:g} s)"
    return requirements, title, f"actuation_{path.stem}"


def run_actuation(args: argparse.Namespace) -> int:
    """Run ``uvms actuation`` as parsed; returns the exit status.

    Raises:
        UsageError: when neither or both of TRAJECTORY_FILE and ``--task`` are given.
        ActuationError: for invalid drives, payloads or angles.
        TrajectoryFileError: for a missing or invalid trajectory file.
        ExportError: when the output folder or a file cannot be written.
    """
    from uvms_pin.actuation.report import (
        format_peak_table,
        plot_requirements,
        write_history_csv,
        write_peaks_csv,
    )

    if (args.trajectory is None) == (args.task is None):
        raise UsageError("give either a TRAJECTORY_FILE or --task hold-payload "
                         "(exactly one of them)")
    requirements, title, name = (_hold_payload(args) if args.task is not None
                                 else _trajectory(args))
    out = Path(args.out)
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise ExportError(f"cannot create the output folder '{out}': "
                          f"{exc.strerror or exc}") from exc
    files = [
        write_history_csv(requirements, out / f"{name}.csv"),
        write_peaks_csv(requirements, out / f"{name}_peaks.csv"),
        plot_requirements(requirements, out / f"{name}.png", title=title),
    ]
    print(f"uvms actuation: {title}")
    print(format_peak_table(requirements))
    for path in files:
        print(f"wrote {path}")
    return 0


def add_command(subparsers: Any) -> None:
    """Register ``uvms actuation`` on the ``uvms`` command line (an argparse subparsers)."""
    from uvms_pin.actuation.payload import STEEL_DENSITY

    parser = subparsers.add_parser(
        "actuation",
        help="hydraulic cylinder forces, strokes, pressures and power of a trajectory or task",
        description=(
            "Map joint torques to the hydraulic cylinders (force, stroke, stroke rate, "
            "pressure, flow, power): of a trajectory written by 'uvms simulate', or of a task "
            "(--task hold-payload: the 10 kg payload of Table 40.1 at full reach in water). "
            "Prints the peak table and writes <name>.csv, <name>_peaks.csv and <name>.png into "
            "OUT_DIR. No --lock: a trajectory's model keeps the locks the trajectory "
            "records (uvms simulate --lock); a task uses the bundled model (its claw locked) "
            "or the design arm. See docs/actuation.md."),
        epilog="example: uvms actuation --task hold-payload --arm design",
    )
    parser.add_argument("trajectory", nargs="?", type=trajectory_file, default=None,
                        metavar="TRAJECTORY_FILE",
                        help="trajectory file (.npz) written by 'uvms simulate'")
    parser.add_argument("--task", choices=TASKS, default=None,
                        help="analyze a task instead of a trajectory: hold-payload = hold the "
                             "Table 40.1 payload at full reach in water, vehicle held")
    parser.add_argument("--arm", choices=ARMS, default="bundled",
                        help="hold-payload: the bundled model (Table 40.2 links) or the 650 mm "
                             "design arm the actuators are sized for (default: %(default)s)")
    parser.add_argument("--payload-mass", type=positive_float, default=PAPER_PRESET.payload_mass,
                        help="hold-payload: payload mass [kg] (default: %(default)s, Table 40.1)")
    parser.add_argument("--payload-density", type=positive_float, default=STEEL_DENSITY,
                        help="hold-payload: payload density [kg/m^3] (default: %(default)s, "
                             "assumed steel)")
    parser.add_argument("--grip-force", type=nonnegative_float, default=None,
                        help="jaw normal force [N]; default: hold-payload: the friction grip "
                             "of the payload; trajectory: 0 (empty claw)")
    parser.add_argument("-o", "--out", type=output_folder(), default=str(DEFAULT_OUT),
                        metavar="OUT_DIR",
                        help="output folder (default: %(default)s)")
    parser.set_defaults(handler=run_actuation)
