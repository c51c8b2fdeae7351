"""Trim a UVMS preset: neutral buoyancy and the center of gravity below the center of buoyancy.

The paper's Table 40.2 is not self-consistent (docs/model.md): its 0.7 x 0.5 x 0.5 m
vehicle displaces 179 kg of seawater but weighs 70 kg. A real ROV is ballasted
to be neutrally buoyant with its center of gravity G a distance BG below its
center of buoyancy B. :func:`trim_preset` does that for the whole system (vehicle
and arm) at a given arm configuration: it chooses the vehicle's mass so that
weight equals buoyancy, and the vehicle's center of gravity so that the system's
G lies ``bg`` below the system's B on the vertical, with the vehicle level. The
trimmed system is then in static equilibrium at rest in still water.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hydrodynamics import Fluid
from uvms_pin.dynamics.options import HydroOptions
from uvms_pin.errors import UVMSError
from uvms_pin.presets import UVMSPreset, preset_to_urdf
from uvms_pin.system import UVMS

__all__ = [
    "DEFAULT_BG",
    "Equilibrium",
    "MassProperties",
    "TrimResult",
    "TrimError",
    "equilibrium",
    "trim_preset",
    "mass_properties",
]

FloatArray = NDArray[np.float64]

DEFAULT_BG = 0.02
"""BG of the trimmed vehicle at the nominal size [m] (not in the paper; chosen for the
study, ``uvms paper --bg``, and ``--trim`` of ``uvms info`` / ``uvms simulate``)."""


class TrimError(UVMSError, ValueError):
    """The system cannot be trimmed (e.g. the arm alone outweighs all buoyancy)."""


@dataclass(frozen=True)
class TrimResult:
    """A trimmed preset and its mass properties (vehicle frame {0}, level vehicle).

    Attributes:
        preset: The preset with the trimmed vehicle mass and center of gravity.
        total_mass: Rigid mass of the system [kg] (= displaced mass).
        center_of_gravity: System center of gravity in {0} [m], shape (3,).
        center_of_buoyancy: System center of buoyancy in {0} [m], shape (3,).
    """

    preset: UVMSPreset
    total_mass: float
    center_of_gravity: FloatArray
    center_of_buoyancy: FloatArray


@dataclass(frozen=True)
class MassProperties:
    """Masses, volumes and centers of the vehicle and of the rest (the arm), in {0}.

    Attributes:
        vehicle_mass: Vehicle rigid mass [kg].
        vehicle_com: Vehicle center of gravity [m], shape (3,).
        vehicle_volume: Vehicle displaced volume [m^3].
        vehicle_cob: Vehicle center of buoyancy [m], shape (3,).
        arm_mass: Mass of every other body [kg].
        arm_com: Their center of gravity [m], shape (3,).
        arm_volume: Their displaced volume [m^3].
        arm_cob: Their center of buoyancy [m], shape (3,).
    """

    vehicle_mass: float
    vehicle_com: FloatArray
    vehicle_volume: float
    vehicle_cob: FloatArray
    arm_mass: float
    arm_com: FloatArray
    arm_volume: float
    arm_cob: FloatArray

    @property
    def center_of_buoyancy(self) -> FloatArray:
        """System center of buoyancy in {0} [m], shape (3,)."""
        return (self.vehicle_volume * self.vehicle_cob + self.arm_volume * self.arm_cob) / (
            self.vehicle_volume + self.arm_volume
        )


def mass_properties(uvms: UVMS, q: ArrayLike) -> MassProperties:
    """Mass properties of ``uvms`` with the vehicle level at the origin, arm as in ``q``.

    Raises:
        TrimError: when the first body is not the URDF's root link (the vehicle).
    """
    q = uvms.check_configuration(q).copy()
    q[:7] = [0, 0, 0, 0, 0, 0, 1]
    kin = uvms.body_kinematics(q, np.zeros(uvms.nv))
    rows = uvms.bodies.rows
    if not rows or rows[0].name != uvms.description.root_link:
        raise TrimError("the first body must be the vehicle (the URDF's root link)")
    com = kin.p_WL + np.einsum("bij,bj->bi", kin.R_WL, np.array([r.com_L for r in rows]))
    cob = kin.p_WL + np.einsum("bij,bj->bi", kin.R_WL,
                               np.array([r.center_of_buoyancy_L for r in rows]))
    mass = np.array([r.mass for r in rows])
    volume = np.array([r.volume for r in rows])
    arm_mass, arm_volume = float(mass[1:].sum()), float(volume[1:].sum())
    return MassProperties(
        vehicle_mass=float(mass[0]),
        vehicle_com=com[0],
        vehicle_volume=float(volume[0]),
        vehicle_cob=cob[0],
        arm_mass=arm_mass,
        arm_com=mass[1:] @ com[1:] / arm_mass if arm_mass > 0 else np.zeros(3),
        arm_volume=arm_volume,
        arm_cob=volume[1:] @ cob[1:] / arm_volume if arm_volume > 0 else np.zeros(3),
    )


def trim_preset(
    preset: UVMSPreset,
    *,
    bg: float,
    joint_positions: ArrayLike | None = None,
    fluid: Fluid | None = None,
) -> TrimResult:
    """Ballast the vehicle of ``preset`` for neutral buoyancy and a given BG.

    Args:
        preset: The preset to trim (vehicle size, arm, mount point...).
        bg: Distance [m] of the system's center of gravity below its center of
            buoyancy (metacentric height of a submerged body), >= 0.
        joint_positions: Arm configuration the trim is made for (default zeros).
        fluid: Fluid (default: the preset's density and gravity).

    Returns:
        The trimmed preset and its mass properties.

    Raises:
        TrimError: when the arm is heavier than the buoyancy of the whole system.
    """
    if not (np.isfinite(bg) and bg >= 0.0):
        raise TrimError(f"bg must be finite and >= 0, got {bg!r}")
    fluid = fluid or Fluid(rho=preset.fluid_density, g=preset.gravity)
    uvms = UVMS.from_urdf_text(preset_to_urdf(preset), fluid=fluid,
                               hydro=HydroOptions.rigid())
    q = uvms.neutral()
    if joint_positions is not None:
        q[7:] = np.asarray(joint_positions, dtype=np.float64)
    props = mass_properties(uvms, q)
    displaced = fluid.rho * (props.vehicle_volume + props.arm_volume)
    vehicle_mass = displaced - props.arm_mass
    if vehicle_mass <= 0.0:
        raise TrimError(
            f"the arm ({props.arm_mass:.4g} kg) outweighs the buoyancy of the whole system "
            f"({displaced:.4g} kg)"
        )
    cob = props.center_of_buoyancy
    cog = cob - np.array([0.0, 0.0, bg])
    vehicle_com = (displaced * cog - props.arm_mass * props.arm_com) / vehicle_mass
    trimmed = preset.replace(
        name=f"{preset.name}-trimmed",
        vehicle_mass=float(vehicle_mass),
        vehicle_com=tuple(float(x) for x in vehicle_com),
    )
    return TrimResult(trimmed, float(displaced), cog, cob)


@dataclass(frozen=True)
class Equilibrium:
    """The static attitude of a floating UVMS with its joints held, and its drift.

    Attributes:
        roll: Equilibrium roll phi [rad] (ZYX Euler, FLU body in z-up world).
        pitch: Equilibrium pitch theta [rad].
        net_force: Buoyancy minus weight of the whole system [N] (> 0: it rises).
        depth_drift: Steady vertical speed under the net force and the damping at
            the equilibrium attitude [m/s] (> 0: up), 0 when neutrally buoyant.
        center_of_gravity: System center of gravity in {0} [m], shape (3,).
        center_of_buoyancy: System center of buoyancy in {0} [m], shape (3,).
        righting_arm: |c_B - c_G| [m] (the metacentric height of a submerged body).
    """

    roll: float
    pitch: float
    net_force: float
    depth_drift: float
    center_of_gravity: FloatArray
    center_of_buoyancy: FloatArray
    righting_arm: float

    @property
    def roll_deg(self) -> float:
        """Roll [deg]."""
        return float(np.degrees(self.roll))

    @property
    def pitch_deg(self) -> float:
        """Pitch [deg]."""
        return float(np.degrees(self.pitch))


def _attitude_quaternion(roll: float, pitch: float) -> FloatArray:
    """Quaternion (x, y, z, w) of R = Ry(pitch) Rx(roll) (zero yaw)."""
    cr, sr = np.cos(roll / 2), np.sin(roll / 2)
    cp, sp = np.cos(pitch / 2), np.sin(pitch / 2)
    return np.array([sr * cp, cr * sp, -sr * sp, cr * cp])


def equilibrium(uvms: UVMS, joint_positions: ArrayLike | None = None) -> Equilibrium:
    """Static roll and pitch of ``uvms`` with the joints held at ``joint_positions``.

    Gravity ``-W e_z`` acts at the system's center of gravity c_G and buoyancy
    ``B e_z`` (``B = rho g V``) at its center of buoyancy c_B (DESIGN.md, eq. 40.9).
    Their moment about c_G, ``(R (c_B - c_G)) x B e_z``, vanishes when c_B is
    straight above c_G: with ``u = (c_B - c_G) / |c_B - c_G|`` in {0} and
    ``R^T e_z = [-sin(theta), sin(phi) cos(theta), cos(phi) cos(theta)]``,
    ``theta = asin(-u_x)`` and ``phi = atan2(u_y, u_z)`` (the stable branch, c_B above).
    The net force ``B - W`` makes the system rise or sink; its steady speed
    ``depth_drift`` solves ``e_z . R D(nu) nu = B - W`` for a vertical world velocity,
    with D the model's damping (all bodies, :meth:`UVMS.damping_forces`).

    Args:
        uvms: The system (its first body the vehicle).
        joint_positions: Joint positions [rad or m], shape (nq - 7,) (default zeros).

    Returns:
        The equilibrium.

    Raises:
        TrimError: for a wrong number of joint positions, or when c_B and c_G
            coincide (no restoring moment: every attitude is an equilibrium).
    """
    q = uvms.neutral()
    if joint_positions is not None:
        joints = np.asarray(joint_positions, dtype=np.float64).reshape(-1)
        if joints.shape != (uvms.nq - 7,) or not np.all(np.isfinite(joints)):
            raise TrimError(f"joint_positions must be {uvms.nq - 7} finite numbers, got "
                            f"{joint_positions!r}")
        q[7:] = joints
    props = mass_properties(uvms, q)
    rho, g = uvms.fluid.rho, uvms.fluid.g
    mass = props.vehicle_mass + props.arm_mass
    volume = props.vehicle_volume + props.arm_volume
    c_G = (props.vehicle_mass * props.vehicle_com + props.arm_mass * props.arm_com) / mass
    c_B = props.center_of_buoyancy
    arm = c_B - c_G
    length = float(np.linalg.norm(arm))
    if length < 1e-12:
        raise TrimError("the centers of gravity and buoyancy coincide: no restoring moment, "
                        "no unique equilibrium attitude")
    u = arm / length
    pitch = float(np.arcsin(np.clip(-u[0], -1.0, 1.0)))
    roll = float(np.arctan2(u[1], u[2]))
    net = float(rho * g * volume - mass * g)
    q[3:7] = _attitude_quaternion(roll, pitch)
    return Equilibrium(roll=roll, pitch=pitch, net_force=net,
                       depth_drift=_drift_speed(uvms, q, net), center_of_gravity=c_G,
                       center_of_buoyancy=c_B, righting_arm=length)


def _drift_speed(uvms: UVMS, q: FloatArray, net_force: float) -> float:
    """Vertical world speed w [m/s] at which the damping balances ``net_force`` [N]."""
    if net_force == 0.0:
        return 0.0
    from scipy.optimize import brentq

    quat = q[3:7]
    x, y, z, w = quat
    R_WB = np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
    ])

    def residual(speed: float) -> float:
        v = np.zeros(uvms.nv)
        v[:3] = R_WB.T @ np.array([0.0, 0.0, speed])
        drag_up = -(R_WB @ uvms.damping_forces(q, v)[:3])[2]
        return drag_up + net_force

    bound = 0.1
    while residual(np.sign(net_force) * bound) * np.sign(net_force) > 0.0 and bound < 100.0:
        bound *= 2.0
    if residual(np.sign(net_force) * bound) * np.sign(net_force) > 0.0:
        return float(np.sign(net_force) * np.inf)  # no damping to balance it
    lo, hi = sorted((0.0, float(np.sign(net_force) * bound)))
    return float(brentq(residual, lo, hi, xtol=1e-10))
