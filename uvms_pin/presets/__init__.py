"""The UVMS description: parameter presets and the URDF generator."""

from uvms_pin.presets.catalog import get_preset
from uvms_pin.presets.mount import BUNDLED_VEHICLES, mount, vehicle_source
from uvms_pin.presets.preset import (
    PAPER_PRESET,
    PRESETS,
    CylinderLink,
    JointRange,
    PresetError,
    UVMSPreset,
)
from uvms_pin.presets.urdf_writer import preset_to_urdf, write_urdf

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
