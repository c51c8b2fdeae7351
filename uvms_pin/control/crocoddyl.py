"""Crocoddyl's differential action model of the UVMS: its dynamics with the fluid inside.

``DifferentialActionModelUVMS(uvms, costs, actuation)`` is a
``crocoddyl.DifferentialActionModelAbstract`` (a Python subclass), so every Crocoddyl
integrator (``IntegratedActionModelEuler``, ``IntegratedActionModelRK``) and solver
(FDDP, DDP, Box-FDDP) works on the UVMS as on a rigid robot:

* state ``x = [q; v]`` on :class:`StateUVMS` (``q`` in SE(3) x R^n with the quaternion
  (x, y, z, w), ``v`` the vehicle twist in {0} then the joint rates, as
  :class:`uvms_pin.UVMS`); tangent ``dx = [dq; dv]`` (2 nv). It is
  ``crocoddyl.StateMultibody``'s manifold computed in Python Pinocchio: Crocoddyl's
  compiled multibody code must not be handed this Pinocchio's objects (see
  :class:`StateUVMS`);
* dynamics ``xout = a = M(q)^-1 (S u + d - h(q, v))`` (:meth:`uvms_pin.UVMS.forward_dynamics`:
  the articulated-body algorithm with the fluid and ``uvms.fluid``'s current inside); d
  is the settable ``disturbance`` (nv,), default 0, in tau's coordinates (an observer's
  estimate: :class:`uvms_pin.control.DisturbanceObserver`);
* derivatives ``Fx = [da/dq, da/dv]`` and ``Fu = (da/dtau) S = M^-1 S``
  (:meth:`uvms_pin.UVMS.forward_dynamics_derivatives`, exact, da/dq in the tangent
  space of q: the derivative along ``integrate(q, dq)``, Pinocchio's and Crocoddyl's
  convention), evaluated at ``tau = S u + d``; the actuation matrix S and the
  disturbance d are constant, so they add no term of their own to Fx or Fu;
* costs: a ``crocoddyl.CostModelSum`` (with Crocoddyl's activations and weights) of
  residuals: Crocoddyl's own ``ResidualModelControl``, and :class:`ResidualState`,
  :class:`ResidualFrameTranslation` and :class:`ResidualFramePlacement` (Crocoddyl's
  ``ResidualModelState``, ``ResidualModelFrameTranslation`` and
  ``ResidualModelFramePlacement``: same definitions, in Python Pinocchio; each
  docstring says why Crocoddyl's own cannot be used here). Other residuals are refused.
  Before the costs, ``calc`` computes the frame placements and ``calcDiff`` the joint
  Jacobians of the data's Pinocchio data (when the costs have a frame residual).

Actuation (:class:`UVMSActuation`), ``tau = S u``:

* ``"generalized"``: ``u = tau`` (nv,): the vehicle wrench ``[R_C0; T_C0]`` in {0}
  [N, N m] (eq. 40.11) and the joint torques [N m] (eq. 40.12); S = I;
* ``"thrusters"``: ``u = [f; joint torques]`` (n_thrusters + nv - 6,): thruster forces
  [N] (not commands: the thrust curve is the simulator's business,
  :meth:`UVMSActuation.simulator_controls` converts) and joint torques [N m];
  ``S = [B, [0; I]]`` with ``B = uvms.thruster_generalized_matrix(q)``. For thrusters on
  the vehicle link (or on links welded to it) B does not depend on q, so ``dS/dq = 0``
  exactly; a model with a thruster on an arm link (B(q) varies, ``dB/dq != 0``) is
  refused with :class:`OptimalControlError`.

Control bounds ``u_lb``/``u_ub`` are set from the thrusters' force limits (the ends of
their curves) and the joints' URDF effort limits (infinite for the vehicle wrench of the
generalized actuation); FDDP ignores them, ``crocoddyl.SolverBoxFDDP`` enforces them.

Thread safety: ``calc`` and ``calcDiff`` on distinct data objects may run in several
threads at once (the UVMS is thread-safe and each data holds its own Pinocchio data);
one data object is not to be shared between threads (as in Crocoddyl).

Crocoddyl is an optional dependency (``pip install 'uvms-pin[mpc]'``); importing this
module without it raises :class:`CrocoddylMissingError`.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
import pinocchio as pin
from numpy.typing import ArrayLike, NDArray

from uvms_pin.errors import StateError, UVMSError
from uvms_pin.sim.fin_drive import warn_without_fins

__all__ = [
    "ACTUATIONS",
    "CrocoddylMissingError",
    "OptimalControlError",
    "UVMSActuation",
    "DifferentialActionModelUVMS",
    "DifferentialActionDataUVMS",
    "StateUVMS",
    "ResidualState",
    "ResidualFrameTranslation",
    "ResidualFramePlacement",
]

FloatArray = NDArray[np.float64]

ACTUATIONS = ("generalized", "thrusters")
"""What the control u of :class:`DifferentialActionModelUVMS` is (module docstring)."""


class CrocoddylMissingError(UVMSError, ImportError):
    """Crocoddyl is not installed (``pip install 'uvms-pin[mpc]'``)."""


class OptimalControlError(UVMSError, ValueError):
    """A Crocoddyl model of the UVMS is asked with bad arguments (naming the argument)."""


try:
    import crocoddyl
except ImportError as exc:  # pragma: no cover - the test extra installs crocoddyl
    raise CrocoddylMissingError(
        "uvms_pin.control.crocoddyl needs the crocoddyl package: pip install "
        f"'uvms-pin[mpc]' (import crocoddyl failed: {exc})") from exc

from uvms_pin.readers.thrusters import ThrusterBank  # noqa: E402
from uvms_pin.system import UVMS  # noqa: E402  (after the optional import it needs)

VEHICLE_JOINT = 1
"""Index of the free-flyer joint in a UVMS Pinocchio model (joint 0 is the universe)."""


def _check_uvms(uvms: object) -> UVMS:
    if not isinstance(uvms, UVMS):
        raise OptimalControlError(f"uvms must be a uvms_pin.UVMS, got {type(uvms).__name__}")
    return uvms


class UVMSActuation:
    """The actuation ``tau = S u`` of a UVMS, S constant (module docstring).

    Args:
        uvms: The system.
        kind: ``"generalized"`` (u = tau) or ``"thrusters"`` (u = thruster forces [N],
            then joint torques [N m]).

    Attributes:
        kind: The kind.
        nu: Size of u.
        matrix: S, shape (nv, nu) (read-only).
        u_lb: Lower bounds of u [N, N m] (thruster force limits, joint effort limits,
            -inf for the generalized vehicle wrench).
        u_ub: Upper bounds of u.
        names: One name per entry of u.

    Raises:
        OptimalControlError: for an unknown kind, thrusters on a model without any, or
            a thruster on a link that moves with the arm (its B(q) depends on q).
    """

    def __init__(self, uvms: UVMS, kind: str = "generalized"):
        uvms = _check_uvms(uvms)
        if kind not in ACTUATIONS:
            raise OptimalControlError(f"actuation must be one of {ACTUATIONS}, got {kind!r}")
        nv, nd = uvms.nv, uvms.nv - 6
        effort = np.asarray(uvms.model.effortLimit[6:], dtype=np.float64).copy()
        effort[~(effort > 0.0)] = np.inf  # 0 or missing: no limit given
        if kind == "generalized":
            S = np.eye(nv)
            lb = np.concatenate([np.full(6, -np.inf), -effort])
            names = [f"tau_vehicle_{axis}" for axis in ("x", "y", "z", "rx", "ry", "rz")]
        else:
            if not uvms.thrusters:
                raise OptimalControlError(f"actuation='thrusters': model "
                                          f"'{uvms.description.robot_name}' has no thrusters")
            model = uvms.model
            for spec in uvms.thrusters:
                fid = model.getFrameId(spec.link, pin.BODY)
                if int(model.frames[fid].parentJoint) != VEHICLE_JOINT:
                    raise OptimalControlError(
                        f"actuation='thrusters': thruster '{spec.name}' is on link "
                        f"'{spec.link}', which moves with the arm: its generalized matrix "
                        "B(q) depends on q (dB/dq != 0), which this model does not "
                        "differentiate; use actuation='generalized' or put the thruster "
                        "on the vehicle")
            B = uvms.thruster_generalized_matrix(uvms.neutral())
            n = B.shape[1]
            S = np.zeros((nv, n + nd))
            S[:, :n] = B
            S[6:, n:] = np.eye(nd)
            bank = ThrusterBank(uvms.thrusters)
            lb = np.concatenate([bank.min_force, -effort])
            ub_thrust = bank.max_force
            names = [spec.name for spec in uvms.thrusters]
        names += [f"tau_{joint}" for joint in uvms.joint_names]
        ub = -lb
        if kind == "thrusters":
            ub[: len(uvms.thrusters)] = ub_thrust
        S.flags.writeable = False
        lb.flags.writeable = False
        ub.flags.writeable = False
        self.uvms = uvms
        self.kind = kind
        self.nu = int(S.shape[1])
        self.matrix: FloatArray = S
        self.u_lb: FloatArray = lb
        self.u_ub: FloatArray = ub
        self.names: tuple[str, ...] = tuple(names)
        self._bank = ThrusterBank(uvms.thrusters) if kind == "thrusters" else None
        self._pinv = np.linalg.pinv(S)

    def tau(self, u: ArrayLike) -> FloatArray:
        """Generalized force ``S u`` (nv,) [N, N m] of a control u (nu,)."""
        return self.matrix @ self._u(u)

    def control_of(self, tau: ArrayLike) -> FloatArray:
        """The least-norm u with ``S u = tau`` (nu,) (exact: S has full row rank nv).

        For thrusters, the least-squares thruster forces of the vehicle wrench (no
        bounds: :func:`uvms_pin.control.allocate` honours them) and the joint torques.
        """
        tau = np.asarray(tau, dtype=np.float64)
        if tau.shape != (self.uvms.nv,) or not np.all(np.isfinite(tau)):
            raise OptimalControlError(f"tau must be a finite ({self.uvms.nv},) vector, got "
                                      f"shape {tau.shape}")
        return self._pinv @ tau

    def simulator_controls(self, u: ArrayLike) -> FloatArray:
        """What :class:`uvms_pin.sim.Simulator` takes for u, with the same actuation.

        Generalized: u itself. Thrusters: the commands of the forces through each
        thruster's inverse thrust curve (clipped to its command limits), then the joint
        torques; equal to u's effect when the forces are within the force limits.
        """
        u = self._u(u)
        if self._bank is None:
            return u.copy()
        n = len(self._bank.specs)
        return np.concatenate([self._bank.commands(u[:n]), u[n:]])

    def _u(self, u: ArrayLike) -> FloatArray:
        u = np.asarray(u, dtype=np.float64)
        if u.shape != (self.nu,) or not np.all(np.isfinite(u)):
            raise OptimalControlError(f"u must be a finite ({self.nu},) vector "
                                      f"({self.kind} actuation), got shape {u.shape}")
        return u

    def __repr__(self) -> str:
        return f"UVMSActuation({self.kind!r}, nu={self.nu})"


def _frames_model(uvms: UVMS, points: Mapping[str, tuple[str, Sequence[float]]] | None
                  ) -> pin.Model:
    """A copy of ``uvms.model`` with the operational frames ``points`` added."""
    model = pin.Model(uvms.model)
    for name, item in (points or {}).items():
        try:
            link, xyz = item
        except (TypeError, ValueError):
            raise OptimalControlError(f"points['{name}'] must be (link, xyz), got "
                                      f"{item!r}") from None
        if model.existFrame(str(name)):
            raise OptimalControlError(f"points: frame '{name}' is already in the model")
        if not model.existFrame(str(link), pin.BODY):
            raise OptimalControlError(f"points['{name}']: link '{link}' is not in the model "
                                      f"'{uvms.description.robot_name}'")
        p = np.asarray(xyz, dtype=np.float64)
        if p.shape != (3,) or not np.all(np.isfinite(p)):
            raise OptimalControlError(f"points['{name}']: xyz must be 3 finite numbers "
                                      f"[m], got {xyz!r}")
        parent = model.getFrameId(str(link), pin.BODY)
        frame = model.frames[parent]
        model.addFrame(pin.Frame(str(name), frame.parentJoint, parent,
                                 frame.placement * pin.SE3(np.eye(3), p),
                                 pin.FrameType.OP_FRAME))
    return model


class StateUVMS(crocoddyl.StateAbstract):  # type: ignore[misc]
    """The state manifold SE(3) x R^n x R^nv of a UVMS, in Python Pinocchio.

    ``x = [q; v]`` (nq + nv), tangent ``dx = [dq; dv]`` (2 nv); ``integrate`` and
    ``diff`` are Pinocchio's ``integrate``/``difference`` on q (the SE(3) exponential
    of the free flyer) and the sum/difference on v; the Jacobians are Pinocchio's
    ``dIntegrate``, ``dDifference`` and ``dIntegrateTransport``. The same operations
    as ``crocoddyl.StateMultibody``, computed by the ``pin`` module the UVMS uses:
    Crocoddyl's compiled multibody code is built against the Pinocchio of its wheel's
    build, not the installed one: with crocoddyl 3.2.1 and pin 4.1.0,
    ``StateMultibody.integrate`` returns wrong values, ``ResidualModelFramePlacement``
    NaN, and ``DifferentialActionModelFreeFwdDynamics.calcDiff`` crashes the process
    (on example-robot-data's ``talos_arm`` too; with pin 4.0.0 the same wheel is
    right), so nothing here hands a Pinocchio object to Crocoddyl's compiled code.

    Args:
        uvms: The system.
        points: Operational frames to add for the costs, name -> (link, xyz [m] in the
            link frame), e.g. ``{"jaw_tip": ("alpha_wrist_link", (0, 0, -0.19))}``;
            they are added to a copy of ``uvms.model`` (frames do not change the
            dynamics).

    Attributes:
        uvms: The system.
        pinocchio: The Pinocchio model of the costs' kinematics (``uvms.model`` plus
            the points).

    Raises:
        OptimalControlError: for a link that is not in the model, a frame name that is,
            or a point that is not three finite numbers.
    """

    def __init__(self, uvms: UVMS,
                 points: Mapping[str, tuple[str, Sequence[float]]] | None = None):
        uvms = _check_uvms(uvms)
        self.uvms = uvms
        self.pinocchio = _frames_model(uvms, points)
        self._nq_, self._nv_ = uvms.nq, uvms.nv
        crocoddyl.StateAbstract.__init__(self, uvms.nq + uvms.nv, 2 * uvms.nv)
        self._eye = np.eye(uvms.nv)

    def zero(self) -> FloatArray:
        """The neutral configuration at rest."""
        return np.concatenate([self.uvms.neutral(), np.zeros(self._nv_)])

    def rand(self) -> FloatArray:
        """A random state (Crocoddyl's ``rand``, not seeded).

        Positions in [-1, 1] m, a uniform attitude, joints within [-1, 1] rad and their
        limits, velocities standard normal.
        """
        nq, nv = self._nq_, self._nv_
        lo = np.maximum(self.pinocchio.lowerPositionLimit, -1.0)
        hi = np.minimum(self.pinocchio.upperPositionLimit, 1.0)
        return np.concatenate([pin.randomConfiguration(self.pinocchio, lo, hi)[:nq],
                               np.random.default_rng().standard_normal(nv)])

    def diff(self, x0: FloatArray, x1: FloatArray) -> FloatArray:
        """``x1 [-] x0`` (2 nv,)."""
        nq = self._nq_
        return np.concatenate([pin.difference(self.pinocchio, x0[:nq], x1[:nq]),
                               x1[nq:] - x0[nq:]])

    def integrate(self, x: FloatArray, dx: FloatArray) -> FloatArray:
        """``x [+] dx`` (nq + nv,)."""
        nq, nv = self._nq_, self._nv_
        return np.concatenate([pin.integrate(self.pinocchio, x[:nq], dx[:nv]),
                               x[nq:] + dx[nv:]])

    def _pair(self, block: Any, signs: tuple[float, float], firstsecond: Any) -> Any:
        nv = self._nv_
        out = []
        wanted = ((pin.ARG0, signs[0], crocoddyl.Jcomponent.first),
                  (pin.ARG1, signs[1], crocoddyl.Jcomponent.second))
        for arg, sign, component in wanted:
            if firstsecond not in (component, crocoddyl.Jcomponent.both):
                continue
            J = np.zeros((2 * nv, 2 * nv))
            J[:nv, :nv] = block(arg)
            J[nv:, nv:] = sign * self._eye
            out.append(J)
        return out if firstsecond == crocoddyl.Jcomponent.both else out[0]

    def Jdiff(self, x0: FloatArray, x1: FloatArray,  # noqa: N802
              firstsecond: Any = crocoddyl.Jcomponent.both) -> Any:
        """The derivatives of diff(x0, x1) by x0 and x1 (both in a list, or the one asked)."""
        nq = self._nq_
        return self._pair(lambda arg: pin.dDifference(self.pinocchio, x0[:nq], x1[:nq], arg),
                          (-1.0, 1.0), firstsecond)

    def Jintegrate(self, x: FloatArray, dx: FloatArray,  # noqa: N802
                   firstsecond: Any = crocoddyl.Jcomponent.both) -> Any:
        """The derivatives of integrate(x, dx) by x and dx (both in a list, or the one asked)."""
        nq, nv = self._nq_, self._nv_
        return self._pair(lambda arg: pin.dIntegrate(self.pinocchio, x[:nq], dx[:nv], arg),
                          (1.0, 1.0), firstsecond)

    def JintegrateTransport(self, x: FloatArray, dx: FloatArray, Jin: FloatArray,  # noqa: N802, N803
                            firstsecond: Any) -> FloatArray:
        """Jin's columns moved from the tangent space at ``x [+] dx`` to the one at x."""
        nq, nv = self._nq_, self._nv_
        arg = pin.ARG0 if firstsecond == crocoddyl.Jcomponent.first else pin.ARG1
        out = np.array(Jin, dtype=np.float64, copy=True)
        out[:nv] = pin.dIntegrateTransport(self.pinocchio, x[:nq], dx[:nv], out[:nv], arg)
        return out


def _frame_id(state: StateUVMS, frame: str | int) -> int:
    model = state.pinocchio
    if isinstance(frame, str):
        if not model.existFrame(frame):
            raise OptimalControlError(f"frame '{frame}' is not in the state's model (add it "
                                      "with StateUVMS(uvms, points=...))")
        return int(model.getFrameId(frame))
    if isinstance(frame, bool) or not isinstance(frame, (int, np.integer)) or not (
            0 <= frame < len(model.frames)):
        raise OptimalControlError(f"frame must be a frame name or an index in [0, "
                                  f"{len(model.frames)}), got {frame!r}")
    return int(frame)


def _check_state(state: object, what: str) -> StateUVMS:
    if not isinstance(state, StateUVMS):
        raise OptimalControlError(f"{what}: state must be a StateUVMS, got "
                                  f"{type(state).__name__}")
    return state


def _check_nu(nu: object, what: str) -> int:
    if isinstance(nu, bool) or not isinstance(nu, (int, np.integer)) or nu < 1:
        raise OptimalControlError(f"{what}: nu must be a positive integer, got {nu!r}")
    return int(nu)


class ResidualState(crocoddyl.ResidualModelAbstract):  # type: ignore[misc]
    """``r = x [-] x_ref`` (2 nv,): the state's difference from a reference, on the manifold.

    Crocoddyl's ``ResidualModelState``, in Python: Crocoddyl's own computes the cost
    gradient of a state that is not a ``StateMultibody`` as ``Lx = A_r`` (as if
    ``Jdiff`` were the identity), which is wrong on SE(3) (measured: 0.19 off on a
    random attitude; tests/control/test_crocoddyl.py). ``Rx = Jdiff(x_ref, x)[second]``.

    Args:
        state: A :class:`StateUVMS`.
        reference: x_ref (nq + nv,).
        nu: Size of the control.

    Attributes:
        reference: x_ref (settable).
    """

    def __init__(self, state: StateUVMS, reference: ArrayLike, nu: int):
        state = _check_state(state, "ResidualState")
        crocoddyl.ResidualModelAbstract.__init__(
            self, state, state.ndx, _check_nu(nu, "ResidualState"), True, True, False)
        self.reference = reference

    @property
    def reference(self) -> FloatArray:
        """x_ref (nq + nv,)."""
        return self._reference.copy()

    @reference.setter
    def reference(self, value: ArrayLike) -> None:
        x = np.asarray(value, dtype=np.float64)
        if x.shape != (self.state.nx,) or not np.all(np.isfinite(x)):
            raise OptimalControlError(f"ResidualState: reference must be {self.state.nx} "
                                      f"finite numbers [q; v], got shape {x.shape}")
        self._reference = x.copy()

    def calc(self, data: Any, x: FloatArray, u: FloatArray | None = None) -> None:
        """``data.r``."""
        data.r = self.state.diff(self._reference, x)

    def calcDiff(self, data: Any, x: FloatArray, u: FloatArray | None = None) -> None:  # noqa: N802
        """``data.Rx``."""
        data.Rx = self.state.Jdiff(self._reference, x, crocoddyl.Jcomponent.second)


class ResidualFrameTranslation(crocoddyl.ResidualModelAbstract):  # type: ignore[misc]
    """``r = p_WF(q) - p_ref_W`` [m] (3,): a frame's position error in the world frame.

    Crocoddyl's ``ResidualModelFrameTranslation``, evaluated in Python Pinocchio (see
    :class:`StateUVMS`). ``dr/dq = R_WF J_F[:3]`` with J_F the frame's LOCAL Jacobian.

    Args:
        state: A :class:`StateUVMS`.
        frame: Frame name or index in ``state.pinocchio``.
        reference: p_ref_W (3,) [m].
        nu: Size of the control.

    Attributes:
        reference: p_ref_W (settable, e.g. per MPC step).
    """

    def __init__(self, state: StateUVMS, frame: str | int, reference: ArrayLike, nu: int):
        state = _check_state(state, "ResidualFrameTranslation")
        self.frame_id = _frame_id(state, frame)
        crocoddyl.ResidualModelAbstract.__init__(
            self, state, 3, _check_nu(nu, "ResidualFrameTranslation"), True, False, False)
        self.reference = reference

    @property
    def reference(self) -> FloatArray:
        """p_ref_W (3,) [m]."""
        return self._reference.copy()

    @reference.setter
    def reference(self, value: ArrayLike) -> None:
        p = np.asarray(value, dtype=np.float64)
        if p.shape != (3,) or not np.all(np.isfinite(p)):
            raise OptimalControlError(f"ResidualFrameTranslation: reference must be 3 finite "
                                      f"numbers [m], got {value!r}")
        self._reference = p.copy()

    def calc(self, data: Any, x: FloatArray, u: FloatArray | None = None) -> None:
        """``data.r`` (needs the frame placements of ``data.pinocchio``)."""
        data.r = data.pinocchio.oMf[self.frame_id].translation - self._reference

    def calcDiff(self, data: Any, x: FloatArray, u: FloatArray | None = None) -> None:  # noqa: N802
        """``data.Rx`` (needs the joint Jacobians of ``data.pinocchio``)."""
        pd = data.pinocchio
        J = pin.getFrameJacobian(self.state.pinocchio, pd, self.frame_id, pin.LOCAL)
        Rx = np.zeros((3, self.state.ndx))
        Rx[:, : self.state.nv] = pd.oMf[self.frame_id].rotation @ J[:3]
        data.Rx = Rx

    def createData(self, collector: Any) -> Any:  # noqa: N802
        """Residual data reading the Pinocchio data of the collector."""
        return _ResidualFrameData(self, collector)


class ResidualFramePlacement(crocoddyl.ResidualModelAbstract):  # type: ignore[misc]
    """``r = log6(M_ref^-1 M_WF(q))`` (6,) [m, rad]: a frame's pose error, in the frame.

    Crocoddyl's ``ResidualModelFramePlacement`` (linear part first), in Python
    Pinocchio. ``dr/dq = Jlog6(M_ref^-1 M_WF) J_F`` with J_F the LOCAL Jacobian.

    Args:
        state: A :class:`StateUVMS`.
        frame: Frame name or index in ``state.pinocchio``.
        reference: M_ref, a ``pinocchio.SE3`` in the world frame.
        nu: Size of the control.
    """

    def __init__(self, state: StateUVMS, frame: str | int, reference: pin.SE3, nu: int):
        state = _check_state(state, "ResidualFramePlacement")
        self.frame_id = _frame_id(state, frame)
        if not isinstance(reference, pin.SE3):
            raise OptimalControlError("ResidualFramePlacement: reference must be a "
                                      f"pinocchio.SE3, got {type(reference).__name__}")
        crocoddyl.ResidualModelAbstract.__init__(
            self, state, 6, _check_nu(nu, "ResidualFramePlacement"), True, False, False)
        self.reference = reference
        self._inverse = reference.inverse()

    def calc(self, data: Any, x: FloatArray, u: FloatArray | None = None) -> None:
        """``data.r`` (needs the frame placements of ``data.pinocchio``)."""
        data.rMf = self._inverse * data.pinocchio.oMf[self.frame_id]
        data.r = pin.log6(data.rMf).vector

    def calcDiff(self, data: Any, x: FloatArray, u: FloatArray | None = None) -> None:  # noqa: N802
        """``data.Rx`` (needs calc and the joint Jacobians of ``data.pinocchio``)."""
        J = pin.getFrameJacobian(self.state.pinocchio, data.pinocchio, self.frame_id,
                                 pin.LOCAL)
        Rx = np.zeros((6, self.state.ndx))
        Rx[:, : self.state.nv] = pin.Jlog6(data.rMf) @ J
        data.Rx = Rx

    def createData(self, collector: Any) -> Any:  # noqa: N802
        """Residual data reading the Pinocchio data of the collector."""
        return _ResidualFrameData(self, collector)


class _ResidualFrameData(crocoddyl.ResidualDataAbstract):  # type: ignore[misc]
    def __init__(self, model: Any, collector: Any):
        crocoddyl.ResidualDataAbstract.__init__(self, model, collector)
        try:
            self.pinocchio = collector.pinocchio
        except AttributeError:
            raise OptimalControlError(
                "a frame residual needs the data of a DifferentialActionModelUVMS (a "
                "collector with Pinocchio data)") from None
        self.rMf = pin.SE3.Identity()


class DifferentialActionModelUVMS(crocoddyl.DifferentialActionModelAbstract):  # type: ignore[misc]
    """Forward dynamics of the UVMS with the fluid, as a Crocoddyl model (module docstring).

    Args:
        uvms: The system (its fluid, current and hydrodynamic options are the model's).
        costs: A ``crocoddyl.CostModelSum`` on a :class:`StateUVMS` of this uvms, built
            with ``nu`` equal to the actuation's, of the residuals
            ``crocoddyl.ResidualModelControl``, :class:`ResidualState`,
            :class:`ResidualFrameTranslation` and :class:`ResidualFramePlacement`.
        actuation: ``"generalized"``, ``"thrusters"`` or a :class:`UVMSActuation`.

    Raises:
        OptimalControlError: naming the argument that does not fit.
    """

    def __init__(self, uvms: UVMS, costs: Any, actuation: str | UVMSActuation = "generalized"):
        uvms = _check_uvms(uvms)
        if isinstance(actuation, str):
            actuation = UVMSActuation(uvms, actuation)
        elif not isinstance(actuation, UVMSActuation):
            raise OptimalControlError("actuation must be 'generalized', 'thrusters' or a "
                                      f"UVMSActuation, got {type(actuation).__name__}")
        elif actuation.uvms is not uvms:
            raise OptimalControlError("actuation was built for another UVMS object")
        if not isinstance(costs, crocoddyl.CostModelSum):
            raise OptimalControlError("costs must be a crocoddyl.CostModelSum, got "
                                      f"{type(costs).__name__}")
        state = costs.state
        if not isinstance(state, StateUVMS):
            raise OptimalControlError("costs must be built on a StateUVMS of this uvms, "
                                      f"got a {type(state).__name__}")
        if state.uvms is not uvms:
            raise OptimalControlError("costs: its StateUVMS was built for another UVMS object")
        if costs.nu != actuation.nu:
            raise OptimalControlError(
                f"costs: built with nu = {costs.nu}, the {actuation.kind} actuation has "
                f"nu = {actuation.nu}")
        for name, item in costs.costs.todict().items():
            residual = item.cost.residual
            if not isinstance(residual, _ALLOWED_RESIDUALS):
                raise OptimalControlError(
                    f"costs['{name}']: residual {type(residual).__name__} is not supported; "
                    "use ResidualState, crocoddyl.ResidualModelControl, "
                    "ResidualFrameTranslation or ResidualFramePlacement")
        warn_without_fins(uvms, "DifferentialActionModelUVMS")
        crocoddyl.DifferentialActionModelAbstract.__init__(self, state, actuation.nu, costs.nr)
        self.uvms = uvms
        self.costs = costs
        self.actuation = actuation
        self.u_lb = actuation.u_lb.copy()
        self.u_ub = actuation.u_ub.copy()
        self._kinematics = state.pinocchio
        # the kinematics are computed only for costs that read them
        self._frames = any(isinstance(item.cost.residual, _FRAME_RESIDUALS)
                           for item in costs.costs.todict().values())
        self._S = np.ascontiguousarray(actuation.matrix)
        self._identity = actuation.kind == "generalized"
        self._nq = uvms.nq
        self._disturbance = np.zeros(uvms.nv)

    @property
    def disturbance(self) -> FloatArray:
        """The disturbance d (nv,) [N, N m] added to ``S u`` (module docstring); a copy."""
        return self._disturbance.copy()

    @disturbance.setter
    def disturbance(self, value: ArrayLike) -> None:
        d = np.asarray(value, dtype=np.float64)
        if d.shape != (self.uvms.nv,) or not np.all(np.isfinite(d)):
            raise OptimalControlError(f"disturbance must be {self.uvms.nv} finite numbers "
                                      f"[N, N m], got {value!r}")
        self._disturbance = d.copy()

    def calc(self, data: DifferentialActionDataUVMS, x: FloatArray,
             u: FloatArray | None = None) -> None:
        """``data.xout = a(q, v, S u)`` and the cost; with u None (terminal) the cost only.

        A finite (x, u) whose dynamics overflow float64 (|v| ~ 1e150, as a diverging
        line-search trial reaches) gives ``cost = inf`` and ``xout = 0``, so that
        FDDP's line search rejects the step instead of the solve failing; a non-finite
        x or u raises :class:`OptimalControlError`.
        """
        q, v = x[: self._nq], x[self._nq:]
        if u is not None:
            tau = u if self._identity else self._S @ u
            data.tau = np.array(tau, dtype=np.float64) + self._disturbance
            try:
                data.xout = self.uvms.forward_dynamics(q, v, data.tau)
            except StateError as exc:
                if not (np.all(np.isfinite(x)) and np.all(np.isfinite(u))):
                    raise OptimalControlError(f"calc: x and u must be finite ({exc})") from None
                # finite, but the dynamics overflow float64 (a trial step of a line
                # search far out): an infinite cost, which Crocoddyl's solvers reject
                data.xout = np.zeros(self.uvms.nv)
                data.cost = np.inf
                return
        if self._frames:
            pin.forwardKinematics(self._kinematics, data.pinocchio, q)
            pin.updateFramePlacements(self._kinematics, data.pinocchio)
        if u is None:
            self.costs.calc(data.costs, x)
        else:
            self.costs.calc(data.costs, x, u)
        data.cost = data.costs.cost

    def calcDiff(self, data: DifferentialActionDataUVMS, x: FloatArray,  # noqa: N802
                 u: FloatArray | None = None) -> None:
        """``Fx``, ``Fu`` (exact) and the cost derivatives at (x, u); call calc first."""
        q, v = x[: self._nq], x[self._nq:]
        if self._frames:
            pin.computeJointJacobians(self._kinematics, data.pinocchio, q)
            pin.updateFramePlacements(self._kinematics, data.pinocchio)
        if u is None:
            self.costs.calcDiff(data.costs, x)
            return
        da_dq, da_dv, da_dtau = self.uvms.forward_dynamics_derivatives(q, v, data.tau)
        data.Fx = np.hstack([da_dq, da_dv])
        data.Fu = da_dtau if self._identity else da_dtau @ self._S
        self.costs.calcDiff(data.costs, x, u)

    def quasiStatic(self, data: DifferentialActionDataUVMS, x: FloatArray,  # noqa: N802
                    maxiter: int = 100, tol: float = 1e-9) -> FloatArray:
        """The least-norm u that holds the state still (a = 0): ``S u = h(q, v) - d``.

        With v = 0 and a current this is the control that holds station against it.
        ``maxiter`` and ``tol`` are Crocoddyl's signature; the answer is exact.
        """
        q, v = x[: self._nq], x[self._nq:]
        return self.actuation.control_of(self.uvms.nonlinear_effects(q, v)
                                         - self._disturbance)

    def createData(self) -> DifferentialActionDataUVMS:  # noqa: N802
        """A new data object (its own Pinocchio data and cost data)."""
        return DifferentialActionDataUVMS(self)


_FRAME_RESIDUALS = (ResidualFrameTranslation, ResidualFramePlacement)
_ALLOWED_RESIDUALS = (crocoddyl.ResidualModelControl, ResidualState,
                      ResidualFrameTranslation, ResidualFramePlacement)


class DifferentialActionDataUVMS(crocoddyl.DifferentialActionDataAbstract):  # type: ignore[misc]
    """Data of :class:`DifferentialActionModelUVMS`.

    Attributes:
        pinocchio: Pinocchio data of the state's model (the costs read its kinematics).
        multibody: ``crocoddyl.DataCollectorMultibody`` over it.
        costs: The cost data (sharing ``Lx``, ``Lu``, ... with this data).
        tau: The generalized force of the last ``calc`` with a control, ``S u + d``
            (nv,) [N, N m].
    """

    def __init__(self, model: DifferentialActionModelUVMS):
        crocoddyl.DifferentialActionDataAbstract.__init__(self, model)
        self.pinocchio = pin.Data(model.state.pinocchio)
        self.multibody = crocoddyl.DataCollectorMultibody(self.pinocchio)
        self.costs = model.costs.createData(self.multibody)
        self.costs.shareMemory(self)
        self.tau = np.zeros(model.uvms.nv)
