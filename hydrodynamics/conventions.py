"""Converters between this project's frames and the field's other conventions.

This project (docs/design.md, docs/conventions.md): world W is z-up (taken here as
ENU: x east, y north, z up, as ROS REP-103), the body frame is FLU (x forward,
y to port, z up), 6-vectors are linear first. Fossen (2011) and SNAME (1950) use
a NED world (x north, y east, z down) and an FRD body frame (x forward, y to
starboard, z down). So the sway, heave, pitch-rate and yaw-rate components v, w,
q, r have the opposite sign in FRD, and so do Y, Z, M, N.

Both changes of frame are proper rotations (determinant +1), so angular
velocities and moments transform as ordinary vectors:

* world, ``T_W = [[0, 1, 0], [1, 0, 0], [0, 0, -1]]``: ``p_NED = T_W p_ENU``;
* body, ``T_B = diag(1, -1, -1)`` (a half turn about x): ``x_FRD = T_B x_FLU``;
* a pose ``(p_WB, R_WB)``: ``p' = T_W p``, ``R' = T_W R T_B`` (``T_B = T_B^T``);
* a body twist or wrench: ``x' = T6 x`` with ``T6 = diag(T_B, T_B)``;
* a 6x6 matrix about the body origin (added mass, linear, quadratic or
  forward-speed damping): ``A' = T6 A T6`` (for the quadratic law
  ``Q[i, j] |nu_j|`` too, since ``|T6 nu| = |nu|`` entry by entry; for the
  forward-speed law too, since the surge speed u keeps its sign).

Each map is its own inverse (``T_W^2 = T_B^2 = I``); the functions come in
named pairs for readability. Angular-first 6-vectors (Featherstone,
RigidBodyDynamics.jl, Drake's spatial vectors) are the two halves swapped.

SNAME coefficient names (Fossen 2011, section 6.3; SNAME 1950): the rows are
the force/moment X, Y, Z, K, M, N and the columns the speeds u, v, w, p, q, r;
``X_udot`` is dX/du_dot (added mass), ``X_u`` is dX/du (linear damping),
``X_uabsu`` the coefficient of ``u |u|`` (quadratic damping; Fossen writes
``X_|u|u``). SNAME derivatives are forces on the body, so a stable body has
negative diagonals, and this project's positive matrices are their negatives:
``M_A = -[X_udot ...]``, ``D_L = -[X_u ...]``, ``Q = -[X_uabsu ...]``.
SNAME coefficients are given in FRD axes: convert the matrix with
:func:`matrix_frd_to_flu` before writing it into a URDF.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hydrodynamics.errors import HydrodynamicsError

__all__ = [
    "T_ENU_NED",
    "T_FLU_FRD",
    "SNAME_FORCES",
    "SNAME_SPEEDS",
    "position_enu_to_ned",
    "position_ned_to_enu",
    "rotation_enu_flu_to_ned_frd",
    "rotation_ned_frd_to_enu_flu",
    "quaternion_enu_flu_to_ned_frd",
    "quaternion_ned_frd_to_enu_flu",
    "body_vector_flu_to_frd",
    "body_vector_frd_to_flu",
    "twist_flu_to_frd",
    "twist_frd_to_flu",
    "wrench_flu_to_frd",
    "wrench_frd_to_flu",
    "matrix_flu_to_frd",
    "matrix_frd_to_flu",
    "linear_first_to_angular_first",
    "angular_first_to_linear_first",
    "added_mass_from_sname",
    "linear_damping_from_sname",
    "quadratic_damping_from_sname",
    "sname_from_added_mass",
    "sname_from_linear_damping",
    "sname_from_quadratic_damping",
    "quaternion_to_matrix",
    "matrix_to_quaternion",
]

FloatArray = NDArray[np.float64]

T_ENU_NED = np.array([[0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, -1.0]])
"""World ENU <-> NED: ``p_NED = T_ENU_NED @ p_ENU`` (and back, it is its own inverse)."""
T_ENU_NED.setflags(write=False)

T_FLU_FRD = np.diag([1.0, -1.0, -1.0])
"""Body FLU <-> FRD: ``x_FRD = T_FLU_FRD @ x_FLU`` (a half turn about x)."""
T_FLU_FRD.setflags(write=False)

_T6 = np.diag([1.0, -1.0, -1.0, 1.0, -1.0, -1.0])

SNAME_FORCES = ("X", "Y", "Z", "K", "M", "N")
"""SNAME names of the force and moment components (rows), FRD axes."""

SNAME_SPEEDS = ("u", "v", "w", "p", "q", "r")
"""SNAME names of the twist components (columns), FRD axes."""


def _array(name: str, value: ArrayLike, shape: tuple[int, ...]) -> FloatArray:
    try:
        arr = np.array(value, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise HydrodynamicsError(f"{name} must be numbers, got {value!r}") from exc
    if arr.shape != shape:
        raise HydrodynamicsError(f"{name} must have shape {shape}, got {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise HydrodynamicsError(f"{name} must be finite")
    return arr


# ------------------------------------------------------------------ world frame
def position_enu_to_ned(p_ENU: ArrayLike) -> FloatArray:
    """A world point or vector (position, current velocity) from ENU to NED [m], (3,)."""
    return T_ENU_NED @ _array("p_ENU", p_ENU, (3,))


def position_ned_to_enu(p_NED: ArrayLike) -> FloatArray:
    """A world point or vector from NED to ENU [m], (3,)."""
    return T_ENU_NED @ _array("p_NED", p_NED, (3,))


def rotation_enu_flu_to_ned_frd(R_WB: ArrayLike) -> FloatArray:
    """Body attitude ``R_WB`` (FLU body in ENU world) as FRD in NED: ``T_W R T_B``, (3, 3)."""
    return T_ENU_NED @ _array("R_WB", R_WB, (3, 3)) @ T_FLU_FRD


def rotation_ned_frd_to_enu_flu(R_NB: ArrayLike) -> FloatArray:
    """Body attitude (FRD body in NED world) as FLU in ENU: ``T_W R T_B``, (3, 3)."""
    return T_ENU_NED @ _array("R_NB", R_NB, (3, 3)) @ T_FLU_FRD


def quaternion_to_matrix(q_xyzw: ArrayLike) -> FloatArray:
    """Rotation matrix of a unit quaternion ``(x, y, z, w)``, (3, 3).

    A norm within 1e-6 of 1 is normalized; any other norm is refused.
    """
    x, y, z, w = _array("quaternion", q_xyzw, (4,))
    n = float(np.sqrt(x * x + y * y + z * z + w * w))
    if abs(n - 1.0) > 1e-6:
        raise HydrodynamicsError(f"quaternion (x, y, z, w) must have unit norm, got norm {n:.9g}")
    x, y, z, w = x / n, y / n, z / n, w / n
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
    ])


def matrix_to_quaternion(R: ArrayLike) -> FloatArray:
    """Unit quaternion ``(x, y, z, w)`` with ``w >= 0`` of a rotation matrix, (4,).

    Shepperd's method (the largest of the four candidate divisors).
    """
    R = _array("R", R, (3, 3))
    t = np.trace(R)
    candidates = [t, R[0, 0], R[1, 1], R[2, 2]]
    k = int(np.argmax(candidates))
    if k == 0:
        s = 2.0 * np.sqrt(1.0 + t)
        q = [(R[2, 1] - R[1, 2]) / s, (R[0, 2] - R[2, 0]) / s, (R[1, 0] - R[0, 1]) / s, s / 4]
    elif k == 1:
        s = 2.0 * np.sqrt(1.0 + R[0, 0] - R[1, 1] - R[2, 2])
        q = [s / 4, (R[0, 1] + R[1, 0]) / s, (R[0, 2] + R[2, 0]) / s, (R[2, 1] - R[1, 2]) / s]
    elif k == 2:
        s = 2.0 * np.sqrt(1.0 + R[1, 1] - R[0, 0] - R[2, 2])
        q = [(R[0, 1] + R[1, 0]) / s, s / 4, (R[1, 2] + R[2, 1]) / s, (R[0, 2] - R[2, 0]) / s]
    else:
        s = 2.0 * np.sqrt(1.0 + R[2, 2] - R[0, 0] - R[1, 1])
        q = [(R[0, 2] + R[2, 0]) / s, (R[1, 2] + R[2, 1]) / s, s / 4, (R[1, 0] - R[0, 1]) / s]
    out = np.array(q)
    out /= np.linalg.norm(out)
    return -out if out[3] < 0.0 else out


def quaternion_enu_flu_to_ned_frd(q_xyzw: ArrayLike) -> FloatArray:
    """Body attitude quaternion ``(x, y, z, w)``, FLU in ENU -> FRD in NED (w >= 0)."""
    return matrix_to_quaternion(rotation_enu_flu_to_ned_frd(quaternion_to_matrix(q_xyzw)))


def quaternion_ned_frd_to_enu_flu(q_xyzw: ArrayLike) -> FloatArray:
    """Body attitude quaternion ``(x, y, z, w)``, FRD in NED -> FLU in ENU (w >= 0)."""
    return matrix_to_quaternion(rotation_ned_frd_to_enu_flu(quaternion_to_matrix(q_xyzw)))


# ------------------------------------------------------------------- body frame
def body_vector_flu_to_frd(x_FLU: ArrayLike) -> FloatArray:
    """A body-frame 3-vector (point, velocity, force, moment) from FLU to FRD, (3,)."""
    return T_FLU_FRD @ _array("x_FLU", x_FLU, (3,))


def body_vector_frd_to_flu(x_FRD: ArrayLike) -> FloatArray:
    """A body-frame 3-vector from FRD to FLU, (3,)."""
    return T_FLU_FRD @ _array("x_FRD", x_FRD, (3,))


def twist_flu_to_frd(nu_FLU: ArrayLike) -> FloatArray:
    """Body twist ``[u, v, w, p, q, r]`` [m/s, rad/s] from FLU to FRD (v, w, q, r flip)."""
    return _T6 @ _array("nu_FLU", nu_FLU, (6,))


def twist_frd_to_flu(nu_FRD: ArrayLike) -> FloatArray:
    """Body twist [m/s, rad/s] from FRD to FLU, (6,)."""
    return _T6 @ _array("nu_FRD", nu_FRD, (6,))


def wrench_flu_to_frd(F_FLU: ArrayLike) -> FloatArray:
    """Body wrench ``[X, Y, Z, K, M, N]`` [N, N m] from FLU to FRD (Y, Z, M, N flip)."""
    return _T6 @ _array("F_FLU", F_FLU, (6,))


def wrench_frd_to_flu(F_FRD: ArrayLike) -> FloatArray:
    """Body wrench [N, N m] from FRD to FLU, (6,)."""
    return _T6 @ _array("F_FRD", F_FRD, (6,))


def matrix_flu_to_frd(A_FLU: ArrayLike) -> FloatArray:
    """A 6x6 matrix about the body origin (added mass, damping) from FLU to FRD."""
    return _T6 @ _array("A_FLU", A_FLU, (6, 6)) @ _T6


def matrix_frd_to_flu(A_FRD: ArrayLike) -> FloatArray:
    """A 6x6 matrix about the body origin (added mass, damping) from FRD to FLU."""
    return _T6 @ _array("A_FRD", A_FRD, (6, 6)) @ _T6


# ---------------------------------------------------------------- 6-vector order
def _swap(x: ArrayLike, name: str) -> FloatArray:
    arr = np.array(x, dtype=np.float64)
    order = [3, 4, 5, 0, 1, 2]
    if arr.shape == (6,):
        return arr[order]
    if arr.shape == (6, 6):
        return arr[np.ix_(order, order)]
    raise HydrodynamicsError(f"{name} must be a 6-vector or a 6x6 matrix, got shape {arr.shape}")


def linear_first_to_angular_first(x: ArrayLike) -> FloatArray:
    """``[v; w]`` -> ``[w; v]`` (a 6-vector), or a 6x6 matrix's blocks likewise."""
    return _swap(x, "x")


def angular_first_to_linear_first(x: ArrayLike) -> FloatArray:
    """``[w; v]`` -> ``[v; w]`` (a 6-vector), or a 6x6 matrix's blocks likewise."""
    return _swap(x, "x")


# ------------------------------------------------------------------------ SNAME
def _sname_names(suffix: str) -> dict[str, tuple[int, int]]:
    """SNAME name -> (row, column) for a suffix pattern such as ``"{s}dot"`` (X_udot).

    Built at each call (36 entries), not once at import: a mutation run attributes the
    function to the tests that reach it only when it runs during them (docs/testing.md).
    """
    out = {}
    for i, force in enumerate(SNAME_FORCES):
        for j, speed in enumerate(SNAME_SPEEDS):
            out[f"{force}_{suffix.format(s=speed)}"] = (i, j)
    return out


_ADDED = "{s}dot"  # the suffixes of the SNAME names of each kind of coefficient
_LINEAR = "{s}"
_QUADRATIC = "{s}abs{s}"


def _from_sname(coefficients: Mapping[str, float], suffix: str, what: str,
                example: str) -> FloatArray:
    names = _sname_names(suffix)
    out = np.zeros((6, 6))
    for key, value in coefficients.items():
        if key not in names:
            raise HydrodynamicsError(
                f"unknown SNAME {what} coefficient {key!r}; expected names like {example}"
            )
        try:
            x = float(value)
        except (TypeError, ValueError) as exc:
            raise HydrodynamicsError(f"SNAME coefficient {key} must be a number, "
                                     f"got {value!r}") from exc
        if not np.isfinite(x):
            raise HydrodynamicsError(f"SNAME coefficient {key} must be finite, got {value!r}")
        out[names[key]] = -x
    return out


def _to_sname(matrix: ArrayLike, suffix: str, name: str, keep_zeros: bool) -> dict[str, float]:
    arr = _array(name, matrix, (6, 6))
    return {key: float(-arr[ij]) for key, ij in _sname_names(suffix).items()
            if keep_zeros or arr[ij] != 0.0}


def added_mass_from_sname(coefficients: Mapping[str, float]) -> FloatArray:
    """``M_A = -[X_udot ...]`` (FRD axes) from SNAME names ``X_udot`` ... ``N_rdot``.

    Args:
        coefficients: Name -> value [kg, kg m, kg m^2]; missing names are 0.

    Returns:
        Added mass, positive for a body that adds mass, (6, 6), FRD, linear first.
    """
    return _from_sname(coefficients, _ADDED, "added-mass", "'X_udot', 'N_vdot'")


def linear_damping_from_sname(coefficients: Mapping[str, float]) -> FloatArray:
    """``D_L = -[X_u ...]`` (FRD axes) from SNAME names ``X_u`` ... ``N_r`` [N s/m ...]."""
    return _from_sname(coefficients, _LINEAR, "linear damping", "'X_u', 'N_v'")


def quadratic_damping_from_sname(coefficients: Mapping[str, float]) -> FloatArray:
    """``Q = -[X_uabsu ...]`` (FRD axes) from names ``X_uabsu`` ... ``N_rabsr``.

    ``{F}_{s}abs{s}`` is the coefficient of ``s |s|`` in force F (Fossen's
    ``F_|s|s``): ``Q[F, s]`` of the law ``Q[i, j] |nu_j| nu_j``.
    """
    return _from_sname(coefficients, _QUADRATIC, "quadratic damping", "'X_uabsu', 'N_rabsr'")


def sname_from_added_mass(M_A: ArrayLike, *, keep_zeros: bool = False) -> dict[str, float]:
    """SNAME ``X_udot`` ... of a positive added mass (FRD axes): ``-M_A``; zeros left out."""
    return _to_sname(M_A, _ADDED, "M_A", keep_zeros)


def sname_from_linear_damping(D_L: ArrayLike, *, keep_zeros: bool = False) -> dict[str, float]:
    """SNAME ``X_u`` ... of a positive linear damping (FRD axes): ``-D_L``."""
    return _to_sname(D_L, _LINEAR, "D_L", keep_zeros)


def sname_from_quadratic_damping(Q: ArrayLike, *, keep_zeros: bool = False) -> dict[str, float]:
    """SNAME ``X_uabsu`` ... of a positive quadratic damping (FRD axes): ``-Q``."""
    return _to_sname(Q, _QUADRATIC, "Q", keep_zeros)
