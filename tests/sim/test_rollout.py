"""uvms_pin.sim.rollout: B independent RK4 runs, each equal to simulate with the same tau and dt.

Issue 13 (batch rollouts API, the peer of ``mujoco.rollout``). The step is a power of
two (1/256 s) so that simulate's step ``duration / n_steps`` is exactly ``dt``.
"""

from __future__ import annotations

import threading

import numpy as np
import pytest

from uvms_pin._threads import max_threads
from uvms_pin.errors import SimulationError, StateError
from uvms_pin.sim import rollout, simulate

import models

DT = 1.0 / 256
N_STEPS = 12
SEED = 1313


@pytest.fixture(scope="module")
def uvms():
    return models.uvms()


def _starts(uvms, n: int, seed: int = SEED):
    rng = np.random.default_rng(seed)
    Q = np.tile(uvms.neutral(), (n, 1))
    Q[:, :3] = rng.uniform(-1, 1, (n, 3))
    quat = rng.normal(size=(n, 4))
    Q[:, 3:7] = quat / np.linalg.norm(quat, axis=1, keepdims=True)
    Q[:, 7:] = rng.uniform(-0.5, 0.5, (n, uvms.nv - 6))
    V = 0.3 * rng.normal(size=(n, uvms.nv))
    TAU = 5.0 * rng.normal(size=(n, uvms.nv))
    TAU[:, 6:] *= 0.01  # joint torques [N m] the light arm links follow for 50 ms
    return Q, V, TAU


def test_shapes_and_first_state(uvms):
    Q0, V0, TAU = _starts(uvms, 3)
    Q, V = rollout(uvms, Q0, V0, TAU, DT, N_STEPS)
    assert Q.shape == (3, N_STEPS + 1, uvms.nq)
    assert V.shape == (3, N_STEPS + 1, uvms.nv)
    np.testing.assert_array_equal(Q[:, 0], Q0)
    np.testing.assert_array_equal(V[:, 0], V0)
    assert np.all(np.abs(V[:, -1] - V0) > 0)  # the runs moved


def test_each_row_equals_simulate_with_a_constant_thrust_bit_for_bit(uvms):
    # a vehicle-only force: simulate takes its compiled RKMK4 loop, as the rollout does
    Q0, V0, TAU = _starts(uvms, 4)
    TAU[:, 6:] = 0.0
    Q, V = rollout(uvms, Q0, V0, TAU, DT, N_STEPS)
    for b in range(4):
        run = simulate(uvms, Q0[b], V0[b], N_STEPS * DT, thrust=TAU[b, :6], dt=DT)
        np.testing.assert_array_equal(Q[b], run.q)
        np.testing.assert_array_equal(V[b], run.v)


def _constant(tau):
    """A three-argument controller returning tau (a default argument would make a
    fourth parameter, which simulate fills with the sensor reading)."""
    return lambda t, q, v: tau


def test_each_row_equals_simulate_with_a_constant_torque_law(uvms):
    # joint torques too: simulate runs its Python RKMK4 loop (controller hook), the same
    # arithmetic step for step (tests/sim/test_compiled_stepper.py)
    Q0, V0, TAU = _starts(uvms, 3, seed=SEED + 1)
    Q, V = rollout(uvms, Q0, V0, TAU, DT, N_STEPS)
    for b in range(3):
        run = simulate(uvms, Q0[b], V0[b], N_STEPS * DT, dt=DT,
                       controller=_constant(TAU[b]))
        np.testing.assert_allclose(Q[b], run.q, rtol=0, atol=1e-14)
        np.testing.assert_allclose(V[b], run.v, rtol=0, atol=1e-14 * (1 + np.abs(run.v).max()))


@pytest.mark.parametrize("threads", [1, 2])
def test_threads_give_the_serial_result_bit_for_bit(uvms, threads):
    if threads > max_threads():
        pytest.skip("one core")
    Q0, V0, TAU = _starts(uvms, 5, seed=SEED + 2)
    serial = rollout(uvms, Q0, V0, TAU, DT, 6, threads=1)
    Q, V = rollout(uvms, Q0, V0, TAU, DT, 6, threads=threads)
    np.testing.assert_array_equal(Q, serial[0])
    np.testing.assert_array_equal(V, serial[1])


def test_rows_are_independent(uvms):
    Q0, V0, TAU = _starts(uvms, 4, seed=SEED + 3)
    Q, V = rollout(uvms, Q0, V0, TAU, DT, 5)
    Q2, V2 = rollout(uvms, Q0[2:3], V0[2:3], TAU[2:3], DT, 5)
    np.testing.assert_array_equal(Q[2], Q2[0])
    np.testing.assert_array_equal(V[2], V2[0])


def test_inputs_of_any_layout_give_the_contiguous_result(uvms):
    Q0, V0, TAU = _starts(uvms, 3, seed=SEED + 4)
    expected = rollout(uvms, Q0, V0, TAU, DT, 3)
    Qf, Vf, Tf = (np.asfortranarray(x) for x in (Q0, V0, TAU))
    Tf.flags.writeable = False
    Q, V = rollout(uvms, Qf, Vf, Tf.tolist(), DT, np.int64(3))
    np.testing.assert_array_equal(Q, expected[0])
    np.testing.assert_array_equal(V, expected[1])


def test_a_nearly_unit_quaternion_is_normalized_like_the_batch_methods(uvms):
    Q0, V0, TAU = _starts(uvms, 2, seed=SEED + 5)
    Q0[:, 3:7] *= 1 + 1e-9
    Q, _ = rollout(uvms, Q0, V0, TAU, DT, 2)
    np.testing.assert_allclose(np.linalg.norm(Q[:, :, 3:7], axis=2), 1.0, atol=1e-15)


@pytest.mark.parametrize(("kwargs", "error", "message"), [
    ({"Q0": np.zeros((2, 3))}, StateError, r"Q0 must have shape \(N, 11\)"),
    ({"V0": np.zeros((3, 10))}, StateError, "Q0 has 2 rows but V0 has 3"),
    ({"TAU": np.zeros((2, 9))}, StateError, r"TAU must have shape \(N, 10\)"),
    ({"TAU": np.full((2, 10), np.nan)}, StateError, "TAU has non-finite entries in rows"),
    ({"Q0": "abc"}, StateError, "Q0"),
    ({"dt": 0.0}, SimulationError, "dt must be finite and > 0"),
    ({"dt": float("nan")}, SimulationError, "dt must be finite and > 0"),
    ({"dt": "0.1"}, SimulationError, "dt must be finite and > 0"),
    ({"dt": True}, SimulationError, "dt must be finite and > 0"),
    ({"n_steps": 0}, SimulationError, "n_steps must be an integer >= 1, got 0"),
    ({"n_steps": 2.5}, SimulationError, "n_steps must be an integer >= 1, got 2.5"),
    ({"n_steps": True}, SimulationError, "n_steps must be an integer"),
    ({"threads": 0}, StateError, "threads must be None or an integer from 1"),
    ({"threads": 10_000}, StateError, "threads must be None or an integer from 1"),
    ({"threads": 1.5}, StateError, "threads must be None or an integer"),
])
def test_bad_inputs_are_refused_with_one_line(uvms, kwargs, error, message):
    Q0, V0, TAU = _starts(uvms, 2, seed=SEED + 6)
    args = {"Q0": Q0, "V0": V0, "TAU": TAU, "dt": DT, "n_steps": 3, "threads": None, **kwargs}
    with pytest.raises(error, match=message) as info:
        rollout(uvms, **args)
    assert "\n" not in str(info.value)


def test_a_non_unit_quaternion_is_refused(uvms):
    Q0, V0, TAU = _starts(uvms, 3, seed=SEED + 7)
    Q0[1, 3:7] *= 2.0
    with pytest.raises(StateError, match=r"Q0\[:, 3:7\] .* rows \[1\]"):
        rollout(uvms, Q0, V0, TAU, DT, 2)


def test_too_many_states_are_refused_before_running(uvms, monkeypatch):
    monkeypatch.setenv("UVMS_MAX_SAMPLES", "100")
    Q0, V0, TAU = _starts(uvms, 10, seed=SEED + 8)
    with pytest.raises(SimulationError, match="a rollout of 10 runs x 11 states"):
        rollout(uvms, Q0, V0, TAU, DT, 10)


def test_a_diverging_row_names_the_row_and_the_step(uvms):
    Q0, V0, TAU = _starts(uvms, 3, seed=SEED + 9)
    TAU[2, 6] = 1e9  # joint 1 spins up past max_speed within a step
    for threads in sorted({1, min(2, max_threads())}):
        with pytest.raises(SimulationError, match=r"rollout row 2 failed in step 1 .*diverged"
                           ) as info:
            rollout(uvms, Q0, V0, TAU, DT, 4, threads=threads)
        assert "\n" not in str(info.value)
        assert info.value.time == DT


def test_the_lowest_diverging_row_is_reported_whatever_the_threads(uvms):
    Q0, V0, TAU = _starts(uvms, 6, seed=SEED + 11)
    TAU[[1, 4], 6] = 1e9  # rows 1 and 4 diverge in their first step; 4 in another block
    for threads in sorted({1, min(2, max_threads())}):
        with pytest.raises(SimulationError, match=r"rollout row 1 failed in step 1 "):
            rollout(uvms, Q0, V0, TAU, DT, 3, threads=threads)


def test_rollouts_from_threads_equal_the_serial_ones(uvms):
    # 4 Python threads share one UVMS, each running rollouts on its own starts
    starts = [_starts(uvms, 3, seed=SEED + 10 + k) for k in range(4)]
    serial = [rollout(uvms, *s, DT, 5, threads=1) for s in starts]
    barrier = threading.Barrier(4)
    results: list = [None] * 4
    errors: list[BaseException] = []

    def work(k: int) -> None:
        barrier.wait()
        try:
            results[k] = [rollout(uvms, *starts[k], DT, 5, threads=min(2, max_threads()))
                          for _ in range(5)]
        except BaseException as exc:  # noqa: BLE001 - reported below
            errors.append(exc)

    threads = [threading.Thread(target=work, args=(k,)) for k in range(4)]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join()
    assert not errors, errors[0]
    for k in range(4):
        for Q, V in results[k]:
            np.testing.assert_array_equal(Q, serial[k][0])
            np.testing.assert_array_equal(V, serial[k][1])
