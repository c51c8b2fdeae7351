"""Fin forces of UUV Simulator's fin plugin, exactly, and their generalized force.

A fin (:class:`uvms_pin.readers.uuv_fins.FinSpec`) is a link L whose joint is locked
at 0 in the rigid model; its angle ``delta`` [rad] is an input. Per fin, as
``FinPlugin::OnUpdate`` (``uuv_gazebo_plugins/src/FinPlugin.cc``:137-186 at commit
bfb40cb1, ``FP``) and ``LiftDragModel.cc`` (``LD``) compute it:

1. the fin frame at the angle: ``R_WL = R_WL0 Rot(a_L, delta - delta_lock)`` (the
   joint turns L about its axis ``a_L``, through L's origin, so the origin does not
   move; ``L0`` is the locked frame, at ``delta_lock``, 0 by default);
2. the velocity of L's origin relative to the current, ``v_W = v_O,W - v_c,W`` (FP:172;
   Gazebo's ``WorldLinearVel`` is the link origin's), projected into the lift-drag
   plane, the plane normal to L's z axis ``n = R_WL e_z``: ``n x (v_W x n)``
   (FP:169-173), expressed in L: ``v = R_WL^T n x (v_W x n)`` (FP:174);
3. the angle of attack ``angle = atan2(v_y, v_x)``, folded into [-pi/2, pi/2] by
   ``+-pi`` (the flow from behind, LD:114-125 and 206-218), ``u = |v|``;
4. the lift and drag magnitudes, ``Quadratic`` (LD:127-132):
   ``lift = C_L angle u^2``, ``drag = C_D angle^2 u^2``; ``TwoLines`` (LD:220-261):
   ``alpha = angle + a0`` folded into [-pi/2, pi/2], ``q = rho u^2 / 2``,
   ``c_L = cla alpha``, ``c_D = cda alpha`` below stall (``|alpha| <= alpha_stall``),
   above it ``c_L = cla alpha_s + cla_stall (alpha - alpha_s)``,
   ``c_D = cda alpha_s + cda_stall (alpha - alpha_s)``, and below ``-alpha_s``
   ``c_L = -cla alpha_s + cda_stall (alpha + alpha_s)``,
   ``c_D = -cda alpha_s + cda_stall (alpha + alpha_s)``; ``lift = c_L q A``,
   ``drag = c_D q A``. Two details of LD kept as written: the negative-stall lift uses
   ``cda_stall`` (LD:248-249; Gazebo's LiftDragPlugin, which LD follows, uses
   ``cla_stall``), and the drag coefficient keeps its sign (Gazebo takes ``|c_D|``),
   so a TwoLines fin with ``cda != 0`` at a negative angle of attack is pushed
   forward;
5. the force in L: ``F = lift e_l + drag e_d`` with ``e_l = -normalize(e_z x v)`` and
   ``e_d = normalize(-v)``, the unfolded ``v`` (LD:134-138, 263-266), where
   ignition-math's ``Normalize`` leaves a vector of length <= 1e-6 as it is
   (``Vector3::Normalize`` with ``equal``'s tolerance 1e-6, ``Helpers.hh``); so zero
   velocity gives zero force, never NaN;
6. the force acts at L's center of mass (``AddRelativeForce``, FP:179; Gazebo applies
   it at the center of mass).

As a wrench about L0's origin in L0: ``w = [R F; (R c_L) x (R F)]`` with
``R = Rot(a_L, delta - delta_lock)`` and ``c_L`` the center of mass, and its generalized
force ``J_L0(q)^T w`` through L0's LOCAL Jacobian (virtual work, as every body wrench,
docs/design.md). The fin dynamics (a time constant) is not simulated: ``delta`` is the
steady state of the commanded angle (:meth:`~uvms_pin.readers.uuv_fins.FinSpec.angle`).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from typing import TYPE_CHECKING

import numpy as np
import pinocchio as pin
from numpy.typing import ArrayLike, NDArray

from hydrodynamics import Fluid
from uvms_pin._arrays import as_vector
from uvms_pin.errors import StateError, UVMSError
from uvms_pin.readers.uuv_fins import FinSpec, LiftDragModel, QuadraticLiftDrag

if TYPE_CHECKING:
    from uvms_pin.readers import URDFDescription

__all__ = [
    "NORMALIZE_TOLERANCE",
    "FinForces",
    "FinMethods",
    "fin_force_L",
    "fin_plane_velocity_L",
    "folded_angle_of_attack",
    "lift_drag_magnitudes",
]

FloatArray = NDArray[np.float64]

NORMALIZE_TOLERANCE = 1e-6
"""ignition-math's ``Vector3::Normalize`` leaves a vector this short (or shorter) as it is
(``equal(d, 0)`` with the default tolerance 1e-6, ignition/math/Helpers.hh)."""

_E_Z = np.array([0.0, 0.0, 1.0])


def _ign_normalize(x: FloatArray) -> FloatArray:
    """ignition-math's ``Normalize``: ``x / |x|``, or x itself when ``|x| <= 1e-6``."""
    d = float(np.linalg.norm(x))
    return x / d if abs(d) > NORMALIZE_TOLERANCE else x.copy()


def fin_plane_velocity_L(R_WL: FloatArray, v_O_W: FloatArray, current_W: FloatArray
                         ) -> FloatArray:
    """The flow velocity in the fin's lift-drag plane, in the fin frame L (FP:169-174).

    Args:
        R_WL: Orientation of the fin frame L (at its angle) in W, (3, 3).
        v_O_W: Velocity of L's origin in W [m/s], (3,).
        current_W: The current in W [m/s], (3,).

    Returns:
        ``R_WL^T (n x ((v_O - v_c) x n))`` with ``n = R_WL e_z`` [m/s], (3,).
    """
    n_W = R_WL @ _E_Z
    vel_W = v_O_W - current_W
    return R_WL.T @ np.cross(n_W, np.cross(vel_W, n_W))


def folded_angle_of_attack(v_L: FloatArray) -> float:
    """``atan2(v_y, v_x)`` folded into [-pi/2, pi/2] by +-pi (LD:114-125) [rad]."""
    angle = math.atan2(float(v_L[1]), float(v_L[0]))
    if angle > 0.5 * math.pi:
        angle -= math.pi
    elif angle < -0.5 * math.pi:
        angle += math.pi
    return angle


def _fold(alpha: float) -> float:
    """LD:220-226's ``while |alpha| > pi/2: alpha -= sign(alpha) pi``, in one step.

    The loop subtracts pi ``k = ceil((|alpha| - pi/2) / pi)`` times; done at once, a
    large ``a0`` (``1e20``, where ``alpha - pi == alpha``) cannot make it run forever.
    """
    size = abs(alpha)
    if not size > 0.5 * math.pi:
        return alpha
    k = math.ceil((size - 0.5 * math.pi) / math.pi)
    folded = size - k * math.pi
    if folded > 0.5 * math.pi:  # round-off of the division: one more, as the loop would
        folded -= math.pi
    return folded if alpha > 0.0 else -folded


def lift_drag_magnitudes(model: LiftDragModel, angle: float, u: float) -> tuple[float, float]:
    """``(lift, drag)`` [N] at the folded angle of attack and speed u (module docstring, 4).

    Args:
        model: The fin's lift and drag model.
        angle: Folded angle of attack [rad] (:func:`folded_angle_of_attack`).
        u: Speed in the lift-drag plane [m/s].
    """
    if isinstance(model, QuadraticLiftDrag):  # LD:127-132
        du2 = angle * u * u
        return du2 * model.lift_constant, angle * du2 * model.drag_constant
    alpha = _fold(angle + model.a0)  # LD:220-226
    q = 0.5 * model.fluid_density * u * u  # LD:231
    stall = model.alpha_stall
    if alpha > stall:  # LD:235-243
        cl = model.cla * stall + model.cla_stall * (alpha - stall)
        cd = model.cda * stall + model.cda_stall * (alpha - stall)
    elif alpha < -stall:  # LD:244-252, cda_stall in the lift as written
        cl = -model.cla * stall + model.cda_stall * (alpha + stall)
        cd = -model.cda * stall + model.cda_stall * (alpha + stall)
    else:  # LD:253-258
        cd = model.cda * alpha
        cl = model.cla * alpha
    return cl * q * model.area, cd * q * model.area


def fin_force_L(model: LiftDragModel, v_L: FloatArray) -> FloatArray:
    """The fin force in its frame L [N], (3,), from the in-plane flow velocity (LD:110-139).

    Args:
        model: The fin's lift and drag model.
        v_L: Flow velocity in the lift-drag plane, in L [m/s], (3,)
            (:func:`fin_plane_velocity_L`).
    """
    v_L = np.asarray(v_L, dtype=np.float64)
    angle = folded_angle_of_attack(v_L)
    u = float(np.linalg.norm(v_L))  # |velL| = |v_L|: the folding only flips the sign
    lift, drag = lift_drag_magnitudes(model, angle, u)
    lift_direction = -_ign_normalize(np.cross(_E_Z, v_L))
    drag_direction = _ign_normalize(-v_L)
    return lift * lift_direction + drag * drag_direction


def _axis_rotation(axis: FloatArray, angle: float) -> FloatArray:
    """Rotation by ``angle`` [rad] about the unit ``axis`` (Rodrigues), (3, 3)."""
    return np.asarray(pin.exp3(np.asarray(axis, dtype=np.float64) * angle))


class FinForces:
    """The fins of a model: their wrenches and generalized force at a state.

    Read-only after construction; safe to share between threads (each call takes the
    caller's Pinocchio data).

    Args:
        model: The (reduced) Pinocchio model, where each fin link is a BODY frame.
        fins: The fins, in order.
        lock_positions: The fin joints' lock positions [rad] (joint name -> value).

    Raises:
        UVMSError: a fin link is not a frame of the model, or its joint is not locked.
    """

    def __init__(self, model: pin.Model, fins: Sequence[FinSpec],
                 lock_positions: Mapping[str, float]):
        self.model = model
        self.fins = tuple(fins)
        self.frame_ids = []
        for fin in self.fins:
            fid = model.getFrameId(fin.link, pin.BODY)
            if fid >= len(model.frames):
                raise UVMSError(f"fin '{fin.name}': link '{fin.link}' is not in the model")
            if fin.joint not in lock_positions:
                raise UVMSError(f"fin '{fin.name}': its joint '{fin.joint}' is not locked")
            self.frame_ids.append(fid)
        self.lock_angles = np.array([lock_positions[f.joint] for f in self.fins])

    def angles(self, commands: ArrayLike | None) -> FloatArray:
        """Steady-state fin angles [rad] of commanded angles (n_fins,); None: all 0."""
        n = len(self.fins)
        if commands is None:
            commands = np.zeros(n)
        c = as_vector("fin_angles", commands, n)
        return np.array([fin.angle(x) for fin, x in zip(self.fins, c)], dtype=np.float64)

    def wrenches_L0(self, data: pin.Data, q: FloatArray, v: FloatArray, angles: FloatArray,
                    current_W: FloatArray) -> FloatArray:
        """Each fin's wrench about its locked frame L0's origin, in L0, (n_fins, 6) [N, N m].

        Args:
            data: Pinocchio data of :attr:`model` (its kinematics are overwritten).
            q: A checked configuration (nq,).
            v: Generalized velocity (nv,) [m/s, rad/s].
            angles: Fin angles [rad] (n_fins,) (:meth:`angles`).
            current_W: The current in W [m/s], (3,).
        """
        model = self.model
        pin.forwardKinematics(model, data, q, v)
        pin.updateFramePlacements(model, data)
        out = np.zeros((len(self.fins), 6))
        for k, (fin, fid) in enumerate(zip(self.fins, self.frame_ids)):
            R = _axis_rotation(np.array(fin.axis_L), float(angles[k] - self.lock_angles[k]))
            R_WL = data.oMf[fid].rotation @ R
            v_O_W = pin.getFrameVelocity(model, data, fid, pin.LOCAL_WORLD_ALIGNED).linear
            F_L = fin_force_L(fin.lift_drag, fin_plane_velocity_L(R_WL, v_O_W, current_W))
            f0 = R @ F_L
            out[k, :3] = f0
            out[k, 3:] = np.cross(R @ np.array(fin.com_L), f0)
        return out

    def generalized_force(self, data: pin.Data, q: FloatArray, v: FloatArray,
                          angles: FloatArray, current_W: FloatArray) -> FloatArray:
        """``sum_k J_L0,k(q)^T w_k`` (nv,) [N, N m] (arguments as :meth:`wrenches_L0`)."""
        model = self.model
        tau = np.zeros(model.nv)
        if not self.fins:
            return tau
        wrenches = self.wrenches_L0(data, q, v, angles, current_W)  # frames placed at q
        pin.computeJointJacobians(model, data, q)
        for fid, w in zip(self.frame_ids, wrenches):
            tau += pin.getFrameJacobian(model, data, fid, pin.LOCAL).T @ w
        return tau


class FinMethods:
    """The fin methods of :class:`uvms_pin.UVMS` (mixed into it).

    Written against the system's public interface only: ``model``, ``data``,
    ``description``, ``fluid``, ``locked_joints``, ``nv`` and ``check_configuration``.
    """

    # provided by uvms_pin.UVMS (its public interface); annotations only
    model: pin.Model
    data: pin.Data
    description: URDFDescription
    fluid: Fluid
    locked_joints: dict[str, float]
    nv: int
    check_configuration: Callable[[ArrayLike], FloatArray]

    @property
    def fins(self) -> tuple[FinSpec, ...]:
        """The model's fins (UUV Simulator fin plugins), in ``fin_id`` order."""
        return self.description.fins

    @property
    def fin_forces(self) -> FinForces:
        """The fins on the model: :class:`FinForces` (built on first use)."""
        try:
            return self._fin_forces  # type: ignore[has-type, no-any-return]
        except AttributeError:
            self._fin_forces = FinForces(self.model, self.fins, self.locked_joints)
            return self._fin_forces

    def fin_generalized_force(self, q: ArrayLike, v: ArrayLike,
                              fin_angles: ArrayLike | None = None) -> FloatArray:
        """Generalized force of every fin at (q, v) and the commanded angles, (nv,) [N, N m].

        Each fin's lift and drag (module docstring) at the steady-state angle of its
        command (clipped into its joint limits), with the model's current, projected
        through its link's Jacobian; add it to tau (``M a + h = tau``).

        Args:
            q: Configuration (nq,).
            v: Generalized velocity (nv,) [m/s, rad/s].
            fin_angles: Commanded fin angles [rad] (n_fins,); None: all 0.

        Raises:
            StateError: for a bad state or a wrong number of angles.
        """
        q = self.check_configuration(q)
        v = as_vector("v", v, self.nv)
        forces = self.fin_forces
        angles = forces.angles(fin_angles)
        current = (np.asarray(self.fluid.current, dtype=np.float64) if self.hydro.current
                   else np.zeros(3))  # HydroOptions(current=False): still water, as the hull
        tau = forces.generalized_force(self.data, q, v, angles, current)
        if not np.all(np.isfinite(tau)):
            raise StateError(f"the fin forces at v = {v.tolist()} are not finite (too fast)")
        return tau
