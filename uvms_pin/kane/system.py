"""The UVMS by Kane's method (eq. 40.14), independent of Pinocchio.

Same conventions and arguments as :class:`uvms_pin.system.UVMS`
(docs/conventions.md):

* ``q = [p_W (3), quaternion x y z w (4), joint positions]``;
* ``v = [u, v, w, p, q, r, joint rates]``, the paper's generalized speeds (40.1);
* ``tau = [R_C0 (3), T_C0 (3), joint torques]`` (40.11, 40.12).

Kane's equations ``F_r + F_r* = 0`` (40.14), with ``F_r*`` affine in the
accelerations (:mod:`uvms_pin.kane.inertia_forces`), read

    M(q) a + h(q, v) = tau,
    M_rs = -dF_r*/du_dot_s  (rigid and added mass),
    h = -(F_r*(u_dot = 0) + F_r,env)        (env: drag, buoyancy, gravity),

exactly the equation of motion of the Pinocchio path.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import scipy.linalg
from numpy.typing import ArrayLike, NDArray

from hydrodynamics import Fluid
from uvms_pin._arrays import as_configuration, as_vector
from uvms_pin._finite import too_large_message
from uvms_pin.dynamics.options import TERMS, HydroOptions, resolve_environment
from uvms_pin.errors import StateError
from uvms_pin.fluid_choice import fluid_over_file, require_given
from uvms_pin.kane.active_forces import buoyancy_force, control_force, drag_force, gravity_force
from uvms_pin.kane.bodies import WaterBody, water_bodies
from uvms_pin.kane.generalized import GeneralizedForce, MassMatrix
from uvms_pin.kane.inertia_forces import (
    added_mass_force,
    added_mass_matrix,
    rigid_inertia_force,
    rigid_mass_matrix,
)
from uvms_pin.kane.partials import LinkMotion, link_motions
from uvms_pin.kane.tree import KinematicTree, build_tree
from uvms_pin.readers import URDFSource, parse_description, read_urdf, resolve_locked_joints
from uvms_pin.readers.massless import check_massless_bodies

__all__ = ["KaneUVMS", "KaneForces"]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class KaneForces:
    """All generalized forces of one state, with their round-off scales.

    Attributes:
        rigid_inertia: ``F_r*`` of the rigid bodies (eq. 40.10) at the given
            acceleration (inertia-force sign: ``-M_RB a - C_RB v``).
        terms: Environment terms as applied forces (paper's F_r sign), keys
            ``added_mass`` (the added-mass inertia force of eq. 40.2, counted
            with the applied forces as in ``UVMS.hydro_generalized_forces``),
            ``drag``, ``buoyancy``, ``gravity``; terms that are off are zero.
    """

    rigid_inertia: GeneralizedForce
    terms: dict[str, GeneralizedForce]

    @property
    def total(self) -> GeneralizedForce:
        """Sum of the environment terms."""
        out = GeneralizedForce.zero(self.rigid_inertia.value.shape[0])
        for term in TERMS:
            out = out + self.terms[term]
        return out


def _solve_mass_matrix(M: FloatArray, rhs: FloatArray) -> FloatArray:
    """``M^-1 rhs`` by Cholesky; a project error when M or rhs is not finite or M not SPD.

    Raises:
        StateError: when M or rhs holds a non-finite entry (the model's or the state's
            values overflow), or M is not positive-definite at this state.
    """
    if not (np.all(np.isfinite(M)) and np.all(np.isfinite(rhs))):
        raise StateError("Kane path: the mass matrix or the generalized forces overflow at "
                         f"this state (largest entries {np.max(np.abs(M)):.3g} and "
                         f"{np.max(np.abs(rhs)):.3g}): the model's or the state's values "
                         "are too large")
    try:
        return scipy.linalg.cho_solve(scipy.linalg.cho_factor(M), rhs)
    except np.linalg.LinAlgError as exc:
        raise StateError(f"Kane path: the mass matrix is not positive-definite at this state "
                         f"({exc}); a link without inertia on a free axis, or values too "
                         "large for double precision") from exc


class KaneUVMS:
    """Underwater vehicle-manipulator system by Kane's method (no Pinocchio).

    Build it with :meth:`from_urdf`. The API mirrors :class:`uvms_pin.system.UVMS`:
    the same arguments, array layouts, defaults and errors.
    """

    def __init__(
        self, source: URDFSource, tree: KinematicTree, fluid: Fluid, hydro: HydroOptions
    ):
        self._source = source
        self._tree = tree
        self._fluid = fluid
        self._hydro = hydro
        self._bodies = water_bodies(tree, fluid, hydro)

    # ------------------------------------------------------------------ building
    @classmethod
    def from_urdf(
        cls,
        path: str | Path | None = None,
        *,
        fluid: Fluid | None = None,
        hydro: HydroOptions | None = None,
        locked_joints: Sequence[str] | None = None,
        lock_positions: Mapping[str, float] | None = None,
        package_paths: Mapping[str, str | Path] | None = None,
        mesh_volume: str = "mesh",
        xacro_args: Mapping[str, str] | None = None,
        continuous_unlimited: bool = False,
        allow_massless: bool = False,
        trust_xacro: bool = False,
    ) -> KaneUVMS:
        """Load a URDF (or a ``.xacro``) as a floating-base UVMS.

        Args:
            path: URDF file; None for the bundled five-function UVMS.
            fluid: Fluid; each value given replaces the description's, the others
                are the density and current of the URDF's simulator plugin blocks where
                it has them (:mod:`uvms_pin.fluid_choice`), else ``Fluid()``'s defaults
                (rho 1025 kg/m^3, g 9.8 m/s^2, no current).
            hydro: Environment terms; default all on.
            locked_joints: Joints to lock (made fixed at their lock position), besides
                those the file locks (``lower == upper``). None locks ``("claw",)``
                where the URDF has it; ``()`` keeps every joint the file does not lock.
            lock_positions: Positions of locked joints [rad or m]; default 0 clipped
                into the limits.
            package_paths: Package roots for ``package://`` mesh files, name -> folder.
            mesh_volume: ``"mesh"`` (closed meshes) or ``"hull"`` (convex hulls).
            xacro_args: Arguments of a ``.xacro`` file, name -> value (``--arg name:=value``).
            continuous_unlimited: Read a revolute joint without ``<limit>`` as continuous
                (urdfdom refuses it; ``--continuous-unlimited``).
            allow_massless: Accept a body with a shape in the water and no mass
                (:mod:`uvms_pin.readers.massless`).
            trust_xacro: Evaluate a ``.xacro`` file's expressions with Python (any
                code) instead of the safe evaluator (``--trust-xacro``).

        Raises:
            URDFError: (and subclasses) for a missing, unsafe or invalid file,
                naming the file, link or joint.
        """
        source = read_urdf(path, xacro_args=xacro_args, package_paths=package_paths,
                           trust_xacro=trust_xacro)
        description = parse_description(source, package_paths=package_paths,
                                        mesh_volume=mesh_volume,
                                        continuous_unlimited=continuous_unlimited)
        # the values given, the URDF's plugin blocks' for the others, else the defaults
        resolve_environment(fluid, hydro)  # the type checks (None: nothing given)
        fluid = fluid_over_file(fluid, description.hydro_parameters.fluid).fluid
        fluid, hydro = resolve_environment(fluid, hydro)
        check_massless_bodies(description,
                              resolve_locked_joints(description, locked_joints, lock_positions),
                              allow_massless=allow_massless)
        tree = build_tree(
            source, description, locked_joints=locked_joints, lock_positions=lock_positions
        )
        return cls(source, tree, fluid, hydro)

    def with_options(
        self, *, fluid: Fluid | None = None, hydro: HydroOptions | None = None
    ) -> KaneUVMS:
        """The same system with another fluid and/or other hydrodynamic options.

        The values of ``fluid`` that were given replace this system's; the others stay
        (``Fluid()`` is refused, as by :meth:`uvms_pin.system.UVMS.with_options`).
        """
        if isinstance(fluid, Fluid):
            fluid = require_given(fluid).over(self._fluid)
        fluid, hydro = resolve_environment(
            self._fluid if fluid is None else fluid, self._hydro if hydro is None else hydro
        )
        return KaneUVMS(self._source, self._tree, fluid, hydro)

    # ---------------------------------------------------------------- properties
    @property
    def source(self) -> URDFSource:
        """The checked URDF document."""
        return self._source

    @property
    def tree(self) -> KinematicTree:
        """The kinematic tree (links depth first, joints, locked joints)."""
        return self._tree

    @property
    def bodies(self) -> tuple[WaterBody, ...]:
        """The links in the water with their hydrodynamic descriptions."""
        return self._bodies

    @property
    def nq(self) -> int:
        """Size of q: 7 + number of joints."""
        return self._tree.nq

    @property
    def nv(self) -> int:
        """Size of v, a and tau: 6 + number of joints."""
        return self._tree.nv

    @property
    def fluid(self) -> Fluid:
        """The fluid."""
        return self._fluid

    @property
    def hydro(self) -> HydroOptions:
        """The hydrodynamic options."""
        return self._hydro

    @property
    def path(self) -> Path | None:
        """The URDF file."""
        return self._source.path

    @property
    def joint_names(self) -> tuple[str, ...]:
        """Movable joints in the order of q[7:] and v[6:] (Pinocchio's order)."""
        return self._tree.joint_names

    @property
    def locked_joints(self) -> dict[str, float]:
        """Locked joints and their positions [rad or m]."""
        return dict(self._tree.locked_joints)

    @property
    def joint_lower_limits(self) -> FloatArray:
        """Lower limits of q[7:] [rad or m] (-inf for continuous joints)."""
        return self._tree.lower_limits.copy()

    @property
    def joint_upper_limits(self) -> FloatArray:
        """Upper limits of q[7:] [rad or m] (+inf for continuous joints)."""
        return self._tree.upper_limits.copy()

    @property
    def total_mass(self) -> float:
        """Rigid mass of the whole system [kg]."""
        return float(sum(link.mass for link in self._tree.links))

    @property
    def total_volume(self) -> float:
        """Displaced volume of the whole system [m^3]."""
        return float(sum(body.hydro.volume for body in self._bodies))

    # ------------------------------------------------------------- state helpers
    def neutral(self) -> FloatArray:
        """Configuration at the origin, level, all joints at 0 (clipped into limits)."""
        q = np.zeros(self.nq)
        q[6] = 1.0
        q[7:] = np.clip(0.0, self._tree.lower_limits, self._tree.upper_limits)
        return q

    def check_configuration(self, q: ArrayLike) -> FloatArray:
        """``q`` as a checked array (normalized quaternion); raises StateError."""
        return as_configuration(q, self.nq)

    def _q(self, q: ArrayLike) -> FloatArray:
        return as_configuration(q, self.nq)

    def _v(self, v: ArrayLike, name: str = "v") -> FloatArray:
        return as_vector(name, v, self.nv)

    @staticmethod
    def _check_finite(values: Sequence[ArrayLike], **inputs: ArrayLike) -> None:
        """Raise StateError naming the largest input when a result is not finite."""
        for value in values:
            if not np.all(np.isfinite(value)):
                raise StateError(too_large_message(**inputs))

    def _current(self) -> FloatArray:
        if self._hydro.current:
            return np.asarray(self._fluid.current, dtype=np.float64)
        return np.zeros(3)

    # -------------------------------------------------------------- kinematics
    def link_motions(self, q: ArrayLike, v: ArrayLike) -> tuple[LinkMotion, ...]:
        """Pose, partial velocities and their rates of every link.

        In the order of ``tree.links``; W axes, positions relative to the vehicle
        origin ``q[:3]``.
        """
        q, v = self._q(q), self._v(v)
        with np.errstate(over="ignore", invalid="ignore"):
            motions = link_motions(self._tree, q, v)
        self._check_finite([x for m in motions for x in (m.R_WL, m.p_WL, m.Omega, m.Omega_dot,
                                                          m.omega_W, m.alpha_bias_W)],
                           q=q, v=v)
        return motions

    def link_placements(self, q: ArrayLike) -> dict[str, tuple[FloatArray, FloatArray]]:
        """Pose of every link in W.

        Args:
            q: Configuration (nq,).

        Returns:
            Link name -> ``(R_WL (3, 3), p_WL (3,) [m])``.
        """
        q = self._q(q)
        motions = link_motions(self._tree, q, np.zeros(self.nv))
        return {
            link.name: (m.R_WL, q[:3] + m.p_WL) for link, m in zip(self._tree.links, motions)
        }

    # ------------------------------------------------------------------ forces
    def _forces(
        self, motions: tuple[LinkMotion, ...], a: FloatArray | None
    ) -> KaneForces:
        nv = self.nv
        v_c = self._current()
        terms = {t: GeneralizedForce.zero(nv) for t in TERMS}
        with np.errstate(over="ignore", invalid="ignore"):  # overflow: StateError by the caller
            return self._forces_of(motions, a, terms, v_c)

    def _forces_of(self, motions: tuple[LinkMotion, ...], a: FloatArray | None,
                   terms: dict[str, GeneralizedForce], v_c: FloatArray) -> KaneForces:
        nv, hydro = self.nv, self._hydro
        if hydro.added_mass:
            terms["added_mass"] = added_mass_force(self._bodies, motions, v_c, nv, a)
        if hydro.drag:
            terms["drag"] = drag_force(self._bodies, motions, v_c, nv)
        if hydro.buoyancy:
            terms["buoyancy"] = buoyancy_force(self._bodies, motions, self._fluid, nv)
        if hydro.gravity:
            terms["gravity"] = gravity_force(self._tree, motions, self._fluid.g)
        return KaneForces(rigid_inertia_force(self._tree, motions, a), terms)

    def kane_forces(self, q: ArrayLike, v: ArrayLike, a: ArrayLike | None = None) -> KaneForces:
        """Every generalized force of eq. 40.13 at (q, v, a), with round-off scales.

        Args:
            q: Configuration (nq,).
            v: Generalized velocity (nv,) [m/s, rad/s].
            a: Generalized acceleration (nv,); None for zero.
        """
        q, v = self._q(q), self._v(v)
        a = None if a is None else self._v(a, "a")
        forces = self._forces(link_motions(self._tree, q, v), a)
        inputs = {"q": q, "v": v} if a is None else {"q": q, "v": v, "a": a}
        self._check_finite([forces.rigid_inertia.value, forces.total.value,
                            *(t.value for t in forces.terms.values())], **inputs)
        return forces

    def control_forces(self, q: ArrayLike, tau: ArrayLike) -> FloatArray:
        """``F_r`` of the thrust and joint torques ``tau`` through the partial velocities.

        Equal to ``tau`` (to round-off) when the velocity layout is the one of
        docs/conventions.md: the check of eqs. 40.11-40.13.

        Args:
            q: Configuration (nq,).
            tau: ``[R_C0, T_C0, joint torques]`` (nv,) [N, N m].
        """
        q, tau = self._q(q), self._v(tau, "tau")
        with np.errstate(over="ignore", invalid="ignore"):
            out = control_force(self._tree, link_motions(self._tree, q, np.zeros(self.nv)), tau)
        self._check_finite([out], q=q, tau=tau)
        return out

    # ---------------------------------------------------------------- dynamics
    def rigid_mass_matrix(self, q: ArrayLike) -> FloatArray:
        """Rigid-body mass matrix M_RB(q), shape (nv, nv)."""
        q = self._q(q)
        with np.errstate(over="ignore", invalid="ignore"):
            M = rigid_mass_matrix(self._tree, link_motions(self._tree, q, np.zeros(self.nv)))
        self._check_finite([M.value], q=q)
        return M.value

    def _mass_matrix(self, motions: tuple[LinkMotion, ...]) -> MassMatrix:
        M = rigid_mass_matrix(self._tree, motions)
        if self._hydro.added_mass:
            M = M + added_mass_matrix(self._bodies, motions, self.nv)
        return M

    def mass_matrix(self, q: ArrayLike) -> FloatArray:
        """Mass matrix ``M = -dF*/du_dot`` (rigid plus added mass), shape (nv, nv).

        Symmetric positive-definite; units [kg], [kg m], [kg m^2] by block.
        """
        return self.mass_matrix_with_scale(q).value

    def mass_matrix_with_scale(self, q: ArrayLike) -> MassMatrix:
        """The mass matrix and its round-off scale (see :mod:`uvms_pin.kane.generalized`)."""
        q = self._q(q)
        with np.errstate(over="ignore", invalid="ignore"):
            M = self._mass_matrix(link_motions(self._tree, q, np.zeros(self.nv)))
        self._check_finite([M.value], q=q)
        return M

    def _nonlinear(self, motions: tuple[LinkMotion, ...]) -> GeneralizedForce:
        forces = self._forces(motions, None)
        return -(forces.rigid_inertia + forces.total)

    def nonlinear_effects(self, q: ArrayLike, v: ArrayLike) -> FloatArray:
        """``h(q, v) = -(F*(a = 0) + F_env)``: everything in ``M a + h = tau`` but ``M a``.

        Args:
            q: Configuration (nq,).
            v: Generalized velocity (nv,) [m/s, rad/s].

        Returns:
            h, shape (nv,) [N, N m].
        """
        return self.nonlinear_effects_with_scale(q, v).value

    def nonlinear_effects_with_scale(self, q: ArrayLike, v: ArrayLike) -> GeneralizedForce:
        """``h(q, v)`` and its round-off scale (see :mod:`uvms_pin.kane.generalized`)."""
        q, v = self._q(q), self._v(v)
        with np.errstate(over="ignore", invalid="ignore"):
            h = self._nonlinear(link_motions(self._tree, q, v))
        self._check_finite([h.value], q=q, v=v)
        return h

    def forward_dynamics(self, q: ArrayLike, v: ArrayLike, tau: ArrayLike) -> FloatArray:
        """Generalized acceleration solving ``F_r + F_r* = 0`` (eq. 40.14), shape (nv,).

        ``M a = F_control + F_env + F*(a = 0)``, the control forces projected from
        tau through the partial velocities.

        Args:
            q: Configuration (nq,).
            v: Generalized velocity (nv,) [m/s, rad/s].
            tau: Generalized force (nv,) [N, N m].
        """
        q, v, tau = self._q(q), self._v(v), self._v(tau, "tau")
        with np.errstate(over="ignore", invalid="ignore"):
            motions = link_motions(self._tree, q, v)
            M = self._mass_matrix(motions).value
            rhs = control_force(self._tree, motions, tau) - self._nonlinear(motions).value
        self._check_finite([M, rhs], q=q, v=v, tau=tau)
        a = _solve_mass_matrix(M, rhs)
        self._check_finite([a], q=q, v=v, tau=tau)
        return a

    def inverse_dynamics(self, q: ArrayLike, v: ArrayLike, a: ArrayLike) -> FloatArray:
        """Generalized force ``tau = -(F*(a) + F_env)`` that produces acceleration a."""
        q, v, a = self._q(q), self._v(v), self._v(a, "a")
        forces = self._forces(link_motions(self._tree, q, v), a)
        with np.errstate(over="ignore", invalid="ignore"):
            tau = -(forces.rigid_inertia.value + forces.total.value)
        self._check_finite([tau], q=q, v=v, a=a)
        return tau

    def generalized_forces(
        self, q: ArrayLike, v: ArrayLike, a: ArrayLike
    ) -> dict[str, FloatArray]:
        """Generalized forces of the environment, as applied forces (paper's F_r sign).

        Args:
            q: Configuration (nq,).
            v: Generalized velocity (nv,).
            a: Generalized acceleration (nv,) (the added-mass term depends on it).

        Returns:
            ``{"added_mass", "drag", "buoyancy", "gravity", "total"}`` -> (nv,)
            arrays [N, N m]; ``M_RB a + C_RB v = tau + total``. Same meaning as
            ``UVMS.hydro_generalized_forces``.
        """
        forces = self.kane_forces(q, v, a)
        out = {term: forces.terms[term].value for term in TERMS}
        out["total"] = forces.total.value
        return out

    def __repr__(self) -> str:
        name = self._tree.robot_name or "uvms"
        return (
            f"KaneUVMS({name!r}, nq={self.nq}, nv={self.nv}, bodies={len(self._bodies)}, "
            f"terms={self._hydro.enabled_terms})"
        )
