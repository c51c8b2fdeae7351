"""Benchmark row of the MPC (issue 30): the solve times at 50 Hz on the reach.

``MPC solve at 50 Hz, reach``: :class:`uvms_pin.control.MPC` closing the loop of
``uvms plan``'s reach with its defaults (BlueROV2 Heavy + Alpha 5, thrusters, a 0.6 s
horizon of 30 RK4 knots of one period, 2 FDDP iterations per solve, the disturbance
observer on, the plant in the 0.3 m/s current unknown to the controller's model), in
``uvms_pin.sim.Simulator``. The row reports the p50 / p95 / max wall time of a solve and
its ``ratio`` is p95 / the 20 ms period (issue 30: p95 within the period, <= 1). The
simulation waits for each solve, so the times are the controller's, on a machine whose
other core may be busy. ``quick``: the first 0.4 s (20 solves) instead of the 3 s reach.

Crocoddyl is a dependency of the package (pyproject.toml pins the set).
"""

from __future__ import annotations

from typing import Any

__all__ = ["mpc_rows", "MPC_ROW"]

MPC_ROW = "MPC solve at 50 Hz, reach"


def mpc_rows(*, quick: bool) -> list[dict[str, Any]]:
    """The row (module docstring); an empty list without crocoddyl."""
    try:
        import crocoddyl  # noqa: F401
    except ImportError:
        return []
    from uvms_pin.studies.plan.closed_loop import run_mpc
    from uvms_pin.studies.plan.config import PlanConfig
    from uvms_pin.studies.plan.problem import build_plant, solve_plan

    config = PlanConfig()
    plan = solve_plan(config, build_plant(config))
    run = run_mpc(config, plan, plant_current=True, duration=0.4 if quick else None)
    stats = run.stats
    return [{
        "name": MPC_ROW, "solves": stats.solves, "p50_s": stats.p50_s, "p95_s": stats.p95_s,
        "max_s": stats.max_s, "period_s": stats.period_s, "over_period": stats.over_period,
        "knots": config.mpc_knots, "iterations": config.mpc_iterations,
        "observer": config.mpc_observer, "tip_error_max_m": float(run.tip_error.max()),
        "ratio": stats.p95_s / stats.period_s,
        "ratio_is": "MPC solve p95 / the control period (20 ms)",
        "met_absolute": bool(stats.p95_s <= stats.period_s),
    }]


def main(argv: list[str] | None = None) -> int:
    """Print the row (``python -m uvms_pin.benchmarks.mpc_row [--quick]``)."""
    import argparse

    parser = argparse.ArgumentParser(description="Benchmark row of the MPC (docs/control.md).",
                                     epilog="example: python -m uvms_pin.benchmarks.mpc_row")
    parser.add_argument("--quick", action="store_true", help="20 solves (a smoke test)")
    args = parser.parse_args(argv)
    for row in mpc_rows(quick=args.quick):
        print(f"{row['name']}: {row['solves']} solves, p50 {1e3 * row['p50_s']:.1f} ms, p95 "
              f"{1e3 * row['p95_s']:.1f} ms, max {1e3 * row['max_s']:.1f} ms against the "
              f"{1e3 * row['period_s']:.0f} ms period (p95 / period {row['ratio']:.2f}; "
              f"{row['over_period']} solves over it)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
