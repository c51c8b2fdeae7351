"""Environment bodies with their own joint: a valve or a hatch, turned by a gripper welded to it.

A :class:`Valve` is a one-DOF body of the world (a revolute joint about a fixed axis,
with Coulomb friction and a breakaway torque); a :class:`Hatch` is a valve with its own
weight (a mass, a centre of mass off the axis, a volume). A :class:`Grasp` welds a robot
frame to its handle, closing a kinematic loop. :func:`augmented_model` appends the bodies'
joints to a copy of the robot's Pinocchio model, children of the universe, after the
robot's joints (``q_aug = [q; theta]``, ``v_aug = [v; theta_dot]``), so that Pinocchio's
``FrameAnchorConstraintModel`` joins a handle and a robot frame and its
``JointFrictionConstraintModel`` boxes a valve's friction torque. The body is rigid: no
drag and no added mass act on it (its ``inertia`` includes whatever it entrains); its
weight in water ``(m - rho V) g``, at its centre of mass (the centre of buoyancy taken
there too), gives the torque of :func:`weight_torques` about its axis.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from uvms_pin.contact.errors import ContactError
from uvms_pin.contact.specs import Weld

__all__ = ["Valve", "Hatch", "Grasp", "augmented_model", "weight_torques"]

FloatArray = NDArray[np.float64]


def _placement(value: object, owner: str, name: str) -> pin.SE3:
    """``value`` (a pin.SE3, a (4, 4) matrix or None: identity) checked rigid."""
    if value is None:
        return pin.SE3.Identity()
    try:
        return Weld(owner, value).placement
    except ContactError as error:
        reason = str(error).split(": ", 1)[-1].replace("placement", name)
        raise ContactError(f"'{owner}': {reason}") from None


def _number(value: object, owner: str, name: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float, np.floating)) \
            or not math.isfinite(value):
        raise ContactError(f"valve '{owner}': {name} must be a finite number, got {value!r}")
    return float(value)


@dataclass(frozen=True, eq=False)
class Valve:
    """A valve of the world: a revolute joint about a fixed axis, with dry friction.

    Args:
        name: Its name (also the name of its joint and frame in the augmented model).
        placement: The world placement of the valve's joint frame (pin.SE3 or (4, 4));
            None: the world frame.
        axis: Its rotation axis in that frame, (3,), not zero (normalized here).
        inertia: Its moment of inertia about the axis [kg m^2], > 0.
        handle: The handle's placement in the valve's (turning) frame; None: its origin.
        friction: The kinetic Coulomb friction torque [N m], >= 0.
        breakaway: The static friction torque that holds it still [N m], >= friction.
        still_speed: Below this speed [rad/s] the valve is still (static friction).
        mass: Its mass [kg], >= 0 (0: weightless, the default of a valve).
        com: Its centre of mass (and of buoyancy) in the turning frame (3,) [m].
        volume: Its displaced volume [m^3], >= 0 (its buoyancy ``rho V g``).
    """

    name: str
    placement: pin.SE3 | None = None
    axis: FloatArray = (0.0, 0.0, 1.0)  # type: ignore[assignment]
    inertia: float = 0.01
    handle: pin.SE3 | None = None
    friction: float = 0.0
    breakaway: float = 0.0
    still_speed: float = 1e-3
    mass: float = 0.0
    com: FloatArray = (0.0, 0.0, 0.0)  # type: ignore[assignment]
    volume: float = 0.0

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name:
            raise ContactError(f"valve name must be a non-empty string, got {self.name!r}")
        set_ = object.__setattr__
        set_(self, "placement", _placement(self.placement, self.name, "placement"))
        set_(self, "handle", _placement(self.handle, self.name, "handle"))
        try:
            axis = np.array(self.axis, dtype=np.float64)
        except (TypeError, ValueError):
            raise ContactError(f"valve '{self.name}': axis is not numeric: "
                               f"{self.axis!r}") from None
        if axis.shape != (3,) or not np.all(np.isfinite(axis)) or np.linalg.norm(axis) < 1e-12:
            raise ContactError(f"valve '{self.name}': axis must be a finite non-zero (3,) "
                               f"vector, got {axis.tolist()}")
        set_(self, "axis", axis / np.linalg.norm(axis))
        for name in ("inertia", "friction", "breakaway", "still_speed", "mass", "volume"):
            set_(self, name, _number(getattr(self, name), self.name, name))
        if self.inertia <= 0:
            raise ContactError(f"valve '{self.name}': inertia must be > 0, got {self.inertia}")
        if self.friction < 0 or self.still_speed <= 0:
            raise ContactError(f"valve '{self.name}': friction must be >= 0 and still_speed "
                               f"> 0, got {self.friction} and {self.still_speed}")
        if self.breakaway < self.friction:
            raise ContactError(f"valve '{self.name}': breakaway torque {self.breakaway} is "
                               f"below the kinetic friction {self.friction}")
        self._check_weight()

    def _check_weight(self) -> None:
        """Mass and volume >= 0, the centre finite, the inertia >= m d^2 (parallel axes)."""
        if self.mass < 0 or self.volume < 0:
            raise ContactError(f"valve '{self.name}': mass and volume must be >= 0, got "
                               f"{self.mass} and {self.volume}")
        try:
            com = np.array(self.com, dtype=np.float64)
        except (TypeError, ValueError):
            com = np.full(1, np.nan)
        if com.shape != (3,) or not np.all(np.isfinite(com)):
            raise ContactError(f"valve '{self.name}': com must be a finite (3,) point, "
                               f"got {self.com!r}")
        object.__setattr__(self, "com", com)
        if self.inertia < self.mass * self.lever**2 * (1 - 1e-12):
            raise ContactError(f"valve '{self.name}': inertia {self.inertia} about the axis "
                               f"is below m d^2 = {self.mass * self.lever**2:.6g} (d = "
                               f"{self.lever:.6g} m, the centre's distance from the axis)")

    @property
    def lever(self) -> float:
        """The centre of mass's distance from the axis [m]."""
        return float(np.linalg.norm(self.com - (self.com @ self.axis) * self.axis))


@dataclass(frozen=True, eq=False)
class Hatch(Valve):
    """A hinged body with its own weight (a :class:`Valve` whose ``mass`` is > 0).

    Its weight in water ``(m - rho V) g`` at ``com`` gives a torque about the hinge
    (:func:`weight_torques`); the same arguments as :class:`Valve`'s (``axis`` the hinge,
    ``inertia`` about it, usually ``friction = breakaway = 0``).
    """

    def __post_init__(self) -> None:
        super().__post_init__()
        if self.mass <= 0:
            raise ContactError(f"hatch '{self.name}': mass must be > 0, got {self.mass}")


@dataclass(frozen=True, eq=False)
class Grasp:
    """A robot frame welded to a valve's handle (6D, a closed kinematic loop).

    Args:
        frame: The robot frame's name (e.g. the gripper's link).
        valve: The valve's name.
        offset: The frame's placement in the handle's frame; None: where it is in the
            state the grasp is bound at (the loop closed as it stands).
    """

    frame: str
    valve: str
    offset: pin.SE3 | None = None

    def __post_init__(self) -> None:
        if not isinstance(self.frame, str) or not self.frame:
            raise ContactError(f"grasp frame must be a non-empty frame name, got {self.frame!r}")
        if not isinstance(self.valve, str) or not self.valve:
            raise ContactError(f"grasp of frame '{self.frame}': valve must be a valve's name, "
                               f"got {self.valve!r}")
        if self.offset is not None:
            object.__setattr__(self, "offset", _placement(self.offset, self.frame, "offset"))

    @property
    def dim(self) -> int:
        """Number of constraint rows (6)."""
        return 6


def augmented_model(model: pin.Model, environment: Sequence[Valve]) -> pin.Model:
    """A copy of ``model`` with each valve's revolute joint appended to the universe.

    The valves' joints come after the robot's, in order (joint ``model.njoints + i``,
    velocity index ``model.nv + i``), each with a body of the valve's inertia about its
    axis and a frame of its name; the robot's joints and frames keep their indices.
    """
    if isinstance(environment, Valve) or not isinstance(environment, Sequence) \
            or not all(isinstance(body, Valve) for body in environment):
        bad = next((b for b in environment if not isinstance(b, Valve)), environment) \
            if isinstance(environment, Sequence) else environment
        raise ContactError(f"environment must be a sequence of Valve or Hatch, got "
                           f"{type(bad).__name__} {bad!r:.60}")
    names = [body.name for body in environment]
    for name in names:
        if names.count(name) > 1 or model.existFrame(name) or model.existJointName(name):
            raise ContactError(f"valve name '{name}' is not unique among the valves and "
                               f"the model's frames")
    augmented = model.copy()
    for body in environment:
        joint = augmented.addJoint(0, pin.JointModelRevoluteUnaligned(body.axis),
                                   body.placement, body.name)
        about_com = body.inertia - body.mass * body.lever**2  # about the parallel axis
        inertia = pin.Inertia(body.mass, body.com, about_com * np.outer(body.axis, body.axis))
        augmented.appendBodyToJoint(joint, inertia, pin.SE3.Identity())
        augmented.addBodyFrame(body.name, joint, pin.SE3.Identity(), 0)
    return augmented


def _weights(uvms: object, model: pin.Model, data: pin.Data, environment: Sequence[Valve]
             ) -> list[tuple[int, FloatArray, FloatArray, FloatArray]]:
    """Per body with a weight in water: ``(i, a_W, r_W, f_W)`` in the world (see below)."""
    fluid, hydro = uvms.fluid, uvms.hydro  # type: ignore[attr-defined]
    out = []
    for i, body in enumerate(environment):
        weight = (body.mass * hydro.gravity - fluid.rho * body.volume * hydro.buoyancy) * fluid.g
        if weight != 0.0:
            R = data.oMi[model.getJointId(body.name)].rotation
            out.append((i, R @ body.axis, R @ body.com, np.array([0.0, 0.0, -weight])))
    return out


def weight_torques(uvms: object, model: pin.Model, data: pin.Data,
                   environment: Sequence[Valve]) -> FloatArray:
    """Each body's weight-in-water torque about its axis (n,) [N m] (on the body).

    ``tau_i = a_W . (r_W x f_W)``, ``a_W = R_i axis`` the axis and ``r_W = R_i com`` the
    centre from the joint's origin in the world, ``f_W = -(m - rho V) g e_z`` (the fluid's
    ``rho`` and ``g``; the mass term with ``uvms.hydro.gravity``, the volume's with
    ``uvms.hydro.buoyancy``); ``data.oMi`` at the state of the augmented ``model``.
    """
    out = np.zeros(len(environment))
    for i, a_W, r_W, f_W in _weights(uvms, model, data, environment):
        out[i] = float(a_W @ np.cross(r_W, f_W))
    return out


def weight_torque_derivatives(uvms: object, model: pin.Model, data: pin.Data,
                              environment: Sequence[Valve]) -> FloatArray:
    """``d tau_i / d theta_i`` of :func:`weight_torques` (n,) [N m/rad].

    Turning about its axis, a body's axis ``a_W`` is fixed and its centre moves as
    ``d r_W / d theta = a_W x r_W``, so ``d tau / d theta = a_W . ((a_W x r_W) x f_W)``.
    """
    out = np.zeros(len(environment))
    for i, a_W, r_W, f_W in _weights(uvms, model, data, environment):
        out[i] = float(a_W @ np.cross(np.cross(a_W, r_W), f_W))
    return out
