"""Crocoddyl's differential action model of the UVMS, compiled, with the fluid inside.

``DifferentialActionModelUVMS(uvms, costs, actuation)`` is a subclass of Crocoddyl's C++
``DifferentialActionModelAbstract`` (``uvms_pin.native._crocoddyl``, built from
``uvms_pin/native/src/crocoddyl``): every Crocoddyl integrator
(``IntegratedActionModelEuler``, ``IntegratedActionModelRK``) and solver (FDDP, DDP,
Box-FDDP, mim-solvers' CSQP) runs it in C++, with no Python call per knot:

* state ``x = [q; v]`` on ``crocoddyl.StateMultibody(uvms.model)`` (:func:`multibody_state`
  adds operational frames such as a tool point): ``q`` in SE(3) x R^n with the
  quaternion (x, y, z, w), ``v`` the vehicle twist in its frame {0} then the joint
  rates, as :class:`uvms_pin.UVMS`; tangent ``dx = [dq; dv]`` (2 nv);
* dynamics ``xout = a = M(q)^-1 (tau + d - h(q, v))``, ``tau`` the actuation's, ``d``
  the settable ``disturbance`` (nv,) [N, N m] (an observer's estimate of an unknown
  current, :class:`uvms_pin.control.MPC`): the project's compiled core (the
  articulated-body algorithm with added mass, drag, buoyancy, gravity and the current
  of ``uvms.fluid`` inside the recursions), the same numbers as
  :meth:`uvms_pin.UVMS.forward_dynamics`;
* derivatives ``Fx = [da/dq, da/dv] + M^-1 dtau/dx`` and ``Fu = M^-1 dtau/du`` (the
  core's exact forward-dynamics derivatives, da/dq in the tangent of q as Pinocchio's
  and Crocoddyl's); d is constant, so it adds no term of its own;
* costs: a ``crocoddyl.CostModelSum`` on that state of Crocoddyl's own residuals of a
  free (contactless) model: state, control, joint effort and acceleration, frame
  placement, translation, rotation, velocity, acceleration, centre of mass: ``calc``
  leaves Pinocchio's forward kinematics at (q, v, a) in the data's Pinocchio data (and the
  centre of mass when a cost reads it) and ``calcDiff`` their derivatives, as Crocoddyl's
  ``DifferentialActionModelFreeFwdDynamics`` does; ``ResidualModelControlGrav`` is refused
  (its gravity is the rigid model's, without buoyancy).

Actuation (:class:`UVMSActuation`, or any ``crocoddyl.ActuationModelAbstract``):

* ``"generalized"``: ``u = tau`` (nv,): the vehicle wrench ``[R_C0; T_C0]`` in {0}
  [N, N m] (eq. 40.11) and the joint torques [N m] (eq. 40.12): Crocoddyl's
  ``ActuationModelFull``;
* ``"thrusters"``: ``u = [f; joint torques]`` (n_thrusters + nv - 6,), thruster forces [N]
  (not commands: :meth:`UVMSActuation.simulator_controls` converts) and joint torques;
  ``tau = B(q) f + [0; tau_joints]``, thrusters on any link: ``B(q)`` from the joints'
  Jacobians, with its derivative ``d(B(q) f)/dq`` (``ActuationModelThrustersUVMS``,
  ``uvms_pin/native/src/crocoddyl/thruster_actuation.hpp``).

Control bounds ``u_lb``/``u_ub`` are the thrusters' force limits (the ends of their
curves) and the joints' URDF effort limits (infinite for the generalized vehicle wrench);
FDDP ignores them, ``crocoddyl.SolverBoxFDDP`` enforces them.

Thread safety: ``calc`` and ``calcDiff`` on distinct data objects may run in several
threads at once (the core takes a workspace per call; each data holds its own Pinocchio
data), as ``crocoddyl.ShootingProblem(...).nthreads`` does; one data object is not to be
shared between threads (as in Crocoddyl), and ``disturbance`` is not to be set while a
solve runs (the MPC sets it between solves).

A call the compiled core refuses (a non-unit quaternion, a non-finite state or tau) keeps
its status in the data and gives an infinite cost (Crocoddyl's solvers reject the step;
nothing is thrown inside Crocoddyl's OpenMP loops); the Python entries raise it as
:class:`OptimalControlError`. A quaternion unit to 1e-6 (a measured state in float32) is
normalized first.

The import refuses a pin / crocoddyl pair other than the one the compiled models are
built for (:mod:`uvms_pin.control.versions`).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
import pinocchio as pin
from numpy.typing import ArrayLike, NDArray

from uvms_pin.control.versions import (
    DependencyError,
    check_build,
    check_versions,
    library_versions,
)
from uvms_pin.errors import UVMSError
from uvms_pin.sim.fin_drive import warn_without_fins

__all__ = [
    "ACTUATIONS",
    "CrocoddylMissingError",
    "DependencyError",
    "OptimalControlError",
    "UVMSActuation",
    "DifferentialActionModelUVMS",
    "multibody_state",
]

FloatArray = NDArray[np.float64]

ACTUATIONS = ("generalized", "thrusters")
"""What the control u of :class:`DifferentialActionModelUVMS` is (module docstring)."""


class CrocoddylMissingError(UVMSError, ImportError):
    """Crocoddyl is not installed (it is a dependency of uvms-pin: reinstall it)."""


class OptimalControlError(UVMSError, ValueError):
    """A Crocoddyl model of the UVMS is asked with bad arguments (naming the argument)."""


try:
    import crocoddyl
except ImportError as exc:  # pragma: no cover - a dependency of the package
    raise CrocoddylMissingError(
        "uvms_pin.control.crocoddyl needs the crocoddyl package: pip install "
        f"'crocoddyl==3.2.1' (import crocoddyl failed: {exc})") from exc

check_versions(pin.__version__, crocoddyl.__version__)
if (_libraries := library_versions()) is not None:
    check_versions(*_libraries)  # the C++ libraries loaded, not only the Python modules
from uvms_pin.native._compiled import compiled_module  # noqa: E402

_crocoddyl = compiled_module("_crocoddyl")  # after the check: compiled against them

check_build(_crocoddyl.PINOCCHIO_VERSION, _crocoddyl.CROCODDYL_VERSION, pin.__version__,
            crocoddyl.__version__)

from uvms_pin.native import as_arguments  # noqa: E402
from uvms_pin.native.packing import pack_model  # noqa: E402
from uvms_pin.readers.thrusters import ThrusterBank  # noqa: E402
from uvms_pin.system import UVMS  # noqa: E402

VEHICLE_JOINT = 1
"""Index of the free-flyer joint in a UVMS Pinocchio model (joint 0 is the universe)."""


def _check_uvms(uvms: object) -> UVMS:
    if not isinstance(uvms, UVMS):
        raise OptimalControlError(f"uvms must be a uvms_pin.UVMS, got {type(uvms).__name__}")
    return uvms


def multibody_state(uvms: UVMS, points: Mapping[str, tuple[str, Sequence[float]]] | None = None
                    ) -> Any:
    """``crocoddyl.StateMultibody`` of ``uvms.model`` with operational frames added.

    Args:
        uvms: The system.
        points: ``{frame name: (link, xyz)}``: a frame at ``xyz`` [m] in the link's frame
            (a tool point for ``crocoddyl.ResidualModelFrameTranslation``).

    Raises:
        OptimalControlError: for an unknown link, a taken name or a bad point.
    """
    uvms = _check_uvms(uvms)
    if points is not None and not isinstance(points, Mapping):
        raise OptimalControlError(f"points must be a mapping, got {type(points).__name__}")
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
    return crocoddyl.StateMultibody(model)


def _effort_limits(uvms: UVMS) -> FloatArray:
    effort = np.asarray(uvms.model.effortLimit[6:], dtype=np.float64).copy()
    effort[~(effort > 0.0)] = np.inf  # 0 or missing: no limit given
    return effort


class UVMSActuation:
    """The actuation ``tau = S(q) u`` of a UVMS (module docstring).

    Args:
        uvms: The system.
        kind: ``"generalized"`` (u = tau) or ``"thrusters"`` (u = thruster forces [N],
            then joint torques [N m]; thrusters on any link).

    Attributes:
        kind: The kind.
        nu: Size of u.
        u_lb: Lower bounds of u [N, N m] (thruster force limits, joint effort limits,
            -inf for the generalized vehicle wrench).
        u_ub: Upper bounds of u.
        names: One name per entry of u.
        constant: Whether S does not depend on q (generalized, or every thruster on the
            vehicle link).

    Raises:
        OptimalControlError: for an unknown kind or thrusters on a model without any.
    """

    def __init__(self, uvms: UVMS, kind: str = "generalized"):
        uvms = _check_uvms(uvms)
        if kind not in ACTUATIONS:
            raise OptimalControlError(f"actuation must be one of {ACTUATIONS}, got {kind!r}")
        effort = _effort_limits(uvms)
        if kind == "generalized":
            lb = np.concatenate([np.full(6, -np.inf), -effort])
            ub = -lb
            names = [f"tau_vehicle_{axis}" for axis in ("x", "y", "z", "rx", "ry", "rz")]
            self._bank = None
        else:
            if not uvms.thrusters:
                raise OptimalControlError(f"actuation='thrusters': model "
                                          f"'{uvms.description.robot_name}' has no thrusters")
            self._bank = ThrusterBank(uvms.thrusters)
            lb = np.concatenate([self._bank.min_force, -effort])
            ub = np.concatenate([self._bank.max_force, effort])
            names = [spec.name for spec in uvms.thrusters]
        names += [f"tau_{joint}" for joint in uvms.joint_names]
        lb.flags.writeable = False
        ub.flags.writeable = False
        self.uvms = uvms
        self.kind = kind
        self.nu = len(names)
        self.u_lb: FloatArray = lb
        self.u_ub: FloatArray = ub
        self.names: tuple[str, ...] = tuple(names)
        self.constant = kind == "generalized" or not uvms.thruster_geometry.depends_on_configuration

    def matrix(self, q: ArrayLike | None = None) -> FloatArray:
        """S(q), shape (nv, nu) (q may be left out when S is constant)."""
        nv = self.uvms.nv
        if self._bank is None:
            return np.eye(nv)
        if q is None:
            if not self.constant:
                raise OptimalControlError("q is needed: a thruster on an arm link makes S "
                                          "depend on q")
            q = self.uvms.neutral()
        B = self.uvms.thruster_generalized_matrix(q)
        n = B.shape[1]
        S = np.zeros((nv, self.nu))
        S[:, :n] = B
        S[6:, n:] = np.eye(nv - 6)
        return S

    def tau(self, u: ArrayLike, q: ArrayLike | None = None) -> FloatArray:
        """Generalized force ``S(q) u`` (nv,) [N, N m] of a control u (nu,)."""
        return self.matrix(q) @ self._u(u)

    def control_of(self, tau: ArrayLike, q: ArrayLike | None = None) -> FloatArray:
        """The least-norm u with ``S(q) u = tau`` (nu,) (exact: S has full row rank nv).

        For thrusters, the least-squares thruster forces of the vehicle wrench (no
        bounds: :func:`uvms_pin.control.allocate` honours them) and the joint torques.
        """
        tau = np.asarray(tau, dtype=np.float64)
        if tau.shape != (self.uvms.nv,) or not np.all(np.isfinite(tau)):
            raise OptimalControlError(f"tau must be a finite ({self.uvms.nv},) vector, got "
                                      f"shape {tau.shape}")
        return np.linalg.pinv(self.matrix(q)) @ tau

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

    def model(self, state: Any) -> Any:
        """The compiled Crocoddyl actuation model on ``state`` (a StateMultibody of the uvms).

        ``crocoddyl.ActuationModelFull`` (generalized, with this actuation's bounds set
        on the action model) or ``ActuationModelThrustersUVMS`` (thrusters).
        """
        if self._bank is None:
            return crocoddyl.ActuationModelFull(state)
        geometry = self.uvms.thruster_geometry
        joints, wrenches = [], []
        for column in geometry.columns:
            frame = geometry.model.frames[column.frame_id]
            joints.append(int(frame.parentJoint))
            wrenches.append(frame.placement.act(pin.Force(column.unit_wrench_L)).vector)
        return _crocoddyl.ActuationModelThrustersUVMS(
            state, joints, np.array(wrenches, dtype=np.float64).T.copy(),
            np.asarray(self.u_lb, dtype=np.float64), np.asarray(self.u_ub, dtype=np.float64))

    def _u(self, u: ArrayLike) -> FloatArray:
        u = np.asarray(u, dtype=np.float64)
        if u.shape != (self.nu,) or not np.all(np.isfinite(u)):
            raise OptimalControlError(f"u must be a finite ({self.nu},) vector "
                                      f"({self.kind} actuation), got shape {u.shape}")
        return u

    def __repr__(self) -> str:
        return f"UVMSActuation({self.kind!r}, nu={self.nu})"


def _same_structure(model: pin.Model, other: pin.Model) -> bool:
    """The two models have the same joints, placements and inertias.

    (The state's model may add frames to the uvms's.)
    """
    if (model.nq, model.nv, model.njoints) != (other.nq, other.nv, other.njoints):
        return False
    return all(
        model.names[j] == other.names[j] and model.parents[j] == other.parents[j]
        and model.joints[j].shortname() == other.joints[j].shortname()
        and np.array_equal(model.jointPlacements[j].homogeneous,
                           other.jointPlacements[j].homogeneous)
        and np.array_equal(model.inertias[j].matrix(), other.inertias[j].matrix())
        for j in range(model.njoints))


_REFUSED_RESIDUALS = {
    "ResidualModelControlGrav": "its gravity is the rigid model's, without buoyancy or the "
                                "fluid (use ResidualModelControl)",
}
"""Crocoddyl's residuals that do not mean what they say on a UVMS, and why."""

_CENTER_OF_MASS_RESIDUALS = ("ResidualModelCoMPosition",)
"""Residuals that read the centre of mass and its Jacobian (computed for them only)."""

_PLACEMENT_RESIDUALS = ("ResidualModelState", "ResidualModelControl", "ResidualModelJointEffort",
                        "ResidualModelJointAcceleration", "ResidualModelFrameTranslation",
                        "ResidualModelFramePlacement", "ResidualModelFrameRotation",
                        "ResidualModelCoMPosition")
"""Residuals that read no velocity or acceleration kinematics: with only these, the model
computes the placements and joint Jacobians alone (``placements_only``); any other
residual gets the full kinematics and their derivatives."""


def _residual_names(costs: Any) -> list[tuple[str, str]]:
    return [(name, type(item.cost.residual).__name__)
            for name, item in costs.costs.todict().items()]


def _core_arrays(uvms: UVMS) -> dict[str, Any]:
    """The packed arrays of the uvms's compiled core (the nanobind core's arguments)."""
    arrays = {**as_arguments(pack_model(uvms.model)), **as_arguments(uvms.core.constants)}
    return {k: np.ascontiguousarray(v) if isinstance(v, np.ndarray) else v
            for k, v in arrays.items()}


class DifferentialActionModelUVMS(_crocoddyl.DifferentialActionModelUVMS):  # type: ignore[misc]
    """Forward dynamics of the UVMS with the fluid, as a compiled Crocoddyl model.

    Args:
        uvms: The system (its fluid, current and hydrodynamic options are the model's).
        costs: A ``crocoddyl.CostModelSum`` on a ``crocoddyl.StateMultibody`` of
            ``uvms.model`` (or :func:`multibody_state`), built with ``nu`` equal to the
            actuation's, of any of Crocoddyl's residuals.
        actuation: ``"generalized"``, ``"thrusters"``, a :class:`UVMSActuation` or any
            ``crocoddyl.ActuationModelAbstract`` on the same state.

    Attributes:
        uvms: The system.
        uvms_actuation: The :class:`UVMSActuation` (None for a Crocoddyl actuation given).
        disturbance: The generalized disturbance d (nv,) [N, N m] added to the actuation's
            tau (settable; zero at construction).

    Raises:
        OptimalControlError: naming the argument that does not fit.
    """

    def __init__(self, uvms: UVMS, costs: Any, actuation: Any = "generalized"):
        uvms = _check_uvms(uvms)
        if not isinstance(costs, crocoddyl.CostModelSum):
            raise OptimalControlError("costs must be a crocoddyl.CostModelSum, got "
                                      f"{type(costs).__name__}")
        state = costs.state
        if not isinstance(state, crocoddyl.StateMultibody):
            raise OptimalControlError("costs must be built on a crocoddyl.StateMultibody of "
                                      f"uvms.model, got a {type(state).__name__}")
        if not _same_structure(state.pinocchio, uvms.model):
            raise OptimalControlError("costs: its StateMultibody's Pinocchio model is not "
                                      f"the model of '{uvms.description.robot_name}'")
        uvms_actuation = None
        if isinstance(actuation, str):
            actuation = UVMSActuation(uvms, actuation)
        if isinstance(actuation, UVMSActuation):
            if actuation.uvms is not uvms:
                raise OptimalControlError("actuation was built for another UVMS object")
            uvms_actuation, actuation = actuation, actuation.model(state)
        elif not isinstance(actuation, crocoddyl.ActuationModelAbstract):
            raise OptimalControlError("actuation must be 'generalized', 'thrusters', a "
                                      "UVMSActuation or a crocoddyl.ActuationModelAbstract, "
                                      f"got {type(actuation).__name__}")
        if not (isinstance(actuation.state, crocoddyl.StateMultibody)
                and _same_structure(actuation.state.pinocchio, uvms.model)):
            raise OptimalControlError("actuation: its state must be a crocoddyl.StateMultibody "
                                      f"of the model of '{uvms.description.robot_name}'")
        for name, kind in _residual_names(costs):
            if kind in _REFUSED_RESIDUALS:
                raise OptimalControlError(f"costs['{name}']: {kind} is refused: "
                                          f"{_REFUSED_RESIDUALS[kind]}")
        if costs.nu != actuation.nu:
            raise OptimalControlError(f"costs: built with nu = {costs.nu}, the actuation has "
                                      f"nu = {actuation.nu}")
        warn_without_fins(uvms, "DifferentialActionModelUVMS")
        try:
            super().__init__(_core_arrays(uvms), state, actuation, costs)
        except (ValueError, RuntimeError) as exc:  # pragma: no cover - checked above
            raise OptimalControlError(f"the compiled action model refused: {exc}") from None
        kinds = [kind for _, kind in _residual_names(costs)]
        self.center_of_mass = any(kind in _CENTER_OF_MASS_RESIDUALS for kind in kinds)
        self.placements_only = all(kind in _PLACEMENT_RESIDUALS for kind in kinds)
        self.uvms = uvms
        self.uvms_actuation = uvms_actuation
        if uvms_actuation is not None:
            self.u_lb = np.array(uvms_actuation.u_lb)
            self.u_ub = np.array(uvms_actuation.u_ub)

    def calc(self, data: Any, x: ArrayLike, u: ArrayLike | None = None) -> None:
        """``data.xout = a(q, v, tau + d)`` and the cost; with u None (terminal) the cost only.

        A finite (x, u) whose dynamics overflow float64 (|v| ~ 1e150, as a diverging
        line-search trial reaches) gives ``cost = inf`` and ``xout = 0`` (Crocoddyl's
        solvers reject the step); a non-finite x or u, a wrong size or another model's
        data raises :class:`OptimalControlError`. (Crocoddyl's solvers call the compiled
        calc directly, not this Python entry.)
        """
        _compiled("calc", super().calc, data, x, u)

    def calcDiff(self, data: Any, x: ArrayLike, u: ArrayLike | None = None) -> None:  # noqa: N802
        """``Fx``, ``Fu`` (exact) and the cost derivatives at (x, u).

        This entry runs calc at (x, u) first, so that it never reads another call's tau.
        """
        _compiled("calcDiff", super().calcDiff, data, x, u)

    def quasiStatic(self, data: Any, x: ArrayLike, maxiter: int = 100,  # noqa: N802
                    tol: float = 1e-9) -> FloatArray:
        """The u that holds x's configuration still at zero velocity (a = 0), as Crocoddyl's.

        ``tau = h(q, 0) - d``, then the actuation's ``commands(tau)``: exact for a full
        rank S (u = tau generalized, the least-norm forces and torques of the thrusters);
        for an underactuated Crocoddyl actuation, its own commands.
        """
        return np.array(_compiled("quasiStatic", super().quasiStatic, data, x, maxiter, tol))

    @property
    def disturbance(self) -> FloatArray:
        """The disturbance d (nv,) [N, N m] added to the actuation's tau; a copy."""
        return np.array(_crocoddyl.DifferentialActionModelUVMS.disturbance.__get__(self))

    @disturbance.setter
    def disturbance(self, value: ArrayLike) -> None:
        d = np.asarray(value, dtype=np.float64) if _is_numeric(value) else None
        if d is None or d.shape != (self.uvms.nv,) or not np.all(np.isfinite(d)):
            raise OptimalControlError(f"disturbance must be {self.uvms.nv} finite numbers "
                                      f"[N, N m], got {value!r}")
        _crocoddyl.DifferentialActionModelUVMS.disturbance.__set__(self, d)


def _is_numeric(value: object) -> bool:
    try:
        np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError):
        return False
    return True


def _compiled(name: str, method: Any, data: Any, x: ArrayLike, *rest: Any) -> Any:
    """A compiled entry, its errors as one-line :class:`OptimalControlError`.

    A None control (the terminal knot's) is left out of the call.
    """
    args = [a for a in rest if a is not None] if name != "quasiStatic" else list(rest)
    try:
        return method(data, x, *args)
    except (ValueError, RuntimeError, TypeError) as exc:
        raise OptimalControlError(f"{name}: {_first_line(exc)}") from None


def _first_line(exc: BaseException) -> str:
    """The first line of a compiled call's error (boost's ArgumentError spans several)."""
    text = str(exc).strip().splitlines()
    return text[0] if text else type(exc).__name__
