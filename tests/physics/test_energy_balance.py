"""Energy balance with dissipation, thrust and joint torques (issue 19 item 4).

``E = 1/2 v^T M(q) v + U(q)``: the kinetic energy with the added mass and the potential of
gravity minus buoyancy (:meth:`UVMS.kinetic_energy`, :meth:`UVMS.potential_energy`). With
``M a + h = tau`` and the added-mass Coriolis terms doing no work (Kirchhoff's equations in
a fluid at rest), ``dE/dt = v^T tau + v^T Q_drag``: the power of the thrust and the joint
torques plus the drag's. Without current only: in a current the added-mass terms act on
the relative twist and exchange energy with the moving fluid (the balance needs the
fluid's kinetic energy, which the library does not book), so these tests run in still
water.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.integrate import cumulative_simpson

from uvms_pin import UVMS, Fluid
from uvms_pin.sim import simulate

import models
from conftest import TEST_URDFS
from helpers import random_state

DURATION = 2.0


THRUST = np.array([15.0, -8.0, 5.0, 1.0, -2.0, 0.8])
"""Vehicle wrench in {0} [N, N m], constant: with a controller, simulate holds a thrust
law's value over each control period too, and a held wrench on the vehicle has no exact
work formula from the samples (its integral of the body velocity is not a difference of
configurations); the joint torques vary and are held."""


def joint_torques(uvms: UVMS, q0: np.ndarray):
    """PD about the start pose plus a sinusoid [N m], scaled by each joint's inertia (the
    diagonal of M at q0: a 3 rad/s spring, damping ratio 0.3, 2 rad/s^2 drive): the arm
    moves but stays in its range, and no mode is stiff for the step."""
    inertia = np.diag(uvms.mass_matrix(q0))[6:]

    def torques(t, q, v):
        tau = np.zeros(uvms.nv)
        tau[6:] = inertia * (-9.0 * (q[7:] - q0[7:]) - 1.8 * v[6:] + 2.0 * np.sin(3.0 * t))
        return tau
    return torques


def balance_residual(uvms: UVMS, dt: float) -> tuple[float, float]:
    """Largest |E(t) - E(0) - int_0^t P| along the run [J], and the largest |E(t) - E(0)|."""
    q0 = uvms.neutral()
    q0[7:] = 0.5 * (uvms.joint_lower_limits + uvms.joint_upper_limits).clip(-1, 1)
    v0 = np.zeros(uvms.nv)
    v0[:6] = [0.3, -0.2, 0.1, 0.2, -0.1, 0.3]
    # constant thrust and joint torques (simulate's compiled path) and the drag: the power
    # is smooth, Simpson's rule is fourth order. (A controller's output is held over each
    # control period, docs/control.md: the acceleration jumps at the samples, the power has
    # kinks there and Simpson's rule across them is only second order, so the balance
    # would not show the integrator's order)
    torques = joint_torques(uvms, q0)(0.0, q0, v0)[6:]
    tr = simulate(uvms, q0, v0, DURATION, thrust=THRUST, joint_torques=torques, dt=dt,
                  joint_limits="ignore",
                  output_dt=dt)
    zero = np.zeros(uvms.nv)
    force = np.concatenate([THRUST, torques])
    power = np.array([v @ (force + uvms.hydro_generalized_forces(q, v, zero)["drag"])
                      for q, v in zip(tr.q, tr.v)])
    work = cumulative_simpson(power, x=tr.t, initial=0.0)
    energy = np.array([uvms.kinetic_energy(q, v) + uvms.potential_energy(q)
                       for q, v in zip(tr.q, tr.v)])
    np.testing.assert_allclose(energy, tr.energy, rtol=1e-12, atol=1e-9)  # as recorded
    change = energy - energy[0]
    return float(np.abs(change - work).max()), float(np.abs(change).max())


@pytest.mark.parametrize("name", ["bundled", "damped"])
def test_energy_change_is_the_work_of_thrust_torques_and_drag(name):
    """The residual is the integration error: it is small against the energy exchanged
    and falls by 2^4 (RK4 and Simpson's rule are both fourth order) when dt is halved."""
    uvms = models.uvms(None if name == "bundled" else name, fluid=Fluid(current=(0.0, 0.0, 0.0)))
    coarse, exchanged = balance_residual(uvms, 0.02)
    fine, _ = balance_residual(uvms, 0.01)
    assert exchanged > 1.0  # joules: thrust, torques, drag and buoyancy all did work
    assert fine <= 1e-5 * exchanged
    assert coarse / fine > 8.0  # fourth order (16) with margin; a missing term gives ~1


def test_a_missing_power_term_breaks_the_balance():
    """Leaving the drag's power out of the bookkeeping leaves a residual of the order of
    the energy exchanged: the balance above measures something."""
    uvms = models.uvms(fluid=Fluid(current=(0.0, 0.0, 0.0)))
    q0 = uvms.neutral()
    v0 = np.zeros(uvms.nv)
    v0[:6] = [0.3, -0.2, 0.1, 0.2, -0.1, 0.3]
    tr = simulate(uvms, q0, v0, DURATION, thrust=THRUST, dt=0.01, output_dt=0.01,
                  joint_limits="ignore")
    power = np.einsum("ij,ij->i", tr.v, tr.tau)  # thrust only
    work = cumulative_simpson(power, x=tr.t, initial=0.0)
    change = tr.energy - tr.energy[0]
    assert np.abs(change - work).max() > 1e-2 * np.abs(change).max()


MODELS = {"bundled": None, **TEST_URDFS}


@pytest.fixture(scope="module")
def still_water_models():
    return {name: models.uvms(None if path is None else name,
                              fluid=Fluid(current=(0.0, 0.0, 0.0)))
            for name, path in MODELS.items()}


@settings(max_examples=60, deadline=None, derandomize=True)
@given(name=st.sampled_from(sorted(MODELS)), seed=st.integers(0, 2**32 - 1),
       speed=st.floats(1e-3, 5.0))
def test_drag_power_is_never_positive(still_water_models, name, seed, speed):
    """``v^T Q_drag <= 0`` in still water for any state: every law dissipates."""
    uvms = still_water_models[name]
    q, v, _ = random_state(uvms, np.random.default_rng(seed), speed=speed)
    Q = uvms.hydro_generalized_forces(q, v, np.zeros(uvms.nv))["drag"]
    power = float(v @ Q)
    assert power <= 1e-12 * np.linalg.norm(v) * np.linalg.norm(Q)
    assert power < 0.0 or np.linalg.norm(Q) == 0.0
