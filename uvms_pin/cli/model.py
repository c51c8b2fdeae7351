"""The model options of the command line: ``--trim`` (and which model the user has).

The bundled model (``urdf/uvms_five_function.urdf``, the ``paper`` preset) is the
paper's Table 40.2 taken literally: a 70 kg vehicle that displaces about 179 kg of
seawater, so it rises (about 110 kg buoyant, DESIGN.md). ``--trim`` gives instead
the vehicle of the volume-ratio study (:mod:`sims.volume_ratio`, variant
``trimmed``): the same preset ballasted by :func:`uvms_pin.trim.trim_preset` for
neutral buoyancy in the command's fluid, with the system's center of gravity
:data:`uvms_pin.trim.DEFAULT_BG` below its center of buoyancy, at the arm's zero
configuration. :func:`model_label` says in words which model a command uses.
"""

from __future__ import annotations

import argparse
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

from hydrodynamics import Fluid
from uvms_pin.cli.args import UsageError

if TYPE_CHECKING:
    from uvms_pin.system import UVMS

__all__ = ["ModelChoice", "TrimUsageError", "add_model_arguments", "load_model",
           "model_from_arguments"]

TRIM_HELP = ("the study's trimmed vehicle instead of the literal Table 40.2 one: the bundled "
             "model ballasted for neutral buoyancy, center of gravity {bg:g} m below the "
             "center of buoyancy (bundled model only; default: literal, which is about 110 kg "
             "buoyant and rises)")


class TrimUsageError(UsageError):
    """``--trim`` given with a URDF file (only the bundled model's preset can be trimmed)."""


@dataclass(frozen=True)
class ModelChoice:
    """The URDF a command loads and what it is.

    Attributes:
        path: URDF file to load, or None when ``urdf_text`` is given or for the bundled
            model.
        urdf_text: URDF text of the trimmed model, or None.
        label: One line saying which model this is (printed by ``uvms info``).
    """

    path: Path | None
    urdf_text: str | None
    label: str


def add_model_arguments(parser: argparse.ArgumentParser) -> None:
    """Add ``--trim`` to a command whose optional URDF argument is ``urdf``."""
    from uvms_pin.trim import DEFAULT_BG

    parser.add_argument("--trim", action="store_true", help=TRIM_HELP.format(bg=DEFAULT_BG))


def model_from_arguments(args: argparse.Namespace, fluid: Fluid | None) -> ModelChoice:
    """The model a command uses: the URDF given, the bundled one, or the bundled one trimmed.

    Args:
        args: Parsed options with ``urdf`` (a path or None) and ``trim``.
        fluid: The fluid values the command gives (the trim is for neutral buoyancy
            in it, the preset's values for the others), or None.

    Raises:
        TrimUsageError: for ``--trim`` with a URDF file.
        TrimError: when the preset cannot be trimmed in this fluid.
    """
    if not getattr(args, "trim", False):
        if args.urdf is not None:
            from uvms_pin.readers.safe_xml import BUNDLED_MODELS

            kind = "the bundled model" if str(args.urdf) in BUNDLED_MODELS else "the URDF file"
            return ModelChoice(args.urdf, None, f"{kind} {args.urdf}")
        return ModelChoice(None, None, "literal: the paper's Table 40.2 as printed (70 kg "
                                       "vehicle, buoyant; uvms info --trim for the trimmed one)")
    if args.urdf is not None:
        raise TrimUsageError(f"argument --trim: only the bundled model can be trimmed (it is "
                             f"a preset), not the URDF file '{args.urdf}'")
    from uvms_pin.presets import PAPER_PRESET, preset_to_urdf
    from uvms_pin.trim import DEFAULT_BG, trim_preset

    preset_fluid = Fluid(rho=PAPER_PRESET.fluid_density, g=PAPER_PRESET.gravity)
    result = trim_preset(PAPER_PRESET, bg=DEFAULT_BG,
                         fluid=preset_fluid if fluid is None else fluid.over(preset_fluid))
    label = (f"trimmed: the bundled model ballasted for neutral buoyancy (vehicle "
             f"{result.preset.vehicle_mass:.4g} kg, BG = {DEFAULT_BG:g} m), as in uvms paper")
    return ModelChoice(None, preset_to_urdf(result.preset), label)


def load_model(model: ModelChoice, **kwargs: object) -> UVMS:
    """The UVMS of a :class:`ModelChoice` (keyword arguments of ``UVMS.from_urdf``)."""
    from uvms_pin.system import UVMS

    if model.urdf_text is not None:  # a preset's text: no xacro to expand
        kwargs = {k: v for k, v in kwargs.items() if k not in ("xacro_args", "trust_xacro")}
        return UVMS.from_urdf_text(model.urdf_text, **kwargs)  # type: ignore[arg-type]
    return UVMS.from_urdf(model.path, **kwargs)  # type: ignore[arg-type]
