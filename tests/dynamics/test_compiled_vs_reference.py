"""The compiled hot path equals the numpy reference path term by term."""

import numpy as np
import pytest

from uvms_pin import Fluid, HydroOptions, StateError

import models
from conftest import TEST_URDFS
from helpers import random_state

MODELS = [None, *sorted(TEST_URDFS)]
OPTIONS = [
    HydroOptions(),
    HydroOptions(cuboid_drag="face_integral", drag_order=5),
    HydroOptions(exact_line_drag=False, drag_order=3),
    HydroOptions.only("added_mass"),
    HydroOptions.only("drag"),
    HydroOptions.only("buoyancy", "gravity"),
    HydroOptions(current=False),
    HydroOptions.rigid(),
]


@pytest.mark.parametrize("name", MODELS)
@pytest.mark.parametrize("hydro", OPTIONS, ids=lambda o: "-".join(o.enabled_terms) or "rigid")
def test_kernel_matches_reference(name, hydro, rng):
    uvms = models.uvms(name, fluid=Fluid(current=(0.7, -0.5, 0.3)), hydro=hydro)
    for _ in range(3):
        q, v, a = random_state(uvms, rng, speed=2.0)
        M_ref, h_ref, forces_ref = uvms.reference_terms(q, v, a)
        np.testing.assert_allclose(uvms.mass_matrix(q), M_ref, rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(uvms.nonlinear_effects(q, v), h_ref, rtol=1e-12,
                                   atol=1e-11 * (1 + np.abs(h_ref).max()))
        forces = uvms.hydro_generalized_forces(q, v, a)
        for term, ref in forces_ref.items():
            np.testing.assert_allclose(forces[term], ref, rtol=1e-12,
                                       atol=1e-11 * (1 + np.abs(ref).max()), err_msg=term)


def test_near_unit_quaternion_and_lists_take_the_checked_path(bundled):
    q = bundled.neutral()
    q_list = q.tolist()
    v = np.zeros(bundled.nv)
    M = bundled.mass_matrix(q)
    np.testing.assert_array_equal(bundled.mass_matrix(q_list), M)
    q_off = q.copy()
    q_off[6] = 1.0 + 1e-9  # normalized, not refused
    np.testing.assert_allclose(bundled.nonlinear_effects(q_off, v),
                               bundled.nonlinear_effects(q, v), atol=1e-9)
    q_bad = q.copy()
    q_bad[0] = np.nan
    with pytest.raises(StateError, match="non-finite"):
        bundled.forward_dynamics(q_bad, v, v)
    v_bad = v.copy()
    v_bad[3] = np.inf
    with pytest.raises(StateError, match=r"v has non-finite entries at indices \[3\]"):
        bundled.nonlinear_effects(q, v_bad)


def test_outputs_are_fresh_arrays(bundled):
    q, v = bundled.neutral(), np.ones(bundled.nv)
    M1 = bundled.mass_matrix(q)
    h1 = bundled.nonlinear_effects(q, v)
    M1_copy, h1_copy = M1.copy(), h1.copy()
    q2 = q.copy()
    q2[7:] = 0.3
    bundled.mass_matrix(q2)
    bundled.nonlinear_effects(q2, 2 * v)
    np.testing.assert_array_equal(M1, M1_copy)
    np.testing.assert_array_equal(h1, h1_copy)


def test_batch_api_equals_single_calls(rng):
    uvms = models.uvms("branched", fluid=Fluid(current=(0.2, 0.1, 0.0)))
    states = [random_state(uvms, rng) for _ in range(7)]
    Q = np.array([s[0] for s in states])
    V = np.array([s[1] for s in states])
    A = np.array([s[2] for s in states])
    TAU = uvms.inverse_dynamics_batch(Q, V, A)
    for k in range(len(Q)):
        np.testing.assert_allclose(TAU[k], uvms.inverse_dynamics(Q[k], V[k], A[k]), rtol=1e-13)
    np.testing.assert_allclose(uvms.forward_dynamics_batch(Q, V, TAU), A, rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(uvms.mass_matrix_batch(Q)[3], uvms.mass_matrix(Q[3]))
    np.testing.assert_allclose(uvms.nonlinear_effects_batch(Q, V)[5],
                               uvms.nonlinear_effects(Q[5], V[5]))


def test_batch_input_errors(bundled):
    Q = np.tile(bundled.neutral(), (4, 1))
    V = np.zeros((4, bundled.nv))
    with pytest.raises(StateError, match=r"V must have shape \(N, 10\)"):
        bundled.nonlinear_effects_batch(Q, V[:, :3])
    with pytest.raises(StateError, match="has 4 rows but V has 3"):
        bundled.nonlinear_effects_batch(Q, V[:3])
    Q_bad = Q.copy()
    Q_bad[2, 6] = 3.0
    with pytest.raises(StateError, match=r"rows \[2\]"):
        bundled.mass_matrix_batch(Q_bad)
    V_bad = V.copy()
    V_bad[1, 0] = np.nan
    with pytest.raises(StateError, match=r"non-finite entries in rows \[1\]"):
        bundled.forward_dynamics_batch(Q, V_bad, V)
