"""Control on top of the model: thrust allocation and optimal control (docs/control.md).

:mod:`uvms_pin.control.crocoddyl` (the optional extra ``[mpc]``) holds the Crocoddyl model
of the UVMS (``DifferentialActionModelUVMS``, ``StateUVMS``, ``UVMSActuation`` and the
residuals); it is imported on first use of one of its names here, so importing this
package does not need crocoddyl.
"""

from typing import Any

from uvms_pin.control.allocation import Allocation, AllocationError, Allocator, allocate

__all__ = ["Allocation", "AllocationError", "Allocator", "allocate"]

_CROCODDYL_NAMES = ("DifferentialActionModelUVMS", "StateUVMS", "UVMSActuation",
                    "ResidualState", "ResidualFrameTranslation", "ResidualFramePlacement",
                    "OptimalControlError")


def __getattr__(name: str) -> Any:
    """The names of :mod:`uvms_pin.control.crocoddyl`, imported when first asked for."""
    if name in _CROCODDYL_NAMES:
        from uvms_pin.control import crocoddyl

        return getattr(crocoddyl, name)
    raise AttributeError(f"module 'uvms_pin.control' has no attribute {name!r}")
