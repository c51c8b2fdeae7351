"""Drag by strip theory, paper eqs. 40.3-40.8.

Every shape is cut into strips (or face patches). Each strip k has a reference
point ``r_k`` (link frame L, [m]), a direction ``e_k``, and a coefficient
``c_k = 1/2 rho C_D b_k ds_k`` [kg/m], so that its force is eq. 40.3,

    dF_k = c_k |U_perp,k| U_perp,k,       U_perp = alpha U + beta (U . e) e,

with ``U = v_flow - v_P`` the flow velocity relative to the strip point (eq. 40.4)
and ``(alpha, beta)`` selecting the component: ``(1, -1)`` normal to a cylinder's
axis ``e`` (eq. 40.8), ``(0, 1)`` along a face normal ``e`` (eqs. 40.5-40.6),
``(1, 0)`` the whole vector (sphere). The resultant about the link origin is

    F = sum_k s_k dF_k,        N = sum_k r_k x dF_k,

where the paper's print writes ``v x r`` and "1/(2D)" for what is ``r x dF`` and
``1/2 rho C_D`` (docs/hydrodynamics.md). ``s_k = 1/2`` for the paper's two-axis cuboid scheme,
whose forces are averaged over the two strip directions while the moments add
(eq. 40.7), and ``s_k = 1`` otherwise.

Vehicle (cuboid), two methods:

* ``"two_axis"`` (paper, eqs. 40.5-40.7): for each pair of opposite faces with
  normal n and in-plane axes a, c, strips along a through the face's center line
  (width = the face's extent along c) and strips along c (width = extent along a).
  The normal relative velocity is the same on both faces of a pair (the rotation
  adds ``w x (+-l_n/2 n)``, which is normal to n), so one signed ``|U|U`` covers the
  windward face wherever it is.
* ``"face_integral"``: the same pressure law integrated over each face with a
  tensor Gauss-Legendre rule, a reference for the paper's scheme.

Links (cylinders, eq. 40.8): strips along the axis over the whole length, width
``2 r``. The paper integrates from a link's joint origin over its length; here the
strips cover the cylinder wherever its URDF collision origin puts it. No drag
acts along the axis or on the end faces (strip theory).

Sphere: one point at the center, ``1/2 rho C_D pi r^2 |U| U``.

Mesh: strips along its principal axis with the projected widths of its sections
(:mod:`hydrodynamics.mesh_shape`): a cylinder-like strip of the smaller width and a
face strip of the difference along the axis that sees the wider side.

The integrand ``|U_perp| U_perp`` has kinks where ``U_perp`` changes sign, so
Gauss-Legendre converges algebraically there; the quadrature order is a parameter
and ``tests/hydro/test_drag.py`` shows the convergence against
:func:`scipy.integrate.quad`.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Literal

import numpy as np
from numpy.typing import NDArray

from hydrodynamics._checks import positive
from hydrodynamics.errors import HydrodynamicsError
from hydrodynamics.mesh_shape import MeshShape
from hydrodynamics.quadrature import gauss_legendre
from hydrodynamics.shapes import Cuboid, Cylinder, Shape, Sphere
from hydrodynamics.spatial import cross

__all__ = [
    "CuboidDragMethod",
    "CUBOID_DRAG_METHODS",
    "StripSet",
    "shape_strips",
    "strip_forces",
    "strip_resultant",
    "drag_wrench",
    "drag_wrenches",
]

FloatArray = NDArray[np.float64]
CuboidDragMethod = Literal["two_axis", "face_integral"]
CUBOID_DRAG_METHODS: tuple[str, ...] = ("two_axis", "face_integral")

# (alpha, beta) of U_perp = alpha U + beta (U . e) e
_AXIAL_STRIP = (1.0, -1.0)
_FACE_NORMAL = (0.0, 1.0)
_WHOLE_VECTOR = (1.0, 0.0)
_WIDTH_RESOLUTION = 1e-3
"""A mesh section's two widths differing by less than this fraction of the larger
one count as equal (a polygon's own width varies by ``1 - cos(pi/n)``)."""


@dataclass(frozen=True)
class StripSet:
    """Strip reference points of one or several shapes, in one link frame L.

    Attributes:
        r_L: Strip reference points [m], shape (N, 3), link frame.
        e_L: Unit strip axis or face normal, shape (N, 3), link frame.
        alpha: Weight of U in U_perp, shape (N,).
        beta: Weight of (U . e) e in U_perp, shape (N,).
        coef: ``1/2 rho C_D b ds`` [kg/m], shape (N,).
        force_scale: Factor of each strip's force in the resultant force, shape (N,).
    """

    r_L: FloatArray
    e_L: FloatArray
    alpha: FloatArray
    beta: FloatArray
    coef: FloatArray
    force_scale: FloatArray

    def __post_init__(self) -> None:
        n = self.r_L.shape[0]
        for name in ("r_L", "e_L"):
            if getattr(self, name).shape != (n, 3):
                raise HydrodynamicsError(f"StripSet.{name} must have shape ({n}, 3)")
        for name in ("alpha", "beta", "coef", "force_scale"):
            if getattr(self, name).shape != (n,):
                raise HydrodynamicsError(f"StripSet.{name} must have shape ({n},)")
        for name in ("r_L", "e_L", "alpha", "beta", "coef", "force_scale"):
            getattr(self, name).setflags(write=False)

    def __len__(self) -> int:
        return int(self.r_L.shape[0])

    @staticmethod
    def empty() -> StripSet:
        """A set with no strips (a body without drag)."""
        z = np.zeros(0)
        return StripSet(np.zeros((0, 3)), np.zeros((0, 3)), z, z.copy(), z.copy(), z.copy())

    @staticmethod
    def concatenate(sets: Sequence[StripSet]) -> StripSet:
        """Join strip sets expressed in the same link frame."""
        if not sets:
            return StripSet.empty()
        return StripSet(
            *(
                np.concatenate([getattr(s, name) for s in sets])
                for name in ("r_L", "e_L", "alpha", "beta", "coef", "force_scale")
            )
        )


def _make(
    points_S: FloatArray,
    e_S: tuple[float, float, float],
    kind: tuple[float, float],
    coef: FloatArray | float,
    force_scale: float,
    R_LS: FloatArray,
    p_LS: FloatArray,
) -> StripSet:
    points_S = np.atleast_2d(points_S)
    n = points_S.shape[0]
    e_S = np.broadcast_to(np.asarray(e_S, dtype=np.float64), (n, 3))
    return StripSet(
        r_L=points_S @ R_LS.T + p_LS,
        e_L=e_S @ R_LS.T,
        alpha=np.full(n, kind[0]),
        beta=np.full(n, kind[1]),
        coef=np.broadcast_to(np.asarray(coef, dtype=np.float64), (n,)).copy(),
        force_scale=np.full(n, float(force_scale)),
    )


def _cylinder(
    cyl: Cylinder, half_rho_cd: float, order: int, R_LS: FloatArray, p_LS: FloatArray
) -> StripSet:
    z, w = gauss_legendre(order, -0.5 * cyl.length, 0.5 * cyl.length)
    points = np.zeros((order, 3))
    points[:, 2] = z
    coef = half_rho_cd * 2.0 * cyl.radius * w
    return _make(points, (0.0, 0.0, 1.0), _AXIAL_STRIP, coef, 1.0, R_LS, p_LS)


def _cuboid(
    box: Cuboid, half_rho_cd: float, order: int, method: str, R_LS: FloatArray, p_LS: FloatArray
) -> StripSet:
    size = np.asarray(box.size)
    eye = np.eye(3)
    sets = []
    for n_axis, (a_axis, c_axis) in enumerate(((1, 2), (0, 2), (0, 1))):
        normal = eye[n_axis]
        if method == "two_axis":
            for along, across in ((a_axis, c_axis), (c_axis, a_axis)):
                s, w = gauss_legendre(order, -0.5 * size[along], 0.5 * size[along])
                points = np.outer(s, eye[along])
                coef = half_rho_cd * size[across] * w
                sets.append(_make(points, normal, _FACE_NORMAL, coef, 0.5, R_LS, p_LS))
        else:
            s, ws = gauss_legendre(order, -0.5 * size[a_axis], 0.5 * size[a_axis])
            t, wt = gauss_legendre(order, -0.5 * size[c_axis], 0.5 * size[c_axis])
            ss, tt = np.meshgrid(s, t, indexing="ij")
            points = np.outer(ss.ravel(), eye[a_axis]) + np.outer(tt.ravel(), eye[c_axis])
            coef = half_rho_cd * np.outer(ws, wt).ravel()
            sets.append(_make(points, normal, _FACE_NORMAL, coef, 1.0, R_LS, p_LS))
    return StripSet.concatenate(sets)


def _mesh(
    mesh: MeshShape, half_rho_cd: float, order: int, R_LS: FloatArray, p_LS: FloatArray
) -> StripSet:
    sec = mesh.sections(order)
    R_SP = mesh.principal_axes_S
    round_width = sec.widths.min(axis=1)
    sets = [_make(sec.centers_S, tuple(R_SP[:, 0]), _AXIAL_STRIP,
                  half_rho_cd * round_width * sec.weights, 1.0, R_LS, p_LS)]
    excess = sec.widths[:, 0] - sec.widths[:, 1]  # w_2 - w_3
    # a flow along e_3 meets the width w_2 and one along e_2 the width w_3
    for normal, extra in ((R_SP[:, 2], np.maximum(excess, 0.0)),
                          (R_SP[:, 1], np.maximum(-excess, 0.0))):
        keep = extra > _WIDTH_RESOLUTION * sec.widths.max(axis=1)
        if np.any(keep):
            sets.append(_make(sec.centers_S[keep], tuple(normal), _FACE_NORMAL,
                              half_rho_cd * extra[keep] * sec.weights[keep], 1.0, R_LS, p_LS))
    return StripSet.concatenate(sets)


def shape_strips(
    shape: Shape,
    R_LS: FloatArray,
    p_LS: FloatArray,
    *,
    rho: float,
    drag_coefficient: float,
    order: int,
    cuboid_method: str = "two_axis",
) -> StripSet:
    """Strips of one shape placed in a link frame.

    Args:
        shape: The shape, centered at its own frame S.
        R_LS: Orientation of S in the link frame L, shape (3, 3).
        p_LS: Origin of S in L [m], shape (3,).
        rho: Fluid density [kg/m^3].
        drag_coefficient: C_D (dimensionless), > 0.
        order: Gauss-Legendre points per strip direction (cylinder: along the
            axis; cuboid: along each face axis); ignored for a sphere.
        cuboid_method: ``"two_axis"`` (paper eqs. 40.5-40.7) or ``"face_integral"``.

    Returns:
        The strips in L.
    """
    half_rho_cd = 0.5 * positive("rho", rho) * positive("drag coefficient", drag_coefficient)
    R_LS = np.asarray(R_LS, dtype=np.float64)
    p_LS = np.asarray(p_LS, dtype=np.float64)
    gauss_legendre(order, 0.0, 1.0)  # validates the order
    if isinstance(shape, Cylinder):
        return _cylinder(shape, half_rho_cd, order, R_LS, p_LS)
    if isinstance(shape, Cuboid):
        if cuboid_method not in CUBOID_DRAG_METHODS:
            raise HydrodynamicsError(
                f"cuboid drag method must be one of {CUBOID_DRAG_METHODS}, got {cuboid_method!r}"
            )
        return _cuboid(shape, half_rho_cd, order, cuboid_method, R_LS, p_LS)
    if isinstance(shape, Sphere):
        area = np.pi * shape.radius**2
        return _make(np.zeros(3), (1.0, 0.0, 0.0), _WHOLE_VECTOR, half_rho_cd * area, 1.0,
                     R_LS, p_LS)
    if isinstance(shape, MeshShape):
        return _mesh(shape, half_rho_cd, order, R_LS, p_LS)
    raise HydrodynamicsError(f"no drag model for shape {shape!r}")


def strip_forces(strips: StripSet, U_L: FloatArray) -> FloatArray:
    """Force on each strip, eq. 40.3.

    Args:
        strips: The strips, link frame L.
        U_L: Flow velocity relative to each strip point, ``v_flow - v_P`` (eq.
            40.4) [m/s], shape (N, 3), link frame.

    Returns:
        ``dF_k = c_k |U_perp| U_perp`` [N], shape (N, 3), link frame.
    """
    un = np.einsum("ij,ij->i", U_L, strips.e_L)
    u_perp = strips.alpha[:, None] * U_L + (strips.beta * un)[:, None] * strips.e_L
    speed = np.sqrt(np.einsum("ij,ij->i", u_perp, u_perp))
    return (strips.coef * speed)[:, None] * u_perp


def strip_resultant(strips: StripSet, dF_L: FloatArray) -> FloatArray:
    """Resultant wrench of strip forces about the link origin, eqs. 40.5-40.8.

    Args:
        strips: The strips, link frame L.
        dF_L: Strip forces [N], shape (N, 3), link frame.

    Returns:
        Wrench ``[sum s_k dF_k; sum r_k x dF_k]`` [N, N m], shape (6,), link frame.
    """
    force = strips.force_scale @ dF_L
    moment = cross(strips.r_L, dF_L).sum(axis=0)
    return np.concatenate([force, moment])


def drag_wrench(strips: StripSet, nu_r_L: FloatArray) -> FloatArray:
    """Drag wrench on a body moving with relative twist ``nu_r_L``.

    Args:
        strips: The body's strips, link frame L.
        nu_r_L: Twist of the body relative to the current, ``[v - R^T v_c; w]``,
            at the link origin [m/s, rad/s], shape (6,), link frame.

    Returns:
        Drag wrench about the link origin [N, N m], shape (6,), link frame.
    """
    nu_r_L = np.asarray(nu_r_L, dtype=np.float64)
    owner = np.zeros(len(strips), dtype=np.intp)
    return drag_wrenches(strips, owner, nu_r_L[None, :])[0]


def drag_wrenches(
    strips: StripSet, strip_body: NDArray[np.intp], nu_r_L: FloatArray
) -> FloatArray:
    """Drag wrenches of n bodies at once, each in its own link frame.

    Args:
        strips: The strips of all bodies, each strip in its body's link frame.
        strip_body: Index of the body each strip belongs to, shape (N,).
        nu_r_L: Relative twist of each body (see :func:`drag_wrench`), shape (n, 6).

    Returns:
        Drag wrench of each body about its link origin [N, N m], shape (n, 6).
    """
    nu_r_L = np.asarray(nu_r_L, dtype=np.float64)
    out = np.zeros((nu_r_L.shape[0], 6))
    if len(strips) == 0:
        return out
    v_points = nu_r_L[strip_body, :3] + cross(nu_r_L[strip_body, 3:], strips.r_L)
    dF = strip_forces(strips, -v_points)
    # sum the strips of each body: one-hot (n, N) matrix times the (N, 6) contributions
    owner = (strip_body[None, :] == np.arange(out.shape[0])[:, None]).astype(np.float64)
    return owner @ np.concatenate([strips.force_scale[:, None] * dF, cross(strips.r_L, dF)],
                                  axis=1)
