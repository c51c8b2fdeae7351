"""The plan followed in the simulator: its open-loop replay and the MPC runs (control.MPC)."""

from __future__ import annotations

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

__all__ = ["replay_open_loop", "run_mpc", "build_mpc", "MPCRun"]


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
        label: What the plant had (``"current"``, ``"still water"``, or the switch).
        t: Control instants [s] (steps + 1,).
        tip_error: Tip distance from the planned path at each instant [m].
        station_error: Vehicle distance from its start at each instant [m].
        solve_s: Wall time of each MPC solve [s] (steps,).
        saturated_steps: Steps with a thruster force beyond its limits (clipped).
        trajectory: The Simulator's trajectory (after the switch, for a switched run).
        stats: The MPC's solve-time statistics.
        disturbance: The observer's estimate at each solve (steps, nv) [N, N m] (zeros
            without an observer).
        switch_time: When the current was switched on [s] (None: no switch).
    """

    label: str
    t: FloatArray
    tip_error: FloatArray
    station_error: FloatArray
    solve_s: FloatArray
    saturated_steps: int
    trajectory: Any
    stats: Any = None
    disturbance: FloatArray | None = None
    switch_time: float | None = None

    def error_after(self, delay: float) -> float:
        """The largest tip error from ``switch_time + delay`` to the end [m]."""
        if self.switch_time is None:
            raise PlanError("error_after: the run has no current switch")
        after = self.t >= self.switch_time + delay - 1e-9
        return float(self.tip_error[after].max())


def build_mpc(config: PlanConfig, plan: PlanSolution, controller: UVMS, x0: FloatArray
              ) -> tuple[Any, ReachProblem]:
    """The MPC of the reach: the tip path and station on ``controller`` (no current)."""
    from uvms_pin.control import MPC, DisturbanceObserver

    n, h = config.mpc_knots, config.control_dt
    refs = _reference_path(plan, h * np.arange(n + 1))
    reach = ReachProblem(controller, config, x0, n, h, plan.target, x0, tip_references=refs)

    def references(t: float, x: FloatArray) -> None:
        reach.set_tip_references(_reference_path(plan, t + h * np.arange(n + 1)))

    observer = (DisturbanceObserver(controller, reach.running[0], config.observer_time_constant)
                if config.mpc_observer else None)
    mpc = MPC(reach.problem, h, iterations=config.mpc_iterations,
              stop_threshold=config.stop_threshold, before_solve=references, observer=observer)
    return mpc, reach


def run_mpc(config: PlanConfig, plan: PlanSolution, *, plant_current: bool,
            switch_time: float | None = None, duration: float | None = None) -> MPCRun:
    """MPC on a model without the current, the plant with or without it (module doc).

    With ``switch_time`` the plant is in still water until then and has the current
    after (``plant_current`` is ignored), and the run lasts until ``switch_time +
    config.switch_settle + 0.5 s`` (or the horizon); ``duration`` [s] overrides the
    length of the run (the benchmark's short runs). The Simulator's current is fixed
    (the UVMS's fluid): at the switch the state is handed over to a second Simulator
    on the plant with the current.
    """
    from uvms_pin.sim import Simulator

    with_current = plant_current if switch_time is None else False
    plant = build_plant(config, with_current=with_current)
    controller = build_plant(config, with_current=False)
    nq = plant.nq
    x0 = plan.xs[0].copy()
    h = config.control_dt
    if duration is None:
        duration = config.horizon if switch_time is None else max(
            config.horizon, switch_time + config.switch_settle + 0.5)
    steps = round(duration / h)
    switch_step = None if switch_time is None else round(switch_time / h)
    mpc, reach = build_mpc(config, plan, controller, x0)
    n_thr = len(plant.thrusters)
    lower, upper = plan.force_limits
    label = ("current" if plant_current else "still water") if switch_time is None else (
        f"current switched on at {switch_time:g} s")

    def simulator(uvms: UVMS, x: FloatArray, t0: float) -> Any:
        return Simulator(uvms, dt=config.sim_dt, control_dt=h, q0=x[:nq], v0=x[nq:],
                         actuation="thrusters",
                         notes={"study": "uvms plan", "run": f"MPC, plant: {label}",
                                "start_time_s": t0})

    sim = simulator(plant, x0, 0.0)
    saturated = 0
    Q, D = [sim.q], []
    for i in range(steps):
        if i == switch_step:
            sim = simulator(build_plant(config, with_current=True),
                            np.concatenate([sim.q, sim.v]), i * h)
        u = mpc.solve(np.concatenate([sim.q, sim.v]), i * h)
        D.append(mpc.observer.estimate if mpc.observer is not None else np.zeros(plant.nv))
        saturated += int(np.any(u[:n_thr] < lower) or np.any(u[:n_thr] > upper))
        q, _ = sim.step(reach.actuation.simulator_controls(u))
        Q.append(q)
    Q = np.array(Q)
    t = h * np.arange(steps + 1)
    model, tip_id = tip_model(plant, config)
    tip = tip_positions(model, tip_id, Q)
    return MPCRun(label=label, t=t,
                  tip_error=np.linalg.norm(tip - _reference_path(plan, t), axis=1),
                  station_error=np.linalg.norm(Q[:, :3] - x0[:3], axis=1),
                  solve_s=mpc.solve_times, saturated_steps=saturated,
                  trajectory=sim.trajectory(), stats=mpc.stats(), disturbance=np.array(D),
                  switch_time=switch_time)
