"""Shared states and models of the contact tests: a random moving state (the KKT and
derivative checks) and a light vehicle (the stepping tests)."""

from __future__ import annotations

import numpy as np

from hydrodynamics import Fluid
from uvms_pin import UVMS

from helpers import box, single_body_urdf


def random_state(uvms, rng: np.random.Generator):
    """(q, v, tau): the vehicle 4 m down, turned at random, the joints near neutral."""
    q = uvms.neutral()
    q[:3] = [0.3, -0.2, -4.0]
    quat = rng.normal(size=4)
    q[3:7] = quat / np.linalg.norm(quat)
    q[7:] += rng.uniform(-0.4, 0.4, size=uvms.nq - 7)
    return q, rng.normal(scale=0.3, size=uvms.nv), rng.normal(scale=5.0, size=uvms.nv)


def light_vehicle() -> UVMS:
    """A 2 kg box whose added mass is 20 times its rigid mass and inertia (issue 31)."""
    added = np.diag([40.0, 40.0, 40.0, 0.2, 0.2, 0.2])
    hydro = ("<hydrodynamics><volume value=\"0.001\"/><added_mass>"
             + " ".join(map(repr, added.ravel().tolist()))
             + "</added_mass><linear_damping value=\"2 2 2 0.05 0.05 0.05\"/>"
             "</hydrodynamics>")
    return UVMS.from_urdf_text(single_body_urdf(box("0.3 0.2 0.1"), mass=2.0, hydro=hydro),
                               fluid=Fluid(rho=1025.0, g=9.8, current=(0, 0, 0)))
