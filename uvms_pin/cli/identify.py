"""``uvms identify``: a vehicle's parameters from its logs (:mod:`uvms_pin.identify`)."""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path
from typing import Any

from uvms_pin._text import printable
from uvms_pin.cli.args import UsageError, count, positive_float
from uvms_pin.cli.replay import add_arguments as add_replay_arguments
from uvms_pin.cli.replay import replay_config
from uvms_pin.studies.replay.config import ReplayError

__all__ = ["add_command", "run_from_args"]


def _bounds(text: str) -> tuple[str, float, float]:
    """``NAME=LOW:HIGH``."""
    name, _, rest = text.partition("=")
    lo, _, hi = rest.partition(":")
    try:
        values = float(lo), float(hi)
    except ValueError:
        raise argparse.ArgumentTypeError(f"need NAME=LOW:HIGH, got {text!r}") from None
    if not name or not all(math.isfinite(v) for v in values):
        raise argparse.ArgumentTypeError(f"need NAME=LOW:HIGH with finite numbers, got {text!r}")
    return name, values[0], values[1]


def _weight(text: str) -> float:
    """``--prior-weight``: a finite number >= 0."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"need a number >= 0, got {text!r}") from None
    if not (math.isfinite(value) and value >= 0.0):
        raise argparse.ArgumentTypeError(f"need a finite number >= 0, got {text!r}")
    return value


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """The options of ``uvms identify``: the replay's, and the fit's."""
    add_replay_arguments(parser)
    parser.set_defaults(out=Path("identify_results"))
    actions = parser._option_string_actions  # the replay's options, said for identify
    actions["--workers"].help = ("threads over the trials of an evaluation (default: Python's "
                                 "thread pool; 1 runs inline)")
    actions["--dask"].help = ("run the cross-validation's folds on a Dask cluster ('local' "
                              "for this machine), one fold per worker")
    parser.add_argument("--params", default=None, metavar="LIST",
                        help="comma-separated parameters to fit (default: those the data "
                             "determine, chosen at the prior; 'all' for every parameter)")
    parser.add_argument("--bounds", type=_bounds, action="append", default=[],
                        metavar="NAME=LOW:HIGH", help="bounds of a parameter (its unit)")
    parser.add_argument("--validate", nargs="+", default=[], metavar="TRIAL",
                        help="trials to evaluate, not fitted on")
    parser.add_argument("--folds", type=count(2, 1000), default=None, metavar="K",
                        help="K-fold cross-validation over the training trials")
    parser.add_argument("--prior-weight", type=_weight, default=0.0, metavar="W",
                        help="weight of the regularization toward the priors [-] (default: "
                             "%(default)s: none)")
    parser.add_argument("--mocap-weight", type=_weight, default=0.0, metavar="W",
                        help="weight of the mocap's roll and pitch, where a trial has mocap, "
                             "against the IMU's [-] (default: %(default)s: the IMU alone)")
    parser.add_argument("--sigma", type=positive_float, default=1.0, metavar="DEG",
                        help="IMU noise [deg], the residuals' scale (default: %(default)s)")
    parser.add_argument("--keep-undetermined", action="store_true",
                        help="keep a parameter the data do not determine at its fitted value "
                             "(default: held at its prior, the fit repeated without it)")
    parser.add_argument("--max-evaluations", type=count(1, 10000), default=40,
                        help="simulations per fit at most (default: %(default)s)")


def run_from_args(args: argparse.Namespace) -> int:
    """Run ``uvms identify`` as the command line asked."""
    from uvms_pin.data import TrialDataError, get_mapping
    from uvms_pin.identify import IdentifyConfig, IdentifyError, run_identify

    replay = replay_config(args)
    if replay.time_shift == "auto":
        raise UsageError("argument --time-shift: 'auto' is a replay's search; identify fits "
                         "the clock shift (--params clock_shift) or takes a number")
    from uvms_pin.cli.replay import _prefixes

    prefixes = _prefixes(args, get_mapping(replay.mapping))
    validate = [str(args.data / t) if args.data else t for t in args.validate]
    params = None if args.params is None else tuple(p.strip() for p in args.params.split(",")
                                                     if p.strip())
    config = IdentifyConfig(replay=replay, params=params, bounds=tuple(args.bounds),
                            prior_weight=args.prior_weight, sigma_deg=args.sigma,
                            max_evaluations=args.max_evaluations, folds=args.folds,
                            keep_undetermined=args.keep_undetermined,
                            mocap_weight=args.mocap_weight)
    try:
        summary = run_identify(prefixes, config, args.out, validate=validate,
                               workers=args.workers, progress=not args.quiet, dask=args.dask)
    except (IdentifyError, TrialDataError, ReplayError) as exc:
        raise UsageError(str(exc)) from exc
    except KeyboardInterrupt:
        print(f"uvms identify: interrupted; finished fits are saved in {args.out / 'fits'}; "
              "run the same command again to continue", file=sys.stderr)
        return 130
    _print_summary(summary)
    return 0


def _print_summary(summary: dict[str, Any]) -> None:
    print(f"{'parameter':<34}{'value':>14}{'std':>15}  unit")
    for name, p in summary["parameters"].items():
        if p["fitted"] or p["held_at_prior"]:
            std = (f"{p['std']:.3g}" if p["std"] is not None
                   else "held at prior" if p["held_at_prior"] else "undetermined")
            print(f"{printable(name):<34}{p['value']:>14.6g}{std:>15}  {p['unit']}")
    for label in ("train", "cross_validation", "validation"):
        t = summary[label]
        if t:
            print(f"{label}: mean pitch RMSE {t['mean_prior_pitch_rmse_deg']:.3f} -> "
                  f"{t['mean_pitch_rmse_deg']:.3f} deg, roll {t['mean_prior_roll_rmse_deg']:.3f}"
                  f" -> {t['mean_roll_rmse_deg']:.3f} deg (prior -> identified)")


def add_command(subparsers: Any) -> None:
    """Register ``uvms identify`` on the ``uvms`` command line."""
    parser = subparsers.add_parser(
        "identify", help="identify a model's parameters from recorded trials",
        description="Fit a model's physical parameters (centres of buoyancy and mass, "
                    "volume, rotational damping and added inertia, arm drag and buoyancy, "
                    "IMU mounting, clock shift) to the roll and pitch of recorded trials, "
                    "with exact sensitivities; write identified.urdf, summary.json, "
                    "report.md (docs/identification.md).",
        epilog="example: uvms identify traj_alt_002-0 traj_alt_009-0 --data tests/data/"
               "hinsdale --out identify")
    add_arguments(parser)
    parser.set_defaults(handler=run_from_args)
