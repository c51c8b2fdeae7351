"""The two-axis cuboid drag (paper eqs. 40.5-40.7) integrated in closed form.

The paper's two-axis scheme cuts each pair of opposite faces of a box into strips
along a line ``r(s) = c + s a``, ``s in [-h, h]`` (``a`` a face axis, ``c`` the
box center), each strip pushed along the face normal ``n`` by eq. 40.3 with the
normal component of the relative flow (eq. 40.4),

    u(s) = U(s) . n = alpha + beta s,   alpha = -(v + w x c) . n,   beta = -(w x a) . n,

for a body moving with the twist ``(v, w)`` relative to the current (at the link
origin, link frame L). The flow's normal component is AFFINE in s, so the strip
integrals of ``|u| u`` have a closed form: with ``k = 1/2 rho C_D b`` [kg/m^2]
(``b`` the face width across the strips) and the scheme's force factor
``sigma = 1/2`` (eq. 40.7: the two strip directions of a face pair average their
forces and add their moments),

    F = sigma k K0 n,        N = k (K0 c x n + K1 a x n),
    K0 = int |u| u ds,       K1 = int s |u| u ds      (s from -h to h).

:func:`signed_square_moments` evaluates K0, K1 exactly (the integrand is a
signed square, a polynomial on each side of the root of u), so this is the limit
of the Gauss-Legendre strips of :mod:`hydrodynamics.drag` as their order grows,
without the algebraic convergence those strips have at the kink. The compiled
core has the same function in C++ (``uvms_pin/native/src/laws.hpp``,
``signed_square_moments``), checked against this one through the drag term.
``tests/hydro/test_line_drag.py`` checks it against :func:`scipy.integrate.quad`
and against the strips.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from hydrodynamics.errors import HydrodynamicsError
from hydrodynamics.shapes import Cuboid
from hydrodynamics.spatial import cross

__all__ = [
    "SegmentSet",
    "cuboid_segments",
    "signed_square_moments",
    "segment_integrals",
    "segment_resultants",
    "segment_wrenches",
]

FloatArray = NDArray[np.float64]
TWO_AXIS_FORCE_SCALE = 0.5
"""Eq. 40.7: each face pair's forces are averaged over its two strip directions."""


# numba compiles this function (uvms_pin.dynamics.kernel): mutmut's trampoline cannot be
# compiled, so mutation testing skips it (docs/testing.md).
def signed_square_moments(
    alpha: float, beta: float, h: float
) -> tuple[float, float]:
    """``(K0, K1) = (int |u| u ds, int s |u| u ds)`` for ``u = alpha + beta s`` on [-h, h].

    Exact: on each side of the root of u the integrand is ``+-u^2``, and each
    piece's integrals are expanded about its midpoint, where the odd powers vanish,
    so that no large terms cancel. (One self-contained function of scalars; the
    compiled core's C++ copy in ``laws.hpp`` follows it line by line.)

    Args:
        alpha: u at the segment's center [m/s].
        beta: du/ds [1/s].
        h: Half-length of the segment [m], >= 0.

    Returns:
        ``(K0 [m^3/s^2], K1 [m^4/s^2])``.
    """

    def squares(lo: float, hi: float) -> tuple[float, float]:
        # int u^2 ds and int s u^2 ds over [lo, hi], about the midpoint m
        m = 0.5 * (lo + hi)
        d = 0.5 * (hi - lo)
        um = alpha + beta * m
        d3 = d * d * d
        i0 = 2.0 * d * um * um + (2.0 / 3.0) * beta * beta * d3
        return i0, m * i0 + (4.0 / 3.0) * um * beta * d3

    if abs(alpha) >= abs(beta) * h:  # u keeps the sign of alpha on the whole segment
        i0, i1 = squares(-h, h)
        if alpha > 0.0:
            return i0, i1
        if alpha < 0.0:
            return -i0, -i1
        return 0.0, 0.0
    root = -alpha / beta  # strictly inside (-h, h); u has the sign of beta right of it
    i0_left, i1_left = squares(-h, root)
    i0_right, i1_right = squares(root, h)
    if beta > 0.0:
        return i0_right - i0_left, i1_right - i1_left
    return i0_left - i0_right, i1_left - i1_right


@dataclass(frozen=True)
class SegmentSet:
    """Straight strip lines of the two-axis scheme, in one link frame L.

    Attributes:
        c_L: Center of each segment [m], shape (N, 3).
        a_L: Unit direction along each segment, shape (N, 3).
        n_L: Unit face normal (direction of the force), shape (N, 3).
        half_length: Half-length h [m], shape (N,).
        coef: ``k = 1/2 rho C_D b`` [kg/m^2], shape (N,).
        force_scale: Factor of each segment's force in the resultant (eq. 40.7), (N,).
    """

    c_L: FloatArray
    a_L: FloatArray
    n_L: FloatArray
    half_length: FloatArray
    coef: FloatArray
    force_scale: FloatArray

    _FIELDS = ("c_L", "a_L", "n_L", "half_length", "coef", "force_scale")

    def __post_init__(self) -> None:
        n = self.c_L.shape[0] if self.c_L.ndim == 2 else -1
        for name in ("c_L", "a_L", "n_L"):
            if getattr(self, name).shape != (n, 3):
                raise HydrodynamicsError(f"SegmentSet.{name} must have shape (N, 3)")
        for name in ("half_length", "coef", "force_scale"):
            if getattr(self, name).shape != (n,):
                raise HydrodynamicsError(f"SegmentSet.{name} must have shape ({n},)")
        for name in self._FIELDS:
            getattr(self, name).setflags(write=False)

    def __len__(self) -> int:
        return int(self.c_L.shape[0])

    @staticmethod
    def empty() -> SegmentSet:
        """A set with no segments."""
        return SegmentSet(*(np.zeros((0, 3)) for _ in range(3)),
                          *(np.zeros(0) for _ in range(3)))

    @staticmethod
    def concatenate(sets: Sequence[SegmentSet]) -> SegmentSet:
        """Join segment sets expressed in the same link frame."""
        if not sets:
            return SegmentSet.empty()
        return SegmentSet(*(np.concatenate([getattr(s, name) for s in sets])
                            for name in SegmentSet._FIELDS))


def cuboid_segments(box: Cuboid, half_rho_cd: float, R_LS: FloatArray, p_LS: FloatArray
                    ) -> SegmentSet:
    """The six strip lines of a box's two-axis scheme (eqs. 40.5-40.7), placed in L.

    For each pair of opposite faces with normal n and in-plane axes a, c: one line
    along a through the center (width = the extent along c) and one along c (width
    = the extent along a), as the strips of :func:`hydrodynamics.drag.shape_strips`.

    Args:
        box: The cuboid, centered at its frame S.
        half_rho_cd: ``1/2 rho C_D`` [kg/m^3].
        R_LS: Orientation of S in L, shape (3, 3).
        p_LS: Origin of S in L [m], shape (3,).
    """
    size = np.asarray(box.size, dtype=np.float64)
    R_LS = np.asarray(R_LS, dtype=np.float64)
    c, a, n, h, k = [], [], [], [], []
    for n_axis, (a_axis, c_axis) in enumerate(((1, 2), (0, 2), (0, 1))):
        for along, across in ((a_axis, c_axis), (c_axis, a_axis)):
            c.append(np.asarray(p_LS, dtype=np.float64))
            a.append(R_LS[:, along])
            n.append(R_LS[:, n_axis])
            h.append(0.5 * size[along])
            k.append(half_rho_cd * size[across])
    return SegmentSet(np.array(c), np.array(a), np.array(n), np.array(h), np.array(k),
                      np.full(6, TWO_AXIS_FORCE_SCALE))


def segment_integrals(
    segments: SegmentSet, segment_body: NDArray[np.intp], nu_r_L: FloatArray
) -> tuple[FloatArray, FloatArray]:
    """``(k K0, k K1)`` of every segment [N, N m] (see the module docstring).

    Args:
        segments: The segments of all bodies, each in its body's link frame.
        segment_body: Index of the body of each segment, shape (N,).
        nu_r_L: Twist of each body relative to the current, ``[v - R^T v_c; w]``
            at its link origin [m/s, rad/s], shape (n, 6).
    """
    nu_r_L = np.asarray(nu_r_L, dtype=np.float64)
    v, w = nu_r_L[segment_body, :3], nu_r_L[segment_body, 3:]
    alpha = -np.einsum("ij,ij->i", v + cross(w, segments.c_L), segments.n_L)
    beta = -np.einsum("ij,ij->i", cross(w, segments.a_L), segments.n_L)
    moments = np.array([signed_square_moments(float(x), float(y), float(z))
                        for x, y, z in zip(alpha, beta, segments.half_length)]).reshape(-1, 2)
    return segments.coef * moments[:, 0], segments.coef * moments[:, 1]


def segment_wrenches(
    segments: SegmentSet, segment_body: NDArray[np.intp], nu_r_L: FloatArray
) -> FloatArray:
    """Drag wrenches of n bodies from their segments, each about its link origin.

    Args:
        segments: The segments of all bodies, each in its body's link frame.
        segment_body: Index of the body of each segment, shape (N,).
        nu_r_L: Twist of each body relative to the current, ``[v - R^T v_c; w]``
            at its link origin [m/s, rad/s], shape (n, 6).

    Returns:
        Wrench ``[F; N]`` of each body [N, N m], shape (n, 6), link frame.
    """
    nu_r_L = np.asarray(nu_r_L, dtype=np.float64)
    if len(segments) == 0:
        return np.zeros((nu_r_L.shape[0], 6))
    K0, K1 = segment_integrals(segments, segment_body, nu_r_L)
    return segment_resultants(segments, segment_body, K0, K1, nu_r_L.shape[0])


def segment_resultants(
    segments: SegmentSet, segment_body: NDArray[np.intp], kK0: FloatArray, kK1: FloatArray,
    n_bodies: int,
) -> FloatArray:
    """Wrench ``[F; N]`` of each body (n_bodies, 6) from its segments' ``(k K0, k K1)``.

    ``F = sigma k K0 n`` and ``N = k (K0 c x n + K1 a x n)`` summed per body (see the
    module docstring), about each link origin, link frame.
    """
    out = np.zeros((n_bodies, 6))
    force = (segments.force_scale * kK0)[:, None] * segments.n_L
    moment = (kK0[:, None] * cross(segments.c_L, segments.n_L)
              + kK1[:, None] * cross(segments.a_L, segments.n_L))
    np.add.at(out, segment_body, np.concatenate([force, moment], axis=1))
    return out
