"""The reach as an optimal control problem: the plant, the start, the tip, FDDP's solution."""

from __future__ import annotations

import time
from dataclasses import dataclass
from functools import lru_cache
from typing import Any

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from hydrodynamics import Fluid
from uvms_pin.studies.plan.config import MODEL, TIP_NAME, PlanConfig, PlanError
from uvms_pin.system import UVMS

__all__ = ["build_plant", "ReachProblem", "PlanSolution", "initial_guess", "solve_plan",
           "start_joint_angles", "start_state", "tip_positions"]


FloatArray = NDArray[np.float64]


def import_crocoddyl() -> Any:
    try:
        from uvms_pin.control import crocoddyl as croc_model
    except ImportError as exc:
        raise PlanError(f"uvms plan needs crocoddyl: {exc}") from None
    return croc_model


@lru_cache(maxsize=4)
def _default_joint_names(model: str, package_paths: tuple[tuple[str, str], ...],
                         xacro_args: tuple[tuple[str, str], ...],
                         trust_xacro: bool, fluid_density: float) -> tuple[str, ...]:
    """The joints a model leaves free with its default locks (``locked_joints=None``).

    Read in the plan's water, as :func:`build_plant` reads it (a file whose plugin
    blocks disagree on the density loads only with the density given).
    """
    fluid = Fluid(rho=fluid_density, current=(0.0, 0.0, 0.0))
    return UVMS.from_urdf(model, fluid=fluid, package_paths=dict(package_paths),
                          xacro_args=dict(xacro_args), trust_xacro=trust_xacro).joint_names


def build_plant(config: PlanConfig, *, with_current: bool = True) -> UVMS:
    """The model (default the bundled BlueROV2 Heavy + Alpha 5) in the study's water.

    Its joints are locked as ``config.locked_joints`` says (the file's own locks always).

    Raises:
        PlanError: for a model without ``config.tip_link`` or whose free joints do not
            match ``config.start_joints`` (:func:`start_joint_angles`).
        URDFError: for a model that cannot be read or a joint that cannot be locked.
    """
    current = config.current if with_current else (0.0, 0.0, 0.0)
    uvms = UVMS.from_urdf(config.model, fluid=Fluid(rho=config.fluid_density, current=current),
                          package_paths=dict(config.package_paths),
                          xacro_args=dict(config.xacro_args), trust_xacro=config.trust_xacro,
                          locked_joints=config.locked_joints)
    if config.tip_link not in uvms.description.links:
        raise PlanError(f"model '{config.model}': no link '{config.tip_link}' for the jaw tip "
                        f"(the plan is set up for {MODEL})")
    start_joint_angles(uvms, config)
    return uvms


def start_joint_angles(uvms: UVMS, config: PlanConfig) -> FloatArray:
    """The start angle of each joint of ``uvms`` (its q[7:]) [rad or m].

    ``config.start_joints`` lists the joints the model's default locks leave free, in
    their order (the Alpha 5's axes e, d, c, b); with ``config.locked_joints`` given,
    each of ``uvms``'s joints takes the angle listed for it by name.

    Raises:
        PlanError: when the count does not match, or when a joint of ``uvms`` has no
            start angle (one the default locks hold, freed by ``locked_joints``).
    """
    start = np.array(config.start_joints)
    names = (uvms.joint_names if config.locked_joints is None else _default_joint_names(
        config.model, config.package_paths, config.xacro_args, config.trust_xacro,
        config.fluid_density))
    if len(names) != len(start):
        raise PlanError(f"model '{config.model}': {len(names)} joints, the plan's start "
                        f"pose has {len(start)} (it is set up for {MODEL})")
    listed = dict(zip(names, start, strict=True))
    missing = [name for name in uvms.joint_names if name not in listed]
    if missing:
        raise PlanError(f"model '{config.model}': joint(s) {missing} have no start angle "
                        f"(the plan's start pose lists {list(names)}): the default locks "
                        "hold them, and locked_joints (--lock) replaces the default locks; "
                        "lock them too")
    return np.array([listed[name] for name in uvms.joint_names])


def start_state(uvms: UVMS, config: PlanConfig) -> FloatArray:
    """x0: the vehicle at the origin, level, at rest; the arm at its start angles.

    The start angles: :func:`start_joint_angles` (a locked joint stays at its lock).
    """
    q0 = uvms.neutral()
    q0[7:] = start_joint_angles(uvms, config)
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
        rigid_peer: Build the same problem (state, costs, actuation, knots) on Crocoddyl's
            compiled rigid ``DifferentialActionModelFreeFwdDynamics`` instead (no fluid):
            the benchmark's peer (uvms_pin/benchmarks/ocp.py).
    """

    def __init__(self, uvms: UVMS, config: PlanConfig, x0: FloatArray, knots: int, dt: float,
                 target: FloatArray, station: FloatArray,
                 tip_references: FloatArray | None = None, rigid_peer: bool = False):
        import crocoddyl

        croc = import_crocoddyl()
        self.state = croc.multibody_state(uvms, {TIP_NAME: (config.tip_link, config.tip_xyz)})
        tip_id = self.state.pinocchio.getFrameId(TIP_NAME)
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
                crocoddyl.ResidualModelState(self.state, station, nu)), 1.0)
            if terminal or reference is not None:
                residual = crocoddyl.ResidualModelFrameTranslation(
                    self.state, tip_id, target if reference is None else reference, nu)
                self.tip_residuals.append(residual)
                c.addCost("tip", crocoddyl.CostModelResidual(self.state, residual),
                          config.w_tip if terminal else config.w_track)
            if not terminal:
                c.addCost("effort", crocoddyl.CostModelResidual(
                    self.state, crocoddyl.ResidualModelControl(self.state, nu)),
                    config.w_effort)
            return c

        def integrated(terminal: bool, reference: FloatArray | None) -> Any:
            if rigid_peer:  # the benchmark's peer: Crocoddyl's rigid model, no fluid
                dam = crocoddyl.DifferentialActionModelFreeFwdDynamics(
                    self.state, self.actuation.model(self.state), costs(terminal, reference))
            else:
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
    # copies while the list lives: Crocoddyl's returned arrays view memory that goes
    # with the list it returns
    return xs, [np.array(u) for u in reach.problem.quasiStatic(xs[:-1])]


def solve_plan(config: PlanConfig, plant: UVMS | None = None) -> PlanSolution:
    """Plan the reach with FDDP from :func:`initial_guess` (module docstring).

    The planner's model is the plant's, with the current.
    """
    uvms = plant if plant is not None else build_plant(config)
    x0 = start_state(uvms, config)
    model, tip_id = tip_model(uvms, config)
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


def tip_model(uvms: UVMS, config: PlanConfig) -> tuple[pin.Model, int]:
    model = import_crocoddyl().multibody_state(
        uvms, {TIP_NAME: (config.tip_link, config.tip_xyz)}).pinocchio
    return model, int(model.getFrameId(TIP_NAME))
