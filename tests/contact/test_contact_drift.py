"""Constraint drift over 60 s of stepping (issue 31's Done-when): bounded, not growing.

Two 60 s runs at dt = 10 ms, every constraint kind: (1) a closed loop in a 0.3 m/s
current, the gripper welded to the world and a point of the vehicle's stern anchored
(10 degrees of freedom, 9 rows: one moving), driven by sinusoidal joint torques; (2) the
vehicle, heavier than the fluid, on four skids, pushed sideways back and forth above its
friction limit (sliding, stopping, sliding back). The step corrects position errors at
``sqrt(kp)`` = 10 1/s, so the drift settles where the per-step error of the linearized rows
(O(dt^2 |v|^2)) is corrected: O(dt), measured (not in the suite) as a weld error of 2.1e-4
and 1.1e-4 m over 10 s at dt = 10 and 5 ms.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from hydrodynamics import Fluid
from uvms_pin.contact import PlaneContact, PointAnchor, Weld
from uvms_pin.sim.simulator import Simulator

import models

ARM = ("alpha_axis_e", "alpha_axis_d", "alpha_axis_c", "alpha_axis_b")
SKIDS = np.array([(x, y, -0.15) for x in (0.2, -0.2) for y in (0.15, -0.15)])
DT, DURATION = 0.01, 60.0


def _windows(errors):
    """The largest error in each third of the run."""
    return [float(part.max()) for part in np.array_split(np.array(errors), 3)]


@pytest.mark.slow
def test_a_welded_and_anchored_loop_driven_for_60_s_keeps_its_drift_bounded():
    uvms = models.uvms("bluerov2_heavy_alpha5", fluid=Fluid(current=(0.3, 0.0, 0.0)))
    q0 = uvms.neutral()
    q0[7:] = [0.0, 1.5, 1.5, 0.0]
    sim = Simulator(uvms, dt=DT, q0=q0, record_every=0, joint_limits="ignore",
                    contacts=[Weld("alpha_wrist_link"), PointAnchor("vehicle", (-0.2, 0.0, 0.0))])
    model, data = uvms.model, uvms.model.createData()
    pin.framesForwardKinematics(model, data, q0)
    grip, stern = (model.getFrameId(f) for f in ("alpha_wrist_link", "vehicle"))
    point = np.array([-0.2, 0.0, 0.0])  # the stern's point, in the vehicle's frame [m]
    weld_target, anchor_point = pin.SE3(data.oMf[grip]), data.oMf[stern].act(point)  # at q0
    hold = uvms.nonlinear_effects(q0, np.zeros(uvms.nv))
    hold[:6] = 0.0
    phases = np.arange(4.0)
    weld_errors, anchor_errors, moved = [], [], 0.0
    for _ in range(round(DURATION / DT)):
        tau = hold.copy()
        tau[6:] += 0.5 * np.sin(2 * np.pi * 0.2 * sim.t + phases)  # [N m]
        sim.step(tau)
        pin.framesForwardKinematics(model, data, sim.q)
        weld_errors.append(np.abs(pin.log6(weld_target.actInv(data.oMf[grip])).vector).max())
        anchor_errors.append(np.linalg.norm(data.oMf[stern].act(point) - anchor_point))
        moved = max(moved, float(np.abs(sim.q[7:] - q0[7:]).max()))
    assert moved > 0.3  # the loop moves: its joints swing by more than 0.3 rad
    windows = _windows(weld_errors)
    print(f"weld error by thirds [m or rad]: {windows}; anchor {max(anchor_errors):.3g} m")
    assert max(windows) < 5e-4 and windows[2] < 1.2 * windows[1]  # bounded, not growing
    assert max(anchor_errors) < 1e-9  # the stern pivots: its point is kept by the step's exp map


@pytest.mark.slow
def test_skids_sliding_back_and_forth_for_60_s_keep_their_penetration_bounded():
    light = Fluid(rho=500.0)  # the vehicle sinks: (m - rho V) g = 75.5 N on the skids
    rov = models.uvms("bluerov2_heavy_alpha5", fluid=light, locked_joints=ARM)
    q0 = rov.neutral()
    floor = PlaneContact("vehicle", SKIDS, offset=q0[2] - 0.15, mu=0.1)
    sim = Simulator(rov, dt=DT, q0=q0, record_every=0, contacts=[floor])
    hold = rov.nonlinear_effects(q0, np.zeros(rov.nv))
    hold[[0, 1, 2, 5]] = 0.0  # the skids carry the weight; roll and pitch held by the rows
    depths, span = [], [0.0, 0.0]
    for _ in range(round(DURATION / DT)):
        tau = hold.copy()
        tau[1] = 12.0 * np.sin(2 * np.pi * 0.1 * sim.t)  # [N], above mu N = 7.6 N at its peaks
        sim.step(tau)
        R = pin.Quaternion(np.array(sim.q[3:7])).toRotationMatrix()
        depths.append(max(0.0, float((floor.offset - (sim.q[2] + SKIDS @ R[2])).max())))
        span = [min(span[0], sim.q[1]), max(span[1], sim.q[1])]
    assert span[1] - span[0] > 0.05  # it slides (back and forth)
    windows = _windows(depths)
    print(f"skid penetration by thirds [m]: {windows}; slid over {span[1] - span[0]:.3f} m")
    assert max(windows) < 1e-4 and windows[2] < 1.2 * max(windows[1], 1e-7)
