"""One set of defaults (uvms_pin.sim.defaults); a divergence says why and which step to try."""

import inspect

import numpy as np
import pytest

from uvms_pin.cli.simulate import SIMULATE_DT
from uvms_pin.errors import SimulationArgumentError, SimulationError
from uvms_pin.sim import Simulator, defaults, simulate
from uvms_pin.sim.divergence import RK4_STABILITY_LIMIT, fastest_rate, suggested_step

PUSH = np.array([0.0, 0.0, -1000.0, 0.0, 0.0, 0.0])
"""A constant thrust that keeps the bundled vehicle moving [N, N m]."""


def test_simulate_the_simulator_and_the_cli_share_their_defaults():
    sim_args = inspect.signature(Simulator.__init__).parameters
    run_args = inspect.signature(simulate).parameters
    assert sim_args["dt"].default == run_args["dt"].default == defaults.DT == SIMULATE_DT
    assert sim_args["actuation"].default == run_args["actuation"].default == defaults.ACTUATION
    assert sim_args["joint_limits"].default == defaults.JOINT_LIMITS


def test_simulate_stops_at_joint_limits_by_default_as_the_simulator(bundled):
    v0 = np.zeros(bundled.nv)
    v0[6] = 5.0  # the first joint runs into its upper limit within the run
    run = simulate(bundled, bundled.neutral(), v0, 0.5, output_dt=0.05)
    assert run.meta["joint_limits"] == "stop"
    assert np.all(run.q[:, 7] <= bundled.joint_upper_limits[0] + 1e-12)
    sim = Simulator(bundled, control_dt=0.05, v0=v0)
    for _ in range(10):
        sim.step(np.zeros(bundled.nv))
    np.testing.assert_allclose(sim.q, run.q[-1], atol=1e-9)
    free = simulate(bundled, bundled.neutral(), v0, 0.5, output_dt=0.05, joint_limits="ignore")
    assert free.q[-1, 7] > bundled.joint_upper_limits[0]


def test_bad_arguments_are_value_errors(bundled):
    for call in (lambda: Simulator(bundled, dt=-1.0),
                 lambda: Simulator(bundled, joint_limits="bounce"),
                 lambda: simulate(bundled, bundled.neutral(), None, -1.0),
                 lambda: simulate(bundled, bundled.neutral(), None, 1.0, method="euler")):
        with pytest.raises(SimulationArgumentError) as err:
            call()
        assert isinstance(err.value, ValueError) and isinstance(err.value, SimulationError)


def test_suggested_step_is_half_the_rk4_limit_rounded_down():
    assert suggested_step(100.0) == 0.01  # 0.5 * 2.78 / 100 = 0.0139
    assert suggested_step(50.0) == 0.02  # 0.0278
    assert suggested_step(20.0) == 0.05  # 0.0695
    assert suggested_step(0.0) == np.inf
    for rate in np.geomspace(0.1, 1e5, 37):
        step = suggested_step(rate)
        assert 0.2 * RK4_STABILITY_LIMIT / rate < step <= 0.5 * RK4_STABILITY_LIMIT / rate


@pytest.mark.parametrize("runner", ["simulate", "Simulator"])
def test_a_step_too_large_is_named_with_the_term_the_body_and_a_step_that_works(bundled,
                                                                                runner):
    dt = 0.5
    with pytest.raises(SimulationError) as err:
        if runner == "simulate":
            simulate(bundled, bundled.neutral(), None, 2.0, dt=dt, thrust=PUSH)
        else:
            sim = Simulator(bundled, dt=dt)
            for _ in range(4):
                sim.step(np.r_[PUSH, np.zeros(bundled.nv - 6)])
    message = str(err.value)
    assert "diverged" in message and "step 2 (dt = 0.5 s)" in message
    assert "the largest force is '" in message and "most of it on body '" in message
    assert "RK4 is stable for dt < " in message
    tried = float(message.split("try dt = ")[1].split(" s")[0])
    rate = float(message.split("the fastest mode's rate is ")[1].split(" 1/s")[0])
    assert tried == suggested_step(rate) < RK4_STABILITY_LIMIT / rate < dt
    # the suggested step runs the same motion without diverging
    run = simulate(bundled, bundled.neutral(), None, 2.0, dt=tried, thrust=PUSH)
    assert np.all(np.isfinite(run.v))


def test_the_fastest_rate_of_a_damped_body_is_its_damping_over_its_inertia(write_urdf):
    """One sphere with linear damping d only (no quadratic drag, neutral): rate d / (m + m_a)."""
    from hydrodynamics import Fluid
    from uvms_pin.system import UVMS

    from helpers import link, robot, sphere

    r, m, d = 0.1, 4.0, 200.0
    volume = 4.0 / 3.0 * np.pi * r**3
    rho = m / volume  # neutrally buoyant
    hydro = ('<hydrodynamics><linear_damping '
             f'value="{d} {d} {d} 0.001 0.001 0.001"/></hydrodynamics>')
    uvms = UVMS.from_urdf(write_urdf(robot(link("ball", sphere(r) + hydro, mass=m))),
                          fluid=Fluid(rho=rho))
    added = 0.5 * rho * volume  # a sphere's translational added mass
    rate = fastest_rate(uvms, uvms.neutral(), np.zeros(6), np.zeros(6))
    assert rate == pytest.approx(d / (m + added), rel=1e-9)
