"""The text overlay of the HTML animation: time, roll, pitch, depth and joint angles.

An attitude change of 1 deg cannot be seen on a 700 mm vehicle, so the page prints
the numbers of the frame it shows. :func:`overlay_table` computes them once per
animation frame; the page looks up the row of the animator's time
(:mod:`uvms_pin.viz.page`). Angles are the vehicle's ZYX Euler angles (roll phi,
pitch theta, as in Fig. 40.6) in degrees, roll wrapped into [-180, 180]; depth is
``-z_W`` of the vehicle origin [m] (W is z up, DESIGN.md); revolute joint angles
in degrees, prismatic joint positions in metres.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from uvms_pin.sim.trajectory import euler_zyx, quaternion_to_rotation

if TYPE_CHECKING:
    from uvms_pin.system import UVMS

__all__ = ["OverlayTable", "overlay_table"]


@dataclass(frozen=True)
class OverlayTable:
    """The numbers the page shows, one row per animation frame.

    Attributes:
        t_s: Frame times from the trajectory's start [s], (F,).
        roll_deg: Vehicle roll phi [deg], (F,), in [-180, 180].
        pitch_deg: Vehicle pitch theta [deg], (F,), in [-90, 90].
        depth_m: Depth of the vehicle origin, ``-z_W`` [m], (F,).
        joint_names: Joint names, in ``q[7:]`` order.
        joint_units: ``"deg"`` (revolute) or ``"m"`` (prismatic), per joint.
        joints: Joint positions in those units, (F, n).
    """

    t_s: NDArray[np.float64]
    roll_deg: NDArray[np.float64]
    pitch_deg: NDArray[np.float64]
    depth_m: NDArray[np.float64]
    joint_names: tuple[str, ...]
    joint_units: tuple[str, ...]
    joints: NDArray[np.float64]

    def to_json(self) -> str:
        """The table as JSON for the page (rounded to what is printed)."""
        return json.dumps({
            "t": np.round(self.t_s, 4).tolist(),
            "roll": np.round(self.roll_deg, 3).tolist(),
            "pitch": np.round(self.pitch_deg, 3).tolist(),
            "depth": np.round(self.depth_m, 4).tolist(),
            "joint_names": list(self.joint_names),
            "joint_units": list(self.joint_units),
            "joints": np.round(self.joints, 3).tolist(),
        })


def overlay_table(uvms: UVMS, times: NDArray[np.float64],
                  q_frames: NDArray[np.float64]) -> OverlayTable:
    """The overlay rows of the animation frames.

    Args:
        uvms: The model (joint names and types).
        times: Frame times [s], (F,).
        q_frames: Configurations of the frames, (F, nq), ``[p_W, quat xyzw, joints]``.
    """
    q_frames = np.asarray(q_frames, dtype=np.float64)
    R_WB = quaternion_to_rotation(q_frames[:, 3:7])
    angles = np.degrees(euler_zyx(R_WB))
    kinds = [uvms.description.joints[name].type for name in uvms.joint_names]
    units = tuple("m" if kind == "prismatic" else "deg" for kind in kinds)
    joints = q_frames[:, 7:].copy()
    for k, unit in enumerate(units):
        if unit == "deg":
            joints[:, k] = np.degrees(joints[:, k])
    times = np.asarray(times, dtype=np.float64)
    return OverlayTable(
        t_s=times - times[0], roll_deg=angles[:, 0], pitch_deg=angles[:, 1],
        depth_m=-q_frames[:, 2], joint_names=tuple(uvms.joint_names), joint_units=units,
        joints=joints,
    )
