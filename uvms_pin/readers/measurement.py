"""How the trial logs were measured: the project's ``<measurement>`` element (docs/urdf.md).

Some identified parameters are not properties of the robot but of its instruments:
the IMU's mounting rotation on its link and the clock shift between the IMU (and
mocap) log and the joint log. They live in one optional child of ``<robot>``, which
``uvms replay`` applies (:mod:`uvms_pin.studies.replay.setup`)::

    <measurement>
      <imu link="vehicle" rpy="0.01 -0.02 0"/>  <!-- R_LI: IMU axes in the link frame [rad] -->
      <clock_shift value="0.12"/>               <!-- IMU/mocap clock behind the joints [s] -->
    </measurement>

* ``<imu link rpy>``: the IMU frame I is rotated by ``rpy`` (URDF roll-pitch-yaw,
  ``R_LI = Rz(yaw) Ry(pitch) Rx(roll)``, as an ``<origin rpy>``) in the frame of the
  link ``link``; the IMU's attitude in the world is ``R_WI = R_WL R_LI``. ``rpy``
  defaults to ``0 0 0``. The IMU's position has no effect on an attitude and is not
  an attribute.
* ``<clock_shift value>``: the IMU's (and mocap's) clock runs ``value`` seconds behind
  the joint log: the IMU sample stamped ``t`` was taken at joint time ``t - value``
  (``uvms replay --time-shift``'s meaning).

Pinocchio's parser and yourdfpy ignore the element, so the file stays a URDF for
every other tool. Every attribute and child is checked; an unknown one, a repeated
element, a non-finite number, text inside an element and a link the file does not
have are refused in one line naming the file and the element
(:class:`uvms_pin.errors.URDFStructureError`). :func:`measurement_xml` writes what
:func:`parse_measurement` reads.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from collections.abc import Collection
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from uvms_pin.errors import URDFStructureError
from uvms_pin.readers.numbers import NumberSyntaxError, parse_double, parse_vector
from uvms_pin.readers.rpy import matrix_to_rpy, rpy_to_matrix

__all__ = ["MEASUREMENT_TAG", "MeasurementSpec", "measurement_xml", "parse_measurement",
           "rotation_matrix"]

FloatArray = NDArray[np.float64]

MEASUREMENT_TAG = "measurement"
"""The element's tag (a child of ``<robot>``)."""

_CHILDREN = {"imu": ("link", "rpy"), "clock_shift": ("value",)}
"""Each child and its attributes."""

_ORTHONORMAL = 1e-9
"""Largest entry of ``R^T R - I`` accepted for a given rotation matrix."""


def rotation_matrix(value: ArrayLike, what: str = "imu_rotation") -> FloatArray:
    """A rotation from a 3x3 matrix or URDF roll-pitch-yaw [rad], checked.

    Args:
        value: A (3, 3) rotation matrix or a (3,) ``rpy``.
        what: The name for messages.

    Raises:
        ValueError: for another shape, a non-finite entry, or a matrix that is not a
            proper rotation (``R^T R = I`` to 1e-9, ``det R = +1``).
    """
    try:
        array = np.array(value, dtype=np.float64)
    except (TypeError, ValueError):
        raise ValueError(f"{what} must be a 3x3 rotation matrix or 3 rpy angles, got "
                         f"{value!r}") from None
    if array.shape not in ((3,), (3, 3)):
        raise ValueError(f"{what} must be a 3x3 rotation matrix or 3 rpy angles [rad], got "
                         f"shape {array.shape}")
    if not np.all(np.isfinite(array)):
        raise ValueError(f"{what} must be finite, got {array.tolist()}")
    if array.shape == (3,):
        return rpy_to_matrix(array)
    error = float(np.max(np.abs(array.T @ array - np.eye(3))))
    if error > _ORTHONORMAL or np.linalg.det(array) < 0.0:
        raise ValueError(f"{what} is not a rotation matrix (|R^T R - I| up to {error:.3g}, "
                         f"det {np.linalg.det(array):.6g}): {array.tolist()}")
    return array


@dataclass(frozen=True, eq=False)
class MeasurementSpec:
    """The ``<measurement>`` element: the IMU's mounting and the logs' clock shift.

    Attributes:
        imu_link: The link the IMU is fixed to, or None (no ``<imu>``).
        imu_rotation: ``R_LI``, the IMU frame's axes in the link frame, shape (3, 3),
            or None (no ``<imu>``; a 3-vector is read as URDF ``rpy`` [rad]).
        clock_shift: The IMU/mocap clock runs this many seconds behind the joint log
            [s], or None (no ``<clock_shift>``).
    """

    imu_link: str | None = None
    imu_rotation: FloatArray | None = None
    clock_shift: float | None = None

    def __post_init__(self) -> None:
        if (self.imu_link is None) != (self.imu_rotation is None):
            raise ValueError("an IMU needs both its link and its rotation (imu_link, "
                             "imu_rotation), or neither")
        if self.imu_link is not None and not str(self.imu_link).strip():
            raise ValueError("imu_link must be a link name, got an empty one")
        if self.imu_rotation is not None:
            rotation = rotation_matrix(self.imu_rotation)
            rotation.setflags(write=False)
            object.__setattr__(self, "imu_rotation", rotation)
        if self.clock_shift is not None:
            shift = float(self.clock_shift)
            if not np.isfinite(shift):
                raise ValueError(f"clock_shift must be finite, got {self.clock_shift!r}")
            object.__setattr__(self, "clock_shift", shift)

    @property
    def imu_rpy(self) -> FloatArray | None:
        """``R_LI`` as URDF roll-pitch-yaw [rad], shape (3,), or None."""
        return None if self.imu_rotation is None else matrix_to_rpy(self.imu_rotation)

    @property
    def empty(self) -> bool:
        """True when the file has no ``<measurement>`` value."""
        return self.imu_link is None and self.clock_shift is None


def _number_text(x: float) -> str:
    """The shortest text that reads back as ``x`` (urdfdom's grammar; no ``-0``)."""
    return "0" if x == 0.0 else repr(float(x))


def measurement_xml(spec: MeasurementSpec) -> ET.Element:
    """The ``<measurement>`` element of a spec (what :func:`parse_measurement` reads back).

    The rotation is written as ``rpy`` (:func:`~uvms_pin.readers.rpy.matrix_to_rpy`),
    which reads back to it to round-off.
    """
    elem = ET.Element(MEASUREMENT_TAG)
    if spec.imu_link is not None:
        ET.SubElement(elem, "imu", link=spec.imu_link,
                      rpy=" ".join(_number_text(x) for x in spec.imu_rpy))  # type: ignore[union-attr]
    if spec.clock_shift is not None:
        ET.SubElement(elem, "clock_shift", value=_number_text(spec.clock_shift))
    return elem


def parse_measurement(root: ET.Element, links: Collection[str], label: str | None = None
                      ) -> MeasurementSpec:
    """The ``<measurement>`` child of ``<robot>``, checked (module docstring).

    Args:
        root: The ``<robot>`` element.
        links: Names of the model's links.
        label: File name, for messages.

    Returns:
        The spec; every field None when the file has no element.

    Raises:
        URDFStructureError: naming the element: a repeated ``<measurement>``, ``<imu>``
            or ``<clock_shift>``, an unknown attribute or child, text, a missing or
            non-numeric value, a link the file does not have.
    """
    found = root.findall(MEASUREMENT_TAG)
    if not found:
        return MeasurementSpec()
    where = f"<{MEASUREMENT_TAG}>"

    def fail(message: str, element: str = where) -> URDFStructureError:
        return URDFStructureError(message, path=label, element=element)

    if len(found) > 1:
        raise fail(f"is given {len(found)} times; give it once")
    elem = found[0]
    if elem.attrib:
        raise fail(f"takes no attributes, got {sorted(elem.attrib)}")
    if elem.text is not None and elem.text.strip():
        raise fail(f"takes the children {sorted(_CHILDREN)}, not text {elem.text.strip()!r}")
    children: dict[str, ET.Element] = {}
    for child in elem:
        if not isinstance(child.tag, str):  # a comment
            continue
        inner = f"{where} <{child.tag}>"
        if child.tag not in _CHILDREN:
            raise fail(f"unknown child <{child.tag}>; expected {sorted(_CHILDREN)}")
        if child.tag in children:
            raise fail(f"<{child.tag}> is given twice; give it once")
        extra = sorted(set(child.attrib) - set(_CHILDREN[child.tag]))
        if extra:
            raise fail(f"unknown attribute(s) {extra}; expected {list(_CHILDREN[child.tag])}",
                       inner)
        if (child.text is not None and child.text.strip()) or len(child):
            raise fail("takes attributes only, not text or child elements", inner)
        children[child.tag] = child
    imu_link = rotation = shift = None
    if (imu := children.get("imu")) is not None:
        inner = f"{where} <imu>"
        imu_link = imu.get("link")
        if imu_link is None or not imu_link.strip():
            raise fail("link is missing", inner)
        if imu_link not in links:
            raise fail(f"link {imu_link!r} is not a link of the model", inner)
        text = imu.get("rpy", "0 0 0")
        try:
            rotation = rpy_to_matrix(parse_vector(text, 3))
        except NumberSyntaxError as exc:
            raise fail(f"rpy must be 3 numbers [rad], got {text!r}: {exc.reason}",
                       inner) from None
    if (clock := children.get("clock_shift")) is not None:
        inner = f"{where} <clock_shift>"
        text = clock.get("value")
        if text is None:
            raise fail("value is missing", inner)
        try:
            shift = parse_double(text)
        except NumberSyntaxError as exc:
            raise fail(f"value must be a number of seconds, got {text!r}: {exc.reason}",
                       inner) from None
    return MeasurementSpec(imu_link, rotation, shift)
