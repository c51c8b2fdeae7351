"""The contact rows measure what they claim: both vehicles at rest on their four skids."""

import numpy as np
import pytest

from hydrodynamics import Fluid
from uvms_pin.benchmarks import contact_rows as rows
from uvms_pin.contact import PlaneContact
from uvms_pin.readers import bundled_urdf_path
from uvms_pin.sim import Simulator
from uvms_pin.system import UVMS

pytestmark = pytest.mark.xdist_group("bench")


@pytest.fixture(scope="module")
def setup():
    uvms = UVMS.from_urdf(bundled_urdf_path("bluerov2_heavy_alpha5"), fluid=Fluid(rho=500.0),
                          locked_joints=rows.ARM)
    q0 = uvms.neutral()
    q0[2] = -4.0
    return uvms, q0, q0[2] - 0.15


def test_the_timed_vehicle_rests_on_its_four_skids(setup):
    uvms, q0, plane = setup
    sim = Simulator(uvms, dt=rows.DT, q0=q0, record_every=1,
                    contacts=[PlaneContact("vehicle", rows.SKIDS, offset=plane, mu=0.5)])
    for _ in range(round(1.0 / rows.DT) + rows.STEPS):
        sim.step()
    normal = sim.trajectory().constraint_forces["0"][-1, :, 2]
    assert np.all(normal > 1.0)  # all four skids carry weight
    np.testing.assert_allclose(sim.v, 0.0, atol=1e-6)


def test_the_mujoco_peer_rests_on_four_contacts(setup):
    pytest.importorskip("mujoco")
    uvms, q0, plane = setup
    model, data = rows._mujoco_peer(uvms, plane, q0)
    assert data.ncon == 4
    assert np.abs(data.qvel).max() < 1e-6
    assert data.qpos[2] == pytest.approx(q0[2], abs=1e-3)  # the skids on the same plane


def test_the_rows_are_timed_and_judged():
    from uvms_pin.benchmarks.targets import judge

    got = {r["name"]: judge(r) for r in rows.contact_rows(quick=True)}
    row = got["Simulator.step, four contacts"]
    assert row["ratio"] == pytest.approx(row["us"] / row["baseline_us"], rel=1e-9)
    assert row["target"] == "<= 3x" and isinstance(row["met"], bool)
    if "Simulator.step, four contacts vs MuJoCo" in got:
        assert got["Simulator.step, four contacts vs MuJoCo"]["mujoco_contacts"] == 4


def test_the_step_parts_are_timed():
    parts = rows.step_parts(runs=1)
    assert set(parts) >= {"Simulator.step", "_core bias"}
    assert all(us > 0.0 for us in parts.values())
    # the compiled step and its call are a part of the Simulator's step
    assert parts["step_into, warm (the compiled step and its Python call)"] \
        < parts["Simulator.step"]
