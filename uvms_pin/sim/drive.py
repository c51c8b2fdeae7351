"""What drives one simulate run, and the right-hand side it makes.

A :class:`Drive` holds a run's inputs: a controller ``u(t, q, v)``, a thrust law
or constant thrust ``[R_C0; T_C0]`` in {0} (eq. 40.11), constant joint torques, or a
prescribed joint motion (:mod:`uvms_pin.sim.motion`), and the fins' forces at their
commanded angles (:mod:`uvms_pin.sim.fin_drive`, for a model with fins), and gives
what every loop
of :func:`~uvms_pin.sim.simulate.simulate` needs of them:

* :meth:`Drive.evaluate`: ``(a, tau)`` at a state, from ``M a + h = tau``
  (:meth:`uvms_pin.UVMS.forward_dynamics`) or, under a prescribed motion, the
  partial dynamics (:meth:`uvms_pin.UVMS.prescribed_joint_dynamics`);
* :meth:`Drive.f`: the right-hand side of the integrators
  (:mod:`uvms_pin.sim.integrators`);
* :meth:`Drive.check`: the divergence test (a non-finite state, a speed above
  ``max_speed``);
* :meth:`Drive.compiled_plan`: the arrays of the compiled RKMK4 loop, when it
  covers the drive;
* :meth:`Drive.sample` / :meth:`Drive.record`: the sample at a state by single
  calls (the specification of the compiled recording, :mod:`uvms_pin.sim.recording`);
* :meth:`Drive.why_diverged`: the explanation of a divergence at the last finite
  state (:func:`uvms_pin.sim.divergence.explain_divergence`).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from uvms_pin._arrays import as_float_array, as_vector
from uvms_pin._threads import max_threads
from uvms_pin.errors import SimulationArgumentError, SimulationError, StateError, UVMSError
from uvms_pin.sim.divergence import explain_divergence
from uvms_pin.sim.fin_drive import FinAngles, fin_force_law
from uvms_pin.sim.motion import JointMotion, QuinticWaypoints
from uvms_pin.sim.recording import SampleRecorder, single_sample
from uvms_pin.sim.sampled_motion import SampledJointMotion
from uvms_pin.system import UVMS

__all__ = ["CompiledPlan", "Drive", "TorqueLaw"]

FloatArray = NDArray[np.float64]
TorqueLaw = Callable[[float, FloatArray, FloatArray], ArrayLike]
"""``(t, q, v) -> force``: a controller's generalized force or a thrust law."""
CompiledPlan = tuple[FloatArray, FloatArray, FloatArray, FloatArray]
"""``(tau, thrust, times, points)`` of the compiled RKMK4 loop (:meth:`Drive.compiled_plan`)."""


class Drive:
    """One run's inputs and the dynamics they make (module docstring).

    Args:
        uvms: The system.
        controller: Generalized force law ``(t, q, v) -> (nv,)`` [N, N m], or None.
        thrust: Thruster resultant ``[R_C0; T_C0]`` in {0} [N, N m]: a law
            ``(t, q, v) -> (6,)``, a constant (6,), or None.
        motion: Prescribed joint motion, or None (not with a controller).
        max_speed: Largest accepted |v| entry [m/s or rad/s] (:meth:`check`).
        joint_torques: Constant joint torques (nv - 6,) [N m] (not with a motion).
        fin_angles: Commanded fin angles [rad] of a model with fins: a law
            ``(t, q, v) -> (n_fins,)``, a constant, or None (all 0); their generalized
            force is added to tau at every evaluation (:mod:`uvms_pin.sim.fin_drive`).
    """

    def __init__(
        self,
        uvms: UVMS,
        controller: TorqueLaw | None,
        thrust: TorqueLaw | ArrayLike | None,
        motion: JointMotion | None,
        max_speed: float,
        joint_torques: ArrayLike | None = None,
        fin_angles: FinAngles = None,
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
            raise SimulationArgumentError("give either a controller (torque law) or a "
                                          "prescribed motion, not both; use thrust= to drive "
                                          "the vehicle")
        self.joint_torques: FloatArray | None = None
        if joint_torques is not None:
            if motion is not None:
                raise SimulationArgumentError(
                    "joint_torques= drives free joints; with a prescribed motion the joints "
                    "follow it (give one of the two)")
            self.joint_torques = as_vector("joint_torques", joint_torques, self.nv - 6).copy()
        self.fin_angles = fin_angles
        self.fin_force = fin_force_law(uvms, fin_angles)
        self.samples: list[dict[str, Any]] = []
        self._zero_tau = np.zeros(self.nv)

    def thrust_at(self, t: float, q: FloatArray, v: FloatArray) -> FloatArray:
        """The thruster resultant (6,) in {0} [N, N m] at (t, q, v); zero without thrust."""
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
        fins = None if self.fin_force is None else self.fin_force(t, q, v)
        if self.motion is not None:  # the fins' vehicle rows join the thrust
            thrust = self.thrust_at(t, q, v) + (0.0 if fins is None else fins[:6])
            sol = uvms.prescribed_joint_dynamics(q, v, self.motion.accelerations(t), thrust)
            return sol.a, sol.tau
        if (self.controller is None and self.thrust is None and self.joint_torques is None
                and fins is None):
            return uvms.forward_dynamics(q, v, self._zero_tau), self._zero_tau
        tau = np.zeros(self.nv)
        if self.controller is not None:
            tau = as_float_array("controller(t, q, v)", self.controller(t, q, v))
            if tau.shape != (self.nv,):
                raise StateError(f"controller(t, q, v) must return {self.nv} numbers, "
                                 f"got shape {tau.shape}")
        tau = tau.copy()
        tau[:6] += self.thrust_at(t, q, v)
        if self.joint_torques is not None:
            tau[6:] += self.joint_torques
        if fins is not None:
            tau += fins
        return uvms.forward_dynamics(q, v, tau), tau

    def f(self, t: float, q: FloatArray, v: FloatArray) -> tuple[FloatArray, FloatArray,
                                                                   FloatArray]:
        """The integrators' right-hand side: the constrained (q, v) and ``a`` there."""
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

    def compiled_plan(self) -> CompiledPlan | None:
        """``(tau, thrust, times, points)`` for the compiled stepper, or None.

        The compiled RKMK4 loop (:meth:`uvms_pin.dynamics.fast.FastDynamics.rk4_run`) covers
        free dynamics under a constant force and the prescribed quintic-waypoint
        motion or a :class:`SampledJointMotion` (its breaks and packed cubic
        coefficients) with a constant thrust; a controller, a thrust law, fins (their
        force depends on the state) or another motion type runs the Python loop.
        """
        if self.controller is not None or self.fin_force is not None or (
                self.thrust is not None and self.constant_thrust is None):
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

    def recorder(self, plan: CompiledPlan, capacity: int) -> SampleRecorder:
        """The array recorder of a compiled run with ``plan`` (:meth:`compiled_plan`)."""
        _, _, times, points = plan
        # the batch of each block on every core (UVMS_PIN_THREADS): its rows are
        # independent, so the results do not depend on the count
        return SampleRecorder(self.uvms, lambda t, q, v, tau: self.sample(t, q, v),
                              capacity, times, points, threads=max_threads())

    def why_diverged(self, t: float, q: FloatArray, v: FloatArray, *, dt: float, method: str,
                     step: int | None) -> str:
        """:func:`uvms_pin.sim.divergence.explain_divergence` at the last finite state.

        Args:
            t: Time of that state [s].
            q: Its configuration (nq,).
            v: Its velocity (nv,) [m/s, rad/s].
            dt: The step [s] (``"adaptive"``: its largest step).
            method: ``"rk4"`` or ``"adaptive"``.
            step: The failing step's number (1-based), if known.
        """
        try:
            tau = self.evaluate(t, q, v)[1]
        except (UVMSError, FloatingPointError, np.linalg.LinAlgError):
            tau = None
        return explain_divergence(self.uvms, q, v, tau, t=t, dt=dt, method=method, step=step)
