"""The constraint forces drawn as arrows in the HTML export."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
import umsgpack

from hydrodynamics import Fluid
from uvms_pin.contact import PlaneContact, Weld
from uvms_pin.sim.simulator import Simulator
from uvms_pin.viz.errors import VisualizationError
from uvms_pin.viz.export import record_animation
from uvms_pin.viz.forces import FORCES_PATH

import models

ARM = ("alpha_axis_e", "alpha_axis_d", "alpha_axis_c", "alpha_axis_b")
SKIDS = np.array([(0.2, 0.15, -0.15), (0.2, -0.15, -0.15), (-0.2, 0.15, -0.15),
                  (-0.2, -0.15, -0.15)])


def _tracks(recorded):
    """path -> {track name: values (F, k)} of the recorded animation."""
    commands = [umsgpack.unpackb(p) for p in recorded.recorder.packets]
    (animation,) = [c for c in commands if c["type"] == "set_animation"]
    out = {}
    for item in animation["animations"]:
        out[item["path"]] = {
            t["name"]: np.frombuffer(t["values"].data, dtype="<f4").astype(float)
            for t in item["clip"]["tracks"]}
    return out, commands


@pytest.fixture(scope="module")
def drop():
    """The vehicle (arm locked) dropped 1 cm onto four skids, 1 s."""
    uvms = models.uvms("bluerov2_heavy_alpha5", fluid=Fluid(rho=500.0), locked_joints=ARM)
    q0 = uvms.neutral()
    plane = q0[2] - 0.15 - 0.01
    sim = Simulator(uvms, dt=0.01, q0=q0, record_every=5,
                    contacts=[PlaneContact("vehicle", SKIDS, offset=plane, mu=0.5)])
    for _ in range(100):
        sim.step()
    return uvms, sim.trajectory(), plane


def test_each_skid_gets_an_arrow_along_its_force_from_its_point(drop):
    uvms, traj, plane = drop
    recorded = record_animation(uvms, traj, fps=10.0)
    tracks, commands = _tracks(recorded)
    paths = sorted(p for p in tracks if p.startswith(FORCES_PATH))
    assert paths == [f"{FORCES_PATH}/0_{j}" for j in range(4)]
    assert "constraint forces (arrows, the longest" in recorded.caption
    objects = {c["path"] for c in commands if c["type"] == "set_object"}
    assert f"{FORCES_PATH}/0_0/shaft" in objects and f"{FORCES_PATH}/0_0/head" in objects
    forces = traj.constraint_forces["0"]
    largest = np.linalg.norm(forces, axis=2).max()
    lengths = []
    for j, path in enumerate(paths):
        scale = tracks[path][".scale"].reshape(-1, 3)
        position = tracks[path][".position"].reshape(-1, 3)
        quaternion = tracks[path][".quaternion"].reshape(-1, 4)
        assert scale[0, 1] == pytest.approx(1e-6)  # falling: no force, a point
        # at the end: standing on the plane, the arrow points up, its length |f|
        np.testing.assert_allclose(position[-1, 2], plane, atol=1e-5)
        np.testing.assert_allclose(position[-1, :2], SKIDS[j, :2], atol=1e-3)
        # y turned onto the force (xyzw), which holds the weight within its cone: the
        # four skids' split is indeterminate, the warm-started step keeps its touch-down's
        R = pin.Quaternion(np.array(quaternion[-1], dtype=float)).toRotationMatrix()
        f = forces[-1, j]
        np.testing.assert_allclose(R[:, 1], f / np.linalg.norm(f), atol=1e-3)
        assert f[2] > 0.0 and np.hypot(f[0], f[1]) <= 0.5 * f[2] * (1 + 1e-6)
        assert np.all(scale[:, [0, 2]] == 1.0)  # only the length scales
        lengths.append(scale[-1, 1] / (np.linalg.norm(forces[-1, j]) / largest))
    # one drawn length for the largest force, whatever the skid: the lengths are the forces
    np.testing.assert_allclose(lengths, lengths[0], rtol=1e-5)
    assert 0.05 < lengths[0] < 1.0
    assert recorded.caption.endswith(f"the longest {largest:.3g} N)")


def test_no_arrows_when_asked_or_without_contacts(drop):
    uvms, traj, _ = drop
    tracks, _ = _tracks(record_animation(uvms, traj, fps=10.0, show_forces=False))
    assert not any(p.startswith(FORCES_PATH) for p in tracks)
    free = models.uvms("bluerov2_heavy_alpha5")
    sim = Simulator(free, dt=0.01)
    sim.step()
    tracks, _ = _tracks(record_animation(free, sim.trajectory(), fps=10.0))
    assert not any(p.startswith(FORCES_PATH) for p in tracks)


def test_a_weld_arrow_is_its_force_in_the_world_at_the_frame_origin():
    uvms = models.uvms("bluerov2_heavy_alpha5", fluid=Fluid(current=(0.3, 0.0, 0.0)))
    sim = Simulator(uvms, dt=0.01, contacts=[Weld("vehicle")], record_every=10)
    for _ in range(20):
        sim.step(np.r_[np.zeros(6), uvms.nonlinear_effects(sim.q, np.zeros(uvms.nv))[6:]])
    traj = sim.trajectory()
    tracks, _ = _tracks(record_animation(uvms, traj, fps=10.0))
    quaternion = tracks[f"{FORCES_PATH}/0_0"][".quaternion"].reshape(-1, 4)[-1]
    direction = pin.Quaternion(quaternion[3], *quaternion[:3]).toRotationMatrix()[:, 1]
    f = traj.constraint_forces["0"][-1, :3]  # the vehicle level: LOCAL is W
    np.testing.assert_allclose(direction, f / np.linalg.norm(f), atol=1e-5)


def test_a_damaged_constraint_description_is_refused(drop):
    uvms, traj, _ = drop
    bad = dict(traj.meta)
    bad["constraints"] = [{"index": 0, "kind": "PlaneContact", "frame": "vehicle",
                           "points": [[0.0, 0.0]]}]
    traj.meta, saved = bad, traj.meta
    try:
        with pytest.raises(VisualizationError, match=r"meta constraints\[0\] is not a"):
            record_animation(uvms, traj, fps=10.0)
    finally:
        traj.meta = saved
