"""The error type of the actuation package."""

from __future__ import annotations

from uvms_pin.errors import UVMSError

__all__ = ["ActuationError"]


class ActuationError(UVMSError, ValueError):
    """An actuator model or an actuation request is invalid.

    The message names the joint (when there is one) and the offending value,
    e.g. ``joint 'upper_arm_lift': ...``.

    Attributes:
        joint: Name of the joint concerned, or None.
    """

    def __init__(self, message: str, *, joint: str | None = None):
        self.joint = joint
        prefix = f"joint '{joint}': " if joint is not None else ""
        super().__init__(prefix + message)
