"""What every joint actuator model provides: the base class :class:`JointDrive`.

A drive maps the joint angle theta [rad] of one joint of the dynamics model to
the stroke s [m] of the hydraulic cylinder that turns it, and the joint torque
tau [N m] to the cylinder force F [N], by virtual work:

    F ds = tau dtheta   =>   F = tau / (ds/dtheta),     s_dot = (ds/dtheta) theta_dot

``ds/dtheta`` [m/rad] is the drive's signed moment arm (transmission ratio). A
mechanical efficiency eta (1 by default) makes the cylinder supply more when it
drives the joint (``tau theta_dot >= 0``, and when holding still) and less when
the load drives it back (``tau theta_dot < 0``):

    F = tau / (eta ds/dtheta)   (motoring, holding),   F = eta tau / (ds/dtheta)   (braking).

Each drive knows the joint range it must cover (``required_range``, Table 40.1);
it checks on construction that its cylinder's stroke (and, for linkages, its
dead points) allow that range, and raises :class:`ActuationError` naming the
joint otherwise.
"""

from __future__ import annotations

import abc
import math
from collections.abc import Callable
from typing import ClassVar

import numpy as np
from numpy.typing import ArrayLike, NDArray

from uvms_pin.actuation import _checks
from uvms_pin.actuation.cylinder import HydraulicCylinder
from uvms_pin.actuation.errors import ActuationError

__all__ = ["JointDrive", "ANGLE_TOLERANCE", "valid_interval"]

FloatArray = NDArray[np.float64]

ANGLE_TOLERANCE = 1e-9
"""Joint angles this close to a usable-range limit [rad] count as inside it."""


def _deg(x: float) -> str:
    return f"{math.degrees(x):+.2f}"


class JointDrive(abc.ABC):
    """A joint actuator: a hydraulic cylinder and the mechanism it turns the joint with.

    Subclasses are frozen dataclasses with at least the fields ``joint`` (joint
    name in the dynamics model), ``cylinder`` (:class:`HydraulicCylinder`),
    ``required_range`` ((lower, upper) [rad]) and ``efficiency`` (0 < eta <= 1).
    """

    kind: ClassVar[str] = "drive"
    """Short name of the mechanism, for reports."""

    joint: str
    cylinder: HydraulicCylinder
    required_range: tuple[float, float]
    efficiency: float

    # ------------------------------------------------------------- mechanism
    @abc.abstractmethod
    def stroke(self, theta: ArrayLike) -> FloatArray:
        """Cylinder stroke s [m] (0 fully retracted) at joint angle theta [rad]."""

    @abc.abstractmethod
    def stroke_derivative(self, theta: ArrayLike) -> FloatArray:
        """ds/dtheta [m/rad] at joint angle theta [rad]: the signed moment arm."""

    @abc.abstractmethod
    def angle(self, stroke: ArrayLike) -> FloatArray:
        """Joint angle theta [rad] at cylinder stroke s [m], inside the usable range."""

    @abc.abstractmethod
    def usable_range(self) -> tuple[float, float]:
        """Joint angles (lower, upper) [rad] the cylinder can reach from theta = 0's branch.

        Limited by the stroke end stops and, for linkages, by the smallest
        acceptable moment arm (dead points).
        """

    @abc.abstractmethod
    def describe(self) -> str:
        """One line: mechanism and its main dimensions (mm, deg)."""

    def _coverage_hint(self) -> str:
        """Extra advice appended when the required range is not covered."""
        return ""

    # ------------------------------------------------------- derived, shared
    def _check_common(self) -> None:
        """Validate the shared fields; called first by subclasses' ``__post_init__``."""
        owner = type(self).__name__
        _checks.name(owner, "joint", self.joint)
        if not isinstance(self.cylinder, HydraulicCylinder):
            raise ActuationError(f"{owner}.cylinder must be a HydraulicCylinder, got "
                                 f"{self.cylinder!r}", joint=self.joint)
        object.__setattr__(self, "required_range", _checks.angle_range(
            owner, "required_range", self.required_range, self.joint))
        eta = _checks.number(owner, "efficiency", self.efficiency, self.joint)
        if not 0.0 < eta <= 1.0:
            raise ActuationError(f"{owner}.efficiency must be in (0, 1], got {eta!r}",
                                 joint=self.joint)
        object.__setattr__(self, "efficiency", eta)

    def _check_coverage(self) -> None:
        """Raise ActuationError unless :meth:`usable_range` covers ``required_range``."""
        lo, hi = self.usable_range()
        req_lo, req_hi = self.required_range
        if lo > req_lo + ANGLE_TOLERANCE or hi < req_hi - ANGLE_TOLERANCE:
            raise ActuationError(
                f"the {self.kind} ({self.describe()}) reaches joint angles [{_deg(lo)}, "
                f"{_deg(hi)}] deg (span {math.degrees(hi - lo):.2f} deg), which does not cover "
                f"the required range [{_deg(req_lo)}, {_deg(req_hi)}] deg (span "
                f"{math.degrees(req_hi - req_lo):.2f} deg){self._coverage_hint()}",
                joint=self.joint)

    def cylinder_length(self, theta: ArrayLike) -> FloatArray:
        """Pin-to-pin cylinder length [m] at joint angle theta [rad]."""
        return self.cylinder.retracted_length + self.stroke(theta)

    def stroke_rate(self, theta: ArrayLike, theta_dot: ArrayLike) -> FloatArray:
        """Stroke rate s_dot = (ds/dtheta) theta_dot [m/s].

        Args:
            theta: Joint angle [rad].
            theta_dot: Joint rate [rad/s].
        """
        return self.stroke_derivative(theta) * np.asarray(theta_dot, dtype=np.float64)

    def cylinder_force(self, theta: ArrayLike, torque: ArrayLike,
                       theta_dot: ArrayLike = 0.0) -> FloatArray:
        """Cylinder force that applies ``torque`` to the joint [N], positive pushing.

        Args:
            theta: Joint angle [rad].
            torque: Torque the actuator must apply to the joint [N m] (the joint
                entry of the dynamics' generalized force, eq. 40.12).
            theta_dot: Joint rate [rad/s]; only its sign relative to the torque
                matters, and only when ``efficiency < 1`` (module docstring).

        Returns:
            F [N]: ``tau / (ds/dtheta)`` divided by eta when motoring or holding,
            multiplied by eta when braking.
        """
        tau = np.asarray(torque, dtype=np.float64)
        ideal = tau / self.stroke_derivative(theta)
        if self.efficiency == 1.0:
            return ideal
        braking = tau * np.asarray(theta_dot, dtype=np.float64) < 0.0
        return np.where(braking, ideal * self.efficiency, ideal / self.efficiency)

    def torque_capacity(self, theta: ArrayLike, pressure: float) -> tuple[FloatArray, FloatArray]:
        """Largest joint torques the drive can hold at a load pressure [N m].

        Args:
            theta: Joint angle [rad].
            pressure: Available load pressure [Pa].

        Returns:
            (positive, negative): the largest torque magnitudes in the +theta and
            -theta senses (both >= 0), with the efficiency applied (holding).
        """
        push, pull = self.cylinder.force_capacity(pressure)
        k = self.stroke_derivative(theta)
        along = np.where(k > 0.0, push, pull) * np.abs(k) * self.efficiency
        against = np.where(k > 0.0, pull, push) * np.abs(k) * self.efficiency
        return along, against

    def check_angles(self, theta: ArrayLike, times: ArrayLike | None = None) -> None:
        """Raise ActuationError if a joint angle lies outside :meth:`usable_range`.

        Args:
            theta: Joint angles [rad], any shape.
            times: Times of the samples [s] (same shape), to name the first bad one.
        """
        th = np.asarray(theta, dtype=np.float64)
        if not np.all(np.isfinite(th)):
            raise ActuationError("the joint angles contain non-finite values", joint=self.joint)
        lo, hi = self.usable_range()
        bad = (th < lo - ANGLE_TOLERANCE) | (th > hi + ANGLE_TOLERANCE)
        if np.any(bad):
            idx = np.unravel_index(int(np.argmax(bad)), th.shape) if th.ndim else ()
            value = float(th[idx])
            when = ""
            if times is not None:
                when = f" at t = {float(np.asarray(times, dtype=np.float64)[idx]):.6g} s"
            raise ActuationError(
                f"joint angle {_deg(value)} deg{when} is outside the {self.kind}'s usable range "
                f"[{_deg(lo)}, {_deg(hi)}] deg", joint=self.joint)


def valid_interval(valid: Callable[[float], bool], start: float, bound: tuple[float, float],
                   step: float = 1e-3, tol: float = 1e-13) -> tuple[float, float]:
    """The interval around ``start`` on which ``valid`` holds, edges found by bisection.

    Args:
        valid: Predicate of a joint angle [rad]; the set where it holds must be an
            interval (checked on a grid of ``step``).
        start: An angle where ``valid`` holds [rad].
        bound: Search no further than (lower, upper) [rad].
        step: Grid step of the outward scan [rad].
        tol: Width at which the bisection stops [rad].

    Returns:
        (lower, upper) [rad]; an edge equals the bound when ``valid`` holds there.

    Raises:
        ActuationError: if ``valid(start)`` is false.
    """
    if not valid(start):
        raise ActuationError(f"no valid interval: the start angle {start!r} rad is not valid")

    def edge(direction: float, limit: float) -> float:
        inside = start
        while True:
            trial = inside + direction * step
            if (trial - limit) * direction >= 0.0:
                if valid(limit):
                    return limit
                trial = limit
                break
            if not valid(trial):
                break
            inside = trial
        outside = trial
        while abs(outside - inside) > tol:
            mid = 0.5 * (inside + outside)
            if valid(mid):
                inside = mid
            else:
                outside = mid
        return inside

    return edge(-1.0, bound[0]), edge(1.0, bound[1])
