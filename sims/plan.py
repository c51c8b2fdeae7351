"""A reach planned with Crocoddyl, closed by MPC in the simulator: ``uvms plan``.

The task (issue 17): the Alpha 5 arm's jaw tip reaches a point ``target_offset`` from
its start (default 0.4 m ahead and 0.4 m below, in the world frame) while the
vehicle holds its station within ``station_tolerance`` (5 cm) in a current
(default 0.3 m/s from ahead), with minimum thrust and torque, over a horizon
(3 s, 100 knots), solved by FDDP on :class:`uvms_pin.control.crocoddyl.
DifferentialActionModelUVMS` with Crocoddyl's RK4.

The model is the bundled ``bluerov2_heavy_alpha5``: its 8 thrusters (4 vectored
horizontal, 4 vertical) act in all six vehicle directions, so the vehicle can hold
its station against a current from any direction and against the arm's reaction;
the paper's vehicle has no published thrusters and its assumed 4-thruster layout
cannot push sideways or pitch (docs/control.md).

Three runs follow the plan:

* **open-loop replay**: the planned forces, turned into thruster commands through the
  inverse thrust curves, and the joint torques are held over each knot by
  :func:`uvms_pin.sim.simulate` (compiled RKMK4) with the current; once with one
  RKMK4 step per knot (the step of Crocoddyl's RK4) and once with ``sim_dt``. The jaw
  tip's distance from the planned one is reported;
* **MPC with the current unknown**: at ``mpc_rate`` the controller re-solves a
  shorter problem (``mpc_horizon``, knots of one control period) from the measured
  state, warm started with its previous solution shifted by one period, on a model
  without the current, tracking the planned tip path and the station; the plant has
  the current;
* **MPC without the current**: the same, with a plant in still water (the
  controller's model is then exact).

Every number of the report comes from ``summary.json`` written by the run
(:mod:`uvms_sims.plan_report`). The physics is the library's; this module builds the
problems, runs them and writes files.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from collections.abc import Sequence
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from hydrodynamics import Fluid
from uvms_pin._files import atomic_write_bytes, atomic_write_text
from uvms_pin.cli_args import (
    UsageError,
    count,
    current_component,
    finite_float,
    float_range,
    output_folder,
    positive_float,
)
from uvms_pin.cli_description import add_model_source_arguments
from uvms_pin.errors import UVMSError
from uvms_pin.system import UVMS

__all__ = [
    "PlanConfig",
    "PlanError",
    "PlanSolution",
    "ReachProblem",
    "build_plant",
    "initial_guess",
    "solve_plan",
    "replay_open_loop",
    "run_mpc",
    "run_plan",
    "add_plan_command",
    "main",
]

FloatArray = NDArray[np.float64]

MODEL = "bluerov2_heavy_alpha5"
INTEGRATORS = ("rk4", "euler")
TIP_NAME = "jaw_tip"


class PlanError(UVMSError, ValueError):
    """The study cannot run as asked (a bad option, or crocoddyl missing)."""


def _vector(name: str, value: Sequence[float], size: int) -> tuple[float, ...]:
    arr = np.asarray(value, dtype=np.float64)
    if arr.shape != (size,) or not np.all(np.isfinite(arr)):
        raise PlanError(f"{name} must be {size} finite numbers, got {value!r}")
    return tuple(float(x) for x in arr)


def _positive(name: str, value: float) -> float:
    if not (isinstance(value, (int, float)) and np.isfinite(value) and value > 0):
        raise PlanError(f"{name} must be a positive finite number, got {value!r}")
    return float(value)


@dataclass(frozen=True)
class PlanConfig:
    """Every choice of the study (SI units; defaults are the issue's task).

    Attributes:
        current: Current in the world frame [m/s] (default 0.3 m/s from ahead).
        fluid_density: Water density [kg/m^3] (the bundled model's 997).
        horizon: Planned duration [s].
        knots: Intervals of the plan (its step is horizon / knots).
        start_joints: Alpha 5 joint angles at the start [rad] (axes e, d, c, b).
        target_offset: Target minus the start position of the jaw tip, world frame [m].
        tip_link: Link of the jaw tip.
        tip_xyz: Jaw tip in the link frame [m] (the claw's lumped point of the URDF).
        station_tolerance: Largest accepted vehicle displacement [m] (reported).
        w_tip: Weight of the terminal tip error [1/m^2].
        w_station: Weight of the vehicle pose error per second [1/(m^2 s)].
        w_velocity: Weight of the velocities per second.
        w_effort: Weight of u (thruster forces [N], joint torques [N m]) per second.
        w_final_velocity: Weight of the terminal velocities.
        max_iterations: FDDP iterations of the plan, at most.
        stop_threshold: FDDP's stopping criterion (Crocoddyl's ``th_stop``).
        sim_dt: Fine RKMK4 step of the simulator [s].
        mpc_rate: MPC rate [Hz] (its knots are one control period).
        mpc_horizon: MPC horizon [s].
        mpc_iterations: FDDP iterations per MPC step.
        w_track: MPC weight of the tip's distance from the planned path per second.
        integrator: Crocoddyl's integrator of the knots, ``"rk4"`` (default: its replay in
            the simulator follows the plan) or ``"euler"`` (Crocoddyl's semi-implicit
            Euler: a quarter of the model evaluations, for comparison).
        model: Bundled model name or URDF path (``--model``; default the BlueROV2 Heavy
            + Alpha 5: another model needs ``tip_link`` and four joints).
        package_paths: ``(NAME, DIR)`` pairs of the model's meshes (``--package-path``).
        xacro_args: ``(name, value)`` arguments of a ``.xacro`` model (``--arg``).
        trust_xacro: Evaluate a ``.xacro`` model's expressions with Python
            (``--trust-xacro``; default: the safe evaluator).
    """

    current: tuple[float, float, float] = (-0.3, 0.0, 0.0)
    fluid_density: float = 997.0
    horizon: float = 3.0
    knots: int = 100
    start_joints: tuple[float, float, float, float] = (0.0, 2.5, 1.2, 0.0)
    target_offset: tuple[float, float, float] = (0.4, 0.0, -0.4)
    tip_link: str = "alpha_wrist_link"
    tip_xyz: tuple[float, float, float] = (0.0, 0.0, -0.19)
    station_tolerance: float = 0.05
    w_tip: float = 1e5
    w_station: float = 1e4
    w_velocity: float = 1e-1
    w_effort: float = 1e-2
    w_final_velocity: float = 1e3
    max_iterations: int = 100
    stop_threshold: float = 1e-8
    sim_dt: float = 0.001
    mpc_rate: float = 50.0
    mpc_horizon: float = 0.6
    mpc_iterations: int = 2
    w_track: float = 1e4
    integrator: str = "rk4"
    model: str = MODEL
    package_paths: tuple[tuple[str, str], ...] = ()
    xacro_args: tuple[tuple[str, str], ...] = ()
    trust_xacro: bool = False
    notes: dict[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        for name in ("package_paths", "xacro_args"):
            object.__setattr__(self, name, tuple((str(k), str(v))
                                                 for k, v in getattr(self, name)))
        if self.integrator not in INTEGRATORS:
            raise PlanError(f"integrator must be one of {INTEGRATORS}, got {self.integrator!r}")
        for name in ("current", "target_offset", "tip_xyz"):
            object.__setattr__(self, name, _vector(name, getattr(self, name), 3))
        object.__setattr__(self, "start_joints", _vector("start_joints", self.start_joints, 4))
        for name in ("fluid_density", "horizon", "station_tolerance", "w_tip", "w_station",
                     "w_velocity", "w_effort", "w_final_velocity", "stop_threshold", "sim_dt",
                     "mpc_rate", "mpc_horizon", "w_track"):
            _positive(name, getattr(self, name))
        for name in ("knots", "max_iterations", "mpc_iterations"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, int) or value < 1:
                raise PlanError(f"{name} must be a positive integer, got {value!r}")
        if self.mpc_horizon < self.control_dt:
            raise PlanError(f"mpc_horizon {self.mpc_horizon:g} s is shorter than one control "
                            f"period {self.control_dt:g} s")
        ratio = self.dt / self.sim_dt
        if abs(ratio - round(ratio)) > 1e-9 * ratio or round(ratio) < 1:
            raise PlanError(f"the knot step {self.dt:g} s must be a whole multiple of sim_dt "
                            f"{self.sim_dt:g} s")
        ratio = self.control_dt / self.sim_dt
        if abs(ratio - round(ratio)) > 1e-9 * ratio or round(ratio) < 1:
            raise PlanError(f"the control period {self.control_dt:g} s (mpc_rate "
                            f"{self.mpc_rate:g} Hz) must be a whole multiple of sim_dt "
                            f"{self.sim_dt:g} s")

    @property
    def dt(self) -> float:
        """Knot step of the plan [s]."""
        return self.horizon / self.knots

    @property
    def control_dt(self) -> float:
        """MPC period [s]."""
        return 1.0 / self.mpc_rate

    @property
    def mpc_knots(self) -> int:
        """Intervals of an MPC problem."""
        return max(1, round(self.mpc_horizon / self.control_dt))


QUICK = {"horizon": 1.5, "knots": 30, "mpc_horizon": 0.2, "mpc_iterations": 1,
         "target_offset": (0.2, 0.0, -0.2)}
"""What ``--quick`` changes (a smoke run in seconds; the report says it is one)."""


def _crocoddyl() -> Any:
    try:
        from uvms_pin.control import crocoddyl as croc_model
    except ImportError as exc:
        raise PlanError(f"uvms plan needs crocoddyl: {exc}") from None
    return croc_model


def build_plant(config: PlanConfig, *, with_current: bool = True) -> UVMS:
    """The model (default the bundled BlueROV2 Heavy + Alpha 5) in the study's water.

    Raises:
        PlanError: for a model without ``config.tip_link`` or without as many joints
            as ``config.start_joints``.
    """
    current = config.current if with_current else (0.0, 0.0, 0.0)
    uvms = UVMS.from_urdf(config.model, fluid=Fluid(rho=config.fluid_density, current=current),
                          package_paths=dict(config.package_paths),
                          xacro_args=dict(config.xacro_args), trust_xacro=config.trust_xacro)
    if config.tip_link not in uvms.description.links:
        raise PlanError(f"model '{config.model}': no link '{config.tip_link}' for the jaw tip "
                        f"(the plan is set up for {MODEL})")
    if uvms.nq - 7 != len(config.start_joints):
        raise PlanError(f"model '{config.model}': {uvms.nq - 7} joints, the plan's start "
                        f"pose has {len(config.start_joints)} (it is set up for {MODEL})")
    return uvms


def start_state(uvms: UVMS, config: PlanConfig) -> FloatArray:
    """x0: the vehicle at the origin, level, at rest; the arm at ``start_joints``."""
    q0 = uvms.neutral()
    q0[7:] = config.start_joints
    return np.concatenate([q0, np.zeros(uvms.nv)])


def tip_positions(model: pin.Model, frame_id: int, Q: FloatArray) -> FloatArray:
    """p_W of a frame at each configuration, (N, 3) [m]."""
    data = model.createData()
    out = np.empty((len(Q), 3))
    for k, q in enumerate(Q):
        pin.framesForwardKinematics(model, data, q)
        out[k] = data.oMf[frame_id].translation
    return out


class ReachProblem:
    """Crocoddyl shooting problem of the reach (running models: their own tip residual).

    Args:
        uvms: The controller's model of the system.
        config: The study's choices.
        x0: Start state.
        knots: Number of intervals.
        dt: Knot step [s].
        tip_references: Tip target per knot (knots + 1, 3) [m]; the running knots get
            a tip-tracking cost of weight ``w_track`` when given (MPC); without, only
            the terminal knot has the tip cost (the plan).
        station: The vehicle pose to hold, a state whose base pose is used.
    """

    def __init__(self, uvms: UVMS, config: PlanConfig, x0: FloatArray, knots: int, dt: float,
                 target: FloatArray, station: FloatArray,
                 tip_references: FloatArray | None = None):
        import crocoddyl

        croc = _crocoddyl()
        self.state = croc.StateUVMS(uvms, {TIP_NAME: (config.tip_link, config.tip_xyz)})
        self.actuation = croc.UVMSActuation(uvms, "thrusters")
        nu, nv = self.actuation.nu, uvms.nv
        pose = np.r_[np.ones(6), np.zeros(2 * nv - 6)]
        velocity = np.r_[np.zeros(nv), np.ones(nv)]
        self.tip_residuals = []

        def costs(terminal: bool, reference: FloatArray | None) -> Any:
            # station and velocities: one state residual, weighted per entry
            c = crocoddyl.CostModelSum(self.state, nu)
            w_velocity = config.w_final_velocity if terminal else config.w_velocity
            weights = config.w_station * pose + w_velocity * velocity
            c.addCost("station_and_velocity", crocoddyl.CostModelResidual(
                self.state, crocoddyl.ActivationModelWeightedQuad(weights),
                croc.ResidualState(self.state, station, nu)), 1.0)
            if terminal or reference is not None:
                residual = croc.ResidualFrameTranslation(
                    self.state, TIP_NAME, target if reference is None else reference, nu)
                self.tip_residuals.append(residual)
                c.addCost("tip", crocoddyl.CostModelResidual(self.state, residual),
                          config.w_tip if terminal else config.w_track)
            if not terminal:
                c.addCost("effort", crocoddyl.CostModelResidual(
                    self.state, crocoddyl.ResidualModelControl(self.state, nu)),
                    config.w_effort)
            return c

        def integrated(terminal: bool, reference: FloatArray | None) -> Any:
            dam = croc.DifferentialActionModelUVMS(uvms, costs(terminal, reference),
                                                   self.actuation)
            step = 0.0 if terminal else dt
            if config.integrator == "euler":
                return crocoddyl.IntegratedActionModelEuler(dam, step)
            return crocoddyl.IntegratedActionModelRK(dam, crocoddyl.RKType.four, step)

        refs = tip_references
        running = [integrated(False, None if refs is None else refs[k]) for k in range(knots)]
        self.running = running
        self.terminal = integrated(True, None if refs is None else refs[knots])
        self.problem = crocoddyl.ShootingProblem(x0, running, self.terminal)
        self.solver = crocoddyl.SolverFDDP(self.problem)
        self.solver.th_stop = config.stop_threshold
        self.knots = knots
        self.dt = dt

    def set_tip_references(self, references: FloatArray) -> None:
        """New tip targets per knot (knots + 1, 3) [m] (MPC; running residuals first)."""
        for residual, p in zip(self.tip_residuals[:-1], references[:-1], strict=True):
            residual.reference = p
        self.tip_residuals[-1].reference = references[-1]


def _ik_joints(model: pin.Model, frame_id: int, q_start: FloatArray, target: FloatArray,
               lower: FloatArray, upper: FloatArray) -> FloatArray:
    """Joint angles that put the tip on the target with the vehicle where it is.

    Kinematics only (the initial guess of FDDP, a local method): bounded least squares
    from a few starts; the closest solution to the start angles among the exact ones.
    """
    from scipy.optimize import least_squares

    data = model.createData()

    def error(joints: FloatArray) -> FloatArray:
        q = q_start.copy()
        q[7:] = joints
        pin.framesForwardKinematics(model, data, q)
        return data.oMf[frame_id].translation - target

    lo = np.maximum(lower, -np.pi)
    hi = np.minimum(upper, np.pi)
    rng = np.random.default_rng(0)
    starts = [q_start[7:]] + [rng.uniform(lo, hi) for _ in range(12)]
    best = None
    for guess in starts:
        sol = least_squares(error, np.clip(guess, lo, hi), bounds=(lo, hi))
        key = (round(float(np.linalg.norm(sol.fun)), 5),
               float(np.linalg.norm(sol.x - q_start[7:])))
        if best is None or key < best[0]:
            best = (key, sol.x)
    assert best is not None
    return np.asarray(best[1])


@dataclass
class PlanSolution:
    """The planned reach.

    Attributes:
        t: Knot times [s] (knots + 1,).
        xs: States at the knots (knots + 1, nq + nv).
        us: Controls over the intervals (knots, nu): thruster forces [N], joint torques
            [N m].
        tip: Planned tip positions p_W (knots + 1, 3) [m].
        target: Tip target p_W (3,) [m].
        iterations: FDDP iterations.
        converged: FDDP's own stopping test passed.
        solve_s: Wall time of the solve [s].
        iteration_s: Wall time per iteration [s].
        cost: Final cost.
        actuation_names: Names of the entries of u.
        force_limits: (lower, upper) thruster force limits [N].
    """

    t: FloatArray
    xs: FloatArray
    us: FloatArray
    tip: FloatArray
    target: FloatArray
    iterations: int
    converged: bool
    solve_s: float
    iteration_s: float
    cost: float
    actuation_names: tuple[str, ...]
    force_limits: tuple[FloatArray, FloatArray]


def initial_guess(uvms: UVMS, config: PlanConfig, reach: ReachProblem, model: pin.Model,
                  tip_id: int, target: FloatArray) -> tuple[list[FloatArray], list[FloatArray]]:
    """FDDP's initial guess (xs, us) for the plan (FDDP is a local method).

    The vehicle at rest at its start, the joints along a smooth step (3 s^2 - 2 s^3)
    from the start angles to an inverse-kinematics solution of the target, and the
    controls that hold each guessed state (``quasiStatic``).
    """
    x0 = start_state(uvms, config)
    nq = uvms.nq
    joints = _ik_joints(model, tip_id, x0[:nq], target, uvms.joint_lower_limits,
                        uvms.joint_upper_limits)
    xs = []
    for k in range(config.knots + 1):
        s = k / config.knots
        blend, rate = s * s * (3 - 2 * s), 6 * s * (1 - s) / config.horizon
        x = x0.copy()
        x[7:nq] = x0[7:nq] + blend * (joints - x0[7:nq])
        x[nq + 6:] = rate * (joints - x0[7:nq])
        xs.append(x)
    return xs, list(reach.problem.quasiStatic(xs[:-1]))


def solve_plan(config: PlanConfig, plant: UVMS | None = None) -> PlanSolution:
    """Plan the reach with FDDP from :func:`initial_guess` (module docstring).

    The planner's model is the plant's, with the current.
    """
    uvms = plant if plant is not None else build_plant(config)
    x0 = start_state(uvms, config)
    model, tip_id = _tip_model(uvms, config)
    nq = uvms.nq
    target = tip_positions(model, tip_id, x0[None, :nq])[0] + np.array(config.target_offset)
    reach = ReachProblem(uvms, config, x0, config.knots, config.dt, target, x0)
    xs, us = initial_guess(uvms, config, reach, model, tip_id, target)
    solver = reach.solver
    start = time.perf_counter()
    converged = bool(solver.solve(xs, us, config.max_iterations, False))
    solve_s = time.perf_counter() - start
    X, U = np.array(solver.xs), np.array(solver.us)
    n = len(uvms.thrusters)
    return PlanSolution(
        t=config.dt * np.arange(config.knots + 1), xs=X, us=U,
        tip=tip_positions(model, tip_id, X[:, :nq]), target=target,
        iterations=int(solver.iter), converged=converged, solve_s=solve_s,
        iteration_s=solve_s / max(int(solver.iter), 1), cost=float(solver.cost),
        actuation_names=reach.actuation.names,
        force_limits=(reach.actuation.u_lb[:n].copy(), reach.actuation.u_ub[:n].copy()))


def _tip_model(uvms: UVMS, config: PlanConfig) -> tuple[pin.Model, int]:
    model = _crocoddyl().StateUVMS(uvms, {TIP_NAME: (config.tip_link, config.tip_xyz)}
                                   ).pinocchio
    return model, int(model.getFrameId(TIP_NAME))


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

    actuation = _crocoddyl().UVMSActuation(plant, "thrusters")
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
    model, tip_id = _tip_model(plant, config)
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
    model, tip_id = _tip_model(plant, config)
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


# ------------------------------------------------------------------ the run
def _plan_summary(config: PlanConfig, plan: PlanSolution) -> dict[str, Any]:
    n = len(plan.force_limits[0])
    forces, torques = plan.us[:, :n], plan.us[:, n:]
    station = np.linalg.norm(plan.xs[:, :3] - plan.xs[0, :3], axis=1)
    lower, upper = plan.force_limits
    return {
        "iterations": plan.iterations,
        "converged": plan.converged,
        "solve_s": plan.solve_s,
        "iteration_ms": 1e3 * plan.iteration_s,
        "cost": plan.cost,
        "tip_start_m": plan.tip[0].tolist(),
        "target_m": plan.target.tolist(),
        "final_tip_error_m": float(np.linalg.norm(plan.tip[-1] - plan.target)),
        "max_station_error_m": float(station.max()),
        "station_within_tolerance": bool(station.max() <= config.station_tolerance),
        "max_abs_thrust_n": float(np.abs(forces).max()),
        "thrust_within_limits": bool(np.all(forces >= lower) and np.all(forces <= upper)),
        "force_limits_n": [float(lower.min()), float(upper.max())],
        "max_abs_joint_torque_nm": float(np.abs(torques).max()),
        "thrust_impulse_ns": float(np.abs(forces).sum() * config.dt),
        "final_joints_rad": plan.xs[-1, 7:7 + len(config.start_joints)].tolist(),
    }


def _mpc_summary(run: MPCRun, config: PlanConfig) -> dict[str, Any]:
    return {
        "tip_error_rms_m": float(np.sqrt(np.mean(run.tip_error ** 2))),
        "tip_error_max_m": float(run.tip_error.max()),
        "tip_error_final_m": float(run.tip_error[-1]),
        "max_station_error_m": float(run.station_error.max()),
        "station_within_tolerance": bool(run.station_error.max() <= config.station_tolerance),
        "solve_ms_median": float(1e3 * np.median(run.solve_s)),
        "solve_ms_max": float(1e3 * run.solve_s.max()),
        "control_period_ms": 1e3 * config.control_dt,
        "steps": len(run.solve_s),
        "saturated_steps": run.saturated_steps,
    }


def _save_arrays(path: Path, **arrays: FloatArray) -> Path:
    import io

    buffer = io.BytesIO()
    np.savez(buffer, **arrays)
    return atomic_write_bytes(path, buffer.getvalue())


def run_plan(config: PlanConfig, out: Path, *, mpc: bool = True, html: bool = True,
             quick: bool = False, progress: bool = True) -> dict[str, Any]:
    """Plan, replay, run the MPC; write every file into ``out``; the summary.

    Files: ``plan.npz`` (t, xs, us, tip, target), ``plan_replay.npz`` (the replay in
    the project's Trajectory format), ``mpc_current.npz`` and ``mpc_still.npz`` (the
    MPC runs, Trajectory format), ``plan.png``, ``mpc.png``, ``plan.html`` (offline
    animation of the replay), ``summary.json``, ``report.md``.
    """
    from uvms_sims import plan_report

    def say(text: str) -> None:
        if progress:
            print(f"uvms plan: {text}", file=sys.stderr, flush=True)

    out.mkdir(parents=True, exist_ok=True)
    wall = time.perf_counter()
    plant = build_plant(config)
    say(f"planning {config.horizon:g} s, {config.knots} knots (FDDP)")
    plan = solve_plan(config, plant)
    files = {"plan": _save_arrays(out / "plan.npz", t=plan.t, xs=plan.xs, us=plan.us,
                                  tip=plan.tip, target=plan.target).name}
    say(f"plan: {plan.iterations} iterations, {1e3 * plan.iteration_s:.1f} ms each; replaying")
    replay, replay_error = replay_open_loop(config, plan, plant, config.sim_dt)
    _, replay_error_knot = replay_open_loop(config, plan, plant, config.dt)
    files["replay"] = replay.save(out / "plan_replay.npz").name
    summary: dict[str, Any] = {
        "config": {k: v for k, v in asdict(config).items() if k != "notes"},
        "quick": quick,
        "model": config.model,
        "dt_s": config.dt,
        "plan": _plan_summary(config, plan),
        "replay": {
            "sim_dt_s": config.sim_dt,
            "tip_error_max_m": float(replay_error.max()),
            "tip_error_final_m": float(replay_error[-1]),
            "knot_step_tip_error_max_m": float(replay_error_knot.max()),
        },
    }
    runs: list[MPCRun] = []
    if mpc:
        for plant_current in (True, False):
            say(f"MPC at {config.mpc_rate:g} Hz, plant {'with' if plant_current else 'without'}"
                " the current")
            run = run_mpc(config, plan, plant_current=plant_current)
            runs.append(run)
            key = "mpc_current" if plant_current else "mpc_still"
            files[key] = run.trajectory.save(out / f"{key}.npz").name
            summary[key] = _mpc_summary(run, config)
    files["plan_plot"] = plan_report.plot_plan(plan, replay_error, config,
                                               out / "plan.png").name
    if runs:
        files["mpc_plot"] = plan_report.plot_mpc(runs, config, out / "mpc.png").name
    if html:
        from uvms_pin.viz import export_html

        files["html"] = export_html(plant, replay, out / "plan.html",
                                    title="uvms plan: planned reach (open-loop replay)").name
    summary["wall_s"] = time.perf_counter() - wall
    summary["files"] = {**files, "summary": "summary.json", "report": "report.md"}
    atomic_write_text(out / "summary.json", json.dumps(summary, indent=2) + "\n")
    plan_report.write_report(out)
    return summary


# ----------------------------------------------------------------------- CLI
def add_arguments(parser: argparse.ArgumentParser) -> None:
    """The study's options."""
    d = PlanConfig()
    parser.add_argument("--out", type=output_folder(), default="uvms-results/plan",
                        help="results folder (default: %(default)s)")
    add_model_source_arguments(parser, default=MODEL)
    parser.add_argument("--current", type=current_component, nargs=3, default=list(d.current),
                        metavar=("X", "Y", "Z"),
                        help="current in the world frame [m/s] (default: "
                             f"{' '.join(map(str, d.current))}, 0.3 m/s from ahead)")
    parser.add_argument("--horizon", type=positive_float, default=d.horizon,
                        help="planned duration [s] (default: %(default)s)")
    parser.add_argument("--knots", type=count(1, 10_000), default=d.knots,
                        help="intervals of the plan, 1 to 10000 (default: %(default)s)")
    parser.add_argument("--target-offset", type=finite_float, nargs=3,
                        default=list(d.target_offset), metavar=("DX", "DY", "DZ"),
                        help="target minus the jaw tip's start, world frame [m] (default: "
                             f"{' '.join(map(str, d.target_offset))})")
    parser.add_argument("--max-iterations", type=count(1, 10_000), default=d.max_iterations,
                        help="FDDP iterations of the plan, at most, 1 to 10000 "
                             "(default: %(default)s)")
    parser.add_argument("--sim-dt", type=positive_float, default=d.sim_dt,
                        help="simulator RKMK4 step [s] (default: %(default)s)")
    parser.add_argument("--mpc-rate", type=float_range(0.0, 1e4, lo_open=True),
                        default=d.mpc_rate, help="MPC rate [Hz] (default: %(default)s)")
    parser.add_argument("--mpc-horizon", type=positive_float, default=d.mpc_horizon,
                        help="MPC horizon [s] (default: %(default)s)")
    parser.add_argument("--mpc-iterations", type=count(1, 1000), default=d.mpc_iterations,
                        help="FDDP iterations per MPC step, 1 to 1000 (default: %(default)s)")
    parser.add_argument("--integrator", choices=INTEGRATORS, default=d.integrator,
                        help="Crocoddyl integrator of the knots: rk4, or euler (a quarter "
                             "of the evaluations; for comparison) (default: %(default)s)")
    parser.add_argument("--no-mpc", action="store_true",
                        help="plan and replay only (no closed-loop runs; default: run them)")
    parser.add_argument("--no-html", action="store_true",
                        help="do not write the HTML animation (default: write plan.html)")
    parser.add_argument("--quick", action="store_true",
                        help="a smoke run in seconds: horizon 1.5 s, 30 knots, a 0.2 m "
                             "reach, 0.2 s MPC horizon, 1 iteration per MPC step; the "
                             "report says so (default: off)")
    parser.add_argument("--quiet", action="store_true", help="no progress lines (default: off)")


def config_from_args(args: argparse.Namespace) -> PlanConfig:
    """The PlanConfig of parsed options (``--quick`` overrides the values it names)."""
    values: dict[str, Any] = {
        "current": tuple(args.current), "horizon": args.horizon, "knots": args.knots,
        "target_offset": tuple(args.target_offset), "max_iterations": args.max_iterations,
        "sim_dt": args.sim_dt, "mpc_rate": args.mpc_rate, "mpc_horizon": args.mpc_horizon,
        "mpc_iterations": args.mpc_iterations, "integrator": args.integrator,
        "model": str(args.model), "xacro_args": tuple(args.xacro_arg),
        "trust_xacro": args.trust_xacro,
        "package_paths": tuple((k, str(v)) for k, v in args.package_path),
    }
    if args.quick:
        values.update(QUICK)
    try:
        return PlanConfig(**values)
    except PlanError as exc:  # options that do not fit together: a usage error
        raise UsageError(str(exc)) from exc


def run_from_args(args: argparse.Namespace) -> int:
    """Run the study as the command line asked."""
    config = config_from_args(args)
    summary = run_plan(config, args.out, mpc=not args.no_mpc, html=not args.no_html,
                       quick=args.quick, progress=not args.quiet)
    print(f"uvms plan: wrote {args.out.resolve()} in {summary['wall_s']:.0f} s")
    for name in sorted(set(summary["files"].values())):
        print(f"  {args.out / name}")
    plan = summary["plan"]
    print(f"  plan: {plan['iterations']} FDDP iterations ({plan['iteration_ms']:.1f} ms each), "
          f"final tip error {1e3 * plan['final_tip_error_m']:.2f} mm, vehicle within "
          f"{1e3 * plan['max_station_error_m']:.1f} mm; open-loop replay tip error "
          f"{1e3 * summary['replay']['tip_error_max_m']:.2f} mm")
    return 0


def add_plan_command(subparsers: Any) -> None:
    """Register ``uvms plan`` on the ``uvms`` command line."""
    parser = subparsers.add_parser(
        "plan", help="plan a reach with Crocoddyl (FDDP), replay it, close it by MPC",
        description=__doc__.split("\n\n")[0] if __doc__ else None,
        epilog="example: uvms plan --out results/plan")
    add_arguments(parser)
    parser.set_defaults(handler=run_from_args)


def main(argv: Sequence[str] | None = None) -> int:
    """Run the study (``python sims/plan.py`` or ``uvms plan``)."""
    from uvms_pin.cli import main as uvms_main

    return uvms_main(["plan", *(argv if argv is not None else sys.argv[1:])])


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
