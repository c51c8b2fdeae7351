"""The study's own results, pinned (issue 19 item 1): critical ratios, brackets, peak tilts.

One module fixture runs the study as ``uvms paper`` runs it with its defaults, for both
variants, then writes ``summary.json`` and ``report.md`` (:func:`write_summary`,
:func:`write_report`); the tests read the numbers back from ``summary.json`` and check that
``report.md`` and docs/study.md quote those numbers. To keep it to 10 cases of 20 s (a few
seconds), the Fig. 40.6 sweep has its -20 %, 0 and +20 % cases only, and the critical
search (:func:`search_critical_ratio`, the study's own) is started from those and the two
pinned bracket ends instead of from the sweep alone (the 16 and 10 cases of the full
search: `uvms paper --no-sensitivity` runs them): it returns the pinned bracket only if the
lower end stays upright and the upper end passes 90 deg; otherwise it searches on and the
bracket moves.

The assumptions that produce the numbers are the defaults of :class:`StudyConfig`
(docs/study.md, "Assumptions"): the bundled Table 40.2 system, the vehicle scaled
uniformly to change the ratio, the mount point d = (0.35, 0, -0.15) m scaled with it,
C_D 1.05 (vehicle, two-axis strips in closed form) and 1.1 (links, 8 Gauss points), still
water rho = 1025 kg/m^3, g = 9.8 m/s^2, every joint through its full Table 40.1 range in
2.5 s quintic segments, 2 cycles from t = 1 s, 20 s of RK4 at dt = 0.01 s, capsized = tilt
of the vehicle's z axis above 90 deg, bracket to 2 % relative width. Trimmed: the whole
system neutrally buoyant with G 2 cm (scaled) below B. Literal: the 70 kg vehicle, G = B
at the box center.

Tolerances. A bracket end is a ratio the search computed from the nominal ratio by
doublings and geometric means: it moves only if some case's "capsized" flips, and then by
at least 0.3 % (a third of the final bracket), so it is pinned to 1e-9 relative. Peak
attitudes come from 20 s trajectories: pinned to 1e-6 relative for the small tilts of the
Fig. 40.6 cases (round-off of the compiled core, 1e-12, does not grow to that), 1e-3 for
the two bracket ends, whose tilts are within a degree of the threshold.
"""

from __future__ import annotations

import json
import re

import pytest
from test_docs_numbers import ROOT, half_unit, quoted

import uvms_pin.studies.volume_ratio as study
from uvms_pin.sweep import InlineExecutor

pytestmark = [pytest.mark.slow, pytest.mark.xdist_group("paper_run")]

#: variant -> (lower, upper) bracket of the critical volume ratio [-], and the time the
#: upper end's vehicle passes 90 deg [s].
CRITICAL = {
    "trimmed": (0.4405679378310073, 0.44435421903461664, 10.35),
    "literal": (0.011021380542844664, 0.011116099296534829, 17.4),
}

#: variant -> ratio change -> (max |phi|, max |theta|, max tilt) [deg] of the Fig. 40.6 cases.
FIG40_6_PEAKS = {
    "trimmed": {-0.2: (0.24211555939651958, 0.7645192643743666, 0.7650303191813637),
                0.0: (0.33822608777770846, 1.10192475755759, 1.1021880300690012),
                0.2: (0.4495459085329395, 1.4028040123095578, 1.405822000047084)},
    "literal": {-0.2: (1.876253833784692, 2.1031599860629613, 2.10315998606304),
                0.0: (2.1585034458477903, 2.512104696470714, 2.5121046964706775),
                0.2: (2.36969034000652, 2.871602459964716, 2.8716024599647194)},
}

#: Peak tilt [deg] at the bracket ends (lower, upper): within a degree of the threshold.
BRACKET_TILTS = {"trimmed": (89.225729629976, 90.28185377931149),
                 "literal": (37.04763449455906, 115.30811516618157)}

CHANGES = (-0.2, 0.0, 0.2)


@pytest.fixture(scope="module")
def paper_run(tmp_path_factory):
    """``(summary.json as a dict, report.md text)`` of the default study, both variants."""
    out = tmp_path_factory.mktemp("paper")
    results = []
    for variant in study.VARIANTS:
        config = study.StudyConfig(variant=variant, ratio_changes=CHANGES)
        sweep = study.run_study(config, out, InlineExecutor(), critical=False,
                                progress=False).sweep
        ends = {r: study.run_case(config.case(r)).summary for r in CRITICAL[variant][:2]}
        search = study.search_critical_ratio(config, {**sweep, **ends}, out / "cases",
                                             InlineExecutor(), progress=False)
        results.append(study.StudyResult(config, sweep, search, out / "cases"))
    summary = study.write_summary(results, out, wall_time=0.0)
    study.write_report(results, out, 0.0, {"summary": summary.name})
    return (json.loads(summary.read_text()), (out / "report.md").read_text())


@pytest.mark.slow
@pytest.mark.parametrize("variant", study.VARIANTS)
def test_critical_ratio_and_bracket(paper_run, variant):
    """Trimmed: 44.06 % stays upright, 44.44 % passes 90 deg at t = 10.35 s (the restoring
    moment m g BG shrinks with the vehicle's scale to the fourth: only a vehicle about a
    quarter of its size capsizes). Literal: 1.102 % stays within 37 deg, 1.112 % turns over
    at t = 17.4 s (the sign of the net buoyancy: it vanishes near 1.13 %)."""
    lower, upper, capsize_time = CRITICAL[variant]
    found = paper_run[0]["variants"][variant]["critical"]
    assert found["lower"] == pytest.approx(lower, rel=1e-9)
    assert found["upper"] == pytest.approx(upper, rel=1e-9)
    assert found["upper"] / found["lower"] - 1.0 <= 0.02
    cases = {case["ratio"]: case for case in found["evaluated"]}
    assert not cases[found["lower"]]["capsized"]
    assert cases[found["upper"]]["capsized"]
    assert cases[found["upper"]]["capsize_time"] == pytest.approx(capsize_time, abs=1e-9)
    tilts = (cases[found["lower"]]["max_tilt_deg"], cases[found["upper"]]["max_tilt_deg"])
    assert tilts == pytest.approx(BRACKET_TILTS[variant], rel=1e-3)
    assert found["rounds"] == 0  # the pinned ends are the bracket: nothing else was run
    assert not any(c["capsized"] for r, c in cases.items() if r < found["lower"])


@pytest.mark.parametrize("variant", study.VARIANTS)
def test_fig40_6_peak_attitudes(paper_run, variant):
    """Peak |phi|, |theta| and tilt of the -20 %, nominal (0.440 %) and +20 % cases: a
    degree or so for trimmed (BG 2 cm rights the vehicle), 2-3 deg for literal (no
    restoring moment, the buoyant vehicle rises and the arm trails); both grow with the
    ratio, the paper's finding."""
    doc = paper_run[0]["variants"][variant]
    nominal = doc["nominal_ratio"]
    assert nominal == pytest.approx(0.004399898496351717, rel=1e-12)
    by_change = {round(case["ratio"] / nominal - 1.0, 6): case for case in doc["sweep"]}
    assert sorted(by_change) == list(CHANGES)
    for change, peaks in FIG40_6_PEAKS[variant].items():
        case = by_change[change]
        got = (case["max_abs_phi_deg"], case["max_abs_theta_deg"], case["max_tilt_deg"])
        assert got == pytest.approx(peaks, rel=1e-6), (variant, change)
    tilts = [by_change[c]["max_tilt_deg"] for c in CHANGES]
    assert tilts == sorted(tilts)


def percent(x: float) -> float:
    return 100.0 * x


@pytest.mark.parametrize("variant", study.VARIANTS)
def test_report_quotes_the_summary(paper_run, variant):
    """report.md is generated from the results: its critical ratio, bracket and Fig. 40.6
    rows are summary.json's numbers (to the digits it prints)."""
    summary, report = paper_run
    doc = summary["variants"][variant]
    section = report.split(f"### {variant} variant", 1)[1].split("###", 1)[0]
    match = re.search(r"\*\*([\d.]+) %\*\* \(bracket ([\d.]+) % - ([\d.]+) %", section)
    assert match, section
    for text, value in zip(match.groups(), (doc["critical"]["upper"], doc["critical"]["lower"],
                                            doc["critical"]["upper"])):
        assert abs(float(text) - percent(value)) <= half_unit(text)
    rows = re.findall(r"^\| ([\d.]+) % \| [^|]+ \| ([\d.]+) \| ([\d.]+) \| ([\d.]+) \|",
                      section, re.M)
    assert len(rows) == len(doc["sweep"])
    for row, case in zip(rows, doc["sweep"]):
        values = (percent(case["ratio"]), case["max_abs_phi_deg"], case["max_abs_theta_deg"],
                  case["max_tilt_deg"])
        for text, value in zip(row, values):
            assert abs(float(text) - value) <= half_unit(text), (variant, row)


@pytest.mark.parametrize("variant", study.VARIANTS)
def test_docs_study_quotes_the_summary(paper_run, variant):
    """docs/study.md's critical-ratio table and Fig. 40.6 table are this run's numbers."""
    doc = paper_run[0]["variants"][variant]
    page = "docs/study.md"
    crit = quoted(page, rf"\| {variant} \| \*\*([\d.]+) %\*\*")
    assert abs(float(crit) - percent(doc["critical"]["upper"])) <= half_unit(crit)
    time_s = quoted(page, rf"\| {variant} \| \*\*[\d.]+ %\*\* \(passes 90 deg at t = ([\d.]+) s")
    capsize = {c["ratio"]: c for c in doc["critical"]["evaluated"]}[doc["critical"]["upper"]]
    assert abs(float(time_s) - capsize["capsize_time"]) <= half_unit(time_s) + 1e-9
    low = quoted(page, rf"\| {variant} \| \*\*[^|]+\| ([\d.]+) - [\d.]+ % \|")
    assert abs(float(low) - percent(doc["critical"]["lower"])) <= half_unit(low)
    text = (ROOT / page).read_text(encoding="utf-8")
    nominal = doc["nominal_ratio"]
    for case in doc["sweep"]:
        change = round(100 * (case["ratio"] / nominal - 1.0))
        label = "nominal" if change == 0 else f"{change:+d} %"
        row = re.search(rf"^\| {variant} \| [\d.]+ % \({re.escape(label)}\) \| ([\d.]+) \| "
                        r"([\d.]+) \| ([\d.]+) \|", text, re.M)
        assert row, (variant, label)
        for quoted_text, value in zip(row.groups(), (case["max_abs_phi_deg"],
                                                     case["max_abs_theta_deg"],
                                                     case["max_tilt_deg"])):
            assert abs(float(quoted_text) - value) <= half_unit(quoted_text), (variant, label)
