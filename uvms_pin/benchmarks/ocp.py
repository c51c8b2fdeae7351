"""Benchmark rows of the optimal control (issue 17): FDDP on the reach of ``uvms plan``.

* ``FDDP iteration, reach 3 s / 100 knots``: one FDDP iteration (``solver.solve(xs, us,
  1)`` from the plan's initial guess: the derivatives and the backward pass at 100 knots,
  the forward pass with its line search) of the problem of :mod:`uvms_pin.studies.plan` with
  its defaults (BlueROV2 Heavy + Alpha 5, thrusters, 0.3 m/s current, Crocoddyl RK4, the
  compiled ``DifferentialActionModelUVMS``), per call in [us]; the baseline, timed in the
  same run, is the same iteration of the same problem (state, costs, thruster actuation,
  knots, guess) on Crocoddyl's compiled rigid ``DifferentialActionModelFreeFwdDynamics``
  (issue 30: <= 2.0x, the target 1.5x);
* ``Problem calc + calcDiff, reach 100 knots``: ``problem.calc`` and ``problem.calcDiff``
  at the guess, the same two problems: the dynamics, derivatives and costs without the
  solver's own work (its line search may try a different number of steps on the two);
* ``FDDP iterations to converge, reach``: iterations of the full solve, as a ratio to
  the issue's bound of 50 (``ratio_is``).

Crocoddyl is a dependency of the package (pyproject.toml pins the set).
"""

from __future__ import annotations

import time
from typing import Any

import numpy as np

from .timing import median_of_interleaved_runs

__all__ = ["ocp_rows", "ITERATION_ROW", "ITERATIONS_ROW", "DERIVATIVES_ROW"]

ITERATION_ROW = "FDDP iteration, reach 3 s / 100 knots"
ITERATIONS_ROW = "FDDP iterations to converge, reach"
DERIVATIVES_ROW = "Problem calc + calcDiff, reach 100 knots"
ITERATION_BOUND = 50
"""The issue's bound on the iterations of the reach problem."""


def ocp_rows(*, quick: bool) -> list[dict[str, Any]]:
    """The two rows (module docstring); an empty list without crocoddyl."""
    try:
        import crocoddyl  # noqa: F401
    except ImportError:
        return []
    import uvms_pin.studies.plan.problem as study
    from uvms_pin.studies.plan.config import PlanConfig

    config = PlanConfig()
    uvms = study.build_plant(config)
    runs = 3 if quick else 11

    # the plan's problem and initial guess, built the way solve_plan builds them
    x0 = study.start_state(uvms, config)
    model, tip_id = study.tip_model(uvms, config)
    target = study.tip_positions(model, tip_id, x0[None, :uvms.nq])[0] + np.array(
        config.target_offset)
    reach = study.ReachProblem(uvms, config, x0, config.knots, config.dt, target, x0)
    xs, us = study.initial_guess(uvms, config, reach, model, tip_id, target)
    solver = reach.solver

    def one_iteration() -> None:
        solver.solve(xs, us, 1, False)

    peer = study.ReachProblem(uvms, config, x0, config.knots, config.dt, target, x0,
                              rigid_peer=True)

    def peer_iteration() -> None:
        peer.solver.solve(xs, us, 1, False)

    def derivatives(problem: Any) -> Any:
        def run() -> None:
            problem.calc(xs, us)
            problem.calcDiff(xs, us)
        return run

    ours, base = median_of_interleaved_runs([one_iteration, peer_iteration], runs)
    ours_d, base_d = median_of_interleaved_runs(
        [derivatives(reach.problem), derivatives(peer.problem)], runs)
    peer_name = "crocoddyl.DifferentialActionModelFreeFwdDynamics (compiled, rigid, same problem)"
    rows: list[dict[str, Any]] = [{
        "name": ITERATION_ROW, "us": ours.us, "spread_us": [ours.low * 1e6, ours.high * 1e6],
        "baseline": peer_name, "baseline_us": base.us, "ratio": ours.median / base.median,
        "target": "<= 2.0x the compiled rigid model (1.5x the aim), issue 30",
        "met": bool(ours.median <= 2.0 * base.median),
        "ms": 1e3 * ours.median,
    }, {
        "name": DERIVATIVES_ROW, "us": ours_d.us,
        "spread_us": [ours_d.low * 1e6, ours_d.high * 1e6],
        "baseline": peer_name, "baseline_us": base_d.us, "ratio": ours_d.median / base_d.median,
        "target": "none (the iteration's row carries issue 30's target)",
    }]
    start = time.perf_counter()
    converged = bool(solver.solve(xs, us, config.max_iterations, False))
    wall = time.perf_counter() - start
    rows.append({
        "name": ITERATIONS_ROW, "iterations": int(solver.iter), "converged": converged,
        "solve_s": wall, "ratio": int(solver.iter) / ITERATION_BOUND,
        "ratio_is": f"FDDP iterations to converge / {ITERATION_BOUND} (the issue's bound)",
        "target": f"<= {ITERATION_BOUND} iterations",
    })
    return rows


def main(argv: list[str] | None = None) -> int:
    """Print the rows (``python -m uvms_pin.benchmarks.ocp [--quick]``)."""
    import argparse

    parser = argparse.ArgumentParser(description="Benchmark rows of the optimal control.",
                                     epilog="example: python -m uvms_pin.benchmarks.ocp")
    parser.add_argument("--quick", action="store_true", help="3 runs instead of 7")
    args = parser.parse_args(argv)
    for row in ocp_rows(quick=args.quick):
        if "baseline_us" in row:
            print(f"{row['name']}: {row['us']:.0f} us, peer {row['baseline_us']:.0f} us "
                  f"({row['baseline']}): {row['ratio']:.2f}x")
        else:
            print(f"{row['name']}: {row['iterations']} iterations in {row['solve_s']:.2f} s "
                  f"(converged: {row['converged']})")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
