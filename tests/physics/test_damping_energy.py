"""The damping law only removes energy, through the public API (UVMS + the compiled stepper)."""

import numpy as np

from uvms_pin import HydroOptions
from uvms_pin.sim import simulate

import models


def test_damping_law_and_lumped_loads_only_remove_energy():
    """tests/data/damped.urdf (damping law, full quadratic matrix, lumped loads) in still
    water without gravity or buoyancy: the kinetic energy only drops."""
    uvms = models.uvms("damped", hydro=HydroOptions(buoyancy=False, gravity=False))
    v0 = np.array([0.8, -0.4, 0.5, 0.6, -0.8, 0.4, 2.0, -1.5])
    tr = simulate(uvms, uvms.neutral(), v0, 3.0, dt=0.002, output_dt=0.02)
    energy = tr.kinetic_energy
    assert np.all(np.diff(energy) <= 1e-9 * energy[0])
    assert energy[-1] < 0.2 * energy[0]
