"""The paper's volume-ratio study (section 40.4, Fig. 40.6), run as ``uvms paper``.

The system starts at rest in still water; the manipulator sweeps through the
Table 40.1 ranges; the vehicle floats free. The volume ratio V_manipulator /
V_vehicle is varied about its nominal value by -20 %, -10 %, 0, +10 %, +20 % by
scaling the vehicle's dimensions (as the paper does), and a bracketing search
finds the smallest ratio at which the vehicle's attitude passes 90 degrees within
the horizon. Two readings of Table 40.2 are run (docs/study.md):

* ``trimmed`` (default): the vehicle is ballasted so that the whole system is
  neutrally buoyant with its center of gravity BG below its center of buoyancy
  and in equilibrium at rest ("the system is static in still water initially");
* ``literal``: the table as printed, a 70 kg vehicle displacing 179 kg.

Every assumption is a :class:`StudyConfig` field and a command-line option. The
physics is the library's (:mod:`uvms_pin.trim`, :func:`uvms_pin.sim.simulate`);
this package only sets up cases, runs them through :func:`uvms_pin.sweep.run_sweep`
and writes plots, CSV files and the report:

* :mod:`~uvms_pin.studies.volume_ratio.config`: :class:`StudyConfig`, every assumption;
* :mod:`~uvms_pin.studies.volume_ratio.cases`: one case (model, motion, run, peaks);
* :mod:`~uvms_pin.studies.volume_ratio.search`: the critical ratio's bracketing search;
* :mod:`~uvms_pin.studies.volume_ratio.run`: a variant (its sweep and its search);
* :mod:`~uvms_pin.studies.volume_ratio.figures` and
  :mod:`~uvms_pin.studies.volume_ratio.report`: the figures, CSV files and report;
* :mod:`~uvms_pin.studies.volume_ratio.paper`: ``uvms paper`` without its parser
  (:mod:`uvms_pin.cli.paper` parses the options).
"""

from uvms_pin.studies.volume_ratio import cases
from uvms_pin.studies.volume_ratio.cases import (
    arm_motion,
    attitude_peaks,
    build_case_model,
    evaluate_ratios,
    run_case,
)
from uvms_pin.studies.volume_ratio.config import (
    PAPER_CRITICAL_RATIO,
    SUMMARY_KEYS,
    VARIANTS,
    StudyConfig,
)
from uvms_pin.studies.volume_ratio.figures import (
    fig40_6_figure,
    plot_fig40_6,
    plot_search,
    save_figure,
    search_figure,
)
from uvms_pin.studies.volume_ratio.paper import PaperRun, run_paper
from uvms_pin.studies.volume_ratio.report import (
    write_attitude_csv,
    write_report,
    write_search_csv,
    write_summary,
)
from uvms_pin.studies.volume_ratio.run import StudyResult, case_trajectory, run_study
from uvms_pin.studies.volume_ratio.search import CriticalSearch, search_critical_ratio

__all__ = [
    "VARIANTS",
    "PAPER_CRITICAL_RATIO",
    "SUMMARY_KEYS",
    "StudyConfig",
    "StudyResult",
    "CriticalSearch",
    "PaperRun",
    "arm_motion",
    "attitude_peaks",
    "build_case_model",
    "case_trajectory",
    "cases",
    "evaluate_ratios",
    "fig40_6_figure",
    "plot_fig40_6",
    "plot_search",
    "run_case",
    "run_paper",
    "run_study",
    "save_figure",
    "search_critical_ratio",
    "search_figure",
    "write_attitude_csv",
    "write_report",
    "write_search_csv",
    "write_summary",
]
