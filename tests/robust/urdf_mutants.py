"""Mutated URDFs and the two-path verdict on each (shared by the fuzz test and the
measurement of the fuzzer on older code).

A mutant is one of the test URDFs (``tests/data/*.urdf`` and the bundled model)
with one change: a number replaced by a crafted text (urdfdom grammar corners,
huge and tiny values), an attribute deleted, an element duplicated or removed.
:func:`verdict` loads it with both paths and says what happened.
"""

from __future__ import annotations

import copy
import tempfile
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from uvms_pin.errors import UVMSError
from uvms_pin.kane.tolerance import DEFAULT_RTOL, acceleration_scale, relative_differences
from uvms_pin.readers import bundled_urdf_path

DATA = Path(__file__).resolve().parent.parent / "data"
SOURCES = (*(DATA / f"{n}.urdf" for n in ("arm6", "branched", "shapes")), bundled_urdf_path())
TEXTS = tuple(p.read_text() for p in SOURCES)

CRAFTED = (
    " 1", "1 ", " 1 ", "+1", "1e3", ".5", "5.", "0x10", "1_0", "\u0661", "\uff11", "1,5", "",
    "inf", "nan", "-inf", "1e400", "1e-400", "1e-310", "1e120", "1e300", "1e308", "-1e308",
    "0", "-0", "-1", "1e-30", "\t2", "2e6", "1e12", "1e13", "3.5", "-0.7",
)
"""Texts put in place of a number (or of one entry of a vector)."""

KINDS = ("number", "delete_attribute", "duplicate_element", "remove_element")


@dataclass(frozen=True)
class Mutant:
    """A mutated file and what was done to it."""

    text: str
    change: str


def _numeric_attributes(root: ET.Element) -> list[tuple[ET.Element, str]]:
    out = []
    for elem in root.iter():
        for key, value in elem.attrib.items():
            pieces = value.split()
            try:
                [float(p) for p in pieces]
            except ValueError:
                continue
            if pieces:
                out.append((elem, key))
    return out


def mutate(source: int, kind: int, target: int, crafted: int, piece: int) -> Mutant:
    """The mutant given by five integers (taken modulo the sizes they index)."""
    text = TEXTS[source % len(TEXTS)]
    root = ET.fromstring(text)
    kind_name = KINDS[kind % len(KINDS)]
    parents = {child: parent for parent in root.iter() for child in parent}
    if kind_name == "number":
        attrs = _numeric_attributes(root)
        elem, key = attrs[target % len(attrs)]
        pieces = elem.get(key).split()
        index = piece % len(pieces)
        pieces[index] = CRAFTED[crafted % len(CRAFTED)]
        elem.set(key, pieces[0] if len(pieces) == 1 else " ".join(pieces))
        change = f"<{elem.tag} {key}> entry {index} -> {CRAFTED[crafted % len(CRAFTED)]!r}"
    elif kind_name == "delete_attribute":
        attrs = [(e, k) for e in root.iter() for k in e.attrib if e is not root]
        elem, key = attrs[target % len(attrs)]
        del elem.attrib[key]
        change = f"<{elem.tag}> lost {key}"
    else:
        elems = [e for e in root.iter() if e is not root]
        elem = elems[target % len(elems)]
        parent = parents[elem]
        if kind_name == "duplicate_element":
            clone = copy.deepcopy(elem)
            if elem.tag in ("link", "joint"):  # a second definition under another name
                clone.set("name", (elem.get("name") or "") + "_copy")
            parent.insert(list(parent).index(elem) + 1, clone)
            change = f"<{elem.tag} {elem.attrib.get('name', '')}> duplicated"
        else:
            parent.remove(elem)
            change = f"<{elem.tag} {elem.attrib.get('name', '')}> removed"
    name = SOURCES[source % len(SOURCES)].name
    return Mutant(ET.tostring(root, encoding="unicode"), f"{name}: {change}")


def fixed_state(system) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A fixed state (q, v, tau) inside the joint limits of ``system``."""
    n = system.nv - 6
    q = np.zeros(system.nq)
    q[:3] = (0.1, -0.2, 0.3)
    quat = np.array([0.1, -0.2, 0.15, 1.0])
    q[3:7] = quat / np.linalg.norm(quat)
    lower, upper = system.joint_lower_limits, system.joint_upper_limits
    q[7:] = np.clip(0.3, lower, upper)
    v = np.linspace(-0.3, 0.4, system.nv)
    tau = np.concatenate([[5.0, -3.0, 2.0, 0.5, -0.4, 0.3], np.full(n, 0.2)])
    return q, v, tau


def _load(cls, text: str):
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "mutant.urdf"
        path.write_text(text)
        try:
            return cls.from_urdf(path)
        except UVMSError as exc:
            return exc


def verdict(mutant: Mutant) -> str:
    """'refused' (both raise a project error), 'agree', or a description of the fault.

    Non-project exceptions propagate (the caller reports them).
    """
    from uvms_pin import UVMS
    from uvms_pin.kane import KaneUVMS

    pin_uvms = _load(UVMS, mutant.text)
    kane = _load(KaneUVMS, mutant.text)
    pin_failed, kane_failed = isinstance(pin_uvms, UVMSError), isinstance(kane, UVMSError)
    if pin_failed and kane_failed:
        return "refused"
    if pin_failed or kane_failed:
        return f"only one path refused: UVMS {pin_uvms!r}, Kane {kane!r}"
    if tuple(pin_uvms.joint_names) != tuple(kane.joint_names):
        return f"joint names differ: {pin_uvms.joint_names} vs {kane.joint_names}"
    model_mass = sum(float(pin_uvms.model.inertias[j].mass) for j in range(pin_uvms.model.njoints))
    file_mass = sum(link.mass for link in pin_uvms.description.links.values())
    if not abs(model_mass - file_mass) <= 1e-9 * file_mass:
        return f"Pinocchio's total mass {model_mass!r} differs from the file's {file_mass!r}"
    q, v, tau = fixed_state(kane)
    try:
        M = kane.mass_matrix_with_scale(q)
        h = kane.nonlinear_effects_with_scale(q, v)
        a_kane = kane.forward_dynamics(q, v, tau)
    except UVMSError as exc:
        try:
            pin_uvms.forward_dynamics(q, v, tau)
        except UVMSError:
            return "refused"
        return f"only the Kane path refused the state: {exc}"
    try:
        M_pin = pin_uvms.mass_matrix(q)
        a_pin = pin_uvms.forward_dynamics(q, v, tau)
    except UVMSError as exc:
        return f"only UVMS refused the state: {exc}"
    if not (np.all(np.isfinite(M_pin)) and np.all(np.isfinite(a_pin))):
        return "UVMS returned a non-finite result"
    rel_M = float(relative_differences(M_pin, M.value, M.scale).max())
    scale_a = acceleration_scale(M.value, M.scale, a_kane, tau, h.value, h.scale)
    rel_a = float(relative_differences(a_pin, a_kane, scale_a).max())
    if not (rel_M <= DEFAULT_RTOL and rel_a <= DEFAULT_RTOL):
        return (f"the paths disagree: mass matrix {rel_M:.3g}, forward dynamics {rel_a:.3g} "
                f"relative (a[3] {a_pin[3]:.6g} vs {a_kane[3]:.6g})")
    return "agree"
