"""``uvms paper`` without its parser: the variants run on one executor, then the files."""

from __future__ import annotations

import sys
import time
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

from uvms_pin.studies.volume_ratio.config import StudyConfig
from uvms_pin.studies.volume_ratio.figures import plot_fig40_6, plot_search
from uvms_pin.studies.volume_ratio.report import (
    format_percent,
    write_attitude_csv,
    write_report,
    write_search_csv,
    write_summary,
)
from uvms_pin.studies.volume_ratio.run import StudyResult, case_trajectory, run_study
from uvms_pin.sweep import dask_executor, default_executor

__all__ = ["PaperRun", "run_paper"]


@dataclass(frozen=True)
class PaperRun:
    """How ``uvms paper`` runs the study (its options that are not assumptions).

    Attributes:
        configs: One :class:`StudyConfig` per variant, the primary first.
        out: Results folder (the case files in ``out/cases``).
        critical: Search the critical ratio of each variant.
        sensitivity: The nominal trimmed config of the sensitivity sweep (its
            tolerance the sweep's), or None to skip it.
        html: Write the HTML animation of the primary variant's nominal case.
        workers: Local worker processes (None: CPU count).
        dask: A Dask scheduler address (or 'local'), or None for local processes.
        progress: Show progress bars.
    """

    configs: Sequence[StudyConfig]
    out: Path
    critical: bool = True
    sensitivity: StudyConfig | None = None
    html: bool = True
    workers: int | None = None
    dask: str | None = None
    progress: bool = True


def run_paper(run: PaperRun) -> int:
    """Run the study's variants (and the sensitivity sweep), write its files; exit status.

    Returns:
        0, or 130 when interrupted (the finished cases stay saved; the same run
        continues from them).
    """
    out = run.out
    out.mkdir(parents=True, exist_ok=True)
    start = time.perf_counter()
    results: list[StudyResult] = []
    sensitivity = None
    if run.dask:
        context = dask_executor(run.dask)
    else:
        from contextlib import nullcontext

        context = nullcontext(default_executor(run.workers))
    with context as executor:
        try:
            for config in run.configs:
                results.append(run_study(config, out, executor, critical=run.critical,
                                         points_per_round=max(2, run.workers or 2),
                                         progress=run.progress))
            if run.sensitivity is not None:
                from uvms_pin.studies.sensitivity import (
                    run_sensitivity,
                    write_sensitivity_outputs,
                )

                sensitivity = run_sensitivity(run.sensitivity, out, executor,
                                              progress=run.progress)
                sensitivity_files = write_sensitivity_outputs(sensitivity, out, executor)
        except KeyboardInterrupt:
            done = len(list((out / "cases").glob("*.npz")))
            print(f"uvms paper: interrupted; {done} finished cases are saved in "
                  f"{out / 'cases'}; run the same command again to continue", file=sys.stderr)
            return 130
        finally:
            if not run.dask:
                executor.shutdown(wait=True, cancel_futures=True)
    wall = time.perf_counter() - start
    files: dict[str, str] = {} if sensitivity is None else dict(sensitivity_files)
    _write_files(results, out, wall, files, html=run.html)
    if sensitivity is not None:
        from uvms_pin.studies.sensitivity import add_headline_to_report

        add_headline_to_report(out / "report.md", sensitivity)
    _print_files(results, out, wall, files)
    return 0


def _write_files(results: Sequence[StudyResult], out: Path, wall: float,
                 files: dict[str, str], *, html: bool) -> None:
    """Write the figures, CSV files, HTML animation, summary.json and report.md.

    Their names are added to ``files``, which the report lists.
    """
    for result in results:
        name = f"fig40_6_{result.config.variant}.png"
        files[f"fig_{result.config.variant}"] = plot_fig40_6(result, out / name).name
        csv_name = f"attitude_{result.config.variant}.csv"
        files[f"csv_{result.config.variant}"] = write_attitude_csv(result, out / csv_name).name
        if result.search is not None:
            search_csv = f"critical_search_{result.config.variant}.csv"
            files[f"search_{result.config.variant}"] = write_search_csv(
                result, out / search_csv).name
    if all(r.search is not None for r in results):
        files["search_plot"] = plot_search(results, out / "critical_search.png").name
    if html:
        page = _write_nominal_html(results[0], out)
        if page is not None:
            files["html"] = page.name
    files["summary"] = write_summary(results, out, wall).name
    files["report"] = "report.md"
    write_report(results, out, wall, files)


def _print_files(results: Sequence[StudyResult], out: Path, wall: float,
                 files: dict[str, str]) -> None:
    print(f"uvms paper: wrote {out.resolve()} in {wall:.0f} s")
    for name in sorted(set(files.values())):
        print(f"  {out / name}")
    print(f"  {out / 'cases'}/ ({len(list((out / 'cases').glob('*.npz')))} case trajectories)")
    for result in results:
        if result.search is not None:
            print(f"  {result.config.variant}: critical volume ratio "
                  f"{format_percent(result.search.critical)} (paper: 2.5 %)")


def _write_nominal_html(result: StudyResult, out: Path) -> Path | None:
    """The nominal case as a self-contained HTML animation (needs uvms_pin.viz)."""
    try:
        from uvms_pin.viz import export_html
    except ImportError:
        return None
    from uvms_pin.sim import model_for_trajectory

    trajectory = case_trajectory(result, result.config.nominal_ratio)
    return export_html(model_for_trajectory(trajectory), trajectory,
                       out / f"nominal_{result.config.variant}.html")
