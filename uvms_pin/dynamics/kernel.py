"""Compiled kernel: all environment terms and their projection in one pass (numba).

This is the hot path of :class:`uvms_pin.UVMS`. From what Pinocchio's ``crba`` and
``nonLinearEffects`` leave in ``data`` — the joint placements, the LOCAL bias
accelerations ``J_dot v``, the world-frame joint Jacobian, the rigid mass matrix
and ``C v + g``, copied out by the compiled core (:mod:`uvms_pin.native`) — it forms each body's LOCAL Jacobian, twist and relative
twist, evaluates the laws of :mod:`hydrodynamics` (added mass eq. 40.2, strip drag
eqs. 40.3-40.8, buoyancy and gravity eq. 40.9), accumulates ``J_i^T F_i`` and
``J_i^T M_A,i J_i``, and writes the total mass matrix and ``h``.

The laws are the formulas of the numpy reference in :mod:`hydrodynamics`, fused
into loops: on arrays this small the per-operation overhead of numpy, not the
arithmetic, is what costs. ``tests/dynamics/test_kernel.py`` checks the kernel
against the reference (``UVMS.reference_terms``) term by term, and the
cross-validation suite checks it against the Kane formulation.

The model constants travel in two packed arrays (:func:`pack_constants`); the
functions that call Pinocchio and this kernel together, for one state, a batch or
an RK4 run, are in :mod:`uvms_pin.dynamics.compiled`.
"""

from __future__ import annotations

import numpy as np
from numba import njit
from numpy.typing import NDArray

__all__ = ["TERM_INDEX", "pack_constants", "state_ok", "evaluate_environment", "hybrid_solve"]

TERM_INDEX = {"added_mass": 0, "drag": 1, "buoyancy": 2, "gravity": 3}
"""Row of each term in the ``Q`` output (applied-force sign)."""


def pack_constants(
    *,
    body_joint: NDArray[np.int64],
    R_JL: NDArray[np.float64],
    p_JL: NDArray[np.float64],
    support: NDArray[np.int64],
    added_mass_L: NDArray[np.float64],
    mass: NDArray[np.float64],
    com_L: NDArray[np.float64],
    volume: NDArray[np.float64],
    cob_L: NDArray[np.float64],
    strips: tuple[NDArray[np.float64], ...],
    strip_start: NDArray[np.int64],
    v_c_W: NDArray[np.float64],
    rho_g: float,
    g: float,
    flags: tuple[bool, bool, bool, bool],
) -> tuple[NDArray[np.float64], NDArray[np.int64]]:
    """Pack the per-model constants for :func:`evaluate_environment`.

    Args:
        body_joint: Pinocchio joint of each body, (n,).
        R_JL: Orientation of each link frame in its joint frame, (n, 3, 3).
        p_JL: Origin of each link frame in its joint frame [m], (n, 3).
        support: 1 where generalized speed k moves body i, (n, nv).
        added_mass_L: Added mass at each link origin, (n, 6, 6).
        mass: Rigid masses [kg], (n,).
        com_L: Centers of gravity [m], (n, 3).
        volume: Volumes [m^3], (n,).
        cob_L: Centers of buoyancy [m], (n, 3).
        strips: ``(r, e, alpha, beta, coef, scale)`` of all strips, body by body.
        strip_start: Strips of body i are ``strip_start[i]:strip_start[i+1]``, (n + 1,).
        v_c_W: Current in W [m/s] (zeros when off), (3,).
        rho_g: ``rho g`` [N/m^3].
        g: Gravity [m/s^2].
        flags: Added mass, drag, buoyancy, gravity on/off.

    Returns:
        ``(floats, ints)``: the packed float64 and int64 arrays.
    """
    n, nv = support.shape
    r, e, alpha, beta, coef, scale = strips
    floats = np.concatenate([
        np.ravel(R_JL), np.ravel(p_JL), np.ravel(added_mass_L), np.ravel(mass),
        np.ravel(com_L), np.ravel(volume), np.ravel(cob_L), np.ravel(r), np.ravel(e),
        np.ravel(alpha), np.ravel(beta), np.ravel(coef), np.ravel(scale), np.ravel(v_c_W),
        [rho_g, g],
    ]).astype(np.float64)
    ints = np.concatenate([
        [n, len(alpha), nv], np.asarray(flags, dtype=np.int64), body_joint, strip_start,
        np.ravel(support),
    ]).astype(np.int64)
    return floats, ints


@njit(cache=True, nogil=True, error_model="numpy")
def state_ok(q: np.ndarray, v: np.ndarray) -> bool:
    """True when q and v are finite and q's quaternion (q[3:7]) has unit norm to 1e-12."""
    for k in range(q.shape[0]):
        if not np.isfinite(q[k]):
            return False
    for k in range(v.shape[0]):
        if not np.isfinite(v[k]):
            return False
    return abs(q[3] * q[3] + q[4] * q[4] + q[5] * q[5] + q[6] * q[6] - 1.0) <= 1e-12


@njit(cache=True, nogil=True, error_model="numpy")
def evaluate_environment(  # noqa: C901
    R_WJ: np.ndarray,
    p_WJ: np.ndarray,
    a_gf_J: np.ndarray,
    J_W: np.ndarray,
    M: np.ndarray,
    nle: np.ndarray,
    v: np.ndarray,
    floats: np.ndarray,
    ints: np.ndarray,
    M_add: np.ndarray,
    Q: np.ndarray,
    h: np.ndarray,
    with_mass_matrix: bool,
) -> None:
    """One state: fill ``M`` (in place), ``M_add``, ``Q`` and ``h``.

    The per-joint inputs are what Pinocchio's ``crba`` (WORLD convention) and
    ``nonLinearEffects`` leave in ``data`` (forward mode), or
    ``computeJointJacobians`` and ``rnea`` (inverse mode), copied by the compiled
    core (:mod:`uvms_pin.native`), whose model has NO gravity: gravity enters here,
    per body (eq. 40.9), as the reference path does.

    Args:
        R_WJ: ``data.oMi[j].rotation`` of every joint j, (njoints, 3, 3).
        p_WJ: ``data.oMi[j].translation`` [m], (njoints, 3).
        a_gf_J: ``data.a_gf[j]``: each joint's LOCAL spatial acceleration
            ``J a + J_dot v`` (``a = 0`` in the forward mode: the ``J_dot v`` bias
            terms; the core's gravity is zero).
        J_W: Pinocchio's ``data.J`` (6, nv): joint motion subspaces in W.
        M: ``data.M`` with the rigid mass matrix in its upper triangle; overwritten
            with the full symmetric ``M_RB + M_add`` (forward mode).
        nle: ``C v`` (forward mode) or ``rnea``'s ``M_RB a + C v`` (no gravity).
        v: Generalized velocity (nv,).
        floats: Packed float constants (:func:`pack_constants`).
        ints: Packed int constants.
        M_add: Output, ``sum_i J_i^T M_A,i J_i`` (nv, nv).
        Q: Output, generalized applied forces per term (4, nv); the added-mass row
            holds the part at zero acceleration (forward mode).
        h: Output, ``nle - Q_added - Q_drag - Q_buoyancy - Q_gravity``.
        with_mass_matrix: True for the forward mode described above. False for the
            inverse mode: the accelerations then include ``J a``, so the added-mass
            row of Q is the whole added-mass force, ``h`` is the generalized force
            ``tau`` that produces ``a``, and neither ``M`` nor ``M_add`` is touched.
    """
    n, n_strips, nv = ints[0], ints[1], ints[2]
    flags = ints[3:7]
    body_joint = ints[7 : 7 + n]
    strip_start = ints[7 + n : 8 + 2 * n]
    support = ints[8 + 2 * n : 8 + 2 * n + n * nv].reshape((n, nv))
    o = 0
    R_JL = floats[o : o + 9 * n].reshape((n, 3, 3))
    o += 9 * n
    p_JL = floats[o : o + 3 * n].reshape((n, 3))
    o += 3 * n
    added = floats[o : o + 36 * n].reshape((n, 6, 6))
    o += 36 * n
    mass = floats[o : o + n]
    o += n
    com = floats[o : o + 3 * n].reshape((n, 3))
    o += 3 * n
    volume = floats[o : o + n]
    o += n
    cob = floats[o : o + 3 * n].reshape((n, 3))
    o += 3 * n
    s_r = floats[o : o + 3 * n_strips].reshape((n_strips, 3))
    o += 3 * n_strips
    s_e = floats[o : o + 3 * n_strips].reshape((n_strips, 3))
    o += 3 * n_strips
    s_alpha = floats[o : o + n_strips]
    o += n_strips
    s_beta = floats[o : o + n_strips]
    o += n_strips
    s_coef = floats[o : o + n_strips]
    o += n_strips
    s_scale = floats[o : o + n_strips]
    o += n_strips
    vcx, vcy, vcz = floats[o], floats[o + 1], floats[o + 2]
    rho_g, g = floats[o + 3], floats[o + 4]

    M_add[:, :] = 0.0
    Q[:, :] = 0.0
    R = np.empty((3, 3))
    J = np.empty((6, nv))
    MJ = np.empty((6, nv))
    W = np.empty((4, 6))
    a_L = np.empty(6)
    nu = np.empty(6)
    nu_r = np.empty(6)
    rate = np.empty(6)
    mom = np.empty(6)
    for i in range(n):
        # link pose in W and its bias acceleration: Ad(jMf)^-1 a_j
        j = body_joint[i]
        Rj = R_WJ[j]
        pj = p_WJ[j]
        aj = a_gf_J[j]
        for r in range(3):
            for c in range(3):
                R[r, c] = Rj[r, 0] * R_JL[i, 0, c] + Rj[r, 1] * R_JL[i, 1, c] + (
                    Rj[r, 2] * R_JL[i, 2, c])
        qx, qy, qz = p_JL[i, 0], p_JL[i, 1], p_JL[i, 2]
        px = pj[0] + Rj[0, 0] * qx + Rj[0, 1] * qy + Rj[0, 2] * qz
        py = pj[1] + Rj[1, 0] * qx + Rj[1, 1] * qy + Rj[1, 2] * qz
        pz = pj[2] + Rj[2, 0] * qx + Rj[2, 1] * qy + Rj[2, 2] * qz
        a0, a1, a2, a3, a4, a5 = aj[0], aj[1], aj[2], aj[3], aj[4], aj[5]
        bx = a0 - (qy * a5 - qz * a4)
        by = a1 - (qz * a3 - qx * a5)
        bz = a2 - (qx * a4 - qy * a3)
        for r in range(3):
            a_L[r] = R_JL[i, 0, r] * bx + R_JL[i, 1, r] * by + R_JL[i, 2, r] * bz
            a_L[3 + r] = R_JL[i, 0, r] * a3 + R_JL[i, 1, r] * a4 + R_JL[i, 2, r] * a5
        # LOCAL Jacobian: J_L = [R^T (J_lin - p x J_ang); R^T J_ang] on the support
        for k in range(nv):
            if support[i, k] == 0:
                for r in range(6):
                    J[r, k] = 0.0
                continue
            lx, ly, lz = J_W[0, k], J_W[1, k], J_W[2, k]
            ax, ay, az = J_W[3, k], J_W[4, k], J_W[5, k]
            ux = lx - (py * az - pz * ay)
            uy = ly - (pz * ax - px * az)
            uz = lz - (px * ay - py * ax)
            for r in range(3):
                J[r, k] = R[0, r] * ux + R[1, r] * uy + R[2, r] * uz
                J[3 + r, k] = R[0, r] * ax + R[1, r] * ay + R[2, r] * az
        for r in range(6):
            acc = 0.0
            for k in range(nv):
                acc += J[r, k] * v[k]
            nu[r] = acc
        # relative twist and the rate offset of a current fixed in W
        for r in range(3):
            vc = R[0, r] * vcx + R[1, r] * vcy + R[2, r] * vcz
            nu_r[r] = nu[r] - vc
            nu_r[3 + r] = nu[3 + r]
            mom[r] = vc
        wx, wy, wz = nu[3], nu[4], nu[5]
        rate[0] = a_L[0] + (wy * mom[2] - wz * mom[1])
        rate[1] = a_L[1] + (wz * mom[0] - wx * mom[2])
        rate[2] = a_L[2] + (wx * mom[1] - wy * mom[0])
        rate[3], rate[4], rate[5] = a_L[3], a_L[4], a_L[5]
        W[:, :] = 0.0
        MA = added[i]
        if flags[0]:
            # eq. 40.2: -M_A rate - nu_r x* (M_A nu_r)
            for r in range(6):
                s1 = 0.0
                s2 = 0.0
                for c in range(6):
                    s1 += MA[r, c] * rate[c]
                    s2 += MA[r, c] * nu_r[c]
                W[0, r] = -s1
                mom[r] = s2
            vx, vy, vz = nu_r[0], nu_r[1], nu_r[2]
            fx, fy, fz = mom[0], mom[1], mom[2]
            tx, ty, tz = mom[3], mom[4], mom[5]
            W[0, 0] -= wy * fz - wz * fy
            W[0, 1] -= wz * fx - wx * fz
            W[0, 2] -= wx * fy - wy * fx
            W[0, 3] -= (vy * fz - vz * fy) + (wy * tz - wz * ty)
            W[0, 4] -= (vz * fx - vx * fz) + (wz * tx - wx * tz)
            W[0, 5] -= (vx * fy - vy * fx) + (wx * ty - wy * tx)
            if with_mass_matrix:
                for r in range(6):
                    for k in range(nv):
                        acc = 0.0
                        for c in range(6):
                            acc += MA[r, c] * J[c, k]
                        MJ[r, k] = acc
            for ka in range(nv if with_mass_matrix else 0):
                if support[i, ka] == 0:
                    continue
                for kb in range(ka, nv):
                    if support[i, kb] == 0:
                        continue
                    acc = 0.0
                    for r in range(6):
                        acc += J[r, ka] * MJ[r, kb]
                    M_add[ka, kb] += acc
        if flags[1]:
            # eqs. 40.3-40.8: strip forces, U = -(v_r + w x r)
            for k in range(strip_start[i], strip_start[i + 1]):
                rx, ry, rz = s_r[k, 0], s_r[k, 1], s_r[k, 2]
                Ux = -(nu_r[0] + wy * rz - wz * ry)
                Uy = -(nu_r[1] + wz * rx - wx * rz)
                Uz = -(nu_r[2] + wx * ry - wy * rx)
                ex, ey, ez = s_e[k, 0], s_e[k, 1], s_e[k, 2]
                un = s_beta[k] * (Ux * ex + Uy * ey + Uz * ez)
                al = s_alpha[k]
                ox = al * Ux + un * ex
                oy = al * Uy + un * ey
                oz = al * Uz + un * ez
                cf = s_coef[k] * np.sqrt(ox * ox + oy * oy + oz * oz)
                dx, dy, dz = cf * ox, cf * oy, cf * oz
                sc = s_scale[k]
                W[1, 0] += sc * dx
                W[1, 1] += sc * dy
                W[1, 2] += sc * dz
                W[1, 3] += ry * dz - rz * dy
                W[1, 4] += rz * dx - rx * dz
                W[1, 5] += rx * dy - ry * dx
        zx, zy, zz = R[2, 0], R[2, 1], R[2, 2]  # W's z axis in L
        if flags[2]:
            # eq. 40.9: rho V g upward at the center of buoyancy
            f = rho_g * volume[i]
            cx, cy, cz = cob[i, 0], cob[i, 1], cob[i, 2]
            W[2, 0], W[2, 1], W[2, 2] = f * zx, f * zy, f * zz
            W[2, 3] = f * (cy * zz - cz * zy)
            W[2, 4] = f * (cz * zx - cx * zz)
            W[2, 5] = f * (cx * zy - cy * zx)
        if flags[3]:
            # eq. 40.9: m g downward at the center of gravity (rigid mass only)
            f = -g * mass[i]
            cx, cy, cz = com[i, 0], com[i, 1], com[i, 2]
            W[3, 0], W[3, 1], W[3, 2] = f * zx, f * zy, f * zz
            W[3, 3] = f * (cy * zz - cz * zy)
            W[3, 4] = f * (cz * zx - cx * zz)
            W[3, 5] = f * (cx * zy - cy * zx)
        for t in range(4):
            for k in range(nv):
                if support[i, k] == 0:
                    continue
                acc = 0.0
                for r in range(6):
                    acc += J[r, k] * W[t, r]
                Q[t, k] += acc
    if with_mass_matrix:
        # symmetric totals: M_add from its upper triangle, M = sym(M_RB) + M_add
        for ka in range(nv):
            for kb in range(ka + 1, nv):
                M_add[kb, ka] = M_add[ka, kb]
                M[kb, ka] = M[ka, kb]
        for ka in range(nv):
            for kb in range(nv):
                M[ka, kb] += M_add[ka, kb]
    for ka in range(nv):
        h[ka] = nle[ka] - Q[0, ka] - Q[1, ka] - Q[2, ka] - Q[3, ka]


@njit(cache=True, nogil=True, error_model="numpy")
def hybrid_solve(
    M: np.ndarray,
    h: np.ndarray,
    a_joints: np.ndarray,
    thrust: np.ndarray,
    a: np.ndarray,
    tau: np.ndarray,
) -> None:
    """Partial dynamics: vehicle free under ``thrust``, joint accelerations given.

    Solves the vehicle rows ``M_bb a_b = thrust - h_b - M_bj a_j`` (Cholesky of the
    6x6 block) and evaluates the joint rows ``tau_j = M_jb a_b + M_jj a_j + h_j``.

    Args:
        M: Mass matrix (nv, nv), symmetric positive-definite.
        h: Nonlinear effects (nv,).
        a_joints: Prescribed joint accelerations (nv - 6,).
        thrust: Vehicle generalized force [R_C0; T_C0] (6,).
        a: Output, full acceleration (nv,).
        tau: Output, full generalized force (nv,): thrust then joint torques.
    """
    nv = h.shape[0]
    L = np.zeros((6, 6))
    b = np.empty(6)
    for r in range(6):
        acc = thrust[r] - h[r]
        for k in range(6, nv):
            acc -= M[r, k] * a_joints[k - 6]
        b[r] = acc
    for r in range(6):  # Cholesky M_bb = L L^T
        for c in range(r + 1):
            acc = M[r, c]
            for k in range(c):
                acc -= L[r, k] * L[c, k]
            L[r, c] = np.sqrt(acc) if r == c else acc / L[c, c]
    for r in range(6):  # forward and back substitution
        acc = b[r]
        for k in range(r):
            acc -= L[r, k] * b[k]
        b[r] = acc / L[r, r]
    for r in range(5, -1, -1):
        acc = b[r]
        for k in range(r + 1, 6):
            acc -= L[k, r] * b[k]
        b[r] = acc / L[r, r]
    for r in range(6):
        a[r] = b[r]
        tau[r] = thrust[r]
    for k in range(6, nv):
        a[k] = a_joints[k - 6]
    for r in range(6, nv):
        acc = h[r]
        for k in range(nv):
            acc += M[r, k] * a[k]
        tau[r] = acc
