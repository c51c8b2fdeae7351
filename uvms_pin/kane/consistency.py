"""The Kane tree checked against the description: one source of truth.

The Kane path reads the file with its own parser (yourdfpy) so that it shares no
kinematics with the Pinocchio path; the price is a second reading that could
differ from the first. Each link and joint yourdfpy returns is compared here with
the validated description (:mod:`uvms_pin.readers`) — mass, center of mass,
rotational inertia, collision shapes and their placements, joint origins and axes —
and any difference beyond round-off (:data:`RTOL` times the size of the value) is
a :class:`uvms_pin.errors.URDFStructureError` naming the link or joint and both
values. The Pinocchio model is checked against the same description
(:mod:`uvms_pin.model.consistency`), so the two paths simulate the same model.
No Pinocchio here.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from hydrodynamics import PlacedShape
from uvms_pin.errors import URDFStructureError
from uvms_pin.readers import JointSpec, LinkSpec, rpy_to_matrix

__all__ = ["RTOL", "check_link", "check_joint"]

FloatArray = NDArray[np.float64]

RTOL = 1.0e-12
"""Relative agreement asked of yourdfpy's values (both parsers read the same text
with correctly rounded conversions, so only the rpy -> matrix round-off differs)."""


def _fail(label: str, element: str, what: str, kane: object, file: object) -> URDFStructureError:
    return URDFStructureError(
        f"the Kane path's reading (yourdfpy) differs from the file: {what} is {kane} "
        f"(yourdfpy), {file} (file)",
        path=label, element=element,
    )


def _differs(a: FloatArray | float, b: FloatArray | float) -> bool:
    a = np.asarray(a, dtype=np.float64)
    b = np.asarray(b, dtype=np.float64)
    if a.shape != b.shape:
        return True
    scale = max(float(np.max(np.abs(b), initial=0.0)), 1.0e-300)
    return not float(np.max(np.abs(a - b), initial=0.0)) <= RTOL * scale


def _fmt(x: object) -> str:
    return np.array2string(np.asarray(x, dtype=np.float64), precision=6, separator=", ")


def _shape_key(placed: PlacedShape) -> tuple[str, tuple[float, ...]]:
    s = placed.shape
    if s.kind == "box":
        return s.kind, tuple(s.size)  # type: ignore[attr-defined]
    if s.kind == "cylinder":
        return s.kind, (s.radius, s.length)  # type: ignore[attr-defined]
    if s.kind == "mesh":  # the file's triangles, as read by each path
        return s.kind, (s.volume, *s.center_of_buoyancy, len(s.faces))  # type: ignore[attr-defined]
    return s.kind, (s.radius,)  # type: ignore[attr-defined]


def check_link(
    label: str,
    spec: LinkSpec,
    mass: float,
    com_L: FloatArray,
    inertia_L: FloatArray,
    shapes: tuple[PlacedShape, ...],
    has_mesh: bool,
) -> None:
    """Refuse a link whose yourdfpy reading differs from the description.

    Args:
        label: File name, for messages.
        spec: The description's link.
        mass: yourdfpy's mass [kg].
        com_L: yourdfpy's center of mass in the link frame [m], shape (3,).
        inertia_L: yourdfpy's inertia about it in link axes [kg m^2], shape (3, 3).
        shapes: yourdfpy's primitive collision shapes, placed in the link frame.
        has_mesh: yourdfpy found mesh collision geometry.

    Raises:
        URDFStructureError: naming the link, the quantity and both values.
    """
    element = f"link '{spec.name}'"
    if _differs(mass, spec.mass):
        raise _fail(label, element, "the mass [kg]", f"{mass:.17g}", f"{spec.mass:.17g}")
    if _differs(com_L, spec.com_L):
        raise _fail(label, element, "the center of mass [m]", _fmt(com_L), _fmt(spec.com_L))
    if _differs(inertia_L, spec.inertia_L):
        raise _fail(label, element, "the inertia [kg m^2]", _fmt(inertia_L),
                    _fmt(spec.inertia_L))
    file_shapes = [c for c in spec.collisions if c.shape is not None]
    file_mesh = any(c.shape is None for c in spec.collisions)
    if len(shapes) != len(file_shapes) or has_mesh != file_mesh:
        raise _fail(label, element, "the collision geometry",
                    f"{len(shapes)} shapes{' and a mesh' if has_mesh else ''}",
                    f"{len(file_shapes)} shapes{' and a mesh' if file_mesh else ''}")
    for placed, c in zip(shapes, file_shapes):
        kane_key = _shape_key(placed)
        file_key = _shape_key(PlacedShape(c.shape, c.R_LS, c.p_LS))  # type: ignore[arg-type]
        if kane_key[0] != file_key[0] or _differs(kane_key[1], file_key[1]):
            raise _fail(label, element, "a collision shape", kane_key, file_key)
        if _differs(placed.R_LS, c.R_LS) or _differs(placed.p_LS, c.p_LS):
            raise _fail(label, element, "a collision origin",
                        f"{_fmt(placed.R_LS)} {_fmt(placed.p_LS)}",
                        f"{_fmt(c.R_LS)} {_fmt(c.p_LS)}")


def check_joint(
    label: str, spec: JointSpec, R_PJ: FloatArray, p_PJ: FloatArray, axis_J: FloatArray
) -> None:
    """Refuse a joint whose yourdfpy reading differs from the description.

    Args:
        label: File name, for messages.
        spec: The description's joint.
        R_PJ: yourdfpy's origin rotation, shape (3, 3).
        p_PJ: yourdfpy's origin translation [m], shape (3,).
        axis_J: yourdfpy's unit axis (ignored for a fixed joint), shape (3,).

    Raises:
        URDFStructureError: naming the joint, the quantity and both values.
    """
    element = f"joint '{spec.name}'"
    if _differs(p_PJ, spec.xyz):
        raise _fail(label, element, "the origin xyz [m]", _fmt(p_PJ), _fmt(spec.xyz))
    R_file = rpy_to_matrix(spec.rpy)
    if not float(np.max(np.abs(R_PJ - R_file))) <= 1.0e-12:
        raise _fail(label, element, "the origin rotation", _fmt(R_PJ), _fmt(R_file))
    if spec.type != "fixed" and _differs(axis_J, spec.axis):
        raise _fail(label, element, "the axis", _fmt(axis_J), _fmt(spec.axis))
