"""SimulateOptions: simulate's options checked once, its defaults resolved, frozen."""

import dataclasses

import numpy as np
import pytest

from uvms_pin.errors import SimulationArgumentError, SimulationError
from uvms_pin.sim import defaults
from uvms_pin.sim.failures import SimulationInterrupted, run_failures
from uvms_pin.sim.simulate_options import ADAPTIVE_OUTPUT_DT, SimulateOptions


def test_defaults_are_resolved_where_they_apply():
    free = SimulateOptions(1.0)
    assert (free.joint_limits, free.output_dt, free.dt) == (defaults.JOINT_LIMITS, defaults.DT,
                                                           defaults.DT)
    assert SimulateOptions(1.0, prescribed=True).joint_limits == "ignore"
    adaptive = SimulateOptions(1.0, method="adaptive")
    assert (adaptive.joint_limits, adaptive.output_dt) == ("ignore", ADAPTIVE_OUTPUT_DT)
    assert SimulateOptions(1.0, controlled=True).control_dt == defaults.DT
    assert SimulateOptions(1.0, control_dt=-1.0).control_dt == -1.0  # unread without a controller
    with pytest.raises(dataclasses.FrozenInstanceError):
        free.dt = 0.1  # type: ignore[misc]


def test_the_fixed_grid_ends_at_the_duration():
    n_steps, h, every = SimulateOptions(0.337, dt=0.004, output_dt=0.013).fixed_grid
    assert (n_steps, every) == (85, 3)
    assert n_steps * h == pytest.approx(0.337, rel=1e-15)


@pytest.mark.parametrize("kwargs, match", [
    ({"method": "euler"}, "method must be one of"),
    ({"joint_limits": "bounce"}, "joint_limits must be one of"),
    ({"joint_limits": "stop", "prescribed": True}, "needs method='rk4'"),
    ({"method": "adaptive", "controlled": True}, "a controller is sampled"),
    ({"dt": 0.0}, "dt must be finite and > 0"),
    ({"output_dt": float("nan")}, "output_dt must be finite and > 0"),
    ({"controlled": True, "control_dt": 0.0075}, "whole multiple of dt"),
])
def test_bad_options_are_one_line_argument_errors(kwargs, match):
    with pytest.raises(SimulationArgumentError, match=match) as info:
        SimulateOptions(1.0, **kwargs)
    assert "\n" not in str(info.value)


def test_the_sample_budget_is_checked_before_the_run():
    with pytest.raises(SimulationError, match="exceed the limit of 3 samples"):
        SimulateOptions(1.0, max_samples=3)


class _Watch:
    t = 0.25

    def __init__(self, why):
        self.why = why

    def state(self):
        return np.zeros(2), np.ones(2)

    def partial(self, interrupted):
        return "partial"

    def explanation(self):
        return self.why


@pytest.mark.parametrize("why", [None, "step 3 (dt = 0.01 s)"])
def test_the_error_wrapper_adds_the_partial_trajectory_and_the_explanation(why):
    with pytest.raises(SimulationInterrupted, match="interrupted at t = 0.25 s") as info:
        with run_failures(_Watch(why)):
            raise KeyboardInterrupt
    assert info.value.trajectory == "partial"
    with pytest.raises(SimulationError) as info:
        with run_failures(_Watch(why)):
            raise FloatingPointError("overflow")
    text = str(info.value)
    assert text.startswith("the simulation failed at t = 0.25 s: overflow; "
                           "q = [0. 0.], v = [1. 1.]")
    assert text.endswith(f"; {why}" if why else "v = [1. 1.]")
    assert info.value.time == 0.25 and info.value.trajectory == "partial"
    timed = SimulationArgumentError("diverged at t = 0.3 s", time=0.3)
    with pytest.raises(SimulationError) as info:
        with run_failures(_Watch(why)):
            raise timed
    # explained here: a SimulationError with the explanation; explained before: its class kept
    assert type(info.value) is (SimulationArgumentError if why is None else SimulationError)
    assert str(info.value) == (str(timed) if why is None else f"{timed}; {why}")
