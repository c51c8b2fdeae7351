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

A fixed-step run the compiled loop covers (:meth:`uvms_pin.sim.drive.Drive.compiled_plan`)
records arrays: the loop keeps the states of the sample instants and one compiled
batch computes their quantities (:mod:`uvms_pin.sim.recording`); the Python loop
records sample by sample with the same single calls (:meth:`~uvms_pin.sim.drive.Drive.sample`).

The parts: the options checked once (:class:`~uvms_pin.sim.simulate_options.SimulateOptions`),
what drives the run (:class:`~uvms_pin.sim.drive.Drive`), one loop per way of
integrating (:mod:`uvms_pin.sim.loops`: compiled fixed-step, Python fixed-step,
adaptive, controlled) and one error wrapper around each (:mod:`uvms_pin.sim.failures`).

A diverging run (non-finite state, or a speed above ``max_speed``) stops with a
:class:`~uvms_pin.errors.SimulationError` that says when and in which state, and
carries the trajectory computed so far (``error.trajectory``). Ctrl-C raises
:class:`SimulationInterrupted`, which carries it too.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from uvms_pin._arrays import as_vector
from uvms_pin.contact.environment import Valve
from uvms_pin.contact.specs import Constraint
from uvms_pin.sim import defaults
from uvms_pin.sim.drive import Drive, TorqueLaw
from uvms_pin.sim.failures import SimulationInterrupted
from uvms_pin.sim.fin_drive import FinAngles
from uvms_pin.sim.loops import (
    adaptive_loop,
    compiled_fixed_step_loop,
    controlled_loop,
    python_fixed_step_loop,
)
from uvms_pin.sim.motion import JointMotion
from uvms_pin.sim.sensors import SensorConfig
from uvms_pin.sim.simulate_options import METHODS, SimulateOptions, check_contacts
from uvms_pin.sim.trajectory import Trajectory, trajectory_meta
from uvms_pin.system import UVMS

__all__ = ["simulate", "SimulationInterrupted", "METHODS", "trajectory_meta"]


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
    fin_angles: FinAngles = None,
    contacts: Sequence[Constraint] | None = None,
    environment: Sequence[Valve] | None = None,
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
        fin_angles: Commanded fin angles [rad] of a model with fins (UUV Simulator fin
            plugins): a law ``(t, q, v) -> (n_fins,)``, a constant (n_fins,), or None
            (all 0). The fins' lift and drag at these angles
            (:meth:`uvms_pin.UVMS.fin_generalized_force`) join tau at every evaluation
            (with a controller: held over each control period); a model with fins
            always runs the Python loop (:mod:`uvms_pin.sim.fin_drive`).
        contacts: Constraints (Weld, PointAnchor, PlaneContact), bound at ``q0``: the
            Simulator's loop steps the constrained dynamics (:mod:`uvms_pin.sim.constrained`)
            and records their forces (docs/contact.md); needs ``"rk4"`` and no motion.
        environment: Valves, hatches stepped with the robot (:mod:`~uvms_pin.sim.environment_step`).

    Returns:
        The trajectory, sampled at ``t = 0, output_dt, ..., duration``.

    Raises:
        SimulationError: on divergence (with ``.time`` and ``.trajectory``), or when
            ``duration / output_dt`` asks for more samples than ``max_samples``.
        SimulationInterrupted: on Ctrl-C (with ``.trajectory``).
        StateError: for bad initial states or controller outputs.
    """
    check_contacts(contacts, method, motion, environment)
    options = SimulateOptions(
        duration, method=method, dt=dt, output_dt=output_dt, rtol=rtol, atol=atol,
        max_speed=max_speed, progress=progress, notes=notes, max_samples=max_samples,
        control_dt=control_dt, joint_limits=joint_limits, actuation=actuation, sensors=sensors,
        controlled=any(x is not None for x in (controller, contacts, environment)),
        prescribed=motion is not None)
    q = uvms.check_configuration(q0)
    v = np.zeros(uvms.nv) if v0 is None else as_vector("v0", v0, uvms.nv).copy()
    drive = Drive(uvms, controller, thrust, motion, max_speed, joint_torques, fin_angles)
    return _run(uvms, drive, options, q, v, contacts, environment)


def _run(uvms: UVMS, drive: Drive, options: SimulateOptions, q: np.ndarray, v: np.ndarray,
         contacts: Sequence[Constraint] | None,
         environment: Sequence[Valve] | None = None) -> Trajectory:
    """The loop of the run: controlled (or constrained), adaptive, Python or compiled."""
    if drive.controller is not None or contacts is not None or environment is not None:
        return controlled_loop(uvms, drive, options, q, v, contacts, environment)
    if options.method == "adaptive":
        return adaptive_loop(uvms, drive, options, q, v)
    plan = drive.compiled_plan()
    if plan is None:
        return python_fixed_step_loop(uvms, drive, options, q, v)
    return compiled_fixed_step_loop(uvms, drive, options, plan, q, v)
