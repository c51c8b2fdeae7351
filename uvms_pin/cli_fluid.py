"""The fluid options of the command line: ``--rho``, ``--fresh-water``, ``--g``.

:func:`add_fluid_arguments` adds them to a command's parser and
:func:`fluid_from_arguments` turns the parsed values into a
:class:`uvms_pin.fluid_choice.FluidChoice`: what the user gives wins, then what the
URDF's simulator plugin blocks give (``<fluid_density>``, ``<uniform_fluid_density>``,
``<default_current>``), then the defaults.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from uvms_pin.cli_args import nonnegative_float, positive_float
from uvms_pin.fluid_choice import FRESH_WATER_DENSITY, FluidChoice, choose_fluid
from uvms_pin.urdf import read_hydro_parameters, read_urdf

__all__ = ["add_fluid_arguments", "fluid_from_arguments"]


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


def fluid_from_arguments(args: argparse.Namespace, urdf: str | Path | None) -> FluidChoice:
    """The fluid of a command: its options, else the URDF's plugin blocks, else defaults.

    Args:
        args: Parsed options of a parser given :func:`add_fluid_arguments`; a
            ``current`` attribute (3 numbers [m/s], world frame, or None) is used
            when present.
        urdf: The command's URDF file (None: the bundled model).

    Raises:
        URDFError: for a missing, unsafe or invalid file.
    """
    # a .xacro input is expanded with the command's --arg and --package-path
    source = read_urdf(urdf, xacro_args=dict(getattr(args, "xacro_arg", [])),
                       package_paths=dict(getattr(args, "package_path", [])),
                       trust_xacro=getattr(args, "trust_xacro", False))
    file_fluid = read_hydro_parameters(source).fluid
    if args.fresh_water:
        rho, rho_source = FRESH_WATER_DENSITY, "--fresh-water"
    else:
        rho, rho_source = args.rho, "--rho"
    current = getattr(args, "current", None)
    return choose_fluid(file_fluid, rho=rho, g=args.g, current_W=current,
                        rho_source=rho_source, g_source="--g", current_source="--current")
