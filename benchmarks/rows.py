"""The registry of benchmark rows: every row ``run_suite`` reports, and its baseline.

One place that says which rows a run must have (tests/test_benchmarks.py checks a run
against it: no row missing, none unregistered, each with its baseline measured in the same
run). A new row of :mod:`benchmarks.suite` is added here with its baseline.
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["ExpectedRow", "EXPECTED_ROWS", "expected_rows"]


@dataclass(frozen=True)
class ExpectedRow:
    """One row of the benchmark table.

    Attributes:
        name: The row's ``name`` in the results.
        baseline: What the row is measured against (the row's ``baseline`` text starts
            with it), timed in the same run.
        needs_mujoco: The baseline is MuJoCo: without it installed the row is absent
            (per-call rows) or has no baseline (throughput rows).
        per_call: Times per call in [us] (``us``, ``baseline_us``, ratio ours/baseline);
            otherwise a throughput in [steps/s] (``steps_per_s``, ``baseline_steps_per_s``,
            ratio ours/baseline).
    """

    name: str
    baseline: str
    needs_mujoco: bool = False
    per_call: bool = True


EXPECTED_ROWS: tuple[ExpectedRow, ...] = (
    ExpectedRow("forward_dynamics", "pin.aba"),
    ExpectedRow("inverse_dynamics", "pin.rnea"),
    ExpectedRow("mass_matrix", "pin.crba"),
    ExpectedRow("nonlinear_effects", "pin.nonLinearEffects"),
    ExpectedRow("forward_dynamics vs MuJoCo", "mujoco.mj_forward", needs_mujoco=True),
    ExpectedRow("Kane forward_dynamics", "UVMS.forward_dynamics"),
    ExpectedRow("forward_dynamics_batch (per state)", "UVMS.forward_dynamics"),
    ExpectedRow("simulate RK4 steps/s", "mujoco.mj_step", needs_mujoco=True, per_call=False),
)


def expected_rows(*, mujoco: bool) -> dict[str, ExpectedRow]:
    """The rows a run must report, by name; ``mujoco``: whether MuJoCo is installed."""
    return {row.name: row for row in EXPECTED_ROWS
            if mujoco or not (row.needs_mujoco and row.per_call)}
