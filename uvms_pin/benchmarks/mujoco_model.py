"""An equivalent MuJoCo model of a UVMS, for the peer comparison.

The writer is the export's (:mod:`uvms_pin.export.mjcf`): same tree, joint placements and
axes, masses, centres of mass and inertias, the collision shapes as geoms with MuJoCo's
ellipsoid fluid model at its default coefficients, the fluid's density, no viscosity, no
contacts, no joint limits; locked joints rigid at their lock positions. The physics differs
(MuJoCo's fluid model is not the paper's strip theory); what is equivalent is the work:
the same bodies, degrees of freedom and shapes.
"""

from __future__ import annotations

from uvms_pin.export.mjcf import load_mujoco, to_mjcf

__all__ = ["to_mjcf", "load_mujoco"]
