"""A step loop at the control rate: ``Simulator.step(u)`` holds u over one control period.

``sim = Simulator(uvms, dt=0.005, control_dt=0.01, q0=..., v0=...)``; each
``sim.step(u)`` advances ``control_dt`` with ``u`` held constant (a zero-order
hold) over ``control_dt / dt`` RKMK4 steps of ``dt`` run in compiled code
(:meth:`uvms_pin.dynamics.fast.FastDynamics.rk4_run`), and returns the new
``(q, v)``. Semantics (docs/control.md):

* ``u`` is the generalized force ``tau`` (nv,) [N, N m] (``actuation="generalized"``,
  the default), or, for a model with thrusters (``actuation="thrusters"``), the
  thruster commands followed by the joint torques (n_thrusters + nv - 6,). Commands
  are clipped to each thruster's ``[min_thrust_cmd, max_thrust_cmd]`` and turned
  into forces by its thrust curve; ``tau = B(q_k) f + [0; joint torques]`` with
  ``B`` :meth:`uvms_pin.UVMS.thruster_generalized_matrix` at the period's start.
  The held quantity is this tau (for thrusters on the vehicle link B is constant,
  so this is exactly a hold of the forces).
* a model with fins (UUV Simulator fin plugins) feels their lift and drag at the
  commanded ``fin_angles`` (default all 0, :mod:`uvms_pin.sim.fin_drive`): the fins'
  generalized force is evaluated at the start of every ``dt`` step and held over it,
  added to u's tau (it depends on the velocity, so it is not held over a whole control
  period; Gazebo evaluates it every physics step).
* joint limits (:mod:`uvms_pin.sim.joint_limits`): ``"stop"`` (default, an
  inelastic stop after every integrator step), ``"ignore"`` or ``"error"``; each
  contact onset is a :class:`~uvms_pin.sim.joint_limits.JointLimitEvent` in
  :attr:`Simulator.events` and in the trajectory.
* the trajectory (:meth:`Simulator.trajectory`, the same files as
  :func:`~uvms_pin.sim.simulate.simulate`) has one sample at the start of every
  ``record_every``-th control period, with the tau held from it, plus the final
  state (with the last tau); its accelerations and forces are computed when it is
  built, not in the loop.
* :meth:`Simulator.sensors` reads the sensors (:mod:`uvms_pin.sim.sensors`) at the
  current state, with the acceleration under the last held tau (what the IMU felt
  just before now; zero tau before the first step).

The defaults (step, joint limits, actuation) are :func:`~uvms_pin.sim.simulate.simulate`'s
and ``uvms simulate``'s too (:mod:`uvms_pin.sim.defaults`).

A Simulator holds one state: it is not meant to be stepped from several threads
at once (its methods take a lock, so concurrent calls are serialized and safe).
"""

from __future__ import annotations

import math
import threading
from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from uvms_pin import native
from uvms_pin._arrays import as_vector
from uvms_pin.contact.environment import Valve
from uvms_pin.contact.forces import ConstraintForces
from uvms_pin.contact.settings import ContactSettings
from uvms_pin.contact.specs import Constraint
from uvms_pin.errors import SimulationArgumentError, SimulationError
from uvms_pin.readers.thrusters import ThrusterBank
from uvms_pin.sim import defaults
from uvms_pin.sim.compiled_constrained import CompiledConstrainedStepper, constrained_stepper
from uvms_pin.sim.constrained import STEP_SETTINGS, ConstrainedStepper, constraint_records
from uvms_pin.sim.divergence import explain_divergence
from uvms_pin.sim.environment_step import EnvironmentStepper, environment_records
from uvms_pin.sim.fin_drive import FinAngles, fin_force_law
from uvms_pin.sim.integrators import rkmk4_step
from uvms_pin.sim.joint_limits import (
    JOINT_LIMIT_MODES,
    ContactTracker,
    JointLimitEvent,
    limit_arrays,
    limit_error,
    stop_at_limits,
)
from uvms_pin.sim.recording import SampleFallback, SampleRecorder, single_sample
from uvms_pin.sim.sensors import SensorConfig, SensorReading, Sensors
from uvms_pin.sim.step_derivatives import (
    StepDerivatives,
    control_period_derivatives,
    thrust_configuration_derivative,
    thrust_slopes,
)
from uvms_pin.sim.trajectory import Trajectory, trajectory_meta
from uvms_pin.system import UVMS

__all__ = ["Simulator", "ACTUATIONS", "INTEGRATORS"]

FloatArray = NDArray[np.float64]

ACTUATIONS = ("generalized", "thrusters")
"""What ``u`` is: the generalized force, or thruster commands + joint torques."""

INTEGRATORS = ("rk4",)
"""Integrators of the step loop (the compiled fixed-step RKMK4)."""

_MODE = {"ignore": native.LIMIT_IGNORE, "stop": native.LIMIT_STOP,
         "error": native.LIMIT_ERROR}


def _positive(name: str, value: float) -> float:
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise SimulationArgumentError(f"{name} must be a number, got {value!r}") from None
    if not (math.isfinite(x) and x > 0.0):
        raise SimulationArgumentError(f"{name} must be finite and > 0, got {value!r}")
    return x


class Simulator:
    """The UVMS as a controller testbed (module docstring).

    Args:
        uvms: The system.
        dt: Integrator step [s] (default :data:`uvms_pin.sim.defaults.DT`, 5 ms).
        control_dt: Control period [s], a whole multiple of dt (default dt).
        integrator: ``"rk4"`` (compiled RKMK4).
        q0: Initial configuration (default ``uvms.neutral()``).
        v0: Initial velocity (default rest).
        joint_limits: ``"stop"`` (default), ``"ignore"`` or ``"error"``.
        actuation: ``"generalized"`` (default: u is tau) or ``"thrusters"`` (u is the
            thruster commands, then the joint torques).
        sensors: Sensor mounting and noise (default: at the vehicle origin, no noise).
        max_speed: Largest accepted |v| entry [m/s or rad/s] before the run counts
            as diverged.
        record_every: Record a trajectory sample every this many control periods
            (0: record nothing).
        notes: Extra JSON-serializable metadata for the trajectory.
        contacts: Weld, PointAnchor and PlaneContact constraints (a sequence), bound at
            ``q0`` (at every :meth:`reset`); each step is then the constrained step of
            :mod:`uvms_pin.sim.constrained` (semi-implicit, impulses at the velocity
            level; compiled, :mod:`uvms_pin.sim.compiled_constrained`) instead of the
            compiled RKMK4, and the trajectory records the constraint forces
            (docs/contact.md, "Stepping with constraints").
        contact_settings: The constrained step's settings (default
            :data:`uvms_pin.sim.constrained.STEP_SETTINGS`).
        environment: Environment bodies (Valve, Hatch; a sequence), stepped with the
            robot in the same constrained step (:mod:`uvms_pin.sim.environment_step`);
            the grasps that hold them are given among the ``contacts``. The trajectory
            records each body's angle, speed and friction torque.
        environment_state: The bodies' initial ``(theta, theta_dot)`` [rad, rad/s]
            (default rest at 0), also at every :meth:`reset`.
    """

    def __init__(
        self,
        uvms: UVMS,
        dt: float = defaults.DT,
        control_dt: float | None = None,
        integrator: str = "rk4",
        q0: ArrayLike | None = None,
        v0: ArrayLike | None = None,
        *,
        joint_limits: str = defaults.JOINT_LIMITS,
        actuation: str = defaults.ACTUATION,
        sensors: SensorConfig | None = None,
        max_speed: float = 1.0e3,
        record_every: int = 1,
        notes: dict[str, Any] | None = None,
        fin_angles: FinAngles = None,
        contacts: Sequence[Constraint] | None = None,
        contact_settings: ContactSettings | None = None,
        environment: Sequence[Valve] | None = None,
        environment_state: tuple[ArrayLike, ArrayLike] | None = None,
    ):
        if integrator not in INTEGRATORS:
            raise SimulationArgumentError(f"integrator must be one of {INTEGRATORS}, got "
                                          f"{integrator!r}")
        if joint_limits not in JOINT_LIMIT_MODES:
            raise SimulationArgumentError(f"joint_limits must be one of {JOINT_LIMIT_MODES}, got "
                                  f"{joint_limits!r}")
        if actuation not in ACTUATIONS:
            raise SimulationArgumentError(f"actuation must be one of {ACTUATIONS}, got "
                                          f"{actuation!r}")
        if actuation == "thrusters" and not uvms.thrusters:
            raise SimulationArgumentError(f"actuation='thrusters': model "
                                  f"'{uvms.description.robot_name}' has no thrusters")
        self.uvms = uvms
        self.dt = _positive("dt", dt)
        self.control_dt = _positive("control_dt", control_dt if control_dt is not None else dt)
        ratio = self.control_dt / self.dt
        self.substeps = round(ratio)
        if self.substeps < 1 or abs(ratio - self.substeps) > 1e-9 * ratio:
            raise SimulationArgumentError(f"control_dt {self.control_dt:g} s must be a whole "
                                          f"multiple of dt {self.dt:g} s (ratio {ratio:.12g})")
        self.max_speed = _positive("max_speed", max_speed)
        if isinstance(record_every, bool) or not isinstance(record_every, int) or (
                record_every < 0):
            raise SimulationArgumentError(f"record_every must be an integer >= 0, got "
                                          f"{record_every!r}")
        self.record_every = record_every
        self.joint_limits = joint_limits
        self.actuation = actuation
        self.notes = dict(notes or {})
        nd = uvms.nv - 6
        self.n_joints = nd
        self._lower, self._upper = limit_arrays(uvms.joint_lower_limits,
                                                uvms.joint_upper_limits)
        has_limits = bool(np.any(np.isfinite(self._lower)) or np.any(np.isfinite(self._upper)))
        self._mode = _MODE[joint_limits] if has_limits and nd else native.LIMIT_IGNORE
        self._events_buffer = np.zeros((self.substeps, nd), dtype=np.int8)
        self._bank = ThrusterBank(uvms.thrusters) if actuation == "thrusters" else None
        self.n_controls = (len(uvms.thrusters) + nd) if actuation == "thrusters" else uvms.nv
        self._sensors = Sensors(uvms, sensors)
        self._zero6 = np.zeros(6)
        self._no_times = np.zeros(0)
        self._no_points = np.zeros((0, nd))
        self._no_limit_rows = np.zeros((1, nd), dtype=np.int8)  # a step on no limit
        self._fin_force = fin_force_law(uvms, fin_angles)
        self._lock = threading.RLock()
        self._contacts = contacts
        self._contact_settings = STEP_SETTINGS if contact_settings is None \
            else contact_settings
        self._stepper: ConstrainedStepper | None = None
        self._environment = environment
        self._environment_state = environment_state
        self.reset(q0, v0)

    # ------------------------------------------------------------------ state
    def reset(self, q0: ArrayLike | None = None, v0: ArrayLike | None = None) -> None:
        """Back to t = 0 at (q0, v0) (defaults: neutral, rest); clears records and events."""
        uvms = self.uvms
        with self._lock:
            q = uvms.neutral() if q0 is None else uvms.check_configuration(q0)
            self._q = np.array(q, dtype=np.float64)
            self._v = (np.zeros(uvms.nv) if v0 is None
                       else np.array(as_vector("v0", v0, uvms.nv), dtype=np.float64))
            self._k = 0  # integrator steps done
            self._periods = 0
            self._tau = np.zeros(uvms.nv)
            self._records: list[tuple[float, FloatArray, FloatArray, FloatArray]] = []
            # with contacts: per record, the (a, forces) of the step from it, kept when
            # stepped (_pending: the record whose first step is next)
            self._samples: dict[int, tuple[FloatArray, ConstraintForces]] = {}
            self._pending: int | None = None
            self._tracker = ContactTracker(uvms.joint_names, self.dt)
            self._env_records: list[tuple[FloatArray, FloatArray]] = []
            if self._environment is not None:  # the bodies' state with the robot's
                self._stepper = EnvironmentStepper(
                    uvms, [] if self._contacts is None else self._contacts,
                    self._environment, self._q, self._environment_state,
                    self._contact_settings)
            elif self._contacts is not None:  # bound once, at the initial state
                self._stepper = constrained_stepper(uvms, self._contacts, self._q,
                                                    self._contact_settings)
                self._q1, self._v1 = np.zeros(uvms.nq), np.zeros(uvms.nv)

    @property
    def t(self) -> float:
        """Simulated time [s]."""
        return self._k * self.dt

    @property
    def q(self) -> FloatArray:
        """Configuration (nq,) (a copy)."""
        return self._q.copy()

    @property
    def v(self) -> FloatArray:
        """Velocity (nv,) (a copy)."""
        return self._v.copy()

    @property
    def events(self) -> list[JointLimitEvent]:
        """Joint-limit contact onsets so far (joint, side, time)."""
        return list(self._tracker.events)

    @property
    def impacts(self) -> int:
        """The impacts (impulses) of the constrained steps so far (0 without contacts)."""
        return 0 if self._stepper is None else self._stepper.impacts

    @property
    def environment_state(self) -> tuple[FloatArray, FloatArray] | None:
        """The environment bodies' ``(theta, theta_dot)`` [rad, rad/s] (copies), or None."""
        if not isinstance(self._stepper, EnvironmentStepper):
            return None
        return self._stepper.state[0].copy(), self._stepper.state[1].copy()

    @property
    def tau(self) -> FloatArray:
        """The generalized force held over the last period [N, N m] (a copy)."""
        return self._tau.copy()

    # ------------------------------------------------------------- actuation
    def generalized_force(self, u: ArrayLike | None, q: FloatArray | None = None) -> FloatArray:
        """Tau (nv,) of a control ``u`` at configuration q (default: the current one)."""
        uvms = self.uvms
        if u is None:
            return np.zeros(uvms.nv)
        u = as_vector("u", u, self.n_controls)
        if self._bank is None:
            return np.array(u, dtype=np.float64)
        n = len(self._bank.specs)
        forces = self._bank.forces(u[:n])
        constant = uvms.thruster_geometry.constant_matrix
        B = constant if constant is not None else uvms.thruster_generalized_matrix(
            self._q if q is None else q)
        tau = B @ forces
        tau[6:] += u[n:]
        return tau

    # ------------------------------------------------------------------ step
    def step(self, u: ArrayLike | None = None) -> tuple[FloatArray, FloatArray]:
        """Advance one control period with u held (module docstring); the new (q, v).

        Args:
            u: The control (None: zero tau).

        Raises:
            StateError: for a u of the wrong size or not finite.
            JointLimitError: with ``joint_limits="error"``, at a step ending beyond a
                limit (naming the joint, value, limit and time).
            SimulationError: when the state diverges (non-finite, or faster than
                max_speed), with ``time``.
        """
        with self._lock:
            tau = self.generalized_force(u)
            fins = self._fins_now()
            self._tau = tau if fins is None else tau + fins
            if self.record_every and self._periods % self.record_every == 0:
                self._records.append((self.t, self._q.copy(), self._v.copy(), self._tau))
                self._pending = len(self._records) - 1
                if isinstance(self._stepper, EnvironmentStepper):
                    self._env_records.append(self.environment_state)  # type: ignore[arg-type]
            self._periods += 1
            if fins is None:
                self._advance(tau, self.substeps)
            else:  # the fins' force anew at every dt step (module docstring)
                for k in range(self.substeps):
                    self._advance(tau + (fins if k == 0 else self._fins_now()), 1)
            return self._q.copy(), self._v.copy()

    def _fins_now(self) -> FloatArray | None:
        """The fins' generalized force at the current state, or None without fins."""
        if self._fin_force is None:
            return None
        return self._fin_force(self.t, self._q, self._v)

    def step_derivatives(self, u: ArrayLike | None = None) -> StepDerivatives:
        """Derivatives of :meth:`step` at the current state, without stepping.

        The state is ``x = (q, v)`` with the tangent ``(dq, dv)`` (``q (+) dq``, the
        vehicle part a twist in {0}); ``A = d x_next / d x`` (2 nv, 2 nv) and
        ``B = d x_next / d u`` (2 nv, n_controls) over one control period (the
        ``control_dt / dt`` RKMK4 steps with tau held), exact
        (:mod:`uvms_pin.sim.step_derivatives`). With thrusters,
        ``tau = B_T(q_k) force(u_thrusters) + [0; u_joints]`` at the period's start
        q_k: B carries the thrust curves' slopes (:func:`thrust_slopes`, zero for
        a clipped command), and A the dependence of B_T on q_k when a thruster sits
        on an arm link. With ``joint_limits="stop"``, the derivatives ignore the
        stop where it acts; :attr:`StepDerivatives.stopped` names those joints. With
        ``"error"`` they are those of the free steps (where :meth:`step` would raise,
        ``stopped`` stays empty: nothing checks the limits here).

        Args:
            u: The control :meth:`step` would hold (None: zero tau, as :meth:`step`;
                the thrust slopes are those at command 0).

        Raises:
            StateError: for a u of the wrong size or not finite.
        """
        uvms = self.uvms
        nv = uvms.nv
        if self._stepper is not None:
            raise SimulationArgumentError("step_derivatives: not available with contacts "
                                          "(the constrained step has no derivatives yet)")
        with self._lock:
            q, v = self._q.copy(), self._v.copy()
            tau = self.generalized_force(u, q)
            stop = self._mode == native.LIMIT_STOP
            out = control_period_derivatives(
                uvms, q, v, tau, self.dt, self.substeps,
                lower=self._lower if stop else None, upper=self._upper if stop else None)
        if self._bank is None:
            return out
        n = len(self._bank.specs)
        if u is None:  # step(None) holds tau = 0: no thrust, slopes at command 0
            commands, forces = np.zeros(n), np.zeros(n)
        else:
            commands = as_vector("u", u, self.n_controls)[:n]
            forces = self._bank.forces(commands)
        dtau_du = np.zeros((nv, self.n_controls))
        dtau_du[:, :n] = uvms.thruster_generalized_matrix(q) * thrust_slopes(
            self._bank.specs, commands)
        dtau_du[6:, n:] = np.eye(nv - 6)
        A = out.A.copy()
        A[:, :nv] += out.B @ thrust_configuration_derivative(uvms, q, forces)
        return StepDerivatives(A=A, B=out.B @ dtau_du, q=out.q, v=out.v, stopped=out.stopped)

    def _advance(self, tau: FloatArray, n: int) -> None:
        if self._stepper is not None:  # constrained: compiled in place, else in Python
            for _ in range(n):
                self._constrained_step(tau)
            return
        fast = self.uvms.core
        q, v = self._q, self._v
        events = self._events_buffer
        while n > 0:
            events[:n] = 0
            status, done = fast.rk4_run(
                q, v, self._k, self.dt, n, tau, self._zero6, self._no_times, self._no_points,
                self.max_speed, lower=self._lower, upper=self._upper,
                events=events[:n] if self._mode != native.LIMIT_IGNORE else None,
                limit_mode=self._mode)
            self._note_events(events[: done + (status == native.JOINT_LIMIT)], self._k)
            self._k += done
            n -= done
            if status == native.OK:
                return
            if status == native.JOINT_LIMIT:
                self._k += 1
                self._raise_limit(events[done])
            self._python_step(tau)  # refused by the compiled loop: same errors, or normalize
            n -= 1

    def _python_step(self, tau: FloatArray) -> None:
        """One RKMK4 step in Python (the compiled loop refused it), then the limits."""
        uvms = self.uvms

        def f(t: float, q: FloatArray, v: FloatArray) -> tuple[FloatArray, FloatArray,
                                                              FloatArray]:
            return q, v, uvms.forward_dynamics(q, v, tau)

        t0, q0, v0 = self.t, self._q.copy(), self._v.copy()
        if self._stepper is not None:
            q, v, a, forces = self._stepper.step(self._q, self._v, tau, self.dt)
            if self._pending is not None:
                self._samples[self._pending] = (a, forces)
                self._pending = None
        else:
            q, v = rkmk4_step(uvms.model, f, self.t, self._q, self._v, self.dt)
        self._finish_step(t0, q0, v0, tau, q, v)

    def _constrained_step(self, tau: FloatArray) -> None:
        """One constrained step, compiled, or else :meth:`_python_step`.

        The compiled step without forces when no sample is to be kept and no joint ends
        on a limit; else the Python path's checks, and its error or result.
        """
        stepper = self._stepper
        if not (self._pending is None and isinstance(stepper, CompiledConstrainedStepper)
                and stepper.step_into(self._q, self._v, tau, self.dt, self._q1, self._v1)):
            self._python_step(tau)
            return
        q1, v1 = self._q1, self._v1
        free = self.n_joints == 0 or self._mode == native.LIMIT_IGNORE
        if float(np.abs(v1).max()) <= self.max_speed and (free or (
                np.all(q1[7:] <= self._upper) and np.all(q1[7:] >= self._lower))):
            if not free:
                self._note_events(self._no_limit_rows, self._k)
            self._k += 1
            self._q[:], self._v[:] = q1, v1
            return
        self._finish_step(self.t, self._q.copy(), self._v.copy(), tau, q1.copy(), v1.copy())

    def _finish_step(self, t0: float, q0: FloatArray, v0: FloatArray, tau: FloatArray,
                     q: FloatArray, v: FloatArray) -> None:
        """The step from (q0, v0) to (q, v) taken: the divergence check, then the limits."""
        uvms = self.uvms
        self._k += 1
        total = float(np.sum(q) + np.sum(v))
        if not math.isfinite(total) or float(np.abs(v).max()) > self.max_speed:
            why = explain_divergence(uvms, q0, v0, tau, t=t0, dt=self.dt, step=self._k)
            raise SimulationError(
                f"the simulation diverged at t = {self.t:.6g} s (non-finite state or speed "
                f"above max_speed {self.max_speed:g}); q = {np.array2string(q, precision=4)}; "
                f"{why}", time=self.t)
        q = uvms.check_configuration(q)
        row = np.zeros(self.n_joints, dtype=np.int8)
        if self._mode == native.LIMIT_STOP:
            clamped = q.copy()
            clamped[7:] = np.clip(q[7:], self._lower, self._upper)
            q, v, row = stop_at_limits(q, v, uvms.mass_matrix(clamped), self._lower,
                                       self._upper)
        elif self._mode == native.LIMIT_ERROR:
            row[q[7:] > self._upper] = 1
            row[q[7:] < self._lower] = -1
            if row.any():
                self._q[:], self._v[:] = q, v
                self._raise_limit(row)
        self._note_events(row[None, :], self._k - 1)
        self._q[:], self._v[:] = q, v

    def _note_events(self, rows: NDArray[np.int8], k0: int) -> None:
        self._tracker.note(rows, k0)

    def _raise_limit(self, row: NDArray[np.int8]) -> None:
        raise limit_error(self.uvms.joint_names, row, self._q, self._lower, self._upper,
                          self.t, self.trajectory() if self._records else None)

    # --------------------------------------------------------------- outputs
    def sensors(self) -> SensorReading:
        """Sensor reading at the current state (the acceleration under the last held tau)."""
        with self._lock:
            a = self.uvms.forward_dynamics(self._q, self._v, self._tau) \
                if self._stepper is None else self._constrained_sample(self._q, self._v,
                                                                        self._tau)[0]
            return self._sensors.read(self.t, self._q, self._v, a)

    def trajectory(self, include_current: bool = True) -> Trajectory:
        """The recorded samples (and the current state) as a :class:`Trajectory`.

        Args:
            include_current: Append the current state (with the last held tau) when
                it is not the last record; always when nothing was recorded.
        """
        uvms = self.uvms
        with self._lock:
            records = list(self._records)
            if not records or (include_current and records[-1][0] < self.t):
                records.append((self.t, self._q.copy(), self._v.copy(), self._tau.copy()))
            # the sample quantities of all records in one compiled batch
            # (uvms_pin.sim.recording), the single calls of _sample for a refused state
            recorder = SampleRecorder(uvms, _sample(uvms), len(records))
            Q, V, TAU = (np.array([r[i] for r in records]) for i in (1, 2, 3))
            A, known, extra, env = None, None, {}, {}
            if self._stepper is not None:  # the constrained steps from the records
                samples = [self._samples[i] if i in self._samples
                           else self._constrained_sample(*r[1:]) for i, r in enumerate(records)]
                A, known = np.array([s[0] for s in samples]), np.ones(len(records), np.int8)
                extra = constraint_records(self._stepper.bound, [s[1] for s in samples])
            if isinstance(self._stepper, EnvironmentStepper):
                states = self._env_records[:len(records)]
                states += [self.environment_state] * (len(records) - len(states))
                env = environment_records(self._stepper.environment, states,
                                          [s[1] for s in samples])
            recorder.add(np.array([r[0] for r in records]), Q, V, TAU, A, known)
            meta = trajectory_meta(
                uvms, method="rk4" if self._stepper is None else "constrained-euler",
                dt=self.dt, **({"constraints": extra["meta"]} if extra else {}),
                **({"environment": env["meta"]} if env else {}),
                notes=self.notes, control_dt=self.control_dt,
                joint_limits=self.joint_limits,
                joint_limit_events=[e.to_json() for e in self.events])
            out = recorder.trajectory(meta)
            out.constraint_forces = extra.get("arrays", {})
            out.environment = env.get("arrays", {})
            return out

    def _constrained_sample(self, q: FloatArray, v: FloatArray,
                            tau: FloatArray) -> tuple[FloatArray, ConstraintForces]:
        """The acceleration and constraint forces of the constrained step from (q, v)."""
        assert self._stepper is not None
        return self._stepper.sample(q, v, tau, self.dt)  # a sample, not a step


def _sample(uvms: UVMS) -> SampleFallback:
    """The record of one state under a held tau by the single calls of ``uvms``."""

    def sample(t: float, q: FloatArray, v: FloatArray, tau: FloatArray) -> dict[str, Any]:
        return single_sample(uvms, t, q, v, uvms.forward_dynamics(q, v, tau), tau)

    return sample
