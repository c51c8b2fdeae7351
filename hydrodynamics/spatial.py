"""Spatial-vector algebra with the linear-first convention.

A twist is ``nu = [v; omega]`` and a wrench ``F = [f; tau]`` (docs/conventions.md), both
expressed in one frame and taken about that frame's origin. All functions accept
stacks: leading dimensions broadcast.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = [
    "cross",
    "skew",
    "motion_cross",
    "force_cross",
    "twist_transform",
    "wrench_transform",
    "transform_inertia_to",
]

FloatArray = NDArray[np.float64]


def cross(a: ArrayLike, b: ArrayLike) -> FloatArray:
    """Cross product of 3-vectors over the last axis (broadcasting).

    Same result as :func:`numpy.cross`, without its per-call axis handling, which
    dominates for the small stacks used here.

    Args:
        a: Vector(s), shape (..., 3).
        b: Vector(s), shape (..., 3).

    Returns:
        ``a x b``, shape (..., 3).
    """
    a = np.asarray(a, dtype=np.float64)
    b = np.asarray(b, dtype=np.float64)
    a0, a1, a2 = a[..., 0], a[..., 1], a[..., 2]
    b0, b1, b2 = b[..., 0], b[..., 1], b[..., 2]
    out = np.empty(np.broadcast_shapes(a.shape, b.shape))
    out[..., 0] = a1 * b2 - a2 * b1
    out[..., 1] = a2 * b0 - a0 * b2
    out[..., 2] = a0 * b1 - a1 * b0
    return out


def skew(w: ArrayLike) -> FloatArray:
    """Cross-product matrix: ``skew(w) @ x == cross(w, x)``.

    Args:
        w: Vector(s), shape (..., 3).

    Returns:
        Matrices, shape (..., 3, 3).
    """
    w = np.asarray(w, dtype=np.float64)
    out = np.zeros((*w.shape[:-1], 3, 3))
    out[..., 0, 1] = -w[..., 2]
    out[..., 0, 2] = w[..., 1]
    out[..., 1, 0] = w[..., 2]
    out[..., 1, 2] = -w[..., 0]
    out[..., 2, 0] = -w[..., 1]
    out[..., 2, 1] = w[..., 0]
    return out


def motion_cross(nu: ArrayLike, m: ArrayLike) -> FloatArray:
    """Spatial cross product of a twist with a motion vector, ``nu x m``.

    ``nu x = [[w~, v~], [0, w~]]`` for ``nu = [v; w]``.

    Args:
        nu: Twist(s) [v; w], shape (..., 6).
        m: Motion vector(s), shape (..., 6), same frame.

    Returns:
        Motion vector(s), shape (..., 6).
    """
    nu = np.asarray(nu, dtype=np.float64)
    m = np.asarray(m, dtype=np.float64)
    v, w = nu[..., :3], nu[..., 3:]
    ml, ma = m[..., :3], m[..., 3:]
    return np.concatenate([cross(w, ml) + cross(v, ma), cross(w, ma)], axis=-1)


def force_cross(nu: ArrayLike, f: ArrayLike) -> FloatArray:
    """Spatial cross product of a twist with a wrench, ``nu x* f``.

    ``nu x* = [[w~, 0], [v~, w~]]`` for ``nu = [v; w]`` (the operator of paper eq.
    40.2, Pinocchio's ``Motion.cross(Force)``).

    Args:
        nu: Twist(s) [v; w], shape (..., 6).
        f: Wrench(es) or momenta [f; tau], shape (..., 6), same frame.

    Returns:
        Wrench(es), shape (..., 6).
    """
    nu = np.asarray(nu, dtype=np.float64)
    f = np.asarray(f, dtype=np.float64)
    v, w = nu[..., :3], nu[..., 3:]
    fl, fa = f[..., :3], f[..., 3:]
    return np.concatenate([cross(w, fl), cross(v, fl) + cross(w, fa)], axis=-1)


def twist_transform(R_AB: ArrayLike, p_AB: ArrayLike) -> FloatArray:
    """Matrix that maps a twist in frame B to the same twist in frame A.

    ``nu_A = X @ nu_B`` with ``X = [[R, p~ R], [0, R]]``, where frame B has
    orientation ``R_AB`` and origin ``p_AB`` in A.

    Args:
        R_AB: Rotation of B in A, shape (3, 3).
        p_AB: Origin of B in A [m], shape (3,).

    Returns:
        Twist transform, shape (6, 6).
    """
    R = np.asarray(R_AB, dtype=np.float64)
    X = np.zeros((6, 6))
    X[:3, :3] = R
    X[3:, 3:] = R
    X[:3, 3:] = skew(p_AB) @ R
    return X


def wrench_transform(R_AB: ArrayLike, p_AB: ArrayLike) -> FloatArray:
    """Matrix that maps a wrench in frame B to the same wrench in frame A.

    ``F_A = X* @ F_B`` with ``X* = [[R, 0], [p~ R, R]]``; ``X* = X^-T`` of
    :func:`twist_transform`, so power ``F . nu`` is frame-invariant.

    Args:
        R_AB: Rotation of B in A, shape (3, 3).
        p_AB: Origin of B in A [m], shape (3,).

    Returns:
        Wrench transform, shape (6, 6).
    """
    R = np.asarray(R_AB, dtype=np.float64)
    X = np.zeros((6, 6))
    X[:3, :3] = R
    X[3:, 3:] = R
    X[3:, :3] = skew(p_AB) @ R
    return X


def transform_inertia_to(M_B: ArrayLike, R_AB: ArrayLike, p_AB: ArrayLike) -> FloatArray:
    """Express a 6x6 spatial inertia (rigid or added) given in B in frame A.

    The kinetic energy ``1/2 nu^T M nu`` is kept: ``M_A = X_BA^T M_B X_BA`` where
    ``X_BA`` maps twists in A to twists in B.

    Args:
        M_B: Inertia about B's origin in B coordinates, shape (6, 6), [kg, kg m, kg m^2].
        R_AB: Rotation of B in A, shape (3, 3).
        p_AB: Origin of B in A [m], shape (3,).

    Returns:
        The inertia about A's origin in A coordinates, shape (6, 6).
    """
    R = np.asarray(R_AB, dtype=np.float64)
    p = np.asarray(p_AB, dtype=np.float64)
    # Inverse pose: B -> A seen from B, R_BA = R^T, p_BA = -R^T p.
    X_BA = twist_transform(R.T, -R.T @ p)
    M = np.asarray(M_B, dtype=np.float64)
    out = X_BA.T @ M @ X_BA
    return 0.5 * (out + out.T)
