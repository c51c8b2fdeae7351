"""Benchmark rows of the optimal control (issue 17): FDDP on the reach of ``uvms plan``.

* ``FDDP iteration, reach 3 s / 100 knots``: one FDDP iteration (``solver.solve(xs, us,
  1)`` from the plan's initial guess: the derivatives and the backward pass at 100 knots,
  the forward pass with its line search) of the problem of :mod:`uvms_pin.studies.plan` with
  its defaults (BlueROV2 Heavy + Alpha 5, thrusters, 0.3 m/s current, Crocoddyl RK4),
  per call in [us]; the baseline, timed in the same run, is the rigid-body work of the
  same iteration in plain Pinocchio: 4 x 100 ``pin.computeABADerivatives`` plus
  4 x 100 ``pin.aba`` (four RK4 stages per knot) on the same model. The issue's target
  is absolute (20 ms on one core): the row's ``target`` says so and the table shows the
  time;
* ``FDDP iterations to converge, reach``: iterations of the full solve, as a ratio to
  the issue's bound of 50 (``ratio_is``).

Without crocoddyl (``pip install 'uvms-pin[mpc]'``) the rows are absent.
"""

from __future__ import annotations

import time
from typing import Any

import numpy as np
import pinocchio as pin

from .timing import median_of_runs

__all__ = ["ocp_rows", "ITERATION_ROW", "ITERATIONS_ROW"]

ITERATION_ROW = "FDDP iteration, reach 3 s / 100 knots"
ITERATIONS_ROW = "FDDP iterations to converge, reach"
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
    runs = 3 if quick else 7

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

    ours = median_of_runs(one_iteration, runs)
    rigid = uvms.model
    data = rigid.createData()
    states = [(x[:uvms.nq], x[uvms.nq:]) for x in xs[:-1]]
    taus = [reach.actuation.tau(u) for u in us]

    def rigid_work() -> None:
        for (q, v), tau in zip(states, taus, strict=True):
            for _ in range(4):
                pin.aba(rigid, data, q, v, tau)
                pin.computeABADerivatives(rigid, data, q, v, tau)

    base = median_of_runs(rigid_work, runs)
    rows: list[dict[str, Any]] = [{
        "name": ITERATION_ROW, "us": ours.us, "spread_us": [ours.low * 1e6, ours.high * 1e6],
        "baseline": "4 x 100 pin.computeABADerivatives + pin.aba (rigid, same model)",
        "baseline_us": base.us, "ratio": ours.median / base.median,
        "target": "<= 20 ms on one core (issue 17, absolute)",
        "met_absolute": bool(ours.median <= 0.020),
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
