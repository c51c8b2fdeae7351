"""Compiled dynamics: Pinocchio (the native core) and the environment kernel fused.

Every function here is numba-compiled and calls the C functions of
:mod:`uvms_pin.native` (``crba`` + ``nonLinearEffects``, Jacobians + ``rnea``, the
sparse Cholesky solve, ``integrate``, the SE(3) tangent map) as external
functions, then :func:`~uvms_pin.dynamics.kernel.evaluate_environment`, with no
Python in between:

* :func:`terms`, :func:`forward`, :func:`inverse`: one state;
* :func:`forward_batch`, :func:`inverse_batch`, :func:`terms_batch`: N states,
  split over the threads, each thread with its own core (``pinocchio::Data``) and
  workspace;
* :func:`rk4_run`: n steps of the RKMK4 method of
  :func:`uvms_pin.sim.integrators.rkmk4_step` for free dynamics under a constant
  generalized force, or for a prescribed quintic-waypoint joint motion with a
  constant thrust (the paper's study), step for step the same arithmetic.

A workspace is one float64 array (:func:`workspace_size`) holding, in order,
``M`` (nv x nv), ``nle``, ``J`` (6 x nv), the joint rotations (njoints x 3 x 3),
translations (njoints x 3) and accelerations (njoints x 6), ``M_add``, ``Q``
(4 x nv), ``h`` and scratch; :func:`views` cuts it.

Status codes returned: :data:`OK`, :data:`BAD_STATE` (q or v not finite, or the
quaternion not unit to 1e-12: the caller checks the state properly and reports
or normalizes), :data:`NOT_POSITIVE_DEFINITE`, :data:`DIVERGED` (rk4_run),
:data:`JOINT_LIMIT` (rk4_run with ``limit_mode=LIMIT_ERROR``),
:data:`NOT_FINITE` (finite inputs whose results overflow: the mass matrix, h, Q,
the acceleration or the force has a non-finite entry; the caller names the input).

Every array argument must be C-contiguous float64 of the right length: the
native core reads them through their data pointers (``.ctypes``). The callers in
:mod:`uvms_pin.dynamics.fast` check that before every call.
"""

from __future__ import annotations

import numpy as np
from numba import njit, prange, types

import uvms_pin.native  # noqa: F401  (makes the core's symbols visible to numba)
from uvms_pin.dynamics.kernel import _mat, _mats, evaluate_environment, hybrid_solve, state_ok

__all__ = [
    "OK",
    "BAD_STATE",
    "NOT_POSITIVE_DEFINITE",
    "DIVERGED",
    "NOT_FINITE",
    "workspace_size",
    "views",
    "terms",
    "forward",
    "inverse",
    "forward_batch",
    "inverse_batch",
    "terms_batch",
    "rk4_run",
    "JOINT_LIMIT",
    "LIMIT_IGNORE",
    "LIMIT_STOP",
    "LIMIT_ERROR",
    "joint_limit_stop",
]

OK, BAD_STATE, NOT_POSITIVE_DEFINITE, DIVERGED, NOT_FINITE = 0, 1, 2, 3, 4
JOINT_LIMIT = 5  # rk4_run with LIMIT_ERROR: the step ended beyond a joint limit
LIMIT_IGNORE, LIMIT_STOP, LIMIT_ERROR = 0, 1, 2  # rk4_run's limit_mode

_vp = types.voidptr
_core_njoints = types.ExternalFunction("uvms_core_njoints", types.intc(_vp))
_crba_nle = types.ExternalFunction("uvms_core_crba_nle", types.void(*(_vp,) * 9))
_inverse = types.ExternalFunction("uvms_core_inverse", types.void(*(_vp,) * 9))
_solve = types.ExternalFunction("uvms_core_solve", types.intc(_vp, _vp, _vp, _vp))
_integrate = types.ExternalFunction("uvms_core_integrate", types.void(_vp, _vp, _vp, _vp))
_tangent6 = types.ExternalFunction("uvms_core_tangent6", types.void(_vp, _vp, _vp))


def workspace_size(nv: int, njoints: int) -> int:
    """Length of one workspace for a model of nv speeds and njoints joints."""
    return 2 * nv * nv + 16 * nv + 18 * njoints


@njit(cache=True, nogil=True)
def views(ws: np.ndarray, nv: int, nj: int) -> tuple:
    """``(M, nle, J, R, p, a, M_add, Q, h, x)``: the parts of a workspace."""
    nv, nj = np.int64(nv), np.int64(nj)
    o = 0
    M = _mat(ws, o, nv, nv)
    o += nv * nv
    nle = ws[o : o + nv]
    o += nv
    J = _mat(ws, o, 6, nv)
    o += 6 * nv
    R = _mats(ws, o, nj, 3, 3)
    o += 9 * nj
    p = _mat(ws, o, nj, 3)
    o += 3 * nj
    a = _mat(ws, o, nj, 6)
    o += 6 * nj
    M_add = _mat(ws, o, nv, nv)
    o += nv * nv
    Q = _mat(ws, o, 4, nv)
    o += 4 * nv
    h = ws[o : o + nv]
    o += nv
    x = ws[o : o + 4 * nv]
    return M, nle, J, R, p, a, M_add, Q, h, x


@njit(cache=True, nogil=True)
def terms(core: int, q: np.ndarray, v: np.ndarray, ws: np.ndarray, floats: np.ndarray,
          ints: np.ndarray) -> int:
    """M (total, symmetric), M_add, Q and h at (q, v) into the workspace."""
    if not state_ok(q, v):
        return BAD_STATE
    M, nle, J, R, p, a, M_add, Q, h, _ = views(ws, ints[2], _core_njoints(core))
    _terms(core, q, v, M, nle, J, R, p, a, M_add, Q, h, floats, ints)
    if not (_finite(M) and _finite(h) and _finite(Q)):
        return NOT_FINITE
    return OK


@njit(cache=True, nogil=True)
def _finite(x: np.ndarray) -> bool:
    """True when every entry of x (any shape) is finite."""
    total = 0.0
    for value in x.flat:
        total += value * 0.0  # NaN for an inf or NaN entry, else 0
    return total == 0.0


@njit(cache=True, nogil=True)
def _terms(core: int, q: np.ndarray, v: np.ndarray, M: np.ndarray, nle: np.ndarray,
           J: np.ndarray, R: np.ndarray, p: np.ndarray, a: np.ndarray, M_add: np.ndarray,
           Q: np.ndarray, h: np.ndarray, floats: np.ndarray, ints: np.ndarray) -> None:
    """:func:`terms` on a workspace already cut into its views (state checked)."""
    _crba_nle(core, q.ctypes, v.ctypes, M.ctypes, nle.ctypes, J.ctypes, R.ctypes, p.ctypes,
              a.ctypes)
    evaluate_environment(R, p, a, J, M, nle, v, floats, ints, M_add, Q, h, True)


@njit(cache=True, nogil=True)
def forward(core: int, q: np.ndarray, v: np.ndarray, tau: np.ndarray, ws: np.ndarray,
            floats: np.ndarray, ints: np.ndarray, a_out: np.ndarray) -> int:
    """``a = M^-1 (tau - h)`` at (q, v) into ``a_out``; the terms stay in ``ws``."""
    for k in range(tau.shape[0]):
        if not np.isfinite(tau[k]):
            return BAD_STATE
    if not state_ok(q, v):
        return BAD_STATE
    nv = ints[2]
    M, nle, J, R, p, a, M_add, Q, h, x = views(ws, nv, _core_njoints(core))
    _terms(core, q, v, M, nle, J, R, p, a, M_add, Q, h, floats, ints)
    if not (_finite(M) and _finite(h) and _finite(Q)):
        return NOT_FINITE
    for k in range(nv):
        x[k] = tau[k] - h[k]
    if _solve(core, M.ctypes, x.ctypes, a_out.ctypes):
        return NOT_POSITIVE_DEFINITE
    if not _finite(a_out):
        return NOT_FINITE
    return OK


@njit(cache=True, nogil=True)
def inverse(core: int, q: np.ndarray, v: np.ndarray, a: np.ndarray, ws: np.ndarray,
            floats: np.ndarray, ints: np.ndarray, tau_out: np.ndarray) -> int:
    """``tau = M a + h`` by RNEA (no mass matrix) into ``tau_out``; Q stays in ``ws``."""
    if not state_ok(q, v):
        return BAD_STATE
    for k in range(a.shape[0]):
        if not np.isfinite(a[k]):
            return BAD_STATE
    nv = ints[2]
    M, nle, J, R, p, a_gf, M_add, Q, h, _ = views(ws, nv, _core_njoints(core))
    _inverse(core, q.ctypes, v.ctypes, a.ctypes, nle.ctypes, J.ctypes, R.ctypes, p.ctypes,
             a_gf.ctypes)
    evaluate_environment(R, p, a_gf, J, M, nle, v, floats, ints, M_add, Q, h, False)
    for k in range(nv):
        tau_out[k] = h[k]
    if not (_finite(tau_out) and _finite(Q)):
        return NOT_FINITE
    return OK


@njit(cache=True, nogil=True, parallel=True)
def forward_batch(cores: np.ndarray, Q: np.ndarray, V: np.ndarray, TAU: np.ndarray,
                  wss: np.ndarray, floats: np.ndarray, ints: np.ndarray,
                  A: np.ndarray, status: np.ndarray) -> None:
    """:func:`forward` for the rows of Q, V, TAU; thread t uses ``cores[t]``, ``wss[t]``."""
    n_threads, n = cores.shape[0], Q.shape[0]
    for t in prange(n_threads):
        for k in range(t * n // n_threads, (t + 1) * n // n_threads):
            status[k] = forward(cores[t], Q[k], V[k], TAU[k], wss[t], floats, ints,
                                A[k])


@njit(cache=True, nogil=True, parallel=True)
def inverse_batch(cores: np.ndarray, Q: np.ndarray, V: np.ndarray, A: np.ndarray,
                  wss: np.ndarray, floats: np.ndarray, ints: np.ndarray,
                  TAU: np.ndarray, status: np.ndarray) -> None:
    """:func:`inverse` for the rows of Q, V, A."""
    n_threads, n = cores.shape[0], Q.shape[0]
    for t in prange(n_threads):
        for k in range(t * n // n_threads, (t + 1) * n // n_threads):
            status[k] = inverse(cores[t], Q[k], V[k], A[k], wss[t], floats, ints,
                                TAU[k])


@njit(cache=True, nogil=True, parallel=True)
def terms_batch(cores: np.ndarray, Q: np.ndarray, V: np.ndarray, wss: np.ndarray,
                floats: np.ndarray, ints: np.ndarray, M_out: np.ndarray,
                H_out: np.ndarray, status: np.ndarray) -> None:
    """:func:`terms` for the rows of Q, V: mass matrices into M_out, h into H_out."""
    n_threads, n = cores.shape[0], Q.shape[0]
    nv = ints[2]
    for t in prange(n_threads):
        ws = wss[t]
        for k in range(t * n // n_threads, (t + 1) * n // n_threads):
            status[k] = terms(cores[t], Q[k], V[k], ws, floats, ints)
            M, _, _, _, _, _, _, _, h, _ = views(ws, nv, _core_njoints(cores[t]))
            M_out[k, :, :] = M
            H_out[k, :] = h


# ---------------------------------------------------------------- RKMK4 stepping
@njit(cache=True, nogil=True)
def _quintic_motion(t: float, times: np.ndarray, points: np.ndarray, pos: np.ndarray,
                    vel: np.ndarray, acc: np.ndarray) -> None:
    """:class:`uvms_pin.sim.motion.QuinticWaypoints` at t (same formulas)."""
    n = points.shape[1]
    if t <= times[0] or t >= times[-1]:
        row = 0 if t <= times[0] else times.shape[0] - 1
        for j in range(n):
            pos[j] = points[row, j]
            vel[j] = 0.0
            acc[j] = 0.0
        return
    k = np.searchsorted(times, t, side="right") - 1
    t0, t1 = times[k], times[k + 1]
    T = t1 - t0
    s = (t - t0) / T
    s2 = s * s
    p = s2 * s * (10.0 - 15.0 * s + 6.0 * s2)
    dp = 30.0 * s2 * (1.0 - 2.0 * s + s2)
    ddp = 60.0 * s * (1.0 - 3.0 * s + 2.0 * s2)
    for j in range(n):
        delta = points[k + 1, j] - points[k, j]
        pos[j] = points[k, j] + p * delta
        vel[j] = dp / T * delta
        acc[j] = ddp / (T * T) * delta


@njit(cache=True, nogil=True)
def _piecewise_motion(t: float, breaks: np.ndarray, rows: np.ndarray, pos: np.ndarray,
                      vel: np.ndarray, acc: np.ndarray) -> None:
    """:class:`uvms_pin.sim.sampled_motion.SampledJointMotion` at t (same formulas).

    ``rows[4 i + k]`` holds the coefficient of ``(t - breaks[i])^(3-k)`` of segment i;
    outside ``[breaks[0], breaks[-1]]`` the joints rest at the end positions.
    """
    n = rows.shape[1]
    last = breaks.shape[0] - 1
    if t <= breaks[0] or t >= breaks[last]:
        i = 0 if t <= breaks[0] else last - 1
        s = 0.0 if t <= breaks[0] else breaks[last] - breaks[last - 1]
        for j in range(n):
            pos[j] = ((rows[4 * i, j] * s + rows[4 * i + 1, j]) * s
                      + rows[4 * i + 2, j]) * s + rows[4 * i + 3, j]
            vel[j] = 0.0
            acc[j] = 0.0
        return
    i = np.searchsorted(breaks, t, side="right") - 1
    s = t - breaks[i]
    for j in range(n):
        c3, c2, c1, c0 = rows[4 * i, j], rows[4 * i + 1, j], rows[4 * i + 2, j], rows[4 * i + 3, j]
        pos[j] = ((c3 * s + c2) * s + c1) * s + c0
        vel[j] = (3.0 * c3 * s + 2.0 * c2) * s + c1
        acc[j] = 6.0 * c3 * s + 2.0 * c2


@njit(cache=True, nogil=True)
def _constrain(t: float, times: np.ndarray, points: np.ndarray, q: np.ndarray, v: np.ndarray,
               scratch: np.ndarray) -> None:
    """Joint part of (q, v) set to the motion at t; its accelerations in scratch[2nd:3nd].

    ``points`` with one row per time: quintic waypoints; with 4 rows per segment
    (``4 (len(times) - 1)``): a piecewise cubic (a sampled motion).
    """
    nd = v.shape[0] - 6
    if points.shape[0] == times.shape[0]:
        _quintic_motion(t, times, points, scratch[:nd], scratch[nd : 2 * nd],
                        scratch[2 * nd : 3 * nd])
    else:
        _piecewise_motion(t, times, points, scratch[:nd], scratch[nd : 2 * nd],
                          scratch[2 * nd : 3 * nd])
    q[7:] = scratch[:nd]
    v[6:] = scratch[nd : 2 * nd]


@njit(cache=True, nogil=True)
def _dynamics(core: int, t: float, q: np.ndarray, v: np.ndarray, tau: np.ndarray,
              thrust: np.ndarray, times: np.ndarray, points: np.ndarray, ws: np.ndarray,
              floats: np.ndarray, ints: np.ndarray, scratch: np.ndarray,
              a_out: np.ndarray) -> int:
    """``f(t, q, v)``: constrain (q, v) in place to the motion (if any), then a."""
    if times.shape[0] == 0:
        return forward(core, q, v, tau, ws, floats, ints, a_out)
    nv = ints[2]
    nd = nv - 6
    acc = scratch[2 * nd : 3 * nd]
    _constrain(t, times, points, q, v, scratch)
    status = terms(core, q, v, ws, floats, ints)
    if status != OK:
        return status
    M, _, _, _, _, _, _, _, h, x = views(ws, nv, _core_njoints(core))
    hybrid_solve(M, h, acc, thrust, a_out, x[:nv])
    if not _finite(a_out):
        return NOT_FINITE
    return OK


@njit(cache=True, nogil=True)
def _tangent(theta: np.ndarray, v: np.ndarray, out: np.ndarray) -> None:
    """``out = v`` with the free-flyer block mapped by ``Jlog6(exp6(theta[:6]))``."""
    out[:] = v
    _tangent6(theta.ctypes, v.ctypes, out.ctypes)


@njit(cache=True, nogil=True)
def rk4_run(core: int, q: np.ndarray, v: np.ndarray, step0: int, h: float, n_steps: int,
            tau: np.ndarray, thrust: np.ndarray, times: np.ndarray, points: np.ndarray,
            max_speed: float, ws: np.ndarray, floats: np.ndarray, ints: np.ndarray,
            lower: np.ndarray | None = None, upper: np.ndarray | None = None,
            events: np.ndarray | None = None, limit_mode: int = 0) -> tuple:
    """Run ``n_steps`` RKMK4 steps from (q, v) at ``t = step0 h``, in place.

    Free dynamics under the constant generalized force ``tau`` when ``times`` is
    empty; otherwise the joints follow the quintic waypoints ``(times, points)`` (one
    row per time) or the piecewise cubic ``(breaks, rows)`` (4 rows per segment, see
    :func:`_piecewise_motion`), and the vehicle the partial dynamics under the
    constant ``thrust``. After each step (q, v) is constrained to the motion and checked like
    :meth:`uvms_pin.sim.simulate._Run.check`.

    Joint limits (free dynamics only; ``lower``, ``upper``: (nv - 6,) [rad or m], +-inf
    for none; ``events``: int8 (n_steps, nv - 6), written with +1 / -1 where a step
    ended beyond the upper / lower limit): with ``limit_mode`` :data:`LIMIT_STOP`,
    :func:`joint_limit_stop` is called once after each step; with
    :data:`LIMIT_ERROR` a step that ends beyond a limit stops the run with
    :data:`JOINT_LIMIT`, (q, v) left at that step's end (beyond the limit) so the
    caller can name the value.

    Returns:
        ``(status, steps_done)``: :data:`OK` after ``n_steps``; otherwise the code
        of the failure in step ``steps_done + 1``, (q, v) left at the last good step.
    """
    nq, nv = q.shape[0], v.shape[0]
    scratch = np.empty(3 * nv)
    q1, v1 = q.copy(), v.copy()
    qs, vs = np.empty(nq), np.empty(nv)
    a1, a2, a3, a4 = np.empty(nv), np.empty(nv), np.empty(nv), np.empty(nv)
    k1, k2, k3, k4 = np.empty(nv), np.empty(nv), np.empty(nv), np.empty(nv)
    half = np.empty(nv)
    for step in range(n_steps):
        t = (step0 + step) * h
        q1[:] = q
        v1[:] = v
        status = _dynamics(core, t, q1, v1, tau, thrust, times, points, ws, floats, ints,
                           scratch, a1)
        if status != OK:
            return status, step
        for k in range(nv):
            k1[k] = h * v1[k]
            half[k] = 0.5 * k1[k]
            vs[k] = v1[k] + 0.5 * h * a1[k]
        _integrate(core, q1.ctypes, half.ctypes, qs.ctypes)
        status = _dynamics(core, t + 0.5 * h, qs, vs, tau, thrust, times, points, ws, floats,
                           ints, scratch, a2)
        if status != OK:
            return status, step
        _tangent(half, vs, k2)
        for k in range(nv):
            k2[k] *= h
            half[k] = 0.5 * k2[k]
            vs[k] = v1[k] + 0.5 * h * a2[k]
        _integrate(core, q1.ctypes, half.ctypes, qs.ctypes)
        status = _dynamics(core, t + 0.5 * h, qs, vs, tau, thrust, times, points, ws, floats,
                           ints, scratch, a3)
        if status != OK:
            return status, step
        _tangent(half, vs, k3)
        for k in range(nv):
            k3[k] *= h
            vs[k] = v1[k] + h * a3[k]
        _integrate(core, q1.ctypes, k3.ctypes, qs.ctypes)
        status = _dynamics(core, t + h, qs, vs, tau, thrust, times, points, ws, floats, ints,
                           scratch, a4)
        if status != OK:
            return status, step
        _tangent(k3, vs, k4)
        for k in range(nv):
            k4[k] *= h
            half[k] = (k1[k] + 2.0 * k2[k] + 2.0 * k3[k] + k4[k]) / 6.0
            vs[k] = v1[k] + h * (a1[k] + 2.0 * a2[k] + 2.0 * a3[k] + a4[k]) / 6.0
        _integrate(core, q1.ctypes, half.ctypes, qs.ctypes)
        # constrain at t + h and check (finite, not too fast), as the Python loop does
        if times.shape[0] != 0:
            _constrain((step0 + step + 1) * h, times, points, qs, vs, scratch)
        speed = 0.0
        for k in range(nv):
            if not np.isfinite(vs[k]):
                return DIVERGED, step
            speed = max(speed, abs(vs[k]))
        for k in range(nq):
            if not np.isfinite(qs[k]):
                return DIVERGED, step
        if speed > max_speed:
            return DIVERGED, step
        # ---- joint limits (the only addition of the control issue; see joint_limit_stop)
        if limit_mode != LIMIT_IGNORE and lower is not None and upper is not None \
                and events is not None:
            if limit_mode == LIMIT_ERROR:
                for j in range(nv - 6):
                    if qs[7 + j] > upper[j] or qs[7 + j] < lower[j]:
                        events[step, j] = 1 if qs[7 + j] > upper[j] else -1
                        q[:] = qs
                        v[:] = vs
                        return JOINT_LIMIT, step
            else:
                status = joint_limit_stop(core, qs, vs, lower, upper, ws, floats, ints,
                                          events[step])
                if status != OK:
                    return status, step
        q[:] = qs
        v[:] = vs
    return OK, n_steps


@njit(cache=True, nogil=True)
def joint_limit_stop(core: int, q: np.ndarray, v: np.ndarray, lower: np.ndarray,
                     upper: np.ndarray, ws: np.ndarray, floats: np.ndarray, ints: np.ndarray,
                     events: np.ndarray) -> int:
    """The inelastic joint stop after one step, in place (spec: ``stop_at_limits``).

    :func:`uvms_pin.sim.joint_limits.stop_at_limits` is the specification; this
    gives the same numbers:

    1. every joint j beyond a limit is clamped onto it (``q[7+j]``) and
       ``events[j]`` set to +1 (upper) or -1 (lower);
    2. when some joint on a limit moves outward (``v[6+j] > 0`` on the upper,
       ``< 0`` on the lower), M is evaluated at the clamped q (:func:`terms`: total
       mass matrix with added mass) and, for the set S of those joints,
       ``v -= M^-1 E lambda`` with ``(E^T M^-1 E) lambda = E^T v`` (``E`` the unit
       columns of S; ``M^-1 e_j`` by the core's sparse Cholesky, the small system
       by Gaussian elimination with partial pivoting), then ``v[6+j] = 0`` for j in S;
    3. step 2 is repeated with the joints on a limit that now move outward added
       to S (at most ``nv - 6`` passes).

    Returns:
        :data:`OK`, or the status of :func:`terms` / :data:`NOT_POSITIVE_DEFINITE`.
    """
    nv = v.shape[0]
    nd = nv - 6
    for j in range(nd):
        x = q[7 + j]
        if x > upper[j]:
            q[7 + j] = upper[j]
            events[j] = 1
        elif x < lower[j]:
            q[7 + j] = lower[j]
            events[j] = -1
    active = np.zeros(nd, dtype=np.bool_)
    have_m = False
    for _ in range(nd):
        grow = False
        for j in range(nd):
            r = v[6 + j]
            if not active[j] and ((q[7 + j] >= upper[j] and r > 0.0)
                                  or (q[7 + j] <= lower[j] and r < 0.0)):
                active[j] = True
                grow = True
        if not grow:
            break
        if not have_m:
            status = terms(core, q, v, ws, floats, ints)
            if status != OK:
                return status
            have_m = True
        M = views(ws, ints[2], _core_njoints(core))[0]
        cols = np.flatnonzero(active) + 6
        k = cols.shape[0]
        minv_e = np.empty((k, nv))  # row i: M^-1 e_cols[i]
        e = np.zeros(nv)
        for i in range(k):
            e[:] = 0.0
            e[cols[i]] = 1.0
            if _solve(core, M.ctypes, e.ctypes, minv_e[i].ctypes):
                return NOT_POSITIVE_DEFINITE
        A = np.empty((k, k))
        b = np.empty(k)
        for i in range(k):
            b[i] = v[cols[i]]
            for m in range(k):
                A[i, m] = minv_e[m, cols[i]]
        lam = np.linalg.solve(A, b)
        for i in range(k):
            for r in range(nv):
                v[r] -= minv_e[i, r] * lam[i]
        for i in range(k):
            v[cols[i]] = 0.0
    return OK
