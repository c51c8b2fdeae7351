"""uvms-pin: dynamics of an underwater vehicle-manipulator system.

>>> from uvms_pin import UVMS
>>> uvms = UVMS.from_urdf()          # the bundled five-function UVMS
>>> uvms.nq, uvms.nv
(11, 10)

Heavy modules (Pinocchio) are imported on first use of a name, so that
``uvms_pin.kane`` and the URDF tools work without Pinocchio.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

from hydrodynamics import Fluid, HydrodynamicsError
from uvms_pin.errors import (
    ExportError,
    HydroModelError,
    HydroModelWarning,
    ModelMismatchError,
    SimulationArgumentError,
    SimulationError,
    StateError,
    UnsafeXMLError,
    URDFError,
    URDFFileNotFoundError,
    URDFStructureError,
    UVMSError,
)

__version__ = "0.1.0"

_LAZY = {
    "UVMS": "uvms_pin.system",
    "HybridSolution": "uvms_pin.system",
    "HydroOptions": "uvms_pin.dynamics.options",
    "TERMS": "uvms_pin.dynamics.options",
    "UVMSPreset": "uvms_pin.presets",
    "PAPER_PRESET": "uvms_pin.presets",
    "preset_to_urdf": "uvms_pin.presets",
    "write_urdf": "uvms_pin.presets",
    "bundled_urdf_path": "uvms_pin.readers",
}

__all__ = [
    "ExportError",
    "Fluid",
    "HydroModelError",
    "HydroModelWarning",
    "HydrodynamicsError",
    "ModelMismatchError",
    "SimulationError",
    "SimulationArgumentError",
    "StateError",
    "URDFError",
    "URDFFileNotFoundError",
    "URDFStructureError",
    "UVMSError",
    "UnsafeXMLError",
    "__version__",
    # lazily imported (see _LAZY)
    "HybridSolution",
    "HydroOptions",
    "PAPER_PRESET",
    "TERMS",
    "UVMS",
    "UVMSPreset",
    "bundled_urdf_path",
    "preset_to_urdf",
    "write_urdf",
]

if TYPE_CHECKING:  # pragma: no cover
    from uvms_pin.dynamics.options import TERMS, HydroOptions
    from uvms_pin.presets import PAPER_PRESET, UVMSPreset, preset_to_urdf, write_urdf
    from uvms_pin.readers import bundled_urdf_path
    from uvms_pin.system import UVMS, HybridSolution


def __getattr__(name: str) -> Any:
    module = _LAZY.get(name)
    if module is None:
        raise AttributeError(f"module 'uvms_pin' has no attribute {name!r}")
    value = getattr(importlib.import_module(module), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(__all__)
