"""The numpy reference path: the dynamics by projection through the body Jacobians.

The specification the compiled core is tested against (docs/design.md). From the
per-body kinematics of Pinocchio (:func:`~uvms_pin.dynamics.kinematics.body_kinematics`:
poses, LOCAL twists, ``J_dot v``, LOCAL Jacobians), the laws of
:mod:`hydrodynamics` give each body's environment wrench
(:func:`~uvms_pin.dynamics.environment.environment_wrenches`) and
:func:`~uvms_pin.dynamics.environment.project` its generalized force
``J_i^T F_i`` (eq. 40.13 in matrix form). Then

    M = M_RB + sum_i J_i^T M_A,i J_i,
    h = C_RB(v) v - sum_i J_i^T F_i(q, v, a = 0)   (all terms but gravity's, which
        Pinocchio's model holds when it is on)

with ``M_RB`` and ``C_RB(v) v`` from Pinocchio's CRBA and RNEA on the rigid model.

:class:`ReferenceDynamics` holds one model, its bodies, fluid and options; each
method takes the caller's Pinocchio ``Data`` (a model and its data, as
Pinocchio's algorithms) and states already checked by the API
(:class:`uvms_pin.UVMS` converts and checks them). A result that is not finite
raises :class:`~uvms_pin.errors.StateError` naming the largest input.

:class:`ReferenceMethods` are the methods :class:`uvms_pin.UVMS` offers over it
(they check the states, then call :class:`ReferenceDynamics` with the calling
thread's data).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import pinocchio as pin
from numpy.typing import ArrayLike, NDArray

from hydrodynamics import (
    Fluid,
    coriolis_matrix,
    relative_twist,
    relative_twist_rate_offset,
    rigid_body_inertia,
)
from hydrodynamics.spatial import skew
from uvms_pin._arrays import as_vector
from uvms_pin._finite import check_finite
from uvms_pin.dynamics.body_arrays import BodyArrays
from uvms_pin.dynamics.environment import environment_wrenches, project
from uvms_pin.dynamics.fossen import FossenMatrices
from uvms_pin.dynamics.kinematics import BodyKinematics, body_kinematics
from uvms_pin.dynamics.options import TERMS, HydroOptions
from uvms_pin.errors import StateError
from uvms_pin.model import BodyTable
from uvms_pin.readers import URDFDescription
from uvms_pin.readers.merged_bodies import ROLE_MERGED

__all__ = ["ReferenceDynamics", "ReferenceMethods"]

FloatArray = NDArray[np.float64]


class ReferenceDynamics:
    """The reference path of one model, fluid and options (module docstring).

    Read-only after construction; safe to share between threads when each passes
    its own ``data``.

    Attributes:
        model: The Pinocchio model (rigid bodies; gravity (0, 0, -g) when on).
        bodies: The body table.
        arrays: The body table packed (:class:`~uvms_pin.dynamics.body_arrays.BodyArrays`).
        description: The URDF (the links' rigid inertias, the root link).
        fluid: The fluid.
        hydro: Which terms are on.
    """

    def __init__(self, model: pin.Model, bodies: BodyTable, arrays: BodyArrays,
                 description: URDFDescription, fluid: Fluid, hydro: HydroOptions):
        self.model = model
        self.bodies = bodies
        self.arrays = arrays
        self.description = description
        self.fluid = fluid
        self.hydro = hydro

    # -------------------------------------------------------------- kinematics
    def body_kinematics(self, data: pin.Data, q: FloatArray, v: FloatArray) -> BodyKinematics:
        """Pose, LOCAL twist, J_dot v and LOCAL Jacobian of every body at (q, v)."""
        kin = body_kinematics(self.model, data, self.arrays, q, v)
        check_finite((kin.p_WL, kin.J_L, kin.nu_L, kin.a_bias_L), q=q, v=v)
        return kin

    def rigid_mass_matrix(self, data: pin.Data, q: FloatArray) -> FloatArray:
        """Rigid-body mass matrix M_RB(q) (Pinocchio's CRBA, symmetrized), (nv, nv)."""
        M = pin.crba(self.model, data, q)
        check_finite((M,), q=q)
        return np.triu(M) + np.triu(M, 1).T  # type: ignore[no-any-return]

    # ----------------------------------------------------------------- wrenches
    def environment(self, data: pin.Data, q: FloatArray, v: FloatArray, a: FloatArray | None
                    ) -> tuple[BodyKinematics, dict[str, FloatArray]]:
        """The kinematics and each term's wrench per body (n, 6) [N, N m] at (q, v, a).

        ``a`` None: the added-mass term's velocity-dependent part only (as if a = 0).
        """
        kin = body_kinematics(self.model, data, self.arrays, q, v)
        with np.errstate(over="ignore", invalid="ignore"):  # overflow raises StateError below
            wrenches = environment_wrenches(self.arrays, kin, self.fluid, self.hydro, a)
        inputs = {"q": q, "v": v} if a is None else {"q": q, "v": v, "a": a}
        check_finite((kin.J_L, kin.nu_L, *wrenches.values()), **inputs)
        return kin, wrenches

    def body_wrenches(self, data: pin.Data, q: FloatArray, v: FloatArray, a: FloatArray | None
                      ) -> dict[str, FloatArray]:
        """Each term's wrench on each body and their ``"total"``, (n, 6) [N, N m] each.

        In each link frame about its origin, rows in the order of :attr:`bodies`.
        """
        _, wrenches = self.environment(data, q, v, a)
        wrenches["total"] = sum((wrenches[t] for t in TERMS), np.zeros((self.arrays.n, 6)))
        return wrenches

    def joint_external_forces(self, data: pin.Data, q: FloatArray, v: FloatArray,
                              a: FloatArray | None) -> list[pin.Force]:
        """The environment wrenches but gravity's as Pinocchio ``fext`` (one LOCAL Force per joint).

        Each body's wrench, about its link origin in its link frame, is moved to its
        joint's frame by the frame placement ``jMf`` (``jMf.act``).
        """
        _, wrenches = self.environment(data, q, v, a)
        total = sum((wrenches[t] for t in TERMS if t != "gravity"), np.zeros((self.arrays.n, 6)))
        fext = [pin.Force.Zero() for _ in range(self.model.njoints)]
        for row, wrench in zip(self.bodies, total):
            jMf = self.model.frames[row.frame_id].placement
            fext[row.joint_id] += jMf.act(pin.Force(wrench))
        return fext

    # ----------------------------------------------------------------- dynamics
    def terms(self, data: pin.Data, q: FloatArray, v: FloatArray, a: FloatArray
              ) -> tuple[FloatArray, FloatArray, dict[str, FloatArray]]:
        """``(M, h, forces)`` at (q, v, a) (module docstring).

        Returns:
            M (nv, nv); h (nv,); each term's generalized force ``sum_i J_i^T F_i``
            (applied-force sign) and their ``"total"``, (nv,) [N, N m] each.
        """
        kin, wrenches = self.environment(data, q, v, a)
        nv = self.model.nv
        forces = {term: project(kin, wrenches[term]) for term in TERMS}
        forces["total"] = sum((forces[t] for t in TERMS), np.zeros(nv))
        M = self.rigid_mass_matrix(data, q)
        if self.hydro.added_mass:
            MA = np.einsum("bki,bkl,blj->ij", kin.J_L, self.arrays.added_mass_L, kin.J_L)
            M = M + 0.5 * (MA + MA.T)
        _, at_rest_acceleration = self.environment(data, q, v, None)
        rigid_bias = pin.rnea(self.model, data, q, v, np.zeros(nv))
        rigid_bias -= pin.computeGeneralizedGravity(self.model, data, q)  # 0: off
        h = rigid_bias - project(kin, sum(at_rest_acceleration.values()))
        check_finite((M, h, *forces.values()), q=q, v=v, a=a)
        return M, h, forces

    def fossen_matrices(self, data: pin.Data, q: FloatArray, v: FloatArray, body: str | None
                        ) -> FossenMatrices:
        """Fossen's M_RB, M_A, C_RB(nu), C_A(nu_r), D(nu_r), g of one body (None: the root link).

        All at the body's link origin in its link axes, linear first (Fossen 2011,
        eqs. 3.44, 3.46, 6.43, 6.57-6.62, 4.6): ``nu_r = nu - [R^T v_c; 0]``,
        ``C(nu) = [[0, -S(M11 nu_1 + M12 nu_2)], [-S(..), -S(M21 nu_1 + M22 nu_2)]]``
        (:func:`hydrodynamics.coriolis_matrix`), ``D(nu_r) = D_L + u_r D_LFS +
        Q diag(|nu_r|)`` (the damping law, :mod:`hydrodynamics.damping`). For a link
        whose plugin block describes the links fixed to it (Gazebo's merged body,
        :mod:`uvms_pin.readers.merged_bodies`), M_RB, C_RB, the damping force and g
        are those of the whole merged body (:func:`_merged_terms`).

        Raises:
            StateError: for an unknown body name.
        """
        name = self.description.root_link if body is None else body
        names = self.bodies.names
        if name not in names:
            raise StateError(f"fossen_matrices: no body named {name!r}; bodies: {list(names)}")
        i = names.index(name)
        kin, wrenches = self.environment(data, q, v, None)
        arr, hydro = self.arrays, self.hydro
        v_c = (np.asarray(self.fluid.current) if hydro.current else np.zeros(3))
        nu = kin.nu_L[i].copy()
        nu_r = relative_twist(nu, kin.R_WL[i], v_c)
        M_RB, drag, restoring = _merged_terms(self.description, self.bodies, kin, wrenches, i)
        M_A = arr.added_mass_L[i].copy() if hydro.added_mass else np.zeros((6, 6))
        D = np.zeros((6, 6))
        if hydro.drag:
            D = (arr.linear_damping_L[i] + nu_r[0] * arr.forward_speed_damping_L[i]
                 + arr.quadratic_damping_L[i] * np.abs(nu_r)[None, :])
        return FossenMatrices(
            body=name,
            nu=nu,
            nu_r=nu_r,
            nu_r_rate_offset=relative_twist_rate_offset(nu, kin.R_WL[i], v_c),
            M_RB=M_RB,
            M_A=M_A,
            C_RB=coriolis_matrix(M_RB, nu),
            C_A=coriolis_matrix(M_A, nu_r),
            D=D,
            damping=-drag,
            g=-restoring,
        )

    # ------------------------------------------------------------------ energy
    def potential_energy(self, data: pin.Data, q: FloatArray) -> float:
        """Gravity minus buoyancy potential [J]: ``sum_i g (m_i z_Gi - rho V_i z_Bi)``.

        Terms that are off are left out; zero height is W's origin; ``z_Gi``, ``z_Bi``
        the heights in W of body i's centers of gravity and buoyancy [m].
        """
        kin = body_kinematics(self.model, data, self.arrays, q, np.zeros(self.model.nv))
        g = self.fluid.g
        arr = self.arrays
        energy = 0.0
        if self.hydro.gravity:
            z_G = kin.p_WL[:, 2] + np.einsum("bj,bj->b", kin.R_WL[:, 2, :], arr.com_L)
            energy += g * float(arr.mass @ z_G)
        if self.hydro.buoyancy:
            z_B = kin.p_WL[:, 2] + np.einsum("bj,bj->b", kin.R_WL[:, 2, :], arr.cob_L)
            energy -= g * self.fluid.rho * float(arr.volume @ z_B)
        check_finite((np.array(energy),), q=q)
        return energy


def _merged_terms(description: URDFDescription, bodies: BodyTable, kin: BodyKinematics,
                  wrenches: dict[str, FloatArray], i: int
                  ) -> tuple[FloatArray, FloatArray, FloatArray]:
    """M_RB, drag and restoring wrench of body ``i`` with the links merged into it.

    Each merged link j is fixed to i: with ``R``, ``p`` its orientation and origin in
    i's frame, its twist is ``X nu_i`` (``X = [[R^T, -R^T S(p)], [0, R^T]]``), so its
    inertia adds as ``X^T M_RB,j X`` and its wrenches as ``X^T F_j`` (about i's origin,
    in i's axes).

    Returns:
        M_RB (6, 6) [kg, kg m, kg m^2], drag and gravity + buoyancy wrenches (6,) [N, N m].
    """
    name = bodies.rows[i].name
    roles = description.hydro_roles
    link = description.links[name]
    M_RB = rigid_body_inertia(link.mass, link.com_L, link.inertia_L)
    drag = wrenches["drag"][i].copy()
    restoring = wrenches["gravity"][i] + wrenches["buoyancy"][i]
    for j, row in enumerate(bodies.rows):
        if j == i or roles[row.name].kind != ROLE_MERGED or roles[row.name].body != name:
            continue
        R = kin.R_WL[i].T @ kin.R_WL[j]
        p = kin.R_WL[i].T @ (kin.p_WL[j] - kin.p_WL[i])
        X = np.zeros((6, 6))
        X[:3, :3] = X[3:, 3:] = R.T
        X[:3, 3:] = -R.T @ skew(p)
        other = description.links[row.name]
        M_RB = M_RB + X.T @ rigid_body_inertia(other.mass, other.com_L, other.inertia_L) @ X
        drag = drag + X.T @ wrenches["drag"][j]
        restoring = restoring + X.T @ (wrenches["gravity"][j] + wrenches["buoyancy"][j])
    return M_RB, drag, restoring


class ReferenceMethods:
    """The reference-path methods of :class:`uvms_pin.UVMS` (mixed into it).

    Written against the system's public interface only: :attr:`reference` (a
    :class:`ReferenceDynamics`), ``data`` (the calling thread's Pinocchio data),
    ``nv`` and ``check_configuration``.
    """

    # provided by uvms_pin.UVMS (its public interface); annotations only
    reference: ReferenceDynamics
    data: pin.Data
    nv: int
    check_configuration: Callable[[ArrayLike], FloatArray]

    def body_kinematics(self, q: ArrayLike, v: ArrayLike) -> BodyKinematics:
        """Pose, LOCAL twist, J_dot v and LOCAL Jacobian of every body."""
        q, v = self.check_configuration(q), as_vector("v", v, self.nv)
        return self.reference.body_kinematics(self.data, q, v)

    def rigid_mass_matrix(self, q: ArrayLike) -> FloatArray:
        """Rigid-body mass matrix M_RB(q) (CRBA), shape (nv, nv)."""
        return self.reference.rigid_mass_matrix(self.data, self.check_configuration(q))

    def fossen_matrices(
        self, q: ArrayLike, v: ArrayLike, body: str | None = None
    ) -> FossenMatrices:
        """Fossen's M_RB, M_A, C_RB(nu), C_A(nu_r), D(nu_r), g of one body.

        All at the body's link origin in its link axes, linear first (Fossen 2011,
        eqs. 3.44, 3.46, 6.43, 6.57-6.62, 4.6), from the numpy reference path
        (:meth:`uvms_pin.dynamics.reference.ReferenceDynamics.fossen_matrices`). For
        a body alone in the water ``FossenMatrices.residual(nu_dot, tau)`` is zero
        for the acceleration of :meth:`forward_dynamics`; in a UVMS the joints'
        reactions come on top.

        Args:
            q: Configuration (nq,).
            v: Generalized velocity (nv,).
            body: Link name; None for the vehicle (the root link).

        Raises:
            StateError: for a bad state or an unknown body name.
        """
        q, v = self.check_configuration(q), as_vector("v", v, self.nv)
        return self.reference.fossen_matrices(self.data, q, v, body)

    def reference_terms(
        self, q: ArrayLike, v: ArrayLike, a: ArrayLike
    ) -> tuple[FloatArray, FloatArray, dict[str, FloatArray]]:
        """``(M, h, forces)`` by the numpy reference path (for tests and checks).

        The same quantities as :meth:`mass_matrix`, :meth:`nonlinear_effects` and
        :meth:`hydro_generalized_forces`, computed from :meth:`body_kinematics`
        (per-frame Pinocchio Jacobians), the laws of :mod:`hydrodynamics` and
        :func:`~uvms_pin.dynamics.environment.project` instead of the compiled core
        (:class:`uvms_pin.dynamics.reference.ReferenceDynamics`).
        """
        q = self.check_configuration(q)
        v, a = as_vector("v", v, self.nv), as_vector("a", a, self.nv)
        return self.reference.terms(self.data, q, v, a)

    def body_wrenches(
        self, q: ArrayLike, v: ArrayLike, a: ArrayLike | None = None
    ) -> dict[str, FloatArray]:
        """Environment wrench on each body, in its link frame about its origin.

        Args:
            q: Configuration (nq,).
            v: Generalized velocity (nv,).
            a: Generalized acceleration (nv,); None gives the added-mass term's
                velocity-dependent part only (as if a = 0).

        Returns:
            Term -> array (n_bodies, 6) [N, N m], rows in the order of
            :attr:`bodies`; keys as :meth:`hydro_generalized_forces`.
        """
        q, v = self.check_configuration(q), as_vector("v", v, self.nv)
        a = None if a is None else as_vector("a", a, self.nv)
        return self.reference.body_wrenches(self.data, q, v, a)

    def joint_external_forces(
        self, q: ArrayLike, v: ArrayLike, a: ArrayLike | None = None
    ) -> list[pin.Force]:
        """The environment wrenches as Pinocchio ``fext`` (one Force per joint, LOCAL).

        Gravity is left out: the Pinocchio model's own gravity is (0, 0, -g) when
        :attr:`HydroOptions.gravity` is on and zero otherwise, so
        ``pin.rnea(uvms.model, data, q, v, a, fext)`` equals :meth:`inverse_dynamics`
        and ``pin.aba`` with the same ``fext`` returns ``a``. Use it to feed the
        wrenches to any Pinocchio algorithm.
        """
        q, v = self.check_configuration(q), as_vector("v", v, self.nv)
        a = None if a is None else as_vector("a", a, self.nv)
        return self.reference.joint_external_forces(self.data, q, v, a)

    def potential_energy(self, q: ArrayLike) -> float:
        """Gravity minus buoyancy potential [J]: ``sum_i g (m_i z_Gi - rho V_i z_Bi)``.

        Terms that are off in :attr:`hydro` are left out; zero height is W's origin.
        """
        return self.reference.potential_energy(self.data, self.check_configuration(q))
