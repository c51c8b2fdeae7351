"""The compiled core (uvms_pin.native) against Python Pinocchio, and the compiled paths.

* the C functions of the core, called through ctypes, equal Python Pinocchio's
  algorithms on a zero-gravity copy of each test model (the core's gravity is zero);
* :class:`~uvms_pin.native.NativeCore` refuses the joints it does not support;
* the batch API equals the single calls, with one thread and with two;
* the fast path's forward and inverse dynamics satisfy ``M a + h = tau`` with the
  numpy reference path's ``M`` and ``h``;
* the status codes of :mod:`uvms_pin.dynamics.compiled` and the public API's errors
  for bad states.

tests/dynamics/test_kernel.py already checks M, h and the environment forces of the
fast path against the reference path term by term; it is not repeated here.
"""

from __future__ import annotations

import ctypes
import dataclasses
import functools

import numba
import numpy as np
import pinocchio as pin
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hydrodynamics import Fluid
from uvms_pin import UVMS, HydroOptions, StateError, native
from uvms_pin.dynamics import compiled
from uvms_pin.dynamics.fast import FastDynamics
from uvms_pin.errors import URDFStructureError, UVMSError
from uvms_pin.native import JOINT_CODES, NativeCore

from conftest import TEST_URDFS
from helpers import random_quaternion, random_state

MODELS = ("bundled", "bundled_all_joints", *sorted(TEST_URDFS))
FLUID = Fluid(current=(0.4, -0.3, 0.2))
GUARD = 4  # extra entries after each output buffer: the core must not write there
SENTINEL = -7.25e300


@functools.cache
def system(name: str, rigid: bool = False) -> UVMS:
    hydro = HydroOptions.rigid() if rigid else HydroOptions()
    if name == "bundled":
        return UVMS.from_urdf(fluid=FLUID, hydro=hydro)
    if name == "bundled_all_joints":
        return UVMS.from_urdf(fluid=FLUID, hydro=hydro, locked_joints=())
    return UVMS.from_urdf(TEST_URDFS[name], fluid=FLUID, hydro=hydro)


# ------------------------------------------------------------ ctypes bindings
_VP = ctypes.c_void_p
_ARR = np.ctypeslib.ndpointer(dtype=np.float64, flags="C_CONTIGUOUS")


def _function(name: str, restype, *argtypes):
    """A fresh ctypes function object (``CDLL[name]`` is not cached, so setting its
    argtypes does not touch the attributes ``uvms_pin.native`` configured)."""
    function = native._LIB[name]
    function.restype = restype
    function.argtypes = list(argtypes)
    return function


CRBA_NLE = _function("uvms_core_crba_nle", None, _VP, *[_ARR] * 8)
INVERSE = _function("uvms_core_inverse", None, _VP, *[_ARR] * 8)
SOLVE = _function("uvms_core_solve", ctypes.c_int, _VP, _ARR, _ARR, _ARR)
INTEGRATE = _function("uvms_core_integrate", None, _VP, _ARR, _ARR, _ARR)
TANGENT6 = _function("uvms_core_tangent6", None, _ARR, _ARR, _ARR)
NQ = _function("uvms_core_nq", ctypes.c_int, _VP)
NV = _function("uvms_core_nv", ctypes.c_int, _VP)
NJOINTS = _function("uvms_core_njoints", ctypes.c_int, _VP)


class Outputs:
    """Output buffers filled with a sentinel, each followed by GUARD sentinel entries."""

    def __init__(self, **shapes: tuple[int, ...]):
        self._full = {k: np.full(int(np.prod(s)) + GUARD, SENTINEL) for k, s in shapes.items()}
        self._shapes = shapes

    def __getitem__(self, key: str) -> np.ndarray:
        size = int(np.prod(self._shapes[key]))
        return self._full[key][:size].reshape(self._shapes[key])

    def args(self, *keys: str) -> list[np.ndarray]:
        return [self[k] for k in keys]

    def assert_guards(self) -> None:
        for key, full in self._full.items():
            assert np.all(full[-GUARD:] == SENTINEL), f"the core wrote past the end of {key}"


def kinematic_outputs(nv: int, nj: int) -> Outputs:
    return Outputs(M=(nv, nv), nle=(nv,), J=(6, nv), R=(nj, 3, 3), p=(nj, 3), a=(nj, 6))


def zero_gravity(model: pin.Model) -> tuple[pin.Model, pin.Data]:
    m = model.copy()
    m.gravity = pin.Motion.Zero()
    return m, m.createData()


def assert_close(actual, expected, rtol: float = 1e-12, err_msg: str = "") -> None:
    """Entry-wise ``|actual - expected| <= rtol (|expected| + max |expected| + 1)``-ish."""
    expected = np.asarray(expected)
    scale = 1.0 + float(np.abs(expected).max(initial=0.0))
    np.testing.assert_allclose(actual, expected, rtol=rtol, atol=rtol * scale, err_msg=err_msg)


def placements(data: pin.Data, nj: int) -> tuple[np.ndarray, np.ndarray]:
    R = np.array([data.oMi[j].rotation for j in range(nj)])
    p = np.array([data.oMi[j].translation for j in range(nj)])
    return R, p


def motions(values, nj: int) -> np.ndarray:
    return np.array([values[j].vector for j in range(nj)])


@functools.cache
def core(name: str) -> NativeCore:
    return NativeCore(system(name).model)


def states(uvms: UVMS, seed: int, n: int, speed: float = 2.0):
    rng = np.random.default_rng(seed)
    return [random_state(uvms, rng, speed=speed) for _ in range(n)]


# ------------------------------------------------------ 1. the core's functions
@pytest.mark.parametrize("name", MODELS)
def test_core_sizes_match_model(name):
    model, c = system(name).model, core(name)
    assert (c.nq, c.nv, c.njoints) == (model.nq, model.nv, model.njoints)
    assert (NQ(c.handle), NV(c.handle), NJOINTS(c.handle)) == (model.nq, model.nv,
                                                                 model.njoints)
    assert model.njoints > 2 and model.joints[1].shortname() == "JointModelFreeFlyer"


def test_core_keeps_the_armature():
    uvms = system("arm6")
    m, d = zero_gravity(uvms.model)
    m.armature[:] = 0.1
    c = NativeCore(m)
    q, v, a = states(uvms, 18, 1)[0]
    out = kinematic_outputs(m.nv, m.njoints)
    CRBA_NLE(c.handle, q, v, *out.args("M", "nle", "J", "R", "p", "a"))
    assert_close(np.diag(out["M"]), np.diag(pin.crba(m, d, q)))
    out = kinematic_outputs(m.nv, m.njoints)
    INVERSE(c.handle, q, v, a, *out.args("nle", "J", "R", "p", "a"))
    assert_close(out["nle"], pin.rnea(m, d, q, v, a))


@pytest.mark.parametrize("name", MODELS)
def test_crba_nle_equals_pinocchio(name):
    uvms, c = system(name), core(name)
    m, d = zero_gravity(uvms.model)
    nv, nj = m.nv, m.njoints
    iu = np.triu_indices(nv)
    for q, v, _ in states(uvms, 1, 4):
        out = kinematic_outputs(nv, nj)
        CRBA_NLE(c.handle, q, v, *out.args("M", "nle", "J", "R", "p", "a"))
        out.assert_guards()
        nle = pin.nonLinearEffects(m, d, q, v).copy()
        a_gf = motions(d.a_gf, nj)
        M = pin.crba(m, d, q).copy()
        J = pin.computeJointJacobians(m, d, q).copy()
        R, p = placements(d, nj)
        assert np.abs(nle).max() > 1e-3 and np.abs(a_gf).max() > 1e-3  # a moving state
        assert_close(out["M"][iu], M[iu], err_msg="M")
        assert_close(out["nle"], nle, err_msg="nle")
        assert_close(out["J"], J, err_msg="J")
        assert_close(out["R"], R, err_msg="R")
        assert_close(out["p"], p, err_msg="p")
        assert_close(out["a"], a_gf, err_msg="a_gf")


def test_core_has_no_gravity_but_python_model_has():
    uvms, c = system("arm6"), core("arm6")
    assert np.linalg.norm(uvms.model.gravity.linear) == pytest.approx(FLUID.g)
    q, v = uvms.neutral(), np.zeros(uvms.nv)
    out = kinematic_outputs(uvms.nv, uvms.model.njoints)
    CRBA_NLE(c.handle, q, v, *out.args("M", "nle", "J", "R", "p", "a"))
    np.testing.assert_array_equal(out["nle"], 0.0)
    np.testing.assert_array_equal(out["a"], 0.0)
    assert np.abs(pin.nonLinearEffects(uvms.model, uvms.model.createData(), q, v)).max() > 1.0


@pytest.mark.parametrize("name", MODELS)
def test_inverse_equals_rnea(name):
    uvms, c = system(name), core(name)
    m, d = zero_gravity(uvms.model)
    nv, nj = m.nv, m.njoints
    for q, v, a in states(uvms, 2, 4):
        out = kinematic_outputs(nv, nj)
        INVERSE(c.handle, q, v, a, *out.args("nle", "J", "R", "p", "a"))
        out.assert_guards()
        J = pin.computeJointJacobians(m, d, q).copy()
        tau = pin.rnea(m, d, q, v, a).copy()
        R, p = placements(d, nj)
        assert_close(out["nle"], tau, err_msg="tau")
        assert_close(out["J"], J, err_msg="J")
        assert_close(out["R"], R, err_msg="R")
        assert_close(out["p"], p, err_msg="p")
        assert_close(out["a"], motions(d.a_gf, nj), err_msg="a_gf")
        # and rnea is M a + nle
        M = pin.crba(m, d, q)
        M = np.triu(M) + np.triu(M, 1).T
        assert_close(out["nle"], M @ a + pin.nonLinearEffects(m, d, q, v), rtol=1e-11)


@pytest.mark.parametrize("name", MODELS)
def test_solve_equals_dense_solve(name):
    uvms, c = system(name), core(name)
    rng = np.random.default_rng(4)
    nv = uvms.nv
    for q, v, _ in states(uvms, 4, 3):
        M = uvms.mass_matrix(q)  # total mass matrix: the rigid one's sparsity
        rhs = rng.normal(size=nv) * np.abs(M).max()
        x = np.full(nv + GUARD, SENTINEL)
        assert SOLVE(c.handle, M, rhs, x[:nv]) == 0
        assert np.all(x[nv:] == SENTINEL)
        x_ref = np.linalg.solve(M, rhs)
        # cond(M) is up to 1e7, but both solves are backward stable: seen <= 2e-15
        assert np.abs(x[:nv] - x_ref).max() <= 1e-12 * np.abs(x_ref).max()
        assert_close(M @ x[:nv], rhs, rtol=1e-12)


@pytest.mark.parametrize("name", MODELS)
def test_solve_refuses_non_positive_definite(name):
    uvms, c = system(name), core(name)
    q, v, _ = states(uvms, 5, 1)[0]
    M = uvms.mass_matrix(q)
    rhs = np.ones(uvms.nv)
    x = np.zeros(uvms.nv)
    for k in (0, 5, uvms.nv - 1):
        for value in (-1.0, 0.0, np.nan):
            bad = M.copy()
            bad[k, k] = value
            assert SOLVE(c.handle, bad, rhs, x) == 1, (k, value)
    # indefinite with a positive diagonal: a strong coupling of the last joint
    bad = M.copy()
    j = uvms.nv - 1
    parent = int(uvms.model.parents[uvms.model.njoints - 1])
    i = uvms.model.joints[parent].idx_v  # a speed that supports the last joint
    bad[i, j] = bad[j, i] = 10 * np.sqrt(M[i, i] * M[j, j])
    assert np.linalg.eigvalsh(bad).min() < 0
    assert SOLVE(c.handle, bad, rhs, x) == 1
    # a refused matrix leaves nothing behind: the next solve is right again
    assert SOLVE(c.handle, M, rhs, x) == 0
    assert_close(M @ x, rhs, rtol=1e-12)


@pytest.mark.parametrize("name", MODELS)
def test_integrate_equals_pinocchio(name):
    uvms, c = system(name), core(name)
    rng = np.random.default_rng(6)
    for q, _, _ in states(uvms, 6, 4):
        for scale in (1e-9, 0.3, 4.0):
            dv = scale * rng.normal(size=uvms.nv)
            out = np.full(uvms.nq + GUARD, SENTINEL)
            INTEGRATE(c.handle, q, dv, out[: uvms.nq])
            assert np.all(out[uvms.nq :] == SENTINEL)
            assert_close(out[: uvms.nq], pin.integrate(uvms.model, q, dv), rtol=1e-13)
            assert np.linalg.norm(out[3:7]) == pytest.approx(1.0, abs=1e-14)


_theta = st.lists(st.floats(-3.0, 3.0), min_size=6, max_size=6)


@settings(max_examples=60, deadline=None, derandomize=True, database=None)
@given(theta=_theta, v=_theta, tiny=st.sampled_from([1.0, 1e-5, 1e-9, 0.0]))
def test_tangent6_equals_jlog6_exp6(theta, v, tiny):
    theta = tiny * np.array(theta)
    v = np.array(v)
    out = np.full(6 + GUARD, SENTINEL)
    TANGENT6(theta, v, out[:6])
    assert np.all(out[6:] == SENTINEL)
    expected = pin.Jlog6(pin.exp6(theta)) @ v
    assert_close(out[:6], expected, rtol=1e-12)


def test_tangent6_is_not_the_identity():
    theta = np.array([0.1, -0.2, 0.3, 0.4, -0.5, 0.6])
    v = np.array([1.0, 2.0, 3.0, -1.0, 0.5, 0.25])
    out = np.zeros(6)
    TANGENT6(theta, v, out)
    assert np.abs(out - v).max() > 0.1
    assert_close(out, pin.Jlog6(pin.exp6(theta)) @ v)


# --------------------------------------------------------- every joint code
def _all_codes_model() -> pin.Model:
    """A free flyer carrying a chain and a branch with every supported joint type."""
    rng = np.random.default_rng(7)
    model = pin.Model()

    def add(parent: int, joint, name: str) -> int:
        X = pin.SE3(pin.exp3(rng.normal(size=3)), rng.normal(size=3))
        j = model.addJoint(parent, joint, X, name)
        for _ in range(2):  # two bodies lumped on the joint
            com = rng.normal(size=3) * 0.2
            A = rng.normal(size=(3, 3))
            inertia = pin.Inertia(rng.uniform(0.5, 2.0), com, A @ A.T + 0.1 * np.eye(3))
            model.appendBodyToJoint(j, inertia, pin.SE3(pin.exp3(rng.normal(size=3)),
                                                        rng.normal(size=3)))
        return j

    root = add(0, pin.JointModelFreeFlyer(), "base")
    j = add(root, pin.JointModelRX(), "rx")
    j = add(j, pin.JointModelPY(), "py")
    j = add(j, pin.JointModelRevoluteUnaligned(np.array([0.6, -0.48, 0.64])), "ru")
    j = add(j, pin.JointModelPZ(), "pz")
    b = add(root, pin.JointModelRY(), "ry")
    b = add(b, pin.JointModelPX(), "px")
    b = add(b, pin.JointModelPrismaticUnaligned(np.array([0.0, 0.8, -0.6])), "pu")
    add(b, pin.JointModelRZ(), "rz")
    model.gravity = pin.Motion.Zero()
    return model


def test_every_supported_joint_code_is_rebuilt_exactly():
    model = _all_codes_model()
    kinds = {model.joints[j].shortname() for j in range(1, model.njoints)}
    assert kinds == set(JOINT_CODES)
    c = NativeCore(model)
    assert (c.nq, c.nv, c.njoints) == (model.nq, model.nv, model.njoints)
    d = model.createData()
    nv, nj = model.nv, model.njoints
    iu = np.triu_indices(nv)
    rng = np.random.default_rng(8)
    for _ in range(4):
        q = pin.randomConfiguration(model, -np.ones(model.nq), np.ones(model.nq))
        q[3:7] = random_quaternion(rng)
        v, a = rng.normal(size=nv), rng.normal(size=nv)
        out = kinematic_outputs(nv, nj)
        CRBA_NLE(c.handle, q, v, *out.args("M", "nle", "J", "R", "p", "a"))
        out.assert_guards()
        nle = pin.nonLinearEffects(model, d, q, v).copy()
        assert_close(out["a"], motions(d.a_gf, nj), err_msg="a_gf")
        assert_close(out["nle"], nle, err_msg="nle")
        assert_close(out["M"][iu], pin.crba(model, d, q)[iu], err_msg="M")
        assert_close(out["J"], pin.computeJointJacobians(model, d, q), err_msg="J")
        R, p = placements(d, nj)
        assert_close(out["R"], R, err_msg="R")
        assert_close(out["p"], p, err_msg="p")
        tau = np.empty(nv)
        INVERSE(c.handle, q, v, a, tau, *out.args("J", "R", "p", "a"))
        assert_close(tau, pin.rnea(model, d, q, v, a), err_msg="tau")


# ----------------------------------------------------- 2. unsupported joints
def _model_with(second, name: str) -> pin.Model:
    model = pin.Model()
    inertia = pin.Inertia(1.0, np.zeros(3), np.eye(3) * 0.1)
    root = model.addJoint(0, pin.JointModelFreeFlyer(), pin.SE3.Identity(), "base")
    model.appendBodyToJoint(root, inertia, pin.SE3.Identity())
    j = model.addJoint(root, pin.JointModelRZ(), pin.SE3.Identity(), "elbow")
    model.appendBodyToJoint(j, inertia, pin.SE3.Identity())
    j = model.addJoint(j, second, pin.SE3(np.eye(3), np.array([0.1, 0, 0])), name)
    model.appendBodyToJoint(j, inertia, pin.SE3.Identity())
    return model


@pytest.mark.parametrize("joint", [
    pin.JointModelSpherical(), pin.JointModelRUBZ(), pin.JointModelPlanar(),
    pin.JointModelTranslation(), pin.JointModelSphericalZYX(),
], ids=lambda j: j.shortname())
def test_unsupported_joint_is_refused_by_name(joint):
    model = _model_with(joint, "wrist_ball")
    with pytest.raises(URDFStructureError, match=rf"'wrist_ball' is a {joint.shortname()}"):
        NativeCore(model)


def test_second_free_flyer_is_refused_by_name():
    model = _model_with(pin.JointModelFreeFlyer(), "second_base")
    with pytest.raises(URDFStructureError, match="'second_base': only the root may be a free"):
        NativeCore(model)


def test_supported_hand_built_model_is_accepted():
    # the same builder with a supported third joint: the refusals above are about the joint
    model = _model_with(pin.JointModelRX(), "wrist")
    c = NativeCore(model)
    assert (c.nq, c.nv, c.njoints) == (model.nq, model.nv, model.njoints) == (9, 8, 4)


# ------------------------------------------------------ 3. batches == singles
def _thread_counts() -> list[int]:
    return sorted({1, min(2, numba.config.NUMBA_NUM_THREADS)})


def _batch_and_single(uvms: UVMS, Q, V, A, TAU) -> tuple[dict, dict]:
    """The four batch functions (for each thread count) and the per-row single calls."""
    n = Q.shape[0]
    single = {
        "forward": np.array([uvms.forward_dynamics(Q[k], V[k], TAU[k]) for k in range(n)]),
        "inverse": np.array([uvms.inverse_dynamics(Q[k], V[k], A[k]) for k in range(n)]),
        "mass": np.array([uvms.mass_matrix(Q[k]) for k in range(n)]),
        "bias": np.array([uvms.nonlinear_effects(Q[k], V[k]) for k in range(n)]),
    }
    before = numba.get_num_threads()
    results = {}
    try:
        for threads in _thread_counts():
            numba.set_num_threads(threads)
            results[threads] = {
                "forward": uvms.forward_dynamics_batch(Q, V, TAU),
                "inverse": uvms.inverse_dynamics_batch(Q, V, A),
                "mass": uvms.mass_matrix_batch(Q),
                "bias": uvms.nonlinear_effects_batch(Q, V),
            }
    finally:
        numba.set_num_threads(before)
    assert numba.get_num_threads() == before
    return results, single


def _batch_inputs(uvms: UVMS, n: int, seed: int):
    drawn = states(uvms, seed, n)
    Q = np.array([s[0] for s in drawn])
    V = np.array([s[1] for s in drawn])
    A = np.array([s[2] for s in drawn])
    TAU = np.random.default_rng(seed + 1).normal(size=(n, uvms.nv)) * 50.0
    return Q, V, A, TAU


@pytest.mark.parametrize("name", MODELS)
def test_batches_equal_single_calls_exactly(name):
    uvms = system(name)
    n = 51  # odd: the threads get unequal shares
    Q, V, A, TAU = _batch_inputs(uvms, n, 10)
    # quaternions unit to 1e-12: neither path normalizes them
    assert np.abs(np.linalg.norm(Q[:, 3:7], axis=1) - 1.0).max() < 1e-15
    results, single = _batch_and_single(uvms, Q, V, A, TAU)
    assert np.abs(single["forward"]).max() > 1e-3
    assert np.abs(single["bias"]).max() > 1e-3
    for threads, batch in results.items():
        for key, expected in single.items():
            assert batch[key].shape == expected.shape
            np.testing.assert_array_equal(batch[key], expected,
                                          err_msg=f"{key}, {threads} threads")


@pytest.mark.parametrize("name", ["bundled", "branched"])
def test_batches_with_near_unit_quaternions_equal_single_calls(name):
    # a batch normalizes all its quaternions when one row is off unit norm by more
    # than 1e-12, a single call only that row's: equal to round-off, not bit for bit
    uvms = system(name)
    n = 21
    Q, V, A, TAU = _batch_inputs(uvms, n, 16)
    Q[::7, 3:7] *= 1.0 + 3e-9
    results, single = _batch_and_single(uvms, Q, V, A, TAU)
    for threads, batch in results.items():
        for key, expected in single.items():
            assert_close(batch[key], expected, rtol=1e-12, err_msg=f"{key}, {threads} threads")


def test_batch_accepts_what_single_calls_accept():
    uvms = system("branched")
    q, v, a = states(uvms, 17, 1)[0]
    q[3:7] *= 1.0 + 0.8e-12  # |quat|^2 - 1 = 1.6e-12
    expected = uvms.mass_matrix(q)  # accepted (normalized) by the single call
    np.testing.assert_array_equal(uvms.mass_matrix_batch(q[None])[0], expected)


def test_batch_sizes_below_and_at_the_thread_count():
    uvms = system("branched")
    before = numba.get_num_threads()
    try:
        numba.set_num_threads(max(_thread_counts()))
        for n in (0, 1, 2, 3):
            drawn = states(uvms, 11 + n, n)
            Q = np.array([s[0] for s in drawn]).reshape(n, uvms.nq)
            V = np.array([s[1] for s in drawn]).reshape(n, uvms.nv)
            A = np.array([s[2] for s in drawn]).reshape(n, uvms.nv)
            TAU = uvms.inverse_dynamics_batch(Q, V, A)
            assert TAU.shape == (n, uvms.nv)
            for k in range(n):
                np.testing.assert_array_equal(TAU[k], uvms.inverse_dynamics(Q[k], V[k], A[k]))
            assert uvms.mass_matrix_batch(Q).shape == (n, uvms.nv, uvms.nv)
            assert_close(uvms.forward_dynamics_batch(Q, V, TAU), A, rtol=1e-9)
    finally:
        numba.set_num_threads(before)


# ------------------------------------- 4. fast path against the reference path
@pytest.mark.parametrize("rigid", [False, True], ids=["hydro", "rigid"])
@pytest.mark.parametrize("name", MODELS)
def test_forward_and_inverse_satisfy_the_reference_equation(name, rigid):
    uvms = system(name, rigid)
    rng = np.random.default_rng(12)
    for q, v, a in states(uvms, 13, 3):
        M, h, _ = uvms.reference_terms(q, v, a)
        assert np.abs(h).max() > 1e-3
        tau = rng.normal(size=uvms.nv) * 20.0
        acc = uvms.forward_dynamics(q, v, tau)
        residual = np.abs(M @ acc + h - tau) / (np.abs(tau) + np.abs(h))
        assert residual.max() < 1e-10
        expected = M @ a + h
        tau_inv = uvms.inverse_dynamics(q, v, a)
        scale = np.abs(M) @ np.abs(a) + np.abs(h)
        assert (np.abs(tau_inv - expected) / scale).max() < 1e-12
        # and the two are inverse to each other
        assert_close(uvms.forward_dynamics(q, v, tau_inv), a, rtol=1e-9)


# ------------------------------------------------------------ 5. status codes
def _fast(name: str = "branched") -> FastDynamics:
    return system(name)._fast


def _call(fast: FastDynamics, function: str, q, v, tau=None) -> int:
    nv = fast.model.nv
    if function == "terms":
        return compiled.terms(fast.core.handle, q, v, fast.ws, fast._floats, fast._ints)
    out = np.zeros(nv)
    tau = np.zeros(nv) if tau is None else tau
    fn = compiled.forward if function == "forward" else compiled.inverse
    return fn(fast.core.handle, q, v, tau, fast.ws, fast._floats, fast._ints, out)


def _good_state(name: str = "branched"):
    return states(system(name), 14, 1)[0]


@pytest.mark.parametrize("function", ["forward", "terms", "inverse"])
def test_good_state_is_ok(function):
    q, v, a = _good_state()
    assert _call(_fast(), function, q, v, a) == compiled.OK


BAD = {
    "nan_position": ("q", 0, np.nan),
    "nan_quaternion": ("q", 5, np.nan),
    "inf_joint": ("q", 8, np.inf),
    "nan_v_base": ("v", 2, np.nan),
    "inf_v_joint": ("v", 9, -np.inf),
    "long_quaternion": ("quat", None, 2.0),
    "short_quaternion": ("quat", None, 0.5),
}


def _bad_state(kind: str):
    q, v, a = _good_state()
    q, v = q.copy(), v.copy()
    where, index, value = BAD[kind]
    if where == "q":
        q[index] = value
    elif where == "v":
        v[index] = value
    else:
        q[3:7] *= value
    return q, v, a


@pytest.mark.parametrize("function", ["forward", "terms", "inverse"])
@pytest.mark.parametrize("kind", sorted(BAD))
def test_bad_state_gives_bad_state_status(kind, function):
    q, v, a = _bad_state(kind)
    assert _call(_fast(), function, q, v, a) == compiled.BAD_STATE


@pytest.mark.parametrize("kind", sorted(BAD))
def test_bad_state_raises_state_error_in_the_api(kind):
    uvms = system("branched")
    q, v, a = _bad_state(kind)
    tau = np.ones(uvms.nv)
    calls = [
        lambda: uvms.forward_dynamics(q, v, tau),
        lambda: uvms.inverse_dynamics(q, v, a),
        lambda: uvms.nonlinear_effects(q, v),
        lambda: uvms.mass_matrix_and_bias(q, v),
        lambda: uvms.forward_dynamics_batch(q[None], v[None], tau[None]),
        lambda: uvms.inverse_dynamics_batch(q[None], v[None], a[None]),
        lambda: uvms.nonlinear_effects_batch(q[None], v[None]),
    ]
    if BAD[kind][0] != "v":
        calls += [lambda: uvms.mass_matrix(q), lambda: uvms.mass_matrix_batch(q[None])]
    for call in calls:
        with pytest.raises(StateError):
            call()


@pytest.mark.parametrize("value", [np.nan, np.inf, -np.inf])
@pytest.mark.parametrize("index", [0, 4, 10])
def test_non_finite_tau(index, value):
    fast, uvms = _fast(), system("branched")
    q, v, _ = _good_state()
    tau = np.ones(uvms.nv)
    tau[index] = value
    assert _call(fast, "forward", q, v, tau) == compiled.BAD_STATE
    with pytest.raises(StateError, match=rf"tau has non-finite entries at indices \[{index}\]"):
        uvms.forward_dynamics(q, v, tau)
    with pytest.raises(StateError, match="TAU has non-finite entries in rows"):
        uvms.forward_dynamics_batch(q[None], v[None], tau[None])


def test_quaternion_slightly_off_unit_is_bad_for_the_kernel_but_normalized_by_the_api():
    uvms = system("branched")
    q, v, _ = _good_state()
    tau = np.ones(uvms.nv)
    q_off = q.copy()
    q_off[3:7] *= 1.0 + 1e-9  # |q|^2 - 1 = 2e-9 > 1e-12, within the API's 1e-6
    assert _call(_fast(), "forward", q_off, v, tau) == compiled.BAD_STATE
    assert _call(_fast(), "terms", q_off, v) == compiled.BAD_STATE
    q_unit = q_off.copy()
    q_unit[3:7] /= np.linalg.norm(q_unit[3:7])
    assert _call(_fast(), "forward", q_unit, v, tau) == compiled.OK
    assert_close(uvms.forward_dynamics(q_off, v, tau), uvms.forward_dynamics(q_unit, v, tau))
    assert_close(uvms.nonlinear_effects(q_off, v), uvms.nonlinear_effects(q_unit, v))


def test_bad_state_in_a_batch_row_is_flagged_only_there():
    fast = _fast()
    drawn = states(system("branched"), 15, 6)
    Q = np.array([s[0] for s in drawn])
    V = np.array([s[1] for s in drawn])
    TAU = np.array([s[2] for s in drawn])
    Q[1, 0] = np.nan
    V[4, 3] = np.inf
    TAU[2, 1] = np.nan
    Q[5, 3:7] *= 1.5
    _, status = fast.forward_batch(Q, V, TAU)
    assert status.tolist() == [0, 1, 1, 0, 1, 1]
    _, _, status = fast.terms_batch(Q, V)
    assert status.tolist() == [0, 1, 0, 0, 1, 1]
    _, status = fast.inverse_batch(Q, V, TAU)  # (A is not checked by the kernel)
    assert status[[0, 1, 3, 4, 5]].tolist() == [0, 1, 0, 1, 1]


def test_not_positive_definite_status():
    uvms = system("branched")
    arrays = uvms._arrays
    negative = np.zeros_like(arrays.added_mass_L)
    negative[:] = -1e6 * np.eye(6)
    fast = FastDynamics(uvms.model, dataclasses.replace(arrays, added_mass_L=negative), FLUID,
                        HydroOptions())
    q, v, _ = _good_state()
    tau = np.ones(uvms.nv)
    assert _call(fast, "terms", q, v) == compiled.OK
    assert np.linalg.eigvalsh(fast.M).min() < 0
    assert _call(fast, "forward", q, v, tau) == compiled.NOT_POSITIVE_DEFINITE
    with pytest.raises(UVMSError, match="not positive-definite"):
        fast.forward(q, v, tau)
    _, status = fast.forward_batch(q[None], v[None], tau[None])
    assert status.tolist() == [compiled.NOT_POSITIVE_DEFINITE]


def test_a_source_tree_without_the_library_finds_the_installed_one(tmp_path):
    # `pip install .` then a script run from the repository imports uvms_pin from the
    # source tree, which has no compiled core: the installed one is used
    import shutil
    import subprocess
    import sys
    from pathlib import Path

    import uvms_pin

    source = tmp_path / "src"
    shutil.copytree(Path(uvms_pin.__file__).parent, source / "uvms_pin",
                    ignore=shutil.ignore_patterns("*.so", "__pycache__"))
    installed = native.library_path().parents[2]
    script = ("import uvms_pin, uvms_pin.native as n; "
              "print(uvms_pin.__file__); print(n.library_path())")
    result = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                            cwd=source, env={"PYTHONPATH": f"{source}:{installed}"},
                            check=False)
    assert result.returncode == 0, result.stderr
    module, library = result.stdout.split()
    assert module.startswith(str(source))
    assert Path(library) == native.library_path()
