"""forward/inverse dynamics and per-term derivatives against central differences of the
numpy reference path and of the Kane path (issue 17, item 2; the rule and the step in
derivative_support.py), on every test model and option set, with the current on, in
states whose strips' normal flow crosses zero, and at exact kinks of |u| u."""

from __future__ import annotations

import numpy as np
import pytest
from derivative_support import (
    RTOL,
    check_all,
    kane_differences,
    reference_differences,
    relative_error,
)

from uvms_pin import Fluid, HydroOptions

import models
from conftest import TEST_URDFS
from helpers import random_state

MODELS = [None, *sorted(TEST_URDFS)]
CURRENT = (0.7, -0.5, 0.3)  # [m/s] in W
OPTIONS = {  # the option sets of tests/dynamics/test_compiled_vs_reference.py
    "all": HydroOptions(),
    "face_integral": HydroOptions(cuboid_drag="face_integral", drag_order=5),
    "gauss_lines": HydroOptions(exact_line_drag=False, drag_order=3),
    "added_mass": HydroOptions.only("added_mass"),
    "drag": HydroOptions.only("drag"),
    "buoyancy_gravity": HydroOptions.only("buoyancy", "gravity"),
    "still_water": HydroOptions(current=False),
    "rigid": HydroOptions.rigid(),
}


def _name(name):
    return "bundled" if name is None else name


def _load(name, hydro, current=CURRENT):
    fluid = Fluid(current=current)
    return (models.uvms(name, fluid=fluid, hydro=hydro),
            models.kane(name, fluid=fluid, hydro=hydro))


def _state(uvms, seed, speed=2.0):
    rng = np.random.default_rng(seed)
    q, v, a = random_state(uvms, rng, speed=speed)
    tau = 20.0 * rng.normal(size=uvms.nv)
    return q, v, a, tau


def _spinning_state(uvms, seed):
    """The vehicle turning at 1.5 rad/s about a slanted axis through its origin while
    drifting at 0.1 m/s: the normal flow of its strips (and the links') changes sign
    along them."""
    q, _, a, tau = _state(uvms, seed)
    v = np.zeros(uvms.nv)
    v[:3] = [0.1, -0.05, 0.02]
    v[3:6] = 1.5 * np.array([0.3, -0.4, 0.866]) / np.linalg.norm([0.3, -0.4, 0.866])
    v[6:] = 0.5
    return q, v, a, tau


@pytest.mark.slow
@pytest.mark.parametrize("option", sorted(OPTIONS))
@pytest.mark.parametrize("name", MODELS, ids=_name)
def test_derivatives_match_the_reference_path(name, option):
    uvms, _ = _load(name, OPTIONS[option])
    for seed, make in ((17, _state), (18, _spinning_state)):
        q, v, a, tau = make(uvms, seed)
        check_all(uvms, reference_differences(uvms, q, v, a, tau), q, v, a, tau,
                  f"{_name(name)}/{option}/state {seed}")


KANE_CASES = [(name, "all") for name in MODELS] + [
    (None, option) for option in ("added_mass", "drag", "buoyancy_gravity", "still_water",
                                  "rigid")]


@pytest.mark.slow
@pytest.mark.parametrize(("name", "option"), KANE_CASES,
                         ids=[f"{_name(n)}-{o}" for n, o in KANE_CASES])
def test_derivatives_match_the_kane_path(name, option):
    uvms, kane = _load(name, OPTIONS[option])
    q, v, a, tau = _spinning_state(uvms, 21) if option == "all" else _state(uvms, 22)
    check_all(uvms, kane_differences(kane, uvms.model, q, v, a, tau), q, v, a, tau,
              f"kane {_name(name)}/{option}")


VARIANTS = {  # the other models of the cross-validation suite (tests/cross_validation)
    "bundled_claw_kept": (None, {"locked_joints": ()}, HydroOptions()),
    "bundled_claw_at_0.5": (None, {"locked_joints": ("claw",), "lock_positions": {"claw": 0.5}},
                            HydroOptions()),
    "branched_locked": ("branched", {"locked_joints": ("left_extend", "right_roll"),
                                     "lock_positions": {"left_extend": 0.1, "right_roll": 1.3}},
                        HydroOptions()),
    **{f"{_name(n)}_face_integral": (n, {}, HydroOptions(cuboid_drag="face_integral"))
       for n in (None, "arm6", "branched", "shapes")},
    **{f"{_name(n)}_gauss_lines": (n, {}, HydroOptions(exact_line_drag=False))
       for n in (None, "shapes")},
}


@pytest.mark.slow
@pytest.mark.parametrize("variant", sorted(VARIANTS))
def test_derivatives_on_the_cross_validation_variants(variant):
    """Locked joints, the face-integral cuboid and Gauss-Legendre lines, against both
    paths, at the spinning state with the current on."""
    name, kwargs, hydro = VARIANTS[variant]
    fluid = Fluid(current=CURRENT)
    uvms = models.uvms(name, fluid=fluid, hydro=hydro, **kwargs)
    kane = models.kane(name, fluid=fluid, hydro=hydro, **kwargs)
    q, v, a, tau = _spinning_state(uvms, 23)
    check_all(uvms, reference_differences(uvms, q, v, a, tau), q, v, a, tau, variant)
    check_all(uvms, kane_differences(kane, uvms.model, q, v, a, tau), q, v, a, tau,
              f"kane {variant}")


def _one_sided(f, q, v, direction, step):
    """``(f(x + s d) - f(x)) / s`` for s = +step and -step, d a velocity direction."""
    f0 = f(q, v)
    return [(f(q, v + s * direction) - f0) / s for s in (step, -step)]


@pytest.mark.parametrize("name", ["shapes", "damped", None], ids=_name)
def test_derivatives_at_an_exact_kink_are_finite_and_one_sided(name):
    """Still water, the vehicle at rest: the normal flow of every vehicle strip is exactly
    0 (a kink of |u| u); the joints turn (or not: complete rest), so the first link's
    flow vanishes at its joint axis. The derivatives there are finite, and the drag's
    derivative by each vehicle speed equals both one-sided differences of step h to their
    own error ``10 h S_k`` (S_k: the size of the drag's second derivative along e_k, the
    largest entry of column k of dQ/dv at 1 m/s or 1 rad/s along e_k)."""
    uvms = models.uvms(name, hydro=HydroOptions(current=False))
    rng = np.random.default_rng(5)
    q, _, a = random_state(uvms, rng)
    step = 1e-7

    def drag(qs, vs):
        return uvms.reference_terms(qs, vs, a)[2]["drag"]

    for joints in (0.0, 0.8):
        v = np.zeros(uvms.nv)
        v[6:] = joints
        for term, (dq, dv, da) in uvms.hydro_generalized_forces_derivatives(q, v, a).items():
            assert all(np.all(np.isfinite(m)) for m in (dq, dv, da)), term
        _, dv, _ = uvms.hydro_generalized_forces_derivatives(q, v, a)["drag"]
        assert all(np.all(np.isfinite(m))
                   for m in uvms.forward_dynamics_derivatives(q, v, np.zeros(uvms.nv)))
        for k in range(6):  # the vehicle's speeds: across the kink of its strips
            e = np.zeros(uvms.nv)
            e[k] = 1.0
            S = np.abs(uvms.hydro_generalized_forces_derivatives(q, v + e, a)["drag"][1][:, k])
            tol = 10.0 * step * S.max()
            for side in _one_sided(drag, q, v, e, step):
                assert np.all(np.abs(dv[:, k] - side) <= tol), (k, dv[:, k], side, tol)


@pytest.mark.parametrize("name", MODELS, ids=_name)
def test_the_rule_rejects_a_row_off_by_1e_5(name):
    """The rule is tight enough to see a small error: da/dq and da/dv with the vehicle's
    first row or the last joint's row scaled by 1 + 1e-5 fail it."""
    uvms, _ = _load(name, OPTIONS["all"])
    q, v, a, tau = _state(uvms, 17)
    forward, _, _, sizes = reference_differences(uvms, q, v, a, tau)
    for J, F in zip(uvms.forward_dynamics_derivatives(q, v, tau)[:2], forward[:2]):
        assert relative_error(J, F, sizes["forward"]) <= RTOL
        for row in (0, uvms.nv - 1):
            wrong = J.copy()
            wrong[row] *= 1.0 + 1e-5
            assert relative_error(wrong, F, sizes["forward"]) > RTOL, row
