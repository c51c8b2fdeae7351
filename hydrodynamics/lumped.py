"""Lumped loads: a point mass and a displaced volume fixed at a point of a link.

Ballast, foam, a DVL or a battery pod whose shape does not matter for the flow:
the URDF's ``<hydrodynamics><lumped name=... mass=... volume=... xyz=.../>``.
A lumped load adds its mass ``m`` at ``p_L`` to the link's rigid inertia (mass
and the parallel-axis inertia ``m (|p|^2 I - p p^T)`` about the link origin) and
its volume ``V`` at ``p_L`` to the link's buoyancy (the buoyancy force ``rho V g``
acts at ``p_L``, eq. 40.9 of the paper). It has no drag and no added mass.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hydrodynamics._checks import finite_vector, non_negative
from hydrodynamics.errors import HydrodynamicsError

__all__ = ["LumpedLoad"]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class LumpedLoad:
    """A point mass and a point volume at one point of a link frame L.

    Attributes:
        name: The load's name (non-empty, unique within its link).
        mass: Rigid mass [kg], >= 0.
        volume: Displaced volume [m^3], >= 0.
        position_L: Where the mass and the volume sit, in the link frame L [m],
            shape (3,).

    A load with neither mass nor volume is refused (it would be silently
    ignored).
    """

    name: str
    mass: float
    volume: float
    position_L: FloatArray | ArrayLike = (0.0, 0.0, 0.0)

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name.strip():
            raise HydrodynamicsError(
                f"lumped load name must be a non-empty string, got {self.name!r}"
            )
        where = f"lumped load '{self.name}': "
        object.__setattr__(self, "mass", non_negative("mass", self.mass, where))
        object.__setattr__(self, "volume", non_negative("volume", self.volume, where))
        object.__setattr__(self, "position_L", finite_vector("xyz", self.position_L, 3, where))
        if self.mass == 0.0 and self.volume == 0.0:
            raise HydrodynamicsError(f"{where}mass and volume are both 0; give at least one")

    def inertia_about_link_origin(self) -> FloatArray:
        """The point mass's rotational inertia about L's origin in L axes [kg m^2], (3, 3).

        Parallel-axis theorem for a point mass: ``m (|p|^2 I - p p^T)``.
        """
        p = np.asarray(self.position_L)
        return self.mass * (float(p @ p) * np.eye(3) - np.outer(p, p))
