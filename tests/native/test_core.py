"""The compiled core (uvms_pin.native, C++) against Pinocchio and the numpy reference.

* with the fluid off, the core's ABA, RNEA and CRBA equal Pinocchio's ``aba``,
  ``rnea`` and ``crba`` to 1e-12 relative on every test model, gravity on and off
  (the core carries gravity as a per-joint wrench, Pinocchio as ``a_0 = -g``), and
  on a hand-built model with every supported joint type;
* with the fluid on, ``M a + h = tau`` with the reference path's ``M`` and ``h``
  (tests/dynamics/test_compiled_vs_reference.py compares the terms one by one);
* the hybrid algorithm equals the block solution of ``M a + h = tau`` (vehicle
  rows free, joint rows prescribed) with the reference ``M`` and ``h``;
* ``integrate`` equals Pinocchio's; unsupported joints are refused by name;
* the buffer checks: only a C-contiguous, aligned float64 ``numpy.ndarray`` of the
  right shape is read (everything else is ``BAD_ARRAY``), outputs must be writeable;
* batches and rollouts equal single calls and ``rk4_run``, with 1, 2 and 16 threads;
* the status codes and the API's errors for bad states.
"""

from __future__ import annotations

import dataclasses
import functools

import numpy as np
import pinocchio as pin
import pytest

from hydrodynamics import Fluid, StripSet
from hydrodynamics.line_drag import SegmentSet
from uvms_pin import UVMS, HydroOptions, StateError, native
from uvms_pin.dynamics.body_arrays import BodyArrays
from uvms_pin.dynamics.fast import FastDynamics
from uvms_pin.errors import URDFStructureError, UVMSError
from uvms_pin.native import JOINT_CODES, NativeCore
from uvms_pin.native.packing import pack_fluid

import models
from conftest import TEST_URDFS
from helpers import random_quaternion, random_state

MODELS = ("bundled", "bundled_all_joints", *sorted(TEST_URDFS))
FLUID = Fluid(current=(0.4, -0.3, 0.2))
GRAVITY_ONLY = HydroOptions(added_mass=False, drag=False, buoyancy=False, gravity=True)


@functools.cache
def system(name: str, hydro: HydroOptions | None = None) -> UVMS:
    hydro = HydroOptions() if hydro is None else hydro
    if name == "bundled":
        return models.uvms(fluid=FLUID, hydro=hydro)
    if name == "bundled_all_joints":
        return models.uvms(fluid=FLUID, hydro=hydro, locked_joints=())
    return models.uvms(name, fluid=FLUID, hydro=hydro)


def assert_close(actual, expected, rtol: float = 1e-12, err_msg: str = "") -> None:
    """Entry-wise ``|actual - expected| <= rtol (|expected| + max |expected| + 1)``-ish."""
    expected = np.asarray(expected)
    scale = 1.0 + float(np.abs(expected).max(initial=0.0))
    np.testing.assert_allclose(actual, expected, rtol=rtol, atol=rtol * scale, err_msg=err_msg)


def states(uvms: UVMS, seed: int, n: int, speed: float = 2.0):
    rng = np.random.default_rng(seed)
    return [random_state(uvms, rng, speed=speed) for _ in range(n)]


def _core_of(model: pin.Model):
    """A core with no bodies (every term off) for a hand-built model."""
    empty = BodyArrays(
        frame_ids=(), mass=np.zeros(0), com_L=np.zeros((0, 3)), volume=np.zeros(0),
        cob_L=np.zeros((0, 3)), added_mass_L=np.zeros((0, 6, 6)),
        strips=StripSet.concatenate([]), strip_body=np.zeros(0, dtype=np.intp),
        segments=SegmentSet.concatenate([]), segment_body=np.zeros(0, dtype=np.intp),
        linear_damping_L=np.zeros((0, 6, 6)), quadratic_damping_L=np.zeros((0, 6, 6)),
        forward_speed_damping_L=np.zeros((0, 6, 6)))
    return NativeCore(model, pack_fluid(model, empty, Fluid(), HydroOptions.rigid()))


def _core_calls(core, q, v, x):
    nv = core.nv
    a, tau, M = np.empty(nv), np.empty(nv), np.empty((nv, nv))
    status = (core.forward(q, v, x, a), core.inverse(q, v, x, tau),
              core.mass_matrix(q, M, True, True))
    assert status == (native.OK,) * 3
    return a, tau, M


# ------------------------------------------- 1. fluid off: Pinocchio's algorithms
@pytest.mark.parametrize("gravity", [False, True], ids=["no_gravity", "gravity"])
@pytest.mark.parametrize("name", MODELS)
def test_fluid_off_equals_pinocchio(name, gravity):
    uvms = system(name, GRAVITY_ONLY if gravity else HydroOptions.rigid())
    model = uvms.model.copy()
    if not gravity:
        model.gravity = pin.Motion.Zero()
    data = model.createData()
    for q, v, x in states(uvms, 3, 4):
        x = x * 20.0
        a, tau, M = _core_calls(uvms.core.core, q, v, x)
        assert_close(a, pin.aba(model, data, q, v, x), err_msg="aba")
        assert_close(tau, pin.rnea(model, data, q, v, x), err_msg="rnea")
        M_pin = pin.crba(model, data, q)
        assert_close(M, np.triu(M_pin) + np.triu(M_pin, 1).T, err_msg="crba")
        assert_close(uvms.forward_dynamics(q, v, x), a, rtol=0)
        assert_close(uvms.mass_matrix(q), M, rtol=0)


@pytest.mark.parametrize("name", MODELS)
def test_sample_state_of_the_load_check_equals_pinocchio(name):
    # what FastDynamics checked at every load until issue 28: the core with every term
    # off (the same packed constants) equals Pinocchio's rnea and crba, gravity off, at
    # the sample state of the load-time overflow check, to 1e-9
    from dataclasses import replace

    from uvms_pin.dynamics.fast import sample_state

    fast = system(name).core
    model = fast.model.copy()
    model.gravity = pin.Motion.Zero()
    data = model.createData()
    q, v, a = sample_state(model)
    rigid_core = NativeCore(fast.model, replace(fast.constants, added_mass=False, drag=False,
                                                buoyancy=False, gravity=False))
    tau, M = np.empty(model.nv), np.empty((model.nv, model.nv))
    status = rigid_core.inverse(q, v, a, tau), rigid_core.mass_matrix(q, M, True, False)
    assert status == (native.OK, native.OK)
    rigid = pin.rnea(model, data, q, v, a)
    M_pin = pin.crba(model, data, q)
    M_pin = np.triu(M_pin) + np.triu(M_pin, 1).T
    assert float(np.abs(tau - rigid).max()) <= 1e-9 * (1.0 + np.abs(rigid).max())
    assert float(np.abs(M - M_pin).max()) <= 1e-9 * (1.0 + np.abs(M_pin).max())


def test_every_supported_joint_code_equals_pinocchio():
    model = _all_codes_model()
    kinds = {model.joints[j].shortname() for j in range(1, model.njoints)}
    assert kinds == set(JOINT_CODES)
    core = _core_of(model)
    assert (core.nq, core.nv, core.njoints) == (model.nq, model.nv, model.njoints)
    data = model.createData()
    rng = np.random.default_rng(8)
    for _ in range(4):
        q = pin.randomConfiguration(model, -np.ones(model.nq), np.ones(model.nq))
        q[3:7] = random_quaternion(rng)
        v, x = rng.normal(size=model.nv), rng.normal(size=model.nv)
        a, tau, M = _core_calls(core, q, v, x)
        assert_close(a, pin.aba(model, data, q, v, x), err_msg="aba")
        assert_close(tau, pin.rnea(model, data, q, v, x), err_msg="rnea")
        M_pin = pin.crba(model, data, q)
        assert_close(M, np.triu(M_pin) + np.triu(M_pin, 1).T, err_msg="crba")
        out = np.empty(model.nq)
        dv = rng.normal(size=model.nv)
        assert core.integrate(q, dv, out) == native.OK
        assert_close(out, pin.integrate(model, q, dv))


def test_core_keeps_the_armature():
    uvms = system("arm6", HydroOptions.rigid())
    model = uvms.model.copy()
    model.armature = np.linspace(0.0, 0.5, model.nv)
    model.gravity = pin.Motion.Zero()
    core = _core_of(model)
    q, v, x = states(uvms, 4, 1)[0]
    a, tau, M = _core_calls(core, q, v, x)
    data = model.createData()
    assert_close(a, pin.aba(model, data, q, v, x))
    assert_close(tau, pin.rnea(model, data, q, v, x))
    M_pin = pin.crba(model, data, q)
    assert_close(M, np.triu(M_pin) + np.triu(M_pin, 1).T)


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



# ----------------------------------------------- 2. fluid on: the reference path
@pytest.mark.parametrize("rigid", [False, True], ids=["hydro", "rigid"])
@pytest.mark.parametrize("name", MODELS)
def test_forward_and_inverse_satisfy_the_reference_equation(name, rigid):
    uvms = system(name, HydroOptions.rigid() if rigid else None)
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
        assert_close(uvms.forward_dynamics(q, v, tau_inv), a, rtol=1e-9)
        assert_close(uvms.mass_matrix(q), M, rtol=1e-12)


@pytest.mark.parametrize("name", MODELS)
def test_hybrid_equals_the_block_solution(name):
    uvms = system(name)
    rng = np.random.default_rng(21)
    for q, v, a in states(uvms, 22, 3):
        M, h, _ = uvms.reference_terms(q, v, np.zeros(uvms.nv))
        a_j = a[6:]
        thrust = rng.normal(size=6) * 30.0
        out = uvms.prescribed_joint_dynamics(q, v, a_j, thrust)
        a_b = np.linalg.solve(M[:6, :6], thrust - h[:6] - M[:6, 6:] @ a_j)
        full = np.concatenate([a_b, a_j])
        assert_close(out.a, full, rtol=1e-10)
        np.testing.assert_array_equal(out.tau[:6], thrust)
        assert_close(out.tau[6:], M[6:] @ full + h[6:], rtol=1e-10)


# ------------------------------------------------------- 3. unsupported joints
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
        _core_of(model)


def test_second_free_flyer_is_refused_by_name():
    model = _model_with(pin.JointModelFreeFlyer(), "second_base")
    with pytest.raises(URDFStructureError, match="'second_base': only the root may be a free"):
        _core_of(model)


def test_supported_hand_built_model_is_accepted():
    # the same builder with a supported third joint: the refusals above are about the joint
    model = _model_with(pin.JointModelRX(), "wrist")
    c = _core_of(model)
    assert (c.nq, c.nv, c.njoints) == (model.nq, model.nv, model.njoints) == (9, 8, 4)



# ------------------------------------------------------------- 4. buffers
def _variants(x: np.ndarray):
    """Arrays holding x's numbers that the core must not read as they are."""
    yield "strided", np.repeat(x, 2)[::2]
    yield "float32", x.astype(np.float32)
    yield "int64", np.round(x).astype(np.int64)
    yield "list", list(x)
    yield "masked", np.ma.array(x, mask=np.zeros(x.size, dtype=bool))
    yield "matrix-shaped", x.reshape(1, -1)
    yield "too short", x[:-1].copy()
    yield "byte-swapped", x.astype(x.dtype.newbyteorder())
    buffer = np.zeros(x.size * 8 + 1, dtype=np.uint8)
    unaligned = np.frombuffer(buffer[1:].data, dtype=np.float64)
    unaligned[:] = x
    yield "unaligned", unaligned


@pytest.mark.parametrize("argument", range(3), ids=["q", "v", "tau"])
def test_only_contiguous_float64_arrays_are_read(argument):
    core = system("branched").core.core
    q, v, a = states(system("branched"), 5, 1)[0]
    args = [q, v, a]
    assert core.forward(*args, np.empty(core.nv)) == native.OK
    for label, bad in _variants(args[argument]):
        trial = list(args)
        trial[argument] = bad
        assert core.forward(*trial, np.empty(core.nv)) == native.BAD_ARRAY, label
    read_only = args[argument].copy()
    read_only.setflags(write=False)
    trial = list(args)
    trial[argument] = read_only
    assert core.forward(*trial, np.empty(core.nv)) == native.OK  # inputs are only read


def test_outputs_must_be_writeable_contiguous_float64():
    core = system("branched").core.core
    q, v, a = states(system("branched"), 6, 1)[0]
    out = np.empty(core.nv)
    out.setflags(write=False)
    assert core.forward(q, v, a, out) == native.BAD_ARRAY
    assert core.forward(q, v, a, np.empty(2 * core.nv)[::2]) == native.BAD_ARRAY
    assert core.forward(q, v, a, np.empty(core.nv, dtype=np.float32)) == native.BAD_ARRAY
    assert core.forward(q, v, a, np.empty(core.nv, dtype=">f8")) == native.BAD_ARRAY
    M = np.empty((core.nv, core.nv))
    assert core.mass_matrix(q, M, True, True) == native.OK
    assert core.mass_matrix(q, np.empty((core.nv, core.nv), order="F"), True, True) == (
        native.BAD_ARRAY)
    assert core.mass_matrix(q, np.empty((core.nv, core.nv + 1))[:, :-1], True, True) == (
        native.BAD_ARRAY)


def test_the_api_converts_what_the_core_refuses():
    uvms = system("branched")
    q, v, a = states(uvms, 7, 1)[0]
    expected = uvms.forward_dynamics(q, v, a)
    hidden = np.ma.array(v, mask=np.eye(1, v.size, dtype=bool)[0])
    for bad in (v[:-1].copy(), hidden):
        with pytest.raises(StateError):
            uvms.forward_dynamics(q, bad, a)
    for label, bad in _variants(v):
        if label == "too short":
            continue
        if label == "matrix-shaped":  # a (1, nv) row is refused by name, not reshaped
            with pytest.raises(StateError, match=r"a row: pass a 1-D array"):
                uvms.forward_dynamics(q, bad, a)
            continue
        got = uvms.forward_dynamics(q, bad, a)
        converted = np.array(bad, dtype=np.float64)
        assert_close(got, uvms.forward_dynamics(q, converted, a), rtol=0, err_msg=label)
        if label in ("strided", "list", "unaligned", "masked", "byte-swapped"):
            assert_close(got, expected, rtol=0, err_msg=label)


# --------------------------------------------------- 5. batches == single calls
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
    fast = uvms.core
    Q, V, A, TAU = _batch_inputs(uvms, 7, 31)
    single_fd = np.array([uvms.forward_dynamics(Q[k], V[k], TAU[k]) for k in range(7)])
    single_id = np.array([uvms.inverse_dynamics(Q[k], V[k], A[k]) for k in range(7)])
    single_M = np.array([uvms.mass_matrix(Q[k]) for k in range(7)])
    single_h = np.array([uvms.nonlinear_effects(Q[k], V[k]) for k in range(7)])
    for threads in (1, 2, 16):
        fd, status = fast.forward_batch(Q, V, TAU, threads=threads)
        assert not status.any()
        np.testing.assert_array_equal(fd, single_fd)
        tau, status = fast.inverse_batch(Q, V, A, threads=threads)
        assert not status.any()
        np.testing.assert_array_equal(tau, single_id)
        M, H, status = fast.terms_batch(Q, V, threads=threads)
        assert not status.any()
        np.testing.assert_array_equal(M, single_M)
        np.testing.assert_array_equal(H, single_h)
    np.testing.assert_array_equal(uvms.forward_dynamics_batch(Q, V, TAU), single_fd)


def test_empty_batch_and_fewer_rows_than_threads():
    uvms = system("branched")
    fast = uvms.core
    Q, V, A, TAU = _batch_inputs(uvms, 1, 32)
    for n in (0, 1):
        out, status = fast.forward_batch(Q[:n], V[:n], TAU[:n], threads=4)
        assert out.shape == (n, uvms.nv) and status.shape == (n,)


def test_rollout_equals_rk4_run_row_by_row():
    uvms = system("branched")
    fast = uvms.core
    Q, V, _, TAU = _batch_inputs(uvms, 3, 33)
    Qr, Vr, status, done = fast.rollout(Q, V, TAU, 1e-3, 5, 1e3, threads=2)
    assert status.tolist() == [0, 0, 0] and done.tolist() == [5, 5, 5]
    empty_t, empty_p = np.zeros(0), np.zeros((0, uvms.nv - 6))
    for k in range(3):
        q, v = Q[k].copy(), V[k].copy()
        np.testing.assert_array_equal(Qr[k, 0], q)
        for step in range(5):
            assert fast.rk4_run(q, v, step, 1e-3, 1, TAU[k], np.zeros(6), empty_t, empty_p,
                                1e3) == (native.OK, 1)
            np.testing.assert_array_equal(Qr[k, step + 1], q)
            np.testing.assert_array_equal(Vr[k, step + 1], v)


# ------------------------------------------------------------ 6. status codes
def _good_state(name: str = "branched"):
    return states(system(name), 14, 1)[0]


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



def _call(fast: FastDynamics, function: str, q, v, tau=None) -> int:
    nv = fast.model.nv
    tau = np.zeros(nv) if tau is None else tau
    core = fast.core
    if function == "terms":
        return core.terms(q, v, tau, np.empty(nv), np.empty((5, nv)))
    return getattr(core, function)(q, v, tau, np.empty(nv))


@pytest.mark.parametrize("function", ["forward", "terms", "inverse"])
def test_good_state_is_ok(function):
    q, v, a = _good_state()
    assert _call(system("branched").core, function, q, v, a) == native.OK


@pytest.mark.parametrize("function", ["forward", "terms", "inverse"])
@pytest.mark.parametrize("kind", sorted(BAD))
def test_bad_state_gives_bad_state_status(kind, function):
    q, v, a = _bad_state(kind)
    assert _call(system("branched").core, function, q, v, a) == native.BAD_STATE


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



def test_non_finite_tau():
    uvms = system("branched")
    q, v, _ = _good_state()
    for index, value in ((0, np.nan), (4, np.inf), (10, -np.inf)):
        tau = np.ones(uvms.nv)
        tau[index] = value
        assert _call(uvms.core, "forward", q, v, tau) == native.BAD_STATE
        with pytest.raises(StateError, match=rf"tau has non-finite entries at indices \[{index}\]"):
            uvms.forward_dynamics(q, v, tau)
        with pytest.raises(StateError, match="TAU has non-finite entries in rows"):
            uvms.forward_dynamics_batch(q[None], v[None], tau[None])


def test_quaternion_slightly_off_unit_is_bad_for_the_core_but_normalized_by_the_api():
    uvms = system("branched")
    q, v, _ = _good_state()
    tau = np.ones(uvms.nv)
    q_off = q.copy()
    q_off[3:7] *= 1.0 + 1e-9  # |q|^2 - 1 = 2e-9 > 1e-12, within the API's 1e-6
    assert _call(uvms.core, "forward", q_off, v, tau) == native.BAD_STATE
    q_unit = q_off.copy()
    q_unit[3:7] /= np.linalg.norm(q_unit[3:7])
    assert _call(uvms.core, "forward", q_unit, v, tau) == native.OK
    assert_close(uvms.forward_dynamics(q_off, v, tau), uvms.forward_dynamics(q_unit, v, tau))
    assert_close(uvms.nonlinear_effects(q_off, v), uvms.nonlinear_effects(q_unit, v))


def test_bad_state_in_a_batch_row_is_flagged_only_there():
    fast = system("branched").core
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
    _, status = fast.inverse_batch(Q, V, TAU)
    assert status.tolist() == [0, 1, 1, 0, 1, 1]


def test_not_positive_definite_status():
    uvms = system("branched")
    arrays = uvms.body_arrays
    negative = np.zeros_like(arrays.added_mass_L)
    negative[:] = -1e6 * np.eye(6)
    fast = FastDynamics(uvms.model, dataclasses.replace(arrays, added_mass_L=negative), FLUID,
                        HydroOptions())
    q, v, _ = _good_state()
    tau = np.ones(uvms.nv)
    M = fast.mass_matrix_unguarded(q)
    assert np.linalg.eigvalsh(M).min() < 0
    assert _call(fast, "forward", q, v, tau) == native.NOT_POSITIVE_DEFINITE
    with pytest.raises(UVMSError, match="not positive-definite"):
        fast.forward_unguarded(q, v, tau)
    _, status = fast.forward_batch(q[None], v[None], tau[None])
    assert status.tolist() == [native.NOT_POSITIVE_DEFINITE]
    with pytest.raises(UVMSError, match="not positive-definite"):
        fast.hybrid_unguarded(q, v, np.zeros(uvms.nv - 6), np.zeros(6))


@pytest.mark.slow
def test_a_source_tree_without_the_module_finds_the_installed_one(tmp_path):
    # `pip install .` then a script run from the repository imports uvms_pin from the
    # source tree, which has no compiled module: the installed one is used
    import shutil
    import subprocess
    import sys
    from pathlib import Path

    import uvms_pin

    source = tmp_path / "src"
    shutil.copytree(Path(uvms_pin.__file__).parent, source / "uvms_pin",
                    ignore=shutil.ignore_patterns("*.so", "__pycache__"))
    installed = Path(native._core.__file__).resolve().parents[2]
    script = ("import uvms_pin, uvms_pin.native as n; "
              "print(uvms_pin.__file__); print(n._core.__file__)")
    result = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                            cwd=source, env={"PYTHONPATH": f"{source}:{installed}"},
                            check=False)
    assert result.returncode == 0, result.stderr
    module, library = result.stdout.split()
    assert module.startswith(str(source))
    assert Path(library).resolve() == Path(native._core.__file__).resolve()
