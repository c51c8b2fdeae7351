"""Exact forward sensitivities of a replay (joints prescribed, vehicle floating) to parameters.

A replay (:func:`uvms_pin.sim.simulate` with a prescribed joint motion, the run of
``uvms replay``) integrates the vehicle under the hybrid dynamics: the joints follow
the motion ``(q_j, v_j, a_j)(t)``, the vehicle rows of ``M a + h = tau`` give the
vehicle's acceleration under the constant thrust. For P model parameters theta this
module computes, at every output sample, the derivative of the vehicle's state with
respect to theta, exactly (no finite differences): ``dq_b`` (6, P), the perturbation
of the vehicle's configuration in Pinocchio's ``q (+) dq`` convention (a body twist
in {0}, linear first [m, rad] per unit of theta), and ``dv_b`` (6, P) [m/s, rad/s per
unit]. The joints are prescribed, so their tangent is zero.

**Parameter directions.** The compiled RNEA (``Core.inverse``) is linear in the
constants it reads at fixed kinematics (the rigid inertias; the fluid's rows ``M_A,J``,
``rho g V``, ``rho g V c_B``, ``g m``, ``g m c_G``, the strips' and lines' ``1/2 rho
C_D b``, the damping matrices). A parameter k moves them by ``d(constants)/d theta_k``;
its generalized force at (q, v, a) is

    d tau / d theta_k = core_k.inverse(q, v, a) + [dI a_1 + nu_1 x* (dI nu_1); 0],

with ``core_k`` a core on the model's kinematics with zero rigid inertias, zero
armature and the derivative of the fluid's coefficients (the geometry of the strips,
lines and damping laws the model's: :meth:`ParameterDirection.from_constants`), and
``dI`` (6, 6) the change of the root joint's rigid spatial inertia (root joint frame,
linear first) that the packed rows cannot express (the centre of mass moves the
inertia's off-diagonal blocks). The root's body force of the RNEA is ``f_1 = I_1 a_1 +
nu_1 x* (I_1 nu_1) + ...`` (Pinocchio's free flyer: ``nu_1 = v[:6]``, ``a_1 = a[:6]``
in the body frame, no bias acceleration; the core's gravity is a fluid wrench), so
``dI`` adds ``dI a_1 + nu_1 x* (dI nu_1)`` to the root's rows, ``nu x* f = (w x f,
v x f + w x n)`` for ``nu = (v, w)``, ``f = (f, n)``; the joint rows sum the forces of
the joints' own subtrees, which do not hold the root body: nothing
(tests/sim/test_sensitivities.py checks both against Pinocchio's RNEA).

**One stage.** At a stage (t_s, q_s, v_s) of RKMK4 with the joint parts prescribed,
``a_s = hybrid(q_s, v_s, a_j(t_s), thrust)``; differentiating the vehicle rows of
``M a + h = tau`` with a_j and the thrust fixed:

    M_bb da_b = -(dtau_b/dq_b dq_b + dtau_b/dv_b dv_b + C_b),

``dtau_b/dq_b``, ``dtau_b/dv_b`` (6, 6) the vehicle rows and columns of the
inverse-dynamics tangent (``Core.inverse_derivatives``, native/src/derivatives.hpp)
at (q_s, v_s, a_s), ``M_bb`` the vehicle block of M(q_s) (rigid and added), ``C_b``
(6, P) the vehicle rows of the parameter forces above.

**One step.** The chain rule through the four stages of the stepper's arithmetic
(:func:`uvms_pin.sim.integrators.rkmk4_step`), as
:func:`uvms_pin.sim.step_derivatives.rkmk4_step_derivatives_reference` does for free
dynamics, with the vehicle's tangent only: ``q_s = q (+) theta_s`` moves by
``d q_s = dIntegrate/dq dq + dIntegrate/dtheta d theta_s`` (the free flyer's 6 x 6
blocks ``Ad(exp6(theta))^-1`` and ``Jexp6(theta)``), the stage increments
``k = h Jr^-1(theta) v_b`` by ``dk = h (d(Jr^-1 w)/d theta d theta + Jr^-1 dv)``
(the Bernoulli series of :func:`uvms_pin.sim.step_derivatives.tangent_derivatives`),
and ``v_next = v + h (a1 + 2 a2 + 2 a3 + a4) / 6``. The P directions are carried
forward together (forward mode): the sensitivity after a step is ``S_(k+1) = A_k S_k
+ B_k`` with ``A_k`` (12, 12) the step's derivative in the vehicle's tangent and
``B_k`` (12, P) its derivative in theta, evaluated as one directional derivative per
column. ``S_0`` (12, P) is given (default zero; a parameter that moves the initial
attitude has a column there and no forces).

:func:`replay_sensitivities` runs the whole replay in one compiled call
(``Core.replay_sensitivities``, native/src/sensitivities.hpp), with the nominal states
of the compiled stepper (those of ``simulate``); :func:`replay_sensitivities_reference`
is its specification, step by step in Python from compiled single calls.
"""

from __future__ import annotations

import hashlib
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import pinocchio as pin
from numpy.typing import ArrayLike, NDArray

from uvms_pin._arrays import as_float_array
from uvms_pin.errors import (
    ModelMismatchError,
    SimulationArgumentError,
    SimulationError,
    StateError,
    UVMSError,
)
from uvms_pin.native import (
    BAD_ARRAY,
    DIVERGED,
    NOT_FINITE,
    NOT_POSITIVE_DEFINITE,
    OK,
    STAGE_ROTATION,
    STATUS,
    NativeCore,
)
from uvms_pin.native.packing import LAYOUT, FluidArrays, pack_model
from uvms_pin.sim.drive import Drive
from uvms_pin.sim.motion import JointMotion
from uvms_pin.sim.simulate_options import SimulateOptions
from uvms_pin.sim.step_derivatives import _C as SERIES_COEFFICIENTS
from uvms_pin.sim.step_derivatives import tangent_derivatives
from uvms_pin.system import UVMS

__all__ = [
    "ParameterDirection",
    "SensitivityRun",
    "direction_constants",
    "kinematics_key",
    "parameter_forces",
    "replay_sensitivities",
    "replay_sensitivities_reference",
    "root_inertia_force",
]

FloatArray = NDArray[np.float64]

#: The fields of each packed row kind that the laws are linear in (at fixed geometry):
#: a direction takes these from the derivative and every other field from the model.
LINEAR_FIELDS: dict[str, tuple[str, ...]] = {
    "joint_fluid": tuple(LAYOUT["joint_fluid"]["fields"]),
    "strip": ("coef",),
    "line": ("coef",),
    "damping": ("linear", "quadratic", "forward"),
}
_ROWS = {"joint_fluid": "joint_fluid", "strip": "strips", "line": "lines", "damping": "damping"}
_INDEX_FIELDS = ("strip_start", "line_start", "damping_joint")


def _merged_rows(kind: str, nominal: FloatArray, derivative: FloatArray) -> FloatArray:
    """The rows of a direction: the linear fields of ``derivative``, the rest nominal."""
    out = np.array(nominal, dtype=np.float64, copy=True)
    for name, (offset, width) in LAYOUT[kind]["fields"].items():
        part = derivative[:, offset:offset + width]
        if name in LINEAR_FIELDS[kind]:
            out[:, offset:offset + width] = part
        elif np.any(part != 0.0):
            raise SimulationArgumentError(
                f"the direction moves the {kind} field {name!r} (geometry, not a "
                "coefficient the laws are linear in): not a linear parameter direction")
    return out


def direction_constants(nominal: FluidArrays, derivative: FluidArrays) -> FluidArrays:
    """The constants of a direction core: ``derivative``'s coefficients, ``nominal``'s rest.

    Args:
        nominal: The model's packed constants (``uvms.core.constants``).
        derivative: ``d(constants)/d theta`` with the same rows (e.g. the difference of
            two models' packed constants divided by the parameter's change); its
            geometry fields (strip points and directions, line geometry, damping
            placements) must be zero, its flags and current are not read.

    Raises:
        SimulationArgumentError: for rows of other sizes (a parameter that adds or
            removes a strip, line or damping law) or a geometry field that moves.
    """
    if not isinstance(derivative, FluidArrays):
        raise SimulationArgumentError(f"a direction's d_constants must be FluidArrays (the "
                                      f"model's rows), got {type(derivative).__name__}")
    for name in _INDEX_FIELDS:
        if not np.array_equal(getattr(nominal, name), getattr(derivative, name)):
            raise SimulationArgumentError(f"the direction's {name} differs from the model's: "
                                          "the derivative must have the model's rows")
    rows = {}
    for kind, attr in _ROWS.items():
        a = getattr(nominal, attr)
        try:
            d = as_float_array(f"the direction's {attr}", getattr(derivative, attr))
        except StateError as exc:
            raise SimulationArgumentError(str(exc)) from None
        if a.shape != d.shape or not np.all(np.isfinite(d)):
            raise SimulationArgumentError(f"the direction's {attr} must be finite with the "
                                          f"model's shape {a.shape}, got {d.shape}")
        rows[attr] = _merged_rows(kind, a, d)
    return FluidArrays(
        added_mass=nominal.added_mass, drag=nominal.drag, buoyancy=nominal.buoyancy,
        gravity=nominal.gravity, current_W=nominal.current_W, joint_fluid=rows["joint_fluid"],
        strip_start=nominal.strip_start, strips=rows["strips"], line_start=nominal.line_start,
        lines=rows["lines"], damping_joint=nominal.damping_joint, damping=rows["damping"])


def kinematics_key(model: pin.Model) -> str:
    """A fingerprint of ``model``'s joints and placements (what a direction core shares).

    The SHA-256 of the packed parents, joint types, axes and placements
    (:func:`uvms_pin.native.packing.pack_model`), in hex.
    """
    arrays = pack_model(model)
    digest = hashlib.sha256()
    for a in (arrays.parents, arrays.joint_types, arrays.axes, arrays.placements):
        digest.update(np.ascontiguousarray(a).tobytes())
    return digest.hexdigest()


def _massless(model: pin.Model) -> pin.Model:
    """``model``'s kinematics with zero rigid inertias and zero armature."""
    out = pin.Model(model)
    for j in range(1, out.njoints):
        out.inertias[j] = pin.Inertia.Zero()
    out.armature = np.zeros(out.nv)
    return out


@dataclass(frozen=True)
class ParameterDirection:
    """One parameter's direction in the model's constants (module docstring).

    Attributes:
        name: The parameter's name (for messages and results).
        core: A compiled core on the model's kinematics with zero rigid inertias and
            armature and the derivative of the fluid's coefficients
            (:meth:`from_constants` builds it); None: the parameter moves no packed
            constant. Its ``inverse(q, v, a)`` is the parameter's generalized force
            [N, N m per unit of theta] without the root term.
        root_inertia: ``dI_root / d theta`` (6, 6) in the root joint's frame, linear
            first [kg, kg m, kg m^2 per unit], symmetric; None: no change of the root's
            rigid inertia.
        kinematics: :func:`kinematics_key` of the model the core was built on (set by
            :meth:`from_constants`; a run refuses a direction of other kinematics), or
            None (not checked beyond the core's sizes).

    Raises:
        SimulationArgumentError: for a root inertia that is not a finite symmetric 6 x 6
            array, or a name that is not a string.
    """

    name: str
    core: Any = None
    root_inertia: FloatArray | None = None
    kinematics: str | None = None

    def __post_init__(self) -> None:
        if not isinstance(self.name, str):
            raise SimulationArgumentError(f"a parameter direction's name must be a string, "
                                          f"got {self.name!r}")
        if self.root_inertia is None:
            return
        try:
            dI = as_float_array(f"{self.name}: root_inertia", self.root_inertia)
        except StateError as exc:
            raise SimulationArgumentError(str(exc)) from None
        if dI.shape != (6, 6) or not np.all(np.isfinite(dI)) or not np.allclose(
                dI, dI.T, rtol=0.0, atol=1e-12 * (1.0 + float(np.abs(dI).max()))):
            raise SimulationArgumentError(
                f"{self.name}: root_inertia must be a finite symmetric (6, 6) array "
                f"[kg, kg m, kg m^2 per unit], got shape {dI.shape}")
        object.__setattr__(self, "root_inertia", np.ascontiguousarray(dI))

    @classmethod
    def from_constants(cls, name: str, uvms: UVMS, d_constants: FluidArrays,
                       root_inertia: ArrayLike | None = None) -> ParameterDirection:
        """The direction of ``d_constants = d(uvms.core.constants)/d theta``.

        Builds ``core`` from :func:`direction_constants` (the coefficients of
        ``d_constants``, the model's geometry, flags and current) on ``uvms.model``'s
        kinematics with zero rigid inertias and armature.

        Args:
            name: The parameter's name.
            uvms: The system.
            d_constants: The derivative of the model's packed constants (same rows).
            root_inertia: ``dI_root / d theta`` (6, 6), or None.

        Raises:
            SimulationArgumentError: as :func:`direction_constants`, and for a bad
                ``root_inertia``.
        """
        constants = direction_constants(uvms.core.constants, d_constants)
        return cls(name, NativeCore(_massless(uvms.model), constants),
                   None if root_inertia is None else np.asarray(root_inertia),
                   kinematics_key(uvms.model))


@dataclass(frozen=True)
class SensitivityRun:
    """A replay's nominal samples and their sensitivities (module docstring).

    Attributes:
        t: Sample times (N,) [s], those of ``simulate(..., output_dt=...)``.
        q: Nominal configurations (N, nq).
        v: Nominal velocities (N, nv) [m/s, rad/s].
        dq: ``d q_b / d theta`` (N, 6, P): the vehicle's configuration tangent
            (``q (+) dq``, a body twist in {0}, linear first) [m, rad per unit].
        dv: ``d v[:6] / d theta`` (N, 6, P) [m/s, rad/s per unit].
        names: The parameters' names (P,).
    """

    t: FloatArray
    q: FloatArray
    v: FloatArray
    dq: FloatArray
    dv: FloatArray
    names: tuple[str, ...] = field(default=())


def root_inertia_force(dI: FloatArray, nu: FloatArray, a: FloatArray) -> FloatArray:
    """``dI a + nu x* (dI nu)`` (6,): the root rows of a change dI of its rigid inertia.

    Args:
        dI: Change of the root's spatial inertia (6, 6), root joint frame, linear first.
        nu: The root's twist ``v[:6]`` (6,) [m/s, rad/s] in its body frame.
        a: The root's acceleration ``a[:6]`` (6,) [m/s^2, rad/s^2] in its body frame.

    Returns:
        The generalized force's root rows [N, N m per unit]; ``nu x* f = (w x f, v x f
        + w x n)`` for ``nu = (v, w)`` and ``f = (f, n)``.
    """
    f = dI @ nu
    out = dI @ a
    out[:3] += np.cross(nu[3:], f[:3])
    out[3:] += np.cross(nu[:3], f[:3]) + np.cross(nu[3:], f[3:])
    return out


def parameter_forces(directions: Sequence[ParameterDirection], q: FloatArray, v: FloatArray,
                     a: FloatArray) -> FloatArray:
    """``d tau / d theta`` (nv, P) at (q, v, a), kinematics held [N, N m per unit].

    Column k: ``directions[k].core.inverse(q, v, a)`` plus the root term
    :func:`root_inertia_force` in its first 6 rows (module docstring).

    Args:
        directions: The P directions.
        q: Configuration (nq,) (a unit quaternion).
        v: Velocity (nv,) [m/s, rad/s].
        a: Acceleration (nv,) [m/s^2, rad/s^2].

    Raises:
        SimulationError: when a direction core refuses the state (its status named).
    """
    q, v, a = (np.ascontiguousarray(x, dtype=np.float64) for x in (q, v, a))
    out = np.zeros((v.shape[0], len(directions)))
    tau = np.empty(v.shape[0])
    for k, d in enumerate(directions):
        if d.core is not None:
            status = d.core.inverse(q, v, a, tau)
            if status != OK:
                raise SimulationError(f"parameter {d.name!r}: its core's inverse dynamics "
                                      f"returned {STATUS[int(status)]}")
            out[:, k] = tau
        if d.root_inertia is not None:
            out[:6, k] += root_inertia_force(d.root_inertia, v[:6], a[:6])
    return out


# ----------------------------------------------------------------------- the run
@dataclass(frozen=True)
class _Replay:
    """The checked inputs of one sensitivity run."""

    uvms: UVMS
    drive: Drive
    q: FloatArray
    v: FloatArray
    S: FloatArray  # (12, P)
    n_steps: int
    h: float
    every: int
    thrust: FloatArray
    directions: tuple[ParameterDirection, ...]

    @property
    def sample_steps(self) -> NDArray[np.int64]:
        """Steps after which a sample is kept: 0, every multiple of every, the last."""
        k = np.arange(self.n_steps + 1)
        return k[(k % self.every == 0) | (k == self.n_steps)]


def _checked_directions(uvms: UVMS, directions: Sequence[ParameterDirection]
                        ) -> tuple[ParameterDirection, ...]:
    out = tuple(directions)
    key = kinematics_key(uvms.model) if any(d.kinematics for d in out
                                            if isinstance(d, ParameterDirection)) else None
    for k, d in enumerate(out):
        if not isinstance(d, ParameterDirection):
            raise SimulationArgumentError(f"directions[{k}] must be a ParameterDirection, "
                                          f"got {type(d).__name__}")
        core = d.core
        if core is None:
            continue
        shape = (getattr(core, "nq", None), getattr(core, "nv", None),
                 getattr(core, "njoints", None))
        if not callable(getattr(core, "inverse", None)) or shape != (
                uvms.nq, uvms.nv, uvms.model.njoints):
            raise ModelMismatchError(
                f"parameter {d.name!r}: its core has (nq, nv, njoints) = {shape}, the model "
                f"{(uvms.nq, uvms.nv, uvms.model.njoints)}: build it from this model "
                "(ParameterDirection.from_constants)")
        if d.kinematics is not None and d.kinematics != key:
            raise ModelMismatchError(
                f"parameter {d.name!r}: its core was built on other kinematics (joints or "
                "placements) than the model's: build it from this model "
                "(ParameterDirection.from_constants)")
    return out


def _initial_sensitivity(S0: ArrayLike | None, P: int) -> FloatArray:
    if S0 is None:
        return np.zeros((12, P))
    S = np.array(as_float_array("S0", S0), dtype=np.float64, order="C")
    if S.shape != (12, P):
        raise StateError(f"S0 must be (12, {P}): d(dq_b; dv_b)/d theta of the {P} "
                         f"parameters, got shape {S.shape}")
    if not np.all(np.isfinite(S)):
        raise StateError("S0 must be finite")
    return S


def _prepare(uvms: UVMS, q0: ArrayLike, motion: JointMotion, duration: float,
             directions: Sequence[ParameterDirection], dt: float, output_dt: float,
             S0: ArrayLike | None, thrust: ArrayLike | None, max_speed: float) -> _Replay:
    """The checked run: simulate's grid and initial state (v0 None: the vehicle at rest)."""
    if motion is None:
        raise SimulationArgumentError("a replay needs a prescribed joint motion")
    options = SimulateOptions(duration, method="rk4", dt=dt, output_dt=output_dt,
                              max_speed=max_speed, prescribed=True)
    n_steps, h, every = options.fixed_grid
    if thrust is not None and callable(thrust):
        raise SimulationArgumentError("thrust must be a constant (6,) [N, N m] here")
    joints = np.shape(motion.positions(0.0))
    if joints != (uvms.nv - 6,):
        raise SimulationArgumentError(f"the motion drives {joints} joint positions; the model "
                                      f"has {uvms.nv - 6} joints")
    drive = Drive(uvms, None, thrust, motion, options.max_speed)
    q = uvms.check_configuration(q0)
    dirs = _checked_directions(uvms, directions)
    S = _initial_sensitivity(S0, len(dirs))
    q, v = drive.constrain(0.0, q, np.zeros(uvms.nv))
    drive.check(0.0, q, v)
    f_b = np.zeros(6) if drive.constant_thrust is None else drive.constant_thrust
    return _Replay(uvms, drive, q, v, S, n_steps, h, every, f_b, dirs)


def _result(run: _Replay, Q: FloatArray, V: FloatArray, DQ: FloatArray,
            DV: FloatArray) -> SensitivityRun:
    return SensitivityRun(t=run.sample_steps * run.h, q=Q, v=V, dq=DQ, dv=DV,
                          names=tuple(d.name for d in run.directions))


def replay_sensitivities(uvms: UVMS, q0: ArrayLike, motion: JointMotion, duration: float,
                         directions: Sequence[ParameterDirection], *, dt: float = 0.01,
                         output_dt: float = 0.05, S0: ArrayLike | None = None,
                         thrust: ArrayLike | None = None,
                         max_speed: float = 1.0e3) -> SensitivityRun:
    """A replay and its exact sensitivities to P parameters, in one compiled call.

    The run of ``simulate(uvms, q0, None, duration, motion=motion, dt=dt,
    output_dt=output_dt, thrust=thrust)``: ``n_steps`` RKMK4 steps of ``h = duration /
    n_steps`` (dt shortened to whole steps), a sample every ``round(output_dt / dt)``
    steps and at the end; the vehicle starts at rest, the joints at the motion's
    positions and velocities at 0. The nominal states are the compiled stepper's
    (bit for bit those of ``simulate``); the sensitivities follow the module
    docstring, in ``Core.replay_sensitivities`` (native/src/sensitivities.hpp).

    Args:
        uvms: The system.
        q0: Initial configuration (nq,) (its joint part replaced by the motion at 0).
        motion: The prescribed joint motion: a
            :class:`~uvms_pin.sim.sampled_motion.SampledJointMotion` or
            :class:`~uvms_pin.sim.motion.QuinticWaypoints` of the model's joints.
        duration: Simulated time [s], > 0.
        directions: The P parameter directions.
        dt: Step [s].
        output_dt: Sampling interval [s] (rounded to a multiple of dt).
        S0: ``d(dq_b; dv_b)/d theta`` at t = 0, (12, P) [m, rad, m/s, rad/s per unit];
            default zeros.
        thrust: Constant thruster resultant ``[R_C0; T_C0]`` in {0} (6,) [N, N m];
            default zero.
        max_speed: Largest accepted |v| entry [m/s or rad/s] (simulate's default).

    Returns:
        The :class:`SensitivityRun` at the sample times.

    Raises:
        SimulationArgumentError: for a bad duration, dt or output_dt, no motion, a
            motion the compiled stepper does not run, a thrust law, or a bad direction.
        ModelMismatchError: for a direction core of another model.
        StateError: for a bad q0, thrust or S0 (shape, not finite).
        SimulationError: when the run diverges (its time in ``.time``), or a stage
            turns the vehicle by 2 rad or more (a dt far too large).
    """
    run = _prepare(uvms, q0, motion, duration, directions, dt, output_dt, S0, thrust,
                   max_speed)
    plan = run.drive.compiled_plan()
    if plan is None:
        raise SimulationArgumentError(
            f"the compiled replay runs a SampledJointMotion or QuinticWaypoints of the "
            f"model's {uvms.nv - 6} joints, got {type(motion).__name__}: use "
            "replay_sensitivities_reference")
    _, _, times, points = plan
    nq, nv, P = uvms.nq, uvms.nv, len(run.directions)
    rows = run.sample_steps.size
    Q, V = np.empty((rows, nq)), np.empty((rows, nv))
    DQ, DV = np.empty((rows, 6, P)), np.empty((rows, 6, P))
    Q[0], V[0], DQ[0], DV[0] = run.q, run.v, run.S[:6], run.S[6:]
    cores = [d.core for d in run.directions if d.core is not None]
    core_columns = np.array([k for k, d in enumerate(run.directions) if d.core is not None],
                            dtype=np.int64)
    root_columns = np.array([k for k, d in enumerate(run.directions)
                             if d.root_inertia is not None], dtype=np.int64)
    roots = np.array([run.directions[k].root_inertia for k in root_columns],
                     dtype=np.float64).reshape(-1, 6, 6)
    q, v, S = run.q.copy(), run.v.copy(), run.S.copy()
    status, done, kept = uvms.core.core.replay_sensitivities(
        q, v, S, run.h, run.n_steps, run.thrust, times, points, float(max_speed),
        SERIES_COEFFICIENTS, cores, core_columns, roots, root_columns, run.every, Q[1:], V[1:],
        DQ[1:], DV[1:])
    _raise_for(status, done * run.h, q, v)
    if kept != rows - 1:  # pragma: no cover - the loop's own rule
        raise UVMSError(f"internal: the compiled replay kept {kept} samples, not {rows - 1}")
    return _result(run, Q, V, DQ, DV)


def _raise_for(status: int, t: float, q: FloatArray, v: FloatArray) -> None:
    """The error of a compiled run's status (none for OK)."""
    if status == OK:
        return
    where = (f"at t = {t:.6g} s; q = {np.array2string(q, precision=4)}, "
             f"v = {np.array2string(v, precision=4)}")
    if status == DIVERGED:
        raise SimulationError(f"the replay diverged (non-finite state or a speed above "
                              f"max_speed) {where}", time=t)
    if status == STAGE_ROTATION:
        raise SimulationError(f"a stage turns the vehicle by 2 rad or more {where}: use a "
                              "smaller dt", time=t)
    if status == NOT_FINITE:
        raise SimulationError(f"the sensitivities overflow {where}", time=t)
    if status == NOT_POSITIVE_DEFINITE:
        raise SimulationError(f"the vehicle's mass matrix is not positive-definite {where}",
                              time=t)
    if status == BAD_ARRAY:
        raise UVMSError("internal: the compiled replay refused its arrays")
    raise SimulationError(f"the replay failed ({STATUS[int(status)]}) {where}", time=t)


# ---------------------------------------------------------------- the reference
def _stage_acceleration_derivative(run: _Replay, q: FloatArray, w: FloatArray, a: FloatArray,
                                   dq: FloatArray, dw: FloatArray) -> FloatArray:
    """``da_b`` (6, P) at a stage: ``-M_bb^-1 (Dq dq + Dv dw + C_b)`` (module docstring)."""
    fast = run.uvms.core
    derivatives = fast.inverse_derivatives_unguarded(q, w, a)
    M = fast.mass_matrix_unguarded(q)
    if derivatives is None or M is None:
        raise SimulationError("the core refused a stage of the replay", time=None)
    Dq, Dv = derivatives
    rhs = Dq[:6, :6] @ dq + Dv[:6, :6] @ dw + parameter_forces(run.directions, q, w, a)[:6]
    return -np.linalg.solve(M[:6, :6], rhs)


def _reference_step(run: _Replay, k: int, q: FloatArray, v: FloatArray, Sq: FloatArray,
                    Sv: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
    """One RKMK4 step from (q, v) at t = k h and its sensitivities (Sq, Sv) (6, P)."""
    model, h, drive = run.uvms.model, run.h, run.drive
    t = k * h

    def stage(ts: float, theta: FloatArray, d_theta: FloatArray, w: FloatArray,
              dw: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]:
        """The stage's (constrained) velocity, acceleration and ``da_b``."""
        q_s, w = drive.constrain(ts, pin.integrate(model, q, theta), w)
        J0 = pin.dIntegrate(model, q, theta, pin.ARG0)[:6, :6]
        J1 = pin.dIntegrate(model, q, theta, pin.ARG1)[:6, :6]
        a = drive.evaluate(ts, q_s, w)[0]
        return w, a, _stage_acceleration_derivative(run, q_s, w, a, J0 @ Sq + J1 @ d_theta, dw)

    def rate(theta: FloatArray, d_theta: FloatArray, w: FloatArray, dw: FloatArray
             ) -> tuple[FloatArray, FloatArray]:
        """``h Jr^-1(theta) w`` (integrators._tangent) and its derivative (6, P)."""
        T_w, T_theta = tangent_derivatives(theta[:6], w[:6])
        out = w.copy()
        out[:6] = pin.Jlog6(pin.exp6(theta[:6])) @ w[:6]
        return h * out, h * (T_theta @ d_theta + T_w @ dw)

    zero = np.zeros_like(Sq)
    v1, a1, da1 = stage(t, np.zeros(run.uvms.nv), zero, v, Sv)
    k1, dk1 = h * v1, h * Sv
    v2, a2, da2 = stage(t + 0.5 * h, 0.5 * k1, 0.5 * dk1, v1 + 0.5 * h * a1,
                        Sv + 0.5 * h * da1)
    k2, dk2 = rate(0.5 * k1, 0.5 * dk1, v2, Sv + 0.5 * h * da1)
    v3, a3, da3 = stage(t + 0.5 * h, 0.5 * k2, 0.5 * dk2, v1 + 0.5 * h * a2,
                        Sv + 0.5 * h * da2)
    k3, dk3 = rate(0.5 * k2, 0.5 * dk2, v3, Sv + 0.5 * h * da2)
    v4, a4, da4 = stage(t + h, k3, dk3, v1 + h * a3, Sv + h * da3)
    k4, dk4 = rate(k3, dk3, v4, Sv + h * da3)
    theta = (k1 + 2.0 * k2 + 2.0 * k3 + k4) / 6.0
    d_theta = (dk1 + 2.0 * dk2 + 2.0 * dk3 + dk4) / 6.0
    q_next = pin.integrate(model, q, theta)
    v_next = v1 + h * (a1 + 2.0 * a2 + 2.0 * a3 + a4) / 6.0
    Sq_next = (pin.dIntegrate(model, q, theta, pin.ARG0)[:6, :6] @ Sq
               + pin.dIntegrate(model, q, theta, pin.ARG1)[:6, :6] @ d_theta)
    Sv_next = Sv + h * (da1 + 2.0 * da2 + 2.0 * da3 + da4) / 6.0
    q_next, v_next = drive.constrain(t + h, q_next, v_next)
    drive.check(t + h, q_next, v_next)
    return q_next, v_next, Sq_next, Sv_next


def replay_sensitivities_reference(uvms: UVMS, q0: ArrayLike, motion: JointMotion,
                                   duration: float, directions: Sequence[ParameterDirection],
                                   *, dt: float = 0.01, output_dt: float = 0.05,
                                   S0: ArrayLike | None = None, thrust: ArrayLike | None = None,
                                   max_speed: float = 1.0e3) -> SensitivityRun:
    """:func:`replay_sensitivities` in Python, step by step: its specification.

    The same arguments, grid, result and errors (any :class:`JointMotion`). Each step
    is :func:`uvms_pin.sim.integrators.rkmk4_step`'s arithmetic on the drive's
    right-hand side (the compiled hybrid algorithm through
    :meth:`uvms_pin.UVMS.prescribed_joint_dynamics`), each stage's ``da_b`` from
    ``Core.inverse_derivatives``, ``Core.mass_matrix`` and :func:`parameter_forces`
    (single compiled calls), the stage map's derivative from
    :func:`~uvms_pin.sim.step_derivatives.tangent_derivatives` and Pinocchio's
    ``dIntegrate`` (module docstring). Its nominal states equal the compiled ones to
    round-off.
    """
    run = _prepare(uvms, q0, motion, duration, directions, dt, output_dt, S0, thrust,
                   max_speed)
    keep = set(run.sample_steps.tolist())
    q, v, Sq, Sv = run.q, run.v, run.S[:6].copy(), run.S[6:].copy()
    Q, V, DQ, DV = [q], [v], [Sq], [Sv]
    for k in range(run.n_steps):
        q, v, Sq, Sv = _reference_step(run, k, q, v, Sq, Sv)
        if k + 1 in keep:
            Q.append(q)
            V.append(v)
            DQ.append(Sq)
            DV.append(Sv)
    return _result(run, np.array(Q), np.array(V), np.array(DQ), np.array(DV))
