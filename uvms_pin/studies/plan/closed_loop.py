"""The plan followed in the simulator: its open-loop replay and the MPC runs."""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from uvms_pin.studies.plan.config import PlanConfig, PlanError
from uvms_pin.studies.plan.problem import (
    PlanSolution,
    ReachProblem,
    build_plant,
    import_crocoddyl,
    tip_model,
    tip_positions,
)
from uvms_pin.system import UVMS

__all__ = ["replay_open_loop", "run_mpc"]


FloatArray = NDArray[np.float64]


def replay_open_loop(config: PlanConfig, plan: PlanSolution, plant: UVMS, dt: float
                     ) -> tuple[Any, FloatArray]:
    """The planned controls replayed by :func:`uvms_pin.sim.simulate` (RKMK4 step dt).

    The controller returns knot k's thruster commands (the planned forces through the
    inverse thrust curves) and joint torques; ``simulate`` calls it once per knot
    (``control_dt`` = the knot step) and holds its output, as Crocoddyl's RK4 holds u.

    Returns:
        (trajectory sampled at the knots, tip error at each knot [m], (knots + 1,)).
    """
    from uvms_pin.sim import simulate

    actuation = import_crocoddyl().UVMSActuation(plant, "thrusters")
    controls = [actuation.simulator_controls(u) for u in plan.us]
    nq = plant.nq

    def controller(t: float, q: FloatArray, v: FloatArray) -> FloatArray:
        return controls[min(round(t / config.dt), len(controls) - 1)]

    trajectory = simulate(plant, plan.xs[0, :nq], plan.xs[0, nq:], config.horizon,
                          controller=controller, actuation="thrusters", dt=dt,
                          joint_limits="ignore",  # as the plan's model: no joint stops
                          control_dt=config.dt, output_dt=config.dt,
                          notes={"study": "uvms plan", "run": f"open-loop replay, dt = {dt:g} s"})
    if len(trajectory.t) != len(plan.t):
        raise PlanError(f"internal: the replay has {len(trajectory.t)} samples, the plan "
                        f"{len(plan.t)} knots")
    model, tip_id = tip_model(plant, config)
    tip = tip_positions(model, tip_id, trajectory.q)
    return trajectory, np.linalg.norm(tip - plan.tip, axis=1)


def _reference_path(plan: PlanSolution, times: FloatArray) -> FloatArray:
    """The planned tip position at ``times`` (linear between knots; the end after it)."""
    return np.stack([np.interp(times, plan.t, plan.tip[:, i]) for i in range(3)], axis=1)


@dataclass
class MPCRun:
    """One closed-loop run.

    Attributes:
        label: What the plant had (``"current"`` or ``"still water"``).
        t: Control instants [s] (steps + 1,).
        tip_error: Tip distance from the planned path at each instant [m].
        station_error: Vehicle distance from its start at each instant [m].
        solve_s: Wall time of each MPC solve [s] (steps,).
        saturated_steps: Steps with a thruster force beyond its limits (clipped).
        trajectory: The Simulator's trajectory.
    """

    label: str
    t: FloatArray
    tip_error: FloatArray
    station_error: FloatArray
    solve_s: FloatArray
    saturated_steps: int
    trajectory: Any


def run_mpc(config: PlanConfig, plan: PlanSolution, *, plant_current: bool) -> MPCRun:
    """MPC on a model without the current, the plant with or without it (module doc)."""
    from uvms_pin.sim import Simulator

    plant = build_plant(config, with_current=plant_current)
    controller = build_plant(config, with_current=False)
    nq = plant.nq
    x0 = plan.xs[0].copy()
    n, h = config.mpc_knots, config.control_dt
    steps = round(config.horizon / h)
    refs = _reference_path(plan, h * np.arange(n + 1))
    reach = ReachProblem(controller, config, x0, n, h, plan.target, x0, tip_references=refs)
    actuation = reach.actuation
    n_thr = len(plant.thrusters)
    lower, upper = plan.force_limits
    xs = [x0.copy() for _ in range(n + 1)]
    us = list(reach.problem.quasiStatic(xs[:-1]))
    label = "current" if plant_current else "still water"
    sim = Simulator(plant, dt=config.sim_dt, control_dt=h, q0=x0[:nq], v0=x0[nq:],
                    actuation="thrusters",
                    notes={"study": "uvms plan", "run": f"MPC, plant in {label}"})
    model, tip_id = tip_model(plant, config)
    solve_s = np.empty(steps)
    saturated = 0
    Q = [sim.q]
    for i in range(steps):
        x = np.concatenate([sim.q, sim.v])
        reach.problem.x0 = x
        reach.set_tip_references(_reference_path(plan, i * h + h * np.arange(n + 1)))
        xs[0] = x
        start = time.perf_counter()
        reach.solver.solve(xs, us, config.mpc_iterations, False)
        solve_s[i] = time.perf_counter() - start
        u = np.array(reach.solver.us[0])
        saturated += int(np.any(u[:n_thr] < lower) or np.any(u[:n_thr] > upper))
        q, _ = sim.step(actuation.simulator_controls(u))
        Q.append(q)
        # warm start: the solution shifted by one period, its last knot repeated
        xs = [*list(reach.solver.xs)[1:], reach.solver.xs[-1]]
        us = [*list(reach.solver.us)[1:], reach.solver.us[-1]]
    Q = np.array(Q)
    t = h * np.arange(steps + 1)
    tip = tip_positions(model, tip_id, Q)
    return MPCRun(label=label, t=t, tip_error=np.linalg.norm(tip - _reference_path(plan, t),
                                                             axis=1),
                  station_error=np.linalg.norm(Q[:, :3] - x0[:3], axis=1), solve_s=solve_s,
                  saturated_steps=saturated, trajectory=sim.trajectory())
