"""Pinocchio path (uvms_pin.system.UVMS) against the Kane path (uvms_pin.kane.KaneUVMS).

On random states (hypothesis, derandomized: the same examples every run) — positions
within 100 m, any attitude or pitch within 1e-3 rad of +-90 degrees (exactly 90
included), joint angles within and up to 1 rad beyond their limits (continuous joints
within +-20 rad), speeds up to 4 m/s and 4 rad/s, currents up to 2 m/s — the mass
matrix, the nonlinear effects, the accelerations of forward_dynamics and each
environment term's generalized force must agree entry by entry:

    |x_pin,r - x_kane,r| <= 1e-9 * (|x_kane,r| + S_r)

with S_r the size of entry r's round-off: Kane's sum for that entry evaluated with the
norms of all its factors (sum over the elementary contributions of |V_r| |R| and
|Omega_r| |T|; for M_rs over its terms; for the accelerations the scales of tau, h
and M propagated through |M^-1|). Only bodies moved by speed r enter S_r, so the
small arm entries are held to arm-sized numbers, not to the vehicle's (a global
norm would hide them; tests/cross_validation/test_tolerance_rule.py shows that a
1e-7 relative change of one arm link is caught).

Models: the bundled UVMS, arm6, branched, shapes and damped (tests/data; damped
has the damping law and lumped loads), each with all
terms on, each term alone and in still water; the bundled model with the claw kept
(all option sets) and locked at 0.5 rad; branched with a prismatic and a continuous
joint locked; and all four with the face-integral cuboid drag.
"""

import pytest
from hypothesis import HealthCheck, given, settings
from xv_support import (
    FACE_INTEGRAL,
    GAUSS_LINES,
    MODELS,
    OPTION_SETS,
    RTOL,
    compare,
    states_for,
)

MAIN = ("bundled", "arm6", "branched", "shapes", "damped", "bundled_claw_kept")
CASES = [(MODELS[m], o) for m in MAIN for o in OPTION_SETS]
CASES += [(MODELS["bundled_claw_at_0.5"], "all"), (MODELS["branched_locked"], "all")]
CASES += [(v, o) for v in FACE_INTEGRAL.values() for o in ("all", "drag")]
CASES += [(v, o) for v in GAUSS_LINES.values() for o in ("all", "drag")]


def _settings(options: str):
    return settings(derandomize=True, deadline=None, database=None,
                    max_examples=40 if options == "all" else 25,
                    suppress_health_check=[HealthCheck.too_slow])


@pytest.mark.slow
@pytest.mark.parametrize(("variant", "options"), CASES,
                         ids=[f"{v.id}-{o}" for v, o in CASES])
def test_paths_agree(variant, options):
    worst: dict[str, float] = {}

    @_settings(options)
    @given(state=states_for(variant))
    def check(state):
        for key, value in compare(variant, options, state).items():
            worst[key] = max(worst.get(key, 0.0), value)

    check()
    assert worst and max(worst.values()) <= RTOL
