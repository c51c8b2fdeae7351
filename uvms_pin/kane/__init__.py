"""An independent Kane's-method formulation of the UVMS dynamics (no Pinocchio).

>>> from uvms_pin.kane import KaneUVMS
>>> kane = KaneUVMS.from_urdf()      # the bundled five-function UVMS
>>> kane.nq, kane.nv
(11, 10)

The model is read with yourdfpy into a kinematic tree of its own; partial
velocities and their rates are computed in the world frame; the generalized
inertia and active forces of eq. 40.13 are summed and eq. 40.14 is solved. It
shares with the Pinocchio path only the constitutive laws of
:mod:`hydrodynamics` (docs/kane.md).

Names are imported on first use (as in :mod:`uvms_pin`), so that importing
:mod:`uvms_pin.kane.check` for the ``uvms check`` command stays cheap. That module
compares the two paths and is the only one here that uses Pinocchio (inside its
functions); it is not imported by this package.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

__all__ = [
    "DEFAULT_LOCKED_JOINTS",
    "DEFAULT_RTOL",
    "GeneralizedForce",
    "KaneForces",
    "KaneUVMS",
    "KinematicTree",
    "MassMatrix",
]

_LAZY = {
    "DEFAULT_LOCKED_JOINTS": "uvms_pin.kane.tree",
    "DEFAULT_RTOL": "uvms_pin.kane.tolerance",
    "GeneralizedForce": "uvms_pin.kane.generalized",
    "KaneForces": "uvms_pin.kane.system",
    "KaneUVMS": "uvms_pin.kane.system",
    "KinematicTree": "uvms_pin.kane.tree",
    "MassMatrix": "uvms_pin.kane.generalized",
}

if TYPE_CHECKING:  # pragma: no cover
    from uvms_pin.kane.generalized import GeneralizedForce, MassMatrix
    from uvms_pin.kane.system import KaneForces, KaneUVMS
    from uvms_pin.kane.tolerance import DEFAULT_RTOL
    from uvms_pin.kane.tree import DEFAULT_LOCKED_JOINTS, KinematicTree


def __getattr__(name: str) -> Any:
    module = _LAZY.get(name)
    if module is None:
        raise AttributeError(f"module 'uvms_pin.kane' has no attribute {name!r}")
    value = getattr(importlib.import_module(module), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(__all__)
