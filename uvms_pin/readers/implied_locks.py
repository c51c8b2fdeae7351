"""Joints the file itself locks: :func:`limit_locks`.

UUV Simulator's descriptions attach their sensors (IMU, DVL, cameras, GPS) and
batteries with a revolute joint whose ``<limit lower="0" upper="0">`` allows no motion:
its idiom for a fixed joint (``uuv_sensor_ros_plugins/urdf/imu_snippets.xacro``,
``dvl_snippets.xacro``, ``camera_snippets.xacro`` ...,
``uuv_gazebo_ros_plugins/urdf/battery_snippets.xacro``). Gazebo keeps such a joint as
a joint, held at its one position by the limit (sdformat's converter writes the limits
unchanged, ``CreateJoint`` in ``src/parser_urdf.cc``); urdfdom and Pinocchio read a
movable joint. This project locks it at that position
(:func:`uvms_pin.readers.resolve_locked_joints`), saying why.

The locks a file implies are :attr:`uvms_pin.readers.URDFDescription.implied_locks`,
joint name -> ``(position, reason)``; readers of other elements (e.g. the joints a
thruster or fin plugin drives) add theirs there.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from uvms_pin.readers.description import JointSpec

__all__ = ["LIMIT_LOCK_REASON", "limit_locks"]

LIMIT_LOCK_REASON = "<limit> lower == upper (UUV Simulator's fixed joint), locked there"
"""Why a joint with ``lower == upper`` is locked (printed by ``uvms info``)."""


def limit_locks(joints: Mapping[str, JointSpec]) -> dict[str, tuple[float, str]]:
    """The revolute and prismatic joints whose limits allow one position.

    Args:
        joints: The validated joints, by name.

    Returns:
        Joint name -> (its position [rad or m], :data:`LIMIT_LOCK_REASON`), in
        document order.
    """
    return {name: (spec.lower, LIMIT_LOCK_REASON) for name, spec in joints.items()
            if spec.type in ("revolute", "prismatic") and spec.lower == spec.upper}
