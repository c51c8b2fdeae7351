"""The error of the constrained dynamics (:mod:`uvms_pin.contact`)."""

from __future__ import annotations

from uvms_pin.errors import UVMSError

__all__ = ["ContactError"]


class ContactError(UVMSError, ValueError):
    """A constraint is invalid for its model, or the constrained dynamics has no solution.

    One line naming the constraint's frame, the argument and the value: an unknown
    frame, a friction coefficient < 0, a zero normal, redundant or inconsistent welds,
    a contact problem the solver did not solve to its tolerance.
    """
