"""Sensitivity of the critical volume ratio to the paper's unstated assumptions (issue 20).

The paper states a critical ratio of 2.5 % but gives no BG, mount point, C_D or arm
motion. Around the nominal assumptions of the trimmed variant
(:class:`uvms_pin.studies.volume_ratio.StudyConfig`), this module

* sweeps each assumption alone (:data:`PARAMETERS`) and brackets the critical ratio
  of every value with the study's own search
  (:func:`uvms_pin.studies.volume_ratio.search_critical_ratio`): ``sensitivity.csv``;
* answers the inverse question: for each assumption alone, the value at which the
  critical ratio equals the paper's 2.5 % (:func:`find_root`, regula falsi on the
  log of the bracket midpoints), and for pairs of assumptions (BG with each other
  one on a coarse grid) the sets that reproduce 2.5 % +- 0.1 %:
  ``sensitivity_inverse.csv``, ``sensitivity_pairs.csv``;
* writes ``sensitivity.md`` (headline sentence, tables, figures), built from
  those files' numbers.

Every case is a trajectory file in the study's ``cases/`` folder, so an interrupted
run resumes. The physics is the library's; this module only changes assumptions.
"""

from uvms_pin.studies.sensitivity.parameters import (
    PAIR_PARTNERS,
    PAPER_TOLERANCE,
    PARAMETERS,
    SweepParameter,
)
from uvms_pin.studies.sensitivity.report import (
    CSV_COLUMNS,
    add_headline_to_report,
    headline,
    mechanism_lines,
    read_sensitivity_csv,
    write_sensitivity_csv,
    write_sensitivity_outputs,
    write_sensitivity_report,
)
from uvms_pin.studies.sensitivity.search import (
    RootResult,
    SensitivityPoint,
    SensitivityResult,
    critical_bracket,
    find_root,
    run_sensitivity,
)

__all__ = [
    "CSV_COLUMNS",
    "PARAMETERS",
    "PAIR_PARTNERS",
    "PAPER_TOLERANCE",
    "SweepParameter",
    "SensitivityPoint",
    "RootResult",
    "SensitivityResult",
    "critical_bracket",
    "find_root",
    "run_sensitivity",
    "write_sensitivity_csv",
    "read_sensitivity_csv",
    "headline",
    "write_sensitivity_report",
    "write_sensitivity_outputs",
    "mechanism_lines",
    "add_headline_to_report",
]
