"""Joint limits in simulation: the inelastic stop, its events and the three modes.

A joint limit is a hard stop, modelled as an **inelastic unilateral constraint**
applied after each integrator step (the specification of the compiled stepper's
stop, ``Stepper::stop_at_limits`` in ``uvms_pin/native/src/stepper.hpp``, which must
give the same numbers):

1. every joint beyond a limit is put back on it (``q_j = upper_j`` or ``lower_j``);
2. the set S of joints on a limit whose velocity points outward (``v_j > 0`` on the
   upper limit, ``v_j < 0`` on the lower one) receives the impulse that removes
   that velocity and conserves the rest of the system's momentum:

       v+ = v - M^-1 E lambda,   (E^T M^-1 E) lambda = E^T v,

   with ``E = [e_j for j in S]`` (unit columns of the joints' speeds) and M the
   total mass matrix with added mass at the clamped configuration. Then
   ``E^T v+ = 0`` (the stopped joints rest), ``M (v+ - v) = -E lambda`` lies in
   the span of E (the momentum ``w^T M v`` along every free direction w, one with
   ``E^T w = 0``, is kept: the vehicle's momentum when only joints stop), and the
   kinetic energy drops by
   ``1/2 lambda^T (E^T M^-1 E) lambda >= 0`` (a perfectly plastic impact);
3. a joint on a limit that the impulse turns outward is added to S and the impulse
   is solved again (at most one pass per joint).

Why not a stiff damped spring: a spring stiff enough to hold a 9 N m joint within
a millidegree needs ``k ~ 1e4 N m/rad``; with the arm links' inertia (~1e-3 kg m^2)
its period is ~2 ms, below the 1 ms - 5 ms steps the library runs at, so explicit
RK4 would go unstable or need a step 10x smaller. The inelastic stop has no
stiffness, no step-size condition and exactly zero penetration after each step; its
cost is one mass-matrix evaluation and factorization in the steps where a joint is
on a limit (Moreau's time-stepping view of an impact, without friction).

Modes (:data:`JOINT_LIMIT_MODES`): ``"stop"`` (the default for joints with finite
limits), ``"ignore"`` (the joints pass through, as before this module) and
``"error"`` (a :class:`JointLimitError` naming the joint, the value, the limit and
the time at the first step that ends beyond a limit).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from uvms_pin.errors import SimulationError

__all__ = [
    "JOINT_LIMIT_MODES",
    "JointLimitError",
    "JointLimitEvent",
    "stop_at_limits",
    "limit_arrays",
    "ContactTracker",
    "limit_error",
]

FloatArray = NDArray[np.float64]

JOINT_LIMIT_MODES = ("stop", "ignore", "error")
"""Accepted values of ``joint_limits=``."""

VEHICLE_DOF = 6


class JointLimitError(SimulationError):
    """A joint went beyond its limit with ``joint_limits="error"``."""


@dataclass(frozen=True)
class JointLimitEvent:
    """A joint reached a limit (the first step of a contact with it).

    Attributes:
        joint: Joint name.
        side: ``"upper"`` or ``"lower"``.
        time: Simulated time [s] at the end of the step that reached the limit.
    """

    joint: str
    side: str
    time: float

    def to_json(self) -> dict[str, object]:
        """The event as a JSON object (the trajectory file's ``joint_limit_events``)."""
        return {"joint": self.joint, "side": self.side, "time": self.time}


def limit_arrays(lower: FloatArray, upper: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Contiguous float64 copies of the joint limits, +-inf where a joint has none.

    Args:
        lower: Lower joint limits [rad or m] (n_joints,); -inf or NaN for none.
        upper: Upper joint limits [rad or m] (n_joints,); +inf or NaN for none.
    """
    lo = np.where(np.isnan(lower), -np.inf, np.asarray(lower, dtype=np.float64))
    hi = np.where(np.isnan(upper), np.inf, np.asarray(upper, dtype=np.float64))
    return np.ascontiguousarray(lo), np.ascontiguousarray(hi)


def stop_at_limits(
    q: FloatArray,
    v: FloatArray,
    M: FloatArray,
    lower: FloatArray,
    upper: FloatArray,
) -> tuple[FloatArray, FloatArray, NDArray[np.int8]]:
    """The inelastic stop after one step (the specification; see the module docstring).

    Args:
        q: Configuration after the step (nq,) = [p_W, quaternion xyzw, joints].
        v: Velocity after the step (nv,) = [twist in {0}, joint rates].
        M: Total mass matrix with added mass (nv, nv) at the *clamped*
            configuration (``q`` with its joints put back on their limits)
            [kg, kg m, kg m^2].
        lower: Lower joint limits (nv - 6,) [rad or m], -inf for none.
        upper: Upper joint limits (nv - 6,) [rad or m], +inf for none.

    Returns:
        ``(q, v, events)``: new arrays; ``events[j]`` is +1 when joint j was beyond
        its upper limit, -1 beyond its lower limit, 0 otherwise.
    """
    q = np.array(q, dtype=np.float64)
    v = np.array(v, dtype=np.float64)
    nd = v.shape[0] - VEHICLE_DOF
    joints = q[7:]
    events = np.zeros(nd, dtype=np.int8)
    events[joints > upper] = 1
    events[joints < lower] = -1
    joints[:] = np.clip(joints, lower, upper)
    rates = v[VEHICLE_DOF:]
    on_upper = joints >= upper
    on_lower = joints <= lower
    active = np.zeros(nd, dtype=bool)
    for _ in range(nd):
        outward = (on_upper & (rates > 0.0)) | (on_lower & (rates < 0.0))
        grow = outward & ~active
        if not grow.any():
            break
        active |= grow
        cols = VEHICLE_DOF + np.flatnonzero(active)
        minv_e = np.linalg.solve(M, np.eye(v.shape[0])[:, cols])  # M^-1 E
        lam = np.linalg.solve(minv_e[cols, :], v[cols])  # (E^T M^-1 E) lambda = E^T v
        v = v - minv_e @ lam
        v[cols] = 0.0  # exactly at rest (round-off of the solve)
        rates = v[VEHICLE_DOF:]
    return q, v, events


class ContactTracker:
    """Turns per-step stop rows (+1 / -1 / 0 per joint) into contact-onset events.

    A joint's contact starts at a step whose row is non-zero after a step whose row
    was zero; a joint held on a limit (pushed beyond it every step) is one event.

    Args:
        joint_names: Names of q[7:].
        dt: Step [s] (row r of a call with first step k0 ends at ``(k0 + r + 1) dt``).
    """

    def __init__(self, joint_names: tuple[str, ...], dt: float):
        self.joint_names = joint_names
        self.dt = dt
        self.events: list[JointLimitEvent] = []
        self._contact = np.zeros(len(joint_names), dtype=bool)

    def note(self, rows: NDArray[np.int8], k0: int) -> None:
        """Record the onsets in ``rows`` (n_steps, n_joints) of steps k0, k0 + 1, ..."""
        if not rows.size:
            return
        if not rows.any():
            self._contact[:] = False
            return
        for r, row in enumerate(rows):
            contact = row != 0
            for j in np.flatnonzero(contact & ~self._contact):
                self.events.append(JointLimitEvent(self.joint_names[j],
                                                   "upper" if row[j] > 0 else "lower",
                                                   (k0 + r + 1) * self.dt))
            self._contact = contact


def limit_error(joint_names: tuple[str, ...], row: NDArray[np.int8], q: FloatArray,
                lower: FloatArray, upper: FloatArray, t: float,
                trajectory: object = None) -> JointLimitError:
    """The error of ``joint_limits="error"`` for the first joint flagged in ``row``."""
    j = int(np.flatnonzero(row)[0])
    side = "upper" if row[j] > 0 else "lower"
    limit = upper[j] if side == "upper" else lower[j]
    return JointLimitError(
        f"joint '{joint_names[j]}' reached {q[7 + j]:.6g} beyond its {side} limit {limit:.6g} "
        f"at t = {t:.6g} s (joint_limits='error')", time=t, trajectory=trajectory)
