"""UUV Simulator's underwater-object plugin block, read and converted exactly.

A URDF written for UUV Simulator carries its hydrodynamic model in

.. code-block:: xml

    <gazebo>
      <plugin name="uuv_plugin" filename="libuuv_underwater_object_ros_plugin.so">
        <fluid_density>1028.0</fluid_density>
        <link name="base_link">
          <volume>1.8</volume> <center_of_buoyancy>0 0 0.3</center_of_buoyancy>
          <hydrodynamic_model><type>fossen</type> <added_mass>36 numbers</added_mass>
            <linear_damping>6 or 36</linear_damping>
            <quadratic_damping>6 or 36</quadratic_damping>
          </hydrodynamic_model>
        </link>
      </plugin>
    </gazebo>

What the plugin does with each value, read from uuvsimulator/uuv_simulator at
commit bfb40cb1 (files under ``uuv_gazebo_plugins/uuv_gazebo_plugins/src/``;
``HM`` is ``HydrodynamicModel.cc``, ``BO`` is ``BuoyantObject.cc``, ``UOP`` is
``UnderwaterObjectPlugin.cc``):

* **Frame and point.** The relative twist is the link-origin velocity in link axes
  (``link->RelativeLinearVel()``, ``RelativeAngularVel()``, HM:369-370) minus the
  flow, turned from Gazebo's x-forward/z-up link frame (FLU) into FRD by
  ``ToNED``, which negates y and z (HM:128-134, 389-391); the wrench is turned back
  with ``FromNED`` and applied in link axes (HM:422-429). So every matrix of the
  block is in **FRD link axes about the link origin**; with
  ``T = diag(1, -1, -1, 1, -1, -1)`` (:data:`T_FLU_FRD`) it is ``T X T`` in this
  project's link frame (FLU).
* **Added mass.** The force is ``-M_a nu_dot`` (HM:409) with
  ``M_a = scaling_added_mass (added_mass + offset_added_mass I)`` (HM:490-494): the
  block's matrix is the *positive* M_A, row-major (HM:333), linear first.
* **Damping.** ``D = -(D_lin + o_l I) - u (D_fwd + o_f I) - diag((D_quad,ii + o_q)
  |nu_i|)``, times ``scaling_damping`` (HM:472-486), and the force is ``-D nu``
  (HM:406). The block's coefficients are Fossen's hydrodynamic derivatives
  (X_u < 0 dissipates), so this project's positive matrices are their negatives.
  Only the **diagonal** of a 36-number ``<quadratic_damping>`` is used
  (HM:479-485), although all 36 are read (HM:337-338): so here too, and the
  off-diagonal entries are reported (a warning naming the largest, and ``uvms info``).
* **Model types.** ``<type>`` ``sphere``, ``cylinder``, ``spheroid`` and ``box`` are
  ``fossen`` models whose constructors overwrite entries with closed forms
  (:mod:`uvms_pin.readers.uuv_models`).
* **Volume and buoyancy.** Buoyancy ``rho V g`` acts up at ``<center_of_buoyancy>``
  given in the Gazebo link frame (``AddForceAtRelativePosition``, BO:186: no FRD
  conversion) with ``V = max(0, scaling_volume (volume + offset_volume))``
  (BO:224-227); ``<neutrally_buoyant>`` sets ``V = m / rho`` (BO:66-79) and the force
  to ``m g`` (BO:113-118).
* **Fluid.** ``<fluid_density>`` of the plugin, default 1028 kg/m^3 (UOP:81-84).
* **Not read from the SDF by UUV Simulator:** the ``scaling_*``/``offset_*`` factors
  are set only through ROS services (``UnderwaterObjectROSPlugin.cc``:509-776,
  defaults 1 and 0 at HM:253-305); given in the block they are applied here exactly
  as those formulas apply them.

UUV Simulator applies the hydrodynamic force with Gazebo's ``AddRelativeForce``
(HM:428), which ODE applies at the link's center of mass (gazebo-classic
``gazebo/physics/ode/ODELink.cc``: ``dBodyAddRelForce``); the coefficients are read
here as about the link origin, where the velocity is measured. The two agree when
the center of mass is at the origin (as for the RexROV); otherwise
:func:`uvms_pin.readers.read_hydro_parameters` warns.
"""

from __future__ import annotations

import re
import warnings
import xml.etree.ElementTree as ET
from collections.abc import Mapping

import numpy as np
from numpy.typing import NDArray

from uvms_pin.errors import HydroModelWarning
from uvms_pin.readers._plugin_xml import BlockContext, plugin_label
from uvms_pin.readers.block_parameters import (
    SOURCE_UUV,
    BlockFluid,
    BlockLink,
    PluginBlock,
    WeightBuoyancy,
)
from uvms_pin.readers.uuv_models import TYPE_CHILDREN, UUV_MODEL_TYPES, read_model_type

__all__ = [
    "UUV_FILENAME_PATTERN",
    "UUV_ACTUATOR_PLUGINS",
    "UUV_DEFAULT_FLUID_DENSITY",
    "T_FLU_FRD",
    "is_uuv_block",
    "is_uuv_actuator_plugin",
    "read_uuv_block",
    "uuv_added_mass",
    "uuv_damping",
    "uuv_volume",
]

FloatArray = NDArray[np.float64]

UUV_FILENAME_PATTERN = re.compile(r"^(lib)?uuv_underwater_object(_ros)?_plugin(\.so)?$")
"""Plugin filenames of UUV Simulator's underwater-object plugin (ROS or not)."""

UUV_ACTUATOR_PLUGINS = ("libuuv_fin_ros_plugin.so", "libuuv_fin_plugin.so",
                        "libuuv_thruster_ros_plugin.so", "libuuv_thruster_plugin.so")
"""UUV Simulator's fin and thruster plugins: actuators, read with the vehicle's thrusters
and fins, not here. A fin's ``<liftdrag><fluid_density>`` is its lift and drag model's
(``LiftDragModel.cc``:175-184), not the vehicle's fluid, so it takes no part in the file's density
(:func:`is_uuv_actuator_plugin`)."""

UUV_DEFAULT_FLUID_DENSITY = 1028.0
"""UUV Simulator's fluid density without ``<fluid_density>`` [kg/m^3] (UOP:81)."""

T_FLU_FRD = np.diag([1.0, -1.0, -1.0, 1.0, -1.0, -1.0])
"""Twist/wrench map between FLU and FRD link axes (its own inverse), linear first."""

_PLUGIN_CHILDREN = ("fluid_density", "link", "flow_velocity_topic", "use_global_current",
                    "debug")
_LINK_CHILDREN = ("volume", "center_of_buoyancy", "neutrally_buoyant", "box", "cylinder",
                  "sphere", "hydrodynamic_model", "metacentric_width", "metacentric_length",
                  "submerged_height")
_SURFACE = ("metacentric_width", "metacentric_length", "submerged_height")
_SCALARS = ("scaling_added_mass", "offset_added_mass", "scaling_damping",
            "offset_linear_damping", "offset_lin_forward_speed_damping",
            "offset_nonlin_damping", "scaling_volume", "offset_volume")
_MODEL_CHILDREN = ("type", "added_mass", "linear_damping", "quadratic_damping",
                   "linear_damping_forward_speed", *_SCALARS)
_HINTS = {"box": ("width", "length", "height"), "cylinder": ("radius", "length"),
          "sphere": ("radius",)}


def is_uuv_block(plugin: ET.Element) -> bool:
    """True when a ``<plugin>`` is UUV Simulator's underwater-object plugin."""
    return bool(UUV_FILENAME_PATTERN.match(plugin.get("filename", "").strip()))


def is_uuv_actuator_plugin(plugin: ET.Element) -> bool:
    """True for a UUV fin or thruster plugin (:data:`UUV_ACTUATOR_PLUGINS`).

    The filename is compared with and without Gazebo's ``lib`` prefix and ``.so``
    suffix (``uuv_fin_ros_plugin`` names the same library).
    """
    name = plugin.get("filename", "").strip()
    bare = {n.removeprefix("lib").removesuffix(".so") for n in UUV_ACTUATOR_PLUGINS}
    return name.removeprefix("lib").removesuffix(".so") in bare


def uuv_added_mass(
    added_mass_frd: FloatArray, *, scaling: float = 1.0, offset: float = 0.0
) -> FloatArray:
    """This project's added mass from a UUV Simulator ``<added_mass>``.

    ``M_A = T s (M_a + o I) T`` with T = :data:`T_FLU_FRD` (HM:409, 490-494).

    Args:
        added_mass_frd: The block's 6x6 matrix, FRD link axes, about the link origin,
            linear first [kg, kg m, kg m^2] (positive M_A).
        scaling: ``scaling_added_mass`` (dimensionless).
        offset: ``offset_added_mass``, added on the diagonal [kg, kg m^2].

    Returns:
        M_A in FLU link axes about the link origin, shape (6, 6).
    """
    Ma = np.asarray(added_mass_frd, dtype=np.float64)
    return T_FLU_FRD @ (scaling * (Ma + offset * np.eye(6))) @ T_FLU_FRD


def uuv_damping(
    linear_frd: FloatArray,
    quadratic_diagonal: FloatArray,
    forward_speed_frd: FloatArray,
    *,
    scaling: float = 1.0,
    offset_linear: float = 0.0,
    offset_forward_speed: float = 0.0,
    offset_quadratic: float = 0.0,
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """This project's damping matrices from UUV Simulator's Fossen-model coefficients.

    UUV Simulator applies ``-D nu`` with (HM:406, 472-486)
    ``D = -s [(D_lin + o_l I) + u (D_fwd + o_f I) + diag((q_i + o_q) |nu_i|)]``
    in FRD. This project applies ``-(D_L nu + u D_LFS nu + D_Q(|nu|) nu)`` with
    ``D_Q[i, j] = Q[i, j] |nu_j|`` in FLU, hence
    ``D_L = -s T (D_lin + o_l I) T``, ``D_LFS = -s T (D_fwd + o_f I) T`` (u is the
    same in both frames) and ``Q = -s diag(q + o_q)`` (a diagonal is unchanged by T).

    Args:
        linear_frd: ``<linear_damping>`` as a 6x6 matrix (Fossen sign: X_u < 0),
            FRD [kg/s, kg m/s, kg m^2/s].
        quadratic_diagonal: Diagonal of ``<quadratic_damping>`` (Fossen sign),
            shape (6,) [kg/m, kg, kg m^2].
        forward_speed_frd: ``<linear_damping_forward_speed>`` as a 6x6 matrix
            (Fossen sign), FRD [kg/m, kg, kg m].
        scaling: ``scaling_damping``.
        offset_linear: ``offset_linear_damping`` (added on the diagonal).
        offset_forward_speed: ``offset_lin_forward_speed_damping``.
        offset_quadratic: ``offset_nonlin_damping``.

    Returns:
        ``(D_L, Q, D_LFS)``, each (6, 6), FLU link axes, about the link origin,
        positive = dissipative.
    """
    eye = np.eye(6)
    T = T_FLU_FRD
    D_L = -scaling * (T @ (np.asarray(linear_frd, dtype=np.float64) + offset_linear * eye) @ T)
    D_LFS = -scaling * (T @ (np.asarray(forward_speed_frd, dtype=np.float64)
                             + offset_forward_speed * eye) @ T)
    Q = -scaling * np.diag(np.asarray(quadratic_diagonal, dtype=np.float64) + offset_quadratic)
    return D_L, Q, D_LFS


def uuv_volume(volume: float, *, scaling: float = 1.0, offset: float = 0.0) -> float:
    """UUV Simulator's buoyant volume ``max(0, s (V + o))`` [m^3] (BO:224-227)."""
    return max(0.0, scaling * (volume + offset))


def _matrix(ctx: BlockContext, elem: ET.Element, diagonal_ok: bool) -> FloatArray:
    values = ctx.inside(f"<{elem.tag}>").numbers(elem, (6, 36) if diagonal_ok else (36,))
    return np.diag(values) if values.size == 6 else values.reshape(6, 6)


def _quadratic_diagonal(quad: FloatArray, hints: dict[str, str]) -> list[str]:
    """Warn about (and record) the off-diagonal entries UUV Simulator reads and drops."""
    off = quad - np.diag(np.diag(quad))
    if not np.any(off != 0.0):
        return []
    i, j = np.unravel_index(int(np.argmax(np.abs(off))), off.shape)
    count = int(np.count_nonzero(off))
    hints["quadratic_damping off-diagonal"] = (
        f"{count} off-diagonal <quadratic_damping> entries (largest row {i}, column {j}: "
        f"{quad[i, j]:g}; UUV Simulator reads them and applies the diagonal only, "
        "HydrodynamicModel.cc:337-338, 479-485)")
    return [f"<quadratic_damping> has {count} non-zero off-diagonal entries (the largest, row "
            f"{i}, column {j}: {quad[i, j]:g}) that UUV Simulator reads and never applies (it "
            "uses the diagonal only, HydrodynamicModel.cc:479-485): only the diagonal is used, "
            "as there; to apply the full matrix, give all of the link's parameters in its "
            "<hydrodynamics> instead, with <quadratic_damping value=\"36 numbers\"/> (FLU, "
            "positive = dissipative, law Q[i, j] |nu_j| nu_j; docs/urdf.md)"]


def _scalars(ctx: BlockContext, model: ET.Element) -> dict[str, float]:
    scalars = {}
    for tag in _SCALARS:
        elem = ctx.single(model, tag)
        if elem is not None:
            scalars[tag] = ctx.inside(f"<{tag}>").number(elem)
    for tag in ("scaling_added_mass", "scaling_damping", "scaling_volume"):
        if scalars.get(tag, 1.0) < 0.0:  # UUV's SetParam refuses negative scalings
            raise ctx.error(f"<{tag}> must be >= 0, got {scalars[tag]:g}")
    return scalars


def _model(
    ctx: BlockContext, model: ET.Element, values: dict[str, object], *,
    bbox: tuple[float, float, float] | None, mass: float, block_rho: float,
) -> tuple[dict[str, str], list[str]]:
    """Read ``<hydrodynamic_model>`` into ``values`` (converted); its hints and warnings."""
    kind_elem = ctx.single(model, "type")
    if kind_elem is None:
        raise ctx.error("<type> is missing (UUV Simulator refuses a model without one, "
                        "HM:167-171)")
    kind = ctx.text(kind_elem)
    if kind not in UUV_MODEL_TYPES:
        raise ctx.error(f"<type> {kind!r} is not one of UUV Simulator's models "
                        f"{list(UUV_MODEL_TYPES)} (its factory refuses it, Hydrodynamic"
                        "Model.cc:175-180)")
    ctx.check_children(model, _MODEL_CHILDREN + TYPE_CHILDREN[kind])
    scalars = _scalars(ctx, model)
    terms = read_model_type(ctx.inside(f"<type>{kind}</type>"), model, kind, bbox=bbox,
                            mass=mass, block_rho=block_rho)
    hints, notes = dict(terms.hints), list(terms.warnings)
    added = ctx.single(model, "added_mass")
    if added is not None or terms.added_mass:
        Ma = np.zeros((6, 6)) if added is None else _matrix(ctx, added, diagonal_ok=False)
        for (i, j), value in terms.added_mass.items():
            Ma[i, j] = value
        M_A = uuv_added_mass(Ma, scaling=scalars.get("scaling_added_mass", 1.0),
                             offset=scalars.get("offset_added_mass", 0.0))
        asym = float(np.max(np.abs(M_A - M_A.T)))
        if asym > 1e-9 * max(float(np.max(np.abs(M_A))), 1e-300):
            notes.append(f"<added_mass>: not symmetric (largest |M - M^T| entry {asym:.3g}); "
                         "its symmetric part (M + M^T)/2 is used, the only part that enters "
                         "the kinetic energy")
            M_A = 0.5 * (M_A + M_A.T)
        values["added_mass"] = M_A
    damping = {tag: ctx.single(model, tag) for tag in
               ("linear_damping", "quadratic_damping", "linear_damping_forward_speed")}
    if any(elem is not None for elem in damping.values()) or terms.quadratic:
        zeros = np.zeros((6, 6))
        lin = damping["linear_damping"]
        fwd = damping["linear_damping_forward_speed"]
        quad_elem = damping["quadratic_damping"]
        quad = zeros.copy() if quad_elem is None else _matrix(ctx, quad_elem, diagonal_ok=True)
        for i, value in terms.quadratic.items():
            quad[i, i] = value
        notes += _quadratic_diagonal(quad, hints)
        D_L, Q, D_LFS = uuv_damping(
            zeros if lin is None else _matrix(ctx, lin, diagonal_ok=True),
            np.diag(quad),
            zeros if fwd is None else _matrix(ctx, fwd, diagonal_ok=True),
            scaling=scalars.get("scaling_damping", 1.0),
            offset_linear=scalars.get("offset_linear_damping", 0.0),
            offset_forward_speed=scalars.get("offset_lin_forward_speed_damping", 0.0),
            offset_quadratic=scalars.get("offset_nonlin_damping", 0.0),
        )
        values["linear_damping"] = D_L
        values["quadratic_damping"] = Q
        values["linear_damping_forward_speed"] = D_LFS
    values["_volume_scaling"] = (scalars.get("scaling_volume", 1.0),
                                 scalars.get("offset_volume", 0.0))
    return hints, notes


def _bounding_box(ctx: BlockContext, elem: ET.Element, hints: dict[str, str]
                  ) -> tuple[float, float, float] | None:
    """The link's ``<box>`` as (x, y, z) sides [m] (HM:69-84), and the link hints."""
    bbox = None
    for tag, dims in _HINTS.items():
        if (hint := ctx.single(elem, tag)) is None:
            continue
        hctx = ctx.inside(f"<{tag}>")
        hctx.check_children(hint, dims)
        sizes = {}
        for dim in dims:
            part = hctx.single(hint, dim)
            if part is None:
                raise hctx.error(f"<{dim}> is missing")
            sizes[dim] = hctx.inside(f"<{dim}>").positive(part)
        text = ", ".join(f"{dim} {size:g}" for dim, size in sizes.items())
        if tag == "box":  # width along x, length along y, height along z (HM:78-80)
            bbox = (sizes["width"], sizes["length"], sizes["height"])
            hints[tag] = (f"box {text} m (UUV Simulator: the bounding box for the free "
                          "surface, HydrodynamicModel.cc:69-84, and the sizes a sphere/"
                          "cylinder/spheroid "
                          "model lacks; no effect on a submerged body otherwise)")
        else:
            hints[tag] = (f"{tag} {text} m (UUV Simulator does not read it; only <box> is, "
                          "HydrodynamicModel.cc:69-84)")
    return bbox


def _link(ctx: BlockContext, elem: ET.Element, plugin: str, mass: float, block_rho: float
          ) -> tuple[BlockLink, list[str]]:
    name = elem.get("name")
    if not name:
        raise ctx.error("a <link> has no name attribute")
    ctx = ctx.inside(f"<link name='{name}'>")
    ctx.check_children(elem, _LINK_CHILDREN)
    surface = [tag for tag in _SURFACE if elem.find(tag) is not None]
    if surface:
        raise ctx.error(f"{['<' + t + '>' for t in surface]} describe a surface vessel "
                        "(HydrodynamicModel.cc:38-51), which is not supported: this project "
                        "models fully submerged bodies")
    values: dict[str, object] = {}
    hints: dict[str, str] = {}
    notes: list[str] = []
    neutral = False
    if (flag := ctx.single(elem, "neutrally_buoyant")) is not None:
        neutral = ctx.inside("<neutrally_buoyant>").boolean(flag)
    if (cob := ctx.single(elem, "center_of_buoyancy")) is not None:
        values["center_of_buoyancy"] = ctx.inside("<center_of_buoyancy>").numbers(cob, (3,))
    bbox = _bounding_box(ctx, elem, hints)
    model = ctx.single(elem, "hydrodynamic_model")
    if model is not None:
        model_hints, notes = _model(ctx.inside("<hydrodynamic_model>"), model, values,
                                    bbox=bbox, mass=mass, block_rho=block_rho)
        hints.update(model_hints)
    scaling, offset = values.pop("_volume_scaling", (1.0, 0.0))  # type: ignore[misc]
    if (volume := ctx.single(elem, "volume")) is not None:
        raw = ctx.inside("<volume>").number(volume)
        if not neutral:
            V = uuv_volume(raw, scaling=scaling, offset=offset)
            if V <= 0.0:
                raise ctx.error(f"<volume> {raw:g} gives a buoyant volume of {V:g} m^3 "
                                "(scaling/offset applied); it must be > 0")
            values["volume"] = V
        else:
            hints["volume"] = (f"volume {raw:g} m^3 replaced by mass / rho "
                               "(<neutrally_buoyant>, BuoyantObject.cc:66-79)")
    if not values and not neutral and not hints:
        raise ctx.error("the <link> gives no hydrodynamic parameter")
    weight = WeightBuoyancy() if neutral else None
    return BlockLink(name, SOURCE_UUV, plugin, values, weight, hints), notes


def read_uuv_block(
    plugin: ET.Element, label: str, link_masses: Mapping[str, float] | None = None
) -> PluginBlock:
    """Read one UUV Simulator underwater-object ``<plugin>`` block.

    Args:
        plugin: The ``<plugin>`` element (:func:`is_uuv_block`).
        label: File name, for messages.
        link_masses: Rigid mass [kg] of the link Gazebo makes of each link of the
            file, with the links fixed to it (the spheroid model's formulas use
            ``GetInertial()->Mass()`` of that merged link; a link not named weighs 0).

    Returns:
        Its per-link parameters and its fluid density, converted.

    Raises:
        HydroModelError: naming the file, the block, the link and the element, for an
            unknown element, a malformed value, a model type whose parameters cannot be
            had (:func:`uvms_pin.readers.uuv_models.read_model_type`) or a surface vessel.

    Warns:
        HydroModelWarning: once per message, naming the links, for what UUV Simulator
            reads and does not apply (off-diagonal quadratic damping), a model type it
            flags as in development, an asymmetric added mass symmetrized.
    """
    where = plugin_label(plugin)
    ctx = BlockContext(label, where)
    ctx.check_children(plugin, _PLUGIN_CHILDREN)
    if (density := ctx.single(plugin, "fluid_density")) is not None:
        rho = ctx.inside("<fluid_density>").positive(density)
        fluid = BlockFluid(rho, f"{SOURCE_UUV} <fluid_density>")
    else:
        fluid = BlockFluid(UUV_DEFAULT_FLUID_DENSITY,
                           f"{SOURCE_UUV} default (UnderwaterObjectPlugin.cc:81)")
    masses = link_masses or {}
    links, notes = [], {}
    for elem in plugin.findall("link"):
        entry, link_notes = _link(ctx, elem, where, masses.get(elem.get("name") or "", 0.0),
                                  float(fluid.rho))  # type: ignore[arg-type]
        links.append(entry)
        for note in link_notes:
            notes.setdefault(note, []).append(entry.link)
    names = [b.link for b in links]
    twice = sorted({n for n in names if names.count(n) > 1})
    if twice:
        raise ctx.error(f"links {twice} are given more than once")
    for note, named in notes.items():
        warnings.warn(f"file '{label}', {where}, link(s) {named}: {note}", HydroModelWarning,
                      stacklevel=3)
    return PluginBlock(where, tuple(links), fluid)
