"""Thruster geometry on the Pinocchio model: where each thruster pushes, as generalized forces.

A thruster k (:class:`uvms_pin.readers.thrusters.ThrusterSpec`) pushes its link L
with a force ``f_k`` [N] along the unit direction ``d_k`` at the point ``p_k``, both
fixed in L. As a wrench about L's origin in L that is ``f_k w_k`` with the unit
wrench ``w_k = [d_k; p_k x d_k]``; projected through L's LOCAL Jacobian (the
principle of virtual work, as every body wrench, docs/design.md) it gives the
generalized force ``J_k(q)^T w_k f_k``. Stacked over the thrusters,

    tau = B(q) f,    B(q)[:, k] = J_k(q)^T w_k    (nv, n_thrusters),

whose first six rows are the thrust configuration matrix ``T(q)`` of Fossen 2011
(*Handbook of Marine Craft Hydrodynamics and Motion Control*, ch. 11; eq. 40.11's
resultant ``[R_C0; T_C0] = T f`` in the vehicle frame {0}). When every thruster is
on the vehicle (root) link, B does not depend on q and is computed once.

Data flow: the URDF's ``<thruster>`` elements (``uvms_pin.readers.thrusters``) and the
Pinocchio model (``uvms_pin.model.pinocchio_model``) -> :class:`ThrusterGeometry`
-> :class:`uvms_pin.UVMS` (:class:`ThrusterMethods`), the simulator, the step
derivatives and the allocation.
"""

from __future__ import annotations

import functools
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, NoReturn

import numpy as np
import pinocchio as pin
from numpy.typing import ArrayLike, NDArray

from uvms_pin._arrays import as_float_array, as_vector
from uvms_pin.errors import StateError, UVMSError
from uvms_pin.readers.thrusters import ThrusterSpec

if TYPE_CHECKING:
    from uvms_pin.readers import URDFDescription

__all__ = ["ThrusterColumn", "ThrusterGeometry", "ThrusterMethods", "tau_from_resultant"]

FloatArray = NDArray[np.float64]

VEHICLE_JOINT = 1
"""Pinocchio index of the free-flyer joint, which moves the vehicle (root) link."""


@dataclass(frozen=True)
class ThrusterColumn:
    """One thruster on the model.

    Attributes:
        frame_id: Pinocchio frame (BODY) of the thruster's link L.
        unit_wrench_L: ``[d; p x d]``, the wrench about L's origin in L of a unit
            force [N] along the direction d at the point p (L's frame) [1, m], (6,).
    """

    frame_id: int
    unit_wrench_L: FloatArray


class ThrusterGeometry:
    """The generalized-force matrix ``B(q)`` of a model's thrusters (module docstring).

    Read-only after construction; safe to share between threads (each call takes
    the caller's Pinocchio data).

    Attributes:
        model: The Pinocchio model.
        columns: One :class:`ThrusterColumn` per thruster, in the URDF's order.
        constant_matrix: ``B`` (nv, n) when every thruster is on the vehicle link
            (then independent of q), else None.
    """

    def __init__(self, model: pin.Model, specs: Sequence[ThrusterSpec]):
        """Look up each thruster's link in ``model``.

        Raises:
            UVMSError: a thruster's link is not a frame of the model.
        """
        self.model = model
        columns = []
        on_vehicle = True
        for spec in specs:
            fid = model.getFrameId(spec.link, pin.BODY)
            if fid >= len(model.frames):
                raise UVMSError(f"thruster '{spec.name}': link '{spec.link}' is not in the "
                                "Pinocchio model")
            d_L, p_L = np.array(spec.axis), np.array(spec.xyz)
            columns.append(ThrusterColumn(fid, np.concatenate([d_L, np.cross(p_L, d_L)])))
            on_vehicle &= int(model.frames[fid].parentJoint) == VEHICLE_JOINT
        self.columns: tuple[ThrusterColumn, ...] = tuple(columns)
        self.constant_matrix: FloatArray | None = None
        if on_vehicle and columns:
            self.constant_matrix = self._columns(model.createData(), pin.neutral(model))

    @property
    def depends_on_configuration(self) -> bool:
        """True when a thruster is on an arm link (B changes with q)."""
        return bool(self.columns) and self.constant_matrix is None

    def _columns(self, data: pin.Data, q: FloatArray) -> FloatArray:
        model = self.model
        pin.computeJointJacobians(model, data, q)
        pin.updateFramePlacements(model, data)
        B = np.empty((model.nv, len(self.columns)))
        for k, column in enumerate(self.columns):
            J_L = pin.getFrameJacobian(model, data, column.frame_id, pin.LOCAL)
            B[:, k] = J_L.T @ column.unit_wrench_L
        return B

    def generalized_matrix(self, data: pin.Data, q: FloatArray) -> FloatArray:
        """``B(q)`` (nv, n_thrusters) [N per N, N m per N]: a new array.

        Args:
            data: Pinocchio data of :attr:`model` to compute in (not used when B is
                constant).
            q: A checked configuration (nq,).
        """
        if self.constant_matrix is not None:
            return self.constant_matrix.copy()
        if not self.columns:
            return np.zeros((self.model.nv, 0))
        return self._columns(data, q)

    def external_forces(self, forces: FloatArray) -> list[pin.Force]:
        """The thrusters' wrenches ``f_k w_k`` as Pinocchio ``fext`` (one LOCAL Force per joint).

        Args:
            forces: Thruster forces (n_thrusters,) [N].
        """
        model = self.model
        fext = [pin.Force.Zero() for _ in range(model.njoints)]
        for column, f in zip(self.columns, forces):
            frame = model.frames[column.frame_id]
            fext[frame.parentJoint] += frame.placement.act(pin.Force(column.unit_wrench_L * f))
        return fext


def tau_from_resultant(R_C0: ArrayLike, T_C0: ArrayLike, joint_torques: ArrayLike,
                       joint_names: Sequence[str]) -> FloatArray:
    """``tau = [R_C0, T_C0, joint torques]`` (nv,), checked against the joint count.

    Args:
        R_C0: Thruster force resultant in the vehicle frame {0} [N], (3,), eq. 40.11.
        T_C0: Thruster moment resultant about {0}'s origin, in {0} [N m], (3,), eq. 40.11.
        joint_torques: Joint torques T_Ci [N m] (forces [N] for prismatic joints),
            eq. 40.12, shape (len(joint_names),).
        joint_names: The model's movable joints (for the count and the message).

    Raises:
        StateError: when an argument has the wrong size (naming it and the model's
            joint count) or is not finite.
    """
    R = as_vector("R_C0", R_C0, 3)
    T = as_vector("T_C0", T_C0, 3)
    n_joints = len(joint_names)
    joints = as_float_array("joint_torques", joint_torques)
    if joints.ndim != 1:
        raise StateError(f"joint_torques must be a 1-D array of {n_joints} torques, got "
                         f"shape {joints.shape}")
    if joints.size != n_joints:
        raise StateError(f"joint_torques: this model has {n_joints} joints "
                         f"({', '.join(joint_names)}), got {joints.size} torques")
    joints = as_vector("joint_torques", joints, n_joints)
    return np.concatenate([R, T, joints])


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


class ThrusterMethods:
    """The thruster methods of :class:`uvms_pin.UVMS` (mixed into it).

    Written against the system's public interface only: ``model``, ``data`` (the
    calling thread's Pinocchio data), ``description``, ``joint_names`` and
    ``check_configuration``.
    """

    # provided by uvms_pin.UVMS (its public interface); annotations only
    model: pin.Model
    data: pin.Data
    description: URDFDescription
    joint_names: tuple[str, ...]
    check_configuration: Callable[[ArrayLike], FloatArray]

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
        return tau_from_resultant(R_C0, T_C0, joint_torques, self.joint_names)

    @property
    def thrusters(self) -> tuple[ThrusterSpec, ...]:
        """The model's thrusters (the URDF's ``<thruster>`` elements), in order."""
        return self.description.thrusters

    @property
    def thruster_geometry(self) -> ThrusterGeometry:
        """Where the thrusters push: :class:`~uvms_pin.model.thruster_geometry.ThrusterGeometry`.

        Built on first use (a benign race between threads: the same result).
        """
        try:
            return self._thruster_geometry  # type: ignore[has-type, no-any-return]
        except AttributeError:
            self._thruster_geometry = ThrusterGeometry(self.model, self.thrusters)
            return self._thruster_geometry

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
        geometry = self.thruster_geometry
        q = self.check_configuration(q)
        return geometry.generalized_matrix(self.data, q)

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
