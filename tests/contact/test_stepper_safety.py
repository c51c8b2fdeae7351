"""The constrained steppers' safety: threads, bad arguments, samples that change nothing.

* one stepper with a hatch stepped from two threads gives the serial steps' state (each
  step holds the stepper's lock; the bodies' state is read once per step);
* a bad argument to a stepper's ``step`` (robot-only, compiled or Python, and with a body)
  is a one-line StateError / ContactError, never a NaN or a library's traceback;
* a run observed through ``Simulator.sensors()`` is the run not observed, to the bit (a
  sample of the warm-started compiled step does not replace its warm start).
"""

from __future__ import annotations

import threading

import numpy as np
import pinocchio as pin
import pytest

from hydrodynamics import Fluid
from uvms_pin.contact import ContactError, PlaneContact, Weld
from uvms_pin.contact.environment import Hatch
from uvms_pin.errors import StateError
from uvms_pin.sim.compiled_constrained import constrained_stepper
from uvms_pin.sim.environment_step import EnvironmentStepper
from uvms_pin.sim.simulator import Simulator

import models

ARM = ("alpha_axis_e", "alpha_axis_d", "alpha_axis_c", "alpha_axis_b")
SKIDS = np.array([(0.2, 0.15, -0.15), (0.2, -0.15, -0.15), (-0.2, 0.15, -0.15),
                  (-0.2, -0.15, -0.15)])
HATCH = Hatch("hatch", pin.SE3(np.eye(3), np.array([3.0, 0.0, 0.0])), axis=(1.0, 0.0, 0.0),
              inertia=3.0, mass=10.0, com=(0.0, 0.5, 0.0))


def _vehicle():
    return models.uvms("bluerov2_heavy_alpha5", locked_joints=ARM)


def test_a_stepper_with_a_hatch_from_two_threads_gives_the_serial_steps():
    uvms = _vehicle()
    q0, zero = uvms.neutral(), np.zeros(6)

    def run(threads):
        stepper = EnvironmentStepper(uvms, [], [HATCH], q0, ([0.3], [0.0]))

        def work():
            for _ in range(200 // threads):
                stepper.step(q0, zero, zero, 0.005)

        workers = [threading.Thread(target=work) for _ in range(threads)]
        for worker in workers:
            worker.start()
        for worker in workers:
            worker.join()
        return stepper.state

    serial, parallel = run(1), run(2)
    np.testing.assert_allclose(np.concatenate(parallel), np.concatenate(serial), rtol=0,
                               atol=1e-12)


def _steppers():
    uvms = _vehicle()
    q0 = uvms.neutral()
    weld = [Weld("vehicle")]
    return uvms, q0, {
        "compiled": constrained_stepper(uvms, weld, q0),
        "python": constrained_stepper(uvms, weld, q0, compiled=False),
        "with a hatch": EnvironmentStepper(uvms, weld, [HATCH], q0),
    }


@pytest.mark.parametrize(("change", "error", "message"), [
    ({"dt": 0.0}, ContactError, "dt must be a finite number > 0"),
    ({"dt": None}, ContactError, "dt must be a finite number > 0"),
    ({"dt": "0.1"}, ContactError, "dt must be a finite number > 0"),
    ({"dt": float("nan")}, ContactError, "dt must be a finite number > 0"),
    ({"tau": np.zeros(3)}, StateError, "tau"),
    ({"v": [0.0] * 5}, StateError, "v"),
    ({"v": np.full(6, np.nan)}, StateError, "v"),
])
def test_a_bad_step_argument_is_a_one_line_error(change, error, message):
    uvms, q0, steppers = _steppers()
    for name, stepper in steppers.items():
        args = {"q": q0, "v": np.zeros(6), "tau": np.zeros(6), "dt": 0.005, **change}
        with pytest.raises(error, match=message) as raised:
            stepper.step(args["q"], args["v"], args["tau"], args["dt"])
        assert "\n" not in str(raised.value), name


def test_a_list_velocity_is_read_as_the_array():
    uvms, q0, steppers = _steppers()
    for stepper in steppers.values():
        q1, v1, _, _ = stepper.step(q0, [0.0] * 6, np.zeros(6), 0.005)
        assert np.all(np.isfinite(q1)) and np.all(np.isfinite(v1))


def test_observing_a_run_through_its_sensors_does_not_change_it():
    uvms = models.uvms("bluerov2_heavy_alpha5", fluid=Fluid(rho=500.0), locked_joints=ARM)
    q0 = uvms.neutral()
    q0[2] = -4.0
    floor = [PlaneContact("vehicle", SKIDS, offset=q0[2] - 0.15 - 0.02, mu=0.5)]
    tau = np.array([3.0, 1.0, 0.0, 0.0, 0.0, 0.5])  # it lands, then slides and turns

    def run(observe):
        sim = Simulator(uvms, dt=0.005, q0=q0, contacts=floor, record_every=0)
        for k in range(300):
            sim.step(tau)
            if observe and k % 7 == 0:
                sim.sensors()
        return sim

    quiet, observed = run(False), run(True)
    assert np.array_equal(quiet.q, observed.q) and np.array_equal(quiet.v, observed.v)
    assert quiet.impacts == observed.impacts >= 1
