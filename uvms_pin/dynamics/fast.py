"""The hot path: one Pinocchio pass plus the compiled environment kernel.

Per call, :meth:`FastDynamics.evaluate` runs ``pinocchio.computeAllTerms`` (rigid
mass matrix, ``C v + g``, the world-frame joint Jacobian, joint placements and the
``J_dot v`` bias accelerations, in one pass) and then
:func:`uvms_pin.dynamics.kernel.evaluate_environment`, which reads the joint
placements and accelerations through numpy views of Pinocchio's own memory (made
once, at construction) and writes the total mass matrix back into ``data.M``. The
mass matrix with added mass has the sparsity of the rigid one (``J_i`` vanishes
outside the support of body i), so Pinocchio's sparse Cholesky
(``pinocchio.cholesky``) factors it.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from hydrodynamics import Fluid
from uvms_pin.dynamics.body_arrays import BodyArrays
from uvms_pin.dynamics.kernel import evaluate_environment, pack_constants
from uvms_pin.dynamics.options import HydroOptions

__all__ = ["FastDynamics"]

FloatArray = NDArray[np.float64]


class FastDynamics:
    """Evaluation plan and buffers for one model, fluid and options.

    Attributes:
        model: The Pinocchio model.
        data: Its own Pinocchio data (overwritten by every call).
        M_add: ``sum_i J_i^T M_A,i J_i`` of the last evaluation (nv, nv).
        Q: Environment generalized forces of the last evaluation (4, nv): added mass
            at zero acceleration, drag, buoyancy, gravity (applied-force sign).
        h: ``h(q, v)`` of the last evaluation (nv,).
    """

    def __init__(self, model: pin.Model, bodies: BodyArrays, fluid: Fluid, hydro: HydroOptions):
        self.model = model
        self.data = data = model.createData()
        nv, n = model.nv, bodies.n
        parents = [int(model.frames[f].parentJoint) for f in bodies.frame_ids]
        joints = sorted(set(parents)) or [1]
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
            body_joint=np.array([joints.index(j) for j in parents], dtype=np.int64),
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
            v_c_W=np.asarray(fluid.current if hydro.current else np.zeros(3)),
            rho_g=fluid.rho * fluid.g,
            g=fluid.g,
            flags=(hydro.added_mass, hydro.drag, hydro.buoyancy, hydro.gravity),
        )
        # live views of Pinocchio's memory: valid as long as `data` lives
        self._R = tuple(data.oMi[j].rotation for j in joints)
        self._p = tuple(data.oMi[j].translation for j in joints)
        self._a = tuple(data.a[j].vector for j in joints)
        self._a_gf = tuple(data.a_gf[j].vector for j in joints)
        self._gravity_z = float(model.gravity.linear[2])
        self._J = data.J
        self._M = data.M
        self._nle = data.nle
        self.M_add = np.zeros((nv, nv))
        self.Q = np.zeros((4, nv))
        self.h = np.zeros(nv)

    def evaluate(self, q: FloatArray, v: FloatArray) -> bool:
        """Fill ``data.M`` (total, symmetric), ``M_add``, ``Q`` and ``h`` at (q, v).

        Args:
            q: Configuration, float64 (nq,).
            v: Velocity, float64 (nv,).

        Returns:
            False when q or v is not finite or the quaternion is not unit to 1e-12
            (the outputs are then meaningless and the caller must check the inputs).
        """
        pin.computeAllTerms(self.model, self.data, q, v)
        return evaluate_environment(
            self._R, self._p, self._a, self._J, self._M, self._nle, q, v, self._floats,
            self._ints, self.M_add, self.Q, self.h, True, 0.0) == 0

    def inverse(self, q: FloatArray, v: FloatArray, a: FloatArray) -> FloatArray | None:
        """``tau = M a + h`` through RNEA, without forming the mass matrix.

        ``computeJointJacobians`` gives the placements and ``data.J``; ``rnea`` gives
        ``M_RB a + C v + g`` and leaves the joints' accelerations minus gravity,
        ``J a + J_dot v - g``, in ``data.a_gf``; with the gravity added back, the
        kernel's added-mass force already contains ``-M_A J a``. Returns None when q
        or v is not finite or the quaternion is not unit (the caller then checks the
        inputs).
        """
        model, data = self.model, self.data
        pin.computeJointJacobians(model, data, q)
        tau_rigid = pin.rnea(model, data, q, v, a)
        status = evaluate_environment(
            self._R, self._p, self._a_gf, self._J, self._M, tau_rigid, q, v, self._floats,
            self._ints, self.M_add, self.Q, self.h, False, self._gravity_z)
        return None if status else self.h.copy()

    def mass_matrix(self) -> FloatArray:
        """``M_RB + M_add`` of the last evaluation (a new array)."""
        return self._M.copy()

    def bias(self) -> FloatArray:
        """``h`` of the last evaluation (a new array)."""
        return self.h.copy()

    def solve(self, rhs: FloatArray) -> FloatArray:
        """``M^-1 rhs`` with Pinocchio's sparse Cholesky of the last mass matrix."""
        pin.cholesky.decompose(self.model, self.data)
        return pin.cholesky.solve(self.model, self.data, rhs)
