"""The compiled allocation (uvms_pin/native/src/allocation.hpp) on its own.

Its bounded least squares ends at the optimum of the box QP (the KKT conditions to
round-off, scipy's bounded least squares), by block principal pivoting, by the
active-set method alone (no pivoting pass) and by the two in turn (pivoting cut
short after one pass); the commands are the inverse thrust curves of
:class:`~uvms_pin.readers.thrusters.ThrusterBank` (numpy.interp), bit for bit; only
arrays of the right type, layout and shape are read.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.optimize import lsq_linear

from uvms_pin import native
from uvms_pin.control import allocate
from uvms_pin.control.allocation import REGULARIZATION, _packed_curves
from uvms_pin.readers.thrusters import ThrustCurve, ThrusterBank, ThrusterSpec

import models

_CURVE = ThrustCurve((-1.0, -0.1, 0.1, 1.0), (-30.0, -0.5, 0.5, 40.0), "test table")


def _specs(n: int, rng: np.random.Generator) -> tuple[ThrusterSpec, ...]:
    """n thrusters: random placements, limits and (every other one) a thrust curve.

    Some limits exclude zero, one pair is equal (a thruster held at one force).
    """
    specs = []
    for k in range(n):
        if k % 2:
            lo, hi = sorted(rng.uniform(-1.0, 1.0, 2))
            specs.append(ThrusterSpec(f"t{k}", "vehicle", tuple(rng.normal(size=3) * 0.3),
                                      tuple(rng.normal(size=3)), lo, hi, _CURVE))
        else:
            lo, hi = sorted(rng.uniform(-40.0, 40.0, 2))
            if k == 4:
                hi = lo
            specs.append(ThrusterSpec(f"t{k}", "vehicle", tuple(rng.normal(size=3) * 0.3),
                                      tuple(rng.normal(size=3)), lo, hi))
    return tuple(specs)


def _columns(specs: tuple[ThrusterSpec, ...]) -> np.ndarray:
    """T (6, n): force and moment of each unit thrust about the vehicle origin."""
    cols = [np.concatenate([np.array(s.axis), np.cross(s.xyz, s.axis)]) for s in specs]
    return np.ascontiguousarray(np.column_stack(cols))


def _call(T_, w_, specs, passes, **replace):
    bank = ThrusterBank(specs)
    n = len(specs)
    args = dict(T=T_, w=w_, lo=bank.min_force, hi=bank.max_force, regularization=REGULARIZATION,
                passes=passes)
    starts, thrust, command = _packed_curves(specs)
    args.update(starts=starts, thrust=thrust, command=command, min_command=bank.min_command,
                max_command=bank.max_command, forces=np.empty(n), commands=np.empty(n),
                wrench=np.empty(6), at_limit=np.empty(n, dtype=np.int8))
    args.update(replace)
    status = native.allocate(*args.values())
    return status, args


def _kkt_violation(T, w, f, lo, hi) -> float:
    """Largest violation of the box QP's optimality conditions, relative to its scale."""
    n = T.shape[1]
    H = T.T @ T
    H += REGULARIZATION * np.trace(H) / n * np.eye(n)
    g = T.T @ w
    grad = H @ f - g
    scale = np.abs(H).max() * np.abs(f).max() + np.abs(g).max()
    free = (f > lo) & (f < hi)
    worst = max(np.abs(grad[free]).max(initial=0.0),
                (-grad[(f <= lo) & (lo < hi)]).max(initial=0.0),
                grad[(f >= hi) & (lo < hi)].max(initial=0.0))
    return worst / scale


@pytest.mark.parametrize("n", [1, 3, 6, 8, 12])
def test_the_allocation_ends_at_the_bounded_least_squares_optimum(n):
    rng = np.random.default_rng(n)
    for trial in range(6):
        specs = _specs(n, rng)
        T = _columns(specs)
        bank = ThrusterBank(specs)
        lo, hi = bank.min_force, bank.max_force
        w = rng.normal(size=6) * (30.0 if trial % 2 else 300.0)
        results = []
        for passes in (3 * n, 1, 0):  # pivoting; cut short then active set; active set
            status, out = _call(T, w, specs, passes)
            assert status == native.OK
            f = out["forces"]
            assert np.all(f >= lo) and np.all(f <= hi)
            assert _kkt_violation(T, w, f, lo, hi) < 1e-10
            np.testing.assert_array_equal(out["at_limit"], (f <= lo) | (f >= hi))
            np.testing.assert_allclose(out["wrench"], T @ f, rtol=1e-14, atol=1e-12)
            results.append(f)
        for f in results[1:]:
            np.testing.assert_allclose(f, results[0], rtol=1e-9, atol=1e-9 * np.abs(hi).max())
        # scipy's bounded least squares of the same regularized problem
        eps = REGULARIZATION * np.trace(T.T @ T) / n
        A = np.vstack([T, np.sqrt(eps) * np.eye(n)])
        b = np.concatenate([w, np.zeros(n)])
        fixed = lo == hi
        if fixed.any():  # scipy wants lo < hi: take the held thruster out
            b = b - A[:, fixed] @ lo[fixed]
            A = A[:, ~fixed]
        ref = lsq_linear(A, b, bounds=(lo[~fixed], hi[~fixed]), method="bvls", tol=1e-14)
        np.testing.assert_allclose(results[0][~fixed], ref.x, rtol=1e-6,
                                   atol=1e-6 * np.abs(hi).max())


def test_the_commands_are_the_inverse_thrust_curves_bit_for_bit():
    rng = np.random.default_rng(3)
    specs = _specs(8, rng)
    T = _columns(specs)
    bank = ThrusterBank(specs)
    for scale in (0.1, 1.0, 10.0, 1000.0):
        status, out = _call(T, rng.normal(size=6) * scale, specs, 24)
        assert status == native.OK
        np.testing.assert_array_equal(out["commands"], bank.commands(out["forces"]))
    rov = models.uvms("bluerov2_heavy_alpha5")
    rov_bank = ThrusterBank(rov.thrusters)
    for wrench in ([20.0, -10.0, 15.0, 1.0, -0.5, 2.0], [400.0, 200.0, -300.0, 20.0, 10.0, 30.0]):
        sol = allocate(rov, wrench)
        np.testing.assert_array_equal(sol.commands, rov_bank.commands(sol.forces))


def _not_an_array_variants(x: np.ndarray):
    yield "strided", np.repeat(x, 2, axis=-1)[..., ::2]
    yield "float32", x.astype(np.float32)
    yield "list", x.tolist()
    yield "too short", x[..., :-1].copy()
    if x.dtype.itemsize > 1:  # a byte has no byte order
        yield "byte-swapped", x.astype(x.dtype.newbyteorder())


@pytest.mark.parametrize("name", ["T", "w", "lo", "hi", "starts", "thrust", "min_command",
                                  "max_command", "forces", "commands", "wrench", "at_limit"])
def test_the_compiled_allocation_reads_only_its_arrays(name):
    rng = np.random.default_rng(5)
    specs = _specs(4, rng)
    T, w = _columns(specs), rng.normal(size=6) * 100.0
    status, out = _call(T, w, specs, 12)
    assert status == native.OK
    for label, bad in _not_an_array_variants(out[name]):
        assert _call(T, w, specs, 12, **{name: bad})[0] == native.BAD_ARRAY, label
    if name in ("forces", "commands", "wrench", "at_limit"):
        read_only = out[name].copy()
        read_only.setflags(write=False)
        assert _call(T, w, specs, 12, **{name: read_only})[0] == native.BAD_ARRAY


def test_the_compiled_allocation_refuses_inconsistent_tables_and_settings():
    rng = np.random.default_rng(6)
    specs = _specs(4, rng)
    T, w = _columns(specs), rng.normal(size=6)
    starts = _packed_curves(specs)[0]
    for bad in ([1, 4, 4, 8, 8], [0, 4, 4, 8, 9], [0, 5, 4, 8, 8], [0, 1, 4, 8, 8]):
        assert _call(T, w, specs, 12, starts=np.array(bad, dtype=np.int64))[0] == (
            native.BAD_ARRAY), bad
    np.testing.assert_array_equal(starts, [0, 0, 4, 4, 8])
    assert _call(T, w, specs, 12, command=np.zeros(7))[0] == native.BAD_ARRAY
    assert _call(T, w, specs, 12, regularization=0.0)[0] == native.BAD_ARRAY
    assert _call(T, w, specs, -1)[0] == native.BAD_ARRAY
    assert _call(np.zeros((6, 0)), w, (), 0)[0] == native.BAD_ARRAY
    assert _call(T, w, specs, 12, T=np.ascontiguousarray(T[:5]))[0] == native.BAD_ARRAY


def test_a_non_finite_matrix_is_reported_not_returned():
    rng = np.random.default_rng(7)
    specs = _specs(4, rng)
    T, w = _columns(specs), rng.normal(size=6)
    T[2, 1] = np.nan
    assert _call(T, w, specs, 12)[0] == native.NOT_FINITE
    T[2, 1] = 0.0
    w[3] = np.inf
    assert _call(T, w, specs, 12)[0] == native.NOT_FINITE
