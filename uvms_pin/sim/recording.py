"""Recording a simulation as arrays: the sample quantities of many states at once.

A run hands the states of its sample instants to a :class:`SampleRecorder` in blocks
(``t``, ``q``, ``v`` and, where the compiled stepper evaluated it in the first stage
of the next step, the acceleration). One compiled call per block
(:meth:`uvms_pin.dynamics.fast.FastDynamics.record_batch`, ``native/src/record.hpp``)
computes for every state:

* ``a``: ``forward_dynamics(q, v, tau)`` (ABA), or with a prescribed joint motion the
  partial dynamics ``prescribed_joint_dynamics(q, v, qdd_joints(t), thrust)``;
* ``tau``: the applied generalized force; with a motion ``[thrust; the joint torques
  that realize it]``;
* the per-term forces of :meth:`uvms_pin.UVMS.hydro_generalized_forces` (added mass,
  drag, buoyancy, gravity and their total, applied-force sign) [N, N m];
* the kinetic energy ``1/2 v^T M v`` [J] (M with added mass, relative to W) and the
  potential energy ``sum_i g (m_i z_Gi - rho V_i z_Bi)`` [J] (eq. 40.9; the terms
  that are off left out), as :meth:`uvms_pin.UVMS.kinetic_energy` and
  :meth:`uvms_pin.UVMS.potential_energy`.

These equal the single calls of the per-sample record (``_Run.sample``), to
round-off (tests/sim/test_recording.py: 1e-12 relative, every field). A state the
compiled call refuses (a quaternion off unit by more than 1e-12, which the single
calls normalize) or whose quantities overflow goes through those single calls,
which compute it or raise their errors. The trajectory is stacked from the blocks,
so a failed run's partial trajectory holds every block recorded before the failure.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import Any

import numpy as np
from numpy.typing import NDArray

from uvms_pin.dynamics.options import TERMS
from uvms_pin.errors import StateError, UVMSError
from uvms_pin.native import OK
from uvms_pin.sim.trajectory import Trajectory
from uvms_pin.system import UVMS

__all__ = ["SampleRecorder", "SampleFallback", "single_sample"]

FloatArray = NDArray[np.float64]
SampleFallback = Callable[[float, FloatArray, FloatArray, FloatArray], Mapping[str, Any]]
"""``(t, q, v, tau) -> sample`` by the single calls (keys of :meth:`SampleRecorder.arrays`)."""

_FIELDS = ("t", "q", "v", "a", "tau", "kinetic_energy", "potential_energy")


def single_sample(uvms: UVMS, t: float, q: FloatArray, v: FloatArray, a: FloatArray,
                  tau: FloatArray) -> dict[str, Any]:
    """The sample at (t, q, v) by the single calls of ``uvms``, a and tau given.

    The per-term forces and both energies, under the keys of
    :meth:`SampleRecorder.arrays` (the forces as one mapping).
    """
    return {"t": t, "q": q, "v": v, "a": a, "tau": tau,
            "forces": uvms.hydro_generalized_forces(q, v, a),
            "kinetic_energy": uvms.kinetic_energy(q, v),
            "potential_energy": uvms.potential_energy(q)}


class SampleRecorder:
    """The samples of one run, computed block by block by the compiled core.

    The arrays are allocated once for ``capacity`` samples (grown if a run records
    more) and each block is written in place. Not shared between threads (one run
    owns it).

    Args:
        uvms: The system.
        fallback: The single-call record of one state, for the rows the compiled
            batch refuses (it computes them or raises the run's error).
        capacity: Samples to allocate for (the run's sample count when known).
        times, points: The prescribed joint motion as
            :meth:`~uvms_pin.dynamics.fast.FastDynamics.rk4_run` takes it; empty
            (default) for free dynamics.
        threads: C++ threads of each block (1: the run's own thread).
    """

    def __init__(self, uvms: UVMS, fallback: SampleFallback, capacity: int = 16,
                 times: FloatArray | None = None, points: FloatArray | None = None,
                 threads: int = 1):
        self.uvms = uvms
        self.fallback = fallback
        self.times = np.zeros(0) if times is None else times
        self.points = np.zeros((0, uvms.nv - 6)) if points is None else points
        self.threads = threads
        self._n = 0
        self._data = self._allocate(max(1, int(capacity)))

    def _allocate(self, n: int) -> dict[str, FloatArray]:
        nq, nv = self.uvms.nq, self.uvms.nv
        return {"t": np.empty(n), "q": np.empty((n, nq)), "v": np.empty((n, nv)),
                "a": np.empty((n, nv)), "tau": np.empty((n, nv)), "F": np.empty((n, 4, nv)),
                "total": np.empty((n, nv)), "kinetic_energy": np.empty(n),
                "potential_energy": np.empty(n)}

    def __len__(self) -> int:
        """Samples recorded."""
        return self._n

    def free_rows(self, n: int) -> tuple[FloatArray, FloatArray, FloatArray]:
        """Views ``(q, v, a)`` of the next n rows, for a compiled loop to write into.

        The loop writes the states (and accelerations) it keeps there; :meth:`add`
        them then.
        """
        self._reserve(self._n + n)
        stop = self._n + n
        return (self._data["q"][self._n:stop], self._data["v"][self._n:stop],
                self._data["a"][self._n:stop])

    def _reserve(self, rows: int) -> None:
        """Room for ``rows`` samples in all (the arrays grown, the samples kept)."""
        size = self._data["t"].shape[0]
        if rows > size:
            grown = self._allocate(max(rows, 2 * size))
            for key, x in self._data.items():
                grown[key][:self._n] = x[:self._n]
            self._data = grown

    def add(self, T: FloatArray, Q: FloatArray, V: FloatArray, TAU: FloatArray,
            A: FloatArray | None = None, known: NDArray[np.int8] | None = None) -> None:
        """Record N states: times T (N,) [s], Q (N, nq), V (N, nv) (C-contiguous float64).

        Args:
            T: Times [s].
            Q: Configurations, consistent with the motion at T when there is one.
            V: Velocities [m/s, rad/s].
            TAU: Applied generalized forces (N, nv) [N, N m], or one row (1, nv) for
                all; with a motion, the thrust in the first 6 columns.
            A: Accelerations already computed (N, nv), used where ``known`` is 1.
                Q, V and A may be the views of :meth:`free_rows`.
            known: int8 (N,); None: none known.

        Raises:
            StateError: for arrays of other shapes (naming the argument), and the
                fallback's errors (StateError, UVMSError) for a state whose quantities
                cannot be computed; the states before it stay recorded.
        """
        T, Q, V, TAU, A, known = self._checked(T, Q, V, TAU, A, known)
        n = T.shape[0]
        if n == 0:
            return
        start, stop = self._n, self._n + n
        self._reserve(stop)
        d = {key: x[start:stop] for key, x in self._data.items()}
        d["t"][:] = T
        for key, x in (("q", Q), ("v", V), ("a", A)):
            if x is not None and not np.may_share_memory(x, d[key]):  # not written in place
                d[key][:] = x
        if A is None or known is None:
            known = np.zeros(n, dtype=np.int8)
        status = self.uvms.core.record_batch(
            d["t"], d["q"], d["v"], known, TAU, self.times, self.points,
            (d["a"], d["tau"], d["F"], d["kinetic_energy"], d["potential_energy"]),
            self.threads)
        F = d["F"]
        np.add(F[:, 0], F[:, 1], out=d["total"])  # the order of hydro_generalized_forces
        d["total"] += F[:, 2]
        d["total"] += F[:, 3]
        bad = np.flatnonzero((status != OK) | ~np.isfinite(d["total"]).all(axis=1))
        for k in bad:  # in row order: the first failing state raises its error
            try:
                tau = TAU[k if TAU.shape[0] == n else 0].copy()
                sample = self.fallback(float(T[k]), d["q"][k].copy(), d["v"][k].copy(), tau)
            except BaseException:
                self._n = start + int(k)  # the samples before it stay recorded
                raise
            for key in _FIELDS:
                d[key][k] = sample[key]
            for j, term in enumerate(TERMS):
                F[k, j] = sample["forces"][term]
            d["total"][k] = sample["forces"]["total"]
        self._n = stop

    def _checked(self, T: Any, Q: Any, V: Any, TAU: Any, A: Any, known: Any) -> tuple[Any, ...]:
        """The arguments of :meth:`add` as contiguous arrays of their shapes, or StateError."""
        T = np.ascontiguousarray(T, dtype=np.float64)
        if T.ndim != 1:
            raise StateError(f"T must have shape (N,), got {T.shape}")
        n, nq, nv = T.shape[0], self.uvms.nq, self.uvms.nv
        out = [T]
        for name, x, shapes in (("Q", Q, [(n, nq)]), ("V", V, [(n, nv)]),
                                ("TAU", TAU, [(n, nv), (1, nv)]), ("A", A, [(n, nv)])):
            if x is None and name == "A":
                out.append(None)
                continue
            x = np.ascontiguousarray(x, dtype=np.float64)
            if x.shape not in shapes:
                raise StateError(f"{name} must have shape {' or '.join(map(str, shapes))} "
                                 f"for N = {n} states, got {x.shape}")
            out.append(x)
        if known is not None:
            known = np.ascontiguousarray(known, dtype=np.int8)
            if known.shape != (n,):
                raise StateError(f"known must have shape ({n},), got {known.shape}")
        return (*out, known)

    def arrays(self) -> dict[str, FloatArray]:
        """The samples so far: t, q, v, a, tau, energies and one entry per term (views)."""
        if not self._n:
            raise UVMSError("internal: no samples recorded")
        n = self._n
        out = {key: self._data[key][:n] for key in (*_FIELDS, "total")}
        out.update({term: self._data["F"][:n, j] for j, term in enumerate(TERMS)})
        return out

    def trajectory(self, meta: dict[str, Any]) -> Trajectory:
        """The samples so far as a :class:`Trajectory` with metadata ``meta``."""
        data = self.arrays()
        return Trajectory(
            t=data["t"], q=data["q"], v=data["v"], a=data["a"], tau=data["tau"],
            forces={term: data[term] for term in (*TERMS, "total")},
            kinetic_energy=data["kinetic_energy"], potential_energy=data["potential_energy"],
            meta=meta,
        )
