"""Control on top of the model: thrust allocation (docs/control.md)."""

from uvms_pin.control.allocation import Allocation, AllocationError, Allocator, allocate

__all__ = ["Allocation", "AllocationError", "Allocator", "allocate"]
