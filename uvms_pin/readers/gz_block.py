"""gz-sim's Hydrodynamics and Buoyancy systems in a URDF ``<gazebo>`` block, converted.

.. code-block:: xml

    <gazebo>
      <plugin filename="gz-sim-hydrodynamics-system"
              name="gz::sim::systems::Hydrodynamics">
        <link_name>base_link</link_name>
        <xDotU>-4.876161</xDotU> ... <xUabsU>-6.2282</xUabsU> <xU>0</xU> ...
      </plugin>
      <plugin filename="gz-sim-buoyancy-system" name="gz::sim::systems::Buoyancy">
        <uniform_fluid_density>1000</uniform_fluid_density>
      </plugin>
    </gazebo>

What gz-sim does with each value, read from gazebosim/gz-sim at commit 93bbf3ed
(``H`` is ``src/systems/hydrodynamics/Hydrodynamics.cc``, ``HU`` its
``HydrodynamicsUtils.hh``, ``B`` is ``src/systems/buoyancy/Buoyancy.cc``):

* **Names (SNAME 1950).** Force/moment axis ``x y z k m n`` then velocity
  ``U V W P Q R`` (H:303-306): ``<xU>`` is the linear coefficient of surge force in
  u (H:313-316), ``<yVabsV>`` the coefficient of ``|v| v`` (H:330-334), ``<yVV>`` of
  ``v v`` (H:320-324), ``<xDotU>`` the added mass ``X_u_dot`` (H:355-366). Missing
  names are 0.
* **Frame and point.** The twist is the link-origin velocity minus the current,
  rotated into link axes (H:529-542; ``Link::WorldLinearVelocity`` is the velocity
  of the link origin, ``include/gz/sim/Link.hh``:199-208); the wrench is turned back
  to world axes and applied at the link origin (H:628-631, ``AddWorldWrench``,
  Link.hh:348-356). SDF link frames are the URDF's link frames (x forward, z up:
  FLU), so **no frame change**: only signs.
* **Signs.** The applied wrench is ``-(-M_a nu_dot - C nu + D nu)`` (H:557-591,
  623-626) with ``D[i, j] = -L[i, j] - sum_k A[i, j, k] |nu_k| - sum_k B[i, j, k]
  nu_k`` (HU:89-113): the coefficients are Fossen's hydrodynamic derivatives
  (X_u_dot < 0 adds mass, X_u < 0 and X_u|u| < 0 dissipate). This project's
  positive matrices are ``M_A = -[X_u_dot ...]``, ``D_L = -L`` and, for the
  ``|nu_j| nu_j`` terms, ``Q[i, j] = -A[i, j, j]``.
* **Added-mass Coriolis.** gz-sim builds it from the *diagonal* of M_a only
  (HU:35-72); this project uses the full M_A (Fossen 2011 eq. 6.43), so an
  off-diagonal added mass moves differently (a warning says so).
* **Current.** ``<default_current>``, world frame (H:445-448, subtracted in world
  axes at H:532-533); gz-sim worlds are z up like this project's W.
* **Density.** ``<water_density>`` was read by old versions and never used (removed
  as dead code in gz-sim 57e28a00): it is read here as a density without effect
  (:attr:`BlockFluid.rho_has_effect` False), the model's density only when no other
  block gives one, and reported when it disagrees with one; the Buoyancy system's
  ``<uniform_fluid_density>`` (B:487-490), default 1000 kg/m^3 (B:540-546), sets
  ``rho V g`` on each link's collision volume at its center of volume (B:597-613):
  the same volume and center as this project's primitive shapes (a mesh's: gz-sim takes the
  center at the collision's pose, this project at the mesh's centroid).

Refused with a message naming the element: ``xUV``-type (non-``abs``) quadratic
terms and ``abs`` terms coupling two different velocities (``<xRabsQ>``), which
this project's law ``Q[i, j] |nu_j| nu_j`` cannot hold; ``<lookup_current_*>``
tables; ``<disable_added_mass>``/``<disable_coriolis>`` set true; graded buoyancy;
the buoyancy ``<enable>`` filter.
"""

from __future__ import annotations

import re
import warnings
import xml.etree.ElementTree as ET

import numpy as np
from numpy.typing import NDArray

from uvms_pin.errors import HydroModelWarning
from uvms_pin.readers._plugin_xml import BlockContext, plugin_label
from uvms_pin.readers.block_parameters import SOURCE_GZ, BlockFluid, BlockLink, PluginBlock

__all__ = [
    "GZ_HYDRODYNAMICS_PATTERN",
    "GZ_BUOYANCY_PATTERN",
    "GZ_DEFAULT_FLUID_DENSITY",
    "SNAME_FORCES",
    "SNAME_VELOCITIES",
    "is_gz_hydrodynamics_block",
    "is_gz_buoyancy_block",
    "gz_added_mass",
    "gz_damping",
    "read_gz_hydrodynamics_block",
    "read_gz_buoyancy_block",
]

FloatArray = NDArray[np.float64]

_SYSTEM = r"^(lib)?(gz-sim\d*|ignition-gazebo\d*)-{}-system(\.so)?$"
GZ_HYDRODYNAMICS_PATTERN = re.compile(_SYSTEM.format("hydrodynamics"))
"""Plugin filenames of gz-sim's (or Ignition Gazebo's) Hydrodynamics system."""

GZ_BUOYANCY_PATTERN = re.compile(_SYSTEM.format("buoyancy"))
"""Plugin filenames of gz-sim's Buoyancy system."""

GZ_DEFAULT_FLUID_DENSITY = 1000.0
"""The Buoyancy system's density without a density element [kg/m^3] (B:540-546)."""

SNAME_FORCES = "xyzkmn"
"""SNAME letters of the force/moment rows, linear first (H:306)."""

SNAME_VELOCITIES = "UVWPQR"
"""SNAME letters of the velocity columns, linear first (H:305)."""

_F, _V = f"[{SNAME_FORCES}]", f"[{SNAME_VELOCITIES}]"
_ADDED = re.compile(f"^({_F})Dot({_V})$")
_LINEAR = re.compile(f"^({_F})({_V})$")
_ABS = re.compile(f"^({_F})({_V})abs({_V})$")
_PRODUCT = re.compile(f"^({_F})({_V})({_V})$")
_HYDRO_OTHER = ("link_name", "default_current", "water_density", "namespace",
                "disable_coriolis", "disable_added_mass", "lookup_current_x",
                "lookup_current_y", "lookup_current_z")


def is_gz_hydrodynamics_block(plugin: ET.Element) -> bool:
    """True when a ``<plugin>`` is gz-sim's Hydrodynamics system."""
    return bool(GZ_HYDRODYNAMICS_PATTERN.match(plugin.get("filename", "").strip()))


def is_gz_buoyancy_block(plugin: ET.Element) -> bool:
    """True when a ``<plugin>`` is gz-sim's Buoyancy system."""
    return bool(GZ_BUOYANCY_PATTERN.match(plugin.get("filename", "").strip()))


def gz_added_mass(sname_added_mass: FloatArray) -> FloatArray:
    """This project's M_A from gz-sim's ``<xDotU>`` ... matrix: ``M_A = -M_a``.

    Args:
        sname_added_mass: ``M_a[i, j]`` = value of ``<{xyzkmn[i]}Dot{UVWPQR[j]}>``,
            shape (6, 6), link axes, about the link origin (SNAME sign: < 0 adds mass).

    Returns:
        M_A, positive, same frame, shape (6, 6) [kg, kg m, kg m^2].
    """
    return -np.asarray(sname_added_mass, dtype=np.float64) + 0.0  # + 0.0: no -0.0 entries


def gz_damping(linear: FloatArray, quadratic_abs: FloatArray) -> tuple[FloatArray, FloatArray]:
    """This project's ``(D_L, Q)`` from gz-sim's linear and ``|nu_j| nu_j`` coefficients.

    gz-sim applies ``sum_j (L[i, j] + A[i, j, j] |nu_j|) nu_j`` (HU:89-113 and
    H:589, 623-626); this project applies ``-(D_L nu + D_Q(|nu|) nu)`` with
    ``D_Q[i, j] = Q[i, j] |nu_j|``, so ``D_L = -L`` and ``Q[i, j] = -A[i, j, j]``.

    Args:
        linear: ``L[i, j]`` = value of ``<{xyzkmn[i]}{UVWPQR[j]}>``, shape (6, 6).
        quadratic_abs: ``A[i, j, j]`` = value of ``<{i}{j}abs{j}>``, shape (6, 6).

    Returns:
        ``(D_L, Q)``, link axes about the link origin, positive = dissipative.
    """
    return (-np.asarray(linear, dtype=np.float64) + 0.0,
            -np.asarray(quadratic_abs, dtype=np.float64) + 0.0)


def _coefficients(ctx: BlockContext, plugin: ET.Element) -> dict[str, FloatArray]:
    """The SNAME matrices the block gives (only those with at least one element)."""
    matrices: dict[str, FloatArray] = {}

    def put(kind: str, i: int, j: int, elem: ET.Element) -> None:
        matrix = matrices.setdefault(kind, np.zeros((6, 6)))
        matrix[i, j] = ctx.inside(f"<{elem.tag}>").number(elem)

    for child in plugin:
        tag = child.tag
        if not isinstance(tag, str) or tag in _HYDRO_OTHER:
            continue
        if len(plugin.findall(tag)) > 1:
            raise ctx.error(f"<{tag}> is given {len(plugin.findall(tag))} times")
        if m := _ADDED.match(tag):
            put("added", SNAME_FORCES.index(m[1]), SNAME_VELOCITIES.index(m[2]), child)
        elif m := _LINEAR.match(tag):
            put("linear", SNAME_FORCES.index(m[1]), SNAME_VELOCITIES.index(m[2]), child)
        elif m := _ABS.match(tag):
            if m[2] != m[3]:
                raise ctx.error(
                    f"<{tag}> couples |{m[3]}| with {m[2]}; only the <{m[1]}{m[2]}abs{m[2]}> "
                    "terms (Q[i, j] |nu_j| nu_j) are supported")
            put("abs", SNAME_FORCES.index(m[1]), SNAME_VELOCITIES.index(m[2]), child)
        elif _PRODUCT.match(tag):
            raise ctx.error(f"<{tag}> (a signed quadratic term, nu_j nu_k) is not supported: "
                            "it is not dissipative (gz-sim warns it may cause instabilities, "
                            "Hydrodynamics.cc:340-347); use the abs form")
        else:
            raise ctx.error(f"unknown element <{tag}>; this block reads <link_name>, the "
                            "SNAME coefficients (<xDotU>, <xU>, <xUabsU>, ...), "
                            f"{sorted(_HYDRO_OTHER[1:])}")
    return matrices


def read_gz_hydrodynamics_block(plugin: ET.Element, label: str) -> PluginBlock:
    """Read one gz-sim Hydrodynamics ``<plugin>`` block.

    Args:
        plugin: The ``<plugin>`` element (:func:`is_gz_hydrodynamics_block`).
        label: File name, for messages.

    Returns:
        The parameters of its link and its current (and legacy water density).

    Raises:
        HydroModelError: naming the file, the block and the element, for a missing
            ``<link_name>``, an unknown or unsupported element or a malformed value.
    """
    where = plugin_label(plugin)
    ctx = BlockContext(label, where)
    name_elem = ctx.single(plugin, "link_name")
    if name_elem is None:
        raise ctx.error("<link_name> is missing (gz-sim needs it, Hydrodynamics.cc:388-393)")
    link = ctx.text(name_elem)
    ctx = ctx.inside(f"<link_name>{link}</link_name>")
    for tag in ("lookup_current_x", "lookup_current_y", "lookup_current_z"):
        if plugin.find(tag) is not None:
            raise ctx.error(f"<{tag}> (a current from an environment table) is not supported: "
                            "give a constant <default_current>")
    for tag in ("disable_coriolis", "disable_added_mass"):
        if (flag := ctx.single(plugin, tag)) is not None and ctx.inside(f"<{tag}>").boolean(flag):
            raise ctx.error(f"<{tag}> true is not supported: this project always applies the "
                            "added mass in M with its Coriolis terms; remove the added-mass "
                            "coefficients instead")
    if (ns := ctx.single(plugin, "namespace")) is not None:
        ctx.inside("<namespace>").text(ns)  # a topic prefix: no physics
    matrices = _coefficients(ctx, plugin)
    values: dict[str, object] = {}
    if "added" in matrices:
        M_A = gz_added_mass(matrices["added"])
        off = M_A - np.diag(np.diag(M_A))
        if np.any(off != 0.0):
            warnings.warn(
                f"file '{label}', {ctx.where}: the added mass has off-diagonal terms; gz-sim "
                "builds its Coriolis matrix from the diagonal only (HydrodynamicsUtils.hh:"
                "35-72), this project from the full matrix (Fossen 2011 eq. 6.43)",
                HydroModelWarning, stacklevel=3)
        values["added_mass"] = M_A
    if "linear" in matrices or "abs" in matrices:
        D_L, Q = gz_damping(matrices.get("linear", np.zeros((6, 6))),
                            matrices.get("abs", np.zeros((6, 6))))
        values["linear_damping"] = D_L
        values["quadratic_damping"] = Q
    current = rho = None
    current_source = rho_source = None
    if (elem := ctx.single(plugin, "default_current")) is not None:
        current = ctx.inside("<default_current>").numbers(elem, (3,))
        current_source = f"{SOURCE_GZ} <default_current>"
    hints = {}
    if (elem := ctx.single(plugin, "water_density")) is not None:
        rho = ctx.inside("<water_density>").positive(elem)
        rho_source = f"{SOURCE_GZ} <water_density>"
        hints["water_density"] = (f"water_density {rho:g} kg/m^3 (gz-sim never uses it for a "
                                  "force: Hydrodynamics.cc at 57e28a00^:296 read it into a "
                                  "variable nothing used, 57e28a00 removed it)")
    if not values:
        raise ctx.error("the block gives no hydrodynamic coefficient")
    return PluginBlock(where, (BlockLink(link, SOURCE_GZ, where, values, hints=hints),),
                       BlockFluid(rho, rho_source, rho_has_effect=False, current_W=current,
                                  current_source=current_source))


def read_gz_buoyancy_block(plugin: ET.Element, label: str) -> PluginBlock:
    """Read one gz-sim Buoyancy ``<plugin>`` block: its uniform fluid density.

    Raises:
        HydroModelError: for ``<graded_buoyancy>`` or ``<enable>`` (not supported), an
            unknown element, or a malformed density.
    """
    where = plugin_label(plugin)
    ctx = BlockContext(label, where)
    if plugin.find("graded_buoyancy") is not None:
        raise ctx.error("<graded_buoyancy> (density layers over depth) is not supported: "
                        "this project has one uniform fluid; use <uniform_fluid_density>")
    if plugin.find("enable") is not None:
        raise ctx.error("<enable> (buoyancy for some models only) is not supported: every "
                        "link in the water gets buoyancy here")
    ctx.check_children(plugin, ("uniform_fluid_density",))
    if (elem := ctx.single(plugin, "uniform_fluid_density")) is not None:
        fluid = BlockFluid(ctx.inside("<uniform_fluid_density>").positive(elem),
                           f"{SOURCE_GZ} <uniform_fluid_density>")
    else:
        fluid = BlockFluid(GZ_DEFAULT_FLUID_DENSITY,
                           f"{SOURCE_GZ} Buoyancy default (Buoyancy.cc:540-546)")
    return PluginBlock(where, (), fluid)
