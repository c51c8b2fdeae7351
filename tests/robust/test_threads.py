"""One UVMS (and one KaneUVMS) shared by 4 threads gives the serial results, bit for bit.

Issue 12, "Thread safety": before the fix ``FastDynamics`` had one workspace and one
native core (``pinocchio::Data``) and ``UVMS`` one Pinocchio data, so 4 threads got
wrong results (forward_dynamics up to 1e6 off, mass matrices mixed), spurious "not
positive-definite" errors and refused batches. Each test runs 4 threads x 1,000
calls on random states (each thread in its own order) against the serial results;
the Kane path is pure Python and slow, so it runs 4 threads x 40 calls.
"""

from __future__ import annotations

import threading

import numpy as np
import pytest

from uvms_pin import UVMS
from uvms_pin.kane import KaneUVMS
from uvms_pin.sim import simulate

N_THREADS = 4
N_CALLS = 1000
SEED = 20261216


@pytest.fixture(scope="module")
def uvms():
    return UVMS.from_urdf()  # its own object: no thread has used it yet


def _states(system, n: int, seed: int = SEED):
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(n):
        q = system.neutral()
        q[:3] = rng.uniform(-2.0, 2.0, 3)
        quat = rng.normal(size=4)
        q[3:7] = quat / np.linalg.norm(quat)
        lo = np.maximum(system.joint_lower_limits, -np.pi)
        hi = np.minimum(system.joint_upper_limits, np.pi)
        q[7:] = rng.uniform(lo, hi)
        out.append((q, rng.normal(size=system.nv), 20.0 * rng.normal(size=system.nv)))
    return out


def _in_threads(work, n_threads: int = N_THREADS) -> list:
    """``work(k)`` in n threads started together; the results, or the first error raised."""
    barrier = threading.Barrier(n_threads)
    results: list = [None] * n_threads
    errors: list[BaseException] = []

    def run(k: int) -> None:
        barrier.wait()
        try:
            results[k] = work(k)
        except BaseException as exc:  # noqa: BLE001 - reported below
            errors.append(exc)

    threads = [threading.Thread(target=run, args=(k,)) for k in range(n_threads)]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join()
    if errors:
        raise errors[0]
    return results


def _flat(result) -> list[np.ndarray]:
    if isinstance(result, dict):
        return [np.asarray(result[key]) for key in sorted(result)]
    if isinstance(result, tuple):
        return [np.asarray(x) for x in result]
    return [np.asarray(result)]


def _compare_with_serial(call, states, n_threads: int = N_THREADS) -> None:
    serial = [_flat(call(*s)) for s in states]
    n = len(states)

    def work(k: int) -> list:
        order = [(i + k * n // n_threads) % n for i in range(n)]  # a different order each
        return [(i, call(*states[i])) for i in order]

    wrong = 0
    for result in _in_threads(work, n_threads):
        for i, out in result:
            for x, y in zip(_flat(out), serial[i]):
                wrong += not np.array_equal(x, y)
    assert wrong == 0, f"{wrong} of {n_threads * n} threaded results differ from the serial ones"


CALLS = {
    "forward_dynamics": lambda u: u.forward_dynamics,
    "inverse_dynamics": lambda u: u.inverse_dynamics,
    "mass_matrix": lambda u: lambda q, v, x: u.mass_matrix(q),
    "nonlinear_effects": lambda u: lambda q, v, x: u.nonlinear_effects(q, v),
    "hydro_generalized_forces": lambda u: u.hydro_generalized_forces,
    "mass_matrix_and_bias": lambda u: lambda q, v, x: u.mass_matrix_and_bias(q, v),
    "prescribed_joint_dynamics": lambda u: lambda q, v, x: (
        lambda s: (s.a, s.tau))(u.prescribed_joint_dynamics(q, v, x[6:], x[:6])),
}


@pytest.mark.slow
@pytest.mark.parametrize("name", sorted(CALLS))
def test_single_calls_from_threads_equal_the_serial_ones(uvms, name):
    _compare_with_serial(CALLS[name](uvms), _states(uvms, N_CALLS))


@pytest.mark.slow
def test_pinocchio_data_paths_from_threads(uvms):
    # kinematics, the reference terms, wrenches, fext, energies use the Pinocchio data
    def call(q, v, a):
        kin = uvms.body_kinematics(q, v)
        M, h, forces = uvms.reference_terms(q, v, a)
        fext = [f.vector for f in uvms.joint_external_forces(q, v, a)]
        return (kin.p_WL, kin.J_L, uvms.potential_energy(q), uvms.kinetic_energy(q, v),
                uvms.rigid_mass_matrix(q), M, h, forces["total"],
                uvms.body_wrenches(q, v, a)["total"], *fext, uvms.integrate(q, 0.01 * v))

    _compare_with_serial(call, _states(uvms, 300))


def test_data_is_per_thread(uvms):
    ids = _in_threads(lambda k: id(uvms.data))
    assert len(set(ids)) == N_THREADS


@pytest.mark.slow
def test_batches_from_threads_equal_the_serial_ones(uvms):
    # 4 threads x 50 batches of 20 states (1,000 states each), all four batch methods
    states = _states(uvms, N_CALLS)
    Q = np.array([s[0] for s in states])
    V = np.array([s[1] for s in states])
    X = np.array([s[2] for s in states])
    batches = [(Q[k:k + 20], V[k:k + 20], X[k:k + 20]) for k in range(0, N_CALLS, 20)]

    def call(Qb, Vb, Xb):
        return (uvms.forward_dynamics_batch(Qb, Vb, Xb), uvms.inverse_dynamics_batch(Qb, Vb, Xb),
                uvms.mass_matrix_batch(Qb), uvms.nonlinear_effects_batch(Qb, Vb))

    _compare_with_serial(call, batches)


def test_compiled_simulations_from_threads_equal_the_serial_ones(uvms):
    states = _states(uvms, 8, seed=SEED + 1)

    def call(q, v, x):
        run = simulate(uvms, q, 0.1 * v, 0.05, thrust=x[:6], dt=0.005)
        return run.q, run.v

    _compare_with_serial(call, states)


@pytest.mark.slow
def test_kane_forward_dynamics_from_threads():
    # the Kane path is numpy only (no shared buffers); 40 calls per thread: it is slow
    kane = KaneUVMS.from_urdf()
    _compare_with_serial(kane.forward_dynamics, _states(kane, 40))


def test_concurrent_batches_from_threads():
    # four Python threads run threaded batches of the compiled core at once (each
    # batch splits over two C++ threads with workspaces from the core's pool)
    import threading

    uvms = UVMS.from_urdf()
    rng = np.random.default_rng(0)
    Q = np.tile(uvms.neutral(), (64, 1))
    V, TAU = rng.normal(size=(64, uvms.nv)), rng.normal(size=(64, uvms.nv))
    expected = uvms.forward_dynamics_batch(Q, V, TAU)
    wrong = []

    def work():
        for _ in range(30):
            wrong.append(not np.array_equal(uvms.forward_dynamics_batch(Q, V, TAU), expected))

    threads = [threading.Thread(target=work) for _ in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert len(wrong) == 120 and sum(wrong) == 0
