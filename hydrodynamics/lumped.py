"""Lumped loads: a point mass and a displaced volume fixed at a point of a link.

Ballast, foam, a DVL or a battery pod whose shape does not matter for the flow:
the URDF's ``<hydrodynamics><lumped name=... mass=... volume=... xyz=.../>``.
A lumped load adds its mass ``m`` at ``p_L`` to the link's rigid inertia (mass
and the parallel-axis inertia ``m (|p|^2 I - p p^T)`` about the link origin) and
its volume ``V`` at ``p_L`` to the link's buoyancy (the buoyancy force ``rho V g``
acts at ``p_L``, eq. 40.9 of the paper). It has no drag and no added mass.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hydrodynamics._checks import finite_vector, non_negative
from hydrodynamics.errors import HydrodynamicsError

__all__ = ["LumpedLoad", "merge_lumped_inertia"]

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


def merge_lumped_inertia(
    mass: float,
    com_L: FloatArray | ArrayLike,
    inertia_com_L: FloatArray | ArrayLike,
    lumped: Sequence[LumpedLoad],
) -> tuple[float, FloatArray, FloatArray]:
    """A link's rigid inertia with its lumped point masses added.

    ``m = m0 + sum m_k``, ``c = (m0 c0 + sum m_k p_k) / m``, and the rotational
    inertia about the new center ``I = I0 + m0 (|d0|^2 I - d0 d0^T) + sum m_k
    (|d_k|^2 I - d_k d_k^T)`` with ``d = (point) - c`` (parallel-axis theorem).

    Args:
        mass: The link's own mass [kg] (URDF ``<inertial>``, 0 when none).
        com_L: Its center of mass in L [m], shape (3,).
        inertia_com_L: Its rotational inertia about ``com_L`` in L axes [kg m^2], (3, 3).
        lumped: The loads.

    Returns:
        ``(mass [kg], com_L [m] (3,), inertia about com_L in L axes [kg m^2] (3, 3))``;
        the inputs unchanged when no load has mass.
    """
    c0 = np.asarray(com_L, dtype=np.float64)
    inertia0 = np.asarray(inertia_com_L, dtype=np.float64)
    loads = [load for load in lumped if load.mass > 0.0]
    if not loads:
        return float(mass), c0, inertia0
    total = float(mass) + sum(load.mass for load in loads)
    moment = float(mass) * c0 + sum(load.mass * np.asarray(load.position_L) for load in loads)
    com = moment / total

    def shift(m: float, point: FloatArray) -> FloatArray:
        d = point - com
        return m * (float(d @ d) * np.eye(3) - np.outer(d, d))

    inertia = inertia0 + shift(float(mass), c0)
    for load in loads:
        inertia = inertia + shift(load.mass, np.asarray(load.position_L))
    return total, com, inertia
