"""The hot path: one compiled core per model, fluid and options.

:class:`FastDynamics` holds, for one model, fluid and options, the compiled
``Core`` of :mod:`uvms_pin.native` (Featherstone's recursions with the fluid
inside: ABA for the forward dynamics, RNEA for the inverse dynamics and the
per-term forces, CRBA for the mass matrix, the hybrid algorithm for the
prescribed-joint dynamics, RKMK4 runs and batches), built from the per-joint
constants packed by :mod:`uvms_pin.native.packing`.

One binding call per evaluation: the core checks its arguments itself (exactly
a C-contiguous, aligned float64 ``numpy.ndarray`` of the right shape; see
:mod:`uvms_pin.native`) and returns a status; an argument it cannot read
(:data:`~uvms_pin.native.BAD_ARRAY`) or a state it refuses
(:data:`~uvms_pin.native.BAD_STATE`: not finite, or a quaternion not unit to
1e-12) makes the ``*_unguarded`` methods return None, and the API
(:class:`uvms_pin.UVMS`) then converts and checks its inputs properly and calls
again. Results that overflow raise :class:`~uvms_pin.errors.StateError` naming
the largest input.

Threads: the core keeps a pool of workspaces (one Pinocchio ``Data`` each) and
every call takes one for its duration, so one :class:`FastDynamics` can be called
from any number of threads at once; calls release the GIL. Batches and rollouts
split their rows over C++ threads (``threads``; default: the machine's cores).
"""

from __future__ import annotations

import functools
from collections.abc import Callable
from dataclasses import replace
from typing import Any

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from hydrodynamics import Fluid
from uvms_pin._finite import too_large_message
from uvms_pin._threads import max_threads
from uvms_pin.dynamics.body_arrays import BodyArrays
from uvms_pin.dynamics.options import HydroOptions
from uvms_pin.errors import HydroModelError, StateError, URDFStructureError, UVMSError
from uvms_pin.native import (
    BAD_ARRAY,
    BAD_STATE,
    LIMIT_IGNORE,
    NOT_FINITE,
    NOT_POSITIVE_DEFINITE,
    OK,
    STAGE_ROTATION,
    NativeCore,
    Term,
)
from uvms_pin.native.packing import pack_fluid

__all__ = ["FastDynamics", "NOT_FINITE_MESSAGE"]

FloatArray = NDArray[np.float64]

NOT_FINITE_MESSAGE = "model values too large for finite dynamics"
"""Start of the load-time error for a model whose sample evaluation overflows."""


def _refused_when_unpassable(method: Callable[..., Any]) -> Callable[..., Any]:
    """A core call whose argument nanobind cannot pass is refused: None.

    The core takes any object for an array (one it cannot read is ``BAD_ARRAY``), but
    nanobind raises TypeError before the core runs for a scalar argument it cannot
    convert (a string for ``h``); the caller then converts the arguments with the API's
    checks, which name the argument (:class:`~uvms_pin.errors.StateError`).
    """
    @functools.wraps(method)
    def call(*args: Any, **kwargs: Any) -> Any:
        try:
            return method(*args, **kwargs)
        except TypeError:
            return None

    return call

class FastDynamics:
    """The compiled core of one model, fluid and options, and its Python boundary.

    Safe to share between threads (the core's workspaces are taken per call).

    Attributes:
        model: The Pinocchio model (the core holds a copy rebuilt from its arrays).
        core: The compiled ``Core``.
    """

    def __init__(self, model: pin.Model, bodies: BodyArrays, fluid: Fluid, hydro: HydroOptions):
        self.model = model
        self.constants = pack_fluid(model, bodies, fluid, hydro)
        self.core = NativeCore(model, self.constants)
        self._nq, self._nv = model.nq, model.nv
        self._zeros = np.zeros(model.nv)
        self._empty = self._zeros[:0]  # the limits' arrays, unread when they are ignored
        self._refuse_overflow(bodies)

    def _refuse_overflow(self, bodies: BodyArrays) -> None:
        """Refuse model values whose products overflow, with a one-line error.

        The core with every term off (the rigid recursions alone), then the core itself,
        at a sample state: an evaluation that is not finite means model values whose
        products overflow (a mass of 1e308, a joint origin of 1e300):
        :class:`URDFStructureError` for the rigid part, :class:`HydroModelError` for
        the hydrodynamic one, both starting with :data:`NOT_FINITE_MESSAGE`. (That the
        core's rigid recursions equal Pinocchio's is a test,
        ``tests/native/test_core.py``, not a load-time check.)
        """
        q, v, a = sample_state(self.model)
        nv = self._nv
        rigid_core = NativeCore(self.model, replace(
            self.constants, added_mass=False, drag=False, buoyancy=False, gravity=False))
        tau, M = np.empty(nv), np.empty((nv, nv))
        status = rigid_core.inverse(q, v, a, tau), rigid_core.mass_matrix(q, M, True, False)
        if NOT_FINITE in status:
            raise URDFStructureError(f"{NOT_FINITE_MESSAGE}: {_largest_rigid_value(self.model)[1]}"
                                     " (the rigid-body dynamics at a sample state overflow)")
        Q = np.empty((len(Term), nv))
        terms = self.core.terms(q, v, a, tau, Q)
        mass = self.core.mass_matrix(q, M, True, True)
        if NOT_FINITE in (terms, mass):
            # gravity and buoyancy, drag and added mass: name the largest value of either
            rigid_v, hydro_v = _largest_rigid_value(self.model), _largest_hydro_value(
                self.model, bodies)
            error = URDFStructureError if rigid_v[0] >= hydro_v[0] else HydroModelError
            raise error(f"{NOT_FINITE_MESSAGE}: {max(rigid_v, hydro_v)[1]} (the dynamics with "
                        "the fluid at a sample state overflow)")

    # --------------------------------------------------------------- one state
    @staticmethod
    def _result(status: int, out: object, **inputs: object) -> object:
        """``out`` for OK; None for a refused argument or state; raise otherwise."""
        if status == OK:
            return out
        if status in (BAD_ARRAY, BAD_STATE):
            return None
        if status == NOT_FINITE:
            raise StateError(too_large_message(**inputs))  # type: ignore[arg-type]
        if status == NOT_POSITIVE_DEFINITE:
            raise UVMSError("the mass matrix is not positive-definite at this state")
        raise UVMSError(f"internal: compiled core status {status}")  # pragma: no cover

    @_refused_when_unpassable
    def forward_unguarded(self, q: FloatArray, v: FloatArray, tau: FloatArray
                          ) -> FloatArray | None:
        """``a = M^-1 (tau - h)`` by ABA, or None when the core refuses an argument."""
        a = np.empty(self._nv)
        status = self.core.forward(q, v, tau, a)
        if status == OK:  # the hot path: one check before the general handling
            return a
        return self._result(status, a, q=q, v=v, tau=tau)  # type: ignore

    @_refused_when_unpassable
    def inverse_unguarded(self, q: FloatArray, v: FloatArray, a: FloatArray
                          ) -> FloatArray | None:
        """``tau = M a + h`` by RNEA, or None when the core refuses an argument."""
        tau = np.empty(self._nv)
        status = self.core.inverse(q, v, a, tau)
        if status == OK:
            return tau
        return self._result(status, tau, q=q, v=v, a=a)  # type: ignore

    @_refused_when_unpassable
    def mass_matrix_unguarded(self, q: FloatArray, rigid: bool = True, added: bool = True
                              ) -> FloatArray | None:
        """``M`` by CRBA (its rigid and/or added part), or None when refused."""
        M = np.empty((self._nv, self._nv))
        return self._result(self.core.mass_matrix(q, M, rigid, added), M, q=q)  # type: ignore

    @_refused_when_unpassable
    def bias_unguarded(self, q: FloatArray, v: FloatArray) -> FloatArray | None:
        """``h(q, v)`` by RNEA at zero acceleration, or None when refused."""
        h = np.empty(self._nv)
        status = self.core.bias(q, v, h)
        if status == OK:
            return h
        return self._result(status, h, q=q, v=v)  # type: ignore

    @_refused_when_unpassable
    def terms_unguarded(self, q: FloatArray, v: FloatArray, a: FloatArray
                        ) -> tuple[FloatArray, FloatArray] | None:
        """``(tau, Q5)``: RNEA and the per-term forces at (q, v, a), or None when refused.

        ``Q5`` (5, nv): added mass (the whole force at acceleration ``a``), drag,
        buoyancy, gravity (applied sign), and the rigid ``M_RB a + C_RB v``.
        """
        tau = np.empty(self._nv)
        Q = np.empty((len(Term), self._nv))
        return self._result(self.core.terms(q, v, a, tau, Q), (tau, Q), q=q, v=v,  # type: ignore
                            a=a)

    @_refused_when_unpassable
    def hybrid_unguarded(self, q: FloatArray, v: FloatArray, a_joints: FloatArray,
                         thrust: FloatArray) -> tuple[FloatArray, FloatArray] | None:
        """``(a, tau)`` of the partial dynamics (hybrid ABA), or None when refused."""
        a = np.empty(self._nv)
        tau = np.empty(self._nv)
        status = self.core.hybrid(q, v, a_joints, thrust, a, tau)
        return self._result(status, (a, tau), q=q, v=v, joint_accelerations=a_joints,  # type: ignore
                            thrust=thrust)

    # -------------------------------------------------------------- derivatives
    @_refused_when_unpassable
    def forward_derivatives_unguarded(self, q: FloatArray, v: FloatArray, tau: FloatArray
                                      ) -> tuple[FloatArray, FloatArray, FloatArray] | None:
        """``(da_dq, da_dv, da_dtau)`` at (q, v, tau), or None when refused.

        The compiled ABA, the tangent recursion of the RNEA and ``M^-1`` (native/src/
        derivatives.hpp); da_dq in the tangent space of q.
        """
        nv = self._nv
        a = np.empty(nv)
        out = np.empty((nv, nv)), np.empty((nv, nv)), np.empty((nv, nv))
        status = self.core.forward_derivatives(q, v, tau, a, *out)
        if status == OK:
            return out
        return self._result(status, out, q=q, v=v, tau=tau)  # type: ignore

    @_refused_when_unpassable
    def inverse_derivatives_unguarded(self, q: FloatArray, v: FloatArray, a: FloatArray
                                      ) -> tuple[FloatArray, FloatArray] | None:
        """``(dtau_dq, dtau_dv)`` of the RNEA at (q, v, a), or None when refused."""
        nv = self._nv
        out = np.empty((nv, nv)), np.empty((nv, nv))
        status = self.core.inverse_derivatives(q, v, a, *out)
        if status == OK:
            return out
        return self._result(status, out, q=q, v=v, a=a)  # type: ignore

    @_refused_when_unpassable
    def terms_derivatives_unguarded(self, q: FloatArray, v: FloatArray, a: FloatArray
                                    ) -> tuple[FloatArray, FloatArray] | None:
        """``(dQ_dq, dQ_dv)``, each (4, nv, nv), of the applied per-term forces, or None.

        Rows of the first axis: added mass, drag, buoyancy, gravity (as ``terms_unguarded``).
        """
        nv = self._nv
        out = np.empty((4, nv, nv)), np.empty((4, nv, nv))
        return self._result(self.core.terms_derivatives(q, v, a, *out), out,  # type: ignore
                            q=q, v=v, a=a)

    @_refused_when_unpassable
    def step_derivatives_unguarded(self, q: FloatArray, v: FloatArray, tau: FloatArray,
                                   h: float, coefficients: FloatArray
                                   ) -> tuple[FloatArray, FloatArray, FloatArray] | int | None:
        """``(q_next, v_next, D)`` of one RKMK4 step of size h with tau held.

        ``D = [A | B]`` (2 nv, 3 nv) (native/src/step_derivatives.hpp; ``coefficients``
        the 64 of the Bernoulli series); None when refused, ``STAGE_ROTATION`` when a
        stage turns the vehicle by 2 rad or more (the caller raises with the angle).
        """
        nv = self._nv
        out = np.empty(q.shape[0]), np.empty(nv), np.empty((2 * nv, 3 * nv))
        status = self.core.step_derivatives(q, v, tau, h, coefficients, *out)
        if status == STAGE_ROTATION:
            return status
        return self._result(status, out, q=q, v=v, tau=tau)  # type: ignore

    # ------------------------------------------------------------------ batches
    def _check_batch(self, Q: FloatArray, *rows: FloatArray) -> None:
        for k, x in enumerate((Q, *rows)):
            if not (type(x) is np.ndarray and x.dtype == np.float64 and x.flags.c_contiguous):
                raise UVMSError(f"internal: batch array {k} handed to compiled code must be "
                                "a C-contiguous float64 array")
        if Q.ndim != 2 or Q.shape[1] != self._nq or any(
                x.shape != (Q.shape[0], self._nv) for x in rows):
            raise UVMSError(f"internal: batch arrays of shapes {Q.shape}, "
                            f"{[x.shape for x in rows]} for nq, nv = {self._nq}, {self._nv}")

    def _vector_batch(self, Q: FloatArray, V: FloatArray, X: FloatArray, inverse: bool,
                      threads: int | None) -> tuple[FloatArray, NDArray[np.int64]]:
        self._check_batch(Q, V, X)
        out = np.empty_like(V)
        status = np.zeros(Q.shape[0], dtype=np.int64)
        code = self.core.forward_batch(Q, V, X, out, status, threads or max_threads(),
                                       inverse)
        if code != OK:
            raise UVMSError("internal: the compiled batch refused its arrays")
        return out, status

    def forward_batch(self, Q: FloatArray, V: FloatArray, TAU: FloatArray,
                      threads: int | None = None) -> tuple[FloatArray, NDArray[np.int64]]:
        """(A, status) for the rows of checked, contiguous Q, V, TAU."""
        return self._vector_batch(Q, V, TAU, False, threads)

    def inverse_batch(self, Q: FloatArray, V: FloatArray, A: FloatArray,
                      threads: int | None = None) -> tuple[FloatArray, NDArray[np.int64]]:
        """(TAU, status) for the rows of checked, contiguous Q, V, A."""
        return self._vector_batch(Q, V, A, True, threads)

    def terms_batch(self, Q: FloatArray, V: FloatArray, threads: int | None = None
                    ) -> tuple[FloatArray, FloatArray, NDArray[np.int64]]:
        """(M, H, status) for the rows of checked, contiguous Q, V."""
        self._check_batch(Q, V)
        nv = V.shape[1]
        M = np.empty((Q.shape[0], nv, nv))
        H = np.empty_like(V)
        status = np.zeros(Q.shape[0], dtype=np.int64)
        code = self.core.terms_batch(Q, V, M, H, status, threads or max_threads())
        if code != OK:
            raise UVMSError("internal: the compiled batch refused its arrays")
        return M, H, status

    # -------------------------------------------------------------- simulation
    def rk4_run(
        self,
        q: FloatArray,
        v: FloatArray,
        step0: int,
        h: float,
        n_steps: int,
        tau: FloatArray,
        thrust: FloatArray,
        times: FloatArray,
        points: FloatArray,
        max_speed: float,
        *,
        lower: FloatArray | None = None,
        upper: FloatArray | None = None,
        events: NDArray[np.int8] | None = None,
        limit_mode: int = LIMIT_IGNORE,
    ) -> tuple[int, int]:
        """``n_steps`` compiled RKMK4 steps in place (``stepper.hpp``).

        Free dynamics under the constant generalized force ``tau`` when ``times`` is
        empty; otherwise the joints follow the quintic waypoints ``(times, points)``
        (one row per time) or the piecewise cubic ``(breaks, rows)`` (4 rows per
        interval) and the vehicle the hybrid dynamics under the constant ``thrust``.

        Joint limits (free dynamics only): ``lower``, ``upper`` (nv - 6,) [rad or m]
        with +-inf where a joint has none, ``events`` an int8 (n_steps, nv - 6) array
        the loop writes (+1 / -1: the step ended beyond the upper / lower limit),
        ``limit_mode`` one of ``LIMIT_IGNORE``, ``LIMIT_STOP`` (the inelastic stop of
        :func:`uvms_pin.sim.joint_limits.stop_at_limits` after each step),
        ``LIMIT_ERROR`` (stop with status ``JOINT_LIMIT``, (q, v) at that step's end).

        Returns:
            ``(status, steps_done)``; ``status`` is ``OK`` or the code of the
            failure in the step after ``steps_done`` ((q, v) left at the last good
            step).
        """
        none = self._empty
        status, done = self.core.rk4_run(
            q, v, int(step0), float(h), int(n_steps), tau, thrust, times, points,
            float(max_speed), none if lower is None else lower, none if upper is None else upper,
            none if events is None else events, int(limit_mode))
        if status == BAD_ARRAY:
            raise UVMSError(f"internal: arrays handed to the compiled stepper: q {q.shape}, "
                            f"v {v.shape}, tau {tau.shape}, thrust {thrust.shape}, motion "
                            f"{times.shape}, {points.shape} (C-contiguous float64 required)")
        return int(status), int(done)

    def rk4_record(
        self,
        q: FloatArray,
        v: FloatArray,
        step0: int,
        h: float,
        n_steps: int,
        tau: FloatArray,
        thrust: FloatArray,
        times: FloatArray,
        points: FloatArray,
        max_speed: float,
        *,
        every: int,
        last: int,
        lower: FloatArray | None = None,
        upper: FloatArray | None = None,
        events: NDArray[np.int8] | None = None,
        limit_mode: int = LIMIT_IGNORE,
        out: tuple[FloatArray, FloatArray, FloatArray] | None = None,
    ) -> tuple[int, int, FloatArray, FloatArray, FloatArray, NDArray[np.int8]]:
        """:meth:`rk4_run`'s steps, keeping the states of the sample instants.

        The state after each step ending at step index ``k`` (counted from 0 at t = 0)
        with ``k % every == 0`` or ``k == last`` is kept, with the acceleration there
        when the next step runs in this call (its first RKMK4 stage evaluates it:
        the same compiled call as ``forward_dynamics`` or the hybrid algorithm at
        that state); ``native/src/record.hpp``. The limits' arguments are
        :meth:`rk4_run`'s; ``out``: C-contiguous ``(Q, V, A)`` rows to write the kept
        states into (as many as the call keeps; default: new arrays).

        Returns:
            ``(status, steps_done, Q, V, A, known)``: status and steps as
            :meth:`rk4_run`; the kept states Q (R, nq), V (R, nv) in step order, A (R,
            nv) their accelerations where the int8 ``known`` (R,) is 1 (elsewhere
            unset).
        """
        if out is None:
            cap = n_steps // every + 2
            Qs, Vs, As = np.empty((cap, self._nq)), np.empty((cap, self._nv)), np.empty(
                (cap, self._nv))
        else:
            Qs, Vs, As = out
            cap = Qs.shape[0]
        known = np.zeros(cap, dtype=np.int8)
        none = self._empty
        status, done, rows = self.core.rk4_record(
            q, v, int(step0), float(h), int(n_steps), tau, thrust, times, points,
            float(max_speed), none if lower is None else lower,
            none if upper is None else upper, none if events is None else events,
            int(limit_mode), int(every), int(last), Qs, Vs, As, known)
        if status == BAD_ARRAY:
            raise UVMSError(f"internal: arrays handed to the compiled recording stepper: q "
                            f"{q.shape}, v {v.shape}, tau {tau.shape}, thrust {thrust.shape}, "
                            f"motion {times.shape}, {points.shape}, every {every}")
        return int(status), int(done), Qs[:rows], Vs[:rows], As[:rows], known[:rows]

    def record_batch(self, T: FloatArray, Q: FloatArray, V: FloatArray, known: NDArray[np.int8],
                     TAU: FloatArray, times: FloatArray, points: FloatArray,
                     out: tuple[FloatArray, FloatArray, FloatArray, FloatArray, FloatArray],
                     threads: int = 1) -> NDArray[np.int64]:
        """The sample quantities of N checked, contiguous states (``native/src/record.hpp``).

        Args:
            T: Times (N,) [s] (the motion's instants).
            Q: Configurations (N, nq), consistent with the motion at T when there is one.
            V: Velocities (N, nv) [m/s, rad/s].
            known: int8 (N,): 1 where ``out[0]`` already holds the acceleration.
            TAU: Applied generalized forces (N, nv) [N, N m]; with a motion, the
                thrust in the first 6 columns (the rest unused).
            times: The prescribed motion's times (as :meth:`rk4_run`; empty: free
                dynamics).
            points: Its waypoints or cubic coefficients (as :meth:`rk4_run`).
            out: C-contiguous outputs ``(A, TAU, F, KE, PE)``: accelerations (N, nv)
                (read where known), applied forces (N, nv: with a motion the thrust then
                the joint torques that realize it), the per-term forces F (N, 4, nv:
                added mass, drag, buoyancy, gravity, applied sign), kinetic and
                potential energies (N,) [J].
            threads: C++ threads over the rows.

        Returns:
            The status of each row.
        """
        status = np.zeros(T.shape[0], dtype=np.int64)
        code = self.core.record_batch(T, Q, V, out[0], known, TAU, times, points, *out[1:],
                                      status, int(threads))
        if code != OK:
            raise UVMSError("internal: the compiled recording batch refused its arrays: "
                            f"T {T.shape}, Q {Q.shape}, V {V.shape}, TAU {TAU.shape}, motion "
                            f"{times.shape}, {points.shape}, outputs {[x.shape for x in out]}")
        return status

    def rollout(self, Q0: FloatArray, V0: FloatArray, TAU: FloatArray, h: float, n_steps: int,
                max_speed: float, threads: int | None = None
                ) -> tuple[FloatArray, FloatArray, NDArray[np.int64], NDArray[np.int64]]:
        """B RKMK4 runs under constant generalized forces, every step recorded.

        Returns:
            ``(Q, V, status, done)``: (B, n_steps + 1, nq), (B, n_steps + 1, nv), and per
            run its status and the steps done (rows after a failure are unset).
        """
        self._check_batch(Q0, V0, TAU)
        B = Q0.shape[0]
        Q = np.empty((B, n_steps + 1, self._nq))
        V = np.empty((B, n_steps + 1, self._nv))
        status = np.zeros(B, dtype=np.int64)
        done = np.zeros(B, dtype=np.int64)
        code = self.core.rollout(Q0, V0, TAU, float(h), int(n_steps), float(max_speed), Q, V,
                                 status, done, threads or max_threads())
        if code != OK:
            raise UVMSError("internal: the compiled rollout refused its arrays")
        return Q, V, status, done


def sample_state(model: pin.Model) -> tuple[FloatArray, FloatArray, FloatArray]:
    """The sample state ``(q, v, a)`` of the load-time overflow check (and its test)."""
    q = pin.neutral(model)
    q[:3] = (0.3, -0.2, 0.1)
    q[3:7] = (0.2, -0.1, 0.3, 0.9) / np.linalg.norm((0.2, -0.1, 0.3, 0.9))
    q[7:] = 0.3
    return q, np.linspace(-0.5, 0.7, model.nv), np.linspace(0.9, -0.4, model.nv)


def _largest_rigid_value(model: pin.Model) -> tuple[float, str]:
    """The largest mass, inertia entry or joint-origin coordinate of ``model``, named."""
    best, text = -1.0, "no value"
    for j in range(1, model.njoints):
        name = model.names[j]
        inertia = model.inertias[j]
        for label, values in (("mass", [inertia.mass]), ("center of mass", inertia.lever),
                              ("inertia", np.asarray(inertia.inertia).ravel()),
                              ("joint origin", model.jointPlacements[j].translation)):
            m = float(np.max(np.abs(values)))
            if m > best:
                best, text = m, f"joint {name!r} has {label} of magnitude {m:.3g}"
    return best, text


def _largest_hydro_value(model: pin.Model, bodies: BodyArrays) -> tuple[float, str]:
    """The largest volume, added-mass entry or center of buoyancy of ``bodies``, named."""
    best, text = -1.0, "no value"
    for i in range(bodies.n):
        for label, values in (("volume", [bodies.volume[i]]),
                              ("added mass", bodies.added_mass_L[i]),
                              ("center of buoyancy", bodies.cob_L[i])):
            m = float(np.max(np.abs(values)))
            if m > best:
                link = model.frames[bodies.frame_ids[i]].name
                best, text = m, f"link {link!r} has {label} of magnitude {m:.3g}"
    return best, text
