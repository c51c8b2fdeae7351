"""Shared pieces of the derivative checks (issue 17, item 2): finite differences on the
manifold of the numpy reference path and of the Kane path, and the comparison rule.

The rule: every entry of a derivative J agrees with its central difference F to

    |J_ij - F_ij| <= RTOL * s_i,    RTOL = 1e-6,
    s_i = max(max_j |F_ij|, 1e-3 G),

a relative error per row (the wrist's torques are held to wrist-sized numbers, not to
the vehicle's), with a floor for rows that are zero: G is the largest entry of the
quantity's three derivatives (by q, v and the third argument) at that state, so a
derivative that is identically zero (drag by a) is held to the others' scale. The
differences use the step ``FD_STEP`` = 6e-6 (tests/helpers.py): their own error,
``10 (h^2 + eps / h)`` times the function's size (~1e-9 relative), is far below RTOL,
and a wrong derivative is wrong by O(1) relative.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from uvms_pin import UVMS
from uvms_pin.dynamics.options import TERMS
from uvms_pin.kane import KaneUVMS

from helpers import FD_STEP

RTOL = 1e-6


def relative_error(J: np.ndarray, F: np.ndarray, group: float = 0.0) -> float:
    """Largest ``|J - F| / s_i`` (module docstring; ``group`` is G)."""
    J, F = np.asarray(J), np.asarray(F)
    assert J.shape == F.shape, (J.shape, F.shape)
    floor = 1e-3 * max(float(np.abs(F).max()), group) + 1e-300
    scale = np.maximum(np.abs(F).max(axis=1), floor)
    return float((np.abs(J - F) / scale[:, None]).max())


def assert_derivative(label: str, J: np.ndarray, F: np.ndarray, group: float = 0.0,
                      rtol: float = RTOL) -> float:
    """Assert the rule of the module docstring; return the relative error."""
    assert np.all(np.isfinite(J)), f"{label}: non-finite entries"
    err = relative_error(J, F, group)
    if not err <= rtol:
        i, j = np.unravel_index(int(np.argmax(np.abs(J - F))), J.shape)
        raise AssertionError(f"{label}: relative error {err:.3e} > {rtol:g} (worst entry "
                             f"[{i}, {j}]: derivative {J[i, j]!r}, difference {F[i, j]!r})")
    return err


def _jacobians(evaluate, model: pin.Model, q, v, w, step: float = FD_STEP):
    """Central differences of ``evaluate(q, v, w) -> dict`` along ``q (+) dq``, v and w."""
    nv = model.nv
    out: dict[str, list[np.ndarray]] = {}
    for arg in range(3):
        columns: dict[str, list[np.ndarray]] = {}
        for k in range(nv):
            e = np.zeros(nv)
            e[k] = step
            sides = []
            for sign in (1.0, -1.0):
                qs = pin.integrate(model, q, sign * e) if arg == 0 else q
                vs = v + sign * e if arg == 1 else v
                ws = w + sign * e if arg == 2 else w
                sides.append(evaluate(qs, vs, ws))
            for key in sides[0]:
                columns.setdefault(key, []).append((sides[0][key] - sides[1][key]) / (2 * step))
        for key, cols in columns.items():
            out.setdefault(key, []).append(np.stack(cols, axis=1))
    return {key: tuple(mats) for key, mats in out.items()}


def reference_differences(uvms: UVMS, q, v, a, tau):
    """Central differences of the numpy reference path at (q, v, a, tau).

    ``forward``: ``M^-1 (tau - h)`` with tau held, by (q, v, tau); ``inverse``:
    ``M a + h`` by (q, v, a); each term of ``reference_terms`` by (q, v, a). M and h
    are :meth:`UVMS.reference_terms` (projection through the Jacobians). One
    evaluation per perturbation serves all of them; da/dtau = M^-1 and dtau/da = M of
    the reference are exact, not differenced.
    """
    def evaluate(qs, vs, w):
        M, h, forces = uvms.reference_terms(qs, vs, w)
        out = {"inverse": M @ w + h, **{t: forces[t] for t in (*TERMS, "total")}}
        out["forward"] = np.linalg.solve(M, tau - h)
        return out

    fd = _jacobians(evaluate, uvms.model, q, v, a)
    M = uvms.reference_terms(q, v, a)[0]
    forward = (fd["forward"][0], fd["forward"][1], np.linalg.inv(M))
    inverse = (fd["inverse"][0], fd["inverse"][1], M)
    terms = {t: fd[t] for t in (*TERMS, "total")}
    return forward, inverse, terms


def kane_differences(kane: KaneUVMS, model: pin.Model, q, v, a, tau):
    """Central differences of the Kane path (no Pinocchio inside; the perturbed
    configurations are made with Pinocchio's ``integrate``), as
    :func:`reference_differences`."""
    def evaluate(qs, vs, w):
        forces = kane.kane_forces(qs, vs, w)
        out = {"inverse": -(forces.rigid_inertia.value + forces.total.value),
               "total": forces.total.value,
               **{t: forces.terms[t].value for t in TERMS}}
        return out

    def evaluate_forward(qs, vs, w):
        return {"forward": kane.forward_dynamics(qs, vs, tau)}

    fd = _jacobians(evaluate, model, q, v, a)
    nv = model.nv
    step = FD_STEP
    columns = []
    for arg in range(2):
        cols = []
        for k in range(nv):
            e = np.zeros(nv)
            e[k] = step
            plus = (pin.integrate(model, q, e), v) if arg == 0 else (q, v + e)
            minus = (pin.integrate(model, q, -e), v) if arg == 0 else (q, v - e)
            cols.append((kane.forward_dynamics(*plus, tau) - kane.forward_dynamics(*minus, tau))
                        / (2 * step))
        columns.append(np.stack(cols, axis=1))
    M = kane.mass_matrix(q)
    forward = (columns[0], columns[1], np.linalg.inv(M))
    inverse = (fd["inverse"][0], fd["inverse"][1], M)
    terms = {t: fd[t] for t in (*TERMS, "total")}
    return forward, inverse, terms


def check_all(uvms: UVMS, differences, q, v, a, tau, label: str) -> dict[str, float]:
    """Compare the three derivative APIs with ``differences = (forward, inverse, terms)``;
    return the relative error of each matrix."""
    forward, inverse, terms = differences
    errors = {}

    def compare(what: str, names: tuple[str, ...], got, expected) -> None:
        group = max(float(np.abs(F).max()) for F in expected)
        assert len(got) == len(expected) == 3, what
        for name, J, F in zip(names, got, expected):
            errors[f"{what} {name}"] = assert_derivative(f"{label} {what} {name}", J, F, group)

    compare("forward", ("da_dq", "da_dv", "da_dtau"),
            uvms.forward_dynamics_derivatives(q, v, tau), forward)
    compare("inverse", ("dtau_dq", "dtau_dv", "dtau_da"),
            uvms.inverse_dynamics_derivatives(q, v, a), inverse)
    got_terms = uvms.hydro_generalized_forces_derivatives(q, v, a)
    assert set(got_terms) == set(terms), (sorted(got_terms), sorted(terms))
    for term, mats in terms.items():
        compare(term, ("dQ_dq", "dQ_dv", "dQ_da"), got_terms[term], mats)
    return errors
