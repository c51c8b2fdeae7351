"""``uvms replay``: recorded pool trials replayed on a model (:mod:`uvms_pin.studies.replay`)."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

from uvms_pin._text import printable
from uvms_pin.cli.args import (
    UsageError,
    count,
    existing_folder,
    finite_float,
    input_file,
    output_folder,
    positive_float,
    scheduler_address,
)
from uvms_pin.cli.description import (
    add_lock_argument,
    add_model_source_arguments,
    locked_joints_argument,
)
from uvms_pin.data.packaged import SAMPLE_NAME
from uvms_pin.studies.locks import locked_list
from uvms_pin.studies.replay.config import PUBLISHED_PITCH_RMSE_DEG, ReplayConfig, ReplayError

__all__ = ["add_arguments", "add_command", "replay_config", "run_from_args"]


def _trial_format(text: str) -> str:
    """``--format``: a built-in trial format (an unknown name is a usage error, exit 2)."""
    from uvms_pin.data.mapping import FORMATS

    if text not in FORMATS:
        raise argparse.ArgumentTypeError(f"unknown trial format {text!r}; built-in: "
                                         f"{sorted(FORMATS)} (--map FILE.toml for another log)")
    return text


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """The options of ``uvms replay``."""
    parser.add_argument("trials", nargs="*", metavar="TRIAL",
                        help="trial path prefix, e.g. DIR/traj_alt_002-0 (the reader finds "
                             "_imu.csv, _joint_states.csv, _mocap.csv, metadata_*.yml)")
    parser.add_argument("--sample", action="store_true",
                        help=f"replay the sample trial installed with the package "
                             f"({SAMPLE_NAME}: 5.5 s of Kolano et al.'s traj_alt_002-0)")
    add_model_source_arguments(parser, default="bluerov2_heavy_alpha5")
    add_lock_argument(parser, note="; a locked joint does not follow its measured column; "
                                   "a saved trial made with other locks is computed again")
    fmt = parser.add_mutually_exclusive_group()
    fmt.add_argument("--format", type=_trial_format, default="hinsdale-2023",
                     help="built-in trial format (default: %(default)s)")
    fmt.add_argument("--map", type=input_file, default=None, metavar="FILE.toml",
                     help="TOML mapping file for other CSV logs")
    parser.add_argument("--data", type=existing_folder, default=None, metavar="DIR",
                        help="folder the TRIAL names are relative to (e.g. a checkout's "
                             "data/hinsdale-data-2023)")
    parser.add_argument("--out", type=output_folder(), default=Path("replay_results"),
                        help="output folder (default: %(default)s)")
    parser.add_argument("--window", type=finite_float, nargs=2, metavar=("START", "END"),
                        default=None, help="comparison window on the trial clock [s]")
    parser.add_argument("--time-shift", default=None, metavar="auto|S",
                        help="IMU/mocap clock delay behind the joints [s], or auto (default: "
                             "the model's <measurement><clock_shift>, else 0)")
    parser.add_argument("--cutoff", type=positive_float, default=2.0,
                        help="joint smoothing cutoff [Hz] (default: %(default)s)")
    parser.add_argument("--dt", type=positive_float, default=0.01,
                        help="RK4 step [s] (default: %(default)s)")
    parser.add_argument("--workers", type=count(1, 1024), default=None,
                        help="processes (default: CPU count; 1 runs inline)")
    parser.add_argument("--dask", metavar="SCHEDULER_ADDRESS", type=scheduler_address,
                        default=None,
                        help="run the trials on a Dask cluster ('local' for this machine)")
    parser.add_argument("--quiet", action="store_true", help="no progress bar")


def _prefixes(args: argparse.Namespace, mapping: Any) -> list[str]:
    """The trial prefixes the command line names (TRIAL... with --data, or --sample)."""
    from uvms_pin.data import sample_trial
    from uvms_pin.data.packaged import SAMPLE_ORIGIN

    if args.sample:
        if args.trials or args.data is not None or args.map is not None:
            raise UsageError("argument --sample: replays the installed sample trial alone; "
                             "give either --sample or TRIAL... (with --data, --map)")
        prefix = sample_trial()
        print(f"sample trial {SAMPLE_NAME}: {SAMPLE_ORIGIN}")
        return [str(prefix)]
    if not args.trials:
        example = "DIR/traj_alt_002-0"
        files = f"{example}{mapping.joints.suffix} and {example}{mapping.imu.suffix}"
        optional = [f"{example}{mapping.mocap.suffix}"] if mapping.mocap is not None else []
        meta = mapping.metadata_name("traj_alt_002-0")
        optional += [f"DIR/{meta}"] if meta is not None else []
        files += f" (optional: {', '.join(optional)})" if optional else ""
        raise UsageError(printable(
            f"name a trial: a path prefix such as {example}, for the files {files} in the "
            f"format '{mapping.name}', or a trial name with --data DIR; or use --sample to "
            "replay the sample trial installed with the package"))

    return [str(args.data / t) if args.data else t for t in args.trials]


def replay_config(args: argparse.Namespace) -> ReplayConfig:
    """The :class:`ReplayConfig` of the options :func:`add_arguments` added.

    Raises:
        UsageError: for an option's value the configuration refuses (--window, --time-shift).
    """
    try:
        return ReplayConfig(model=str(args.model),
                            mapping=str(args.map) if args.map else args.format,
                            window=tuple(args.window) if args.window else None,
                            time_shift=args.time_shift, cutoff_hz=args.cutoff, dt=args.dt,
                            package_paths=tuple((k, str(v)) for k, v in args.package_path),
                            xacro_args=tuple(args.xacro_arg), trust_xacro=args.trust_xacro,
                            locked_joints=locked_joints_argument(args))
    except ReplayError as exc:
        raise UsageError(str(exc)) from exc


def run_from_args(args: argparse.Namespace) -> int:
    """Run ``uvms replay`` as the command line asked."""
    from uvms_pin.data import get_mapping
    from uvms_pin.studies.replay.trial import run_replay

    config = replay_config(args)
    prefixes = _prefixes(args, get_mapping(config.mapping))
    try:
        trials = run_replay(prefixes, config, args.out, workers=args.workers,
                            dask=args.dask, progress=not args.quiet)
    except KeyboardInterrupt:
        print(f"uvms replay: interrupted; finished trials are saved in {args.out / 'cases'}; "
              "run the same command again to continue", file=sys.stderr)
        return 130
    doc = json.loads((args.out / "summary.json").read_text(encoding="utf-8"))
    print(f"{'trial':<20}{'pitch RMSE':>12}{'roll RMSE':>12}   (deg, vs IMU)")
    for name in sorted(trials):
        s = trials[name]
        print(f"{printable(name):<20}{s['pitch_rmse_deg']:>12.2f}{s['roll_rmse_deg']:>12.2f}")
    print(f"{'mean':<20}{doc['mean_pitch_rmse_deg']:>12.2f}{doc['mean_roll_rmse_deg']:>12.2f}"
          f"   (published mean pitch: {PUBLISHED_PITCH_RMSE_DEG:.2f})")
    if doc["locked_joints"]:
        print("locked joints: " + locked_list(doc["locked_joints"], printable))
    print(f"wrote {args.out / 'summary.json'}, {args.out / 'report.md'} and per-trial "
          "plots and CSV files")
    return 0


def add_command(subparsers: Any) -> None:
    """Register ``uvms replay`` on the ``uvms`` command line."""
    parser = subparsers.add_parser(
        "replay", help="replay recorded trials on a model and compare the attitude",
        description="Replay recorded pool trials on a model: the measured joint motion is "
                    "prescribed, the vehicle floats, and its roll and pitch are compared with "
                    "the IMU (and mocap) of each trial (docs/replay.md).",
        epilog="examples: uvms replay --sample; uvms replay traj_alt_002-0 --data "
               "tests/data/hinsdale --out replay")
    add_arguments(parser)
    parser.set_defaults(handler=run_from_args)
