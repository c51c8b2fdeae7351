"""Fin forces (UUV Simulator's FinPlugin.cc + LiftDragModel.cc) against hand values, their
generalized force against virtual work, and simulate with fins.

Hand values from LiftDragModel.cc (commit bfb40cb1): Quadratic lift ``C_L angle u^2``,
drag ``C_D angle^2 u^2`` (lines 127-132); TwoLines ``c q A`` with the two lines and the
negative-stall lift slope cda_stall as written (lines 220-261); lift along
``-normalize(e_z x v)``, drag along ``-v`` (lines 134-138).
"""

from __future__ import annotations

import math
import warnings

import numpy as np
import pinocchio as pin
import pytest
from uuv_plugin_files import QUADRATIC, TWO_LINES, VEHICLE, fin_plugin

from hydrodynamics import Fluid
from uvms_pin import UVMS
from uvms_pin.dynamics.fins import fin_force_L, fin_plane_velocity_L
from uvms_pin.errors import SimulationArgumentError, StateError
from uvms_pin.readers.uuv_fins import QuadraticLiftDrag, TwoLinesLiftDrag
from uvms_pin.sim import simulate

from helpers import random_quaternion

QUAD = QuadraticLiftDrag(lift_constant=2.0, drag_constant=3.0)
TWO = TwoLinesLiftDrag(area=0.5, fluid_density=1000.0, a0=0.05, alpha_stall=0.2, cla=4.0,
                       cla_stall=-1.0, cda=0.5, cda_stall=2.0)


def flow(angle: float, u: float = 2.0) -> np.ndarray:
    return u * np.array([math.cos(angle), math.sin(angle), 0.0])


def by_hand(angle: float, lift: float, drag: float) -> np.ndarray:
    """lift e_l + drag e_d for the flow at ``angle`` (unfolded)."""
    e_l = np.array([math.sin(angle), -math.cos(angle), 0.0])  # -normalize(e_z x v)
    e_d = -np.array([math.cos(angle), math.sin(angle), 0.0])
    return lift * e_l + drag * e_d


@pytest.mark.parametrize("angle", [0.3, -0.3, 1.2, -1.2])
def test_quadratic_force_by_hand_on_both_sides(angle):
    u2 = 4.0
    expected = by_hand(angle, 2.0 * angle * u2, 3.0 * angle**2 * u2)
    np.testing.assert_allclose(fin_force_L(QUAD, flow(angle)), expected, rtol=1e-14, atol=1e-14)


def test_quadratic_force_is_odd_in_the_flow_the_folding_of_a_flow_from_behind():
    for angle in (0.3, -0.7, 1.4):
        np.testing.assert_allclose(fin_force_L(QUAD, -flow(angle)), -fin_force_L(QUAD, flow(angle)),
                                   rtol=1e-14, atol=1e-14)
    np.testing.assert_array_equal(fin_force_L(QUAD, flow(0.0)), np.zeros(3))


@pytest.mark.parametrize(("angle", "cl", "cd"), [
    (0.1, 4.0 * 0.15, 0.5 * 0.15),                                     # no stall
    (-0.1, 4.0 * -0.05, 0.5 * -0.05),                                  # no stall, below 0
    (0.3, 4.0 * 0.2 - 1.0 * 0.15, 0.5 * 0.2 + 2.0 * 0.15),             # stall, positive
    (-0.4, -4.0 * 0.2 + 2.0 * -0.15, -0.5 * 0.2 + 2.0 * -0.15),        # stall: cda_stall lifts
])
def test_two_lines_force_by_hand_with_stall_on_both_sides(angle, cl, cd):
    q_area = 0.5 * 1000.0 * 4.0 * 0.5  # q A at u = 2
    expected = by_hand(angle, cl * q_area, cd * q_area)
    np.testing.assert_allclose(fin_force_L(TWO, flow(angle)), expected, rtol=1e-13, atol=1e-12)


def test_two_lines_folds_alpha_after_the_zero_lift_angle():
    model = TwoLinesLiftDrag(0.5, 1000.0, a0=1.5, alpha_stall=0.2, cla=4.0, cla_stall=-1.0,
                             cda=0.5, cda_stall=2.0)
    alpha = 0.3 + 1.5 - math.pi  # folded into [-pi/2, pi/2]: a negative stall
    cl = -4.0 * 0.2 + 2.0 * (alpha + 0.2)
    cd = -0.5 * 0.2 + 2.0 * (alpha + 0.2)
    expected = by_hand(0.3, cl * 1000.0, cd * 1000.0)
    np.testing.assert_allclose(fin_force_L(model, flow(0.3)), expected, rtol=1e-13)


@pytest.mark.parametrize("model", [QUAD, TWO])
def test_zero_and_tiny_velocities_give_zero_and_finite_forces(model):
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no 0/0 anywhere
        np.testing.assert_array_equal(fin_force_L(model, np.zeros(3)), np.zeros(3))
        tiny = fin_force_L(model, flow(0.4, u=1e-8))
    assert np.all(np.isfinite(tiny)) and np.linalg.norm(tiny) < 1e-12


def test_the_lift_drag_plane_drops_the_normal_component_and_the_current():
    R_WL = pin.rpy.rpyToMatrix(0.3, -0.2, 0.8)
    n_W = R_WL[:, 2]
    v_O = np.array([1.0, -0.5, 0.3])
    current = np.array([0.2, 0.1, 0.0])
    v_L = fin_plane_velocity_L(R_WL, v_O + 0.7 * n_W, current)
    assert abs(v_L[2]) < 1e-15
    np.testing.assert_allclose(v_L[:2], (R_WL.T @ (v_O - current))[:2], rtol=1e-14)


FIN_ARM = (VEHICLE
           + '<link name="arm"><inertial><mass value="2"/><inertia ixx="0.1" ixy="0" ixz="0" '
           'iyy="0.1" iyz="0" izz="0.1"/></inertial><collision><geometry><cylinder '
           'radius="0.05" length="0.4"/></geometry></collision></link>'
           '<joint name="shoulder" type="revolute"><parent link="base"/><child link="arm"/>'
           '<origin xyz="0.6 0 0" rpy="0 0.4 0"/><axis xyz="0 1 0"/>'
           '<limit lower="-2" upper="2" effort="10" velocity="1"/></joint>'
           '<link name="fin0"><inertial><origin xyz="0.05 0.01 0"/><mass value="0.01"/>'
           '<inertia ixx="1e-6" ixy="0" ixz="0" iyy="1e-6" iyz="0" izz="1e-6"/></inertial>'
           '<collision><geometry><sphere radius="0.01"/></geometry></collision></link>'
           '<joint name="fin0_joint" type="revolute"><parent link="arm"/><child link="fin0"/>'
           '<origin xyz="0 0.1 0.2" rpy="0.5 0 0.2"/><axis xyz="0 0 1"/>'
           '<limit lower="-1" upper="1" effort="0" velocity="0"/></joint>')


def fin_arm(liftdrag_model: str = "quadratic") -> UVMS:
    """A vehicle with an arm and a fin on the arm, in a current."""
    text = ('<?xml version="1.0"?>\n<robot name="finarm">' + FIN_ARM
            + fin_plugin("fin0", 0, TWO_LINES if liftdrag_model == "two" else QUADRATIC)
            + "</robot>")
    return UVMS.from_urdf_text(text, fluid=Fluid(current=(0.3, -0.2, 0.1)))


@pytest.mark.parametrize("kind", ["quadratic", "two"])
def test_the_generalized_force_is_the_virtual_work_of_the_force_at_the_center_of_mass(kind):
    uvms = fin_arm(kind)
    rng = np.random.default_rng(7)
    q = uvms.neutral()
    q[:3] = rng.uniform(-1, 1, 3)
    q[3:7] = random_quaternion(rng)
    q[7] = 0.6
    v = rng.normal(size=uvms.nv)
    angle = 0.35
    tau = uvms.fin_generalized_force(q, v, [angle])
    model, data = uvms.model, uvms.model.createData()
    fid = model.getFrameId("fin0", pin.BODY)
    R = pin.exp3(np.array([0.0, 0.0, angle]))  # the fin's rotation about its axis
    com = np.array([0.05, 0.01, 0.0])

    def pose(qq):
        pin.framesForwardKinematics(model, data, qq)
        return data.oMf[fid].copy()

    # the fin origin's world velocity by a central difference along q (+) v t
    h = 1e-6
    v_O = (pose(pin.integrate(model, q, v * h)).translation
           - pose(pin.integrate(model, q, -v * h)).translation) / (2 * h)
    oMf = pose(q)
    R_WL = oMf.rotation @ R
    F_W = R_WL @ fin_force_L(uvms.fins[0].lift_drag,
                              fin_plane_velocity_L(R_WL, v_O, uvms.fluid.current))
    # virtual work: tau_k = F_W . dP/dq_k, P the center of mass of the turned fin
    expected = np.empty(uvms.nv)
    for k in range(uvms.nv):
        dq = np.zeros(uvms.nv)
        dq[k] = h
        P = [pose(pin.integrate(model, q, s * dq)).act(R @ com) for s in (1.0, -1.0)]
        expected[k] = F_W @ (P[0] - P[1]) / (2 * h)
    scale = np.linalg.norm(F_W) * 2.0
    np.testing.assert_allclose(tau, expected, rtol=0, atol=1e-7 * scale)
    assert np.abs(tau[6]) > 1e-3 * scale  # the fin on the arm pushes the shoulder too


def test_fin_angles_are_checked():
    uvms = fin_arm()
    with pytest.raises(StateError, match=r"fin_angles"):
        uvms.fin_generalized_force(uvms.neutral(), np.zeros(uvms.nv), [0.1, 0.2])
    with pytest.raises(SimulationArgumentError, match="has no fins"):
        simulate(UVMS.from_urdf(), UVMS.from_urdf().neutral(), None, 0.01, fin_angles=[0.0])


def test_simulate_adds_the_fin_force_at_every_sample_and_holds_it_with_a_controller():
    uvms = fin_arm()
    v0 = np.zeros(uvms.nv)
    v0[0] = 1.5
    law = lambda t, q, v: [0.4 * math.sin(10 * t)]  # noqa: E731
    free = simulate(uvms, uvms.neutral(), v0, 0.1, dt=0.01, fin_angles=law)
    for t, q, v, tau in zip(free.t, free.q, free.v, free.tau):
        np.testing.assert_allclose(tau, uvms.fin_generalized_force(q, v, law(t, q, v)),
                                   rtol=1e-12, atol=1e-12)
    assert np.abs(free.tau).max() > 1.0
    other = simulate(uvms, uvms.neutral(), v0, 0.1, dt=0.01, fin_angles=lambda t, q, v: [0.4])
    assert not np.allclose(other.v[-1], free.v[-1])  # the angles act
    held = simulate(uvms, uvms.neutral(), v0, 0.1, dt=0.01, fin_angles=[0.4],
                    controller=lambda t, q, v: np.full(uvms.nv, 0.5))
    for q, v, tau in zip(held.q[:-1], held.v[:-1], held.tau[:-1]):
        np.testing.assert_allclose(tau, 0.5 + uvms.fin_generalized_force(q, v, [0.4]),
                                   rtol=1e-12, atol=1e-12)


def test_a_large_zero_lift_angle_folds_in_one_step():
    """LD:220-226 folds alpha by pi while |alpha| > pi/2; done at once, as the loop would."""
    from uvms_pin.dynamics.fins import lift_drag_magnitudes

    for a0, expected in ((0.05, 0.35), (7.0, 7.3 - 2 * math.pi), (-7.0, -6.7 + 2 * math.pi)):
        model = TwoLinesLiftDrag(area=0.5, fluid_density=1000.0, a0=a0, alpha_stall=2.0,
                                 cla=4.0, cla_stall=0.0, cda=1.0, cda_stall=0.0)
        lift, _ = lift_drag_magnitudes(model, 0.3, 2.0)
        assert lift == pytest.approx(4.0 * expected * 0.5 * 1000.0 * 4.0 * 0.5, rel=1e-12)
    huge = TwoLinesLiftDrag(area=0.5, fluid_density=1000.0, a0=1e20, alpha_stall=0.2,
                            cla=4.0, cla_stall=0.0, cda=1.0, cda_stall=0.0)
    assert all(math.isfinite(x) for x in lift_drag_magnitudes(huge, 0.3, 2.0))  # no hang


def test_the_fins_see_still_water_when_the_current_is_off():
    from uvms_pin.dynamics.options import HydroOptions

    uvms = fin_arm()  # in a current (0.3, -0.2, 0.1) m/s
    at_rest = uvms.fin_generalized_force(uvms.neutral(), np.zeros(uvms.nv), [0.2])
    assert np.abs(at_rest).max() > 1e-3  # the current pushes a fin at rest
    still = uvms.with_options(hydro=HydroOptions(current=False))
    np.testing.assert_array_equal(
        still.fin_generalized_force(still.neutral(), np.zeros(still.nv), [0.2]), 0.0)


def test_the_simulator_at_the_control_rate_has_the_fins_force_at_every_step():
    """Simulator.step holds u over its period but the fins' force only over each dt."""
    from uvms_pin.sim import Simulator

    uvms = fin_arm()
    v0 = np.zeros(uvms.nv)
    v0[0], v0[2] = 1.5, 0.4
    free = simulate(uvms, uvms.neutral(), v0, 0.2, dt=0.005, fin_angles=[0.3])
    sim = Simulator(uvms, dt=0.005, control_dt=0.05, q0=uvms.neutral(), v0=v0,
                    fin_angles=[0.3])
    for _ in range(4):
        sim.step(np.zeros(uvms.nv))
    change = np.abs(free.v[-1] - v0).max()
    # the force held over each 5 ms step instead of each RK stage: within 1 % of the change
    np.testing.assert_allclose(sim.v, free.v[-1], rtol=0, atol=0.01 * change)
    with pytest.raises(SimulationArgumentError, match="has no fins"):
        Simulator(UVMS.from_urdf(), fin_angles=[0.1])
