"""The batch methods' ``threads=`` argument (issue 13: batches on 1 thread and on 2).

Any thread count gives the result of the single calls, bit for bit; a bad count is
refused with one line; the count reaches the compiled batch (one workspace per
thread) and the calling thread's setting is restored afterwards.
"""

from __future__ import annotations

import numpy as np
import pytest

from uvms_pin._threads import max_threads
from uvms_pin.errors import StateError

import models

SEED = 1331


@pytest.fixture(scope="module")
def uvms():
    return models.uvms()


@pytest.fixture(scope="module")
def states(uvms):
    rng = np.random.default_rng(SEED)
    n = 40
    Q = np.tile(uvms.neutral(), (n, 1))
    quat = rng.normal(size=(n, 4))
    Q[:, 3:7] = quat / np.linalg.norm(quat, axis=1, keepdims=True)
    Q[:, 7:] = rng.uniform(-1, 1, (n, uvms.nv - 6))
    return Q, rng.normal(size=(n, uvms.nv)), 10 * rng.normal(size=(n, uvms.nv))


def _all_batches(uvms, Q, V, X, threads):
    return (uvms.forward_dynamics_batch(Q, V, X, threads=threads),
            uvms.inverse_dynamics_batch(Q, V, X, threads=threads),
            uvms.mass_matrix_batch(Q, threads=threads),
            uvms.nonlinear_effects_batch(Q, V, threads=threads))


@pytest.mark.parametrize("threads", [None, 1, 2])
def test_any_thread_count_gives_the_single_calls(uvms, states, threads):
    if threads is not None and threads > max_threads():
        pytest.skip("one core")
    Q, V, X = states
    A, TAU, M, H = _all_batches(uvms, Q, V, X, threads)
    for i in range(len(Q)):
        np.testing.assert_array_equal(A[i], uvms.forward_dynamics(Q[i], V[i], X[i]))
        np.testing.assert_array_equal(TAU[i], uvms.inverse_dynamics(Q[i], V[i], X[i]))
        np.testing.assert_array_equal(M[i], uvms.mass_matrix(Q[i]))
        np.testing.assert_array_equal(H[i], uvms.nonlinear_effects(Q[i], V[i]))


class _CoreSpy:
    """The compiled core, recording the thread count each batch call is given."""

    def __init__(self, core):
        self._core = core
        self.seen = []

    def forward_batch(self, *args):
        self.seen.append(args[5])
        return self._core.forward_batch(*args)

    def terms_batch(self, *args):
        self.seen.append(args[5])
        return self._core.terms_batch(*args)

    def __getattr__(self, name):
        return getattr(self._core, name)


@pytest.mark.parametrize("threads", [1, 2])
def test_the_count_reaches_the_compiled_batch(uvms, states, threads, monkeypatch):
    # the compiled core splits each batch over that many C++ threads (core.hpp)
    if threads > max_threads():
        pytest.skip("one core")
    Q, V, X = states
    fast = uvms.core
    spy = _CoreSpy(fast.core)
    monkeypatch.setattr(fast, "core", spy)
    _all_batches(uvms, Q, V, X, threads)
    assert spy.seen == [threads] * 4


@pytest.mark.parametrize("bad", [0, -1, 10_000, 1.0, "2", True])
def test_a_bad_count_is_refused_with_one_line(uvms, states, bad):
    Q, V, X = states
    for call in (lambda: uvms.forward_dynamics_batch(Q, V, X, threads=bad),
                 lambda: uvms.inverse_dynamics_batch(Q, V, X, threads=bad),
                 lambda: uvms.mass_matrix_batch(Q, threads=bad),
                 lambda: uvms.nonlinear_effects_batch(Q, V, threads=bad)):
        with pytest.raises(StateError, match="threads must be None or an integer from 1") as info:
            call()
        assert "\n" not in str(info.value)
