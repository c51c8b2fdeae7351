"""A bilateral closed loop without drag, buoyancy = weight: the energy under Moreau-Euler."""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from hydrodynamics import Fluid
from uvms_pin.contact import PointAnchor
from uvms_pin.dynamics.options import HydroOptions
from uvms_pin.sim.simulator import Simulator

import models

WRIST = "alpha_wrist_link"


def _loop():
    """The robot without drag in a fluid of its own mean density, and a start moving
    with its wrist's origin still (the velocity in the anchor's null space)."""
    water = models.uvms("bluerov2_heavy_alpha5", fluid=Fluid(rho=1000.0))
    rho = water.total_mass / water.total_volume  # about 997 kg/m^3: buoyancy = weight
    uvms = models.uvms("bluerov2_heavy_alpha5", fluid=Fluid(rho=rho),
                       hydro=HydroOptions(drag=False))
    q0 = uvms.neutral()
    model, data = uvms.model, uvms.model.createData()
    pin.computeJointJacobians(model, data, q0)
    J = pin.getFrameJacobian(model, data, model.getFrameId(WRIST), pin.LOCAL_WORLD_ALIGNED)[:3]
    v = 0.3 * np.random.default_rng(0).normal(size=uvms.nv)
    v0 = v - np.linalg.pinv(J) @ (J @ v)
    assert np.abs(J @ v0).max() < 1e-12
    return uvms, q0, v0


def _energy(uvms, q, v):
    return uvms.kinetic_energy(q, v) + uvms.potential_energy(q)


def _run(uvms, q0, v0, dt, duration=2.0):
    """The energies after each step, and the wrist's largest distance from its anchor."""
    sim = Simulator(uvms, dt=dt, q0=q0, v0=v0, joint_limits="ignore",
                    contacts=[PointAnchor(WRIST)])
    model, data = uvms.model, uvms.model.createData()
    frame = model.getFrameId(WRIST)
    pin.framesForwardKinematics(model, data, q0)
    anchor = data.oMf[frame].translation.copy()
    energies, offset = [], 0.0
    for _ in range(int(round(duration / dt))):
        sim.step()
        energies.append(_energy(uvms, sim.q, sim.v))
        pin.framesForwardKinematics(model, data, sim.q)
        offset = max(offset, float(np.linalg.norm(data.oMf[frame].translation - anchor)))
    return np.array(energies), offset


def test_the_moreau_euler_step_of_a_conservative_closed_loop_dissipates_at_first_order():
    uvms, q0, v0 = _loop()
    assert abs(uvms.total_mass * uvms.fluid.g
               - uvms.fluid.rho * uvms.total_volume * uvms.fluid.g) < 1e-9
    E0 = _energy(uvms, q0, v0)
    kinetic = uvms.kinetic_energy(q0, v0)
    assert kinetic > 0.1  # [J] a real motion of the loop
    drifts, rises = [], []
    for dt in (0.01, 0.005, 0.0025):
        energies, offset = _run(uvms, q0, v0, dt)
        t = dt * np.arange(1, len(energies) + 1)
        drifts.append(np.polyfit(t, energies - E0, 1)[0])  # [W] the trend through the swings
        rises.append(np.diff(energies).max())  # the largest one-step gain
        assert offset < 1e-3  # [m] the anchor holds (the drift corrected at 10 1/s)
    drifts, rises = np.array(drifts), np.array(rises)
    print(f"E0 {E0:.6f} J, kinetic {kinetic:.6f} J, energy trends [W] {drifts}, "
          f"largest one-step gains {rises}")
    # the energy falls over the run, at a rate in proportion to dt: a first-order
    # dissipation (the exact dynamics keeps it: no drag, no current, the anchor works not)
    assert np.all(drifts < 0.0)
    assert np.all(np.abs(drifts) < 0.05 * kinetic)  # [W] at most 5 % of it a second
    np.testing.assert_allclose(drifts[:-1] / drifts[1:], 2.0, rtol=0.05)
    # within it, a step may gain energy, by O(dt^2): a quarter at half the step
    assert np.all(rises > 0.0)
    np.testing.assert_allclose(rises[:-1] / rises[1:], 4.0, rtol=0.15)
