"""Hydrodynamics of one rigid body in a fluid (numpy and scipy only).

The constitutive laws of the UVMS paper ("Design and Dynamic Analysis of an
Underwater Manipulator", section 40.3.1): added mass (eq. 40.2), strip-theory
drag (eqs. 40.3-40.8), gravity and buoyancy (eq. 40.9), relative to a constant
current. Inputs are twists and poses of one body; outputs are wrenches in that
body's frame. Nothing here knows about kinematic trees or Pinocchio.
"""

from hydrodynamics.added_mass import added_mass_velocity_wrench, added_mass_wrench
from hydrodynamics.body import DEFAULT_DRAG_ORDER, HydroBody, HydroOverride, PlacedShape
from hydrodynamics.buoyancy import buoyancy_wrench, gravity_wrench
from hydrodynamics.coriolis import coriolis_matrix, rigid_body_inertia
from hydrodynamics.current import relative_twist, relative_twist_rate_offset
from hydrodynamics.damping import damping_wrench, damping_wrench_jacobian, damping_wrenches
from hydrodynamics.drag import (
    CUBOID_DRAG_METHODS,
    StripSet,
    drag_wrench,
    drag_wrenches,
    shape_strips,
    strip_forces,
    strip_resultant,
)
from hydrodynamics.errors import HydrodynamicsError
from hydrodynamics.fluid import SEAWATER_DENSITY, STANDARD_GRAVITY_PAPER, Fluid
from hydrodynamics.line_drag import (
    SegmentSet,
    cuboid_segments,
    segment_wrenches,
    signed_square_moments,
)
from hydrodynamics.lumped import LumpedLoad, merge_lumped_inertia
from hydrodynamics.mesh_shape import MeshShape
from hydrodynamics.shapes import MAX_DIMENSION, MIN_DIMENSION, Cuboid, Cylinder, Shape, Sphere
from hydrodynamics.spatial import force_cross, motion_cross

__all__ = [
    "CUBOID_DRAG_METHODS",
    "DEFAULT_DRAG_ORDER",
    "SEAWATER_DENSITY",
    "STANDARD_GRAVITY_PAPER",
    "Cuboid",
    "MAX_DIMENSION",
    "MIN_DIMENSION",
    "Cylinder",
    "Fluid",
    "HydroBody",
    "HydroOverride",
    "HydrodynamicsError",
    "MeshShape",
    "LumpedLoad",
    "PlacedShape",
    "SegmentSet",
    "Shape",
    "Sphere",
    "StripSet",
    "added_mass_velocity_wrench",
    "added_mass_wrench",
    "buoyancy_wrench",
    "cuboid_segments",
    "drag_wrench",
    "drag_wrenches",
    "force_cross",
    "gravity_wrench",
    "motion_cross",
    "relative_twist",
    "relative_twist_rate_offset",
    "segment_wrenches",
    "shape_strips",
    "signed_square_moments",
    "strip_forces",
    "strip_resultant",
    "merge_lumped_inertia",
    "coriolis_matrix",
    "rigid_body_inertia",
    "damping_wrench",
    "damping_wrenches",
    "damping_wrench_jacobian",
]
