"""The UVMS description: parameter presets and the URDF generator."""

from uvms_pin.description.preset import (
    PAPER_PRESET,
    PRESETS,
    CylinderLink,
    JointRange,
    PresetError,
    UVMSPreset,
    get_preset,
)
from uvms_pin.description.urdf_writer import preset_to_urdf, write_urdf

__all__ = [
    "PAPER_PRESET",
    "PRESETS",
    "CylinderLink",
    "JointRange",
    "PresetError",
    "UVMSPreset",
    "get_preset",
    "preset_to_urdf",
    "write_urdf",
]
