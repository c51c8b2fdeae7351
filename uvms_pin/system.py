"""The UVMS: a floating-base Pinocchio model with hydrodynamics, for controllers.

Equation of motion (docs/conventions.md, docs/design.md; SI units):

    M(q) a + h(q, v) = tau

* ``q = [p_W (3), quaternion x y z w (4), joint positions]``, the vehicle pose in
  the world frame W (z up);
* ``v = [u, v, w, p, q, r, joint rates]``, the vehicle twist in its body frame
  {0} then the joint rates: the paper's generalized speeds (eq. 40.1);
* ``tau = [R_C0 (3), T_C0 (3), joint torques]``: the thruster resultant in {0}
  (eq. 40.11) and the joint torques (eq. 40.12);
* ``M = M_RB + sum_i J_i^T M_A,i J_i`` includes the added mass;
* ``h`` holds everything else: rigid Coriolis and centrifugal terms, the
  added-mass velocity terms, drag, gravity and buoyancy.
"""

from __future__ import annotations

import functools
import threading
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any, NoReturn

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
from uvms_pin._arrays import (
    QUATERNION_TOLERANCE,
    UNIT_EXACT,
    as_configuration,
    as_float_array,
    as_vector,
)
from uvms_pin._finite import too_large_message
from uvms_pin._threads import check_threads
from uvms_pin.dynamics.body_arrays import BodyArrays
from uvms_pin.dynamics.environment import environment_wrenches, project
from uvms_pin.dynamics.fast import FastDynamics
from uvms_pin.dynamics.fossen import FossenMatrices
from uvms_pin.dynamics.kinematics import BodyKinematics, body_kinematics
from uvms_pin.dynamics.options import TERMS, HydroOptions, resolve_environment
from uvms_pin.errors import StateError, UVMSError
from uvms_pin.fluid_choice import fluid_over_file, require_given
from uvms_pin.model import BodyTable, PinocchioBuild, build_body_table, build_pinocchio_model
from uvms_pin.native import NOT_FINITE, NOT_POSITIVE_DEFINITE
from uvms_pin.urdf import (
    DEFAULT_LOCKED_JOINTS,
    URDFDescription,
    URDFSource,
    parse_description,
    parse_urdf_text,
    read_urdf,
    resolve_locked_joints,
)
from uvms_pin.urdf.massless import check_massless_bodies
from uvms_pin.urdf.thrusters import ThrusterSpec

__all__ = ["UVMS", "HybridSolution", "DEFAULT_LOCKED_JOINTS"]

FloatArray = NDArray[np.float64]


VEHICLE_DOF = 6


@dataclass(frozen=True)
class HybridSolution:
    """Result of :meth:`UVMS.prescribed_joint_dynamics`.

    Attributes:
        a: Full generalized acceleration (nv,): vehicle body-frame acceleration
            [m/s^2, rad/s^2] then the prescribed joint accelerations.
        tau: Full generalized force (nv,): the given thrust then the joint
            torques [N m or N] that realize the prescribed motion.
    """

    a: FloatArray
    tau: FloatArray

    @property
    def vehicle_acceleration(self) -> FloatArray:
        """a[:6]: vehicle body-frame acceleration [m/s^2, rad/s^2]."""
        return self.a[:VEHICLE_DOF]

    @property
    def joint_torques(self) -> FloatArray:
        """tau[6:]: joint torques [N m] (or forces [N] for prismatic joints)."""
        return self.tau[VEHICLE_DOF:]



def _model_method(method: Callable[..., FloatArray]) -> Any:
    """A method that was static before: on the class it raises a one-line StateError.

    ``UVMS.tau_from_thrust(R, T, joints)`` (the old static use) would otherwise bind
    the arguments one place off and fail with a confusing TypeError.
    """

    class _Descriptor:
        def __set_name__(self, owner: type, name: str) -> None:
            self.name = name

        def __get__(self, instance: object, owner: type | None = None) -> Any:
            if instance is not None:
                return method.__get__(instance, owner)

            @functools.wraps(method)
            def static_use(*args: object, **kwargs: object) -> NoReturn:
                raise StateError(f"{self.name} is a method of a model now (it checks the "
                                 f"joint count): call uvms.{self.name}(R_C0, T_C0, "
                                 f"joint_torques) on a UVMS, not UVMS.{self.name}(...)")

            return static_use

    return _Descriptor()


class UVMS:
    """Underwater vehicle-manipulator system: Pinocchio dynamics plus hydrodynamics.

    Build it with :meth:`from_urdf`. All methods take and return SI arrays laid
    out as in the module docstring; inputs are checked and bad ones raise
    :class:`uvms_pin.StateError`. Any array-like converts exactly (views of any
    strides, float32, integers, lists, tuples give the result of a contiguous
    float64 copy); a result that would not be finite raises StateError naming
    the input that is too large.

    Thread safety: one ``UVMS`` may be shared by several threads; every method,
    the batch methods, :meth:`rollout` and :func:`uvms_pin.sim.simulate` give the
    serial results.
    Each thread computes in its own native core, workspace and Pinocchio data
    (:attr:`data` is the calling thread's), made on its first call; the compiled
    code releases the GIL, so single calls from several threads run in parallel.
    The object is otherwise read-only after construction.
    """

    def __init__(
        self,
        description: URDFDescription,
        build: PinocchioBuild,
        bodies: BodyTable,
        fluid: Fluid,
        hydro: HydroOptions,
        fluid_sources: Mapping[str, str] | None = None,
    ):
        self._description = description
        self._fluid_sources = dict(fluid_sources or dict.fromkeys(("rho", "g", "current"),
                                                                  "given"))
        self._build = build
        self._model = build.model
        self._local = threading.local()  # per thread: the Pinocchio data
        self._bodies = bodies
        self._arrays = BodyArrays.from_table(bodies)
        self._fluid = fluid
        self._hydro = hydro
        self._fast = FastDynamics(self._model, self._arrays, fluid, hydro)
        self._core = self._fast.core  # the compiled core (its calls are thread-safe)
        self._nv = self._model.nv
        self._zero_v = np.zeros(self._model.nv)
        self._zero_thrust = np.zeros(VEHICLE_DOF)
        self._q_shape = (self._model.nq,)
        self._v_shape = (self._model.nv,)
        if self._model.joints[1].nv != VEHICLE_DOF:
            raise UVMSError("internal: the first joint is not the free flyer")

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
    ) -> UVMS:
        """Load a URDF (or a ``.xacro``) as a floating-base UVMS.

        Args:
            path: URDF file; None for the bundled five-function UVMS
                (``urdf/uvms_five_function.urdf``).
            fluid: Fluid; each value given (``Fluid(current=...)`` gives only the
                current) replaces the description's; the others are the density and
                current of the URDF's simulator plugin blocks where it has them
                (:mod:`uvms_pin.fluid_choice`), else ``Fluid()``'s defaults (rho
                1025 kg/m^3, g 9.8 m/s^2, no current). :attr:`fluid_sources` says
                where each value came from.
            hydro: Environment terms; default all on.
            locked_joints: Joints to lock (Pinocchio reduced model). None locks
                :data:`DEFAULT_LOCKED_JOINTS` where the URDF has them (the claw of
                the bundled model); pass ``()`` to keep every joint.
            lock_positions: Positions of locked joints [rad or m]; default 0 clipped
                into the limits.
            package_paths: Package roots for ``package://`` mesh files, name -> folder;
                the URDF's folder and an installed ``example-robot-data`` serve too.
            mesh_volume: ``"mesh"``: a collision mesh must be closed (after repair);
                ``"hull"``: its convex hull is used (docs/urdf.md).
            xacro_args: Arguments of a ``.xacro`` file, name -> value (``--arg name:=value``).
            continuous_unlimited: Read a revolute joint without ``<limit>`` as continuous
                (urdfdom refuses it; ``--continuous-unlimited``).
            allow_massless: Accept a body with a shape in the water and no mass (a
                link without ``<inertial>``): it gets buoyancy and added mass and no
                weight (:mod:`uvms_pin.urdf.massless`; ``--allow-massless``).
            trust_xacro: Evaluate a ``.xacro`` file's expressions with the xacro
                package's Python ``eval`` (any code) instead of the safe evaluator
                (``--trust-xacro``; docs/urdf.md): only for a file you trust.

        Raises:
            URDFError: (and subclasses) for a missing, unsafe or invalid file,
                naming the file, link or joint.
        """
        source = read_urdf(path, xacro_args=xacro_args, package_paths=package_paths,
                           trust_xacro=trust_xacro)
        return cls._from_source(source, fluid, hydro, locked_joints, lock_positions,
                                package_paths, mesh_volume, continuous_unlimited,
                                allow_massless=allow_massless)

    @classmethod
    def from_urdf_text(
        cls,
        text: str,
        *,
        fluid: Fluid | None = None,
        hydro: HydroOptions | None = None,
        locked_joints: Sequence[str] | None = None,
        lock_positions: Mapping[str, float] | None = None,
        package_paths: Mapping[str, str | Path] | None = None,
        mesh_volume: str = "mesh",
        continuous_unlimited: bool = False,
        mesh_dirs: Sequence[str | Path] = (),
        allow_massless: bool = False,
    ) -> UVMS:
        """Like :meth:`from_urdf`, from URDF text instead of a file (same checks).

        Relative mesh paths are looked up in ``mesh_dirs`` (text has no folder).
        """
        return cls._from_source(parse_urdf_text(text), fluid, hydro, locked_joints,
                                lock_positions, package_paths, mesh_volume,
                                continuous_unlimited, mesh_dirs, allow_massless=allow_massless)

    @classmethod
    def _from_source(
        cls,
        source: URDFSource,
        fluid: Fluid | None,
        hydro: HydroOptions | None,
        locked_joints: Sequence[str] | None,
        lock_positions: Mapping[str, float] | None,
        package_paths: Mapping[str, str | Path] | None = None,
        mesh_volume: str = "mesh",
        continuous_unlimited: bool = False,
        mesh_dirs: Sequence[str | Path] = (),
        *,
        allow_massless: bool = False,
    ) -> UVMS:
        description = parse_description(source, package_paths=package_paths,
                                        mesh_volume=mesh_volume,
                                        continuous_unlimited=continuous_unlimited,
                                        mesh_dirs=mesh_dirs)
        # the values given, the URDF's plugin blocks' for the others, else the defaults
        resolve_environment(fluid, hydro)  # the type checks (None: nothing given)
        choice = fluid_over_file(fluid, description.hydro_parameters.fluid)
        fluid, hydro = resolve_environment(choice.fluid, hydro)
        locked = resolve_locked_joints(description, locked_joints, lock_positions)
        check_massless_bodies(description, locked, allow_massless=allow_massless)
        build = build_pinocchio_model(
            description, gravity=fluid.g if hydro.gravity else 0.0, locked_joints=locked)
        bodies = build_body_table(
            description,
            build.model,
            fluid,
            drag_order=hydro.drag_order,
            cuboid_method=hydro.cuboid_drag,
            exact_lines=hydro.exact_line_drag,
        )
        sources = {"rho": choice.rho_source, "g": choice.g_source,
                   "current": choice.current_source}
        return cls(description, build, bodies, fluid, hydro, sources)

    def with_options(
        self, *, fluid: Fluid | None = None, hydro: HydroOptions | None = None
    ) -> UVMS:
        """The same system with another fluid and/or other hydrodynamic options.

        The values of ``fluid`` that were given replace this system's; the others stay
        (``Fluid()``, which gives none, is refused: :func:`uvms_pin.fluid_choice.require_given`).
        """
        sources = dict(self._fluid_sources)
        if fluid is not None:
            require_given(fluid)
            sources.update(dict.fromkeys(fluid.given, "given"))
            fluid = fluid.over(Fluid(rho=self._fluid.rho, g=self._fluid.g,
                                     current=self._fluid.current))
        fluid, hydro = resolve_environment(
            self._fluid if fluid is None else fluid, self._hydro if hydro is None else hydro
        )
        build = build_pinocchio_model(
            self._description,
            gravity=fluid.g if hydro.gravity else 0.0,
            locked_joints=self._build.locked_joints,
        )
        bodies = build_body_table(
            self._description, build.model, fluid, drag_order=hydro.drag_order,
            cuboid_method=hydro.cuboid_drag, exact_lines=hydro.exact_line_drag,
        )
        return UVMS(self._description, build, bodies, fluid, hydro, sources)

    # ---------------------------------------------------------------- properties
    @property
    def model(self) -> pin.Model:
        """The Pinocchio model (rigid bodies only; added mass is not in it)."""
        return self._model

    @property
    def data(self) -> pin.Data:
        """The calling thread's Pinocchio data (overwritten by that thread's next call).

        Each thread has its own (made on first use), so threads never see each
        other's intermediate results. The compiled paths (dynamics, batches,
        simulation) do not use it; the Pinocchio-based ones (kinematics, the
        reference terms, energies) do.
        """
        return self._thread_data()

    def _thread_data(self) -> pin.Data:
        try:
            return self._local.data  # type: ignore[no-any-return]
        except AttributeError:
            self._local.data = self._model.createData()
            return self._local.data  # type: ignore[no-any-return]

    @property
    def nq(self) -> int:
        """Size of q: 7 + number of joints."""
        return int(self._model.nq)

    @property
    def nv(self) -> int:
        """Size of v, a and tau: 6 + number of joints."""
        return int(self._model.nv)

    @property
    def fluid(self) -> Fluid:
        """The fluid."""
        return self._fluid

    @property
    def fluid_sources(self) -> dict[str, str]:
        """Where each value of :attr:`fluid` came from: ``rho``, ``g``, ``current`` -> text.

        ``"given"`` (the ``fluid`` argument), a plugin block of the description (e.g.
        ``"UUV Simulator <fluid_density>"``), or a default.
        """
        return dict(self._fluid_sources)

    @property
    def hydro(self) -> HydroOptions:
        """The hydrodynamic options."""
        return self._hydro

    @property
    def bodies(self) -> BodyTable:
        """The body table: shape, volume, center of buoyancy, added mass, C_D per link."""
        return self._bodies

    @property
    def description(self) -> URDFDescription:
        """The validated URDF."""
        return self._description

    @property
    def path(self) -> Path | None:
        """The URDF file."""
        return self._description.source.path

    @property
    def joint_names(self) -> tuple[str, ...]:
        """Movable joints in the order of q[7:] and v[6:]."""
        return tuple(str(n) for n in self._model.names[2:])

    @property
    def locked_joints(self) -> dict[str, float]:
        """Locked joints and their positions."""
        return dict(self._build.locked_joints)

    @property
    def joint_lower_limits(self) -> FloatArray:
        """Lower limits of q[7:] [rad or m] (-inf for continuous joints)."""
        return np.array([self._description.joints[n].lower for n in self.joint_names])

    @property
    def joint_upper_limits(self) -> FloatArray:
        """Upper limits of q[7:] [rad or m] (+inf for continuous joints)."""
        return np.array([self._description.joints[n].upper for n in self.joint_names])

    @property
    def total_mass(self) -> float:
        """Rigid mass of the whole system [kg]."""
        return float(sum(inertia.mass for inertia in self._model.inertias))

    @property
    def total_volume(self) -> float:
        """Displaced volume of the whole system [m^3]."""
        return self._bodies.total_volume

    # ------------------------------------------------------------- state helpers
    def neutral(self) -> FloatArray:
        """Configuration at the origin, level, all joints at 0 (clipped into limits)."""
        q = pin.neutral(self._model)
        q[7:] = np.clip(0.0, self.joint_lower_limits, self.joint_upper_limits)
        return q

    def check_configuration(self, q: ArrayLike) -> FloatArray:
        """``q`` as a checked array (normalized quaternion); raises StateError."""
        return as_configuration(q, self.nq)

    def _q(self, q: ArrayLike) -> FloatArray:
        return as_configuration(q, self.nq)

    def _v(self, v: ArrayLike, name: str = "v") -> FloatArray:
        return as_vector(name, v, self.nv)

    def integrate(self, q: ArrayLike, dv: ArrayLike) -> FloatArray:
        """``q (+) dv`` on the configuration manifold (Pinocchio's ``integrate``)."""
        q, dv = self._q(q), self._v(dv, "dv")
        out = pin.integrate(self._model, q, dv)
        self._check_finite((out,), q=q, dv=dv)
        return out

    def difference(self, q0: ArrayLike, q1: ArrayLike) -> FloatArray:
        """Tangent vector dv with ``q0 (+) dv = q1`` (Pinocchio's ``difference``)."""
        q0, q1 = self._q(q0), self._q(q1)
        out = pin.difference(self._model, q0, q1)
        self._check_finite((out,), q0=q0, q1=q1)
        return out

    @_model_method
    def tau_from_thrust(
        self, R_C0: ArrayLike, T_C0: ArrayLike, joint_torques: ArrayLike
    ) -> FloatArray:
        """Assemble tau from the thruster resultant and the joint torques.

        A method of the model (it was a static method before issue 18): it checks that
        ``joint_torques`` has one entry per joint of this model. Called on the class
        (``UVMS.tau_from_thrust(...)``) it raises :class:`StateError` saying so.

        Args:
            R_C0: Thruster force resultant in the vehicle frame {0} [N], (3,), eq. 40.11.
            T_C0: Thruster moment resultant about {0}'s origin, in {0} [N m], (3,), eq. 40.11.
            joint_torques: Joint torques T_Ci [N m] (forces [N] for prismatic joints),
                eq. 40.12, shape (nv - 6,).

        Returns:
            tau = [R_C0, T_C0, joint torques], shape (nv,).

        Raises:
            StateError: when an argument has the wrong size (naming it and the model's
                joint count) or is not finite.
        """
        R = as_vector("R_C0", R_C0, 3)
        T = as_vector("T_C0", T_C0, 3)
        n_joints = self.nv - 6
        joints = as_float_array("joint_torques", joint_torques)
        if joints.ndim != 1:
            raise StateError(f"joint_torques must be a 1-D array of {n_joints} torques, got "
                             f"shape {joints.shape}")
        if joints.size != n_joints:
            raise StateError(f"joint_torques: this model has {n_joints} joints "
                             f"({', '.join(self.joint_names)}), got {joints.size} torques")
        joints = as_vector("joint_torques", joints, n_joints)
        return np.concatenate([R, T, joints])

    # --------------------------------------------------------------- thrusters
    @property
    def thrusters(self) -> tuple[ThrusterSpec, ...]:
        """The model's thrusters (the URDF's ``<thruster>`` elements), in order."""
        return self._description.thrusters

    def _thruster_table(self) -> tuple[list[tuple[int, FloatArray]], FloatArray | None]:
        """Per thruster (frame id, unit wrench at the link origin in the link frame).

        The second item is the constant (nv, n) matrix when every thruster is on the
        vehicle (root) link, else None. Built once (a benign race: same result).
        """
        try:
            return self._thruster_cache  # type: ignore[has-type, no-any-return]
        except AttributeError:
            pass
        model = self._model
        table = []
        on_vehicle = True
        for spec in self.thrusters:
            fid = model.getFrameId(spec.link, pin.BODY)
            if fid >= len(model.frames):
                raise UVMSError(f"thruster '{spec.name}': link '{spec.link}' is not in the "
                                "Pinocchio model")
            frame = model.frames[fid]
            d_L, p_L = np.array(spec.axis), np.array(spec.xyz)
            table.append((fid, np.concatenate([d_L, np.cross(p_L, d_L)])))
            on_vehicle &= int(frame.parentJoint) == 1
        constant = None
        if on_vehicle and table:
            constant = self._thruster_columns(table, pin.neutral(model))
        self._thruster_cache = (table, constant)
        return self._thruster_cache

    def _thruster_columns(self, table: list[tuple[int, FloatArray]], q: FloatArray
                          ) -> FloatArray:
        model, data = self._model, self._thread_data()
        pin.computeJointJacobians(model, data, q)
        pin.updateFramePlacements(model, data)
        B = np.empty((self.nv, len(table)))
        for k, (fid, w_L) in enumerate(table):
            B[:, k] = pin.getFrameJacobian(model, data, fid, pin.LOCAL).T @ w_L
        return B

    def thruster_generalized_matrix(self, q: ArrayLike) -> FloatArray:
        """Generalized force of a unit force of each thruster, shape (nv, n_thrusters).

        Column k is ``J_k(q)^T [d_k; p_k x d_k]``: the thruster's force ``f_k d_k`` at
        ``p_k`` (both in its link frame L) as a wrench about L's origin, projected
        through L's LOCAL Jacobian (the principle of virtual work, as every body
        wrench, docs/design.md), so ``tau = B(q) f`` [N, N m] for forces f [N]. Its
        first six rows are :meth:`thruster_matrix`; the others are the joint torques a
        thruster on an arm link produces. For thrusters on the vehicle link only, B
        does not depend on q (it is computed once).
        """
        table, constant = self._thruster_table()
        if constant is not None:
            self._q(q)
            return constant.copy()
        if not table:
            return np.zeros((self.nv, 0))
        return self._thruster_columns(table, self._q(q))

    def thruster_matrix(self, q: ArrayLike) -> FloatArray:
        """Thrust configuration matrix, shape (6, n_thrusters), in the vehicle frame {0}.

        ``[R_C0; T_C0] = T(q) f``: the resultant force and moment about {0}'s origin
        (eq. 40.11) of thruster forces f [N]; column k of a vehicle-mounted thruster
        is ``[d_k; p_k x d_k]`` (the thrust configuration matrix of Fossen 2011,
        *Handbook of Marine Craft Hydrodynamics and Motion Control*, ch. 11, with
        d_k the unit direction and p_k the position of thruster k); a thruster on an
        arm link is projected through its Jacobian (:meth:`thruster_generalized_matrix`).
        """
        return self.thruster_generalized_matrix(q)[:6]

    # -------------------------------------------------------------- kinematics
    def body_kinematics(self, q: ArrayLike, v: ArrayLike) -> BodyKinematics:
        """Pose, LOCAL twist, J_dot v and LOCAL Jacobian of every body."""
        q, v = self._q(q), self._v(v)
        kin = body_kinematics(self._model, self._thread_data(), self._arrays, q, v)
        self._check_finite((kin.p_WL, kin.J_L, kin.nu_L, kin.a_bias_L), q=q, v=v)
        return kin

    # ---------------------------------------------------------------- dynamics
    def rigid_mass_matrix(self, q: ArrayLike) -> FloatArray:
        """Rigid-body mass matrix M_RB(q) (CRBA), shape (nv, nv)."""
        q = self._q(q)
        M = pin.crba(self._model, self._thread_data(), q)
        self._check_finite((M,), q=q)
        return np.triu(M) + np.triu(M, 1).T

    def _check_finite(self, results: Sequence[ArrayLike], **inputs: ArrayLike) -> None:
        """Raise StateError naming the largest input when a result is not finite."""
        for out in results:
            arr = np.asarray(out)
            with np.errstate(over="ignore", invalid="ignore"):
                total = float(arr.sum())  # finite sum: every entry is finite
            if total - total != 0.0 and not np.all(np.isfinite(arr)):
                raise StateError(too_large_message(**inputs))

    @staticmethod
    def _checked_result(out: Any) -> Any:
        """``out`` of a compiled call on checked inputs (which the core cannot refuse)."""
        if out is None:  # pragma: no cover - the checks raise first
            raise UVMSError("internal: a checked state was refused by the compiled core")
        return out

    def _forces_at_zero_acceleration(self, q: ArrayLike, v: ArrayLike) -> FloatArray:
        """The per-term generalized forces at (q, v, a = 0), (5, nv) [N, N m].

        Rows: added mass (its velocity terms and ``-M_A J_dot v``), drag, buoyancy,
        gravity (applied-force sign, as ``TERMS``), and the rigid ``C_RB(v) v``. Arrays
        the compiled core can read go straight to it (it checks finiteness and the
        quaternion); anything else, or a state it refuses, goes through the full
        checks (which raise StateError, convert, or normalize a nearly-unit
        quaternion) and is evaluated again.
        """
        fast = self._fast
        terms = fast.terms_unguarded(q, v, self._zero_v)  # type: ignore[arg-type]
        if terms is None:
            terms = self._checked_result(fast.terms_unguarded(self._q(q), self._v(v),
                                                              self._zero_v))
        return terms[1]  # type: ignore[no-any-return]

    def mass_matrix(self, q: ArrayLike) -> FloatArray:
        """Mass matrix ``M = M_RB + sum_i J_i^T M_A,i J_i``, shape (nv, nv).

        Symmetric positive-definite; units [kg], [kg m], [kg m^2] by block. By the
        CRBA with composite inertias ``I_i + M_A,i``.
        """
        M = self._fast.mass_matrix_unguarded(q)  # type: ignore[arg-type]
        if M is not None:
            return M
        return self._checked_result(self._fast.mass_matrix_unguarded(self._q(q)))

    def nonlinear_effects(self, q: ArrayLike, v: ArrayLike) -> FloatArray:
        """``h(q, v)``: everything in ``M a + h = tau`` but ``M a``, shape (nv,).

        ``h = C_RB(v) v - Q_added_mass(a=0) - Q_drag - Q_buoyancy - Q_gravity`` (the
        RNEA with the fluid at zero acceleration).
        """
        h = np.empty(self._nv)
        try:
            if self._core.bias(q, v, h) == 0:  # the hot path, as in forward_dynamics
                return h
        except TypeError:  # an argument nanobind cannot pass (None): checked below
            pass
        return self._checked_result(self._fast.bias_unguarded(self._q(q), self._v(v)))

    def mass_matrix_and_bias(self, q: ArrayLike, v: ArrayLike) -> tuple[FloatArray, FloatArray]:
        """``(M(q), h(q, v))``."""
        return self.mass_matrix(q), self.nonlinear_effects(q, v)

    def forward_dynamics(self, q: ArrayLike, v: ArrayLike, tau: ArrayLike) -> FloatArray:
        """Generalized acceleration ``a = M^-1 (tau - h)``, shape (nv,).

        By the articulated-body algorithm with the fluid inside (no mass matrix).

        Args:
            q: Configuration (nq,).
            v: Generalized velocity (nv,) [m/s, rad/s].
            tau: Generalized force (nv,) [N, N m].
        """
        a = np.empty(self._nv)
        try:
            if self._core.forward(q, v, tau, a) == 0:  # the hot path: the core reads them as is
                return a
        except TypeError:  # an argument nanobind cannot pass (None): checked below
            pass
        # refused (an array the core cannot read, or a state to check): convert, check, again
        return self._checked_result(self._fast.forward_unguarded(self._q(q), self._v(v),
                                                                 self._v(tau, "tau")))

    def inverse_dynamics(self, q: ArrayLike, v: ArrayLike, a: ArrayLike) -> FloatArray:
        """Generalized force ``tau = M a + h`` that produces acceleration ``a``, shape (nv,)."""
        tau = np.empty(self._nv)
        try:
            if self._core.inverse(q, v, a, tau) == 0:  # the hot path, as in forward_dynamics
                return tau
        except TypeError:  # an argument nanobind cannot pass (None): checked below
            pass
        return self._checked_result(self._fast.inverse_unguarded(self._q(q), self._v(v),
                                                                 self._v(a, "a")))

    def hydro_generalized_forces(
        self, q: ArrayLike, v: ArrayLike, a: ArrayLike
    ) -> dict[str, FloatArray]:
        """Generalized forces of the environment, as applied forces (paper's F_r sign).

        Args:
            q: Configuration (nq,).
            v: Generalized velocity (nv,).
            a: Generalized acceleration (nv,) (the added-mass term depends on it).

        Returns:
            ``{"added_mass", "drag", "buoyancy", "gravity", "total"}`` -> (nv,)
            arrays [N, N m]; ``M_RB a + C_RB v = tau + total``.
        """
        q, v, a = self._q(q), self._v(v), self._v(a, "a")
        Q = self._checked_result(self._fast.terms_unguarded(q, v, a))[1]
        out = {
            "added_mass": Q[0].copy(),
            "drag": Q[1].copy(),
            "buoyancy": Q[2].copy(),
            "gravity": Q[3].copy(),
        }
        out["total"] = out["added_mass"] + out["drag"] + out["buoyancy"] + out["gravity"]
        self._check_finite((out["added_mass"], out["total"]), q=q, v=v, a=a)
        return out

    # ------------------------------------------------------------ derivatives
    def forward_dynamics_derivatives(
        self, q: ArrayLike, v: ArrayLike, tau: ArrayLike
    ) -> tuple[FloatArray, FloatArray, FloatArray]:
        """Exact partial derivatives of ``a = forward_dynamics(q, v, tau)``.

        Pinocchio's convention (``computeABADerivatives``): ``da_dq`` is the derivative
        along ``integrate(q, dq)`` at dq = 0 (the tangent space of q: for the free
        flyer the body twist, [linear; angular] in the vehicle frame) with v and tau
        held fixed. Every term of the fluid and the current are differentiated
        (docs/derivatives.md): the compiled RNEA's tangent recursion gives dtau/dq and
        dtau/dv, and ``da/dx = -M^-1 dtau/dx``, ``da/dtau = M^-1`` (differentiating
        ``RNEA(q, v, a(q, v, tau)) = tau``).

        Args:
            q: Configuration (nq,).
            v: Generalized velocity (nv,) [m/s, rad/s].
            tau: Generalized force (nv,) [N, N m].

        Returns:
            ``(da_dq, da_dv, da_dtau)``, each (nv, nv).
        """
        fast = self._fast
        out = fast.forward_derivatives_unguarded(q, v, tau)  # type: ignore[arg-type]
        if out is not None:
            return out
        return self._checked_result(fast.forward_derivatives_unguarded(
            self._q(q), self._v(v), self._v(tau, "tau")))

    def inverse_dynamics_derivatives(
        self, q: ArrayLike, v: ArrayLike, a: ArrayLike
    ) -> tuple[FloatArray, FloatArray, FloatArray]:
        """Exact partial derivatives of ``tau = inverse_dynamics(q, v, a)``.

        Conventions as :meth:`forward_dynamics_derivatives` (Pinocchio's
        ``computeRNEADerivatives``).

        Returns:
            ``(dtau_dq, dtau_dv, dtau_da)``, each (nv, nv); ``dtau_da`` is ``M(q)``.
        """
        fast = self._fast
        out = fast.inverse_derivatives_unguarded(q, v, a)  # type: ignore[arg-type]
        if out is None:
            q, v, a = self._q(q), self._v(v), self._v(a, "a")
            out = self._checked_result(fast.inverse_derivatives_unguarded(q, v, a))
        return out[0], out[1], self.mass_matrix(q)

    def hydro_generalized_forces_derivatives(
        self, q: ArrayLike, v: ArrayLike, a: ArrayLike
    ) -> dict[str, tuple[FloatArray, FloatArray, FloatArray]]:
        """Exact partial derivatives of :meth:`hydro_generalized_forces`, per term.

        Conventions as :meth:`forward_dynamics_derivatives`. Only the added mass
        depends on the acceleration: its ``dQ_da`` is ``-M_A(q)`` (the added part of
        the mass matrix, negated: applied-force sign), the other terms' are zero.

        Returns:
            ``{"added_mass", "drag", "buoyancy", "gravity", "total"}`` ->
            ``(dQ_dq, dQ_dv, dQ_da)``, each (nv, nv).
        """
        q, v, a = self._q(q), self._v(v), self._v(a, "a")
        fast = self._fast
        dQ_dq, dQ_dv = self._checked_result(fast.terms_derivatives_unguarded(q, v, a))
        minus_MA = -self._checked_result(fast.mass_matrix_unguarded(q, rigid=False, added=True))
        zero = np.zeros((self._nv, self._nv))
        out = {term: (dQ_dq[k].copy(), dQ_dv[k].copy(),
                      minus_MA if term == "added_mass" else zero.copy())
               for k, term in enumerate(TERMS)}
        out["total"] = (dQ_dq.sum(axis=0), dQ_dv.sum(axis=0), minus_MA.copy())
        return out

    # ----------------------------------------------------------- Fossen split
    def restoring_forces(self, q: ArrayLike) -> FloatArray:
        """Fossen's restoring forces g(q): gravity and buoyancy, left-hand side, (nv,).

        ``g(q) = -(Q_gravity + Q_buoyancy)`` [N, N m] of :meth:`hydro_generalized_forces`
        (the analogue of Pinocchio's ``computeGeneralizedGravity``, with buoyancy).
        Terms that are off are zero.
        """
        Q = self._forces_at_zero_acceleration(q, self._zero_v)
        return -(Q[2] + Q[3])

    def damping_forces(self, q: ArrayLike, v: ArrayLike) -> FloatArray:
        """Fossen's damping forces ``D(nu_r) v``, left-hand side, shape (nv,) [N, N m].

        ``-Q_drag``: the strips' and lines' drag and the damping law of every body
        (:mod:`hydrodynamics.damping`), with the current; zero when drag is off.
        """
        return -self._forces_at_zero_acceleration(q, v)[1]

    def coriolis_forces(self, q: ArrayLike, v: ArrayLike) -> FloatArray:
        """Fossen's ``C(v) v``: rigid and added-mass velocity terms, (nv,) [N, N m].

        ``C_RB(v) v - Q_added_mass(a = 0)`` (the added-mass Coriolis terms, eq.
        40.2, with the current), so that ``coriolis_forces + damping_forces +
        restoring_forces == nonlinear_effects`` to round-off (the same RNEA pass
        gives all three; the sums are grouped differently, so equality is to a few
        ulp, not bitwise).
        """
        Q = self._forces_at_zero_acceleration(q, v)
        return Q[4] - Q[0]

    def fossen_split(self, q: ArrayLike, v: ArrayLike) -> tuple[FloatArray, FloatArray,
                                                                  FloatArray]:
        """``(C(v) v, D v, g(q))`` of one RNEA pass; their sum is ``h`` (see above)."""
        Q = self._forces_at_zero_acceleration(q, v)
        return Q[4] - Q[0], -Q[1], -(Q[2] + Q[3])

    def added_mass_matrix(self, q: ArrayLike) -> FloatArray:
        """``sum_i J_i^T M_A,i J_i``, shape (nv, nv): the added-mass part of M.

        Zero when added mass is off; ``mass_matrix = rigid_mass_matrix + this``.
        """
        return self._checked_result(self._fast.mass_matrix_unguarded(self._q(q), rigid=False))

    def fossen_matrices(
        self, q: ArrayLike, v: ArrayLike, body: str | None = None
    ) -> FossenMatrices:
        """Fossen's M_RB, M_A, C_RB(nu), C_A(nu_r), D(nu_r), g of one body.

        All at the body's link origin in its link axes, linear first (Fossen 2011,
        eqs. 3.44, 3.46, 6.43, 6.57-6.62, 4.6), from the numpy reference path. For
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
        q, v = self._q(q), self._v(v)
        name = self._description.root_link if body is None else body
        names = self._bodies.names
        if name not in names:
            raise StateError(f"fossen_matrices: no body named {name!r}; bodies: {list(names)}")
        i = names.index(name)
        kin, wrenches = self._environment(q, v, None)
        arr = self._arrays
        link = self._description.links[name]
        v_c = (np.asarray(self._fluid.current) if self._hydro.current else np.zeros(3))
        nu = kin.nu_L[i].copy()
        nu_r = relative_twist(nu, kin.R_WL[i], v_c)
        M_RB = rigid_body_inertia(link.mass, link.com_L, link.inertia_L)
        M_A = arr.added_mass_L[i].copy() if self._hydro.added_mass else np.zeros((6, 6))
        D = np.zeros((6, 6))
        if self._hydro.drag:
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
            damping=-wrenches["drag"][i],
            g=-(wrenches["gravity"][i] + wrenches["buoyancy"][i]),
        )

    # ------------------------------------------------------------------- batch
    def _batch(self, name: str, value: ArrayLike, width: int, rows: int | None = None,
               rows_of: str = "Q") -> FloatArray:
        """Stack of N states (N, width), checked as a whole (N == rows, those of rows_of)."""
        arr = as_float_array(name, value, f"an (N, {width}) array of numbers")  # C-contiguous
        if arr.ndim != 2 or arr.shape[1] != width:
            raise StateError(f"{name} must have shape (N, {width}), got {arr.shape}")
        if rows is not None and arr.shape[0] != rows:
            raise StateError(f"{rows_of} has {rows} rows but {name} has {arr.shape[0]}")
        if not np.all(np.isfinite(arr)):
            rows = np.flatnonzero(~np.all(np.isfinite(arr), axis=1))[:10].tolist()
            raise StateError(f"{name} has non-finite entries in rows {rows}")
        return arr

    def _batch_configurations(self, Q: ArrayLike, name: str = "Q") -> FloatArray:
        """Rows checked like :meth:`check_configuration`, each normalized as it would be."""
        Q = self._batch(name, Q, self.nq)
        x, y, z, w = Q[:, 3], Q[:, 4], Q[:, 5], Q[:, 6]
        norm2 = x * x + y * y + z * z + w * w  # the single call's arithmetic, row by row
        norms = np.sqrt(norm2)
        bad = np.abs(norms - 1.0) > QUATERNION_TOLERANCE
        if np.any(bad):
            rows = np.flatnonzero(bad)[:10].tolist()
            raise StateError(f"{name}[:, 3:7] (vehicle quaternions) must have unit norm; "
                             f"rows {rows} "
                             f"have norms {norms[rows].tolist()}")
        off = np.abs(norm2 - 1.0) > UNIT_EXACT
        if np.any(off):
            Q = Q.copy()
            Q[off, 3:7] /= norms[off, None]
        return Q

    def _batch_pair(self, Q: ArrayLike, V: ArrayLike, name: str = "V", q_name: str = "Q"
                    ) -> tuple[FloatArray, FloatArray]:
        Q = self._batch_configurations(Q, q_name)
        return Q, self._batch(name, V, self.nv, rows=Q.shape[0], rows_of=q_name)

    def forward_dynamics_batch(self, Q: ArrayLike, V: ArrayLike, TAU: ArrayLike, *,
                               threads: int | None = None) -> FloatArray:
        """:meth:`forward_dynamics` for N states: rows of Q (N, nq), V, TAU (N, nv).

        The inputs are checked once for the whole batch; the states are then split
        over ``threads`` worker threads (None: one per core; an integer from 1 to
        the cores this process may use, :func:`uvms_pin._threads.max_threads`),
        each running the compiled dynamics with its own workspace. Returns
        A (N, nv), equal to the single calls state by state for any ``threads``.
        """
        workers = check_threads(threads)
        Q, V = self._batch_pair(Q, V)
        TAU = self._batch("TAU", TAU, self.nv, rows=Q.shape[0])
        A, status = self._fast.forward_batch(Q, V, TAU, threads=workers)
        self._batch_status(status, Q=Q, V=V, TAU=TAU)
        return A

    def inverse_dynamics_batch(self, Q: ArrayLike, V: ArrayLike, A: ArrayLike, *,
                               threads: int | None = None) -> FloatArray:
        """:meth:`inverse_dynamics` for N states; returns TAU (N, nv).

        ``threads`` as in :meth:`forward_dynamics_batch`.
        """
        workers = check_threads(threads)
        Q, V = self._batch_pair(Q, V)
        A = self._batch("A", A, self.nv, rows=Q.shape[0])
        TAU, status = self._fast.inverse_batch(Q, V, A, threads=workers)
        self._batch_status(status, Q=Q, V=V, A=A)
        return TAU

    def mass_matrix_batch(self, Q: ArrayLike, *, threads: int | None = None) -> FloatArray:
        """:meth:`mass_matrix` for N configurations; returns (N, nv, nv).

        ``threads`` as in :meth:`forward_dynamics_batch`.
        """
        workers = check_threads(threads)
        Q = self._batch_configurations(Q)
        M, _, status = self._fast.terms_batch(Q, np.zeros((Q.shape[0], self.nv)),
                                              threads=workers)
        self._batch_status(status, Q=Q)
        return M

    def nonlinear_effects_batch(self, Q: ArrayLike, V: ArrayLike, *,
                                threads: int | None = None) -> FloatArray:
        """:meth:`nonlinear_effects` for N states; returns H (N, nv).

        ``threads`` as in :meth:`forward_dynamics_batch`.
        """
        workers = check_threads(threads)
        Q, V = self._batch_pair(Q, V)
        _, H, status = self._fast.terms_batch(Q, V, threads=workers)
        self._batch_status(status, Q=Q, V=V)
        return H

    def rollout(self, Q0: ArrayLike, V0: ArrayLike, TAU: ArrayLike, dt: float, n_steps: int,
                threads: int | None = None) -> tuple[FloatArray, FloatArray]:
        """B independent RK4 runs under constant generalized forces, like ``mujoco.rollout``.

        Run b starts at ``(Q0[b], V0[b])`` and integrates ``M a + h = TAU[b]`` with
        the RKMK4 steps of :func:`uvms_pin.sim.simulate` (see
        :func:`uvms_pin.sim.rollout.rollout`).

        Args:
            Q0: Initial configurations (B, nq).
            V0: Initial velocities (B, nv) [m/s, rad/s].
            TAU: Constant generalized forces (B, nv) [N, N m].
            dt: Step [s], finite and > 0.
            n_steps: Steps per run, >= 1.
            threads: Worker threads (None: one per core, at most B).

        Returns:
            ``(Q, V)`` of shapes (B, n_steps + 1, nq), (B, n_steps + 1, nv): the
            states at ``t = 0, dt, ..., n_steps dt``.
        """
        from uvms_pin.sim.rollout import rollout

        return rollout(self, Q0, V0, TAU, dt, n_steps, threads=threads)

    @staticmethod
    def _batch_status(status: NDArray[np.int64], **inputs: FloatArray) -> None:
        """Raise for the rows the compiled batch refused.

        Rows whose results overflow (status NOT_FINITE) raise StateError naming the
        first such row and its largest input; other refusals cannot happen after
        the checks.
        """
        bad = np.flatnonzero(status)
        if not bad.size:
            return
        if np.any(status[bad] == NOT_POSITIVE_DEFINITE):
            rows = bad[status[bad] == NOT_POSITIVE_DEFINITE][:10].tolist()
            raise UVMSError(f"the mass matrix is not positive-definite in rows {rows}")
        overflow = bad[status[bad] == NOT_FINITE]
        if overflow.size:
            row = int(overflow[0])
            message = too_large_message(**{name: x[row] for name, x in inputs.items()})
            raise StateError(f"row {row} (of {overflow.size} such rows): {message}")
        if bad.size:  # pragma: no cover - the batch checks above raise first
            raise UVMSError(f"internal: the compiled batch refused rows {bad[:10].tolist()} "
                            f"(status {status[bad[:10]].tolist()})")

    def reference_terms(
        self, q: ArrayLike, v: ArrayLike, a: ArrayLike
    ) -> tuple[FloatArray, FloatArray, dict[str, FloatArray]]:
        """``(M, h, forces)`` by the numpy reference path (for tests and checks).

        The same quantities as :meth:`mass_matrix`, :meth:`nonlinear_effects` and
        :meth:`hydro_generalized_forces`, computed from :meth:`body_kinematics`
        (per-frame Pinocchio Jacobians), the laws of :mod:`hydrodynamics` and
        :func:`~uvms_pin.dynamics.environment.project` instead of the compiled core.
        """
        q, v, a = self._q(q), self._v(v), self._v(a, "a")
        kin, wrenches = self._environment(q, v, a)
        forces = {term: project(kin, wrenches[term]) for term in TERMS}
        forces["total"] = sum((forces[t] for t in TERMS), np.zeros(self.nv))
        M = self.rigid_mass_matrix(q)
        if self._hydro.added_mass:
            MA = np.einsum("bki,bkl,blj->ij", kin.J_L, self._arrays.added_mass_L, kin.J_L)
            M = M + 0.5 * (MA + MA.T)
        _, at_rest_acceleration = self._environment(q, v, None)
        rigid_bias = pin.rnea(self._model, self._thread_data(), q, v, np.zeros(self.nv))
        rigid_bias -= pin.computeGeneralizedGravity(self._model, self._thread_data(), q)  # 0: off
        h = rigid_bias - project(kin, sum(at_rest_acceleration.values()))
        self._check_finite((M, h, *forces.values()), q=q, v=v, a=a)
        return M, h, forces

    def _environment(
        self, q: FloatArray, v: FloatArray, a: FloatArray | None
    ) -> tuple[BodyKinematics, dict[str, FloatArray]]:
        kin = body_kinematics(self._model, self._thread_data(), self._arrays, q, v)
        with np.errstate(over="ignore", invalid="ignore"):  # overflow raises StateError below
            wrenches = environment_wrenches(self._arrays, kin, self._fluid, self._hydro, a)
        inputs = {"q": q, "v": v} if a is None else {"q": q, "v": v, "a": a}
        self._check_finite((kin.J_L, kin.nu_L, *wrenches.values()), **inputs)
        return kin, wrenches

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
        q, v = self._q(q), self._v(v)
        a = None if a is None else self._v(a, "a")
        _, wrenches = self._environment(q, v, a)
        wrenches["total"] = sum((wrenches[t] for t in TERMS), np.zeros((self._arrays.n, 6)))
        return wrenches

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
        q, v = self._q(q), self._v(v)
        a = None if a is None else self._v(a, "a")
        _, wrenches = self._environment(q, v, a)
        total = sum((wrenches[t] for t in TERMS if t != "gravity"), np.zeros((self._arrays.n, 6)))
        fext = [pin.Force.Zero() for _ in range(self._model.njoints)]
        for row, wrench in zip(self._bodies, total):
            jMf = self._model.frames[row.frame_id].placement
            fext[row.joint_id] += jMf.act(pin.Force(wrench))
        return fext

    def prescribed_joint_dynamics(
        self,
        q: ArrayLike,
        v: ArrayLike,
        joint_accelerations: ArrayLike,
        thrust: ArrayLike | None = None,
    ) -> HybridSolution:
        """Vehicle free, joints prescribed: the partial (hybrid) dynamics.

        Solves the vehicle rows of ``M a + h = tau`` for the vehicle acceleration
        given the joint accelerations and the thrust, then the joint rows for the
        joint torques that realize the prescribed motion (paper section 40.4: the
        arm moves, the vehicle floats).

        Args:
            q: Configuration (nq,).
            v: Generalized velocity (nv,).
            joint_accelerations: Prescribed joint accelerations (nv - 6,) [rad/s^2].
            thrust: Thruster resultant ``[R_C0; T_C0]`` in {0} (6,) [N, N m];
                default zero.

        Returns:
            The full acceleration and the full generalized force.
        """
        q, v = self._q(q), self._v(v)
        a_j = as_vector("joint_accelerations", joint_accelerations, self.nv - VEHICLE_DOF)
        f_b = self._zero_thrust if thrust is None else as_vector("thrust", thrust, 6)
        a, tau = self._checked_result(self._fast.hybrid_unguarded(q, v, a_j, f_b))
        return HybridSolution(a=a, tau=tau)

    # ------------------------------------------------------------------ energy
    def kinetic_energy(self, q: ArrayLike, v: ArrayLike) -> float:
        """``1/2 v^T M(q) v`` [J], with added mass when it is on (relative to W)."""
        v = self._v(v)
        with np.errstate(over="ignore", invalid="ignore"):
            energy = 0.5 * float(v @ self.mass_matrix(q) @ v)
        self._check_finite((np.array(energy),), q=q, v=v)
        return energy

    def potential_energy(self, q: ArrayLike) -> float:
        """Gravity minus buoyancy potential [J]: ``sum_i g (m_i z_Gi - rho V_i z_Bi)``.

        Terms that are off in :attr:`hydro` are left out; zero height is W's origin.
        """
        q = self._q(q)
        kin = body_kinematics(self._model, self._thread_data(), self._arrays, q,
                              np.zeros(self.nv))
        g = self._fluid.g
        arr = self._arrays
        energy = 0.0
        if self._hydro.gravity:
            z_G = kin.p_WL[:, 2] + np.einsum("bj,bj->b", kin.R_WL[:, 2, :], arr.com_L)
            energy += g * float(arr.mass @ z_G)
        if self._hydro.buoyancy:
            z_B = kin.p_WL[:, 2] + np.einsum("bj,bj->b", kin.R_WL[:, 2, :], arr.cob_L)
            energy -= g * self._fluid.rho * float(arr.volume @ z_B)
        self._check_finite((np.array(energy),), q=q)
        return energy

    def __repr__(self) -> str:
        name = self._description.robot_name or "uvms"
        return (
            f"UVMS({name!r}, nq={self.nq}, nv={self.nv}, bodies={len(self._bodies)}, "
            f"terms={self._hydro.enabled_terms})"
        )
