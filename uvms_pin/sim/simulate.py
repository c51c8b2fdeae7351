"""Simulate a UVMS: free dynamics under a torque law, or a prescribed arm motion.

``simulate(uvms, q0, v0, duration, ...)`` integrates ``M a + h = tau`` on the
configuration manifold and returns a :class:`~uvms_pin.sim.trajectory.Trajectory`
sampled every ``output_dt``. Two ways to drive the system:

* ``controller(t, q, v[, sensors]) -> u``: a controller sampled at the control
  rate. It is called **exactly once per control period** (``control_dt``, default
  ``dt``), at the period's start, with the time, the state and (when it takes a
  fourth argument) the :class:`~uvms_pin.sim.sensors.SensorReading`; its output is
  held over the period (a zero-order hold) by a loop over
  :meth:`uvms_pin.sim.simulator.Simulator.step` (docs/control.md). ``u`` is the
  generalized force (nv,) or, with ``actuation="thrusters"``, the thruster
  commands and joint torques; and/or
  ``thrust(t, q, v) -> [R_C0; T_C0]`` (6,) or a constant (6,), the thruster
  resultant in the vehicle frame (eq. 40.11) (with a controller, also sampled once
  per control period).
* ``motion``: a prescribed joint trajectory (positions, velocities and
  accelerations of time, see :mod:`uvms_pin.sim.motion`). The joints follow it
  exactly; the vehicle floats free under the partial dynamics
  (:meth:`uvms_pin.UVMS.prescribed_joint_dynamics`); ``tau`` records the joint
  torques that realize the motion.

Joint limits (:mod:`uvms_pin.sim.joint_limits`): ``joint_limits="stop"`` (an
inelastic stop after each step, the default, as the Simulator's), ``"error"`` or
``"ignore"``; a prescribed motion and the ``"adaptive"`` method ignore them. Contact
onsets are in ``trajectory.joint_limit_events``. The step, the joint-limit mode and
the actuation default to the Simulator's (:mod:`uvms_pin.sim.defaults`).

A fixed-step run the compiled loop covers (``_Run.compiled_plan``) records arrays: the
loop keeps the states of the sample instants and one compiled batch computes their
quantities (:mod:`uvms_pin.sim.recording`); the Python loop records sample by sample
with the same single calls (``_Run.sample``).

A diverging run (non-finite state, or a speed above ``max_speed``) stops with a
:class:`~uvms_pin.errors.SimulationError` that says when and in which state, and
carries the trajectory computed so far (``error.trajectory``). Ctrl-C raises
:class:`SimulationInterrupted`, which carries it too.
"""

from __future__ import annotations

import inspect
import math
from collections.abc import Callable
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray
from tqdm import tqdm

from uvms_pin import native
from uvms_pin._arrays import as_float_array, as_vector
from uvms_pin._threads import max_threads
from uvms_pin.dynamics.options import TERMS
from uvms_pin.errors import SimulationArgumentError, SimulationError, StateError, UVMSError
from uvms_pin.limits import MAX_SAMPLES
from uvms_pin.sim import defaults
from uvms_pin.sim.divergence import explain_divergence
from uvms_pin.sim.integrators import ChartIntegrator, rkmk4_step
from uvms_pin.sim.joint_limits import (
    JOINT_LIMIT_MODES,
    ContactTracker,
    JointLimitError,
    limit_arrays,
    limit_error,
    stop_at_limits,
)
from uvms_pin.sim.motion import JointMotion, QuinticWaypoints
from uvms_pin.sim.recording import SampleRecorder, single_sample
from uvms_pin.sim.sampled_motion import SampledJointMotion
from uvms_pin.sim.sensors import SensorConfig
from uvms_pin.sim.simulator import Simulator
from uvms_pin.sim.trajectory import Trajectory, trajectory_meta
from uvms_pin.system import UVMS

__all__ = ["simulate", "SimulationInterrupted", "METHODS", "trajectory_meta"]

FloatArray = NDArray[np.float64]
TorqueLaw = Callable[[float, FloatArray, FloatArray], ArrayLike]
METHODS = ("rk4", "adaptive")
_CHUNK = 2000  # longest run of compiled steps between two returns to Python


class SimulationInterrupted(SimulationError):
    """The run was interrupted (Ctrl-C); ``trajectory`` holds what was computed."""


def _check_positive(name: str, value: float) -> float:
    x = float(value)
    if not (math.isfinite(x) and x > 0.0):
        raise SimulationArgumentError(f"{name} must be finite and > 0, got {value!r}")
    return x


class _Run:
    """One simulation: the dynamics closure, sampling and bookkeeping."""

    def __init__(
        self,
        uvms: UVMS,
        controller: TorqueLaw | None,
        thrust: TorqueLaw | ArrayLike | None,
        motion: JointMotion | None,
        max_speed: float,
        joint_torques: ArrayLike | None = None,
    ):
        self.uvms = uvms
        self.controller = controller
        self.motion = motion
        self.max_speed = max_speed
        self.nv = uvms.nv
        self.constant_thrust: FloatArray | None = None
        if thrust is None or callable(thrust):
            self.thrust = thrust
        else:
            try:
                constant = as_vector("thrust", thrust, 6).copy()  # contiguous, owned
            except StateError as exc:
                raise StateError(f"thrust must be a callable or 6 finite numbers: {exc}"
                                 ) from None
            self.constant_thrust = constant
            self.thrust = lambda t, q, v: constant
        if motion is not None and controller is not None:
            raise SimulationArgumentError("give either a controller (torque law) or a prescribed "
                                  "motion, not both; use thrust= to drive the vehicle")
        self.joint_torques: FloatArray | None = None
        if joint_torques is not None:
            if motion is not None:
                raise SimulationArgumentError(
                    "joint_torques= drives free joints; with a prescribed motion the joints "
                    "follow it (give one of the two)")
            self.joint_torques = as_vector("joint_torques", joint_torques, self.nv - 6).copy()
        self.samples: list[dict[str, Any]] = []
        self._zero_tau = np.zeros(self.nv)

    def _thrust(self, t: float, q: FloatArray, v: FloatArray) -> FloatArray:
        if self.thrust is None:
            return np.zeros(6)
        out = as_float_array("thrust(t, q, v)", self.thrust(t, q, v))  # type: ignore[operator]
        if out.shape != (6,):
            raise StateError(f"thrust(t, q, v) must return 6 numbers, got shape {out.shape}")
        return out

    def constrain(self, t: float, q: FloatArray, v: FloatArray) -> tuple[FloatArray, FloatArray]:
        """Overwrite the joint part of (q, v) with the prescription at t."""
        if self.motion is None:
            return q, v
        q = q.copy()
        v = v.copy()
        q[7:] = self.motion.positions(t)
        v[6:] = self.motion.velocities(t)
        return q, v

    def evaluate(self, t: float, q: FloatArray, v: FloatArray) -> tuple[FloatArray, FloatArray]:
        """(a, tau) at a state already consistent with the prescription."""
        uvms = self.uvms
        if self.motion is not None:
            sol = uvms.prescribed_joint_dynamics(q, v, self.motion.accelerations(t),
                                                 self._thrust(t, q, v))
            return sol.a, sol.tau
        if self.controller is None and self.thrust is None and self.joint_torques is None:
            return uvms.forward_dynamics(q, v, self._zero_tau), self._zero_tau
        tau = np.zeros(self.nv)
        if self.controller is not None:
            tau = as_float_array("controller(t, q, v)", self.controller(t, q, v))
            if tau.shape != (self.nv,):
                raise StateError(f"controller(t, q, v) must return {self.nv} numbers, "
                                 f"got shape {tau.shape}")
        tau = tau.copy()
        tau[:6] += self._thrust(t, q, v)
        if self.joint_torques is not None:
            tau[6:] += self.joint_torques
        return uvms.forward_dynamics(q, v, tau), tau

    def f(self, t: float, q: FloatArray, v: FloatArray) -> tuple[FloatArray, FloatArray,
                                                                   FloatArray]:
        q, v = self.constrain(t, q, v)
        return q, v, self.evaluate(t, q, v)[0]

    def check(self, t: float, q: FloatArray, v: FloatArray) -> None:
        """Raise SimulationError when the state is not finite or too fast."""
        total = float(q.sum() + v.sum())
        finite = total - total == 0.0 or bool(np.all(np.isfinite(q)) and np.all(np.isfinite(v)))
        speed = float(np.abs(v).max()) if finite else math.inf
        if not finite or speed > self.max_speed:
            reason = "non-finite state" if not finite else (
                f"speed {speed:.3g} above max_speed {self.max_speed:g}")
            raise SimulationError(
                f"the simulation diverged at t = {t:.6g} s ({reason}); "
                f"q = {np.array2string(q, precision=4)}, v = {np.array2string(v, precision=4)}",
                time=t,
            )

    def compiled_plan(self) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray] | None:
        """``(tau, thrust, times, points)`` for the compiled stepper, or None.

        The compiled RKMK4 loop (:meth:`uvms_pin.dynamics.fast.FastDynamics.rk4_run`) covers
        free dynamics under a constant force and the prescribed quintic-waypoint
        motion or a :class:`SampledJointMotion` (its breaks and packed cubic
        coefficients) with a constant thrust; a controller, a thrust law or another
        motion type runs the Python loop.
        """
        if self.controller is not None or (self.thrust is not None
                                           and self.constant_thrust is None):
            return None
        if self.motion is not None and not (isinstance(self.motion, (QuinticWaypoints,
                                                                     SampledJointMotion))
                                            and self.motion.n_joints == self.nv - 6):
            return None
        thrust = self.constant_thrust if self.constant_thrust is not None else np.zeros(6)
        tau = np.zeros(self.nv)
        tau[:6] = thrust
        if self.joint_torques is not None:
            tau[6:] = self.joint_torques
        if self.motion is None:
            return tau, thrust, np.zeros(0), np.zeros((0, self.nv - 6))
        if isinstance(self.motion, SampledJointMotion):
            return (tau, thrust, as_float_array("motion.breaks", self.motion.breaks),
                    as_float_array("motion.coefficients", self.motion.packed_coefficients))
        return (tau, thrust, as_float_array("motion.times", self.motion.times),
                as_float_array("motion.waypoints", self.motion.waypoints))

    def sample(self, t: float, q: FloatArray, v: FloatArray) -> dict[str, Any]:
        """The sample at (t, q, v) by single calls: accelerations, forces per term, energies.

        The specification of the compiled recording (:mod:`uvms_pin.sim.recording`),
        and the record of the Python loop (a controller, a thrust law, another motion
        type, ``"adaptive"``).
        """
        q, v = self.constrain(t, q, v)
        self.check(t, q, v)
        a, tau = self.evaluate(t, q, v)
        return single_sample(self.uvms, t, q, v, a, tau)

    def record(self, t: float, q: FloatArray, v: FloatArray) -> None:
        """Store the sample at (t, q, v) (:meth:`sample`)."""
        self.samples.append(self.sample(t, q, v))

    def recorder(self, plan: tuple[FloatArray, FloatArray, FloatArray, FloatArray],
                 capacity: int) -> SampleRecorder:
        """The array recorder of a compiled run with ``plan`` (:meth:`compiled_plan`)."""
        _, _, times, points = plan
        # the batch of each block on every core (UVMS_PIN_THREADS): its rows are
        # independent, so the results do not depend on the count
        return SampleRecorder(self.uvms, lambda t, q, v, tau: self.sample(t, q, v),
                              capacity, times, points, threads=max_threads())


_LIMIT_MODE = {"ignore": native.LIMIT_IGNORE, "stop": native.LIMIT_STOP,
               "error": native.LIMIT_ERROR}


class _Limits:
    """Joint limits of the fixed-step loop without a controller (compiled and Python)."""

    def __init__(self, uvms: UVMS, mode: str, h: float):
        self.uvms = uvms
        self.h = h
        self.lower, self.upper = limit_arrays(uvms.joint_lower_limits, uvms.joint_upper_limits)
        nd = uvms.nv - 6
        finite = bool(np.any(np.isfinite(self.lower)) or np.any(np.isfinite(self.upper)))
        self.mode = _LIMIT_MODE[mode] if finite and nd else native.LIMIT_IGNORE
        self.tracker = ContactTracker(uvms.joint_names, h)
        self.json: list[dict[str, object]] = []
        self._buffer = np.zeros((_CHUNK, nd), dtype=np.int8)

    def arguments(self, n: int) -> dict[str, Any]:
        """Keyword arguments of ``FastDynamics.rk4_run`` for n steps."""
        if self.mode == native.LIMIT_IGNORE:
            return {}
        self._buffer[:n] = 0
        return {"lower": self.lower, "upper": self.upper, "events": self._buffer[:n],
                "limit_mode": self.mode}

    def _record(self, rows: NDArray[np.int8], k0: int) -> None:
        before = len(self.tracker.events)
        self.tracker.note(rows, k0)
        self.json.extend(e.to_json() for e in self.tracker.events[before:])

    def note(self, k0: int, done: int, status: int, q: FloatArray) -> None:
        """Events of a compiled call from step k0; raise for ``"error"``."""
        if self.mode == native.LIMIT_IGNORE:
            return
        hit = status == native.JOINT_LIMIT
        self._record(self._buffer[: done + hit], k0)
        if hit:
            raise limit_error(self.uvms.joint_names, self._buffer[done], q, self.lower,
                              self.upper, (k0 + done + 1) * self.h)

    def python_step(self, k: int, q: FloatArray, v: FloatArray) -> tuple[FloatArray, FloatArray]:
        """The limits after a Python step ending at step k (same as the compiled loop)."""
        if self.mode == native.LIMIT_IGNORE:
            return q, v
        row = np.zeros(self.uvms.nv - 6, dtype=np.int8)
        if self.mode == native.LIMIT_STOP:
            clamped = q.copy()
            clamped[7:] = np.clip(q[7:], self.lower, self.upper)
            if np.any(clamped[7:] >= self.upper) or np.any(clamped[7:] <= self.lower):
                q, v, row = stop_at_limits(q, v, self.uvms.mass_matrix(clamped), self.lower,
                                           self.upper)
        else:
            row[q[7:] > self.upper] = 1
            row[q[7:] < self.lower] = -1
            if row.any():
                raise limit_error(self.uvms.joint_names, row, q, self.lower, self.upper,
                                  k * self.h)
        self._record(row[None, :], k - 1)
        return q, v


def _takes_sensors(controller: Callable[..., ArrayLike]) -> bool:
    """True when ``controller`` accepts a fourth positional argument (the sensors)."""
    try:
        inspect.signature(controller).bind(0.0, None, None, None)
    except TypeError:
        return False
    except ValueError:  # no signature (a builtin): the three-argument form
        return False
    return True


def _simulate_controlled(
    uvms: UVMS, q: FloatArray, v: FloatArray, duration: float, run: _Run, *, dt: float,
    control_dt: float | None, spacing: float, max_speed: float, progress: bool,
    notes: dict[str, Any] | None, joint_limits: str, actuation: str,
    sensors: SensorConfig | None,
) -> Trajectory:
    """``simulate`` with a controller: a loop over :meth:`Simulator.step`.

    The controller is called once per control period, at its start; the period is
    ``control_dt`` (default dt) shortened so that a whole number of periods makes
    the duration, and dt with it so that a whole number of steps makes a period.
    """
    period = _check_positive("control_dt", control_dt if control_dt is not None else dt)
    substeps = round(period / dt)
    if substeps < 1 or abs(period / dt - substeps) > 1e-9 * period / dt:
        raise SimulationArgumentError(f"control_dt {period:g} s must be a whole multiple of dt "
                              f"{dt:g} s")
    n_periods = max(1, math.ceil(duration / period - 1e-9))
    period = duration / n_periods
    every = max(1, round(spacing / period))
    sim = Simulator(uvms, dt=period / substeps, control_dt=period, q0=q, v0=v,
                    joint_limits=joint_limits, actuation=actuation, sensors=sensors,
                    max_speed=max_speed, record_every=every, notes=notes)
    controller = run.controller
    assert controller is not None
    four = _takes_sensors(controller)
    n_u = sim.n_controls
    name = "controller(t, q, v, sensors)" if four else "controller(t, q, v)"
    bar = tqdm(total=duration, unit="s", desc="simulate", disable=not progress, leave=False,
               bar_format="{l_bar}{bar}| {n:.2f}/{total:.2f} s [{elapsed}<{remaining}]")
    t = 0.0
    try:
        for _ in range(n_periods):
            t = sim.t
            q, v = sim.q, sim.v
            out = controller(t, q, v, sim.sensors()) if four else controller(t, q, v)
            u = as_float_array(name, out)
            if u.shape != (n_u,):
                raise StateError(f"{name} must return {n_u} numbers, got shape {u.shape}")
            if actuation == "generalized" and (run.thrust is not None
                                               or run.joint_torques is not None):
                u = u.copy()
                u[:6] += run._thrust(t, q, v)
                if run.joint_torques is not None:
                    u[6:] += run.joint_torques
            sim.step(u)
            bar.update(sim.t - bar.n)
        return sim.trajectory()
    except KeyboardInterrupt as exc:
        raise SimulationInterrupted(f"interrupted at t = {t:.6g} s", time=t,
                                    trajectory=_partial(sim)) from exc
    except (SimulationError, UVMSError, FloatingPointError, np.linalg.LinAlgError) as exc:
        partial = _partial(sim)
        if isinstance(exc, SimulationError) and exc.time is not None:
            raise type(exc)(str(exc), time=exc.time, trajectory=partial) from exc
        raise SimulationError(
            f"the simulation failed at t = {t:.6g} s: {exc}; "
            f"q = {np.array2string(sim.q, precision=4)}, "
            f"v = {np.array2string(sim.v, precision=4)}", time=t, trajectory=partial,
        ) from exc
    finally:
        bar.close()


def _partial(sim: Simulator) -> Trajectory | None:
    """What a failed run recorded (its samples before the failure), or None."""
    try:
        return sim.trajectory(include_current=False)
    except (UVMSError, FloatingPointError, np.linalg.LinAlgError):
        return None


def simulate(
    uvms: UVMS,
    q0: ArrayLike,
    v0: ArrayLike | None,
    duration: float,
    *,
    controller: TorqueLaw | None = None,
    thrust: TorqueLaw | ArrayLike | None = None,
    motion: JointMotion | None = None,
    method: str = "rk4",
    dt: float = defaults.DT,
    output_dt: float | None = None,
    rtol: float = 1e-8,
    atol: float = 1e-10,
    max_speed: float = 1.0e3,
    progress: bool = False,
    notes: dict[str, Any] | None = None,
    max_samples: int | None = None,
    control_dt: float | None = None,
    joint_limits: str | None = None,
    actuation: str = defaults.ACTUATION,
    sensors: SensorConfig | None = None,
    joint_torques: ArrayLike | None = None,
) -> Trajectory:
    """Integrate the UVMS dynamics from (q0, v0) for ``duration`` seconds.

    Args:
        uvms: The system.
        q0: Initial configuration (nq,).
        v0: Initial velocity (nv,); None for rest. With a motion, its joint part is
            replaced by the prescription.
        duration: Simulated time [s], > 0.
        controller: Controller ``u(t, q, v)`` or ``u(t, q, v, sensors)``, called once
            per control period at its start, its output held over the period: the
            generalized force (nv,) [N, N m], or with ``actuation="thrusters"`` the
            thruster commands then the joint torques. Needs ``method="rk4"``.
        thrust: Thruster resultant ``[R_C0; T_C0]`` in {0} [N, N m]: a callable
            ``(t, q, v) -> (6,)`` or a constant (6,); added to the vehicle part.
        motion: Prescribed joint motion (see :mod:`uvms_pin.sim.motion`).
        method: ``"rk4"`` (fixed step RKMK4, step ``dt``) or ``"adaptive"`` (scipy
            DOP853 with ``rtol``/``atol``; ``dt`` is then its largest step).
        dt: Step [s] of ``"rk4"``.
        output_dt: Sampling interval of the trajectory [s]; default ``dt`` for
            ``"rk4"`` (rounded to a multiple of ``dt``) and 0.01 s for ``"adaptive"``.
        rtol: Relative tolerance of ``"adaptive"``.
        atol: Absolute tolerance of ``"adaptive"``.
        max_speed: Largest accepted |v| entry [m/s or rad/s] before the run counts
            as diverged.
        progress: Show a tqdm progress bar on stderr.
        notes: Extra JSON-serializable metadata stored in the trajectory.
        max_samples: Most output samples; default :data:`uvms_pin.limits.MAX_SAMPLES`
            (``UVMS_MAX_SAMPLES``), checked before the run starts.
        control_dt: Control period [s] of a controller, a whole multiple of ``dt``
            (default ``dt``); ``output_dt`` is then rounded to a multiple of it.
        joint_limits: ``"stop"``, ``"ignore"`` or ``"error"`` (``"rk4"`` runs of free
            dynamics only; a prescribed motion or ``"adaptive"`` ignore limits).
            Default (None): ``"stop"`` where it applies, as the
            :class:`~uvms_pin.sim.simulator.Simulator`
            (:data:`uvms_pin.sim.defaults.JOINT_LIMITS`), else ``"ignore"``.
        actuation: What a controller returns: ``"generalized"`` (tau, the default, as
            the Simulator's) or ``"thrusters"`` (commands + joint torques, for a
            model with thrusters).
        sensors: Sensor mounting and noise of the readings a 4-argument controller
            gets (default: at the vehicle origin, no noise).
        joint_torques: Constant joint torques (nv - 6,) [N m, N for prismatic joints],
            added to tau; with a constant thrust (or none) the run stays compiled.

    Returns:
        The trajectory, sampled at ``t = 0, output_dt, ..., duration``.

    Raises:
        SimulationError: on divergence (with ``.time`` and ``.trajectory``), or when
            ``duration / output_dt`` asks for more samples than ``max_samples``.
        SimulationInterrupted: on Ctrl-C (with ``.trajectory``).
        StateError: for bad initial states or controller outputs.
    """
    if method not in METHODS:
        raise SimulationArgumentError(f"method must be one of {METHODS}, got {method!r}")
    if joint_limits is not None and joint_limits not in JOINT_LIMIT_MODES:
        raise SimulationArgumentError(f"joint_limits must be one of {JOINT_LIMIT_MODES}, got "
                              f"{joint_limits!r}")
    stops_possible = method == "rk4" and motion is None
    if joint_limits is None:
        joint_limits = defaults.JOINT_LIMITS if stops_possible else "ignore"
    elif joint_limits != "ignore" and not stops_possible:
        raise SimulationArgumentError(f"joint_limits={joint_limits!r} needs method='rk4' and no "
                              "prescribed motion; use joint_limits='ignore'")
    if controller is not None and method != "rk4":
        raise SimulationArgumentError("a controller is sampled at the control rate by the "
                                      "fixed-step loop: use method='rk4' (with control_dt)")
    duration = _check_positive("duration", duration)
    dt = _check_positive("dt", dt)
    q = uvms.check_configuration(q0)
    v = np.zeros(uvms.nv) if v0 is None else as_vector("v0", v0, uvms.nv).copy()
    run = _Run(uvms, controller, thrust, motion, max_speed, joint_torques)
    if method == "rk4":
        spacing = _check_positive("output_dt", output_dt if output_dt is not None else dt)
    else:
        spacing = _check_positive("output_dt", output_dt if output_dt is not None else 0.01)
    wanted = duration / max(spacing, dt if method == "rk4" else spacing) + 2.0
    MAX_SAMPLES.check(math.ceil(wanted) if math.isfinite(wanted) else 2**63, SimulationError,
                      f"a {duration:g} s run sampled every {spacing:g} s: ", max_samples)
    if controller is not None:
        return _simulate_controlled(
            uvms, q, v, duration, run, dt=dt, control_dt=control_dt, spacing=spacing,
            max_speed=max_speed, progress=progress, notes=notes, joint_limits=joint_limits,
            actuation=actuation, sensors=sensors)
    if method == "rk4":
        every = max(1, round(spacing / dt))
        n_steps = max(1, math.ceil(duration / dt - 1e-9))
        h = duration / n_steps
        limits = _Limits(uvms, joint_limits, h)
    else:
        out = spacing
        n_out = max(1, math.ceil(duration / out - 1e-9))
        t_out = np.linspace(0.0, duration, n_out + 1)

    meta = trajectory_meta(uvms, method=method, dt=dt, notes=notes or {},
                           joint_limits=joint_limits)
    if method == "rk4":
        meta["joint_limit_events"] = limits.json  # filled as the run goes
    bar = tqdm(total=duration, unit="s", desc="simulate", disable=not progress, leave=False,
               bar_format="{l_bar}{bar}| {n:.2f}/{total:.2f} s [{elapsed}<{remaining}]")
    t = 0.0
    plan = run.compiled_plan() if method == "rk4" else None
    recorder = None
    if plan is not None:
        recorder = run.recorder(plan, n_steps // every + 2)  # the run's samples

    def trajectory() -> Trajectory:
        if recorder is not None:
            return recorder.trajectory(meta)
        return Trajectory.from_samples(run.samples, meta, (*TERMS, "total"))

    good = (0.0, q, v, 0)  # the last finite state (t, q, v, steps done), for the diagnosis
    try:
        q, v = run.constrain(0.0, q, v)
        good = (0.0, q, v, 0)
        if recorder is None:
            run.record(0.0, q, v)
        else:
            run.check(0.0, q, v)
            recorder.add(np.zeros(1), q[None, :], v[None, :], plan[0][None, :])
        if method == "rk4":
            k = 0
            while k < n_steps:
                if plan is not None:
                    # compiled steps (at most _CHUNK, so that Ctrl-C and the progress
                    # bar are served), keeping the states of the sample instants
                    stop = min(n_steps, k + _CHUNK)
                    q, v = q.copy(), v.copy()  # the loop works in place
                    kept = (stop // every - k // every  # sample instants in (k, stop]
                            + int(stop == n_steps and n_steps % every != 0))
                    status, done, Q, V, A, known = uvms.core.rk4_record(
                        q, v, k, h, stop - k, *plan, max_speed, every=every, last=n_steps,
                        out=recorder.free_rows(kept), **limits.arguments(stop - k))
                    steps = np.arange(k + 1, k + done + 1)
                    steps = steps[(steps % every == 0) | (steps == n_steps)]
                    if steps.size != Q.shape[0]:  # pragma: no cover - the loop's own rule
                        raise UVMSError(f"internal: the compiled loop kept {Q.shape[0]} "
                                        f"states for {steps.size} sample instants")
                    try:  # the chunk's contact events, then its samples, then its error
                        limits.note(k, done, status, q)
                        stopped = None
                    except JointLimitError as exc:
                        stopped = exc
                    recorder.add(steps * h, Q, V, plan[0][None, :], A, known)
                    if stopped is not None:
                        raise stopped
                    k += done
                    t = k * h
                    good = (t, q, v, k)
                    bar.update(t - bar.n)
                # the Python step: without a plan, and for a step the compiled loop
                # refused (it then raises the same errors, or normalizes the state)
                if plan is None or status != 0:
                    good = (t, q, v, k)
                    q, v = rkmk4_step(uvms.model, run.f, t, q, v, h)
                    k += 1
                    t = k * h
                    q, v = run.constrain(t, q, v)
                    run.check(t, q, v)
                    q, v = limits.python_step(k, q, v)
                    if k % every == 0 or k == n_steps:
                        if recorder is None:
                            run.record(t, q, v)
                        else:
                            recorder.add(np.array([t]), q[None, :], v[None, :],
                                         plan[0][None, :])
                        bar.update(t - bar.n)
        else:
            integrator = ChartIntegrator(uvms.model, run.f, rtol=rtol, atol=atol, max_step=dt)
            pending = t_out[1:]
            while pending.size:
                t, q, v, samples = integrator.advance(t, q, v, pending)
                for ts, qs, vs in samples:
                    run.record(ts, qs, vs)
                pending = pending[len(samples):]
                q, v = run.constrain(t, q, v)
                run.check(t, q, v)
                good = (t, q, v, None)
                bar.update(t - bar.n)
    except KeyboardInterrupt as exc:
        raise SimulationInterrupted(
            f"interrupted at t = {t:.6g} s", time=t, trajectory=trajectory(),
        ) from exc
    except (SimulationError, UVMSError, FloatingPointError, np.linalg.LinAlgError) as exc:
        recorded = len(recorder) if recorder is not None else len(run.samples)
        partial = trajectory() if recorded else None
        why = _explain(uvms, run, good, dt=h if method == "rk4" else dt, method=method)
        if isinstance(exc, SimulationError) and exc.time is not None:
            raise SimulationError(f"{exc}; {why}", time=exc.time, trajectory=partial) from exc
        raise SimulationError(
            f"the simulation failed at t = {t:.6g} s: {exc}; "
            f"q = {np.array2string(q, precision=4)}, v = {np.array2string(v, precision=4)}; "
            f"{why}", time=t, trajectory=partial,
        ) from exc
    finally:
        bar.close()
    return trajectory()


def _explain(uvms: UVMS, run: _Run, good: tuple[float, FloatArray, FloatArray, int | None],
             *, dt: float, method: str) -> str:
    """:func:`uvms_pin.sim.divergence.explain_divergence` at the last finite state."""
    t, q, v, done = good
    try:
        tau = run.evaluate(t, q, v)[1]
    except (UVMSError, FloatingPointError, np.linalg.LinAlgError):
        tau = None
    return explain_divergence(uvms, q, v, tau, t=t, dt=dt, method=method,
                              step=None if done is None or method != "rk4" else done + 1)
