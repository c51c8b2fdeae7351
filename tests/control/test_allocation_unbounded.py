"""Unbounded thrusters (a UUV Simulator plugin without clamp or thrust limits): the bank,
the compiled allocation and the thruster-actuated simulator take +-inf limits."""

from __future__ import annotations

import math

import numpy as np
import pytest
from uuv_plugin_files import rotor, thruster_plugin, vehicle

from uvms_pin import UVMS
from uvms_pin.control import allocate
from uvms_pin.errors import StateError
from uvms_pin.readers.thrusters import ThrusterBank, ThrusterError, ThrusterSpec, thruster_xml
from uvms_pin.sim import Simulator
from uvms_pin.sim.step_derivatives import thrust_slopes

# eight rotors: surge/sway pairs and four heave rotors (full rank)
LAYOUT = [("0 0.3 0", "1 0 0"), ("0 -0.3 0", "1 0 0"), ("0.4 0 0", "0 1 0"),
          ("-0.4 0 0", "0 1 0"), ("0 0.3 0", "0 0 1"), ("0 -0.3 0", "0 0 1"),
          ("0.4 0 0", "0 0 1"), ("-0.4 0 0", "0 0 1")]


def rov(limits: dict[int, str] | None = None) -> UVMS:
    limits = limits or {}
    parts = [rotor(f"t{k}", xyz=xyz, axis=axis) for k, (xyz, axis) in enumerate(LAYOUT)]
    parts += [thruster_plugin(f"t{k}", k, limits.get(k, "")) for k in range(len(LAYOUT))]
    return UVMS.from_urdf_text(vehicle(*parts))


def test_the_bank_passes_forces_through_infinite_limits():
    free = ThrusterSpec("a", "base", (0, 0, 0), (1, 0, 0), -math.inf, math.inf)
    half = ThrusterSpec("b", "base", (0, 0, 0), (1, 0, 0), -10.0, math.inf)
    bank = ThrusterBank([free, half])
    np.testing.assert_array_equal(bank.min_force, [-math.inf, -10.0])
    np.testing.assert_array_equal(bank.forces(np.array([-1e12, -1e12])), [-1e12, -10.0])
    np.testing.assert_array_equal(bank.commands(np.array([5e11, 5e11])), [5e11, 5e11])
    np.testing.assert_array_equal(thrust_slopes((free, half), np.array([1e9, -20.0])), [1, 0])
    with pytest.raises(ThrusterError, match="unbounded"):
        thruster_xml(free)
    with pytest.raises(ThrusterError, match="min_thrust_cmd must be a number"):
        ThrusterSpec("c", "base", (0, 0, 0), (1, 0, 0), math.inf, math.inf)
    with pytest.raises(ThrusterError, match="max_thrust_cmd must be a number"):
        ThrusterSpec("c", "base", (0, 0, 0), (1, 0, 0), 0.0, math.nan)


def test_allocation_of_unbounded_thrusters_is_the_least_force_solution():
    uvms = rov()
    assert all(not s.bounded for s in uvms.thrusters)
    T = uvms.thruster_matrix(uvms.neutral())
    w = np.array([3000.0, -2000.0, 1500.0, 400.0, -800.0, 250.0])  # far beyond any real one
    result = allocate(uvms, w)
    # the minimum-norm solution, to the regularization's relative 1e-9 amplified by the
    # condition number of T^T T + eps I (~1e9 with two spare thrusters): 1e-6
    np.testing.assert_allclose(result.forces, np.linalg.pinv(T) @ w, rtol=1e-6)
    np.testing.assert_allclose(result.wrench, w, rtol=1e-8)
    assert not result.saturated and np.all(np.isfinite(result.commands))


def test_a_bounded_thruster_saturates_and_the_unbounded_ones_take_the_rest():
    uvms = rov({0: "<thrustMin>-10</thrustMin><thrustMax>10</thrustMax>"})
    assert uvms.thrusters[0].bounded and not uvms.thrusters[1].bounded
    result = allocate(uvms, np.array([400.0, 0.0, 0.0, 0.0, 0.0, 0.0]))
    assert result.forces[0] == 10.0 and result.at_limit.tolist() == [True] + [False] * 7
    np.testing.assert_allclose(result.wrench[:3], [400.0, 0.0, 0.0], atol=1e-6)


def test_the_thruster_actuated_simulator_takes_unbounded_commands():
    uvms = rov()
    sim = Simulator(uvms, dt=0.01, control_dt=0.01, actuation="thrusters")
    u = np.zeros(len(uvms.thrusters))
    u[:2] = 5e4  # a surge far above any clamp
    tau = sim.generalized_force(u)
    np.testing.assert_allclose(tau[:6], uvms.thruster_matrix(uvms.neutral()) @ u)


def test_a_wrench_too_large_for_the_forces_is_a_state_error():
    uvms = rov()
    assert np.all(np.isfinite(allocate(uvms, [1e307] * 6).forces))
    with pytest.raises(StateError, match=r"^wrench \[1e\+308, .*\] is too large: the thruster "
                                         r"forces that give it overflow \(largest component "
                                         r"1e\+308;"):
        allocate(uvms, [1e308] * 6)
