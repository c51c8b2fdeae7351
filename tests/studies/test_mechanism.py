"""Per-body split of the gravity + buoyancy moment on the vehicle (issue 20, item 3)."""


import numpy as np
import pytest

import uvms_pin.studies.volume_ratio as study
from uvms_pin.studies.mechanism import (
    DETAILED_TERMS,
    STATIC_PARTS,
    capsize_split,
    moment_series,
    rocking_periods,
    term_work,
    tilt_scan,
    tilt_scan_lines,
)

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


def test_detailed_terms_sum_to_the_rigid_inertia(series):
    """The eight parts of the balance (DETAILED_TERMS) sum to M_RB[vehicle] a_vehicle."""
    s, capsize_time = series
    total = sum(s[k] for k in DETAILED_TERMS)
    scale = np.abs(s["inertia"]).max()
    assert scale > 1e-3
    np.testing.assert_allclose(total, s["inertia"], rtol=0, atol=1e-9 * scale)
    # the finer parts regroup into the coarse ones
    np.testing.assert_allclose(s["vehicle added-mass inertia"] + s["vehicle added-mass velocity"]
                               + s["arm added mass"], s["added mass"], rtol=0,
                               atol=1e-9 * scale)
    np.testing.assert_allclose(s["vehicle drag"] + s["arm drag"], s["drag"], rtol=0,
                               atol=1e-9 * scale)
    work = term_work(s, capsize_time)
    assert sum(work[k] for k in DETAILED_TERMS) == pytest.approx(work["inertia"], rel=1e-9)
    assert work["arm posture"] > 0 > work["vehicle drag"]  # drives / dissipates


def test_term_work_of_a_known_series():
    """tau = (1, 0, 0) N m at omega = (t, 0, 0) rad/s for 2 s: work 2 J, trapezoid exact."""
    t = np.linspace(0.0, 3.0, 31)
    zeros = np.zeros((len(t), 3))
    series = {k: zeros for k in (*DETAILED_TERMS, "inertia")}
    series = {**series, "arm posture": np.tile([1.0, 0.0, 5.0], (len(t), 1)), "t": t,
              "omega": np.column_stack([t, np.zeros_like(t), t])}
    work = term_work(series, 2.0)
    assert work["arm posture"] == pytest.approx(2.0, rel=1e-12)  # yaw (z) left out
    assert work["system restoring"] == 0.0


def test_rocking_period_matches_a_free_oscillation():
    """The linearized roll period against a simulation: 0.5 deg roll, drag off, arm held.

    BG = 1 mm at a ratio of 2.94 % (the critical case of docs/study.md); the period of the
    simulated roll is twice the mean spacing of its zero crossings over 40 s.
    """
    from uvms_pin.sim import QuinticWaypoints, euler_zyx, simulate

    config = study.StudyConfig(bg=0.001, drag=False)
    uvms, _ = study.build_case_model(config, 0.0294)
    q_trim = uvms.neutral()
    q_trim[7:] = study.arm_motion(config, uvms).positions(0.0)
    periods = rocking_periods(uvms, q_trim)
    assert 5.0 < periods["roll"] < periods["pitch"] < 30.0
    dv = np.zeros(uvms.nv)
    dv[3] = np.radians(0.5)
    hold = QuinticWaypoints([0.0, 40.0], [q_trim[7:], q_trim[7:]])
    trajectory = simulate(uvms, uvms.integrate(q_trim, dv), None, 40.0, motion=hold, dt=0.01,
                          output_dt=0.01)
    roll = euler_zyx(trajectory.R_WB)[:, 0]
    t = trajectory.t
    k = np.flatnonzero(np.sign(roll[1:]) != np.sign(roll[:-1]))
    crossings = t[k] - roll[k] * (t[k + 1] - t[k]) / (roll[k + 1] - roll[k])
    assert len(crossings) >= 6
    simulated = 2.0 * np.mean(np.diff(crossings))
    assert simulated == pytest.approx(periods["roll"], rel=0.01)


def test_rocking_period_is_infinite_without_restoring():
    config = study.StudyConfig(bg=0.0)
    uvms, _ = study.build_case_model(config, 0.0069)
    q_trim = uvms.neutral()
    q_trim[7:] = study.arm_motion(config, uvms).positions(0.0)
    assert rocking_periods(uvms, q_trim) == {"roll": np.inf, "pitch": np.inf}


def test_capsizing_is_not_monotone_in_the_ratio_near_0_3_mm():
    """At BG = 0.29 mm: 2.1 % capsizes late (second cycle), 2.4 % stays upright, 2.6 %
    capsizes early (first cycle): the window below the jump of docs/study.md."""
    rows = tilt_scan(0.00029, (0.021, 0.024, 0.026))
    assert [r["capsized"] for r in rows] == [True, False, True]
    assert rows[0]["capsize_time"] > 10.0 > 8.0 > rows[2]["capsize_time"]
    assert rows[1]["max_tilt_deg"] < 85.0
    lines = tilt_scan_lines(rows)
    assert lines[2].startswith("| 0.29 | **12.6 s** | 82 deg | **6.85 s** |")


@pytest.mark.parametrize(("argv", "message"), [
    (["--", "-1"], "argument bg_mm: must be a finite number >= 0, got '-1'"),
    (["nan"], "argument bg_mm: must be a finite number >= 0, got 'nan'"),
    (["--scan", "--ratios", "0"], "argument --ratios: must be a finite number in (0, 100]"),
    (["--ratios", "2"], "--ratios needs --scan"),
    (["--figure", "x.png"], "--figure needs --switch"),
    (["--switch", "--figure", "/nonexistent-folder/x.png"], "folder '/nonexistent-folder'"),
])
def test_command_line_errors_are_one_line(argv, message, capsys):
    from helpers import sims_script

    main = sims_script("mechanism").main
    with pytest.raises(SystemExit) as exit_info:
        main(argv)
    assert exit_info.value.code == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err[-1].startswith("python sims/mechanism.py: error: ")
    assert message in err[-1]
    assert "Traceback" not in "\n".join(err)


def test_capsize_table_lines_formats_each_row():
    from uvms_pin.studies.mechanism import capsize_table_lines

    row = {"bg": 0.0005, "lower": 0.0287, "upper": 0.0294, "capsize_time": 6.05,
           "system restoring": 0.1, "arm posture": 0.05, "arm reaction": 0.06,
           "added mass": 0.037, "drag": 0.032, "posture_share": 0.3,
           "static_excess": 0.5, "lower_max_tilt_deg": 60.0}
    lines = capsize_table_lines([row, {**row, "lower": None, "lower_max_tilt_deg": None}])
    assert len(lines) == 4 and lines[0].startswith("| BG [mm] |")
    assert lines[2].startswith("| 0.5 | 2.87 - 2.94 | 6.05 |") and lines[2].endswith("| 60 |")
    assert "| open - 2.94 |" in lines[3]
