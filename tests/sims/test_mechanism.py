"""Per-body split of the gravity + buoyancy moment on the vehicle (issue 20, item 3)."""

import numpy as np
import pytest

import uvms_sims.volume_ratio as study
from uvms_sims.mechanism import STATIC_PARTS, capsize_split, moment_series

# Short horizon so the test is fast: 4 s, dt 0.02 s, one 1 s-segment cycle from 0.5 s;
# everything else the trimmed variant's nominal assumptions (as test_sensitivity.SHORT).
SHORT = dict(duration=4.0, dt=0.02, output_dt=0.1, move_time=1.0, repeats=1,
             motion_start=0.5, tolerance=0.1)


@pytest.fixture(scope="module")
def series():
    """Moments along the BG = 0.5 mm case at a volume ratio of 9 % (capsizes)."""
    config = study.StudyConfig(**{**SHORT, "bg": 0.0005})
    result = study.run_case(config.case(0.09))
    return moment_series(result.trajectory), result.summary["capsize_time"]


def test_per_body_parts_sum_to_the_gravity_buoyancy_term(series):
    s, _ = series
    total = s["gravity + buoyancy"]
    scale = np.abs(total).max()
    assert scale > 1e-3
    by_body = sum(s["by body"].values())
    np.testing.assert_allclose(by_body, total, rtol=0, atol=1e-9 * scale)
    np.testing.assert_allclose(s["vehicle body"] + s["arm bodies"], total, rtol=0,
                               atol=1e-9 * scale)
    np.testing.assert_allclose(sum(s[k] for k in STATIC_PARTS), total, rtol=0,
                               atol=1e-9 * scale)
    # At the trim posture (first sample, at rest and upright) nothing acts.
    assert np.abs(s["system restoring"][0]).max() < 1e-9 * scale
    assert np.abs(s["arm posture"][0]).max() < 1e-9 * scale


def test_posture_share_regression(series):
    """Share of the arm's posture moment in the static moment up to the capsize.

    Also the key ratio of docs/study.md: peak arm posture / peak system restoring
    (``static_excess``; m g BG is the latter's peak, reached at 90 deg).

    Assumptions: SHORT horizon, trimmed variant, BG = 0.5 mm at nominal size, volume
    ratio 9 % (above this horizon's critical ratio, so the case capsizes); the share is
    peak |arm posture| / (peak |arm posture| + peak |system restoring|) of the roll-pitch
    moments up to the time the tilt passes 90 deg. Measured on this branch
    (2026-12-16); deterministic fixed-step RK4, so 1e-6 relative allows for BLAS.
    """
    s, capsize_time = series
    assert capsize_time is not None
    split = capsize_split(s, capsize_time)
    assert split["posture_share"] == pytest.approx(0.8999683701086953, rel=1e-6)
    assert split["static_excess"] == pytest.approx(8.996838011003227, rel=1e-6)
    assert split["arm posture"] > split["system restoring"]
