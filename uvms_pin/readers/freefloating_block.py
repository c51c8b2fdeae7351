"""freefloating_gazebo's link elements ``<buoyancy>`` and ``<fluid>``, read and converted.

freefloating_gazebo (freefloating-gazebo/freefloating_gazebo at commit 277a50f4; ``P``
is ``src/hydro_model_parser.cpp``, ``PH`` its header, ``F`` is
``src/freefloating_gazebo_fluid.cpp``, ``L`` is ``src/hydro_link.cpp``) keeps a link's
water in the URDF ``<link>`` itself, in one of two forms (P:222-246):

.. code-block:: xml

    <link name="base_link">
      <buoyancy>                                   <!-- old form: all in one -->
        <compensation>1.01</compensation>          <!-- buoyancy / weight -->
        <origin xyz="-0.55 0 0.15"/>               <!-- center of buoyancy -->
        <limit radius=".5"/>                       <!-- surface transition -->
        <damping xyz="60 100 100" rpy="20 50 50"/> <!-- quadratic unless type="linear" -->
      </buoyancy>
    </link>
    <link name="arm">
      <fluid>                                      <!-- new form -->
        <density>1</density> <origin xyz="0 0 0"/>
        <buoyancy><compensation>1</compensation><limit radius="0.1"/></buoyancy>
        <hydrodynamics><added_mass>36 numbers</added_mass>
          <damping type="linear" xyz="..." rpy="..."/></hydrodynamics>
      </fluid>
    </link>

What freefloating_gazebo does with each value:

* **Density.** ``<density>`` (default 1, PH:69-75) multiplies the compensation (P:317),
  the added mass and the damping (P:381-387): a factor on the coefficients, not the
  fluid's density, which freefloating_gazebo never uses.
* **Buoyancy.** ``9.81 m compensation density`` [N] up (P:316-317), with the link's own
  ``<inertial>`` mass (none without one, P:311-312), at the center of buoyancy
  ``<origin xyz>`` in the link frame, the link origin without one (F:152-153, 185;
  ``cob.setZero()``, include/freefloating_gazebo/hydro_link.h:26): a multiple of the
  weight, whose volume is resolved at the fluid used (:class:`WeightBuoyancy`, gravity
  fixed at 9.81). ``<compensation>0</compensation>`` gives no buoyancy (volume 0,
  whatever the collision shapes). Without ``<compensation>`` freefloating_gazebo applies
  none; here, as for a UUV block without ``<volume>``, the collision shapes' buoyancy applies
  (docs/urdf.md, "Precedence"). The world plugin applies buoyancy only when its
  ``<surface>`` is given (F:157-165) and scales it down within ``<limit radius>`` of the
  surface (L:15-27): this project's bodies are fully submerged, so the limit has no
  effect.
* **Damping.** ``<damping>`` or ``<drag>`` (P:342), ``type="linear"`` or else quadratic
  (P:344-346); ``xyz`` and ``rpy`` give the diagonal (P:348-378); the force is
  ``-l v - q |v| v`` per axis in link axes (L:37-41), with v the link-origin velocity
  relative to the current in link axes (F:173-174; Gazebo's ``WorldLinearVel`` is the
  origin's). Its linear part is applied **at the center of buoyancy** (F:185) and its
  moment part as a torque (F:189), so about the link origin the damping is
  ``D = X* diag(d)`` with ``X* = [[I, 0], [r~, I]]``, r the ``<origin>``: exactly this
  project's ``D_L`` and ``Q[i, j] |nu_j| nu_j`` law.
* **Added mass.** ``<added_mass>`` (36 numbers, row-major, P:331-340) gives
  ``-M_a a - C_A(nu) nu`` with Fossen's added Coriolis (L:44-54) in link axes: this
  project's M_A about the origin, when ``<origin>`` is 0. With another origin its force
  acts at the center of buoyancy while the acceleration is the origin's: a
  non-symmetric added mass, refused.
* **Fixed joints.** A link on a fixed joint is merged into its parent for mass and
  inertia only; its ``<buoyancy>``/``<fluid>`` is dropped (P:187-194, 287 "TODO"): so
  here, with a warning. The parent's ``<compensation>`` still takes the parent's own
  mass (P:317 ``inertial->mass``), not the merged body's (:attr:`WeightBuoyancy.link_mass`).
* **Not reproduced**, as discrete-time devices of that simulator: the Butterworth filter
  of the velocity when there is added mass (L:33-35) and the finite-difference
  acceleration (L:46).
"""

from __future__ import annotations

import warnings
import xml.etree.ElementTree as ET
from collections.abc import Collection, Mapping

import numpy as np
from numpy.typing import NDArray

from hydrodynamics.spatial import wrench_transform
from uvms_pin.errors import HydroModelWarning
from uvms_pin.readers._plugin_xml import BlockContext
from uvms_pin.readers.block_parameters import (
    SOURCE_FFG,
    BlockFluid,
    BlockLink,
    PluginBlock,
    WeightBuoyancy,
)
from uvms_pin.readers.numbers import NumberSyntaxError, parse_number_list, parse_vector

__all__ = ["FFG_GRAVITY", "FFG_ELEMENTS", "FFG_BLOCK", "ffg_damping", "read_freefloating_links"]

FloatArray = NDArray[np.float64]

FFG_GRAVITY = 9.81
"""The g [m/s^2] freefloating_gazebo multiplies the compensation with
(hydro_model_parser.cpp:317)."""

FFG_ELEMENTS = ("buoyancy", "fluid")
"""The link children freefloating_gazebo reads (hydro_model_parser.cpp:222-246)."""

FFG_BLOCK = "freefloating_gazebo <link><buoyancy>/<fluid> elements"
"""The block label these links are reported under."""

_OLD_CHILDREN = ("density", "origin", "compensation", "limit", "added_mass", "damping", "drag")
_FLUID_CHILDREN = ("density", "origin", "buoyancy", "hydrodynamics")
_BUOYANCY_CHILDREN = ("compensation", "limit")
_HYDRO_CHILDREN = ("added_mass", "damping", "drag")


def ffg_damping(diagonal: FloatArray, origin: FloatArray) -> FloatArray:
    """freefloating_gazebo's per-axis damping about the link origin: ``X* diag(d)``.

    Args:
        diagonal: ``(xyz, rpy)`` coefficients times ``<density>``, shape (6,)
            [N s/m, N m s] (linear) or [N s^2/m^2, N m s^2] (quadratic), positive.
        origin: The center of buoyancy r, link frame [m], shape (3,), where the
            force part acts (freefloating_gazebo_fluid.cpp:185).

    Returns:
        ``[[diag(d_f), 0], [r~ diag(d_f), diag(d_t)]]``, shape (6, 6): this project's
        D_L, or Q of ``Q[i, j] |nu_j| nu_j`` (the moment of ``-d_j |v_j| v_j`` at r).
    """
    return wrench_transform(np.eye(3), origin) @ np.diag(diagonal)


def _attribute_numbers(ctx: BlockContext, elem: ET.Element, name: str) -> FloatArray | None:
    text = elem.get(name)
    if text is None:
        return None
    try:
        return parse_vector(text, 3)
    except NumberSyntaxError as exc:
        raise ctx.error(f"<{elem.tag} {name}> must be 3 numbers: {exc}") from None


def _text_numbers(ctx: BlockContext, elem: ET.Element, count: int) -> FloatArray:
    """The ``count`` numbers of an element's text, in urdfdom's grammar (:mod:`numbers`)."""
    try:
        return parse_number_list(elem.text or "", count)
    except NumberSyntaxError as exc:
        raise ctx.error(f"<{elem.tag}> must be {count} number(s): {exc}") from None


def _text_number(ctx: BlockContext, elem: ET.Element, *, positive: bool = False) -> float:
    value = float(_text_numbers(ctx, elem, 1)[0])
    if positive and not value > 0.0:
        raise ctx.error(f"<{elem.tag}> must be > 0, got {value:g}")
    return value


def _check_attributes(ctx: BlockContext, elem: ET.Element, known: Collection[str]) -> None:
    extra = sorted(set(elem.attrib) - set(known))
    if extra:
        raise ctx.error(f"<{elem.tag}> has unknown attribute(s) {extra}; freefloating_gazebo "
                        f"reads {sorted(known)}")


def _damping(ctx: BlockContext, elems: list[ET.Element], density: float, origin: FloatArray,
             values: dict[str, object]) -> None:
    """``<damping>``/``<drag>`` elements into ``linear_damping``/``quadratic_damping``."""
    given: dict[str, FloatArray] = {}
    for elem in elems:
        dctx = ctx.inside(f"<{elem.tag}>")
        _check_attributes(dctx, elem, ("type", "xyz", "rpy"))
        kind = elem.get("type", "quadratic")
        if kind not in ("linear", "quadratic"):
            raise dctx.error(f"type {kind!r} must be 'linear' or 'quadratic' (freefloating_"
                             "gazebo reads anything but 'linear' as quadratic, "
                             "hydro_model_parser.cpp:344-346)")
        diagonal = given.setdefault(kind, np.full(6, np.nan))
        for part, name in ((slice(0, 3), "xyz"), (slice(3, 6), "rpy")):
            numbers = _attribute_numbers(dctx, elem, name)
            if numbers is None:
                continue
            if not np.all(np.isnan(diagonal[part])):
                raise dctx.error(f"the {kind} {name} damping is given twice")
            if np.any(numbers < 0.0):
                raise dctx.error(f"{name} {numbers.tolist()} must be >= 0 (the force is "
                                 "-d v, hydro_model_parser.cpp:348-378, "
                                 "hydro_link.cpp:37-41)")
            diagonal[part] = numbers
    for kind, diagonal in given.items():
        values[f"{kind}_damping"] = ffg_damping(np.nan_to_num(diagonal, nan=0.0) * density,
                                                origin)


def _parts(ctx: BlockContext, elem: ET.Element) -> tuple[dict[str, ET.Element | None],
                                                        list[ET.Element]]:
    """The elements of either form, by name, and the damping elements.

    Names: density, origin, compensation, limit, added_mass (None where absent).
    """
    if elem.tag == "buoyancy":
        ctx.check_children(elem, _OLD_CHILDREN)
        tags = {t: ctx.single(elem, t) for t in ("density", "origin", "compensation", "limit",
                                                 "added_mass")}
        return tags, elem.findall("damping") + elem.findall("drag")
    ctx.check_children(elem, _FLUID_CHILDREN)
    tags = {t: ctx.single(elem, t) for t in ("density", "origin")}
    buoyancy, hydro = ctx.single(elem, "buoyancy"), ctx.single(elem, "hydrodynamics")
    if buoyancy is not None:
        ctx.inside("<buoyancy>").check_children(buoyancy, _BUOYANCY_CHILDREN)
    if hydro is not None:
        ctx.inside("<hydrodynamics>").check_children(hydro, _HYDRO_CHILDREN)
    for tag, parent in (("compensation", buoyancy), ("limit", buoyancy),
                        ("added_mass", hydro)):
        tags[tag] = None if parent is None else ctx.inside(f"<{parent.tag}>").single(parent, tag)
    damping = [] if hydro is None else hydro.findall("damping") + hydro.findall("drag")
    return tags, damping


def _link(ctx: BlockContext, link: ET.Element, elem: ET.Element, mass: float) -> BlockLink:
    """One link's ``<buoyancy>`` or ``<fluid>`` as a :class:`BlockLink`."""
    name = link.get("name", "")
    tags, damping = _parts(ctx, elem)
    values: dict[str, object] = {}
    hints: dict[str, str] = {}
    density = 1.0
    if tags["density"] is not None:
        density = _text_number(ctx.inside("<density>"), tags["density"], positive=True)
        hints["density"] = (f"density {density:g}: freefloating_gazebo's factor on the "
                            "compensation, added mass and damping (hydro_model_parser.cpp:"
                            "317, 381-387), applied to them; not the fluid's density")
    origin = np.zeros(3)
    if (node := tags["origin"]) is not None:
        octx = ctx.inside("<origin>")
        _check_attributes(octx, node, ("xyz",))
        xyz = _attribute_numbers(octx, node, "xyz")
        if xyz is None:
            raise octx.error("xyz is missing (freefloating_gazebo reads it, "
                             "hydro_model_parser.cpp:227-229)")
        origin = xyz
        values["center_of_buoyancy"] = origin
    if (limit := tags["limit"]) is not None:
        _check_attributes(ctx.inside("<limit>"), limit, ("radius",))
        radius = limit.get("radius", "")
        hints["limit"] = (f"limit radius {radius}: the depth over which freefloating_gazebo "
                          "fades buoyancy out at the surface (hydro_link.cpp:15-27); no "
                          "effect on a submerged body")
    weight = None
    compensation = 0.0
    if (comp := tags["compensation"]) is not None:
        compensation = _text_number(ctx.inside("<compensation>"), comp)
        if compensation < 0.0:
            raise ctx.error(f"<compensation> must be >= 0, got {compensation:g}")
        if compensation == 0.0:  # given: no buoyancy, whatever the collision shapes
            values["volume"] = 0.0
    if compensation > 0.0:
        if not mass > 0.0:
            raise ctx.error("<compensation> needs a link with mass: freefloating_gazebo gives "
                            "a link without <inertial> no buoyancy (hydro_model_parser.cpp:"
                            "311-312, 317)")
        weight = WeightBuoyancy(compensation * density, FFG_GRAVITY,
                                f"{SOURCE_FFG} <compensation>", link_mass=mass)
        values["center_of_buoyancy"] = origin  # link origin if none (hydro_link.h:26)
    if (added := tags["added_mass"]) is not None:
        if np.any(origin != 0.0):
            raise ctx.error(f"<added_mass> with <origin xyz> {origin.tolist()}: "
                            "freefloating_gazebo applies the added-mass force at that point "
                            "but measures the acceleration at the link origin "
                            "(freefloating_gazebo_fluid.cpp:173-189), a non-symmetric added "
                            "mass; give it about the link origin in "
                            "<hydrodynamics><added_mass> instead")
        values["added_mass"] = _text_numbers(ctx.inside("<added_mass>"), added,
                                             36).reshape(6, 6) * density
        hints["velocity filter"] = ("freefloating_gazebo filters the velocity of a link with "
                                    "added mass (Butterworth, hydro_link.cpp:33-35): a "
                                    "discrete-time device, not reproduced")
    _damping(ctx, damping, density, origin, values)
    return BlockLink(name, SOURCE_FFG, ctx.where, values, weight, hints)


def read_freefloating_links(
    root: ET.Element,
    label: str,
    link_masses: Mapping[str, float],
    fixed_children: Collection[str],
) -> PluginBlock | None:
    """Read every link's freefloating_gazebo ``<buoyancy>`` or ``<fluid>``.

    Args:
        root: The ``<robot>`` element.
        label: File name, for messages.
        link_masses: Each link's own ``<inertial>`` mass [kg] (hydro_model_parser.cpp:317 uses it).
        fixed_children: Links whose parent joint is fixed: their elements are dropped,
            as freefloating_gazebo drops them (hydro_model_parser.cpp:187-194, 287).

    Returns:
        The links read, under :data:`FFG_BLOCK`, or None when no link has one.

    Raises:
        HydroModelError: naming the file, the link and the element, for an unknown
            element or attribute, a malformed value, both forms on one link, an added
            mass off the link origin, or a buoyancy that cannot be reproduced.

    Warns:
        HydroModelWarning: for the elements of a link on a fixed joint (dropped).
    """
    links = []
    for link in root.findall("link"):
        name = link.get("name", "")
        found = [e for tag in FFG_ELEMENTS for e in link.findall(tag)]
        if not found:
            continue
        ctx = BlockContext(label, f"link '{name}'")
        if len(found) > 1:
            raise ctx.error(f"{len(found)} freefloating_gazebo elements "
                            f"{['<' + e.tag + '>' for e in found]}; give one (freefloating_"
                            "gazebo applies them one over the other, "
                            "hydro_model_parser.cpp:222-246)")
        elem = found[0]
        if name in fixed_children:
            warnings.warn(f"file '{label}', link '{name}': its <{elem.tag}> is ignored, as "
                          "freefloating_gazebo ignores the water of a link on a fixed joint "
                          "(hydro_model_parser.cpp:187-194, 287); give it on the parent link",
                          HydroModelWarning, stacklevel=3)
            continue
        links.append(_link(ctx.inside(f"<{elem.tag}> (freefloating_gazebo)"), link, elem,
                           link_masses.get(name, 0.0)))
    return PluginBlock(FFG_BLOCK, tuple(links), BlockFluid()) if links else None
