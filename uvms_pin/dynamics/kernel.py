"""Compiled kernel: all environment terms and their projection in one pass (numba).

This is the hot path of :class:`uvms_pin.UVMS`. From what Pinocchio's ``crba`` and
``nonLinearEffects`` leave in ``data`` — the joint placements, the LOCAL bias
accelerations ``J_dot v``, the world-frame joint Jacobian, the rigid mass matrix
and ``C v + g``, copied out by the compiled core (:mod:`uvms_pin.native`) — it
forms each body's LOCAL Jacobian, twist and relative twist, evaluates the laws of
:mod:`hydrodynamics` (added mass eq. 40.2, strip drag eqs. 40.3-40.8 and the
damping law of :mod:`hydrodynamics.damping`, buoyancy and gravity eq. 40.9),
accumulates ``J_i^T F_i`` and ``J_i^T M_A,i J_i``, and writes the total mass
matrix and ``h``.

The laws are the formulas of the numpy reference in :mod:`hydrodynamics`, fused
into loops: on arrays this small the per-operation overhead of numpy, not the
arithmetic, is what costs. The loops are shaped for LLVM's vectorizer: the
scratch arrays live on the stack (:func:`_stack_empty`: no allocation, and no
run-time overlap checks against the argument arrays), the column loops of body i
run over ``k < end_i`` without branches, and the strip forces are computed in a
loop of their own before they are summed, in strip order. Every sum keeps the
order of the plain loops, so the results do not depend on the vectorization.
``tests/dynamics/test_kernel.py`` checks the kernel
against the reference (``UVMS.reference_terms``) term by term, and the
cross-validation suite checks it against the Kane formulation.

The model constants travel in two packed arrays (:func:`pack_constants`); the
functions that call Pinocchio and this kernel together, for one state, a batch or
an RK4 run, are in :mod:`uvms_pin.dynamics.compiled`.
"""

from __future__ import annotations

import numpy as np
from numba import njit, types
from numba.extending import intrinsic
from numpy.lib.stride_tricks import as_strided
from numpy.typing import NDArray

from hydrodynamics.line_drag import signed_square_moments
from uvms_pin.dynamics._numba_cache import clear_stale_caches

clear_stale_caches()  # before numba loads anything cached from these sources

__all__ = ["TERM_INDEX", "pack_constants", "state_ok", "evaluate_environment", "hybrid_solve"]

TERM_INDEX = {"added_mass": 0, "drag": 1, "buoyancy": 2, "gravity": 3}
"""Row of each term in the ``Q`` output (applied-force sign)."""

_signed_square_moments = njit(cache=True, nogil=True, error_model="numpy")(
    signed_square_moments)
"""The closed-form line integrals of :mod:`hydrodynamics.line_drag`, compiled."""

_STRIP_CHUNK = 256
"""The kernel takes a body's strips in chunks of at most this many (its stack buffer)."""


def _rows(xyz: NDArray[np.float64]) -> NDArray[np.float64]:
    """Points or directions (m, 3) as their x, then y, then z coordinates (3 m,)."""
    return np.ravel(np.transpose(np.reshape(np.asarray(xyz, dtype=np.float64), (-1, 3))))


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
    segments: NDArray[np.float64],
    segment_start: NDArray[np.int64],
    v_c_W: NDArray[np.float64],
    rho_g: float,
    g: float,
    flags: tuple[bool, bool, bool, bool],
    linear_damping_L: NDArray[np.float64] | None = None,
    quadratic_damping_L: NDArray[np.float64] | None = None,
    forward_speed_damping_L: NDArray[np.float64] | None = None,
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
        segments: The closed-form two-axis lines (:mod:`hydrodynamics.line_drag`) of
            all bodies, body by body, one row each: ``n`` (3), ``c x n`` (3),
            ``a x n`` (3), ``h``, ``k``, force scale; (N_s, 12).
        segment_start: Lines of body i are ``segment_start[i]:segment_start[i+1]``.
        v_c_W: Current in W [m/s] (zeros when off), (3,).
        rho_g: ``rho g`` [N/m^3].
        g: Gravity [m/s^2].
        flags: Added mass, drag, buoyancy, gravity on/off.
        linear_damping_L: D_L of the damping law (:mod:`hydrodynamics.damping`) per
            body, (n, 6, 6); None for zeros.
        quadratic_damping_L: Q of the damping law per body, (n, 6, 6); None for zeros.
        forward_speed_damping_L: D_LFS of the damping law per body, (n, 6, 6); None
            for zeros.

    Returns:
        ``(floats, ints)``: the packed float64 and int64 arrays. The strip points
        and directions are stored by coordinate (all x, then all y, then all z), so
        that the kernel's strip loop reads contiguous arrays. The damping law's
        three matrices of each body follow ``rho g, g`` (D_L, Q, D_LFS, body by
        body, 108 numbers a body), and the ints end with one 0/1 per body: has a
        damping law.
    """
    n, nv = support.shape
    r, e, alpha, beta, coef, scale = strips
    zeros = np.zeros((n, 6, 6))
    damping = np.stack([
        zeros if m is None else np.asarray(m, dtype=np.float64).reshape(n, 6, 6)
        for m in (linear_damping_L, quadratic_damping_L, forward_speed_damping_L)
    ], axis=1)  # (n, 3, 6, 6)
    has_damping = np.any(damping.reshape(n, -1) != 0.0, axis=1)
    floats = np.concatenate([
        np.ravel(R_JL), np.ravel(p_JL), np.ravel(added_mass_L), np.ravel(mass),
        np.ravel(com_L), np.ravel(volume), np.ravel(cob_L), _rows(r), _rows(e),
        np.ravel(alpha), np.ravel(beta), np.ravel(coef), np.ravel(scale), np.ravel(segments),
        np.ravel(v_c_W), [rho_g, g], np.ravel(damping),
    ]).astype(np.float64)
    ints = np.concatenate([
        [n, len(alpha), nv], np.asarray(flags, dtype=np.int64), body_joint, strip_start,
        np.ravel(support), [len(segments)], segment_start, has_damping.astype(np.int64),
    ]).astype(np.int64)
    return floats, ints


@intrinsic
def _stack_empty(typingctx, size):
    """``np.empty(size)`` in the stack frame of the calling function (a numba intrinsic).

    No allocation, and, since the buffer is a local of the compiled function, LLVM
    knows it overlaps none of the argument arrays: the loops that write it or read
    it need no run-time overlap checks before they are vectorized. The array must
    not outlive the call (it is never returned or stored).
    """
    array = types.Array(types.float64, 1, "C")

    def codegen(context, builder, signature, args):
        (n,) = args
        data = builder.alloca(context.get_value_type(types.float64), size=n)
        item = context.get_constant(types.intp, 8)
        out = context.make_array(array)(context, builder)
        context.populate_array(out, data=data, shape=[n], strides=[item], itemsize=item,
                               meminfo=None)
        return out._getvalue()

    return array(types.intp), codegen


@njit(cache=True, nogil=True)
def _mat(a: np.ndarray, start: int, rows: int, cols: int) -> np.ndarray:
    """``a[start : start + rows * cols]`` as a (rows, cols) C-order view.

    The same view as ``reshape`` gives, without its run-time contiguity check (a
    call into numba's helper library, some 30 ns a view: more than a body's
    Jacobian costs here).
    """
    size = a.itemsize
    return as_strided(a[start : start + rows * cols], shape=(rows, cols),
                      strides=(cols * size, size))


@njit(cache=True, nogil=True)
def _mats(a: np.ndarray, start: int, n: int, rows: int, cols: int) -> np.ndarray:
    """``a[start : start + n * rows * cols]`` as an (n, rows, cols) C-order view."""
    size = a.itemsize
    return as_strided(a[start : start + n * rows * cols], shape=(n, rows, cols),
                      strides=(rows * cols * size, cols * size, size))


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

    Body i's LOCAL Jacobian vanishes outside its support; the kernel works on the
    columns ``k < end_i`` (the last supported column + 1), with the unsupported
    columns below ``end_i`` set to zero, so that the column loops have no branch.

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
            ``tau`` that produces ``a``, ``M`` is not touched and ``M_add`` is left
            zero.
    """
    n, n_strips, nv = ints[0], ints[1], ints[2]
    flags = ints[3:7]
    body_joint = ints[7 : 7 + n]
    strip_start = ints[7 + n : 8 + 2 * n]
    support = _mat(ints, 8 + 2 * n, n, nv)
    n_segments = ints[8 + 2 * n + n * nv]
    segment_start = ints[9 + 2 * n + n * nv : 10 + 3 * n + n * nv]
    has_damping = ints[10 + 3 * n + n * nv : 10 + 4 * n + n * nv]
    o = 0
    R_JL = _mats(floats, o, n, 3, 3)
    o += 9 * n
    p_JL = _mat(floats, o, n, 3)
    o += 3 * n
    added = _mats(floats, o, n, 6, 6)
    o += 36 * n
    mass = floats[o : o + n]
    o += n
    com = _mat(floats, o, n, 3)
    o += 3 * n
    volume = floats[o : o + n]
    o += n
    cob = _mat(floats, o, n, 3)
    o += 3 * n
    s_r = floats[o : o + 3 * n_strips]  # all x, then all y, then all z
    o += 3 * n_strips
    s_e = floats[o : o + 3 * n_strips]
    o += 3 * n_strips
    s_alpha = floats[o : o + n_strips]
    o += n_strips
    s_beta = floats[o : o + n_strips]
    o += n_strips
    s_coef = floats[o : o + n_strips]
    o += n_strips
    s_scale = floats[o : o + n_strips]
    o += n_strips
    lines = _mat(floats, o, n_segments, 12)
    o += 12 * n_segments
    vcx, vcy, vcz = floats[o], floats[o + 1], floats[o + 2]
    rho_g, g = floats[o + 3], floats[o + 4]
    o += 5
    damping = _mats(floats, o, 3 * n, 6, 6)  # D_L, Q, D_LFS of body i: rows 3 i .. 3 i + 2
    mass_matrix = with_mass_matrix and flags[0] != 0

    M_add[:, :] = 0.0
    Q[:, :] = 0.0
    # scratch on the stack (8 (12 nv + 6 _STRIP_CHUNK + 42) bytes): J and M_A J (6, nv
    # each), the strip wrenches of a chunk (6, _STRIP_CHUNK), the body wrenches W
    # (4, 6) and three 6-vectors
    ch = _STRIP_CHUNK
    scratch = _stack_empty(12 * nv + 6 * ch + 42)
    J = _mat(scratch, 0, 6, nv)
    MJ = _mat(scratch, 6 * nv, 6, nv)
    D = _mat(scratch, 12 * nv, 6, ch)
    W = _mat(scratch, 12 * nv + 6 * ch, 4, 6)
    nu_r = scratch[12 * nv + 6 * ch + 24 : 12 * nv + 6 * ch + 30]
    rate = scratch[12 * nv + 6 * ch + 30 : 12 * nv + 6 * ch + 36]
    mom = scratch[12 * nv + 6 * ch + 36 :]
    for i in range(n):
        # link pose in W and its bias acceleration: Ad(jMf)^-1 a_j
        j = body_joint[i]
        Rj = R_WJ[j]
        pj = p_WJ[j]
        aj = a_gf_J[j]
        RL = R_JL[i]
        R00 = Rj[0, 0] * RL[0, 0] + Rj[0, 1] * RL[1, 0] + Rj[0, 2] * RL[2, 0]
        R01 = Rj[0, 0] * RL[0, 1] + Rj[0, 1] * RL[1, 1] + Rj[0, 2] * RL[2, 1]
        R02 = Rj[0, 0] * RL[0, 2] + Rj[0, 1] * RL[1, 2] + Rj[0, 2] * RL[2, 2]
        R10 = Rj[1, 0] * RL[0, 0] + Rj[1, 1] * RL[1, 0] + Rj[1, 2] * RL[2, 0]
        R11 = Rj[1, 0] * RL[0, 1] + Rj[1, 1] * RL[1, 1] + Rj[1, 2] * RL[2, 1]
        R12 = Rj[1, 0] * RL[0, 2] + Rj[1, 1] * RL[1, 2] + Rj[1, 2] * RL[2, 2]
        R20 = Rj[2, 0] * RL[0, 0] + Rj[2, 1] * RL[1, 0] + Rj[2, 2] * RL[2, 0]
        R21 = Rj[2, 0] * RL[0, 1] + Rj[2, 1] * RL[1, 1] + Rj[2, 2] * RL[2, 1]
        R22 = Rj[2, 0] * RL[0, 2] + Rj[2, 1] * RL[1, 2] + Rj[2, 2] * RL[2, 2]
        qx, qy, qz = p_JL[i, 0], p_JL[i, 1], p_JL[i, 2]
        px = pj[0] + Rj[0, 0] * qx + Rj[0, 1] * qy + Rj[0, 2] * qz
        py = pj[1] + Rj[1, 0] * qx + Rj[1, 1] * qy + Rj[1, 2] * qz
        pz = pj[2] + Rj[2, 0] * qx + Rj[2, 1] * qy + Rj[2, 2] * qz
        a0, a1, a2, a3, a4, a5 = aj[0], aj[1], aj[2], aj[3], aj[4], aj[5]
        bx = a0 - (qy * a5 - qz * a4)
        by = a1 - (qz * a3 - qx * a5)
        bz = a2 - (qx * a4 - qy * a3)
        # LOCAL Jacobian: J_L = [R^T (J_lin - p x J_ang); R^T J_ang] on the support
        end = nv
        while end > 0 and support[i, end - 1] == 0:
            end -= 1
        for k in range(end):
            lx, ly, lz = J_W[0, k], J_W[1, k], J_W[2, k]
            ax, ay, az = J_W[3, k], J_W[4, k], J_W[5, k]
            ux = lx - (py * az - pz * ay)
            uy = ly - (pz * ax - px * az)
            uz = lz - (px * ay - py * ax)
            J[0, k] = R00 * ux + R10 * uy + R20 * uz
            J[1, k] = R01 * ux + R11 * uy + R21 * uz
            J[2, k] = R02 * ux + R12 * uy + R22 * uz
            J[3, k] = R00 * ax + R10 * ay + R20 * az
            J[4, k] = R01 * ax + R11 * ay + R21 * az
            J[5, k] = R02 * ax + R12 * ay + R22 * az
        for k in range(end):
            if support[i, k] == 0:
                for r in range(6):
                    J[r, k] = 0.0
        # body twist nu = J_L v
        n0 = n1 = n2 = n3 = n4 = n5 = 0.0
        for k in range(end):
            vk = v[k]
            n0 += J[0, k] * vk
            n1 += J[1, k] * vk
            n2 += J[2, k] * vk
            n3 += J[3, k] * vk
            n4 += J[4, k] * vk
            n5 += J[5, k] * vk
        # relative twist and the rate offset of a current fixed in W
        cx = R00 * vcx + R10 * vcy + R20 * vcz
        cy = R01 * vcx + R11 * vcy + R21 * vcz
        cz = R02 * vcx + R12 * vcy + R22 * vcz
        vx, vy, vz = n0 - cx, n1 - cy, n2 - cz
        wx, wy, wz = n3, n4, n5
        MA = added[i]
        if flags[0]:
            # eq. 40.2: -M_A rate - nu_r x* (M_A nu_r)
            nu_r[0], nu_r[1], nu_r[2], nu_r[3], nu_r[4], nu_r[5] = vx, vy, vz, wx, wy, wz
            for r in range(3):
                rate[r] = R_JL[i, 0, r] * bx + R_JL[i, 1, r] * by + R_JL[i, 2, r] * bz
                rate[3 + r] = R_JL[i, 0, r] * a3 + R_JL[i, 1, r] * a4 + R_JL[i, 2, r] * a5
            rate[0] += wy * cz - wz * cy
            rate[1] += wz * cx - wx * cz
            rate[2] += wx * cy - wy * cx
            for r in range(6):
                s1 = 0.0
                s2 = 0.0
                for c in range(6):
                    s1 += MA[r, c] * rate[c]
                    s2 += MA[r, c] * nu_r[c]
                W[0, r] = -s1
                mom[r] = s2
            fx, fy, fz = mom[0], mom[1], mom[2]
            tx, ty, tz = mom[3], mom[4], mom[5]
            W[0, 0] -= wy * fz - wz * fy
            W[0, 1] -= wz * fx - wx * fz
            W[0, 2] -= wx * fy - wy * fx
            W[0, 3] -= (vy * fz - vz * fy) + (wy * tz - wz * ty)
            W[0, 4] -= (vz * fx - vx * fz) + (wz * tx - wx * tz)
            W[0, 5] -= (vx * fy - vy * fx) + (wx * ty - wy * tx)
        if mass_matrix:
            # J^T M_A J, upper triangle, from M_A J
            for r in range(6):
                m0, m1, m2, m3, m4, m5 = MA[r, 0], MA[r, 1], MA[r, 2], MA[r, 3], MA[r, 4], MA[r, 5]
                for k in range(end):
                    MJ[r, k] = (m0 * J[0, k] + m1 * J[1, k] + m2 * J[2, k] + m3 * J[3, k]
                                + m4 * J[4, k] + m5 * J[5, k])
            for ka in range(end):
                if support[i, ka] == 0:
                    continue
                j0, j1, j2 = J[0, ka], J[1, ka], J[2, ka]
                j3, j4, j5 = J[3, ka], J[4, ka], J[5, ka]
                kb = ka  # (a while loop here runs faster than range(ka, end))
                while kb < end:
                    M_add[ka, kb] += (j0 * MJ[0, kb] + j1 * MJ[1, kb] + j2 * MJ[2, kb]
                                      + j3 * MJ[3, kb] + j4 * MJ[4, kb] + j5 * MJ[5, kb])
                    kb += 1
        if flags[1]:
            # eqs. 40.3-40.8: strip forces, U = -(v_r + w x r). Chunk by chunk, each
            # strip's wrench first (a loop without dependences), then the sums in
            # strip order
            f0 = f1 = f2 = f3 = f4 = f5 = 0.0
            for k0 in range(strip_start[i], strip_start[i + 1], ch):
                k1 = min(k0 + ch, strip_start[i + 1])
                rx, ry = s_r[k0:k1], s_r[n_strips + k0 : n_strips + k1]
                rz = s_r[2 * n_strips + k0 : 2 * n_strips + k1]
                ex, ey = s_e[k0:k1], s_e[n_strips + k0 : n_strips + k1]
                ez = s_e[2 * n_strips + k0 : 2 * n_strips + k1]
                alpha, beta = s_alpha[k0:k1], s_beta[k0:k1]
                coef, scale = s_coef[k0:k1], s_scale[k0:k1]
                for k in range(k1 - k0):
                    Ux = -(vx + wy * rz[k] - wz * ry[k])
                    Uy = -(vy + wz * rx[k] - wx * rz[k])
                    Uz = -(vz + wx * ry[k] - wy * rx[k])
                    un = beta[k] * (Ux * ex[k] + Uy * ey[k] + Uz * ez[k])
                    al = alpha[k]
                    ox = al * Ux + un * ex[k]
                    oy = al * Uy + un * ey[k]
                    oz = al * Uz + un * ez[k]
                    cf = coef[k] * np.sqrt(ox * ox + oy * oy + oz * oz)
                    dx, dy, dz = cf * ox, cf * oy, cf * oz
                    sc = scale[k]
                    D[0, k] = sc * dx
                    D[1, k] = sc * dy
                    D[2, k] = sc * dz
                    D[3, k] = ry[k] * dz - rz[k] * dy
                    D[4, k] = rz[k] * dx - rx[k] * dz
                    D[5, k] = rx[k] * dy - ry[k] * dx
                for k in range(k1 - k0):
                    f0 += D[0, k]
                    f1 += D[1, k]
                    f2 += D[2, k]
                    f3 += D[3, k]
                    f4 += D[4, k]
                    f5 += D[5, k]
            # eqs. 40.5-40.7 in closed form (hydrodynamics.line_drag): on line k,
            # u(s) = alpha + beta s with alpha = -(v . n + w . (c x n)), beta = -w . (a x n)
            for k in range(segment_start[i], segment_start[i + 1]):
                s = lines[k]
                alpha_k = -(vx * s[0] + vy * s[1] + vz * s[2] + wx * s[3] + wy * s[4]
                            + wz * s[5])
                beta_k = -(wx * s[6] + wy * s[7] + wz * s[8])
                K0, K1 = _signed_square_moments(alpha_k, beta_k, s[9])
                K0 *= s[10]
                K1 *= s[10]
                fk = s[11] * K0
                f0 += fk * s[0]
                f1 += fk * s[1]
                f2 += fk * s[2]
                f3 += K0 * s[3] + K1 * s[6]
                f4 += K0 * s[4] + K1 * s[7]
                f5 += K0 * s[5] + K1 * s[8]
            if has_damping[i]:
                # the damping law (hydrodynamics.damping): -(D_L nu_r + u_r D_LFS nu_r
                # + Q (|nu_r| nu_r)), Fossen (2011) eqs. 6.57-6.62
                DL, DQ, DF = damping[3 * i], damping[3 * i + 1], damping[3 * i + 2]
                nu_r[0], nu_r[1], nu_r[2], nu_r[3], nu_r[4], nu_r[5] = vx, vy, vz, wx, wy, wz
                for c in range(6):
                    rate[c] = abs(nu_r[c]) * nu_r[c]
                for r in range(6):
                    s1 = 0.0
                    s2 = 0.0
                    s3 = 0.0
                    for c in range(6):
                        s1 += DL[r, c] * nu_r[c]
                        s2 += DF[r, c] * nu_r[c]
                        s3 += DQ[r, c] * rate[c]
                    mom[r] = -(s1 + vx * s2 + s3)
                f0 += mom[0]
                f1 += mom[1]
                f2 += mom[2]
                f3 += mom[3]
                f4 += mom[4]
                f5 += mom[5]
            W[1, 0], W[1, 1], W[1, 2], W[1, 3], W[1, 4], W[1, 5] = f0, f1, f2, f3, f4, f5
        zx, zy, zz = R20, R21, R22  # W's z axis in L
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
        # Q_t += J^T W_t for the terms that are on (W_t is set for those only; the
        # others' rows of Q stay zero)
        for t in range(4):
            if flags[t] == 0:
                continue
            w0, w1, w2, w3, w4, w5 = W[t, 0], W[t, 1], W[t, 2], W[t, 3], W[t, 4], W[t, 5]
            for k in range(end):
                Q[t, k] += (J[0, k] * w0 + J[1, k] * w1 + J[2, k] * w2 + J[3, k] * w3
                            + J[4, k] * w4 + J[5, k] * w5)
    if with_mass_matrix:
        # symmetric totals: M_add from its upper triangle, M = sym(M_RB) + M_add
        for ka in range(nv):
            M[ka, ka] += M_add[ka, ka]
            for kb in range(ka + 1, nv):
                m_ab = M_add[ka, kb]
                M_add[kb, ka] = m_ab
                m_ab += M[ka, kb]
                M[ka, kb] = m_ab
                M[kb, ka] = m_ab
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
