"""The fluid the bodies move in: density, gravity and a constant current.

Paper section 40.3.1 assumes a constant flow velocity without vortices; here the
current is a constant, irrotational velocity field, uniform in the world frame W
(z up).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hydrodynamics._checks import finite_vector, non_negative, positive
from hydrodynamics.errors import HydrodynamicsError

__all__ = ["Fluid", "MAX_CURRENT_SPEED", "SEAWATER_DENSITY", "STANDARD_GRAVITY_PAPER"]

SEAWATER_DENSITY = 1025.0
"""Density of seawater [kg/m^3], paper Table 40.2."""

STANDARD_GRAVITY_PAPER = 9.8
"""Gravitational acceleration [m/s^2], paper Table 40.2."""

FIELDS = ("rho", "g", "current")
"""The values of a fluid, in the constructor's order."""

MAX_CURRENT_SPEED = 100.0
"""Largest current speed accepted [m/s]: the fastest ocean and tidal currents are
below 10 m/s; a larger value is a mistake (a unit, an exponent), refused by name
rather than blamed later on the bodies whose forces it overflows."""


@dataclass(frozen=True)
class Fluid:
    """Fluid properties.

    A value left out is filled with its default here, and remembered as not given
    (:attr:`given`): a model loaded with ``Fluid(current=(0.2, 0, 0))`` keeps the
    density and gravity of its description (``uvms_pin.fluid_choice``), while the
    numpy laws read the defaults.

    Attributes:
        rho: Density in [kg/m^3], > 0. Default: seawater, Table 40.2.
        g: Magnitude of gravity in [m/s^2], >= 0, acting along -z of W. Default 9.8
            (Table 40.2).
        current: Current velocity v_c_W, shape (3,), in [m/s], world frame. Constant
            and irrotational (section 40.3.1). Default: still water.
        given: The names of the fields given to the constructor (not compared).
    """

    rho: float | None = None
    g: float | None = None
    current: NDArray[np.float64] | ArrayLike | None = None
    given: frozenset[str] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        given = frozenset(name for name in FIELDS if getattr(self, name) is not None)
        object.__setattr__(self, "given", given)
        rho = SEAWATER_DENSITY if self.rho is None else self.rho
        g = STANDARD_GRAVITY_PAPER if self.g is None else self.g
        current = (0.0, 0.0, 0.0) if self.current is None else self.current
        object.__setattr__(self, "rho", positive("rho (fluid density)", rho, "Fluid: "))
        object.__setattr__(self, "g", non_negative("g (gravity)", g, "Fluid: "))
        object.__setattr__(
            self, "current", finite_vector("current (v_c_W)", current, 3, "Fluid: ")
        )
        largest = float(np.max(np.abs(self.current)))  # the norm of 1e200 overflows
        speed = largest if largest > MAX_CURRENT_SPEED else float(np.linalg.norm(self.current))
        if speed > MAX_CURRENT_SPEED:
            raise HydrodynamicsError(
                f"Fluid: current (v_c_W) {self.current.tolist()} m/s has a speed of at least "
                f"{speed:.4g} m/s, above the physical limit of {MAX_CURRENT_SPEED:g} m/s")

    def over(self, base: Fluid) -> Fluid:
        """The fluid with this one's given values and ``base``'s for the others.

        Args:
            base: Where the values not given here come from (e.g. a description's).

        Returns:
            A fluid whose :attr:`given` is the union of both (a value given by
            neither is the default, which is then also ``base``'s).
        """
        values = {name: getattr(self if name in self.given else base, name)
                  for name in FIELDS if name in self.given | base.given}
        return Fluid(**values)

    @property
    def gravity_W(self) -> NDArray[np.float64]:
        """Gravity vector in W, shape (3,), [m/s^2]: (0, 0, -g)."""
        return np.array([0.0, 0.0, -self.g])

    def with_current(self, current: ArrayLike) -> Fluid:
        """Return a copy with another current [m/s] (world frame), the others as given."""
        return Fluid(current=current).over(self)

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Fluid):
            return NotImplemented
        return (
            self.rho == other.rho
            and self.g == other.g
            and bool(np.array_equal(self.current, other.current))
        )

    def __hash__(self) -> int:
        return hash((self.rho, self.g, tuple(np.asarray(self.current).tolist())))
