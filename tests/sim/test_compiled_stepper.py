"""The compiled RKMK4 loop equals the Python loop step for step, failures included."""

import numpy as np
import pytest

from uvms_pin import Fluid, HydroOptions, SimulationError
from uvms_pin.sim import QuinticWaypoints, simulate
from uvms_pin.sim import simulate as simulate_module
from uvms_pin.sim.drive import Drive

import models

COMPILED = __import__("importlib").import_module("uvms_pin.sim.loops.compiled")
V0 = np.array([0.3, 0.1, -0.2, 0.5, -0.3, 0.4, 1.0, -0.5, 0.7, 2.0])
THRUST = np.array([40.0, -10.0, 25.0, 3.0, -2.0, 1.0])
MOTION = QuinticWaypoints.back_and_forth([0.6, 0.5, -0.4, 0.8], start=0.05, move_time=0.25)


@pytest.fixture(scope="module")
def uvms():
    return models.uvms(fluid=Fluid(current=(0.4, -0.2, 0.1)))


def _python_loop(monkeypatch):
    monkeypatch.setattr(Drive, "compiled_plan", lambda self: None)


@pytest.mark.parametrize("drive", [
    {},
    {"thrust": THRUST},
    {"motion": MOTION},
    {"motion": MOTION, "thrust": THRUST},
])
def test_compiled_and_python_loops_agree(uvms, monkeypatch, drive):
    compiled = simulate(uvms, uvms.neutral(), V0, 0.8, dt=0.004, output_dt=0.02, **drive)
    _python_loop(monkeypatch)
    python = simulate(uvms, uvms.neutral(), V0, 0.8, dt=0.004, output_dt=0.02, **drive)
    np.testing.assert_array_equal(compiled.t, python.t)
    np.testing.assert_allclose(compiled.q, python.q, rtol=0, atol=1e-12)
    np.testing.assert_allclose(compiled.v, python.v, rtol=0, atol=1e-11)
    np.testing.assert_allclose(compiled.tau, python.tau, rtol=1e-12, atol=1e-9)
    assert np.abs(compiled.v).max() > 0.1  # the run moved


def test_which_runs_are_compiled(uvms):
    def run(**kwargs):
        return Drive(uvms, kwargs.get("controller"), kwargs.get("thrust"),
                     kwargs.get("motion"), 1e3)

    assert run().compiled_plan() is not None
    assert run(thrust=THRUST).compiled_plan() is not None
    assert run(motion=MOTION).compiled_plan() is not None
    assert run(controller=lambda t, q, v: np.zeros(uvms.nv)).compiled_plan() is None
    assert run(thrust=lambda t, q, v: THRUST).compiled_plan() is None

    class Hold:  # any other JointMotion runs the Python loop
        positions = velocities = accelerations = staticmethod(lambda t: np.zeros(4))

    assert run(motion=Hold()).compiled_plan() is None
    tau, thrust, times, points = run(thrust=THRUST).compiled_plan()
    np.testing.assert_array_equal(tau[:6], THRUST)
    assert times.size == 0 and points.shape == (0, 4)


def test_divergence_in_the_compiled_loop_reports_like_the_python_loop(monkeypatch):
    uvms = models.uvms(hydro=HydroOptions(drag=False, buoyancy=False, gravity=False))
    arm_at_rest = QuinticWaypoints([0.0, 1.0], np.zeros((2, 4)))
    kwargs = dict(motion=arm_at_rest, thrust=np.array([0.0, 0.0, 0.0, 0.0, 0.0, 50.0]), dt=0.01,
                  output_dt=0.05, max_speed=5.0)
    with pytest.raises(SimulationError, match="diverged") as compiled:
        simulate(uvms, uvms.neutral(), None, 5.0, **kwargs)
    _python_loop(monkeypatch)
    with pytest.raises(SimulationError, match="diverged") as python:
        simulate(uvms, uvms.neutral(), None, 5.0, **kwargs)
    assert compiled.value.time == python.value.time
    assert str(compiled.value) == str(python.value)
    assert len(compiled.value.trajectory) == len(python.value.trajectory) > 1


def test_long_runs_return_to_python_in_chunks(uvms, monkeypatch):
    monkeypatch.setattr(COMPILED, "CHUNK", 7)
    chunked = simulate(uvms, uvms.neutral(), V0, 0.3, dt=0.005, output_dt=0.3, thrust=THRUST)
    monkeypatch.setattr(COMPILED, "CHUNK", 2000)
    whole = simulate(uvms, uvms.neutral(), V0, 0.3, dt=0.005, output_dt=0.3, thrust=THRUST)
    np.testing.assert_array_equal(chunked.q, whole.q)
    assert simulate_module is simulate
