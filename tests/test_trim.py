"""uvms_pin.trim.equilibrium: the static attitude zeroes the restoring moment about c_G."""

import numpy as np
import pytest

from uvms_pin.trim import TrimError, _attitude_quaternion, equilibrium

import models


@pytest.fixture(scope="module")
def rov():
    return models.uvms("bluerov2_heavy_alpha5")


def _moment_about_cog(uvms, q, c_G):
    g = uvms.restoring_forces(q)  # Fossen sign: minus the applied wrench, about {0}'s origin
    force, moment = -g[:3], -g[3:6]
    return moment - np.cross(c_G, force)


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_restoring_moment_vanishes_at_the_equilibrium(rov, seed):
    rng = np.random.default_rng(seed)
    lo, hi = rov.joint_lower_limits, rov.joint_upper_limits
    joints = rng.uniform(lo + 0.1, hi - 0.1)
    eq = equilibrium(rov, joints)
    q = rov.neutral()
    q[7:] = joints
    q[3:7] = _attitude_quaternion(eq.roll, eq.pitch)
    weight = rov.total_mass * rov.fluid.g
    np.testing.assert_allclose(_moment_about_cog(rov, q, eq.center_of_gravity), 0.0,
                               atol=1e-9 * weight)
    # stable: tilting further in pitch makes a moment that turns it back
    q_tilted = q.copy()
    q_tilted[3:7] = _attitude_quaternion(eq.roll, eq.pitch + 0.05)
    assert _moment_about_cog(rov, q_tilted, eq.center_of_gravity)[1] < 0.0
    assert eq.net_force == pytest.approx(
        rov.fluid.rho * rov.fluid.g * rov.total_volume - weight, rel=1e-9)


def test_depth_drift_balances_the_net_force(rov):
    eq = equilibrium(rov)
    assert eq.net_force > 0 and eq.depth_drift > 0  # slightly positive: it rises slowly
    q = rov.neutral()
    q[3:7] = _attitude_quaternion(eq.roll, eq.pitch)
    from uvms_pin.sim.trajectory import quaternion_to_rotation

    R_WB = quaternion_to_rotation(q[3:7])
    v = np.zeros(rov.nv)
    v[:3] = R_WB.T @ [0.0, 0.0, eq.depth_drift]
    drag_up = -(R_WB @ rov.damping_forces(q, v)[:3])[2]
    assert drag_up + eq.net_force == pytest.approx(0.0, abs=1e-8)


def test_bad_joint_positions(rov):
    with pytest.raises(TrimError, match="joint_positions must be 4 finite numbers"):
        equilibrium(rov, [0.0, 0.0])
