"""The named presets, looked up by name.

``paper`` (:data:`~uvms_pin.presets.preset.PAPER_PRESET`) and
``bluerov2_heavy_alpha5`` (either spelling; :mod:`uvms_pin.presets.bluerov2_alpha5`).
This module sits above the presets it names (each preset module imports only
:mod:`uvms_pin.presets.preset`), so the lookup makes no import circle.
"""

from __future__ import annotations

from typing import Any

from uvms_pin.presets.bluerov2_alpha5 import BLUEROV2_HEAVY_ALPHA5, BLUEROV2_PRESET_NAME
from uvms_pin.presets.preset import PRESETS, PresetError

__all__ = ["get_preset"]


def get_preset(name: str) -> Any:
    """Look up a preset by name (``paper``, ``bluerov2_heavy_alpha5``; ``-`` = ``_``).

    Raises:
        PresetError: for an unknown name, listing the known ones.
    """
    from uvms_pin.readers.model_names import model_entry, spellings

    known: dict[str, Any] = {**PRESETS, BLUEROV2_PRESET_NAME: BLUEROV2_HEAVY_ALPHA5}
    entry = model_entry(name)  # either spelling, or the name of its bundled model
    try:
        return known[entry.preset if entry is not None else name]
    except KeyError:
        raise PresetError(f"unknown preset {name!r}; known presets: {spellings()}") from None
