"""The result of the partial (hybrid) dynamics: vehicle free, joints prescribed.

:meth:`uvms_pin.UVMS.prescribed_joint_dynamics` solves the vehicle rows of
``M a + h = tau`` for the vehicle acceleration given the joint accelerations and
the thrust, then the joint rows for the joint torques (paper section 40.4), by the
compiled hybrid articulated-body algorithm.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

__all__ = ["HybridSolution", "VEHICLE_DOF"]

FloatArray = NDArray[np.float64]

VEHICLE_DOF = 6
"""Degrees of freedom of the free-flyer vehicle: v[:6], tau[:6]."""


@dataclass(frozen=True)
class HybridSolution:
    """Result of :meth:`UVMS.prescribed_joint_dynamics`.

    Attributes:
        a: Full generalized acceleration (nv,): vehicle body-frame acceleration
            [m/s^2, rad/s^2] then the prescribed joint accelerations.
        tau: Full generalized force (nv,): the given thrust then the joint
            torques [N m or N] that realize the prescribed motion.
    """

    a: FloatArray
    tau: FloatArray

    @property
    def vehicle_acceleration(self) -> FloatArray:
        """a[:6]: vehicle body-frame acceleration [m/s^2, rad/s^2]."""
        return self.a[:VEHICLE_DOF]

    @property
    def joint_torques(self) -> FloatArray:
        """tau[6:]: joint torques [N m] (or forces [N] for prismatic joints)."""
        return self.tau[VEHICLE_DOF:]
