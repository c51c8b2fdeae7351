"""The agreement rule can fail: small, physically tiny changes on the arm are caught.

A relative change of 1e-7 in the 0.16 kg wrist link (1.6e-8 kg, 2e-10 of the
system's mass) is far below what a global norm at 1e-9 would see next to the
vehicle's entries; the per-entry rule of uvms_pin.kane.tolerance catches it.
"""

import dataclasses

import numpy as np
import pytest

from hydrodynamics import Fluid, HydroOverride
from uvms_pin.kane import KaneUVMS
from uvms_pin.kane.tolerance import (
    DEFAULT_RTOL,
    acceleration_scale,
    relative_difference,
    relative_differences,
)

import models
from helpers import random_state

CURRENT = Fluid(current=(0.4, 0.9, -0.2))
SPEEDS = ("u", "v", "w", "p", "q", "r")


def perturbed(kane: KaneUVMS, link_name: str, **changes) -> KaneUVMS:
    links = tuple(dataclasses.replace(link, **changes) if link.name == link_name else link
                  for link in kane.tree.links)
    return KaneUVMS(kane.source, dataclasses.replace(kane.tree, links=links), kane.fluid,
                    kane.hydro)


@pytest.fixture(scope="module")
def pair():
    return models.uvms(fluid=CURRENT), models.kane(fluid=CURRENT)


def worst_entry(rel, names):
    index = np.unravel_index(int(np.argmax(rel)), rel.shape)
    return "/".join(names[i] for i in index)


def test_unperturbed_passes(pair, rng):
    pin_uvms, kane = pair
    for _ in range(5):
        q, v, a = random_state(kane, rng, speed=2.0)
        M = kane.mass_matrix_with_scale(q)
        assert relative_difference(pin_uvms.mass_matrix(q), M.value, M.scale) <= DEFAULT_RTOL


def test_tiny_wrist_mass_change_is_caught(pair, rng):
    pin_uvms, kane = pair
    wrist = next(link for link in kane.tree.links if link.name == "wrist_link")
    bad = perturbed(kane, "wrist_link", mass=wrist.mass * (1 + 1e-7))
    names = (*SPEEDS, *kane.joint_names)
    for _ in range(5):
        q, v, _ = random_state(kane, rng, speed=2.0)
        M_pin = pin_uvms.mass_matrix(q)
        M = bad.mass_matrix_with_scale(q)
        # a global norm cannot see it ...
        assert np.max(np.abs(M_pin - M.value)) < 1e-9 * np.max(np.abs(M_pin))
        # ... the per-entry rule does, on an arm entry
        rel = relative_differences(M_pin, M.value, M.scale)
        assert rel.max() > 10 * DEFAULT_RTOL
        assert any(j in worst_entry(rel, names) for j in kane.joint_names)
        # and in the weight of the arm
        gravity = bad.kane_forces(q, v).terms["gravity"]
        pin_gravity = pin_uvms.hydro_generalized_forces(q, v, np.zeros(kane.nv))["gravity"]
        assert relative_difference(pin_gravity, gravity.value, gravity.scale) > DEFAULT_RTOL


def test_tiny_drag_coefficient_change_is_caught(pair, rng):
    pin_uvms, kane = pair
    bad = perturbed(kane, "wrist_link", override=HydroOverride(drag_coefficient=1.1 * (1 + 1e-6)))
    for _ in range(5):
        q, v, a = random_state(kane, rng, speed=2.0)
        drag = bad.kane_forces(q, v, a).terms["drag"]
        pin_drag = pin_uvms.hydro_generalized_forces(q, v, a)["drag"]
        rel = relative_differences(pin_drag, drag.value, drag.scale)
        assert rel[6:].max() > 10 * DEFAULT_RTOL  # on the joints


def test_tiny_inertia_change_changes_accelerations_beyond_tolerance(pair, rng):
    pin_uvms, kane = pair
    wrist = next(link for link in kane.tree.links if link.name == "wrist_link")
    bad = perturbed(kane, "wrist_link", inertia_L=wrist.inertia_L * (1 + 1e-6))
    q, v, _ = random_state(kane, rng, speed=2.0)
    tau = rng.normal(scale=10.0, size=kane.nv)
    M = bad.mass_matrix_with_scale(q)
    h = bad.nonlinear_effects_with_scale(q, v)
    acc = bad.forward_dynamics(q, v, tau)
    scale = acceleration_scale(M.value, M.scale, acc, tau, h.value, h.scale)
    assert relative_difference(pin_uvms.forward_dynamics(q, v, tau), acc, scale) > DEFAULT_RTOL


def test_flipped_munk_sign_is_caught(pair, rng, monkeypatch):
    import uvms_pin.kane.inertia_forces as inertia

    pin_uvms, kane = pair
    q, v, _ = random_state(kane, rng, speed=2.0)
    original = inertia.added_mass_velocity_wrench
    monkeypatch.setattr(inertia, "added_mass_velocity_wrench",
                        lambda M_A, nu: -original(M_A, nu))
    h = kane.nonlinear_effects_with_scale(q, v)
    assert relative_difference(pin_uvms.nonlinear_effects(q, v), h.value, h.scale) > 1e-3


def test_relative_differences_edge_cases():
    np.testing.assert_array_equal(relative_differences([0.0, 1.0], [0.0, 1.0], [0.0, 0.0]),
                                  [0.0, 0.0])
    assert relative_differences([1e-30], [0.0], [0.0])[0] == np.inf
    assert relative_differences([np.nan], [1.0], [1.0])[0] == np.inf
    assert relative_differences([1.0 + 1e-6], [1.0], [1.0])[0] == pytest.approx(0.5e-6)
    assert relative_difference(np.zeros(0), np.zeros(0), np.zeros(0)) == 0.0
