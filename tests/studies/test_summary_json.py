"""The studies' summary.json is strict JSON: no Infinity or NaN (``_files.json_text``)."""

from __future__ import annotations

import json

import numpy as np
import pytest
from uuv_plugin_files import rotor, thruster_plugin, vehicle

from uvms_pin import UVMS
from uvms_pin._files import json_text
from uvms_pin.errors import ExportError
from uvms_pin.studies.plan import PlanConfig
from uvms_pin.studies.plan.problem import PlanSolution
from uvms_pin.studies.plan.report import _bound
from uvms_pin.studies.plan.run import _plan_summary


def test_json_text_refuses_a_non_finite_number_by_its_key():
    text = json_text({"a": [1.0, None]}, what="x.json")
    assert text == '{\n  "a": [\n    1.0,\n    null\n  ]\n}\n'
    for bad in (np.inf, -np.inf, np.nan):
        with pytest.raises(ExportError, match=r"^summary.json: 'plan.limits\[1\]' is "
                                              r"-?(inf|nan), which JSON cannot hold; not "
                                              r"written$"):
            json_text({"plan": {"limits": [0.0, float(bad)]}}, what="summary.json")


def test_the_plan_summary_of_unbounded_thrusters_is_valid_json():
    uvms = UVMS.from_urdf_text(vehicle(rotor("a", xyz="-0.5 0 0"), thruster_plugin("a", 0)))
    lower = np.array([t.min_force for t in uvms.thrusters])
    upper = np.array([t.max_force for t in uvms.thrusters])
    assert lower[0] == -np.inf and upper[0] == np.inf  # no <thrustMin>/<thrustMax>
    knots = 3
    plan = PlanSolution(
        t=np.linspace(0.0, 1.0, knots + 1), xs=np.zeros((knots + 1, uvms.nq + uvms.nv)),
        us=np.ones((knots, 2)), tip=np.zeros((knots + 1, 3)), target=np.zeros(3),
        iterations=1, converged=True, solve_s=0.1, iteration_s=0.1, cost=0.0,
        actuation_names=("a", "joint"), force_limits=(lower, upper))
    summary = _plan_summary(PlanConfig(), plan, uvms.nq)
    assert summary["force_limits_n"] == [None, None]
    assert summary["thrust_within_limits"] is True
    assert json.loads(json_text(summary, what="summary.json"))["force_limits_n"] == [None, None]
    assert (_bound(None, "-inf"), _bound(-50.0, "-inf")) == ("-inf", "-50")
