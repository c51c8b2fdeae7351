"""UUV Simulator's hydrodynamic model types ``sphere``, ``cylinder``, ``spheroid``, ``box``.

Inside a UUV Simulator ``<link>``, ``<hydrodynamic_model><type>`` picks a class of
``HydrodynamicModel.cc`` (``HM``, uuvsimulator/uuv_simulator at commit bfb40cb1,
``uuv_gazebo_plugins/uuv_gazebo_plugins/src/``). Every type derives from ``HMFossen``,
whose constructor first reads the Fossen matrices of the block (``<added_mass>``,
``<linear_damping>``, ``<quadratic_damping>``, ..., HM:223-357); the type's
constructor then **overwrites some entries** of the added mass ``Ma`` (positive, FRD)
and of the quadratic damping ``DNonLin`` (Fossen sign, negative dissipates) with its
closed forms. The scalings, offsets and the FRD -> FLU change then apply to the result
as to a ``fossen`` model (:mod:`uvms_pin.readers.uuv_block`).

The closed forms, as UUV Simulator computes them (``rho`` below is 1028 kg/m^3, see
:data:`UUV_CONSTRUCTION_DENSITY`):

* ``sphere`` (``<radius>`` r, HM:697-750): ``Ma(i, i) = 2/3 rho pi r^3`` and
  ``DNonLin(i, i) = -1/2 rho C_d pi r^2`` with ``C_d = 0.5`` (subcritical flow, "MIT
  Marine Hydrodynamics" lecture notes, HM:726-741), for i = x, y, z.
* ``cylinder`` (``<radius>`` r, ``<length>`` L, ``<axis>`` i, j or k, HM:789-925): with
  ``d = L / (2 r)``, the axial drag coefficient ``cd_circ`` = 0.91, 0.85, 0.87, 0.99 for
  d up to 1, 2, 4, 7 and the transverse ``cd_length`` = 0.63, 0.68, 0.74, 0.82, 0.98 for d
  up to 1, 2, 5, 10 and beyond (HM:826-840, after www.mech.pk.edu.pl/~m52/pdf/fm/R_09.pdf);
  along the axis ``Ma = rho pi r^2`` (HM:871, kg/m: a per-length value taken as a mass)
  and ``DNonLin = -1/2 cd_circ pi r^2 rho``; across it ``Ma = rho pi r^2 L`` and
  ``DNonLin = -1/2 cd_length r L rho`` (HM:867-868, 883-884); about the two transverse
  axes ``Ma = rho pi r^2 L^3 / 12`` (Schjolberg 1994, HM:873-877); the entry about the
  axis is not written, so the ``<added_mass>`` (Fossen) value stays there (HM:886-924).
* ``spheroid`` (``<radius>`` b, ``<length>`` a, the mass m of the link Gazebo makes,
  with the links fixed to it (> 0), HM:961-1033, marked
  "STILL IN DEVELOPMENT, DON'T USE IT" at HM:947): ``e = sqrt(1 - (b/a)^2)``,
  ``l = ln((1 + e)/(1 - e))``, ``alpha = 2 (1 - e^2)/e^3 (l/2 - e)``,
  ``beta = 1/e^2 - (1 - e^2/(2 e^3)) l``; ``Ma(x) = m alpha/(2 - alpha)``,
  ``Ma(y) = Ma(z) = m beta/(2 - beta)``, ``Ma(roll) = 0``, ``Ma(pitch) = Ma(yaw) =
  -0.2 m (b^2 - a^2)^2 (alpha - beta) / (2 (b^2 - a^2) - (b^2 + a^2)(alpha - beta))``.
* ``box`` (``<cd>``, default 1, ``<length>``, ``<width>``, ``<height>``, HM:1070-1105,
  marked in development at HM:1055): its drag ``-1/2 cd (w h, l h, w l) rho`` is written
  into the vector ``quadDampCoef`` (HM:1099-1104), which the damping never reads (it
  uses ``DNonLin``, HM:479-485): the model is its Fossen matrices, the box values have
  no effect.

Without ``<radius>``/``<length>``/``<axis>``, UUV Simulator takes them from the link's
bounding box: the smallest side as the radius, the largest as the length and its
direction as the axis (HM:710-714, 802-819, 851-861, 976-994). The box is the link's
``<box>`` (``width`` along x, ``length`` along y, ``height`` along z, HM:69-84), else
Gazebo's link bounding box (BuoyantObject.cc:46-52, flagged there as not working), which
this project cannot reproduce: without ``<box>`` the value must be given.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field

from hydrodynamics import MAX_DIMENSION
from uvms_pin.readers._plugin_xml import BlockContext

__all__ = [
    "UUV_MODEL_TYPES",
    "UUV_CONSTRUCTION_DENSITY",
    "UUV_SPHERE_DRAG_COEFFICIENT",
    "ModelTerms",
    "uuv_sphere",
    "uuv_cylinder",
    "uuv_cylinder_drag_coefficients",
    "uuv_spheroid",
    "read_model_type",
]

UUV_MODEL_TYPES = ("fossen", "sphere", "cylinder", "spheroid", "box")
"""The ``<type>`` values UUV Simulator registers (HM:211, 685, 777, 949, 1058)."""

UUV_CONSTRUCTION_DENSITY = 1028.0
"""The density [kg/m^3] the types' closed forms use: ``BuoyantObject``'s default
(BuoyantObject.cc:31), in effect while the model's constructor runs; the plugin's
``<fluid_density>`` is set only after it (UnderwaterObjectPlugin.cc:139-142), so neither it
nor this project's fluid changes these coefficients."""

UUV_SPHERE_DRAG_COEFFICIENT = 0.5
"""The sphere's C_d in subcritical flow (HM:726-729)."""

TYPE_CHILDREN = {"fossen": (), "sphere": ("radius",), "cylinder": ("radius", "length", "axis"),
                 "spheroid": ("radius", "length"), "box": ("cd", "length", "width", "height")}
"""The elements each type reads besides the Fossen ones (HM:706, 798-848, 972-986,
1081-1096)."""

_AXES = ("i", "j", "k")


@dataclass(frozen=True)
class ModelTerms:
    """The entries a model type overwrites in UUV Simulator's FRD matrices.

    Attributes:
        added_mass: ``{(row, col): Ma(row, col)}``, positive added mass, FRD, about the
            link origin [kg, kg m, kg m^2].
        quadratic: ``{i: DNonLin(i, i)}``, Fossen sign (< 0 dissipates) [kg/m, kg m^2].
        hints: Values read without effect, by name, for ``uvms info``.
        warnings: What the user should know (the home simulator flags the type, a
            density other than the block's), one message each.
    """

    added_mass: dict[tuple[int, int], float] = field(default_factory=dict)
    quadratic: dict[int, float] = field(default_factory=dict)
    hints: dict[str, str] = field(default_factory=dict)
    warnings: tuple[str, ...] = ()


def uuv_sphere(radius: float, rho: float = UUV_CONSTRUCTION_DENSITY
               ) -> tuple[dict[int, float], dict[int, float]]:
    """UUV Simulator's sphere: ``Ma(i, i)`` and ``DNonLin(i, i)``, i = x, y, z (HM:731-749).

    Args:
        radius: r [m].
        rho: Density [kg/m^3].

    Returns:
        ``({i: 2/3 rho pi r^3 [kg]}, {i: -1/2 rho C_d pi r^2 [kg/m]})``.
    """
    added = 2.0 / 3.0 * rho * math.pi * radius**3
    drag = -0.5 * rho * UUV_SPHERE_DRAG_COEFFICIENT * math.pi * radius**2
    return dict.fromkeys(range(3), added), dict.fromkeys(range(3), drag)


def uuv_cylinder_drag_coefficients(ratio: float) -> tuple[float | None, float]:
    """``(cd_circ, cd_length)`` for ``ratio = L / (2 r)`` (HM:829-840).

    ``cd_circ`` is None above 7, where UUV Simulator leaves it uninitialized.
    """
    circ = next((cd for top, cd in ((1, 0.91), (2, 0.85), (4, 0.87), (7, 0.99))
                 if ratio <= top), None)
    length = next((cd for top, cd in ((1, 0.63), (2, 0.68), (5, 0.74), (10, 0.82))
                   if ratio <= top), 0.98)
    return circ, length


def uuv_cylinder(radius: float, length: float, axis: str, rho: float = UUV_CONSTRUCTION_DENSITY
                 ) -> tuple[dict[int, float], dict[int, float]]:
    """UUV Simulator's cylinder: diagonal ``Ma`` and ``DNonLin`` entries (HM:822-924).

    Args:
        radius: r [m], > 0.
        length: L [m], > 0, with ``L / (2 r) <= 7``.
        axis: ``"i"``, ``"j"`` or ``"k"``: the cylinder's axis along x, y or z.
        rho: Density [kg/m^3].

    Returns:
        ``({index: Ma}, {index: DNonLin})``: linear indices 0-2 [kg] (the axial one
        ``rho pi r^2``, as UUV Simulator writes it), rotational 3-5 [kg m^2]; drag [kg/m].

    Raises:
        ValueError: for a ratio ``L / (2 r)`` above 7 (no axial C_d in UUV Simulator).
    """
    circ_cd, length_cd = uuv_cylinder_drag_coefficients(length / (2.0 * radius))
    if circ_cd is None:
        raise ValueError("length / (2 radius) above 7 has no axial drag coefficient")
    along = _AXES.index(axis)
    across = [i for i in range(3) if i != along]
    area = math.pi * radius**2
    added = {along: rho * area, across[0]: rho * area * length, across[1]: rho * area * length,
             3 + across[0]: rho * area * length**3 / 12.0,
             3 + across[1]: rho * area * length**3 / 12.0}
    drag = {along: -0.5 * circ_cd * area * rho,
            across[0]: -0.5 * length_cd * radius * length * rho,
            across[1]: -0.5 * length_cd * radius * length * rho}
    return added, drag


def uuv_spheroid(radius: float, length: float, mass: float) -> dict[int, float]:
    """UUV Simulator's spheroid: the diagonal of ``Ma`` (HM:998-1032).

    Args:
        radius: b [m], 0 < b < a.
        length: a [m].
        mass: The link's mass m [kg].

    Returns:
        ``{index: Ma(index, index)}`` for 0-5 [kg, kg m^2], as computed there.
    """
    ecc = math.sqrt(1.0 - (radius / length) ** 2)
    log = math.log((1.0 + ecc) / (1.0 - ecc))
    alpha = 2.0 * (1.0 - ecc**2) / ecc**3 * (0.5 * log - ecc)
    beta = 1.0 / ecc**2 - (1.0 - ecc**2 / (2.0 * ecc**3)) * log
    transverse = mass * beta / (2.0 - beta)
    minus, plus = radius**2 - length**2, radius**2 + length**2
    rotation = (-0.2 * mass * minus**2 * (alpha - beta)
                / (2.0 * minus - plus * (alpha - beta)))
    return {0: mass * alpha / (2.0 - alpha), 1: transverse, 2: transverse, 3: 0.0,
            4: rotation, 5: rotation}


def _size(ctx: BlockContext, model: ET.Element, tag: str, bbox: tuple[float, float, float] | None,
          pick: str, *, zero_ok: bool = False) -> tuple[float, str]:
    """``<tag>`` of the model, else the bounding box's smallest or largest side."""
    elem = ctx.single(model, tag)
    if elem is not None:
        value = ctx.inside(f"<{tag}>").number(elem)
        if value < 0.0 or (value == 0.0 and not zero_ok):
            raise ctx.error(f"<{tag}> must be {'>= 0' if zero_ok else '> 0'}, got {value:g}")
        if value > MAX_DIMENSION:  # its powers (r^3, L^3) would overflow
            raise ctx.error(f"<{tag}> {value:g} m exceeds the limit of {MAX_DIMENSION:g} m "
                            "(docs/robustness.md)")
        return value, f"<{tag}>"
    if bbox is None:
        raise ctx.error(f"<{tag}> is missing and the link has no <box>: UUV Simulator would "
                        "take it from Gazebo's link bounding box (HydrodynamicModel.cc:"
                        "710-714, 802-819; BuoyantObject.cc:46-52, flagged there as not "
                        f"working), which cannot be reproduced; give <{tag}>")
    value = min(bbox) if pick == "min" else max(bbox)
    if max(bbox) > MAX_DIMENSION:
        raise ctx.error(f"the <box> side {max(bbox):g} m exceeds the limit of "
                        f"{MAX_DIMENSION:g} m (docs/robustness.md)")
    return value, f"the {'smallest' if pick == 'min' else 'largest'} side of <box>"


def _cylinder(ctx: BlockContext, model: ET.Element, bbox: tuple[float, float, float] | None
              ) -> tuple[tuple[dict[int, float], dict[int, float]], str]:
    radius, r_from = _size(ctx, model, "radius", bbox, "min")
    length, l_from = _size(ctx, model, "length", bbox, "max")
    if (elem := ctx.single(model, "axis")) is not None:
        axis, a_from = ctx.text(elem), "<axis>"
        if axis not in _AXES:
            raise ctx.error(f"<axis> must be i, j or k, got {axis!r} (UUV Simulator asserts "
                            "it, HydrodynamicModel.cc:845-847)")
    elif bbox is None:
        raise ctx.error("<axis> is missing and the link has no <box>: UUV Simulator would take "
                        "the direction of the longest side of Gazebo's link bounding box "
                        "(HydrodynamicModel.cc:851-861), which cannot be reproduced; give "
                        "<axis> (i, j or k)")
    else:
        axis, a_from = _AXES[list(bbox).index(max(bbox))], "the longest side of <box>"
    try:
        terms = uuv_cylinder(radius, length, axis)
    except ValueError:
        raise ctx.error(f"length / (2 radius) = {length / (2 * radius):g} is above 7, where "
                        "UUV Simulator leaves the axial drag coefficient uninitialized "
                        "(HydrodynamicModel.cc:829-832); use <type>fossen</type> with the "
                        "coefficients") from None
    return terms, (f"radius {radius:g} m ({r_from}), length {length:g} m ({l_from}), axis "
                   f"{axis} ({a_from})")


def read_model_type(
    ctx: BlockContext,
    model: ET.Element,
    kind: str,
    *,
    bbox: tuple[float, float, float] | None,
    mass: float,
    block_rho: float,
) -> ModelTerms:
    """The entries a ``<hydrodynamic_model>`` of type ``kind`` overwrites (module doc).

    Args:
        ctx: Where the model is, for messages.
        model: The ``<hydrodynamic_model>`` element (children already checked).
        kind: One of :data:`UUV_MODEL_TYPES`.
        bbox: The link's ``<box>`` as ``(x, y, z)`` side lengths [m], or None.
        mass: The rigid mass [kg] of the link Gazebo makes, with the links fixed to
            it (the spheroid's formulas use ``GetInertial()->Mass()``), > 0 for a
            spheroid.
        block_rho: The block's ``<fluid_density>`` [kg/m^3], for a warning when it is
            not the density the closed forms use.

    Raises:
        HydroModelError: for a missing size without ``<box>``, a bad ``<axis>``, a
            cylinder whose ``L / (2 r)`` exceeds 7, a spheroid with ``radius >= length``
            or whose formulas give a negative added mass, a box without its sizes.
    """
    rho = UUV_CONSTRUCTION_DENSITY
    density = () if block_rho == rho else (
        f"the {kind} model's coefficients use {rho:g} kg/m^3, not the block's "
        f"<fluid_density> {block_rho:g}: UUV Simulator builds the model before it sets the "
        "density (UnderwaterObjectPlugin.cc:139-142; BuoyantObject.cc:31), and so does this "
        "reader",)
    if kind == "fossen":
        return ModelTerms()
    if kind == "sphere":
        radius, source = _size(ctx, model, "radius", bbox, "min", zero_ok=True)
        added, drag = uuv_sphere(radius)
        return ModelTerms({(i, i): v for i, v in added.items()}, drag,
                          warnings=density + (() if source == "<radius>" else (
                              f"the sphere's radius {radius:g} m is {source} "
                              "(HydrodynamicModel.cc:710-714): a diameter, taken as the "
                              "radius as UUV Simulator takes it",)))
    if kind == "cylinder":
        (added, drag), how = _cylinder(ctx, model, bbox)
        axial = ("the cylinder model gives an axial added mass rho pi r^2 (Hydrodynamic"
                 "Model.cc:871), a per-length value [kg/m] taken as a mass: reproduced as "
                 "UUV Simulator computes it",)
        boxed = () if "<box>" not in how else (
            f"the cylinder's {how}, as UUV Simulator takes them (HydrodynamicModel.cc:"
            "802-819, 851-861)",)
        return ModelTerms({(i, i): v for i, v in added.items()}, drag,
                          warnings=density + axial + boxed)
    flagged = (f"UUV Simulator marks its {kind} model 'STILL IN DEVELOPMENT, DON'T USE IT' "
               f"(HydrodynamicModel.cc:{947 if kind == 'spheroid' else 1055}) and prints an "
               "error when it builds it; read here as it computes it")
    if kind == "spheroid":
        radius, _ = _size(ctx, model, "radius", bbox, "min")
        length, _ = _size(ctx, model, "length", bbox, "max")
        if not radius < length:
            raise ctx.error(f"the spheroid's radius {radius:g} m must be below its length "
                            f"{length:g} m (its eccentricity, HydrodynamicModel.cc:999-1000)")
        if not mass > 0.0:
            raise ctx.error(f"the spheroid model needs the body's mass (its formulas "
                            f"multiply it, HydrodynamicModel.cc:998-1032), got {mass:g} kg: "
                            "give the link (or the links fixed to it) an <inertial> mass")
        added = uuv_spheroid(radius, length, mass)
        bad = {i: v for i, v in added.items() if not (math.isfinite(v) and v >= 0.0)}
        if bad:
            i, v = next(iter(bad.items()))
            raise ctx.error(f"UUV Simulator's spheroid formulas (HydrodynamicModel.cc:998-"
                            f"1032), which it marks in development, give Ma({i}, {i}) = {v:.6g} "
                            f"for radius {radius:g} m, length {length:g} m, mass {mass:g} kg: "
                            "not a positive added mass; use <type>fossen</type> with "
                            "<added_mass>")
        return ModelTerms({(i, i): v for i, v in added.items()}, warnings=(flagged,))
    sizes = []
    for tag in ("length", "width", "height"):
        elem = ctx.single(model, tag)
        if elem is None:
            raise ctx.error(f"<{tag}> of the box is missing (UUV Simulator asserts it, "
                            "HydrodynamicModel.cc:1090-1092)")
        sizes.append(f"{tag} {ctx.inside(f'<{tag}>').positive(elem):g} m")
    cd = ctx.single(model, "cd")
    cd_text = "cd 1 (default)" if cd is None else f"cd {ctx.inside('<cd>').positive(cd):g}"
    hint = (f"box model {', '.join(sizes)}, {cd_text}: its drag goes into a vector UUV "
            "Simulator never applies (HydrodynamicModel.cc:1099-1104; the damping uses "
            "DNonLin, 479-485)")
    return ModelTerms(hints={"box model": hint}, warnings=(flagged,))
