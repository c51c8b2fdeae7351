"""The hot path: the compiled core (Pinocchio) plus the environment kernel.

:class:`FastDynamics` holds, for one model, fluid and options, a native core
(:class:`uvms_pin.native.NativeCore`: ``pinocchio::Model`` + ``Data``), the packed
constants of the kernel and a workspace, and calls the compiled functions of
:mod:`uvms_pin.dynamics.compiled`: one call per dynamics evaluation, with
Pinocchio's ``crba`` + ``nonLinearEffects`` (or the Jacobians + ``rnea``), the
hydrodynamic kernel and Pinocchio's sparse Cholesky all inside it. The mass
matrix with added mass keeps the sparsity of the rigid one (``J_i`` vanishes
outside the support of body i), which is what lets the sparse Cholesky factor it.

Threads: a native core (its ``pinocchio::Data``) and a workspace are written by
every call, so each Python thread gets its own :class:`ThreadWorkspace`, made
lazily on its first call and kept in a ``threading.local`` (about 50 ns to look
up). The compiled functions release the GIL (``nogil``), so calls from several
threads run in parallel. A batch splits its rows over numba's threads, each with
one core and one workspace; those cores also belong to the calling Python thread,
so two concurrent batches never share one. The packed model constants are only
read. numba's default ``workqueue`` threading layer cannot run two parallel
kernels at once (it aborts the process), so with that layer concurrent batches
take turns on one lock; the ``omp`` and ``tbb`` layers run them concurrently.

Every array handed to compiled code must be C-contiguous, aligned float64 of the
right length (the compiled code reads it through its data pointer); the public
methods here check that (:func:`_check_arrays`) and raise
``UVMSError("internal: ...")`` otherwise: the API converts its inputs before.
"""

from __future__ import annotations

import threading
from collections.abc import Callable

import numba
import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from hydrodynamics import Fluid
from hydrodynamics.line_drag import SegmentSet
from hydrodynamics.spatial import cross
from uvms_pin._finite import too_large_message
from uvms_pin.dynamics import compiled
from uvms_pin.dynamics.body_arrays import BodyArrays
from uvms_pin.dynamics.kernel import pack_constants
from uvms_pin.dynamics.options import HydroOptions
from uvms_pin.errors import HydroModelError, StateError, URDFStructureError, UVMSError
from uvms_pin.native import NativeCore

__all__ = ["FastDynamics", "ThreadWorkspace", "NOT_FINITE_MESSAGE"]

FloatArray = NDArray[np.float64]

NOT_FINITE_MESSAGE = "model values too large for finite dynamics"
"""Start of the load-time error for a model whose sample evaluation overflows."""

_ndarray = np.ndarray
_float64 = np.dtype(np.float64)
_WORKQUEUE_LOCK = threading.Lock()  # numba's workqueue layer: one parallel launch at a time


def _check_arrays(**arrays: object) -> None:
    """Raise ``UVMSError("internal: ...")`` unless each is a C-contiguous float64 array.

    ``flags.carray``: C-contiguous, aligned and writeable (numba compiles read-only
    arrays as another type).

    It is the guard of the compiled calls (a few hundred nanoseconds): their data
    pointers are read as consecutive doubles, so a strided view, another dtype or
    a non-array would give wrong numbers or read outside the buffer.
    """
    for name, x in arrays.items():
        if not (type(x) is _ndarray and x.dtype == _float64  # type: ignore[union-attr]
                and x.flags.carray):  # type: ignore[union-attr]
            raise UVMSError(
                f"internal: {name} handed to compiled code must be a C-contiguous, aligned, "
                f"writeable float64 array, got {type(x).__name__} "
                f"{getattr(x, 'dtype', '')} strides {getattr(x, 'strides', '')}")


def _check_vector(name: str, x: object, size: int) -> None:
    """:func:`_check_arrays` for one vector, and its length."""
    _check_arrays(**{name: x})
    if x.shape != (size,):  # type: ignore[attr-defined]
        raise UVMSError(f"internal: {name} handed to compiled code has shape "
                        f"{x.shape}, expected ({size},)")  # type: ignore[attr-defined]


class ThreadWorkspace:
    """One thread's native core and workspace, and the views of the workspace.

    Attributes:
        core: The native core (``pinocchio::Model`` + ``Data``) of this thread.
        handle: ``core.handle``.
        ws: The workspace (see :func:`compiled.workspace_size`).
        M: Total mass matrix ``M_RB + M_add`` of this thread's last evaluation
            (nv, nv) [kg, kg m, kg m^2] (a view of ``ws``).
        nle: Rigid nonlinear effects (or the rigid rnea after :meth:`FastDynamics.inverse`).
        J: Vehicle-joint Jacobian of the last evaluation (6, nv).
        M_add: ``sum_i J_i^T M_A,i J_i`` of the last evaluation (nv, nv).
        Q: Environment generalized forces of the last evaluation (4, nv) [N, N m].
        h: ``h(q, v)`` of the last evaluation (nv,) [N, N m].
        batch_cores: Cores of this thread's batches, one per numba thread.
    """

    def __init__(self, model: pin.Model, size: int):
        self.core = NativeCore(model)
        self.handle = self.core.handle
        self.ws = np.zeros(size)
        (self.M, self.nle, self.J, _, _, _, self.M_add, self.Q, self.h, _) = compiled.views(
            self.ws, model.nv, model.njoints)
        self.batch_cores: list[NativeCore] = []

    def mass_matrix(self) -> FloatArray:
        """``M_RB + M_add`` of this thread's last evaluation (a new array)."""
        return self.M.copy()

    def bias(self) -> FloatArray:
        """``h`` of this thread's last evaluation (a new array)."""
        return self.h.copy()

    def rigid_coriolis(self) -> FloatArray:
        """``C_RB(v) v`` [N, N m] of this thread's last evaluation (no gravity; a new array)."""
        return self.nle.copy()


def _line_table(segments: SegmentSet) -> FloatArray:
    """Rows ``n, c x n, a x n, h, k, force scale`` of the kernel's closed-form lines."""
    return np.column_stack([
        segments.n_L, cross(segments.c_L, segments.n_L), cross(segments.a_L, segments.n_L),
        segments.half_length, segments.coef, segments.force_scale,
    ]).reshape(len(segments), 12)


class FastDynamics:
    """Evaluation plan, native cores and buffers for one model, fluid and options.

    Safe to share between threads: the packed constants are read-only, and the
    native core and workspace of each call are the calling thread's
    (:meth:`workspace`). The attributes below other than ``model`` are those of
    the calling thread.

    Attributes:
        model: The Pinocchio model (the cores hold a copy rebuilt from its arrays).
        core: The calling thread's native core of single calls.
        M: Total mass matrix ``M_RB + M_add`` of the thread's last evaluation
            (nv, nv) (a view of its workspace, overwritten by its next call).
        M_add: ``sum_i J_i^T M_A,i J_i`` of the last evaluation (nv, nv).
        Q: Environment generalized forces of the last evaluation (4, nv): added mass
            at zero acceleration (the whole force after :meth:`inverse`), drag,
            buoyancy, gravity (applied-force sign).
        h: ``h(q, v)`` of the last evaluation (nv,).
    """

    def __init__(self, model: pin.Model, bodies: BodyArrays, fluid: Fluid, hydro: HydroOptions):
        self.model = model
        nv, n = model.nv, bodies.n
        parents = [int(model.frames[f].parentJoint) for f in bodies.frame_ids]
        support = np.zeros((n, nv), dtype=np.int64)
        for i, j in enumerate(parents):
            for k in model.supports[j]:
                joint = model.joints[k]
                if joint.nv:
                    support[i, joint.idx_v : joint.idx_v + joint.nv] = 1
        s = bodies.strips
        counts = np.bincount(bodies.strip_body, minlength=n) if len(s) else np.zeros(n, int)
        placements = [model.frames[f].placement for f in bodies.frame_ids]
        self._floats, self._ints = pack_constants(
            body_joint=np.array(parents, dtype=np.int64),
            R_JL=np.array([X.rotation for X in placements]).reshape(n, 3, 3),
            p_JL=np.array([X.translation for X in placements]).reshape(n, 3),
            support=support,
            added_mass_L=bodies.added_mass_L,
            mass=bodies.mass,
            com_L=bodies.com_L,
            volume=bodies.volume,
            cob_L=bodies.cob_L,
            strips=(s.r_L, s.e_L, s.alpha, s.beta, s.coef, s.force_scale),
            strip_start=np.concatenate([[0], np.cumsum(counts)]).astype(np.int64),
            segments=_line_table(bodies.segments),
            segment_start=np.concatenate([[0], np.cumsum(
                np.bincount(bodies.segment_body, minlength=n))]).astype(np.int64),
            v_c_W=np.asarray(fluid.current if hydro.current else np.zeros(3)),
            rho_g=fluid.rho * fluid.g,
            g=fluid.g,
            flags=(hydro.added_mass, hydro.drag, hydro.buoyancy, hydro.gravity),
            linear_damping_L=bodies.linear_damping_L,
            quadratic_damping_L=bodies.quadratic_damping_L,
            forward_speed_damping_L=bodies.forward_speed_damping_L,
        )
        self._nq, self._nv = model.nq, nv
        self._size = compiled.workspace_size(nv, model.njoints)
        self._local = threading.local()
        self._check_core(bodies)

    # ------------------------------------------------------------ per thread
    def workspace(self) -> ThreadWorkspace:
        """The calling thread's core and workspace (made on its first call)."""
        try:
            return self._local.workspace  # type: ignore[no-any-return]
        except AttributeError:
            self._local.workspace = ThreadWorkspace(self.model, self._size)
            return self._local.workspace  # type: ignore[no-any-return]

    @property
    def core(self) -> NativeCore:
        """The calling thread's native core."""
        return self.workspace().core

    @property
    def ws(self) -> FloatArray:
        """The calling thread's workspace."""
        return self.workspace().ws

    @property
    def M(self) -> FloatArray:  # noqa: N802 - the mass matrix
        """``M_RB + M_add`` of the calling thread's last evaluation (a view)."""
        return self.workspace().M

    @property
    def M_add(self) -> FloatArray:  # noqa: N802
        """``sum_i J_i^T M_A,i J_i`` of the calling thread's last evaluation (a view)."""
        return self.workspace().M_add

    @property
    def Q(self) -> FloatArray:  # noqa: N802
        """Environment generalized forces of the calling thread's last evaluation (4, nv)."""
        return self.workspace().Q

    @property
    def h(self) -> FloatArray:
        """``h`` of the calling thread's last evaluation (a view)."""
        return self.workspace().h

    def _check_core(self, bodies: BodyArrays) -> None:
        """The core's rigid dynamics equal Pinocchio's (Python) at a sample state.

        The core's model has no gravity; it is compared with a copy of the Python
        model without gravity. A sample evaluation that is not finite means model
        values whose products overflow (a mass of 1e308, a joint origin of 1e300):
        :class:`URDFStructureError` for the rigid part, :class:`HydroModelError`
        for the hydrodynamic one, both starting with :data:`NOT_FINITE_MESSAGE`.
        """
        model = self.model.copy()
        model.gravity = pin.Motion.Zero()
        data = model.createData()
        q = pin.neutral(model)
        q[:3] = (0.3, -0.2, 0.1)
        q[3:7] = (0.2, -0.1, 0.3, 0.9) / np.linalg.norm((0.2, -0.1, 0.3, 0.9))
        q[7:] = 0.3
        v = np.linspace(-0.5, 0.7, model.nv)
        a = np.linspace(0.9, -0.4, model.nv)
        tau = np.empty(model.nv)
        work = self.workspace()
        status = self._inverse_status(work, q, v, a, tau)  # leaves the rigid rnea in nle
        with np.errstate(all="ignore"):
            rigid = pin.rnea(model, data, q, v, a)
            J = pin.computeJointJacobians(model, data, q)
        if not (np.all(np.isfinite(work.nle)) and np.all(np.isfinite(work.J))
                and np.all(np.isfinite(rigid)) and np.all(np.isfinite(J))):
            raise URDFStructureError(f"{NOT_FINITE_MESSAGE}: {_largest_rigid_value(self.model)[1]}"
                                     " (the rigid-body dynamics at a sample state overflow)")
        ok = (float(np.abs(work.nle - rigid).max()) <= 1e-9 * (1.0 + np.abs(rigid).max())
              and float(np.abs(work.J - J).max()) <= 1e-9)
        if not ok:
            raise UVMSError("internal: the compiled core's model differs from Pinocchio's "
                            "(rnea or Jacobian at a sample state)")
        terms = compiled.terms(work.handle, q, v, work.ws, self._floats, self._ints)
        if status == compiled.NOT_FINITE or terms == compiled.NOT_FINITE:
            # gravity and buoyancy, drag and added mass: name the largest value of either
            rigid, hydro = _largest_rigid_value(self.model), _largest_hydro_value(self.model,
                                                                                  bodies)
            error = URDFStructureError if rigid[0] >= hydro[0] else HydroModelError
            raise error(f"{NOT_FINITE_MESSAGE}: {max(rigid, hydro)[1]} (the dynamics with "
                        "the fluid at a sample state overflow)")

    # --------------------------------------------------------------- one state
    def evaluate(self, q: FloatArray, v: FloatArray) -> ThreadWorkspace | None:
        """Fill the calling thread's ``M`` (total, symmetric), ``M_add``, ``Q``, ``h`` at (q, v).

        Args:
            q: Configuration, C-contiguous float64 (nq,).
            v: Velocity, C-contiguous float64 (nv,).

        Returns:
            The calling thread's workspace holding the results; None when q or v
            is not finite or the quaternion is not unit to 1e-12 (the caller must
            then check the inputs).

        Raises:
            StateError: when the results are not finite (inputs too large).
            UVMSError: ``internal: ...`` for an array compiled code cannot read.
        """
        _check_vector("q", q, self._nq)
        _check_vector("v", v, self._nv)
        return self.evaluate_unguarded(q, v)

    def evaluate_unguarded(self, q: FloatArray, v: FloatArray) -> ThreadWorkspace | None:
        """:meth:`evaluate` for arrays the caller has checked (C-contiguous float64, sizes).

        For the API's boundary (:class:`uvms_pin.UVMS` checks or converts every
        input once); anything else must call :meth:`evaluate`.
        """
        try:
            work = self._local.workspace
        except AttributeError:
            work = self.workspace()
        status = compiled.terms(work.handle, q, v, work.ws, self._floats, self._ints)
        if status == compiled.OK:
            return work  # type: ignore[no-any-return]
        if status == compiled.NOT_FINITE:
            raise StateError(too_large_message(q=q, v=v))
        return None

    def forward(self, q: FloatArray, v: FloatArray, tau: FloatArray) -> FloatArray | None:
        """``a = M^-1 (tau - h)``, or None when the state is refused (see :meth:`evaluate`)."""
        _check_vector("q", q, self._nq)
        _check_vector("v", v, self._nv)
        _check_vector("tau", tau, self._nv)
        return self.forward_unguarded(q, v, tau)

    def forward_unguarded(self, q: FloatArray, v: FloatArray, tau: FloatArray
                          ) -> FloatArray | None:
        """:meth:`forward` for arrays the caller has checked (see :meth:`evaluate_unguarded`)."""
        try:
            work = self._local.workspace
        except AttributeError:
            work = self.workspace()
        a = np.empty(self._nv)
        status = compiled.forward(work.handle, q, v, tau, work.ws, self._floats, self._ints, a)
        if status == compiled.OK:
            return a
        if status == compiled.NOT_FINITE:
            raise StateError(too_large_message(q=q, v=v, tau=tau))
        if status == compiled.NOT_POSITIVE_DEFINITE:
            raise UVMSError("the mass matrix is not positive-definite at this state")
        return None

    def inverse(self, q: FloatArray, v: FloatArray, a: FloatArray) -> FloatArray | None:
        """``tau = M a + h`` through RNEA, without forming the mass matrix.

        ``computeJointJacobians`` gives the placements and the Jacobian; ``rnea``
        gives ``M_RB a + C v + g`` and leaves ``J a + J_dot v - g`` in ``data.a_gf``,
        so the kernel's added-mass force already contains ``-M_A J a``. Returns None
        when the state is refused (see :meth:`evaluate`).
        """
        tau = np.empty(self._nv)
        return tau if self.inverse_into(q, v, a, tau) else None

    def inverse_unguarded(self, q: FloatArray, v: FloatArray, a: FloatArray
                          ) -> FloatArray | None:
        """:meth:`inverse` for arrays the caller has checked (see :meth:`evaluate_unguarded`)."""
        try:
            work = self._local.workspace
        except AttributeError:
            work = self.workspace()
        tau = np.empty(self._nv)
        status = self._inverse_status(work, q, v, a, tau)
        if status == compiled.OK:
            return tau
        if status == compiled.NOT_FINITE:
            raise StateError(too_large_message(q=q, v=v, a=a))
        return None

    def inverse_into(self, q: FloatArray, v: FloatArray, a: FloatArray, tau: FloatArray
                     ) -> bool:
        """:meth:`inverse` into ``tau``; False when the state is refused."""
        for name, x in (("q", q), ("v", v), ("a", a), ("tau", tau)):
            _check_vector(name, x, self._nq if name == "q" else self._nv)
        status = self._inverse_status(self.workspace(), q, v, a, tau)
        if status == compiled.NOT_FINITE:
            raise StateError(too_large_message(q=q, v=v, a=a))
        return status == compiled.OK

    def _inverse_status(self, work: ThreadWorkspace, q: FloatArray, v: FloatArray,
                        a: FloatArray, tau: FloatArray) -> int:
        return int(compiled.inverse(work.handle, q, v, a, work.ws, self._floats, self._ints,
                                    tau))

    def mass_matrix(self) -> FloatArray:
        """``M_RB + M_add`` of the calling thread's last evaluation (a new array)."""
        return self.workspace().mass_matrix()

    def bias(self) -> FloatArray:
        """``h`` of the calling thread's last evaluation (a new array)."""
        return self.workspace().bias()

    # ------------------------------------------------------------------ batches
    def _threads(self) -> tuple[NDArray[np.int64], FloatArray]:
        """One core handle and one workspace per numba thread, the calling thread's own."""
        n = numba.get_num_threads()
        cores = self.workspace().batch_cores
        while len(cores) < n:
            cores.append(NativeCore(self.model))
        handles = np.array([c.handle for c in cores[:n]], dtype=np.int64)
        return handles, np.zeros((n, self._size))

    def _check_batch(self, Q: FloatArray, *rows: FloatArray) -> None:
        _check_arrays(Q=Q, **{f"rows{k}": x for k, x in enumerate(rows)})
        if Q.ndim != 2 or Q.shape[1] != self._nq or any(
                x.shape != (Q.shape[0], self._nv) for x in rows):
            raise UVMSError(f"internal: batch arrays of shapes {Q.shape}, "
                            f"{[x.shape for x in rows]} for nq, nv = {self._nq}, {self._nv}")

    def _vector_batch(self, kernel: Callable[..., None], Q: FloatArray, V: FloatArray,
                      X: FloatArray) -> tuple[FloatArray, NDArray[np.int64]]:
        """(out, status) of a compiled batch mapping rows (q, v, x) to a vector."""
        self._check_batch(Q, V, X)
        cores, wss = self._threads()
        out = np.empty_like(V)
        status = np.zeros(Q.shape[0], dtype=np.int64)
        with _launch_guard():
            kernel(cores, Q, V, X, wss, self._floats, self._ints, out, status)
        return out, status

    def forward_batch(self, Q: FloatArray, V: FloatArray, TAU: FloatArray
                      ) -> tuple[FloatArray, NDArray[np.int64]]:
        """(A, status) for the rows of checked, contiguous Q, V, TAU."""
        return self._vector_batch(compiled.forward_batch, Q, V, TAU)

    def inverse_batch(self, Q: FloatArray, V: FloatArray, A: FloatArray
                      ) -> tuple[FloatArray, NDArray[np.int64]]:
        """(TAU, status) for the rows of checked, contiguous Q, V, A."""
        return self._vector_batch(compiled.inverse_batch, Q, V, A)

    def terms_batch(self, Q: FloatArray, V: FloatArray
                    ) -> tuple[FloatArray, FloatArray, NDArray[np.int64]]:
        """(M, H, status) for the rows of checked, contiguous Q, V."""
        self._check_batch(Q, V)
        cores, wss = self._threads()
        nv = V.shape[1]
        M = np.empty((Q.shape[0], nv, nv))
        H = np.empty_like(V)
        status = np.zeros(Q.shape[0], dtype=np.int64)
        with _launch_guard():
            compiled.terms_batch(cores, Q, V, wss, self._floats, self._ints, M, H, status)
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
        limit_mode: int = 0,
    ) -> tuple[int, int]:
        """``n_steps`` compiled RKMK4 steps in place (see :func:`compiled.rk4_run`).

        Runs on the calling thread's core and workspace.

        Joint limits (control issue; free dynamics only): ``lower``, ``upper``
        (nv - 6,) [rad or m] with +-inf where a joint has none, ``events`` an int8
        (n_steps, nv - 6) array the loop writes (+1 / -1: the step ended beyond the
        upper / lower limit), ``limit_mode`` one of ``compiled.LIMIT_IGNORE``,
        ``LIMIT_STOP`` (:func:`compiled.joint_limit_stop` after each step),
        ``LIMIT_ERROR`` (stop with status ``compiled.JOINT_LIMIT``).

        Returns:
            ``(status, steps_done)``; ``status`` is ``compiled.OK`` or the code of the
            failure in the step after ``steps_done``.
        """
        _check_vector("q", q, self._nq)
        _check_vector("v", v, self._nv)
        _check_vector("tau", tau, self._nv)
        _check_vector("thrust", thrust, 6)
        _check_arrays(times=times, points=points)
        # quintic waypoints: one row per time; a sampled motion (piecewise cubic): four
        # coefficient rows per interval between breaks (compiled._constrain)
        rows = (times.shape[0], 4 * (times.shape[0] - 1)) if times.ndim == 1 else ()
        if times.ndim != 1 or points.ndim != 2 or points.shape[0] not in rows or (
                points.shape[1] != self._nv - 6):
            raise UVMSError(f"internal: motion arrays of shapes {times.shape}, {points.shape}")
        work = self.workspace()
        if limit_mode == compiled.LIMIT_IGNORE:
            status, done = compiled.rk4_run(work.handle, q, v, step0, h, n_steps, tau, thrust,
                                            times, points, max_speed, work.ws, self._floats,
                                            self._ints)
            return int(status), int(done)
        _check_vector("lower", lower, self._nv - 6)
        _check_vector("upper", upper, self._nv - 6)
        if not (type(events) is _ndarray and events.dtype == np.int8  # type: ignore[union-attr]
                and events.flags.carray  # type: ignore[union-attr]
                and events.shape == (n_steps, self._nv - 6)  # type: ignore[union-attr]
                and times.shape[0] == 0
                and limit_mode in (compiled.LIMIT_STOP, compiled.LIMIT_ERROR)):
            raise UVMSError(f"internal: joint-limit arguments of rk4_run: events "
                            f"{getattr(events, 'dtype', type(events).__name__)} "
                            f"{getattr(events, 'shape', '')}, mode {limit_mode!r}, "
                            f"{times.shape[0]} motion times")
        status, done = compiled.rk4_run(work.handle, q, v, step0, h, n_steps, tau, thrust,
                                        times, points, max_speed, work.ws, self._floats,
                                        self._ints, lower, upper, events, limit_mode)
        return int(status), int(done)


class _launch_guard:  # noqa: N801 - used as a context manager
    """Serializes parallel launches when numba's threading layer is ``workqueue``."""

    __slots__ = ("_locked",)

    def __enter__(self) -> None:
        try:
            layer = numba.threading_layer()
        except ValueError:  # no parallel launch yet: the layer is not chosen
            layer = None
        self._locked = layer in (None, "workqueue")
        if self._locked:
            _WORKQUEUE_LOCK.acquire()

    def __exit__(self, *exc: object) -> None:
        if self._locked:
            _WORKQUEUE_LOCK.release()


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
