"""Shared pieces of the derivative checks (issue 17, item 2): finite differences on the
manifold of the numpy reference path and of the Kane path, and the comparison rule.

The rule: every entry of a derivative J agrees with its central difference F to

    |J_ij - F_ij| <= RTOL * s_i + e_i,    RTOL = 1e-6,
    s_i = max_j |F_ij|,    e_i = central_difference_tolerance(FD_STEP, f_i),

a relative error per row (the wrist's torques are held to wrist-sized numbers, not to
the vehicle's) plus the differences' own error ``e_i = 10 (h^2 + eps / h) f_i``
(tests/helpers.py), f_i the largest |value| of row i over the evaluations, and at
least ``F_FLOOR = 1e-2`` of the quantity's largest: a row that is a sum of cancelling
terms (a joint torque projected from body wrenches, near zero) carries the round-off of
its terms, not of its value. The step ``FD_STEP`` = 6e-6 makes e_i ~ 7e-10 f_i; a
wrong derivative is wrong by O(1) relative (a row off by 1e-5 fails).
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from uvms_pin import UVMS
from uvms_pin.dynamics.options import TERMS
from uvms_pin.kane import KaneUVMS

from helpers import FD_STEP, central_difference_tolerance

RTOL = 1e-6
F_FLOOR = 1e-2


def relative_error(J: np.ndarray, F: np.ndarray, f_size=0.0) -> float:
    """Largest ``|J - F| / (s_i + e_i / RTOL)``: at most RTOL under the rule (module
    docstring; ``f_size``: the |values| of each row (or one number) before the floor)."""
    J, F = np.asarray(J), np.asarray(F)
    assert J.shape == F.shape, (J.shape, F.shape)
    return float(_normalized(J, F, f_size).max())


def _normalized(J: np.ndarray, F: np.ndarray, f_size) -> np.ndarray:
    f = np.broadcast_to(np.asarray(f_size, dtype=float), F.shape[:1])
    own = central_difference_tolerance(FD_STEP, np.maximum(f, F_FLOOR * f.max()))
    scale = np.abs(F).max(axis=1) + own / RTOL + 1e-300
    return np.abs(J - F) / scale[:, None]


def assert_derivative(label: str, J: np.ndarray, F: np.ndarray, f_size=0.0) -> float:
    """Assert the rule of the module docstring; return :func:`relative_error`."""
    assert np.all(np.isfinite(J)), f"{label}: non-finite entries"
    err = relative_error(J, F, f_size)
    if not err <= RTOL:
        i, j = np.unravel_index(int(np.argmax(_normalized(J, F, f_size))), J.shape)
        raise AssertionError(f"{label}: relative error {err:.3e} > {RTOL:g} (worst entry "
                             f"[{i}, {j}]: derivative {J[i, j]!r}, difference {F[i, j]!r})")
    return err


def _jacobians(evaluate, model: pin.Model, q, v, w, sizes: dict, args=(0, 1, 2),
               step: float = FD_STEP):
    """Central differences of ``evaluate(q, v, w) -> dict`` along ``q (+) dq``, v and w
    (the arguments ``args``); ``sizes[key]`` gets the largest |value| of each row over
    the evaluations."""
    nv = model.nv
    out: dict[str, list[np.ndarray]] = {}
    for arg in args:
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
                for key, value in sides[-1].items():
                    sizes[key] = np.maximum(sizes.get(key, 0.0), np.abs(value))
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
    the reference are exact, not differenced. Returns ``(forward, inverse, terms,
    sizes)``, sizes the f_i of each quantity.
    """
    def evaluate(qs, vs, w):
        M, h, forces = uvms.reference_terms(qs, vs, w)
        out = {"inverse": M @ w + h, **{t: forces[t] for t in (*TERMS, "total")}}
        out["forward"] = np.linalg.solve(M, tau - h)
        return out

    sizes: dict[str, np.ndarray] = {}
    fd = _jacobians(evaluate, uvms.model, q, v, a, sizes)
    M = uvms.reference_terms(q, v, a)[0]
    forward = (fd["forward"][0], fd["forward"][1], np.linalg.inv(M))
    inverse = (fd["inverse"][0], fd["inverse"][1], M)
    terms = {t: fd[t] for t in (*TERMS, "total")}
    return forward, inverse, terms, sizes


def kane_differences(kane: KaneUVMS, model: pin.Model, q, v, a, tau):
    """Central differences of the Kane path (no Pinocchio inside; the perturbed
    configurations are made with Pinocchio's ``integrate``), as
    :func:`reference_differences`."""
    def evaluate(qs, vs, w):
        forces = kane.kane_forces(qs, vs, w)
        return {"inverse": -(forces.rigid_inertia.value + forces.total.value),
                "total": forces.total.value, **{t: forces.terms[t].value for t in TERMS}}

    def evaluate_forward(qs, vs, w):
        return {"forward": kane.forward_dynamics(qs, vs, tau)}

    sizes: dict[str, np.ndarray] = {}
    fd = _jacobians(evaluate, model, q, v, a, sizes)
    fd.update(_jacobians(evaluate_forward, model, q, v, tau, sizes, args=(0, 1)))
    M = kane.mass_matrix(q)
    forward = (fd["forward"][0], fd["forward"][1], np.linalg.inv(M))
    inverse = (fd["inverse"][0], fd["inverse"][1], M)
    terms = {t: fd[t] for t in (*TERMS, "total")}
    return forward, inverse, terms, sizes


def check_all(uvms: UVMS, differences, q, v, a, tau, label: str) -> dict[str, float]:
    """Compare the three derivative APIs with ``differences = (forward, inverse, terms,
    sizes)``; return the relative error of each matrix."""
    forward, inverse, terms, sizes = differences
    errors = {}

    def compare(what: str, names: tuple[str, ...], got, expected) -> None:
        assert len(got) == len(expected) == 3, what
        for name, J, F in zip(names, got, expected):
            errors[f"{what} {name}"] = assert_derivative(f"{label} {what} {name}", J, F,
                                                         sizes[what])

    compare("forward", ("da_dq", "da_dv", "da_dtau"),
            uvms.forward_dynamics_derivatives(q, v, tau), forward)
    compare("inverse", ("dtau_dq", "dtau_dv", "dtau_da"),
            uvms.inverse_dynamics_derivatives(q, v, a), inverse)
    got_terms = uvms.hydro_generalized_forces_derivatives(q, v, a)
    assert set(got_terms) == set(terms), (sorted(got_terms), sorted(terms))
    for term, mats in terms.items():
        compare(term, ("dQ_dq", "dQ_dv", "dQ_da"), got_terms[term], mats)
    return errors
