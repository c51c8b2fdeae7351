"""Issue 31's examples (2), (3) and (4) as stepped runs (docs/contact.md), with assertions.

(2) the gripper welded to a fixed handle in a 0.3 m/s current, stepped for 5 s: nothing
moves and the recorded handle wrench is the single state's closed form, minus the fluid,
gravity and buoyancy wrench at the gripper; (3) the wrist turns a valve a quarter turn
against its friction and breakaway while the vehicle keeps station through its thrusters
(the project's allocation); (4) a push against a panel stepped for 2 s: it sticks below
``mu N``, slips above with every pad on its cone.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from hydrodynamics import Fluid
from uvms_pin.contact import Grasp, PlaneContact, Valve, Weld
from uvms_pin.control import Allocator
from uvms_pin.sim.simulator import Simulator

import models

GRIPPER = "alpha_wrist_link"
ARM = ("alpha_axis_e", "alpha_axis_d", "alpha_axis_c", "alpha_axis_b")


def test_a_gripper_welded_to_a_handle_in_a_current_stays_put_carrying_the_fluid_wrench():
    uvms = models.uvms("bluerov2_heavy_alpha5", fluid=Fluid(current=(0.3, 0.0, 0.0)))
    q, rest = uvms.neutral(), np.zeros(uvms.nv)
    model, data = uvms.model, uvms.model.createData()
    grip = model.getFrameId(GRIPPER)
    pin.framesForwardKinematics(model, data, q)
    J = pin.computeFrameJacobian(model, data, q, grip, pin.LOCAL)
    h = uvms.nonlinear_effects(q, rest)
    tau = np.zeros(uvms.nv)  # no thrust; the joints hold the arm and their share
    tau[6:] = h[6:] - J[:, 6:].T @ np.linalg.solve(J[:, :6].T, h[:6])
    Q = uvms.hydro_generalized_forces(q, rest, rest)
    gripper_from_vehicle = data.oMf[grip].inverse() * data.oMi[1]
    closed_form = -gripper_from_vehicle.act(pin.Force(Q["total"][:6])).vector
    sim = Simulator(uvms, dt=0.01, q0=q, record_every=50, contacts=[Weld(GRIPPER)])
    for _ in range(500):
        sim.step(tau)
    traj = sim.trajectory()
    assert np.abs(traj.q - q).max() < 1e-9 and np.abs(traj.v).max() < 1e-9
    np.testing.assert_allclose(traj.constraint_forces["0"], np.tile(closed_form, (11, 1)),
                               atol=1e-9)
    drag = -gripper_from_vehicle.act(pin.Force(Q["drag"][:6])).vector
    assert drag[0] < -3.0  # the current's drag along +x, taken by the handle
    np.testing.assert_allclose(traj.constraint_forces["0"][:, :2], np.tile(drag[:2], (11, 1)),
                               atol=1e-9)


def _turn_valve(station_keeping: bool):
    """Example (3) of docs/contact.md: (trajectory, valve, thrust forces, q0)."""
    uvms = models.uvms("bluerov2_heavy_alpha5")
    q0 = uvms.neutral()
    q0[7:] = [0.0, 1.5, 1.5, 0.0]
    data = uvms.model.createData()
    pin.framesForwardKinematics(uvms.model, data, q0)
    valve = Valve("valve", data.oMf[uvms.model.getFrameId(GRIPPER)], inertia=0.05,
                  friction=1.0, breakaway=1.5)
    sim = Simulator(uvms, dt=0.01, q0=q0, actuation="thrusters",
                    contacts=[Grasp(GRIPPER, "valve")], environment=[valve])
    allocator = Allocator(uvms)
    inertia = np.diag(uvms.mass_matrix(q0))[6:] + valve.inertia
    forces, wrist_error = [], 0.0
    for _ in range(300):
        t, q, v = sim.t, sim.q, sim.v
        R = pin.Quaternion(q[6], q[3], q[4], q[5]).toRotationMatrix()
        f_W = 400.0 * (q0[:3] - q[:3]) - 200.0 * (R @ v[:3])
        m_0 = 100.0 * pin.log3(R.T) - 30.0 * v[3:6]
        g = uvms.restoring_forces(q)
        sol = allocator.allocate(np.concatenate([R.T @ f_W, m_0]) + g[:6], q)
        s = min(t / 2.0, 1.0)
        target = q0[7:] + [0.0, 0.0, 0.0, np.pi / 2 * (10 * s**3 - 15 * s**4 + 6 * s**5)]
        joints = g[6:] + inertia * (400.0 * (target - q[7:]) - 40.0 * v[6:])
        joints[3] += valve.friction if t < 2.0 else 0.0
        wrist_error += (target[3] - q[10]) * sim.control_dt
        joints[3] += inertia[3] * 4000.0 * wrist_error
        commands = sol.commands if station_keeping else np.zeros_like(sol.commands)
        forces.append(sol.forces if station_keeping else np.zeros_like(sol.forces))
        sim.step(np.concatenate([commands, joints]))
    return sim.trajectory(), valve, np.array(forces), q0, uvms


def _excursions(traj, q0):
    rotation = [np.linalg.norm(pin.log3(pin.Quaternion(x[6], *x[3:6]).toRotationMatrix()))
                for x in traj.q]
    return float(np.abs(traj.q[:, :3] - q0[:3]).max()), float(max(rotation))


def test_the_wrist_turns_a_valve_a_quarter_turn_while_the_vehicle_keeps_station():
    traj, valve, forces, q0, uvms = _turn_valve(station_keeping=True)
    theta, speed, friction = (traj.environment[k][:, 0] for k in ("theta", "theta_dot", "friction"))
    moving = np.abs(speed) >= valve.still_speed
    first, last = np.flatnonzero(moving)[[0, -1]]
    # held by its static friction (within the breakaway) until it breaks loose
    assert 0 < first and np.abs(friction[:first]).max() <= valve.breakaway
    assert np.abs(friction[:first]).max() > valve.friction  # it took more than the kinetic
    turning = moving[:-1] & moving[1:]
    assert turning.sum() > 150  # about 1.9 s of turning
    np.testing.assert_array_equal(friction[:-1][turning], -valve.friction)
    assert np.all(np.diff(theta) >= -1e-9)  # one way, no reversal
    assert theta[-1] == pytest.approx(np.pi / 2, abs=0.01) and traj.t[last + 1] < 2.1
    assert np.abs(speed[last + 1:]).max() < valve.still_speed  # held still after the turn
    excursion, rotation = _excursions(traj, q0)
    assert excursion < 0.01 and rotation < np.radians(0.5)
    for spec, column in zip(uvms.thrusters, forces.T, strict=True):
        assert min(spec.curve.thrust) <= column.min() and column.max() <= max(spec.curve.thrust)


@pytest.mark.slow
def test_without_station_keeping_the_valve_turning_moves_the_vehicle_tenfold():
    held, _, _, q0, _ = _turn_valve(station_keeping=True)
    free, _, _, _, _ = _turn_valve(station_keeping=False)
    for kept, drifting in zip(_excursions(held, q0), _excursions(free, q0), strict=True):
        assert drifting > 10 * kept
    assert free.environment["theta"][-1, 0] < np.pi / 2 - 0.2  # the wrist turned the vehicle


@pytest.mark.parametrize("push, slips", [(6.0, False), (10.0, True)])
def test_a_push_against_a_panel_stepped_sticks_below_mu_n_and_slips_on_the_cone_above(push,
                                                                                    slips):
    rov = models.uvms("bluerov2_heavy_alpha5", fluid=Fluid(rho=1000.0), locked_joints=ARM)
    q0 = rov.neutral()
    pads = np.array([(0.3, y, z) for y in (0.15, -0.15) for z in (0.1, -0.1)])
    mu, press = 0.4, 20.0
    panel = PlaneContact("vehicle", pads, normal=(-1.0, 0.0, 0.0), offset=-0.3, mu=mu)
    tau = rov.nonlinear_effects(q0, np.zeros(rov.nv))
    tau[:6] += [press, push, 0.0, 0.0, 0.0, 0.3 * push]
    sim = Simulator(rov, dt=0.01, q0=q0, record_every=10, contacts=[panel])
    for _ in range(200):
        sim.step(tau)
    traj = sim.trajectory()
    f = traj.constraint_forces["0"]
    f_n, f_t = -f[:, :, 0], np.linalg.norm(f[:, :, 1:], axis=2)
    np.testing.assert_allclose(f_n.sum(axis=1), press, atol=5e-3)  # pressed on throughout
    slide = traj.q[:, 1] - q0[1]
    if not slips:
        assert np.abs(slide).max() < 1e-5  # creeps at the ADMM tolerance (1e-6 m/s)
        np.testing.assert_allclose(-f[:, :, 1].sum(axis=1), push, atol=2e-2)
        assert np.all(f_t <= mu * f_n + 1e-6)  # in the cone (the split is indeterminate)
        assert np.all((mu * f_n - f_t).max(axis=1) > 0.1)  # and a pad well inside it
    else:
        assert slide[-1] > 0.05 and np.all(np.diff(slide) > 0.0)
        np.testing.assert_allclose(f_t, mu * f_n, rtol=1e-6)  # every pad on its cone
