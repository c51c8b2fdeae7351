"""Which fluid a model is simulated in, and where each of its values came from.

Order of precedence, per value (density, gravity, current): what the user gives
(the values given to the ``fluid`` argument's :class:`hydrodynamics.Fluid`, whose
:attr:`~hydrodynamics.Fluid.given` names them, or ``--rho``/``--fresh-water``/
``--g``/``--current`` on the command line), then what the URDF's simulator plugin
blocks give (UUV Simulator's ``<fluid_density>``, gz-sim's
``<uniform_fluid_density>``/``<water_density>`` and ``<default_current>``,
:mod:`uvms_pin.readers.hydro_sources`), then this project's defaults
(:class:`hydrodynamics.Fluid`: seawater 1025 kg/m^3 and g = 9.8 m/s^2 from the
paper's Table 40.2, no current). Both the Pinocchio path and the Kane path use
it, so they simulate the same fluid.

A density the user gives overrides every density of the file, and its source says
which (:func:`given_over_file`); without one, blocks whose densities disagree
(:attr:`~uvms_pin.readers.hydro_sources.FileFluid.conflict`) are refused, naming them.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from hydrodynamics import SEAWATER_DENSITY, STANDARD_GRAVITY_PAPER, Fluid, HydrodynamicsError
from uvms_pin.errors import HydroModelError, UVMSError
from uvms_pin.readers.hydro_sources import FileFluid

__all__ = ["FRESH_WATER_DENSITY", "FluidError", "FluidChoice", "choose_fluid", "fluid_over_file",
           "given_over_file", "require_given"]

FRESH_WATER_DENSITY = 997.0
"""Density of fresh water at 25 degC [kg/m^3] (997.05, CRC Handbook of Chemistry and
Physics, "Density of water"), the value of ``--fresh-water``."""

SOURCE_USER = "given"
SOURCE_DEFAULT_RHO = "default (seawater, paper Table 40.2)"
SOURCE_DEFAULT_G = "default (paper Table 40.2)"
SOURCE_DEFAULT_CURRENT = "default (still water)"


class FluidError(UVMSError, ValueError):
    """A fluid value given by the user is invalid."""


@dataclass(frozen=True)
class FluidChoice:
    """The fluid and the source of each of its values.

    Attributes:
        fluid: The fluid.
        rho_source: Where the density came from.
        g_source: Where gravity came from.
        current_source: Where the current came from.
    """

    fluid: Fluid
    rho_source: str
    g_source: str
    current_source: str


def choose_fluid(
    file_fluid: FileFluid | None,
    *,
    rho: float | None = None,
    g: float | None = None,
    current_W: ArrayLike | None = None,
) -> FluidChoice:
    """The fluid from the user's values, else the file's, else the defaults.

    Args:
        file_fluid: What the URDF's plugin blocks give (None: nothing).
        rho: Density given by the user [kg/m^3], or None.
        g: Gravity given by the user [m/s^2], or None.
        current_W: Current given by the user, world frame [m/s], shape (3,), or None.

    Returns:
        The fluid and where each value came from.

    Raises:
        FluidError: for a non-positive or non-finite density, a negative gravity or
            a current that is not 3 finite numbers.
        HydroModelError: naming the file, when its blocks' densities (currents)
            disagree and no density (current) is given.
    """
    file_fluid = file_fluid or FileFluid()
    rho_source = g_source = current_source = SOURCE_USER
    if rho is None:
        if file_fluid.rho is not None:
            rho, rho_source = file_fluid.rho, str(file_fluid.rho_source)
        elif file_fluid.conflict is not None:
            raise HydroModelError(f"{file_fluid.conflict}; give the density (--rho KG_M3, "
                                  "or fluid=Fluid(rho=...)), which overrides them",
                                  path=file_fluid.label)
        else:
            rho, rho_source = SEAWATER_DENSITY, SOURCE_DEFAULT_RHO
    else:
        rho_source = given_over_file(rho, file_fluid)
    if g is None:
        g, g_source = STANDARD_GRAVITY_PAPER, SOURCE_DEFAULT_G
    if current_W is None:
        if file_fluid.current_W is not None:
            current_W, current_source = file_fluid.current_W, str(file_fluid.current_source)
        elif file_fluid.current_conflict is not None:
            raise HydroModelError(f"{file_fluid.current_conflict}; give the current (--current "
                                  "X Y Z, or fluid=Fluid(current=...)), which overrides them",
                                  path=file_fluid.label)
        else:
            current_W, current_source = np.zeros(3), SOURCE_DEFAULT_CURRENT
    else:
        current_source = _current_over_file(current_W, file_fluid)
    try:
        fluid = Fluid(rho=rho, g=g, current=current_W)
    except HydrodynamicsError as exc:
        raise FluidError(str(exc)) from exc
    return FluidChoice(fluid, rho_source, g_source, current_source)


def given_over_file(rho: float, file_fluid: FileFluid) -> str:
    """The source of a density the user gives: ``given``, with what it overrides.

    Args:
        rho: The user's density [kg/m^3].
        file_fluid: What the URDF's plugin blocks give.

    Returns:
        ``"given"``, or ``"given, overriding the file's 1028 kg/m^3 (UUV block
        <fluid_density>)"`` when a block gives another density (the one note saying
        what was overridden).
    """
    others = sorted({(r, src) for r, src in file_fluid.densities if r != rho})
    return _overriding([f"{r:g} kg/m^3 ({src})" for r, src in others])


def _current_over_file(current_W: ArrayLike, file_fluid: FileFluid) -> str:
    """The source of a current the user gives: ``given``, with the file's it overrides."""
    try:
        given = tuple(float(x) for x in np.asarray(current_W, dtype=np.float64).ravel())
    except (TypeError, ValueError):
        return SOURCE_USER  # Fluid refuses it below, naming the value
    return _overriding([f"{list(c)} m/s ({src})" for c, src in file_fluid.currents
                        if c != given])


def _overriding(others: list[str]) -> str:
    """``given``, with the file's values it overrides when there are some (one note)."""
    if not others:
        return SOURCE_USER
    return f"{SOURCE_USER}, overriding the file's " + ", ".join(others)


def fluid_over_file(fluid: Fluid | None, file_fluid: FileFluid | None) -> FluidChoice:
    """The fluid of a model: the values given in ``fluid``, the file's for the others.

    ``Fluid(current=(0.2, 0, 0))`` on a fresh-water description keeps its 997 kg/m^3;
    ``Fluid()`` gives no value and is refused as ambiguous (:func:`require_given`).

    Args:
        fluid: What the user gave (None: nothing).
        file_fluid: What the URDF's plugin blocks give (None: nothing).

    Returns:
        The fluid and where each value came from.

    Raises:
        FluidError: for a Fluid with no value given.
    """
    given = frozenset() if fluid is None else fluid.given
    if fluid is not None:
        require_given(fluid)
    return choose_fluid(file_fluid,
                        rho=fluid.rho if "rho" in given else None,  # type: ignore[union-attr]
                        g=fluid.g if "g" in given else None,  # type: ignore[union-attr]
                        current_W=fluid.current if "current" in given  # type: ignore[union-attr]
                        else None)


def require_given(fluid: Fluid) -> Fluid:
    """Refuse ``Fluid()``: it gives no value, so it could mean the defaults or no change.

    Before values were remembered as given, ``fluid=Fluid()`` replaced a model's fluid
    with the defaults; now the values not given keep the model's, so an empty Fluid
    would silently change meaning. It is refused, with both spellings.

    Raises:
        FluidError: saying how to ask for either.
    """
    if not fluid.given:
        raise FluidError("fluid=Fluid() gives no value: pass the values to change (e.g. "
                         "Fluid(current=(0, 0, 0)) for still water; "
                         "Fluid(rho=1025.0, g=9.8, current=(0, 0, 0)) for the defaults), "
                         "or fluid=None to keep the model's fluid")
    return fluid
