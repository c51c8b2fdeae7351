"""The hot path: the compiled core (Pinocchio) plus the environment kernel.

:class:`FastDynamics` holds, for one model, fluid and options, a native core
(:class:`uvms_pin.native.NativeCore`: ``pinocchio::Model`` + ``Data``), the packed
constants of the kernel and a workspace, and calls the compiled functions of
:mod:`uvms_pin.dynamics.compiled`: one call per dynamics evaluation, with
Pinocchio's ``crba`` + ``nonLinearEffects`` (or the Jacobians + ``rnea``), the
hydrodynamic kernel and Pinocchio's sparse Cholesky all inside it. The mass
matrix with added mass keeps the sparsity of the rigid one (``J_i`` vanishes
outside the support of body i), which is what lets the sparse Cholesky factor it.

The batch functions use one core and one workspace per numba thread.
"""

from __future__ import annotations

from collections.abc import Callable

import numba
import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from hydrodynamics import Fluid
from hydrodynamics.line_drag import SegmentSet
from hydrodynamics.spatial import cross
from uvms_pin.dynamics import compiled
from uvms_pin.dynamics.body_arrays import BodyArrays
from uvms_pin.dynamics.kernel import pack_constants
from uvms_pin.dynamics.options import HydroOptions
from uvms_pin.errors import UVMSError
from uvms_pin.native import NativeCore

__all__ = ["FastDynamics"]

FloatArray = NDArray[np.float64]


def _line_table(segments: SegmentSet) -> FloatArray:
    """Rows ``n, c x n, a x n, h, k, force scale`` of the kernel's closed-form lines."""
    return np.column_stack([
        segments.n_L, cross(segments.c_L, segments.n_L), cross(segments.a_L, segments.n_L),
        segments.half_length, segments.coef, segments.force_scale,
    ]).reshape(len(segments), 12)


class FastDynamics:
    """Evaluation plan, native core and buffers for one model, fluid and options.

    Attributes:
        model: The Pinocchio model (the core holds a copy rebuilt from its arrays).
        core: The native core of single calls.
        M: Total mass matrix ``M_RB + M_add`` of the last evaluation (nv, nv) (a
            view of the workspace, overwritten by the next call).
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
        self.core = NativeCore(model)
        self._size = compiled.workspace_size(nv, model.njoints)
        self.ws = np.zeros(self._size)
        (self.M, self._nle, self._J, _, _, _, self.M_add, self.Q, self.h, _) = compiled.views(
            self.ws, nv, model.njoints)
        self._batch_cores: list[NativeCore] = []
        self._check_core()

    def _check_core(self) -> None:
        """The core's rigid dynamics equal Pinocchio's (Python) at a sample state.

        The core's model has no gravity; it is compared with a copy of the Python
        model without gravity.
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
        self.inverse_into(q, v, a, tau)  # leaves the rigid rnea in _nle, the Jacobian in _J
        rigid = pin.rnea(model, data, q, v, a)
        J = pin.computeJointJacobians(model, data, q)
        ok = (float(np.abs(self._nle - rigid).max()) <= 1e-9 * (1.0 + np.abs(rigid).max())
              and float(np.abs(self._J - J).max()) <= 1e-9)
        if not ok:
            raise UVMSError("internal: the compiled core's model differs from Pinocchio's "
                            "(rnea or Jacobian at a sample state)")

    # --------------------------------------------------------------- one state
    def evaluate(self, q: FloatArray, v: FloatArray) -> bool:
        """Fill :attr:`M` (total, symmetric), ``M_add``, ``Q`` and ``h`` at (q, v).

        Args:
            q: Configuration, float64 (nq,).
            v: Velocity, float64 (nv,).

        Returns:
            False when q or v is not finite or the quaternion is not unit to 1e-12
            (the outputs are then meaningless and the caller must check the inputs).
        """
        status = compiled.terms(self.core.handle, q, v, self.ws, self._floats, self._ints)
        return status == compiled.OK

    def forward(self, q: FloatArray, v: FloatArray, tau: FloatArray) -> FloatArray | None:
        """``a = M^-1 (tau - h)``, or None when the state is refused (see :meth:`evaluate`)."""
        a = np.empty(v.shape[0])
        status = compiled.forward(self.core.handle, q, v, tau, self.ws, self._floats,
                                  self._ints, a)
        if status == compiled.NOT_POSITIVE_DEFINITE:
            raise UVMSError("the mass matrix is not positive-definite at this state")
        return a if status == compiled.OK else None

    def inverse(self, q: FloatArray, v: FloatArray, a: FloatArray) -> FloatArray | None:
        """``tau = M a + h`` through RNEA, without forming the mass matrix.

        ``computeJointJacobians`` gives the placements and the Jacobian; ``rnea``
        gives ``M_RB a + C v + g`` and leaves ``J a + J_dot v - g`` in ``data.a_gf``,
        so the kernel's added-mass force already contains ``-M_A J a``. Returns None
        when the state is refused (see :meth:`evaluate`).
        """
        tau = np.empty(v.shape[0])
        return tau if self.inverse_into(q, v, a, tau) else None

    def inverse_into(self, q: FloatArray, v: FloatArray, a: FloatArray, tau: FloatArray
                     ) -> bool:
        """:meth:`inverse` into ``tau``; False when the state is refused."""
        return compiled.inverse(self.core.handle, q, v, a, self.ws, self._floats, self._ints,
                                tau) == compiled.OK

    def mass_matrix(self) -> FloatArray:
        """``M_RB + M_add`` of the last evaluation (a new array)."""
        return self.M.copy()

    def bias(self) -> FloatArray:
        """``h`` of the last evaluation (a new array)."""
        return self.h.copy()

    def rigid_coriolis(self) -> FloatArray:
        """``C_RB(v) v`` of the last :meth:`evaluate` (Pinocchio's, no gravity; a new array)."""
        return self._nle.copy()

    # ------------------------------------------------------------------ batches
    def _threads(self) -> tuple[NDArray[np.int64], FloatArray]:
        """One core handle and one workspace per numba thread."""
        n = numba.get_num_threads()
        while len(self._batch_cores) < n:
            self._batch_cores.append(NativeCore(self.model))
        handles = np.array([c.handle for c in self._batch_cores[:n]], dtype=np.int64)
        return handles, np.zeros((n, self._size))

    def _vector_batch(self, kernel: Callable[..., None], Q: FloatArray, V: FloatArray,
                      X: FloatArray) -> tuple[FloatArray, NDArray[np.int64]]:
        """(out, status) of a compiled batch mapping rows (q, v, x) to a vector."""
        cores, wss = self._threads()
        out = np.empty_like(V)
        status = np.zeros(Q.shape[0], dtype=np.int64)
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
        cores, wss = self._threads()
        nv = V.shape[1]
        M = np.empty((Q.shape[0], nv, nv))
        H = np.empty_like(V)
        status = np.zeros(Q.shape[0], dtype=np.int64)
        compiled.terms_batch(cores, Q, V, wss, self._floats, self._ints, M, H,
                             status)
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
    ) -> tuple[int, int]:
        """``n_steps`` compiled RKMK4 steps in place (see :func:`compiled.rk4_run`).

        Returns:
            ``(status, steps_done)``; ``status`` is ``compiled.OK`` or the code of the
            failure in the step after ``steps_done``.
        """
        status, done = compiled.rk4_run(self.core.handle, q, v, step0, h, n_steps, tau, thrust,
                                        times, points, max_speed, self.ws, self._floats,
                                        self._ints)
        return int(status), int(done)
