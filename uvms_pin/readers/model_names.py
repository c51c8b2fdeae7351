"""Names of the bundled models and presets: one canonical spelling, every spelling read.

A bundled model is a URDF shipped with the package (``urdf/<name>.urdf``); each is the
output of a preset (:mod:`uvms_pin.presets`), so a model name and its preset name
are the same model. A name is read with ``-`` and ``_`` as the same character and
without regard to case: ``bluerov2-heavy-alpha5``, ``BlueROV2_Heavy_Alpha5`` and
``bluerov2_heavy_alpha5`` are one model. It is printed in its canonical form, the
file's stem with underscores (``bluerov2_heavy_alpha5``). ``paper`` (the preset's
name) is an alias of ``uvms_five_function``.

This module imports nothing of the package: the readers, the presets and the command
line all use it.
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["BundledModel", "CATALOG", "DEFAULT_MODEL", "canonical_model_name", "model_entry",
           "spellings"]


@dataclass(frozen=True)
class BundledModel:
    """One bundled model.

    Attributes:
        name: Canonical name, the stem of ``urdf/<name>.urdf``.
        preset: Name of the preset it is generated from (``uvms urdf --preset``).
        aliases: Other names of it (read like the canonical one).
        summary: One line saying what it is.
    """

    name: str
    preset: str
    aliases: tuple[str, ...]
    summary: str


CATALOG: tuple[BundledModel, ...] = (
    BundledModel("uvms_five_function", "paper", ("paper",),
                 "the paper's UVMS, Table 40.2 as printed: 70 kg box vehicle, five-function "
                 "arm, seawater (default; buoyant, --trim for the trimmed one)"),
    BundledModel("bluerov2_heavy_alpha5", "bluerov2-heavy-alpha5", (),
                 "BlueROV2 Heavy with a Reach Alpha 5 arm, fresh water 997 kg/m^3 "
                 "(docs/models.md)"),
)
"""The bundled models, the default first."""

DEFAULT_MODEL = CATALOG[0].name
"""The model a command reads when it is given none."""


def _key(text: str) -> str:
    return text.strip().lower().replace("-", "_")


def model_entry(text: str) -> BundledModel | None:
    """The bundled model a name (any spelling, an alias, a preset name) means, or None."""
    key = _key(str(text))
    for entry in CATALOG:
        if key in {_key(n) for n in (entry.name, entry.preset, *entry.aliases)}:
            return entry
    return None


def canonical_model_name(text: str) -> str | None:
    """The canonical name of a bundled model named in any spelling, or None.

    >>> canonical_model_name("BlueROV2-Heavy-Alpha5")
    'bluerov2_heavy_alpha5'
    >>> canonical_model_name("paper")
    'uvms_five_function'
    """
    entry = model_entry(text)
    return None if entry is None else entry.name


def spellings() -> str:
    """The names accepted, for messages: ``uvms_five_function (paper), bluerov2_heavy_alpha5``."""
    return ", ".join(e.name + (f" ({', '.join(e.aliases)})" if e.aliases else "")
                     for e in CATALOG)
