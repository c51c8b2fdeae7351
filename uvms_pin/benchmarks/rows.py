"""The registry of benchmark rows: every row ``run_suite`` reports, and its baseline.

One place that says which rows a run must have (tests/benchmarks/test_benchmark_suite.py
checks a run against it: no row missing, none unregistered, each with its baseline measured
in the same run). A new row of :mod:`uvms_pin.benchmarks.suite` is added here with its baseline.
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
            otherwise a throughput (``ours``, ``base`` keys below).
        ours: The row's own throughput key (throughput rows).
        base: The baseline's throughput key, measured in the same run.
        per_thread: The ratio is ``ours / (threads x base)`` (a scaling row).
        ratio_only: The row is a ratio of other rows' measurements (``ratio_is`` says
            which), with no baseline of its own.
    """

    name: str
    baseline: str
    needs_mujoco: bool = False
    per_call: bool = True
    ours: str = "steps_per_s"
    base: str = "baseline_steps_per_s"
    per_thread: bool = False
    ratio_only: bool = False


EXPECTED_ROWS: tuple[ExpectedRow, ...] = (
    ExpectedRow("forward_dynamics", "pin.aba"),
    ExpectedRow("inverse_dynamics", "pin.rnea"),
    ExpectedRow("mass_matrix", "pin.crba"),
    ExpectedRow("nonlinear_effects", "pin.nonLinearEffects"),
    ExpectedRow("forward_dynamics vs MuJoCo", "mujoco.mj_forward", needs_mujoco=True),
    ExpectedRow("Kane forward_dynamics", "UVMS.forward_dynamics"),
    ExpectedRow("forward_dynamics_batch (per state)", "UVMS.forward_dynamics"),
    ExpectedRow("forward_dynamics_batch threads", "2 x forward_dynamics_batch(threads=1)",
                per_call=False, ours="states_per_s", base="single_thread_states_per_s",
                per_thread=True),
    ExpectedRow("simulate RK4 steps/s", "mujoco.mj_step", needs_mujoco=True, per_call=False),
    ExpectedRow("simulate recording every step", "simulate recording the end only",
                per_call=False),
    ExpectedRow("rollout vs mujoco.rollout", "mujoco.rollout", needs_mujoco=True,
                per_call=False),
    ExpectedRow("Simulator.step, Python PD, control_dt = 10 dt",
                "compiled rk4_run, no controller", per_call=False),
    ExpectedRow("Simulator.step, Python PD, control_dt = 1 dt",
                "compiled rk4_run, no controller", per_call=False),
    ExpectedRow("allocate, 8 thrusters, within limits", "pin.aba"),
    ExpectedRow("allocate, 8 thrusters, saturated", "pin.aba"),
    ExpectedRow("forward_dynamics / pin.aba across chains", "", ratio_only=True),
    ExpectedRow("forward_dynamics_derivatives", "pin.computeABADerivatives"),
    ExpectedRow("inverse_dynamics_derivatives", "pin.computeRNEADerivatives"),
    ExpectedRow("forward_dynamics_derivatives vs MuJoCo", "mujoco.mjd_transitionFD",
                needs_mujoco=True),
    ExpectedRow("step derivatives vs MuJoCo", "mujoco.mjd_transitionFD", needs_mujoco=True),
    ExpectedRow("FDDP iteration, reach 3 s / 100 knots",
                "crocoddyl.DifferentialActionModelFreeFwdDynamics"),
    ExpectedRow("Problem calc + calcDiff, reach 100 knots",
                "crocoddyl.DifferentialActionModelFreeFwdDynamics"),
    ExpectedRow("FDDP iterations to converge, reach", "", ratio_only=True),
    ExpectedRow("MPC solve at 50 Hz, reach", "", ratio_only=True),
    ExpectedRow("identify: residuals + Jacobian, sample trial, 13 parameters",
                "the replay of the same trials"),
    ExpectedRow("replay sensitivities per step, 12 parameters", "simulate's compiled replay"),
    ExpectedRow("Simulator.step, four contacts", "Simulator.step without contacts"),
    ExpectedRow("Simulator.step, four contacts vs MuJoCo", "mujoco.mj_step", needs_mujoco=True),
    ExpectedRow("ConstrainedStepper.step, four contacts (Python reference)",
                "CompiledConstrainedStepper.step"),
)


def expected_rows(*, mujoco: bool) -> dict[str, ExpectedRow]:
    """The rows a run must report, by name; ``mujoco``: whether MuJoCo is installed."""
    return {row.name: row for row in EXPECTED_ROWS
            if mujoco or not (row.needs_mujoco and row.per_call)}
