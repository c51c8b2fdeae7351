"""Every array input gives the result of a contiguous float64 copy, or a StateError.

Issue 12, "Memory safety": an array that reaches compiled code is read through its
data pointer, so before the fix a strided view (``np.column_stack([q, q])[:, 0]``)
gave a result off by 4e4 and a reversed view ``v[::-1]`` read past its buffer (NaN).
Here every public method of :class:`UVMS` and :class:`KaneUVMS` that takes arrays
gets strided views, reversed views, float32, int, list and tuple inputs (and
Fortran-ordered or strided batches), compared with the same values as contiguous
float64 arrays: exactly (float32 values are compared with their float64
conversion, which is exact, to 1e-15 relative). Non-exact conversions (complex,
strings, objects) raise StateError.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable

import numpy as np
import pinocchio as pin
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from uvms_pin import StateError
from uvms_pin.sim import simulate

import models

# ------------------------------------------------------------------ the inputs
SEED = 20261216


def _state(uvms, rng):
    q = uvms.neutral()
    q[:3] = rng.uniform(-1.0, 1.0, 3)
    quat = rng.normal(size=4)
    q[3:7] = quat / np.linalg.norm(quat)
    lo = np.maximum(uvms.joint_lower_limits, -np.pi)
    hi = np.minimum(uvms.joint_upper_limits, np.pi)
    q[7:] = rng.uniform(lo, hi)
    return q, rng.normal(size=uvms.nv), rng.normal(size=uvms.nv)


def _int_state(uvms, rng):
    """Integer-valued inputs: a level vehicle at an integer position, integer rates."""
    q = np.zeros(uvms.nq)
    q[:3] = rng.integers(-3, 4, 3)
    q[6] = 1.0
    q[7:] = np.clip(0, uvms.joint_lower_limits, uvms.joint_upper_limits)
    return q, rng.integers(-2, 3, uvms.nv).astype(float), rng.integers(-2, 3, uvms.nv)


def _flatten(result) -> list[np.ndarray]:
    """The numbers of any result (array, float, dict, tuple, dataclass, pin.Force list)."""
    if result is None or isinstance(result, (str, bytes)):
        return []
    if hasattr(result, "q") and hasattr(result, "t") and hasattr(result, "meta"):
        return [np.asarray(result.t), np.asarray(result.q), np.asarray(result.v),
                np.asarray(result.a), np.asarray(result.tau)]  # a Trajectory
    if isinstance(result, dict):
        return [x for key in sorted(result) for x in _flatten(result[key])]
    if isinstance(result, (tuple, list)):
        return [x for item in result for x in _flatten(item)]
    if isinstance(result, pin.Force):
        return [np.array(result.vector)]
    if dataclasses.is_dataclass(result):
        return [x for f in dataclasses.fields(result)
                for x in _flatten(getattr(result, f.name))]
    if isinstance(result, (np.ndarray, float, int, np.floating, np.integer)):
        return [np.asarray(result, dtype=float)]
    return _flatten(vars(result))


def _assert_same(got, expected, rtol: float = 0.0):
    got, expected = _flatten(got), _flatten(expected)
    assert len(got) == len(expected)
    for x, y in zip(got, expected):
        assert x.shape == y.shape
        if rtol:
            np.testing.assert_allclose(x, y, rtol=rtol, atol=0.0)
        else:
            np.testing.assert_array_equal(x, y)


# ---------------------------------------------------------------- the variants
def strided(x: np.ndarray) -> np.ndarray:
    """Same values, every other element of a wider buffer (a column of a stack)."""
    return np.column_stack([x, np.full_like(x, 7.0e4)])[:, 0] if x.ndim == 1 else \
        np.stack([x, np.full_like(x, 7.0e4)], axis=-1)[..., 0]


def reversed_view(x: np.ndarray) -> np.ndarray:
    """Same values, negative strides (a reversed view of a reversed copy)."""
    flipped = np.ascontiguousarray(x[::-1, ...])
    return flipped[::-1, ...]


def offset_view(x: np.ndarray) -> np.ndarray:
    """Same values, a view starting inside a larger buffer that ends right after it."""
    buffer = np.concatenate([np.full(3, 9.0e9), x.reshape(-1)])
    return buffer[3:].reshape(x.shape)


VIEWS: dict[str, Callable[[np.ndarray], object]] = {
    "strided": strided,
    "reversed": reversed_view,
    "offset": offset_view,
    "list": lambda x: x.tolist(),
    "tuple": lambda x: tuple(x.tolist()) if x.ndim == 1 else tuple(map(tuple, x.tolist())),
    "fortran": np.asfortranarray,
    "readonly": lambda x: np.frombuffer(x.tobytes(), dtype=np.float64).reshape(x.shape),
}


# ----------------------------------------------------------- the method table
def _uvms_calls(uvms, rng):
    """name -> (function, args) for every public array-taking method of UVMS."""
    q, v, a = _state(uvms, rng)
    q1, _, tau = _state(uvms, rng)
    nj = uvms.nv - 6
    Q = np.array([_state(uvms, rng)[0] for _ in range(5)])
    V, A = rng.normal(size=(5, uvms.nv)), rng.normal(size=(5, uvms.nv))
    thrust = rng.normal(size=6) * 10.0
    return {
        "forward_dynamics": (uvms.forward_dynamics, (q, v, tau)),
        "inverse_dynamics": (uvms.inverse_dynamics, (q, v, a)),
        "mass_matrix": (uvms.mass_matrix, (q,)),
        "rigid_mass_matrix": (uvms.rigid_mass_matrix, (q,)),
        "nonlinear_effects": (uvms.nonlinear_effects, (q, v)),
        "mass_matrix_and_bias": (uvms.mass_matrix_and_bias, (q, v)),
        "hydro_generalized_forces": (uvms.hydro_generalized_forces, (q, v, a)),
        "prescribed_joint_dynamics": (uvms.prescribed_joint_dynamics,
                                      (q, v, rng.normal(size=nj), thrust)),
        "integrate": (uvms.integrate, (q, 0.1 * v)),
        "difference": (uvms.difference, (q, q1)),
        "check_configuration": (uvms.check_configuration, (q,)),
        "body_kinematics": (uvms.body_kinematics, (q, v)),
        "body_wrenches": (uvms.body_wrenches, (q, v, a)),
        "joint_external_forces": (uvms.joint_external_forces, (q, v, a)),
        "reference_terms": (uvms.reference_terms, (q, v, a)),
        "kinetic_energy": (uvms.kinetic_energy, (q, v)),
        "potential_energy": (uvms.potential_energy, (q,)),
        "tau_from_thrust": (uvms.tau_from_thrust, (thrust[:3], thrust[3:], tau[6:])),
        "forward_dynamics_batch": (uvms.forward_dynamics_batch, (Q, V, A)),
        "inverse_dynamics_batch": (uvms.inverse_dynamics_batch, (Q, V, A)),
        "mass_matrix_batch": (uvms.mass_matrix_batch, (Q,)),
        "nonlinear_effects_batch": (uvms.nonlinear_effects_batch, (Q, V)),
        "simulate": (lambda q0, v0, thrust: simulate(uvms, q0, v0, 0.02, thrust=thrust,
                                                    dt=0.005),
                     (q, 0.1 * v, thrust)),
    }


UVMS_METHODS = [
    "forward_dynamics", "inverse_dynamics", "mass_matrix", "rigid_mass_matrix",
    "nonlinear_effects", "mass_matrix_and_bias", "hydro_generalized_forces",
    "prescribed_joint_dynamics", "integrate", "difference", "check_configuration",
    "body_kinematics", "body_wrenches", "joint_external_forces", "reference_terms",
    "kinetic_energy", "potential_energy", "tau_from_thrust", "forward_dynamics_batch",
    "inverse_dynamics_batch", "mass_matrix_batch", "nonlinear_effects_batch", "simulate",
]


@pytest.fixture(scope="module")
def kane():
    return models.kane()


def _kane_calls(kane, rng):
    q, v, a = _state(kane, rng)
    _, _, tau = _state(kane, rng)
    return {
        "forward_dynamics": (kane.forward_dynamics, (q, v, tau)),
        "inverse_dynamics": (kane.inverse_dynamics, (q, v, a)),
        "mass_matrix": (kane.mass_matrix, (q,)),
        "rigid_mass_matrix": (kane.rigid_mass_matrix, (q,)),
        "mass_matrix_with_scale": (kane.mass_matrix_with_scale, (q,)),
        "nonlinear_effects": (kane.nonlinear_effects, (q, v)),
        "nonlinear_effects_with_scale": (kane.nonlinear_effects_with_scale, (q, v)),
        "generalized_forces": (kane.generalized_forces, (q, v, a)),
        "kane_forces": (kane.kane_forces, (q, v, a)),
        "control_forces": (kane.control_forces, (q, tau)),
        "link_motions": (kane.link_motions, (q, v)),
        "link_placements": (kane.link_placements, (q,)),
        "check_configuration": (kane.check_configuration, (q,)),
    }


KANE_METHODS = ["forward_dynamics", "inverse_dynamics", "mass_matrix", "rigid_mass_matrix",
                "mass_matrix_with_scale", "nonlinear_effects", "nonlinear_effects_with_scale",
                "generalized_forces", "kane_forces", "control_forces", "link_motions",
                "link_placements", "check_configuration"]


def _check_views(calls, name, view):
    function, args = calls[name]
    expected = function(*(np.ascontiguousarray(x, dtype=np.float64) for x in args))
    for k in range(len(args)):  # one argument at a time
        changed = list(args)
        changed[k] = view(np.asarray(args[k], dtype=np.float64))
        _assert_same(function(*changed), expected)
    _assert_same(function(*(view(np.asarray(x, dtype=np.float64)) for x in args)), expected)


def _check_dtype(calls, name, dtype):
    function, args = calls[name]
    converted = [np.asarray(x).astype(dtype) for x in args]
    expected = function(*(x.astype(np.float64) for x in converted))
    rtol = 1e-15 if dtype == np.float32 else 0.0
    _assert_same(function(*converted), expected, rtol=rtol)


def _check_refused(calls, name):
    function, args = calls[name]
    for k in range(len(args)):
        x = np.asarray(args[k], dtype=np.float64)
        for bad in (x + 0j, x + 1j, x.astype(str).astype(object), x.astype(str),
                    np.array([object()] * x.size, dtype=object).reshape(x.shape)):
            changed = list(args)
            changed[k] = bad
            with pytest.raises(StateError):
                function(*changed)


# ------------------------------------------------------------------ UVMS tests
@pytest.mark.parametrize("view", sorted(VIEWS))
@pytest.mark.parametrize("name", UVMS_METHODS)
def test_uvms_views_give_the_contiguous_result(bundled, name, view):
    _check_views(_uvms_calls(bundled, np.random.default_rng(SEED)), name, VIEWS[view])


@pytest.mark.parametrize("dtype", [np.float32, np.int64, np.int32, np.float16])
@pytest.mark.parametrize("name", UVMS_METHODS)
def test_uvms_dtypes_give_the_converted_result(bundled, name, dtype):
    rng = np.random.default_rng(SEED)
    calls = _uvms_calls(bundled, rng)
    if dtype != np.float32:  # values float16 and integers hold exactly: a valid state
        q, v, a = _int_state(bundled, rng)
        Q = np.array([_int_state(bundled, rng)[0] for _ in range(3)])
        V = rng.integers(-2, 3, (3, bundled.nv))
        replace = {"q": q, "v": v, "a": a, "Q": Q, "V": V}
        function, args = calls[name]
        shapes = {bundled.nq: q, bundled.nv: a, 6: a[:6], 3: a[:3],
                  bundled.nv - 6: a[6:]}
        new = []
        for x in args:
            x = np.asarray(x)
            if x.ndim == 2:
                new.append(replace["Q"] if x.shape[1] == bundled.nq else replace["V"])
            else:
                new.append(shapes[x.shape[0]])
        if name == "difference":
            new = [q, _int_state(bundled, rng)[0]]
        calls = {name: (function, tuple(new))}
    _check_dtype(calls, name, dtype)


@pytest.mark.parametrize("name", UVMS_METHODS)
def test_uvms_inexact_conversions_raise_state_error(bundled, name):
    _check_refused(_uvms_calls(bundled, np.random.default_rng(SEED)), name)


def test_the_reported_strided_and_reversed_cases(bundled):
    # the reproducer of issue 12: a column of a stack was off by 4e4, v[::-1] gave NaN
    q, v, tau = _state(bundled, np.random.default_rng(3))
    X = np.column_stack([q, q])
    np.testing.assert_array_equal(bundled.forward_dynamics(X[:, 0], v, tau),
                                  bundled.forward_dynamics(q, v, tau))
    w = v[::-1]
    np.testing.assert_array_equal(bundled.forward_dynamics(q, w, tau),
                                  bundled.forward_dynamics(q, w.copy(), tau))


def test_batch_row_and_column_strides(bundled):
    rng = np.random.default_rng(SEED + 1)
    Q = np.array([_state(bundled, rng)[0] for _ in range(6)])
    V = rng.normal(size=(6, bundled.nv))
    TAU = rng.normal(size=(6, bundled.nv))
    expected = bundled.forward_dynamics_batch(Q, V, TAU)
    wide = np.zeros((12, 2 * bundled.nq))
    wide[::2, ::2] = Q
    Q_view = wide[::2, ::2]  # both strides larger than contiguous
    np.testing.assert_array_equal(bundled.forward_dynamics_batch(Q_view, V, TAU), expected)
    np.testing.assert_array_equal(
        bundled.forward_dynamics_batch(Q[::-1], V[::-1], TAU[::-1]), expected[::-1])
    np.testing.assert_array_equal(
        bundled.forward_dynamics_batch(Q, V.T.copy().T, np.asfortranarray(TAU)), expected)


def test_integers_beyond_float64_precision_are_refused(bundled):
    v = np.zeros(bundled.nv, dtype=np.int64)
    v[2] = 2**53 + 1  # float64 would round it
    with pytest.raises(StateError, match=r"v has entries float64 cannot hold exactly"):
        bundled.nonlinear_effects(bundled.neutral(), v)
    with pytest.raises(StateError, match=r"the integer \d+ has no exact float64 value"):
        bundled.nonlinear_effects(bundled.neutral(), [0] * 9 + [2**70 + 1])
    with pytest.raises(StateError, match=r"beyond float64's range"):
        bundled.nonlinear_effects(bundled.neutral(), [0] * 9 + [10**400])
    v_long = np.zeros(bundled.nv, dtype=np.longdouble)
    v_long[1] = np.longdouble(1) / 3  # long double: float64 would round it (on x86-64)
    if np.finfo(np.longdouble).nmant > 52:
        with pytest.raises(StateError, match="float64 cannot hold exactly"):
            bundled.nonlinear_effects(bundled.neutral(), v_long)


def test_fast_dynamics_refuses_arrays_compiled_code_cannot_read(bundled):
    # the compiled core reads only C-contiguous, aligned float64 ndarrays of the right
    # size: anything else is refused (None: the API then converts it), never read
    from uvms_pin.errors import UVMSError

    fast = bundled.core
    q, v, tau = _state(bundled, np.random.default_rng(5))
    for bad in (strided(q), q[::-1], q.astype(np.float32), q.astype(np.int64), q.tolist()):
        assert fast.forward_unguarded(bad, v, tau) is None
        assert fast.terms_unguarded(bad, v, np.zeros(bundled.nv)) is None
        assert fast.mass_matrix_unguarded(bad) is None
    assert fast.forward_unguarded(q, v, tau[::-1]) is None
    with pytest.raises(UVMSError, match="internal: batch array 1 handed to compiled code"):
        fast.forward_batch(q[None], np.asfortranarray(np.tile(v, (2, 1)))[:1][:, ::-1],
                           tau[None])


# ------------------------------------------------------------------ Kane tests
@pytest.mark.parametrize("view", ["strided", "reversed", "list", "tuple"])
@pytest.mark.parametrize("name", KANE_METHODS)
def test_kane_views_give_the_contiguous_result(kane, name, view):
    _check_views(_kane_calls(kane, np.random.default_rng(SEED)), name, VIEWS[view])


@pytest.mark.parametrize("name", KANE_METHODS)
def test_kane_float32_and_inexact(kane, name):
    calls = _kane_calls(kane, np.random.default_rng(SEED))
    _check_dtype(calls, name, np.float32)
    _check_refused(calls, name)


# ------------------------------------------------------------ hypothesis fuzz
@st.composite
def _layouts(draw):
    return (draw(st.integers(1, 3)), draw(st.integers(0, 4)), draw(st.booleans()),
            draw(st.sampled_from(["float64", "float32", "float16", "int32", "int64",
                                  ">f8", "<f8"])))


def _lay_out(x: np.ndarray, layout) -> np.ndarray:
    """x in a buffer with the given stride, offset, direction and dtype."""
    step, offset, backwards, dtype = layout
    buffer = np.full(offset + step * x.size + 2, 3.0e4, dtype=np.dtype(dtype))
    view = buffer[offset : offset + step * x.size : step]
    view[:] = x[::-1] if backwards else x
    return view[::-1] if backwards else view


@pytest.mark.slow
@settings(max_examples=60, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(layout_q=_layouts(), layout_v=_layouts(), layout_tau=_layouts(),
       seed=st.integers(0, 2**16))
def test_random_strides_offsets_and_dtypes(bundled, layout_q, layout_v, layout_tau, seed):
    rng = np.random.default_rng(seed)
    q, v, tau = _state(bundled, rng)
    if np.dtype(layout_q[3]).kind == "i" or layout_q[3] == "float16":
        q, _, _ = _int_state(bundled, rng)
    if np.dtype(layout_v[3]).kind == "i":
        v = np.round(3 * v)
    if np.dtype(layout_tau[3]).kind == "i":
        tau = np.round(20 * tau)
    q_in, v_in, tau_in = (_lay_out(x, lay) for x, lay in
                          ((q, layout_q), (v, layout_v), (tau, layout_tau)))
    copies = [np.array(x, dtype=np.float64) for x in (q_in, v_in, tau_in)]
    np.testing.assert_array_equal(bundled.forward_dynamics(q_in, v_in, tau_in),
                                  bundled.forward_dynamics(*copies))
    np.testing.assert_array_equal(bundled.inverse_dynamics(q_in, v_in, tau_in),
                                  bundled.inverse_dynamics(*copies))
    np.testing.assert_array_equal(bundled.nonlinear_effects(q_in, v_in),
                                  bundled.nonlinear_effects(*copies[:2]))


def test_native_core_reads_model_arrays_of_any_layout_and_refuses_wrong_sizes(bundled):
    # the model arrays are converted by the binding (nanobind's C-contiguous, typed
    # ndarray arguments); a wrong size is refused, never read past its end
    from dataclasses import replace

    from uvms_pin.errors import UVMSError
    from uvms_pin.native import NativeCore
    from uvms_pin.native.packing import pack_model

    model = bundled.model
    constants = bundled.core.constants
    q, v, tau = _state(bundled, np.random.default_rng(6))
    expected = bundled.forward_dynamics(q, v, tau)
    arrays = pack_model(model)
    for changed in (replace(arrays, placements=np.asfortranarray(arrays.placements)),
                    replace(arrays, armature=np.repeat(arrays.armature, 2)[::2])):
        a = np.empty(model.nv)
        core = _core_from(changed, constants)
        assert core.forward(q, v, tau, a) == 0
        np.testing.assert_array_equal(a, expected)
    with pytest.raises((UVMSError, ValueError), match="model sizes"):
        _core_from(replace(arrays, inertias=arrays.inertias[:-1]), constants)
    assert NativeCore(model, constants).nv == model.nv


def _core_from(arrays, constants):
    from uvms_pin.native import _core
    from uvms_pin.native.packing import as_arguments

    return _core.Core(**as_arguments(arrays), **as_arguments(constants))


@pytest.mark.slow
@settings(max_examples=25, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(order=st.sampled_from(["C", "F"]), step=st.integers(1, 3), backwards=st.booleans(),
       dtype=st.sampled_from(["float64", "float32", ">f8"]), rows=st.integers(1, 6),
       seed=st.integers(0, 2**16))
def test_random_batch_layouts(bundled, order, step, backwards, dtype, rows, seed):
    rng = np.random.default_rng(seed)
    states = [_state(bundled, rng) for _ in range(rows)]
    arrays = [np.array([s[k] for s in states]) for k in range(3)]
    laid_out = []
    for X in arrays:
        big = np.zeros((rows * step, X.shape[1]), dtype=dtype, order=order)
        big[::step] = X[::-1] if backwards else X
        view = big[::step]
        laid_out.append(view[::-1] if backwards else view)
    copies = [np.array(X, dtype=np.float64) for X in laid_out]
    np.testing.assert_array_equal(bundled.forward_dynamics_batch(*laid_out),
                                  bundled.forward_dynamics_batch(*copies))
    np.testing.assert_array_equal(bundled.mass_matrix_batch(laid_out[0]),
                                  bundled.mass_matrix_batch(copies[0]))


def test_a_masked_array_with_masked_entries_is_refused(bundled):
    v = np.ma.masked_array(np.zeros(bundled.nv), mask=[False] * 9 + [True])
    with pytest.raises(StateError, match="v is a masked array with masked entries"):
        bundled.nonlinear_effects(bundled.neutral(), v)
    unmasked = np.ma.masked_array(np.linspace(0, 1, bundled.nv))  # nothing masked: the values
    np.testing.assert_array_equal(bundled.nonlinear_effects(bundled.neutral(), unmasked),
                                  bundled.nonlinear_effects(bundled.neutral(),
                                                            np.linspace(0, 1, bundled.nv)))
