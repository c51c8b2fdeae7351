"""gz-sim's Hydrodynamics and Buoyancy systems: conversion by hand, the Tethys, errors.

Hand values follow gz-sim's formulas (gazebosim/gz-sim at commit 93bbf3ed,
src/systems/hydrodynamics/): the applied wrench is ``-(-M_a nu_dot - C nu + D nu)``
(Hydrodynamics.cc:557-591, 623-626) with ``D[i, j] = -L[i, j] - sum_k A[i, j, k] |nu_k|``
(HydrodynamicsUtils.hh:89-113), all in link axes at the link origin.
"""

from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np
import pytest

from hydrodynamics import Fluid
from uvms_pin import UVMS
from uvms_pin.errors import HydroModelError, HydroModelWarning
from uvms_pin.kane import KaneUVMS
from uvms_pin.readers import read_hydro_parameters, read_urdf
from uvms_pin.readers.gz_block import SNAME_FORCES, SNAME_VELOCITIES, gz_added_mass, gz_damping

from helpers import box, link, robot

TETHYS = Path(__file__).resolve().parents[1] / "data" / "tethys_gz.urdf"
TETHYS_ADDED = np.array([-4.876161, -126.324739, -126.324739, 0.0, -33.46, -33.46])
TETHYS_ABS = np.array([-6.2282, -601.27, -601.27, -0.1916, -632.698957, -632.698957])
HYDRO = '<plugin filename="gz-sim-hydrodynamics-system" name="gz::sim::systems::Hydrodynamics">'


def gz_plugin(body: str, link_name: str = "body") -> str:
    return f"<gazebo>{HYDRO}<link_name>{link_name}</link_name>{body}</plugin></gazebo>"


def buoyancy_plugin(body: str) -> str:
    return ('<gazebo><plugin filename="gz-sim-buoyancy-system" '
            f'name="gz::sim::systems::Buoyancy">{body}</plugin></gazebo>')


def gz_damping_force(L, A, nu):
    """gz-sim's applied damping force, written from its formulas (abs terms A[i, j, k])."""
    D = -L - np.einsum("ijk,k->ij", A, np.abs(nu))
    return -(D @ nu)


def project_damping_force(D_L, Q, nu):
    return -(D_L @ nu + (Q * np.abs(nu)[None, :]) @ nu)


# ---------------------------------------------------------------- hand conversions
def test_sname_names_index_rows_and_columns():
    assert SNAME_FORCES.index("n") == 5 and SNAME_VELOCITIES.index("Q") == 4


def test_added_mass_sign():
    Ma = np.diag(TETHYS_ADDED)
    np.testing.assert_array_equal(np.diag(gz_added_mass(Ma)), -TETHYS_ADDED)
    nu_dot = np.arange(1.0, 7.0)
    # gz applies +M_a nu_dot (H:564-565 negated at 623-626); this project -M_A nu_dot
    np.testing.assert_array_equal(-gz_added_mass(Ma) @ nu_dot, Ma @ nu_dot)


def test_converted_damping_force_equals_gz_formula(rng):
    L = -np.abs(rng.normal(size=(6, 6))) - 5.0 * np.eye(6)
    Qabs = -rng.uniform(0.5, 3.0, size=(6, 6))
    A = np.zeros((6, 6, 6))
    for i in range(6):
        for j in range(6):
            A[i, j, j] = Qabs[i, j]
    D_L, Q = gz_damping(L, Qabs)
    for _ in range(5):
        nu = rng.normal(size=6)
        np.testing.assert_allclose(project_damping_force(D_L, Q, nu),
                                   gz_damping_force(L, A, nu), rtol=1e-13, atol=1e-12)


# ---------------------------------------------------------------- the Tethys
@pytest.fixture(scope="module")
def tethys():
    return UVMS.from_urdf(TETHYS)


def test_tethys_added_mass_in_M(tethys):
    row = tethys.bodies["base_link"]
    np.testing.assert_array_equal(row.added_mass_L, np.diag(-TETHYS_ADDED))
    M = tethys.mass_matrix(tethys.neutral())
    M_RB = np.diag([147.8671] * 3 + [3.0, 41.980233, 41.980233])
    np.testing.assert_allclose(M[:6, :6], M_RB + np.diag(-TETHYS_ADDED), rtol=1e-13, atol=1e-9)


def test_tethys_damping(tethys):
    override = tethys.description.links["base_link"].override
    np.testing.assert_array_equal(override.linear_damping, np.zeros((6, 6)))
    np.testing.assert_array_equal(override.quadratic_damping, np.diag(-TETHYS_ABS))
    assert override.linear_damping_forward_speed is None


def test_tethys_is_neutral_in_the_buoyancy_systems_fresh_water(tethys):
    assert tethys.fluid.rho == 1000.0
    row = tethys.bodies["base_link"]
    assert row.volume == pytest.approx(2 * 0.3 * 0.2464451666666667)
    assert tethys.fluid.rho * row.volume == pytest.approx(147.8671, rel=1e-12)


def test_tethys_kane_path_agrees(tethys):
    kane = KaneUVMS.from_urdf(TETHYS)
    q = tethys.neutral()
    np.testing.assert_allclose(kane.mass_matrix(q), tethys.mass_matrix(q), rtol=1e-12)
    assert kane.fluid == tethys.fluid


def test_tethys_sources():
    params = read_hydro_parameters(read_urdf(TETHYS))
    sources = params.links["base_link"].parameter_sources(has_shapes=True)
    assert sources["added_mass"] == "gz block" and sources["damping"] == "gz block"
    assert sources["volume"] == "shape"
    assert params.fluid.rho_source == "gz block <uniform_fluid_density>"


def test_default_current_and_default_density():
    text = robot(link("body", box()), gz_plugin("<xU>-1</xU><default_current>0.1 -0.2 0"
                                                "</default_current>"),
                 buoyancy_plugin(""))
    uvms = UVMS.from_urdf_text(text)
    np.testing.assert_array_equal(uvms.fluid.current, [0.1, -0.2, 0.0])
    assert uvms.fluid.rho == 1000.0  # Buoyancy.cc:540-546
    given = UVMS.from_urdf_text(text, fluid=Fluid(rho=1025.0))  # the file's current stays
    assert given.fluid.rho == 1025.0
    np.testing.assert_array_equal(given.fluid.current, [0.1, -0.2, 0.0])
    still = UVMS.from_urdf_text(text, fluid=Fluid(current=(0, 0, 0)))
    np.testing.assert_array_equal(still.fluid.current, [0.0, 0.0, 0.0])


def test_off_diagonal_added_mass_warns_about_gz_coriolis():
    body = ("<xDotU>-2</xDotU><yDotV>-3</yDotV><nDotR>-1</nDotR><yDotR>-0.1</yDotR>"
            "<nDotV>-0.1</nDotV>")
    with pytest.warns(HydroModelWarning, match=r"Coriolis matrix from the diagonal only"):
        uvms = UVMS.from_urdf_text(robot(link("body", box()), gz_plugin(body)))
    assert uvms.bodies["body"].added_mass_L[1, 5] == 0.1


def test_ignition_filename_is_read():
    text = robot(link("body", box()),
                 '<gazebo><plugin filename="ignition-gazebo-hydrodynamics-system" name="h">'
                 "<link_name>body</link_name><xUabsU>-4</xUabsU></plugin></gazebo>")
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        uvms = UVMS.from_urdf_text(text)
    assert uvms.description.links["body"].override.quadratic_damping[0, 0] == 4.0


# ---------------------------------------------------------------- refused
BAD = {
    "no link_name": (f"<gazebo>{HYDRO}<xU>-1</xU></plugin></gazebo>", r"<link_name> is missing"),
    "cross abs": (gz_plugin("<xRabsQ>-1</xRabsQ>"), r"<xRabsQ> couples \|Q\| with R"),
    "signed quadratic": (gz_plugin("<xUU>-1</xUU>"), r"<xUU> \(a signed quadratic term"),
    "unknown": (gz_plugin("<xU>-1</xU><drag>1</drag>"), r"unknown element <drag>"),
    "current table": (gz_plugin("<xU>-1</xU><lookup_current_x>u</lookup_current_x>"),
                      r"<lookup_current_x>.*not supported"),
    "disable added mass": (gz_plugin("<xDotU>-1</xDotU><disable_added_mass>true"
                                     "</disable_added_mass>"), r"<disable_added_mass> true"),
    "no coefficient": (gz_plugin("<namespace>t</namespace>"), r"gives no hydrodynamic coeff"),
    "twice": (gz_plugin("<xU>-1</xU><xU>-2</xU>"), r"<xU> is given 2 times"),
    "not a number": (gz_plugin("<xU>minus one</xU>"), r"<xU> must be numbers"),
    "not dissipative": (gz_plugin("<xU>3</xU>"), r"link 'body'.*linear_damping"),
    "negative added mass": (gz_plugin("<xDotU>4</xDotU>"), r"added_mass must be positive"),
    "graded": (buoyancy_plugin("<graded_buoyancy><default_density>1000</default_density>"
                               "</graded_buoyancy>"), r"<graded_buoyancy>.*not supported"),
    "enable": (buoyancy_plugin("<enable>tethys</enable>"), r"<enable>.*not supported"),
    "two blocks one link": (gz_plugin("<xU>-1</xU>") + gz_plugin("<yV>-1</yV>"),
                            r"link 'body'.*given in 2 places"),
    "buoyancy engine": ('<gazebo><plugin filename="gz-sim-buoyancy-engine-system" name="b"/>'
                        "</gazebo>", r"looks hydrodynamic"),
}


@pytest.mark.parametrize("case", sorted(BAD))
def test_refused(case):
    block, message = BAD[case]
    with pytest.raises(HydroModelError, match=message) as info:
        UVMS.from_urdf_text(robot(link("body", box()), block))
    assert "\n" not in str(info.value)


def test_tethys_damping_forces_equal_gz_formula(tethys, rng):
    """The loaded Tethys's D v (all paths' drag term) is gz-sim's, by its formula."""
    A = np.zeros((6, 6, 6))
    for i in range(6):
        A[i, i, i] = TETHYS_ABS[i]
    q = tethys.neutral()
    kane = KaneUVMS.from_urdf(TETHYS)
    for _ in range(3):
        v = rng.normal(size=6)
        np.testing.assert_allclose(tethys.damping_forces(q, v),
                                   -gz_damping_force(np.zeros((6, 6)), A, v), rtol=1e-12,
                                   atol=1e-10)
        np.testing.assert_allclose(kane.generalized_forces(q, v, np.zeros(6))["drag"],
                                   -tethys.damping_forces(q, v), rtol=1e-12, atol=1e-10)


def test_tethys_surge_decay_matches_the_closed_form(tethys):
    """Coasting in surge: (m + M_A,uu) du/dt = -Q_uu u |u| (gz-sim's coefficients).

    Neutral, CoB at the CoG, diagonal added mass: pure surge stays pure surge, so
    ``u(t) = u0 / (1 + k u0 t)`` and ``x(t) = ln(1 + k u0 t) / k`` with
    ``k = 6.2282 / (147.8671 + 4.876161)``.
    """
    from uvms_pin.sim import simulate

    u0 = 2.0
    v0 = np.zeros(6)
    v0[0] = u0
    trajectory = simulate(tethys, tethys.neutral(), v0, 10.0, dt=0.01, output_dt=0.5)
    k = 6.2282 / (147.8671 + 4.876161)
    t = trajectory.t
    np.testing.assert_allclose(trajectory.v[:, 0], u0 / (1.0 + k * u0 * t), rtol=1e-8)
    np.testing.assert_allclose(trajectory.q[:, 0], np.log1p(k * u0 * t) / k, rtol=1e-8,
                               atol=1e-10)
    np.testing.assert_allclose(trajectory.v[:, 1:], 0.0, atol=1e-9)
