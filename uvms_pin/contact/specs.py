"""The constraint specifications: what is held, before it is bound to a model.

Each is a frozen dataclass that checks what it can check alone (shapes, finiteness,
a friction coefficient >= 0, a non-zero normal); the checks against a model (the frame
exists, the welds are not redundant) are made when bound (:mod:`uvms_pin.contact.binding`).
Frames are the Pinocchio model's frames (``uvms.model.frames``: the URDF's links).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from uvms_pin.contact.errors import ContactError

__all__ = ["Weld", "PointAnchor", "PlaneContact", "Constraint"]

FloatArray = NDArray[np.float64]


def _vector(value: object, shape: tuple[int, ...], frame: str, name: str) -> FloatArray:
    """``value`` as a finite float64 array of ``shape``, or a ContactError naming it."""
    try:
        arr = np.array(value, dtype=np.float64)
    except (TypeError, ValueError):
        raise ContactError(f"constraint on frame '{frame}': {name} is not numeric: "
                           f"{value!r}") from None
    if arr.shape != shape and not (len(shape) == 2 and shape[0] < 0 and arr.ndim == 2
                                   and arr.shape[1] == shape[1] and arr.shape[0] > 0):
        want = "(n, 3) with n >= 1" if shape[0:1] == (-1,) else str(shape)
        raise ContactError(f"constraint on frame '{frame}': {name} has shape {arr.shape}, "
                           f"expected {want}")
    if not np.all(np.isfinite(arr)):
        raise ContactError(f"constraint on frame '{frame}': {name} is not finite: "
                           f"{arr.tolist()}")
    return arr


def _frame_name(frame: object) -> str:
    if not isinstance(frame, str) or not frame:
        raise ContactError(f"constraint frame must be a non-empty frame name, got {frame!r}")
    return frame


@dataclass(frozen=True, eq=False)
class Weld:
    """A frame of the robot welded to the world (6D).

    Args:
        frame: The frame's name (a link of the model).
        placement: The world placement ``oMf`` the frame is held at (a ``pin.SE3``, or a
            (4, 4) homogeneous matrix, [m]); None: its placement in the configuration
            the weld is bound at.
    """

    frame: str
    placement: pin.SE3 | None = None

    def __post_init__(self) -> None:
        _frame_name(self.frame)
        if self.placement is None:
            return
        matrix = self.placement.homogeneous if isinstance(self.placement, pin.SE3) \
            else _vector(self.placement, (4, 4), self.frame, "placement")
        matrix = np.array(matrix, dtype=np.float64)
        if not np.all(np.isfinite(matrix)):
            raise ContactError(f"weld on frame '{self.frame}': placement is not finite")
        rotation = matrix[:3, :3]
        if (np.abs(rotation.T @ rotation - np.eye(3)).max() > 1e-9
                or np.linalg.det(rotation) <= 0 or np.abs(matrix[3] - [0, 0, 0, 1]).max() > 0):
            raise ContactError(f"weld on frame '{self.frame}': placement is not a rigid "
                               f"transform (rotation not orthonormal to 1e-9)")
        object.__setattr__(self, "placement", pin.SE3(matrix))

    @property
    def dim(self) -> int:
        """Number of constraint rows (6)."""
        return 6


@dataclass(frozen=True, eq=False)
class PointAnchor:
    """A point of a robot frame held at a point of the world (3D, a ball joint).

    Args:
        frame: The frame's name.
        point: The point in the frame, (3,) [m].
        anchor: The world point it is held at, (3,) [m]; None: where the point is in
            the configuration the anchor is bound at.
    """

    frame: str
    point: FloatArray = field(default_factory=lambda: np.zeros(3))
    anchor: FloatArray | None = None

    def __post_init__(self) -> None:
        _frame_name(self.frame)
        object.__setattr__(self, "point", _vector(self.point, (3,), self.frame, "point"))
        if self.anchor is not None:
            object.__setattr__(self, "anchor",
                               _vector(self.anchor, (3,), self.frame, "anchor"))

    @property
    def dim(self) -> int:
        """Number of constraint rows (3)."""
        return 3


def normal_frame(normal: FloatArray) -> FloatArray:
    """A rotation (3, 3) whose z axis is the unit ``normal`` (world frame)."""
    helper = np.array([1.0, 0.0, 0.0]) if abs(normal[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    t1 = np.cross(helper, normal)
    t1 /= np.linalg.norm(t1)
    return np.column_stack([t1, np.cross(normal, t1), normal])


@dataclass(frozen=True, eq=False)
class PlaneContact:
    """Points of a robot frame in unilateral Coulomb contact with a world plane.

    The plane is ``{p : n . p = offset}`` with ``n`` the unit normal (normalized here)
    pointing out of the obstacle; a point whose gap ``n . p - offset`` exceeds
    ``margin`` is inactive (no force). Restitution 0.

    Args:
        frame: The frame's name.
        points: The contact points in the frame, (n, 3) [m].
        normal: The plane's normal in the world frame, (3,), not zero.
        offset: The plane's offset along the normal [m].
        mu: Coulomb friction coefficient, finite and >= 0 (0: frictionless).
        margin: Gap [m] up to which a point is in contact (>= 0).
    """

    frame: str
    points: FloatArray
    normal: FloatArray = field(default_factory=lambda: np.array([0.0, 0.0, 1.0]))
    offset: float = 0.0
    mu: float = 0.5
    margin: float = 1e-6
    rotation: FloatArray = field(init=False, repr=False)
    """The contact frame of the plane (3, 3): its z axis the normal (set from it, once)."""

    def __post_init__(self) -> None:
        _frame_name(self.frame)
        object.__setattr__(self, "points", _vector(self.points, (-1, 3), self.frame, "points"))
        normal = _vector(self.normal, (3,), self.frame, "normal")
        norm = float(np.linalg.norm(normal))
        if norm < 1e-12:
            raise ContactError(f"plane contact on frame '{self.frame}': normal is zero: "
                               f"{normal.tolist()}")
        object.__setattr__(self, "normal", normal / norm)
        object.__setattr__(self, "rotation", normal_frame(self.normal))
        for name in ("offset", "mu", "margin"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, (int, float, np.floating)) \
                    or not math.isfinite(value):
                raise ContactError(f"plane contact on frame '{self.frame}': {name} must be a "
                                   f"finite number, got {value!r}")
            object.__setattr__(self, name, float(value))
        if self.mu < 0:
            raise ContactError(f"plane contact on frame '{self.frame}': mu must be >= 0, "
                               f"got {self.mu}")
        if self.margin < 0:
            raise ContactError(f"plane contact on frame '{self.frame}': margin must be >= 0, "
                               f"got {self.margin}")

    @property
    def dim(self) -> int:
        """Number of constraint rows (3 per point)."""
        return 3 * len(self.points)


Constraint = Weld | PointAnchor | PlaneContact
"""Any constraint specification."""
