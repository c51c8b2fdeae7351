"""Benchmark rows of the identification (issue [identify]; docs/identification.md).

* ``identify: residuals + Jacobian`` — one evaluation of the residuals and their exact
  Jacobian (:meth:`uvms_pin.identify.problem.Problem.evaluate`) over the sample trial
  installed with the package (:func:`uvms_pin.data.sample_trial`, 5.5 s of
  traj_alt_002-0) with the 13 parameters the default identification chooses on the
  development trials, against the
  plain replay of the same trials (:meth:`~uvms_pin.identify.problem.Problem.simulate`:
  the compiled simulations and the residuals), in the same run. The issue's target:
  <= 4x.
* ``replay sensitivities per step, 12 parameters`` — the compiled run
  (:func:`uvms_pin.sim.sensitivities.replay_sensitivities`) with the 12 parameter
  directions of that set that move the state (all but the clock shift), per RK4 step,
  against ``simulate``'s compiled replay per step, same trial and model.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .timing import median_of_runs

__all__ = ["identify_rows", "DEFAULT_PARAMETERS", "EVALUATION_ROW", "STEP_ROW", "main"]

EVALUATION_ROW = "identify: residuals + Jacobian, sample trial, 13 parameters"
STEP_ROW = "replay sensitivities per step, 12 parameters"

DEFAULT_PARAMETERS = ("com_x", "com_y", "com_z", "volume", "quadratic_damping_roll",
                      "quadratic_damping_pitch", "added_inertia_roll", "added_inertia_pitch",
                      "arm_volume_scale", "imu_roll", "imu_pitch", "imu_yaw", "clock_shift")
"""The set the default identification chose on the 13 development trials."""

def identify_rows(*, quick: bool) -> list[dict[str, Any]]:
    """The two rows (module docstring)."""
    from uvms_pin.data import sample_trial
    from uvms_pin.identify import IdentifyConfig
    from uvms_pin.identify.run import Session
    from uvms_pin.sim import simulate
    from uvms_pin.sim.sensitivities import replay_sensitivities
    from uvms_pin.studies.replay.config import ReplayConfig

    session = Session(IdentifyConfig(replay=ReplayConfig()), [str(sample_trial())], [],
                      workers=1)
    specs = [session.catalog[n] for n in DEFAULT_PARAMETERS]
    problem = session.problem(specs, session.train)
    x = np.full(len(specs), 0.01)
    runs = 3 if quick else 7
    problem.evaluate(x)  # warm: the models at x are loaded once
    ours = median_of_runs(lambda: problem.evaluate(x), runs)
    base = median_of_runs(lambda: problem.simulate(x), runs)
    rows: list[dict[str, Any]] = [{
        "name": EVALUATION_ROW, "us": ours.us, "spread_us": [ours.low * 1e6, ours.high * 1e6],
        "baseline": "the replay of the same trials (simulations and residuals, no Jacobian)",
        "baseline_us": base.us, "ratio": ours.median / base.median,
        "target": "<= 4x over 13 trials (a 5.5 s trial adds the fixed cost per evaluation)"}]

    values = problem.values(x)
    uvms = problem.model.model_at(values)
    from uvms_pin.sim.sensitivities import ParameterDirection

    dynamic = {d.name: d for d in problem.model.directions(values, dict(zip(problem.names, x)))}
    directions = [dynamic.get(n) or ParameterDirection(n) for n in DEFAULT_PARAMETERS
                  if n != "clock_shift"]
    setup = session.train[0]
    q0 = session.uvms.neutral()
    q0[3:7] = setup.rest_quat_xyzw
    q0[7:] = setup.motion.positions(0.0)
    steps = int(round(setup.duration / 0.01))

    def sensitivities() -> None:
        replay_sensitivities(uvms, q0, setup.motion, setup.duration, directions, dt=0.01,
                             output_dt=0.05)

    def plain() -> None:
        simulate(uvms, q0, None, setup.duration, motion=setup.motion, dt=0.01, output_dt=0.05,
                 progress=False)

    s = median_of_runs(sensitivities, runs)
    p = median_of_runs(plain, runs)
    rows.append({"name": STEP_ROW, "us": s.us / steps,
                 "spread_us": [s.low * 1e6 / steps, s.high * 1e6 / steps],
                 "baseline": "simulate's compiled replay per step (same trial and model)",
                 "baseline_us": p.us / steps, "ratio": s.median / p.median,
                 "target": f"{len(directions)} directions"})
    return rows


def main(argv: list[str] | None = None) -> int:
    """``python -m uvms_pin.benchmarks.identify_rows``: print the two rows."""
    import argparse

    from .table import table_line, verdict

    parser = argparse.ArgumentParser(prog="python -m uvms_pin.benchmarks.identify_rows",
                                     description=(__doc__ or "").splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="3 timing runs instead of 7")
    args = parser.parse_args(argv)
    rows = identify_rows(quick=args.quick)
    print(f"{'measurement':<42}{'ours':>12}{'baseline':>12}{'ratio':>9}  baseline / target")
    for row in rows:
        print(table_line(row) + verdict(row))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
