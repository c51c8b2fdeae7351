"""Control on top of the model: thrust allocation and optimal control (docs/control.md).

:mod:`uvms_pin.control.crocoddyl` holds the compiled Crocoddyl model of the UVMS
(``DifferentialActionModelUVMS``, ``UVMSActuation``, ``multibody_state``),
:mod:`uvms_pin.control.grasp_action` (``DifferentialActionModelGrasp``, ``loop_state``: the
UVMS in closed loops with valves),
:mod:`uvms_pin.control.mpc` (``MPC``, ``MPCStats``) and
:mod:`uvms_pin.control.observer` (``DisturbanceObserver``); they are imported on first use
of one of their names here, so importing this package does not need crocoddyl.
"""

from typing import Any

from uvms_pin.control.allocation import Allocation, AllocationError, Allocator, allocate

__all__ = ["Allocation", "AllocationError", "Allocator", "allocate"]

_CROCODDYL_NAMES = ("DifferentialActionModelUVMS", "UVMSActuation", "multibody_state",
                    "OptimalControlError")
_LAZY = {**dict.fromkeys(_CROCODDYL_NAMES, "crocoddyl"), "DependencyError": "versions",
         "DifferentialActionModelGrasp": "grasp_action", "loop_state": "grasp_action",
         "MPC": "mpc", "MPCStats": "mpc", "DisturbanceObserver": "observer"}


def __getattr__(name: str) -> Any:
    """The names of the Crocoddyl modules (docstring), imported when first asked for."""
    if name in _LAZY:
        import importlib

        return getattr(importlib.import_module(f"uvms_pin.control.{_LAZY[name]}"), name)
    raise AttributeError(f"module 'uvms_pin.control' has no attribute {name!r}")
