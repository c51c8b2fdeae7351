"""Constraints on a UVMS: welds, anchored points and unilateral Coulomb contacts.

>>> from uvms_pin.contact import Weld, PointAnchor, PlaneContact
>>> weld = Weld("vehicle")          # the vehicle held where it is

:func:`constrained_forward_dynamics` (also ``UVMS.constrained_forward_dynamics``)
gives the accelerations and the constraint forces with the fluid inside the mass
matrix and the bias, on Pinocchio's constraint models, Delassus operator and ADMM
solver (docs/contact.md). :func:`environment_forward_dynamics` adds environment bodies
(a :class:`Valve` on its own joint, with dry friction; a :class:`Hatch`, with its own
weight) that a :class:`Grasp` welds to a robot frame, a closed kinematic loop;
``Simulator(..., environment=[...])`` steps them with the robot.
"""

from __future__ import annotations

from uvms_pin.contact.binding import bind_constraints
from uvms_pin.contact.dynamics import constrained_forward_dynamics
from uvms_pin.contact.environment import Grasp, Hatch, Valve, augmented_model, weight_torques
from uvms_pin.contact.errors import ContactError
from uvms_pin.contact.forces import ConstraintForces
from uvms_pin.contact.settings import DEFAULT_SETTINGS, ContactSettings
from uvms_pin.contact.specs import Constraint, PlaneContact, PointAnchor, Weld
from uvms_pin.contact.valve_dynamics import EnvironmentForces, environment_forward_dynamics

__all__ = [
    "Weld",
    "PointAnchor",
    "PlaneContact",
    "Constraint",
    "ContactSettings",
    "DEFAULT_SETTINGS",
    "ConstraintForces",
    "ContactError",
    "bind_constraints",
    "constrained_forward_dynamics",
    "Valve",
    "Hatch",
    "Grasp",
    "augmented_model",
    "weight_torques",
    "EnvironmentForces",
    "environment_forward_dynamics",
]
