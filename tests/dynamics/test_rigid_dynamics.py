"""Forward and inverse dynamics agree with each other and with M, h."""


import numpy as np
import pinocchio as pin
import pytest

from uvms_pin import UVMS, Fluid, HydroOptions

import models
from conftest import TEST_URDFS
from helpers import random_state

MODELS = [None, *sorted(TEST_URDFS)]


def load(name, **kwargs):
    return models.uvms(name, **kwargs)


@pytest.mark.parametrize("name", MODELS)
@pytest.mark.parametrize("hydro", [HydroOptions.rigid(), HydroOptions()], ids=["rigid", "hydro"])
def test_forward_dynamics_is_inverse_mass_matrix_times_residual(name, hydro, rng):
    uvms = load(name, hydro=hydro, fluid=Fluid(current=(0.4, -0.2, 0.1)))
    for _ in range(5):
        q, v, _ = random_state(uvms, rng)
        tau = 10 * rng.normal(size=uvms.nv)
        a = uvms.forward_dynamics(q, v, tau)
        M = uvms.mass_matrix(q)
        h = uvms.nonlinear_effects(q, v)
        np.testing.assert_allclose(a, np.linalg.solve(M, tau - h), rtol=1e-10, atol=1e-10)
        np.testing.assert_allclose(uvms.inverse_dynamics(q, v, a), tau, rtol=1e-10, atol=1e-9)


@pytest.mark.parametrize("name", MODELS)
def test_rigid_path_is_pinocchio(name, rng):
    """With every environment term off the API is bare Pinocchio without gravity."""
    uvms = load(name, hydro=HydroOptions.rigid())
    data = uvms.model.createData()
    assert np.all(uvms.model.gravity.linear == 0.0)
    q, v, a = random_state(uvms, rng)
    tau = rng.normal(size=uvms.nv)
    np.testing.assert_allclose(uvms.forward_dynamics(q, v, tau),
                               pin.aba(uvms.model, data, q, v, tau), rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(uvms.inverse_dynamics(q, v, a),
                               pin.rnea(uvms.model, data, q, v, a), rtol=1e-10, atol=1e-10)


def test_gravity_matches_pinocchio_generalized_gravity(rng):
    for name in MODELS:
        uvms = load(name, hydro=HydroOptions.only("gravity"))
        q, v, a = random_state(uvms, rng)
        Q = uvms.hydro_generalized_forces(q, v, a)["gravity"]
        g = pin.computeGeneralizedGravity(uvms.model, uvms.model.createData(), q)
        np.testing.assert_allclose(Q, -g, rtol=1e-12, atol=1e-10)


def test_tau_from_thrust_layout():
    tau = models.uvms().tau_from_thrust([1, 2, 3], [4, 5, 6], [7, 8, 9, 10])
    np.testing.assert_array_equal(tau, np.arange(1, 11))


def test_tau_from_thrust_checks_the_joint_count():
    """Issue 18: 3 torques for the 4 joints gave a 9-vector without error."""
    from uvms_pin.errors import StateError

    uvms = models.uvms()
    with pytest.raises(StateError, match=r"joint_torques: this model has 4 joints .* got 3"):
        uvms.tau_from_thrust([1, 2, 3], [4, 5, 6], [7, 8, 9])


def test_tau_from_thrust_on_the_class_says_it_is_a_method():
    from uvms_pin.errors import StateError

    with pytest.raises(StateError, match=r"tau_from_thrust is a method of a model now"):
        UVMS.tau_from_thrust([1, 2, 3], [4, 5, 6], [7, 8, 9, 10])


def test_hybrid_solution_splits_vehicle_and_joints(bundled):
    q, v = bundled.neutral(), np.zeros(bundled.nv)
    solution = bundled.prescribed_joint_dynamics(q, v, np.ones(bundled.nv - 6))
    np.testing.assert_array_equal(solution.vehicle_acceleration, solution.a[:6])
    np.testing.assert_array_equal(solution.joint_torques, solution.tau[6:])
    # the joints' torques are what inverse dynamics needs for the full acceleration
    np.testing.assert_allclose(bundled.inverse_dynamics(q, v, solution.a)[6:],
                               solution.joint_torques, atol=1e-9)
