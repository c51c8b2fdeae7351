"""The UVMS description: parameter presets and the URDF generator."""

from uvms_pin.description.catalog import get_preset
from uvms_pin.description.mount import BUNDLED_VEHICLES, mount, vehicle_source
from uvms_pin.description.preset import (
    PAPER_PRESET,
    PRESETS,
    CylinderLink,
    JointRange,
    PresetError,
    UVMSPreset,
)
from uvms_pin.description.urdf_writer import preset_to_urdf, write_urdf

__all__ = [
    "BUNDLED_VEHICLES",
    "PAPER_PRESET",
    "PRESETS",
    "CylinderLink",
    "JointRange",
    "PresetError",
    "UVMSPreset",
    "get_preset",
    "mount",
    "preset_to_urdf",
    "vehicle_source",
    "write_urdf",
]
