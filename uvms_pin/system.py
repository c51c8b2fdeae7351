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

import threading
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import pinocchio as pin
from numpy.typing import ArrayLike, NDArray

from hydrodynamics import Fluid
from uvms_pin._arrays import as_configuration, as_vector
from uvms_pin._finite import check_finite
from uvms_pin.dynamics.batch import BatchMethods
from uvms_pin.dynamics.body_arrays import BodyArrays
from uvms_pin.dynamics.fast import FastDynamics
from uvms_pin.dynamics.fins import FinMethods
from uvms_pin.dynamics.hybrid import VEHICLE_DOF, HybridSolution
from uvms_pin.dynamics.options import TERMS, HydroOptions
from uvms_pin.dynamics.reference import ReferenceDynamics, ReferenceMethods
from uvms_pin.errors import UVMSError
from uvms_pin.model import BodyTable, PinocchioBuild
from uvms_pin.model.assembly import SystemParts, parts_from_source, parts_with_options
from uvms_pin.model.thruster_geometry import ThrusterMethods
from uvms_pin.model.undriven_joints import check_joint_inertias
from uvms_pin.readers import DEFAULT_LOCKED_JOINTS, URDFDescription, parse_urdf_text, read_urdf
from uvms_pin.readers.measurement import MeasurementSpec

__all__ = ["UVMS", "HybridSolution", "DEFAULT_LOCKED_JOINTS"]

FloatArray = NDArray[np.float64]


class UVMS(ThrusterMethods, FinMethods, ReferenceMethods, BatchMethods):
    """Underwater vehicle-manipulator system: Pinocchio dynamics plus hydrodynamics.

    Build it with :meth:`from_urdf`. All methods take and return SI arrays laid
    out as in the module docstring; inputs are checked and bad ones raise
    :class:`uvms_pin.StateError`. Any array-like converts exactly (views of any
    strides, float32, integers, lists, tuples give the result of a contiguous
    float64 copy); a result that would not be finite raises StateError naming
    the input that is too large.

    The facade over four parts with public interfaces: the compiled core
    (:attr:`core`, :class:`~uvms_pin.dynamics.fast.FastDynamics`), the numpy reference
    path (:attr:`reference`, :class:`~uvms_pin.dynamics.reference.ReferenceDynamics`),
    the thrusters (:attr:`thruster_geometry`) and the fins (:attr:`fin_forces`);
    batches are checked by :mod:`uvms_pin.dynamics.batch`. Simulation lives above
    it, in :mod:`uvms_pin.sim` (:func:`uvms_pin.sim.simulate`,
    :func:`uvms_pin.sim.rollout`, ...).

    Thread safety: one ``UVMS`` may be shared by several threads; every method,
    the batch methods, :func:`uvms_pin.sim.rollout` and :func:`uvms_pin.sim.simulate`
    give the serial results.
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
        self._core = self._fast.core  # the binding itself: the hot paths call it directly
        self._reference = ReferenceDynamics(self._model, bodies, self._arrays, description,
                                            fluid, hydro)
        self._nv = self._model.nv
        self._zero_v = np.zeros(self._model.nv)
        self._zero_thrust = np.zeros(VEHICLE_DOF)
        if self._model.joints[1].nv != VEHICLE_DOF:
            raise UVMSError("internal: the first joint is not the free flyer")
        if self._nv > VEHICLE_DOF:  # a free joint with no inertia: refused at load
            check_joint_inertias(self._checked_result(
                self._fast.mass_matrix_unguarded(self.neutral())), self.joint_names,
                description)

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
                (``urdf/uvms_five_function.urdf``). A ``.sdf`` file is read as the URDF it
                describes (:mod:`uvms_pin.readers.sdf_source`, docs/export.md).
            fluid: Fluid; each value given (``Fluid(current=...)`` gives only the
                current) replaces the description's; the others are the density and
                current of the URDF's simulator plugin blocks where it has them
                (:mod:`uvms_pin.fluid_choice`), else ``Fluid()``'s defaults (rho
                1025 kg/m^3, g 9.8 m/s^2, no current). :attr:`fluid_sources` says
                where each value came from.
            hydro: Environment terms; default all on.
            locked_joints: Joints to lock (Pinocchio reduced model), besides those the
                file locks (``<limit>`` with ``lower == upper``), which are always
                locked. None locks :data:`DEFAULT_LOCKED_JOINTS` where the URDF has
                them (the claw of the bundled model) and mimic joints; pass ``()`` to
                keep every joint the file does not lock
                (:mod:`uvms_pin.readers.locking`).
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
                weight (:mod:`uvms_pin.readers.massless`; ``--allow-massless``).
            trust_xacro: Evaluate a ``.xacro`` file's expressions with the xacro
                package's Python ``eval`` (any code) instead of the safe evaluator
                (``--trust-xacro``; docs/urdf.md): only for a file you trust.

        Raises:
            URDFError: (and subclasses) for a missing, unsafe or invalid file,
                naming the file, link or joint.
        """
        source = read_urdf(path, xacro_args=xacro_args, package_paths=package_paths,
                           trust_xacro=trust_xacro)
        return cls._from_parts(parts_from_source(
            source, fluid, hydro, locked_joints, lock_positions, package_paths, mesh_volume,
            continuous_unlimited, allow_massless=allow_massless))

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
        return cls._from_parts(parts_from_source(
            parse_urdf_text(text), fluid, hydro, locked_joints, lock_positions, package_paths,
            mesh_volume, continuous_unlimited, mesh_dirs, allow_massless=allow_massless))

    @classmethod
    def _from_parts(cls, parts: SystemParts) -> UVMS:
        return cls(parts.description, parts.build, parts.bodies, parts.fluid, parts.hydro,
                   parts.fluid_sources)

    def with_options(
        self, *, fluid: Fluid | None = None, hydro: HydroOptions | None = None
    ) -> UVMS:
        """The same system with another fluid and/or other hydrodynamic options.

        The values of ``fluid`` that were given replace this system's; the others stay
        (``Fluid()``, which gives none, is refused: :func:`uvms_pin.fluid_choice.require_given`).
        """
        parts = SystemParts(self._description, self._build, self._bodies, self._fluid,
                            self._hydro, self._fluid_sources)
        return UVMS._from_parts(parts_with_options(parts, fluid, hydro))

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
    def body_arrays(self) -> BodyArrays:
        """The body table packed into stacked arrays (strips, lines, damping laws, ...)."""
        return self._arrays

    @property
    def core(self) -> FastDynamics:
        """The compiled core of this model, fluid and options (thread-safe).

        Its ``*_unguarded`` methods, batches, RKMK4 runs and records take arrays already
        checked (the API's methods check them first); :mod:`uvms_pin.sim` drives it.
        """
        return self._fast

    @property
    def reference(self) -> ReferenceDynamics:
        """The numpy reference path of this model (:mod:`uvms_pin.dynamics.reference`).

        Its methods take a Pinocchio ``Data`` of :attr:`model` and checked states.
        """
        return self._reference

    @property
    def description(self) -> URDFDescription:
        """The validated URDF."""
        return self._description

    @property
    def measurement(self) -> MeasurementSpec:
        """How the trial logs were measured: the file's ``<measurement>`` (docs/urdf.md).

        The IMU's link and rotation and the logs' clock shift, each None when not given.
        """
        return self._description.measurement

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
        check_finite((out,), q=q, dv=dv)
        return out

    def difference(self, q0: ArrayLike, q1: ArrayLike) -> FloatArray:
        """Tangent vector dv with ``q0 (+) dv = q1`` (Pinocchio's ``difference``)."""
        q0, q1 = self._q(q0), self._q(q1)
        out = pin.difference(self._model, q0, q1)
        check_finite((out,), q0=q0, q1=q1)
        return out

    # --------------------------------------------------------------- thrusters
    # -------------------------------------------------------------- kinematics
    # ------------------------------------------------------ the checked call
    def _checked_call(self, compiled: Callable[..., Any], q: ArrayLike, *vectors: ArrayLike,
                      names: tuple[str, ...] = ("v",)) -> Any:
        """``compiled(q, *vectors)``, a ``FastDynamics.*_unguarded`` method, checked.

        Arrays the compiled core can read go straight to it (it checks finiteness and
        the quaternion itself); anything else, or a state it refuses (None), goes
        through the full checks (:meth:`_call_checked`: they raise StateError,
        convert, or normalize a nearly-unit quaternion) and is evaluated again.
        ``names`` are the vectors' argument names in the messages.
        """
        out = compiled(q, *vectors)
        if out is not None:
            return out
        return self._call_checked(compiled, q, *vectors, names=names)

    def _call_checked(self, compiled: Callable[..., Any], q: ArrayLike, *vectors: ArrayLike,
                      names: tuple[str, ...] = ("v",)) -> Any:
        """``compiled`` on the checked arguments (q first, then each vector, in order)."""
        checked_q = self._q(q)
        checked = [self._v(x, name) for x, name in zip(vectors, names)]
        return self._checked_result(compiled(checked_q, *checked))

    @staticmethod
    def _checked_result(out: Any) -> Any:
        """``out`` of a compiled call on checked inputs (which the core cannot refuse)."""
        if out is None:  # pragma: no cover - the checks raise first
            raise UVMSError("internal: a checked state was refused by the compiled core")
        return out

    # ---------------------------------------------------------------- dynamics
    def _forces_at_zero_acceleration(self, q: ArrayLike, v: ArrayLike) -> FloatArray:
        """The per-term generalized forces at (q, v, a = 0), (5, nv) [N, N m].

        Rows: added mass (its velocity terms and ``-M_A J_dot v``), drag, buoyancy,
        gravity (applied-force sign, as ``TERMS``), and the rigid ``C_RB(v) v``.
        """
        terms = self._checked_call(self._fast.terms_unguarded, q, v, self._zero_v,
                                   names=("v", "a"))
        return terms[1]  # type: ignore[no-any-return]

    def mass_matrix(self, q: ArrayLike) -> FloatArray:
        """Mass matrix ``M = M_RB + sum_i J_i^T M_A,i J_i``, shape (nv, nv).

        Symmetric positive-definite; units [kg], [kg m], [kg m^2] by block. By the
        CRBA with composite inertias ``I_i + M_A,i``.
        """
        # benchmarked against pin.crba (<= 2.5x): the raw try inline, as the three below
        M = self._fast.mass_matrix_unguarded(q)  # type: ignore[arg-type]
        if M is not None:
            return M
        return self._call_checked(self._fast.mass_matrix_unguarded, q)  # type: ignore[no-any-return]

    # The hot paths (mass_matrix above and the three below, benchmarked against pin.crba,
    # pin.nonLinearEffects, pin.aba, pin.rnea in one process) make the raw try inline:
    # _checked_call costs one more Python call per evaluation (~0.2 us, measured on
    # mass_matrix). Only a refused call (an array the core cannot read, None, or a state
    # to check) takes the shared slow half, _call_checked.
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
        return self._call_checked(self._fast.bias_unguarded, q, v)  # type: ignore[no-any-return]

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
        return self._call_checked(self._fast.forward_unguarded, q, v, tau,  # type: ignore[no-any-return]
                                  names=("v", "tau"))

    def inverse_dynamics(self, q: ArrayLike, v: ArrayLike, a: ArrayLike) -> FloatArray:
        """Generalized force ``tau = M a + h`` that produces acceleration ``a``, shape (nv,)."""
        tau = np.empty(self._nv)
        try:
            if self._core.inverse(q, v, a, tau) == 0:  # the hot path, as in forward_dynamics
                return tau
        except TypeError:  # an argument nanobind cannot pass (None): checked below
            pass
        return self._call_checked(self._fast.inverse_unguarded, q, v, a,  # type: ignore[no-any-return]
                                  names=("v", "a"))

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
        out = {term: Q[k].copy() for k, term in enumerate(TERMS)}
        out["total"] = out["added_mass"] + out["drag"] + out["buoyancy"] + out["gravity"]
        check_finite((out["added_mass"], out["total"]), q=q, v=v, a=a)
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
        return self._checked_call(self._fast.forward_derivatives_unguarded,  # type: ignore
                                  q, v, tau, names=("v", "tau"))

    def inverse_dynamics_derivatives(
        self, q: ArrayLike, v: ArrayLike, a: ArrayLike
    ) -> tuple[FloatArray, FloatArray, FloatArray]:
        """Exact partial derivatives of ``tau = inverse_dynamics(q, v, a)``.

        Conventions as :meth:`forward_dynamics_derivatives` (Pinocchio's
        ``computeRNEADerivatives``).

        Returns:
            ``(dtau_dq, dtau_dv, dtau_da)``, each (nv, nv); ``dtau_da`` is ``M(q)``.
        """
        dtau_dq, dtau_dv = self._checked_call(self._fast.inverse_derivatives_unguarded,
                                              q, v, a, names=("v", "a"))
        return dtau_dq, dtau_dv, self.mass_matrix(q)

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

    # ------------------------------------------------------------------- batch
    # ------------------------------------------------------- reference path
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

    # ------------------------------------------------------------------ constraints
    def constrained_forward_dynamics(self, q: ArrayLike, v: ArrayLike, tau: ArrayLike,
                                     constraints: Sequence[Any]) -> tuple[FloatArray, Any]:
        """``(a, forces)`` under welds, anchors and contacts (docs/contact.md).

        Delegates to :func:`uvms_pin.contact.constrained_forward_dynamics` (its
        arguments, return value and errors).
        """
        from uvms_pin.contact import constrained_forward_dynamics  # lazily: no import cycle

        return constrained_forward_dynamics(self, q, v, tau, constraints)

    def constrained_forward_dynamics_derivatives(
        self, q: ArrayLike, v: ArrayLike, tau: ArrayLike, constraints: Sequence[Any]
    ) -> tuple[FloatArray, ...]:
        """Exact derivatives of :meth:`constrained_forward_dynamics` (welds, anchors).

        Delegates to
        :func:`uvms_pin.contact.derivatives.constrained_forward_dynamics_derivatives`:
        ``(da_dq, da_dv, da_dtau, dlambda_dq, dlambda_dv, dlambda_dtau)``.
        """
        from uvms_pin.contact.derivatives import (  # lazily: no import cycle
            constrained_forward_dynamics_derivatives,
        )

        return constrained_forward_dynamics_derivatives(self, q, v, tau, constraints)

    # ------------------------------------------------------------------ energy
    def kinetic_energy(self, q: ArrayLike, v: ArrayLike) -> float:
        """``1/2 v^T M(q) v`` [J], with added mass when it is on (relative to W)."""
        v = self._v(v)
        with np.errstate(over="ignore", invalid="ignore"):
            energy = 0.5 * float(v @ self.mass_matrix(q) @ v)
        check_finite((np.array(energy),), q=q, v=v)
        return energy

    def __repr__(self) -> str:
        name = self._description.robot_name or "uvms"
        return (
            f"UVMS({name!r}, nq={self.nq}, nv={self.nv}, bodies={len(self._bodies)}, "
            f"terms={self._hydro.enabled_terms})"
        )
