"""Shared part of the drives with a constant ratio ds/dtheta (private).

The rack and pinion and the groove cam both turn the stroke into the angle
linearly: ``s = s_0 + k theta`` with a constant signed ratio k [m/rad].
"""

from __future__ import annotations

import abc

import numpy as np
from numpy.typing import ArrayLike, NDArray

from uvms_pin.actuation import _checks
from uvms_pin.actuation.drive import JointDrive
from uvms_pin.actuation.errors import ActuationError

__all__ = ["LinearDrive"]

FloatArray = NDArray[np.float64]


class LinearDrive(JointDrive):
    """A drive with ``s = stroke_at_zero + ratio * theta`` (subclasses set ``ratio``).

    Subclasses are frozen dataclasses with the fields of :class:`JointDrive` plus
    ``stroke_at_zero`` [m] and ``extends_with_angle``.
    """

    stroke_at_zero: float
    extends_with_angle: bool

    @property
    @abc.abstractmethod
    def ratio(self) -> float:
        """ds/dtheta [m/rad], constant and signed."""

    def _check_linear(self) -> None:
        owner = type(self).__name__
        s0 = _checks.nonnegative(owner, "stroke_at_zero", self.stroke_at_zero, self.joint)
        if s0 > self.cylinder.stroke:
            raise ActuationError(
                f"{owner}.stroke_at_zero {s0!r} m exceeds the cylinder's stroke "
                f"{self.cylinder.stroke!r} m", joint=self.joint)
        object.__setattr__(self, "stroke_at_zero", s0)
        if not isinstance(self.extends_with_angle, bool):
            raise ActuationError(f"{owner}.extends_with_angle must be True or False, got "
                                 f"{self.extends_with_angle!r}", joint=self.joint)

    @property
    def sigma(self) -> float:
        """+1 if the cylinder extends with the joint angle, else -1."""
        return 1.0 if self.extends_with_angle else -1.0

    def stroke(self, theta: ArrayLike) -> FloatArray:
        """Stroke s_0 + k theta [m] at joint angle theta [rad]."""
        return self.stroke_at_zero + self.ratio * np.asarray(theta, dtype=np.float64)

    def stroke_derivative(self, theta: ArrayLike) -> FloatArray:
        """ds/dtheta = k [m/rad] (constant), broadcast to theta's shape."""
        return np.full(np.shape(theta), self.ratio)

    def angle(self, stroke: ArrayLike) -> FloatArray:
        """Joint angle (s - s_0) / k [rad] at stroke s [m]."""
        return (np.asarray(stroke, dtype=np.float64) - self.stroke_at_zero) / self.ratio

    def usable_range(self) -> tuple[float, float]:
        """Joint angles (lower, upper) [rad] between the stroke end stops."""
        ends = sorted((float(self.angle(0.0)), float(self.angle(self.cylinder.stroke))))
        return ends[0], ends[1]

    def _coverage_hint(self) -> str:
        lo, hi = self.required_range
        need = abs(self.ratio) * (hi - lo)
        return (f"; the range needs a stroke of {1e3 * need:.2f} mm at {1e3 * abs(self.ratio):.4g}"
                f" mm/rad, the cylinder has {1e3 * self.cylinder.stroke:g} mm")
