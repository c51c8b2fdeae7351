"""``uvms plan``'s MPC: a 0.3 m/s current switched on mid-reach is rejected (issue 30).

The full reach (3 s, 100 knots; MPC at 50 Hz, 0.6 s horizon, 2 FDDP iterations, the
controller's model without the current). The plant is in still water until 1.5 s, then
in the current (handed over to a second Simulator). With the disturbance observer the
tip is back within 5 mm of the planned path 2 s after the switch and stays there (0.08 mm
measured; 1.1 mm without the observer, whose estimate removes the steady offset).
"""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("crocoddyl")

from uvms_pin.studies.plan import PlanConfig  # noqa: E402
from uvms_pin.studies.plan.closed_loop import run_mpc  # noqa: E402
from uvms_pin.studies.plan.problem import build_plant, solve_plan  # noqa: E402

pytestmark = [pytest.mark.slow, pytest.mark.xdist_group("plan")]


@pytest.fixture(scope="module")
def switched():
    config = PlanConfig()
    plan = solve_plan(config, build_plant(config))
    return config, run_mpc(config, plan, plant_current=True,
                           switch_time=config.current_switch_time)


def test_the_switched_current_is_rejected_within_2_s(switched):
    config, run = switched
    assert run.switch_time == 1.5 and run.t[-1] == pytest.approx(4.0)
    assert run.error_after(2.0) < 5e-3
    # the observer's share: without it the tip settles 1.1 mm off (the current's drag
    # against the model's), with it 0.08 mm (measured)
    assert run.error_after(2.0) < 0.5e-3
    # the observer sees the current: before the switch nothing, after it a force against
    # the current (-x in the world, the vehicle level: -x in {0})
    before = run.disturbance[round(1.4 / config.control_dt)]
    after = run.disturbance[-1]
    assert np.linalg.norm(before[:3]) < 0.5 < np.linalg.norm(after[:3])
    assert after[0] < 0.0
    stats = run.stats
    assert stats.solves == len(run.t) - 1 and stats.p50_s <= stats.p95_s <= stats.max_s
