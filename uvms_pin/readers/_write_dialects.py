"""Writing one value into the element of a URDF it is read from: each reader's inverse (private).

:mod:`uvms_pin.readers.write_back` decides where a value goes; the functions here edit a
parsed tree (comments kept) in place and return where they wrote, for the file's header:

* :func:`write_hydrodynamics`: the project's ``<hydrodynamics>`` element
  (:mod:`uvms_pin.readers.hydro_element`): the value as the reader takes it, in the form
  the file uses (``value=`` or UUV Simulator's text form, 6 or 36 numbers);
* :func:`write_uuv`: a UUV Simulator ``<link>`` block (:mod:`uvms_pin.readers.uuv_block`):
  the inverse of ``M_A = T s (M_a + o I) T``, ``D_L = -s T (D_lin + o I) T``,
  ``Q = -s diag(q + o)`` and ``V = s (V_raw + o)``, with the block's scalings and offsets;
* :func:`write_gz`: a gz-sim Hydrodynamics block (:mod:`uvms_pin.readers.gz_block`):
  ``<xDotU> = -M_A[0, 0]`` ..., ``<xU> = -D_L[0, 0]``, ``<xUabsU> = -Q[0, 0]``;
* :func:`write_center_of_mass` (``<inertial><origin xyz>``) and :func:`write_measurement`
  (:mod:`uvms_pin.readers.measurement`).

Damping edits are diagonals (6-vectors): a full matrix in the file keeps its off-diagonal
entries. New elements are indented like their siblings.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from collections.abc import Iterable

import numpy as np
from numpy.typing import NDArray

from uvms_pin.errors import WriteBackError
from uvms_pin.readers.gz_block import SNAME_FORCES, SNAME_VELOCITIES
from uvms_pin.readers.measurement import MEASUREMENT_TAG
from uvms_pin.readers.numbers import NumberSyntaxError, parse_number_list
from uvms_pin.readers.rpy import matrix_to_rpy
from uvms_pin.readers.uuv_block import T_FLU_FRD

__all__ = ["TreeEditor", "number_text", "write_center_of_mass", "write_gz",
           "write_hydrodynamics", "write_measurement", "write_uuv"]

FloatArray = NDArray[np.float64]

UUV_TYPE_ENTRIES = {"fossen": (), "box": (), "spheroid": ("added_mass",),
                    "sphere": ("added_mass", "quadratic_damping"),
                    "cylinder": ("added_mass", "quadratic_damping")}
"""What each UUV Simulator model type overwrites with its closed forms
(:mod:`uvms_pin.readers.uuv_models`): a value written there would not be read."""


def number_text(x: float) -> str:
    """The shortest text that reads back as ``x`` in urdfdom's grammar (``0``, not ``-0.0``)."""
    return "0" if x == 0.0 else repr(float(x))


def numbers_text(values: Iterable[float]) -> str:
    """Numbers separated by single spaces (:func:`number_text`)."""
    return " ".join(number_text(x) for x in values)


class TreeEditor:
    """A URDF tree being edited: indentation of new elements and errors naming the file.

    Args:
        root: The ``<robot>`` element (parsed with its comments).
        label: File name, for messages.
    """

    def __init__(self, root: ET.Element, label: str):
        self.root = root
        self.label = label
        self._parents = {child: parent for parent in root.iter() for child in parent}

    def error(self, element: str, message: str) -> WriteBackError:
        """A :class:`WriteBackError` naming the file and the element."""
        return WriteBackError(message, path=self.label, element=element)

    def _leading(self, elem: ET.Element) -> str:
        """The white space before ``elem``: its indentation, after a line break."""
        parent = self._parents.get(elem)
        if parent is None:
            return "\n"
        kids = list(parent)
        k = kids.index(elem)
        text = (kids[k - 1].tail if k else parent.text) or ""
        return text if text.strip() == "" and "\n" in text else "\n"

    def indent_of(self, elem: ET.Element) -> str:
        """The indentation of ``elem`` (spaces after its line break)."""
        return self._leading(elem).rsplit("\n", 1)[-1]

    def append(self, parent: ET.Element, tag: str, attrib: dict[str, str] | None = None,
               text: str | None = None) -> ET.Element:
        """A new child ``<tag>`` of ``parent``, last, on its own line, indented as siblings."""
        child = ET.Element(tag, attrib or {})
        child.text = text
        kids = list(parent)
        if kids:
            child.tail = kids[-1].tail
            kids[-1].tail = self._leading(kids[0])
        else:
            outer = self.indent_of(parent)
            parent.text = "\n" + outer + "  "
            child.tail = "\n" + outer
        parent.append(child)
        self._parents[child] = parent
        return child

    def child(self, parent: ET.Element, tag: str, attrib: dict[str, str] | None = None
              ) -> ET.Element:
        """The one child ``<tag>`` of ``parent``, appended when it has none."""
        found = parent.find(tag)
        return found if found is not None else self.append(parent, tag, attrib)

    def matrix_text(self, elem: ET.Element, matrix: FloatArray) -> str:
        """Element text of a 6x6 matrix: six rows on lines indented inside ``elem``."""
        inner = "\n" + self.indent_of(elem) + "  "
        rows = (inner + numbers_text(row) for row in np.asarray(matrix).reshape(6, 6))
        return "".join(rows) + "\n" + self.indent_of(elem)


def _numbers(editor: TreeEditor, where: str, text: str | None) -> FloatArray:
    """The numbers of a text the reader already accepted."""
    try:
        return parse_number_list(text or "")
    except NumberSyntaxError as exc:  # the readers accepted the file: not expected
        raise editor.error(where, f"cannot read {text!r} back: {exc.reason}") from None


def _with_diagonal(editor: TreeEditor, where: str, text: str | None,
                   diagonal: FloatArray) -> FloatArray:
    """The file's 6 or 36 numbers with the diagonal replaced (row-major when 36)."""
    values = _numbers(editor, where, text)
    if values.size == 36:
        matrix = values.reshape(6, 6).copy()
        matrix[np.diag_indices(6)] = diagonal
        return matrix.reshape(-1)
    return np.asarray(diagonal, dtype=np.float64)


def write_hydrodynamics(editor: TreeEditor, link: ET.Element, quantity: str,
                        value: FloatArray) -> str:
    """Write a value into the link's ``<hydrodynamics>`` (created when it has none).

    Args:
        editor: The tree.
        link: The ``<link>`` element.
        quantity: ``volume``, ``center_of_buoyancy``, ``added_mass``,
            ``linear_damping``, ``quadratic_damping`` or ``drag_coefficient``.
        value: In the project's convention (link frame, about the link origin).

    Returns:
        Where it was written, e.g. ``<hydrodynamics><volume value>``.
    """
    hydro = editor.child(link, "hydrodynamics")
    where = f"link '{link.get('name')}' <hydrodynamics>"
    if quantity in ("volume", "center_of_buoyancy"):
        attribute = "value" if quantity == "volume" else "xyz"
        elem = editor.child(hydro, quantity)
        text = numbers_text(np.atleast_1d(value))
        if elem.text is not None and elem.text.strip():  # UUV Simulator's text form
            elem.text = text
            return f"<hydrodynamics><{quantity}>"
        elem.set(attribute, text)
        return f"<hydrodynamics><{quantity} {attribute}>"
    if quantity == "added_mass":
        elem = editor.child(hydro, "added_mass")
        elem.text = editor.matrix_text(elem, value)
        return "<hydrodynamics><added_mass>"
    if quantity == "drag_coefficient":
        editor.child(hydro, "drag").set("coefficient", number_text(float(value)))
        return "<hydrodynamics><drag coefficient>"
    elem = editor.child(hydro, quantity)  # linear_damping, quadratic_damping
    elem.set("value", numbers_text(_with_diagonal(editor, f"{where} <{quantity}>",
                                                  elem.get("value", "0"), value)))
    return f"<hydrodynamics><{quantity} value>"


def _scalar(editor: TreeEditor, model: ET.Element | None, tag: str, default: float) -> float:
    elem = model.find(tag) if model is not None else None
    return default if elem is None else float(_numbers(editor, f"<{tag}>", elem.text)[0])


def _uuv_model(editor: TreeEditor, block_link: ET.Element, quantity: str, where: str
               ) -> ET.Element:
    """The link's ``<hydrodynamic_model>`` (a ``fossen`` one created when it has none)."""
    model = block_link.find("hydrodynamic_model")
    if model is None:
        model = editor.append(block_link, "hydrodynamic_model")
        editor.append(model, "type", text="fossen")
        return model
    kind = (model.findtext("type") or "").strip()
    if quantity in UUV_TYPE_ENTRIES.get(kind, ()):
        raise editor.error(where, (
            f"the block's <type>{kind}</type> overwrites the {quantity.replace('_', ' ')} with "
            "its closed forms (uuv_models.py), so a value written in the block would not be "
            "read; make it a <type>fossen</type> model with its matrices first"))
    return model


def write_uuv(editor: TreeEditor, block_link: ET.Element, quantity: str, value: FloatArray
              ) -> str:
    """Write a value into a UUV Simulator block's ``<link>`` (the reader's inverse).

    Args:
        editor: The tree.
        block_link: The block's ``<link name=...>`` element.
        quantity: ``volume``, ``center_of_buoyancy``, ``added_mass``,
            ``linear_damping`` or ``quadratic_damping``.
        value: In the project's convention (FLU link frame, positive added mass,
            positive = dissipative damping).

    Returns:
        Where it was written.

    Raises:
        WriteBackError: for a zero scaling (nothing written can give the value), or a
            model type that overwrites the value.
    """
    where = f"UUV block <link name='{block_link.get('name')}'>"
    model = block_link.find("hydrodynamic_model")
    if quantity == "volume":
        scaling = _scalar(editor, model, "scaling_volume", 1.0)
        if scaling <= 0.0:
            raise editor.error(where, f"<scaling_volume> {scaling:g} gives no buoyancy "
                                      "whatever the <volume>: the volume cannot be written")
        note = ""
        flag = block_link.find("neutrally_buoyant")
        if flag is not None and (flag.text or "").strip().lower() in ("true", "1"):
            flag.text = "0"  # the volume, not the weight, gives the buoyancy now
            note = " (<neutrally_buoyant> set to 0: the identified volume replaces it)"
        raw = float(value) / scaling - _scalar(editor, model, "offset_volume", 0.0)
        editor.child(block_link, "volume").text = number_text(raw)
        return f"UUV block <link><volume>{note}"
    if quantity == "center_of_buoyancy":
        editor.child(block_link, "center_of_buoyancy").text = numbers_text(value)
        return "UUV block <link><center_of_buoyancy>"
    model = _uuv_model(editor, block_link, quantity, where)
    if quantity == "added_mass":
        scaling = _scalar(editor, model, "scaling_added_mass", 1.0)
        if scaling == 0.0:
            raise editor.error(where, "<scaling_added_mass> 0 gives no added mass whatever "
                                      "the matrix: the added mass cannot be written")
        offset = _scalar(editor, model, "offset_added_mass", 0.0)
        Ma = T_FLU_FRD @ np.asarray(value) @ T_FLU_FRD / scaling - offset * np.eye(6)
        elem = editor.child(model, "added_mass")
        elem.text = editor.matrix_text(elem, Ma)
        return "UUV block <hydrodynamic_model><added_mass> (FRD)"
    scaling = _scalar(editor, model, "scaling_damping", 1.0)
    if scaling == 0.0:
        raise editor.error(where, "<scaling_damping> 0 gives no damping whatever the "
                                  "coefficients: the damping cannot be written")
    offset_tag = ("offset_linear_damping" if quantity == "linear_damping"
                  else "offset_nonlin_damping")
    diagonal = -np.asarray(value) / scaling - _scalar(editor, model, offset_tag, 0.0)
    elem = editor.child(model, quantity)
    numbers = _with_diagonal(editor, f"{where} <{quantity}>", elem.text or "0", diagonal)
    elem.text = (editor.matrix_text(elem, numbers) if numbers.size == 36
                 else numbers_text(numbers))
    return f"UUV block <hydrodynamic_model><{quantity}> (Fossen sign)"


def write_gz(editor: TreeEditor, plugin: ET.Element, quantity: str, value: FloatArray) -> str:
    """Write a value into a gz-sim Hydrodynamics block (SNAME names and signs).

    Args:
        editor: The tree.
        plugin: The block's ``<plugin>`` element.
        quantity: ``added_mass`` (every entry: ``<{xyzkmn}Dot{UVWPQR}>`` = -M_A),
            ``linear_damping`` (the diagonal: ``<xU>`` ... = -D_L) or
            ``quadratic_damping`` (the diagonal: ``<xUabsU>`` ... = -Q).
        value: In the project's convention.

    Returns:
        Where it was written.
    """
    if quantity == "added_mass":
        M_A = np.asarray(value)
        for i, force in enumerate(SNAME_FORCES):
            for j, speed in enumerate(SNAME_VELOCITIES):
                tag = f"{force}Dot{speed}"
                elem = plugin.find(tag)
                if elem is None and M_A[i, j] == 0.0:
                    continue  # a missing coefficient is 0
                (elem if elem is not None else editor.append(plugin, tag)).text = (
                    number_text(-M_A[i, j]))
        return "gz block <xDotU> ... <nDotR> (SNAME sign)"
    pattern = "{f}{v}" if quantity == "linear_damping" else "{f}{v}abs{v}"
    for i, (force, speed) in enumerate(zip(SNAME_FORCES, SNAME_VELOCITIES)):
        editor.child(plugin, pattern.format(f=force, v=speed)).text = number_text(-value[i])
    names = [pattern.format(f=f, v=v) for f, v in ((SNAME_FORCES[0], SNAME_VELOCITIES[0]),
                                                   (SNAME_FORCES[5], SNAME_VELOCITIES[5]))]
    return f"gz block <{names[0]}> ... <{names[1]}> (SNAME sign)"


def write_center_of_mass(editor: TreeEditor, link: ET.Element, value: FloatArray) -> str:
    """Write the link's center of mass into ``<inertial><origin xyz>`` (its rpy kept).

    Raises:
        WriteBackError: for a link without ``<inertial>`` (a massless frame).
    """
    inertial = link.find("inertial")
    if inertial is None:
        raise editor.error(f"link '{link.get('name')}'", (
            "has no <inertial>: a massless frame has no center of mass to write; give it "
            "an <inertial> first"))
    origin = inertial.find("origin")
    if origin is None:
        origin = ET.Element("origin")
        inertial.insert(0, origin)
        origin.tail = inertial.text
    origin.set("xyz", numbers_text(value))
    return "<inertial><origin xyz>"


def write_measurement(editor: TreeEditor, quantity: str, value: FloatArray | float,
                      imu_link: str | None) -> str:
    """Write the IMU's rotation or the clock shift into ``<measurement>`` (created if absent).

    Args:
        editor: The tree.
        quantity: ``imu_rotation`` (``value`` R_LI, (3, 3)) or ``clock_shift`` [s].
        value: The value.
        imu_link: The IMU's link (for ``imu_rotation``).

    Returns:
        Where it was written.
    """
    measurement = editor.child(editor.root, MEASUREMENT_TAG)
    if quantity == "imu_rotation":
        imu = editor.child(measurement, "imu")
        imu.attrib.clear()
        imu.set("link", str(imu_link))
        imu.set("rpy", numbers_text(matrix_to_rpy(np.asarray(value))))
        return f"<{MEASUREMENT_TAG}><imu link rpy>"
    editor.child(measurement, "clock_shift").set("value", number_text(float(value)))
    return f"<{MEASUREMENT_TAG}><clock_shift value>"
