"""Bundled models by name: their URDF file and the water they were identified in."""

from __future__ import annotations

from pathlib import Path

from hydrodynamics import Fluid
from uvms_pin.description.bluerov2_alpha5 import FRESH_WATER_DENSITY, G
from uvms_pin.urdf.safe_xml import BUNDLED_MODELS, bundled_urdf_path

__all__ = ["MODEL_FLUIDS", "resolve_model"]

MODEL_FLUIDS: dict[str, Fluid] = {
    "bluerov2_heavy_alpha5": Fluid(rho=FRESH_WATER_DENSITY, g=G),
}
"""Fluid of a bundled model when it is not the default seawater: the BlueROV2 + Alpha 5
was recorded in the (fresh water) Hinsdale pool."""


def resolve_model(model: str | Path | None) -> tuple[Path | None, Fluid | None]:
    """``(URDF path, fluid)`` of a bundled model name, or ``(path, None)`` for a file.

    Args:
        model: A name of :data:`uvms_pin.urdf.safe_xml.BUNDLED_MODELS`, a URDF path, or
            None (the default bundled model; path None).
    """
    if model is None:
        return None, None
    if str(model) in BUNDLED_MODELS:
        return bundled_urdf_path(str(model)), MODEL_FLUIDS.get(str(model))
    return Path(model), None
