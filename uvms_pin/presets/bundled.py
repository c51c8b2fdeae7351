"""Bundled models by name: ``bluerov2_heavy_alpha5`` -> ``urdf/bluerov2_heavy_alpha5.urdf``."""

from __future__ import annotations

from pathlib import Path

from uvms_pin.readers.safe_xml import BUNDLED_MODELS, bundled_urdf_path

__all__ = ["resolve_model"]


def resolve_model(model: str | Path | None) -> Path | None:
    """The URDF path of a bundled model name, or ``model`` itself as a path.

    Args:
        model: A name of :data:`uvms_pin.readers.safe_xml.BUNDLED_MODELS`, a URDF path, or
            None (the default bundled model: None is returned, as the loaders expect).

    The water a bundled model was identified in travels in its URDF (the BlueROV2's
    UUV Simulator block gives ``<fluid_density>997</fluid_density>``), so the loaders
    pick it up unless the user gives a fluid.
    """
    if model is None:
        return None
    if str(model) in BUNDLED_MODELS:
        return bundled_urdf_path(str(model))
    return Path(model)
