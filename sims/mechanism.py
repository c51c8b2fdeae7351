"""``python sims/mechanism.py``: the mechanism tables of docs/study.md (issue 20).

The per-term moments along the critical runs of the trimmed study
(:mod:`uvms_pin.studies.mechanism`), the term-switching experiments
(:mod:`uvms_pin.studies.switching`, ``--switch``) and the peak tilt over volume ratios
(``--scan``).
"""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Any

from uvms_pin.studies.mechanism import (
    SCAN_RATIOS,
    capsize_table,
    capsize_table_lines,
    tilt_scan,
    tilt_scan_lines,
    work_table_lines,
)


def main(argv: list[str] | None = None) -> int:
    """``python sims/mechanism.py``: the mechanism tables of docs/study.md."""
    import argparse

    from uvms_pin.cli.args import float_range, nonnegative_float

    parser = argparse.ArgumentParser(
        prog="python sims/mechanism.py",
        description="Per-term moments along the critical runs of the trimmed study, and "
                    "the term-switching experiments (docs/study.md, issue 20).")
    parser.add_argument("bg_mm", nargs="*", type=nonnegative_float,
                        help="BG values at nominal size [mm] (default: 0 0.5 1 2; with "
                             "--switch: 0.5; with --scan: 0.29 0.3)")
    parser.add_argument("--switch", action="store_true",
                        help="run the term-switching experiments at each BG instead "
                             "(uvms_pin.studies.switching; default: off)")
    parser.add_argument("--scan", action="store_true",
                        help="print the peak tilt (or the capsize time) over volume ratios "
                             "of 1.9 to 2.7 %% at each BG instead (default: off)")
    parser.add_argument("--ratios", type=float_range(0.0, 100.0, lo_open=True), nargs="+",
                        default=None,
                        help="with --scan: the volume ratios [%%] (default: 1.9 to 2.7 in "
                             "steps of 0.1)")
    parser.add_argument("--figure", type=Path, default=None,
                        help="with --switch: also write the bar chart of the experiments "
                             "to this PNG file (default: none)")
    args = parser.parse_args(argv)
    if args.figure is not None and not args.switch:
        parser.error("--figure needs --switch")
    if args.figure is not None and not args.figure.parent.is_dir():
        parser.error(f"--figure: folder {str(args.figure.parent)!r} does not exist")
    if args.ratios is not None and not args.scan:
        parser.error("--ratios needs --scan")
    from uvms_pin.errors import UVMSError

    try:
        return _run(args)
    except UVMSError as exc:
        parser.error(str(exc).splitlines()[0])  # one line, exit 2
    return 2  # not reached: parser.error exits


def _run(args: Any) -> int:
    if args.scan:
        bgs = tuple(x / 1000 for x in args.bg_mm) or (0.00029, 0.0003)
        ratios = SCAN_RATIOS if args.ratios is None else tuple(x / 100 for x in args.ratios)
        print("\n".join(tilt_scan_lines([r for bg in bgs for r in tilt_scan(bg, ratios)])))
        return 0
    if args.switch:
        from uvms_pin.studies.sensitivity.plots import plot_switching
        from uvms_pin.studies.switching import run_switching, switching_lines

        bgs = tuple(x / 1000 for x in args.bg_mm) or (0.0005,)
        rows = [row for bg in bgs for row in run_switching(bg)]
        print("\n".join(switching_lines(rows)))
        if args.figure is not None:
            plot_switching(rows, args.figure)
        return 0
    bgs = tuple(x / 1000 for x in args.bg_mm) or (0.0, 0.0005, 0.001, 0.002)
    rows = capsize_table(bgs)
    print("\n".join(capsize_table_lines(rows)))
    print()
    print("\n".join(work_table_lines(rows)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
