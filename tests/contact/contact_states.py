"""A random moving state of a UVMS for the contact tests (the KKT and derivative checks)."""

from __future__ import annotations

import numpy as np


def random_state(uvms, rng: np.random.Generator):
    """(q, v, tau): the vehicle 4 m down, turned at random, the joints near neutral."""
    q = uvms.neutral()
    q[:3] = [0.3, -0.2, -4.0]
    quat = rng.normal(size=4)
    q[3:7] = quat / np.linalg.norm(quat)
    q[7:] += rng.uniform(-0.4, 0.4, size=uvms.nq - 7)
    return q, rng.normal(scale=0.3, size=uvms.nv), rng.normal(scale=5.0, size=uvms.nv)
