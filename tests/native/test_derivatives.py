"""The compiled derivatives (native/src/derivatives.hpp) against Pinocchio's, and the API.

* with the fluid off, ``inverse_derivatives`` and ``forward_derivatives`` equal
  Pinocchio's ``computeRNEADerivatives`` / ``computeABADerivatives`` to 1e-10 relative
  on every test model (gravity on and off: the core carries gravity as a per-joint
  wrench, Pinocchio as ``a_0 = -g``), with an armature, and on a hand-built model with
  every supported joint type on a tree;
* with the fluid on, the per-term derivatives add up to the total's:
  ``tau = M_RB a + C_RB v - Q_total``, so ``dtau/dx - d(rigid RNEA)/dx = -dQ_total/dx``
  with Pinocchio's rigid derivatives;
* the API: ``dtau_da`` is ``M``, ``da_dtau`` is ``M^-1``, lists are converted, bad
  states raise, calls from several threads give the serial results.
The comparison with central differences of the numpy reference and of the Kane path
is tests/derivatives/.
"""

from __future__ import annotations

import threading

import numpy as np
import pinocchio as pin
import pytest
from test_core import (
    BAD,
    GRAVITY_ONLY,
    MODELS,
    _all_codes_model,
    _bad_state,
    _core_of,
    _good_state,
    assert_close,
    states,
    system,
)

from hydrodynamics import Fluid
from uvms_pin import HydroOptions, StateError, native
from uvms_pin.errors import UVMSError

RTOL = 1e-10


def _core_derivatives(core, q, v, x):
    nv = core.nv
    dq, dv = np.empty((nv, nv)), np.empty((nv, nv))
    assert core.inverse_derivatives(q, v, x, dq, dv) == native.OK
    a, aq, av, minv = np.empty(nv), np.empty((nv, nv)), np.empty((nv, nv)), np.empty((nv, nv))
    assert core.forward_derivatives(q, v, x, a, aq, av, minv) == native.OK
    return (dq, dv), (a, aq, av, minv)


def _pinocchio_derivatives(model, q, v, x):
    data = model.createData()
    pin.computeRNEADerivatives(model, data, q, v, x)
    rnea = data.dtau_dq.copy(), data.dtau_dv.copy()
    pin.computeABADerivatives(model, data, q, v, x)
    minv = np.triu(data.Minv) + np.triu(data.Minv, 1).T
    return rnea, (data.ddq.copy(), data.ddq_dq.copy(), data.ddq_dv.copy(), minv)


def _assert_equal_to_pinocchio(core, model, q, v, x):
    (dq, dv), (a, aq, av, minv) = _core_derivatives(core, q, v, x)
    (pq, pv), (pa, paq, pav, pminv) = _pinocchio_derivatives(model, q, v, x)
    assert_close(dq, pq, RTOL, "dtau_dq")
    assert_close(dv, pv, RTOL, "dtau_dv")
    assert_close(a, pa, RTOL, "ddq")
    assert_close(aq, paq, RTOL, "ddq_dq")
    assert_close(av, pav, RTOL, "ddq_dv")
    assert_close(minv, pminv, RTOL, "Minv")


@pytest.mark.parametrize("gravity", [False, True], ids=["no_gravity", "gravity"])
@pytest.mark.parametrize("name", MODELS)
def test_fluid_off_equals_pinocchio(name, gravity):
    uvms = system(name, GRAVITY_ONLY if gravity else HydroOptions.rigid())
    model = uvms.model.copy()
    if not gravity:
        model.gravity = pin.Motion.Zero()
    for q, v, x in states(uvms, 21, 3):
        _assert_equal_to_pinocchio(uvms.core.core, model, q, v, 20.0 * x)


def test_every_supported_joint_code_equals_pinocchio():
    model = _all_codes_model()
    model.armature = np.linspace(0.0, 0.3, model.nv)
    core = _core_of(model)
    rng = np.random.default_rng(22)
    for _ in range(3):
        q = pin.randomConfiguration(model, -np.ones(model.nq), np.ones(model.nq))
        q[3:7] = pin.Quaternion(pin.exp3(rng.normal(size=3))).coeffs()
        v, x = rng.normal(size=model.nv), rng.normal(size=model.nv)
        _assert_equal_to_pinocchio(core, model, q, v, x)


@pytest.mark.parametrize("name", MODELS)
def test_per_term_derivatives_add_up_to_the_total(name):
    uvms = system(name)
    model = uvms.model.copy()
    model.gravity = pin.Motion.Zero()
    data = model.createData()
    for q, v, a in states(uvms, 23, 2):
        dtau_dq, dtau_dv, dtau_da = uvms.inverse_dynamics_derivatives(q, v, a)
        terms = uvms.hydro_generalized_forces_derivatives(q, v, a)
        pin.computeRNEADerivatives(model, data, q, v, a)
        total = terms["total"]
        for k, name_k in enumerate(("dq", "dv")):
            summed = sum(terms[t][k] for t in ("added_mass", "drag", "buoyancy", "gravity"))
            assert_close(total[k], summed, 1e-12, f"total {name_k}")
        assert_close(dtau_dq - data.dtau_dq, -total[0], RTOL, "dq")
        assert_close(dtau_dv - data.dtau_dv, -total[1], RTOL, "dv")
        rigid_M = pin.crba(model, data, q)
        rigid_M = np.triu(rigid_M) + np.triu(rigid_M, 1).T
        assert_close(dtau_da, rigid_M - total[2], 1e-12, "da")
        assert np.abs(terms["drag"][1]).max() > 0  # the fluid is on in this test
        np.testing.assert_array_equal(terms["drag"][2], 0.0)


def test_acceleration_derivatives_are_the_mass_matrix_and_its_inverse():
    uvms = system("bundled")
    q, v, x = states(uvms, 24, 1)[0]
    M = uvms.mass_matrix(q)
    da_dq, da_dv, da_dtau = uvms.forward_dynamics_derivatives(q, v, 50.0 * x)
    np.testing.assert_allclose(da_dtau @ M, np.eye(uvms.nv), atol=1e-10)
    dtau_dq, dtau_dv, dtau_da = uvms.inverse_dynamics_derivatives(
        q, v, uvms.forward_dynamics(q, v, 50.0 * x))
    np.testing.assert_array_equal(dtau_da, M)
    # differentiating RNEA(q, v, ABA(q, v, tau)) = tau
    assert_close(M @ da_dq, -dtau_dq, 1e-10)
    assert_close(M @ da_dv, -dtau_dv, 1e-10)


def test_lists_are_converted_and_results_are_the_same():
    uvms = system("bundled")
    q, v, x = states(uvms, 25, 1)[0]
    ref = uvms.forward_dynamics_derivatives(q, v, x)
    got = uvms.forward_dynamics_derivatives(list(q), list(v), x.tolist())
    for r, g in zip(ref, got, strict=True):
        np.testing.assert_array_equal(g, r)
    strided = np.repeat(v, 2)[::2]
    for r, g in zip(uvms.inverse_dynamics_derivatives(q, v, x),
                    uvms.inverse_dynamics_derivatives(q, strided, x), strict=True):
        np.testing.assert_array_equal(g, r)


@pytest.mark.parametrize("kind", sorted(BAD))
def test_bad_states_are_refused(kind):
    q, v, a = _bad_state(kind)
    uvms = system("branched")
    nv = uvms.nv
    core = uvms.core.core
    assert core.inverse_derivatives(q, v, a, np.empty((nv, nv)), np.empty((nv, nv))) == \
        native.BAD_STATE
    with pytest.raises(UVMSError) as err:
        uvms.forward_dynamics_derivatives(q, v, a)
    assert "\n" not in str(err.value)


def test_wrong_shapes_and_values_raise_one_line_errors():
    uvms = system("branched")
    q, v, a = _good_state()
    with pytest.raises(UVMSError, match="v"):
        uvms.forward_dynamics_derivatives(q, v[:-1], a)
    with pytest.raises(StateError):
        uvms.inverse_dynamics_derivatives(q, v, np.full(uvms.nv, np.nan))
    with pytest.raises(UVMSError, match="a"):
        uvms.hydro_generalized_forces_derivatives(q, v, a[:3])


def test_calls_from_several_threads_give_the_serial_results():
    uvms = system("bundled")
    cases = states(uvms, 26, 8)
    serial = [uvms.forward_dynamics_derivatives(q, v, x) for q, v, x in cases]
    results: dict[int, object] = {}

    def work(t: int) -> None:
        for _ in range(20):
            for k, (q, v, x) in enumerate(cases):
                got = uvms.forward_dynamics_derivatives(q, v, x)
                if any(not np.array_equal(g, r) for g, r in zip(got, serial[k], strict=True)):
                    results[t] = k
                    return
        results.setdefault(t, None)

    threads = [threading.Thread(target=work, args=(t,)) for t in range(4)]
    for th in threads:
        th.start()
    for th in threads:
        th.join()
    assert results == {t: None for t in range(4)}


@pytest.mark.parametrize("name", MODELS)
def test_drag_velocity_derivative_satisfies_euler_homogeneity(name):
    # still water: every drag law is homogeneous of degree 1 (linear damping) or 2 (strips,
    # lines, quadratic damping) in v, so (dQ/dv) v = Q(2 v) / 2 exactly (Euler's theorem)
    uvms = system(name).with_options(fluid=Fluid(current=(0, 0, 0)))
    for q, v, a in states(uvms, 27, 2):
        dQ_dv = uvms.hydro_generalized_forces_derivatives(q, v, a)["drag"][1]
        doubled = uvms.hydro_generalized_forces(q, 2.0 * v, a)["drag"]
        assert_close(dQ_dv @ v, doubled / 2.0, 1e-12)
        assert np.abs(dQ_dv).max() > 0


def test_face_integral_strip_damping_is_symmetric_negative_semidefinite():
    # a sum of point forces k |o| o: dQ/dv = -sum J^T k (|o| I + o o^T/|o|) P J, symmetric
    uvms = system("bundled", HydroOptions(cuboid_drag="face_integral", exact_line_drag=False,
                                          added_mass=False, buoyancy=False, gravity=False))
    uvms = uvms.with_options(fluid=Fluid(current=(0, 0, 0)))
    for q, v, a in states(uvms, 28, 2):
        dQ_dv = uvms.hydro_generalized_forces_derivatives(q, v, a)["drag"][1]
        assert_close(dQ_dv, dQ_dv.T, 1e-12)
        assert np.linalg.eigvalsh(dQ_dv).max() <= 1e-9 * np.abs(dQ_dv).max()
