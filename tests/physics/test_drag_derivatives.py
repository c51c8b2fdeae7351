"""The drag's generalized force against central finite differences in v and q (issue 19).

``Q_drag(q, v)`` is ``UVMS.hydro_generalized_forces(q, v, a)["drag"]``: the strips, the
closed-form lines and the damping law of every body, projected. Its derivatives (the
damping matrix a controller linearizes) have no closed form in the library yet (issue 17
adds them and will reuse :func:`helpers.velocity_jacobian_fd` and
:func:`helpers.configuration_jacobian_fd`); what they must satisfy is exact:

* in v, without current, every law is homogeneous of degree 1 (D_L nu) or 2 (strips,
  lines, u D_LFS nu, Q |nu| nu) in the velocity, so ``(dQ/dv) v = Q(2 v) / 2``;
* for strips (no damping law) ``-dQ/dv = sum_s A_s^T c_s P_s (|w| I + w w^T / |w|) P_s
  A_s`` is symmetric positive semi-definite (A_s the point Jacobian, P_s the projection
  normal to the strip axis, w = P_s A_s v): a wrong moment arm or frame breaks the
  symmetry. This holds for the cuboid's exact face integral, not for the paper's
  two-axis scheme (the default): eq. 40.7 averages each face pair's forces over its two
  strip directions (``force_scale`` 1/2) but not their moments, so its wrench is not a
  sum of point forces ``A^T F`` and its damping matrix is not symmetric (by 2-6 % of its
  largest entry on tests/data/shapes.urdf and arm6.urdf);
* for a single body with a damping law only, ``dQ/dv`` is
  :func:`hydrodynamics.damping.damping_wrench_jacobian` (the body twist is v);
* in q, on the manifold (``uvms.integrate(q, h e_k)``), a uniform current makes the drag
  independent of the vehicle's position (zero columns) and its attitude enter only through
  ``c_B = R_WB^T v_c``: ``dQ/d theta = -(dQ/dv_lin) [c_B]x``.

Tolerances from the step (:func:`helpers.central_difference_tolerance`); the random states
are seeded.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from hydrodynamics.damping import damping_wrench_jacobian
from uvms_pin import UVMS, Fluid, HydroOptions
from uvms_pin.readers import bundled_urdf_path
from uvms_pin.readers.safe_xml import BUNDLED_MODELS

import models
from conftest import DATA
from helpers import (
    FD_STEP,
    central_difference_tolerance,
    configuration_jacobian_fd,
    random_state,
    velocity_jacobian_fd,
)

MODELS = {**{p.stem: p for p in sorted(DATA.glob("*.urdf"))},
          **{f"bundled:{name}": bundled_urdf_path(name) for name in BUNDLED_MODELS}}
CURRENT_W = (0.4, -0.2, 0.1)


def load(name: str, current=(0.0, 0.0, 0.0)) -> UVMS:
    return models.uvms(name.removeprefix("bundled:"), fluid=Fluid(current=current))


def drag(uvms: UVMS):
    zero = np.zeros(uvms.nv)
    return lambda q, v: uvms.hydro_generalized_forces(q, v, zero)["drag"]


def has_damping_law(uvms: UVMS) -> bool:
    return any(row.hydro.has_damping_law for row in uvms.bodies)


def states(uvms: UVMS, n: int = 3, seed: int = 19):
    rng = np.random.default_rng(seed)
    return [random_state(uvms, rng)[:2] for _ in range(n)]


def test_every_model_is_checked():
    assert {"arm6", "branched", "damped", "shapes", "rexrov_uuv", "tethys_gz"} <= set(MODELS)
    assert len([m for m in MODELS if m.startswith("bundled:")]) == len(BUNDLED_MODELS) >= 2


@pytest.mark.parametrize("name", MODELS)
def test_velocity_derivative_along_v_is_the_homogeneity_of_drag(name):
    uvms = load(name)
    f = drag(uvms)
    for q, v in states(uvms):
        J = velocity_jacobian_fd(lambda x, q=q: f(q, x), v)
        expected = 0.5 * f(q, 2.0 * v)
        assert np.linalg.norm(expected) > 1e-3, "the drag must be exercised"
        tol = central_difference_tolerance(FD_STEP, np.abs(J).max() * np.linalg.norm(v))
        np.testing.assert_allclose(J @ v, expected, rtol=0, atol=tol)


@pytest.mark.parametrize("name", [m for m in MODELS if not has_damping_law(load(m))])
def test_strip_drag_damping_matrix_is_symmetric_positive_semidefinite(name):
    uvms = load(name).with_options(hydro=HydroOptions(cuboid_drag="face_integral"))
    f = drag(uvms)
    for q, v in states(uvms):
        D = -velocity_jacobian_fd(lambda x, q=q: f(q, x), v)
        tol = central_difference_tolerance(FD_STEP, np.abs(D).max())
        np.testing.assert_allclose(D, D.T, rtol=0, atol=tol)
        assert np.linalg.eigvalsh(0.5 * (D + D.T)).min() >= -tol
        assert np.abs(D).max() > 1.0  # a real damping matrix, not zero


@pytest.mark.parametrize("name", ["rexrov_uuv", "tethys_gz"])
def test_single_body_damping_law_derivative_is_the_closed_form(name):
    uvms = load(name)
    assert uvms.nv == 6 and has_damping_law(uvms)
    (row,) = list(uvms.bodies)
    h = row.hydro
    assert len(h.strips.r_L) == 0 and len(h.segments.c_L) == 0
    f = drag(uvms)
    for q, v in states(uvms):
        J = velocity_jacobian_fd(lambda x, q=q: f(q, x), v)
        exact = damping_wrench_jacobian(h.linear_damping_L, h.quadratic_damping_L,
                                        h.forward_speed_damping_L, v)
        tol = central_difference_tolerance(FD_STEP, np.abs(exact).max())
        np.testing.assert_allclose(J, exact, rtol=0, atol=tol)


@pytest.mark.parametrize("name", MODELS)
def test_configuration_derivative_on_the_manifold_in_a_current(name):
    uvms = load(name, current=CURRENT_W)
    f = drag(uvms)
    for q, v in states(uvms, n=2):
        J_q = configuration_jacobian_fd(lambda x, v=v: f(x, v), uvms, q)
        J_v = velocity_jacobian_fd(lambda x, q=q: f(q, x), v)
        R_WB = pin.Quaternion(np.asarray(q[3:7])).toRotationMatrix()
        c_B = R_WB.T @ np.asarray(CURRENT_W)
        tol = central_difference_tolerance(FD_STEP, np.abs(J_v).max() * (1 + np.abs(c_B).max()))
        np.testing.assert_allclose(J_q[:, :3], 0.0, rtol=0, atol=tol)
        expected = -J_v[:, :3] @ pin.skew(c_B)
        assert np.abs(expected).max() > 1e-2, "the attitude must matter in a current"
        np.testing.assert_allclose(J_q[:, 3:6], expected, rtol=0, atol=tol)


def test_a_wrong_tangent_fails_the_configuration_check():
    """Differences of the quaternion coordinates (not on the manifold) are not the
    derivative along the twist: the check above would catch them."""
    uvms = load("shapes", current=CURRENT_W)
    f = drag(uvms)
    q, v = states(uvms, n=1)[0]
    naive = []
    for k in range(3, 6):
        e = np.zeros(uvms.nq)
        e[k] = FD_STEP
        plus, minus = q + e, q - e
        plus[3:7] /= np.linalg.norm(plus[3:7])
        minus[3:7] /= np.linalg.norm(minus[3:7])
        naive.append((f(plus, v) - f(minus, v)) / (2 * FD_STEP))
    J_q = configuration_jacobian_fd(lambda x: f(x, v), uvms, q)
    assert np.abs(np.stack(naive, axis=-1) - J_q[:, 3:6]).max() > 1e-2
