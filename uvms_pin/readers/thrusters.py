"""Thrusters: their description and the URDF ``<thruster>`` extension that holds it.

A thruster pushes its link with a force ``f`` [N] along a unit direction at a point,
both fixed in the link frame. The vocabulary follows gz-sim's Thruster system
(``gz::sim::systems::Thruster``, its documented parameters ``max_thrust_cmd`` and
``min_thrust_cmd``; in its default mode the command *is* the force in newtons):

* ``min_thrust_cmd`` / ``max_thrust_cmd``: the command limits. Without a curve the
  command is the force [N] (gz-sim's default mode), so these are the force limits.
* an optional ``<thrust_curve command="c_1 ... c_k" thrust="f_1 ... f_k"/>``: the
  force [N] at each command (any unit: e.g. the normalized ESC signal -1 .. 1), both
  strictly increasing, linear in between; the command limits must lie inside it.
  (gz-sim's ``thrust_coefficient`` and ``propeller_diameter`` model thrust from the
  propeller's angular velocity, ``T = C_T rho n^2 D^4``, after Fossen's *Guidance
  and Control of Ocean Vehicles* (1994), p. 246, as its documentation says; a curve
  of measured bollard thrust takes their place here.)

URDF form (a child of ``<robot>``; every attribute is checked, nothing ignored)::

    <thruster name="t1" link="vehicle" xyz="0.14 -0.092 0" axis="1 -1 0"
              min_thrust_cmd="-40" max_thrust_cmd="50"/>

``axis`` is normalized on reading (|axis| > 0 required); ``xyz`` and ``axis`` are in
the link frame [m]; the link must exist.

A thruster read from a UUV Simulator thruster plugin
(:mod:`uvms_pin.readers.uuv_thrusters`) may be **unbounded**: its force limits are ±inf
when the plugin clamps neither its input nor its thrust. Such a spec carries the
plugin's model as :attr:`ThrusterSpec.provenance`; the ``<thruster>`` element itself
has finite limits only (urdfdom's number grammar has no infinity).
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike, NDArray

from uvms_pin.errors import URDFStructureError, UVMSError
from uvms_pin.readers.numbers import (
    NumberSyntaxError,
    parse_double,
    parse_number_list,
    parse_vector,
)

if TYPE_CHECKING:
    from uvms_pin.readers.uuv_thruster_model import UUVThrusterModel

__all__ = [
    "ThrusterError",
    "ThrustCurve",
    "ThrusterSpec",
    "ThrusterBank",
    "parse_thrusters",
    "thruster_xml",
]

FloatArray = NDArray[np.float64]

_ATTRIBUTES = ("name", "link", "xyz", "axis", "min_thrust_cmd", "max_thrust_cmd")


class ThrusterError(UVMSError, ValueError):
    """A thruster description (spec, curve or command) is invalid."""


@dataclass(frozen=True)
class ThrustCurve:
    """Force of a thruster as a function of its command, a monotone table.

    Attributes:
        command: Commands, strictly increasing (k >= 2,) [command unit].
        thrust: Force at each command, strictly increasing (k,) [N].
        source: Where the table comes from (free text, for docs and reports).
    """

    command: tuple[float, ...]
    thrust: tuple[float, ...]
    source: str = ""

    def __post_init__(self) -> None:
        c = np.asarray(self.command, dtype=np.float64)
        f = np.asarray(self.thrust, dtype=np.float64)
        if c.ndim != 1 or c.shape != f.shape or c.size < 2:
            raise ThrusterError(f"thrust curve needs as many commands as thrusts (>= 2), got "
                                f"{c.size} commands and {f.size} thrusts")
        if not (np.all(np.isfinite(c)) and np.all(np.isfinite(f))):
            raise ThrusterError("thrust curve values must be finite")
        if np.any(np.diff(c) <= 0.0) or np.any(np.diff(f) <= 0.0):
            raise ThrusterError("thrust curve commands and thrusts must both be strictly "
                                f"increasing, got command {c.tolist()}, thrust {f.tolist()}")
        object.__setattr__(self, "command", tuple(float(x) for x in c))
        object.__setattr__(self, "thrust", tuple(float(x) for x in f))

    def force(self, command: ArrayLike) -> FloatArray:
        """Force [N] at the commands (linear interpolation; clipped to the table)."""
        return np.interp(command, self.command, self.thrust)

    def inverse(self, force: ArrayLike) -> FloatArray:
        """Command giving each force (the inverse interpolation; clipped to the table)."""
        return np.interp(force, self.thrust, self.command)


@dataclass(frozen=True)
class ThrusterSpec:
    """One thruster: where it pushes, along which direction, how hard.

    Attributes:
        name: Thruster name (unique in a model).
        link: Link it is fixed to.
        xyz: Point of application in the link frame [m], (3,).
        axis: Direction of positive thrust in the link frame, (3,), normalized.
        min_thrust_cmd: Lowest command (the force [N] without a curve); -inf for
            an unbounded thruster (without a curve only).
        max_thrust_cmd: Highest command, >= min_thrust_cmd; +inf for an unbounded one.
        curve: Command -> force table, or None (command = force [N]).
        provenance: The simulator model it was read from (a UUV Simulator thruster
            plugin's :class:`~uvms_pin.readers.uuv_thruster_model.UUVThrusterModel`),
            or None for a ``<thruster>`` element.
    """

    name: str
    link: str
    xyz: tuple[float, float, float]
    axis: tuple[float, float, float]
    min_thrust_cmd: float
    max_thrust_cmd: float
    curve: ThrustCurve | None = None
    provenance: UUVThrusterModel | None = None

    def __post_init__(self) -> None:
        owner = f"thruster '{self.name}'"
        if not self.name or not str(self.name).strip():
            raise ThrusterError("a thruster needs a non-empty name")
        if not self.link:
            raise ThrusterError(f"{owner}: link is missing")
        for attr in ("xyz", "axis"):
            try:
                vec = np.asarray(getattr(self, attr), dtype=np.float64)
            except (TypeError, ValueError):
                raise ThrusterError(f"{owner}: {attr} must be 3 numbers, got "
                                    f"{getattr(self, attr)!r}") from None
            if vec.shape != (3,) or not np.all(np.isfinite(vec)):
                raise ThrusterError(f"{owner}: {attr} must be 3 finite numbers, got "
                                    f"{getattr(self, attr)!r}")
            if attr == "axis":
                norm = float(np.linalg.norm(vec))
                if not norm > 1e-12:
                    raise ThrusterError(f"{owner}: axis {vec.tolist()} has zero length")
                vec = vec / norm
            object.__setattr__(self, attr, tuple(float(x) for x in vec))
        for attr, wrong in (("min_thrust_cmd", math.inf), ("max_thrust_cmd", -math.inf)):
            x = getattr(self, attr)
            if (isinstance(x, bool) or not isinstance(x, (int, float)) or math.isnan(x)
                    or x == wrong):
                raise ThrusterError(f"{owner}: {attr} must be a number (or {-wrong:g} for "
                                    f"no limit), got {x!r}")
            object.__setattr__(self, attr, float(x))
        if self.min_thrust_cmd > self.max_thrust_cmd:
            raise ThrusterError(f"{owner}: min_thrust_cmd {self.min_thrust_cmd:g} > "
                                f"max_thrust_cmd {self.max_thrust_cmd:g}")
        if self.curve is not None:
            lo, hi = self.curve.command[0], self.curve.command[-1]
            if self.min_thrust_cmd < lo or self.max_thrust_cmd > hi:
                raise ThrusterError(f"{owner}: command limits [{self.min_thrust_cmd:g}, "
                                    f"{self.max_thrust_cmd:g}] leave the thrust curve's "
                                    f"commands [{lo:g}, {hi:g}]")

    @property
    def min_force(self) -> float:
        """Lowest force [N] (at ``min_thrust_cmd``)."""
        return float(self.force(self.min_thrust_cmd))

    @property
    def max_force(self) -> float:
        """Highest force [N] (at ``max_thrust_cmd``)."""
        return float(self.force(self.max_thrust_cmd))

    def force(self, command: ArrayLike) -> FloatArray:
        """Force [N] of commands, clipped to the command limits first."""
        c = np.clip(command, self.min_thrust_cmd, self.max_thrust_cmd)
        return c if self.curve is None else self.curve.force(c)

    def command(self, force: ArrayLike) -> FloatArray:
        """Command of forces [N] (through the inverse curve), clipped to the limits."""
        c = force if self.curve is None else self.curve.inverse(force)
        return np.clip(c, self.min_thrust_cmd, self.max_thrust_cmd)

    def with_link(self, link: str) -> ThrusterSpec:
        """A copy on another link (same numbers)."""
        return ThrusterSpec(self.name, link, self.xyz, self.axis, self.min_thrust_cmd,
                            self.max_thrust_cmd, self.curve, self.provenance)

    @property
    def bounded(self) -> bool:
        """True when both force limits are finite."""
        return math.isfinite(self.min_thrust_cmd) and math.isfinite(self.max_thrust_cmd)


class ThrusterBank:
    """Commands <-> forces of several thrusters at once (read-only, thread-safe).

    Thrusters with equal curves are converted by one interpolation.

    Args:
        specs: The thrusters, in order.
    """

    def __init__(self, specs: Sequence[ThrusterSpec]):
        self.specs = tuple(specs)
        self.min_command = np.array([s.min_thrust_cmd for s in self.specs])
        self.max_command = np.array([s.max_thrust_cmd for s in self.specs])
        self.min_force = np.array([s.min_force for s in self.specs])
        self.max_force = np.array([s.max_force for s in self.specs])
        groups: dict[object, list[int]] = {}
        for k, spec in enumerate(self.specs):
            key = None if spec.curve is None else (spec.curve.command, spec.curve.thrust)
            groups.setdefault(key, []).append(k)
        self._groups = [(np.array(ks), self.specs[ks[0]].curve) for ks in groups.values()]

    def forces(self, commands: FloatArray) -> FloatArray:
        """Forces [N] of commands (n,), each clipped to its command limits first."""
        c = np.minimum(np.maximum(commands, self.min_command), self.max_command)
        if len(self._groups) == 1:
            curve = self._groups[0][1]
            return c if curve is None else np.interp(c, curve.command, curve.thrust)
        out = np.empty_like(c)
        for ks, curve in self._groups:
            out[ks] = c[ks] if curve is None else np.interp(c[ks], curve.command, curve.thrust)
        return out

    def commands(self, forces: FloatArray) -> FloatArray:
        """Commands of forces [N] (n,) through the inverse curves, within the limits."""
        if len(self._groups) == 1:  # one curve for all (the usual layout)
            curve = self._groups[0][1]
            out = forces if curve is None else np.interp(forces, curve.thrust, curve.command)
        else:
            out = np.empty_like(forces)
            for ks, curve in self._groups:
                out[ks] = forces[ks] if curve is None else np.interp(forces[ks], curve.thrust,
                                                                     curve.command)
        return np.minimum(np.maximum(out, self.min_command), self.max_command)


def _fmt(x: float) -> str:
    return "0" if x == 0.0 else repr(round(float(x), 12))


def thruster_xml(spec: ThrusterSpec) -> ET.Element:
    """The ``<thruster>`` element of a spec (what :func:`parse_thrusters` reads back).

    Raises:
        ThrusterError: for an unbounded spec (the element has no infinite limits).
    """
    if not spec.bounded:
        raise ThrusterError(f"thruster '{spec.name}' is unbounded; a <thruster> element "
                            "needs finite min_thrust_cmd and max_thrust_cmd")
    elem = ET.Element("thruster", name=spec.name, link=spec.link,
                      xyz=" ".join(map(_fmt, spec.xyz)), axis=" ".join(map(_fmt, spec.axis)),
                      min_thrust_cmd=_fmt(spec.min_thrust_cmd),
                      max_thrust_cmd=_fmt(spec.max_thrust_cmd))
    if spec.curve is not None:
        ET.SubElement(elem, "thrust_curve", command=" ".join(map(_fmt, spec.curve.command)),
                      thrust=" ".join(map(_fmt, spec.curve.thrust)))
    return elem


def parse_thrusters(root: ET.Element, links: Sequence[str], label: str | None = None
                    ) -> tuple[ThrusterSpec, ...]:
    """The ``<thruster>`` children of ``<robot>``, checked (see the module docstring).

    Args:
        root: The ``<robot>`` element.
        links: Names of the model's links.
        label: File name, for messages.

    Raises:
        URDFStructureError: naming the thruster, the attribute and the value: an
            unknown attribute or child, a missing or non-numeric value, an unknown
            link, a zero axis, min > max, a curve that is not monotone, a
            repeated name.
    """
    found: list[ThrusterSpec] = []
    names: set[str] = set()
    for k, elem in enumerate(root.findall("thruster")):
        name = elem.get("name")
        where = f"thruster '{name}'" if name else f"<thruster> number {k + 1}"

        def fail(message: str, where: str = where) -> URDFStructureError:
            return URDFStructureError(message, path=label, element=where)

        if not name or not name.strip():
            raise fail("needs a non-empty name attribute")
        if name in names:
            raise fail("is defined twice")
        names.add(name)
        extra = sorted(set(elem.attrib) - set(_ATTRIBUTES))
        if extra:
            raise fail(f"unknown attribute(s) {extra}; expected {list(_ATTRIBUTES)}")
        if elem.text is not None and elem.text.strip():
            raise fail(f"takes attributes and a <thrust_curve>, not text {elem.text.strip()!r}")
        link = elem.get("link")
        if link is None:
            raise fail("link is missing")
        if link not in links:
            raise fail(f"link {link!r} is not a link of the model")
        vectors = {}
        for attr, default in (("xyz", "0 0 0"), ("axis", None)):
            text = elem.get(attr, default)
            if text is None:
                raise fail(f"{attr} is missing")
            try:
                vectors[attr] = parse_vector(text, 3)
            except NumberSyntaxError as exc:
                raise fail(f"{attr} must be 3 numbers, got {text!r}: {exc.reason}") from None
        limits = {}
        for attr in ("min_thrust_cmd", "max_thrust_cmd"):
            text = elem.get(attr)
            if text is None:
                raise fail(f"{attr} is missing")
            try:
                limits[attr] = parse_double(text)
            except NumberSyntaxError as exc:
                raise fail(f"{attr} must be a number, got {text!r}: {exc.reason}") from None
        curve = None
        children = [c for c in elem if isinstance(c.tag, str)]
        for child in children:
            if child.tag != "thrust_curve":
                raise fail(f"unknown child <{child.tag}>; expected <thrust_curve>")
        if len(children) > 1:
            raise fail(f"has {len(children)} <thrust_curve> elements; give one")
        if children:
            child = children[0]
            extra = sorted(set(child.attrib) - {"command", "thrust"})
            if extra:
                raise fail(f"<thrust_curve> has unknown attribute(s) {extra}; expected "
                           "['command', 'thrust']")
            values = {}
            for attr in ("command", "thrust"):
                text = child.get(attr)
                if text is None:
                    raise fail(f"<thrust_curve> {attr} is missing")
                try:
                    values[attr] = tuple(float(x) for x in parse_number_list(text))
                except NumberSyntaxError as exc:
                    raise fail(f"<thrust_curve> {attr} must be numbers, got {text!r}: "
                               f"{exc.reason}") from None
            try:
                curve = ThrustCurve(values["command"], values["thrust"])
            except ThrusterError as exc:
                raise fail(str(exc)) from None
        try:
            found.append(ThrusterSpec(name, link, tuple(vectors["xyz"]), tuple(vectors["axis"]),
                                      limits["min_thrust_cmd"], limits["max_thrust_cmd"],
                                      curve))
        except ThrusterError as exc:
            raise fail(str(exc).removeprefix(f"thruster '{name}': ")) from None
    return tuple(found)
