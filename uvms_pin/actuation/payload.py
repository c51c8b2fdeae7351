"""Holding the payload of Table 40.1: static joint torques with the payload at the claw.

The payload (10 kg, Table 40.1) is a rigid body held by the claw; in water it
weighs its weight minus its buoyancy, ``W = (m - rho V) g`` with ``V = m / density``
(assumed: a steel object, 7850 kg/m^3, so W = 8.7 kgf; "10 kg" read as the mass in
air). Its weight acts at a point fixed in the claw frame; its generalized force is
``Q_p = J_p^T f_W`` with J_p the world-aligned linear Jacobian of that point,
obtained from the claw frame's Jacobian (Pinocchio ``LOCAL_WORLD_ALIGNED``) as
``J_p = J_v - [r]x J_w``. The arm's own gravity and buoyancy come from the UVMS at
rest: ``tau = inverse_dynamics(q, 0, 0) - Q_p``, the vehicle held (its rows are
the holding thrust and are not used). "Full reach" is all joints at zero: the
bundled model's arm stretched horizontally forward (docs/model.md), the longest
horizontal lever for the lifting and elbow joints.

The claw must also squeeze: two jaws with friction coefficient mu carry W by
friction when each presses with ``N = safety W / (2 mu)``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin
from numpy.typing import ArrayLike, NDArray

from uvms_pin.actuation import _checks
from uvms_pin.actuation.errors import ActuationError
from uvms_pin.presets.preset import PAPER_PRESET
from uvms_pin.system import UVMS

__all__ = ["PayloadSpec", "StaticLoad", "full_reach_configuration", "static_payload_torques"]

FloatArray = NDArray[np.float64]

STEEL_DENSITY = 7850.0
"""Density of the assumed payload material, steel [kg/m^3]."""


@dataclass(frozen=True)
class PayloadSpec:
    """A payload held in the claw.

    Attributes:
        mass: Mass [kg] (Table 40.1: 10 kg).
        density: Mean density [kg/m^3] (assumed steel, 7850); sets the volume.
        offset_claw: Position of the payload's center (where weight and buoyancy
            act) in the claw frame [m]; default mid-jaw, midway between the jaws
            of the paper preset (jaw length / 2, -jaw gap / 2, 0).
        frame: Name of the claw frame in the Pinocchio model.
        friction_coefficient: Jaw-to-payload friction coefficient mu (assumed
            0.3, wet steel).
        grip_safety: Safety factor on the friction grip (assumed 2).
    """

    mass: float = PAPER_PRESET.payload_mass
    density: float = STEEL_DENSITY
    offset_claw: tuple[float, float, float] = (PAPER_PRESET.jaw_size[0] / 2.0,
                                               -PAPER_PRESET.jaw_gap / 2.0, 0.0)
    frame: str = "claw"
    friction_coefficient: float = 0.3
    grip_safety: float = 2.0

    def __post_init__(self) -> None:
        owner = "PayloadSpec"
        for name in ("mass", "density", "friction_coefficient", "grip_safety"):
            object.__setattr__(self, name, _checks.positive(owner, name, getattr(self, name)))
        try:
            offset = tuple(_checks.number(owner, "offset_claw", x) for x in self.offset_claw)
        except TypeError:
            raise ActuationError(f"{owner}.offset_claw must be 3 numbers [m], got "
                                 f"{self.offset_claw!r}") from None
        if len(offset) != 3:
            raise ActuationError(f"{owner}.offset_claw must be 3 numbers [m], got "
                                 f"{self.offset_claw!r}")
        object.__setattr__(self, "offset_claw", offset)
        _checks.name(owner, "frame", self.frame)

    @property
    def volume(self) -> float:
        """Displaced volume m / density [m^3]."""
        return self.mass / self.density

    def net_weight(self, rho: float, g: float) -> float:
        """Weight minus buoyancy in a fluid, (m - rho V) g [N] (negative if it floats).

        Args:
            rho: Fluid density [kg/m^3].
            g: Gravity [m/s^2].
        """
        return (self.mass - rho * self.volume) * g

    def grip_force(self, rho: float, g: float) -> float:
        """Jaw normal force that holds the payload by friction, safety |W| / (2 mu) [N]."""
        return self.grip_safety * abs(self.net_weight(rho, g)) / (2.0 * self.friction_coefficient)


@dataclass(frozen=True)
class StaticLoad:
    """Static generalized forces of holding a payload (module docstring).

    Attributes:
        q: Configuration (nq,).
        joint_names: Joints of q[7:].
        tau: Generalized force holding the system still with the payload (nv,)
            [N, N m]; the joint torques are ``tau[6:]``.
        tau_arm: The part without the payload, ``inverse_dynamics(q, 0, 0)`` (nv,).
        Q_payload: Generalized force of the payload's net weight (nv,) [N, N m].
        p_W_payload: Payload center in W [m], (3,).
        f_W_payload: Net weight of the payload in W [N], (3,).
        grip_force: Jaw normal force needed to hold the payload [N].
        payload: The payload.
    """

    q: FloatArray
    joint_names: tuple[str, ...]
    tau: FloatArray
    tau_arm: FloatArray
    Q_payload: FloatArray
    p_W_payload: FloatArray
    f_W_payload: FloatArray
    grip_force: float
    payload: PayloadSpec

    @property
    def joint_torques(self) -> FloatArray:
        """tau[6:]: the joint torques [N m]."""
        return self.tau[6:]


def full_reach_configuration(uvms: UVMS) -> FloatArray:
    """All joints at zero (clipped into the limits), vehicle level at the origin.

    For the bundled model this is the arm stretched horizontally forward.
    """
    return uvms.neutral()


def _skew(r: FloatArray) -> FloatArray:
    return np.array([[0.0, -r[2], r[1]], [r[2], 0.0, -r[0]], [-r[1], r[0], 0.0]])


def static_payload_torques(uvms: UVMS, payload: PayloadSpec | None = None,
                           q: ArrayLike | None = None) -> StaticLoad:
    """Joint torques that hold the arm and the payload still in water (module docstring).

    Args:
        uvms: The system (its fluid gives rho and g).
        payload: The payload; default :class:`PayloadSpec` (Table 40.1's 10 kg).
        q: Configuration (nq,); default :func:`full_reach_configuration`.

    Returns:
        The static load.

    Raises:
        ActuationError: when the model has no frame ``payload.frame``.
        StateError: for a bad configuration.
    """
    payload = PayloadSpec() if payload is None else payload
    q = full_reach_configuration(uvms) if q is None else uvms.check_configuration(q)
    model = uvms.model
    if not model.existFrame(payload.frame):
        raise ActuationError(f"the model has no frame '{payload.frame}' to hold the payload "
                             f"(frames: {[f.name for f in model.frames][:20]})")
    fid = model.getFrameId(payload.frame)
    data = model.createData()
    pin.computeJointJacobians(model, data, q)
    pin.updateFramePlacements(model, data)
    oMf = data.oMf[fid]
    J = pin.getFrameJacobian(model, data, fid, pin.LOCAL_WORLD_ALIGNED)
    r_W = oMf.rotation @ np.asarray(payload.offset_claw)
    J_p = J[:3] - _skew(r_W) @ J[3:]
    f_W = np.array([0.0, 0.0, -payload.net_weight(uvms.fluid.rho, uvms.fluid.g)])
    Q_payload = J_p.T @ f_W
    zero = np.zeros(uvms.nv)
    tau_arm = uvms.inverse_dynamics(q, zero, zero)
    return StaticLoad(
        q=q, joint_names=uvms.joint_names, tau=tau_arm - Q_payload, tau_arm=tau_arm,
        Q_payload=Q_payload, p_W_payload=oMf.translation + r_W, f_W_payload=f_W,
        grip_force=payload.grip_force(uvms.fluid.rho, uvms.fluid.g), payload=payload)
