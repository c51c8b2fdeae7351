"""The fluid options of the command line: ``--rho``, ``--fresh-water``, ``--g``.

:func:`add_fluid_arguments` adds them to a command's parser and
:func:`fluid_from_arguments` turns the parsed values into a :class:`CommandFluid`: a
Fluid of the values given, which the model loads over its file's (what the user gives
wins, then what the URDF's simulator plugin blocks give (``<fluid_density>``,
``<uniform_fluid_density>``, ``<default_current>``), then the defaults), and the option
that gave each, for ``uvms info``.
"""

from __future__ import annotations

import argparse
from collections.abc import Mapping
from dataclasses import dataclass

from hydrodynamics import Fluid, HydrodynamicsError
from uvms_pin.cli.args import nonnegative_float, positive_float
from uvms_pin.fluid_choice import FRESH_WATER_DENSITY, FluidError

__all__ = ["CommandFluid", "add_fluid_arguments", "fluid_from_arguments"]


def add_fluid_arguments(parser: argparse.ArgumentParser) -> None:
    """Add ``--rho`` / ``--fresh-water`` (exclusive) and ``--g`` to a parser."""
    group = parser.add_argument_group("fluid (default: the URDF's plugin blocks, else "
                                      "seawater 1025 kg/m^3, g = 9.8 m/s^2)")
    density = group.add_mutually_exclusive_group()
    density.add_argument("--rho", type=positive_float, default=None, metavar="KG_M3",
                         help="fluid density [kg/m^3]")
    density.add_argument("--fresh-water", action="store_true",
                         help=f"fresh water, rho = {FRESH_WATER_DENSITY:g} kg/m^3")
    group.add_argument("--g", type=nonnegative_float, default=None, metavar="M_S2",
                       help="gravity [m/s^2]")


@dataclass(frozen=True)
class CommandFluid:
    """The fluid values a command line gives, and how it gave them.

    Attributes:
        fluid: A :class:`hydrodynamics.Fluid` of the values given (its
            :attr:`~hydrodynamics.Fluid.given`), or None when none is: the model then
            keeps its description's values for the others (:mod:`uvms_pin.fluid_choice`).
        options: Value name (``rho``, ``g``, ``current``) -> the option that gave it.
    """

    fluid: Fluid | None
    options: dict[str, str]

    def sources(self, fluid_sources: Mapping[str, str]) -> dict[str, str]:
        """A model's :attr:`~uvms_pin.system.UVMS.fluid_sources`, with ``given`` named.

        Args:
            fluid_sources: Value name -> source, ``"given"`` (or ``"given, overriding
                ..."``) for what this gave.
        """
        return {name: self.options.get(name, "given") + source[len("given"):]
                if source.split(",")[0] == "given" else source
                for name, source in fluid_sources.items()}


def fluid_from_arguments(args: argparse.Namespace) -> CommandFluid:
    """The fluid values of a command's options (the model's file gives the others).

    The file is not read here: ``UVMS.from_urdf(..., fluid=command.fluid)`` keeps its
    values for what the options leave out.

    Args:
        args: Parsed options of a parser given :func:`add_fluid_arguments`; a
            ``current`` attribute (3 numbers [m/s], world frame, or None) is used
            when present.
    """
    values: dict[str, object] = {}
    options: dict[str, str] = {}
    if args.fresh_water:
        values["rho"], options["rho"] = FRESH_WATER_DENSITY, "--fresh-water"
    elif args.rho is not None:
        values["rho"], options["rho"] = args.rho, "--rho"
    if args.g is not None:
        values["g"], options["g"] = args.g, "--g"
    current = getattr(args, "current", None)
    if current is not None:
        values["current"], options["current"] = tuple(current), "--current"
    try:
        fluid = Fluid(**values) if values else None  # type: ignore[arg-type]
    except HydrodynamicsError as exc:
        raise FluidError(str(exc)) from exc
    return CommandFluid(fluid, options)
