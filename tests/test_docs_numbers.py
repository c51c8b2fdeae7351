"""The physical numbers quoted in the docs are what the code computes.

A registry: the page, a pattern of the quoted text with the number as its one group, and
the expression that computes it. The quoted number must agree with the computed one to
half a unit of its last quoted digit ("6.0" means 5.95-6.05), so a number fails when the
code drifts, and a quote fails when its text disappears from the page. Timings are not
here: they are stated with the machine and the command that measured them
(docs/performance.md), never asserted.
"""

from __future__ import annotations

import functools
import re
from decimal import Decimal
from pathlib import Path

import numpy as np
import pytest

pytestmark = pytest.mark.docs

ROOT = Path(__file__).resolve().parents[1]


@functools.cache
def bundled():
    from uvms_pin import UVMS

    return UVMS.from_urdf()


def rise_acceleration_at_rest() -> float:
    """Upward acceleration of the literal bundled model released at rest [m/s^2]."""
    uvms = bundled()
    a = uvms.forward_dynamics(uvms.neutral(), np.zeros(uvms.nv), np.zeros(uvms.nv))
    return float(a[2])


def displaced_mass(body: str) -> float:
    """Mass of the seawater a body displaces, rho V [kg]."""
    return bundled().fluid.rho * bundled().bodies[body].volume


def vehicle_buoyancy() -> float:
    """Buoyancy of the vehicle, rho V g [N] (eq. 40.9)."""
    return displaced_mass("vehicle") * bundled().fluid.g


def volume_ratio_percent(with_jaws: bool = True) -> float:
    """V_manipulator / V_vehicle of the bundled model [%]."""
    rows = [row for row in bundled().bodies if row.name != "vehicle"]
    if not with_jaws:
        rows = [row for row in rows if not row.name.startswith("jaw")]
    return 100.0 * sum(row.volume for row in rows) / bundled().bodies["vehicle"].volume


@functools.cache
def static_payload():
    """The static hold-payload task on the bundled model (docs/actuation.md)."""
    from uvms_pin.actuation import requirements_for_static_load, static_payload_torques

    load = static_payload_torques(bundled())
    peaks = {row["joint"]: row for row in requirements_for_static_load(load).peak_rows()}
    return load, peaks


def payload_torque(joint: str) -> float:
    """Joint torque holding the 10 kg payload at full reach [N m]."""
    load, _ = static_payload()
    return float(load.tau[6 + list(load.joint_names).index(joint)])


def switching_percent(experiment: str, end: str) -> float:
    """Critical ratio [%] of a term-switching experiment at BG = 0.5 mm (docs/study.md)."""
    from helpers import switching_at_half_mm

    row = switching_at_half_mm()[experiment]
    return 100.0 * getattr(row, end)


def rocking_period(bg: float, ratio: float, axis: str) -> float:
    """Small-oscillation period of the trimmed case at the trim posture [s]."""
    import uvms_pin.studies.volume_ratio as study
    from uvms_pin.studies.mechanism import rocking_periods

    config = study.StudyConfig(bg=bg)
    uvms, _ = study.build_case_model(config, ratio)
    q = uvms.neutral()
    q[7:] = study.arm_motion(config, uvms).positions(0.0)
    return rocking_periods(uvms, q)[axis]


def peak_tilt_deg(bg: float, ratio: float) -> float:
    """Peak tilt of one trimmed case of the study [deg] (docs/study.md, the scan)."""
    import uvms_pin.studies.volume_ratio as study

    config = study.StudyConfig(bg=bg)
    return study.run_case(config.case(ratio)).summary["max_tilt_deg"]


@functools.cache
def fleet_vehicle(name: str):
    """A vehicle of tests/data/fleet, loaded as docs/vehicles.md loads it."""
    import warnings

    from fleet_files import load

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return load(name)


def rexrov_heave(what: str) -> float:
    """The RexROV's net buoyancy [kg], terminal heave speed or 1-DOF heave after 2 s [m/s]."""
    from scipy.integrate import solve_ivp

    uvms = fleet_vehicle("rexrov")
    m, g = uvms.total_mass, uvms.fluid.g
    net = uvms.fluid.rho * uvms.total_volume - m
    if what == "net":
        return net
    linear, quadratic, added = 728.4, 1821.01, 3659.9  # the UUV block's heave entries
    if what == "terminal":
        return (-linear + np.sqrt(linear**2 + 4 * quadratic * net * g)) / (2 * quadratic)
    run = solve_ivp(lambda _t, w: [(net * g - linear * w[0] - quadratic * w[0] * abs(w[0]))
                                   / (m + added)], (0.0, 2.0), [0.0], rtol=1e-10, atol=1e-12)
    return float(run.y[0, -1])


def _switch_row(experiment: str, end: str) -> tuple:
    name = re.escape(experiment)
    pattern = (rf"\| 0\.5 \| {name} \| [^|]+ \| ([\d.]+) - [\d.]+ \|" if end == "lower"
               else rf"\| 0\.5 \| {name} \| [^|]+ \| [\d.]+ - ([\d.]+) \|")
    return ("docs/study.md", pattern, lambda: switching_percent(experiment, end))


#: (page, pattern with one group: the quoted number, expression that computes it)
QUOTES = [
    ("docs/vehicles.md", r"UUV block makes it ([\d.]+) kg\s+buoyant", lambda: rexrov_heave("net")),
    ("docs/vehicles.md", r"its depth\s+drift\s+\(\+([\d.]+) m/s\)",
     lambda: rexrov_heave("terminal")),
    ("docs/vehicles.md", r"1821\.01 w \|w\|`, gives ([\d.]+) m/s", lambda: rexrov_heave("2 s")),
    ("docs/vehicles.md", r"volume ([\d.]+) / 1028 m\^3",
     lambda: fleet_vehicle("caldus").total_mass),
    ("docs/model.md", r"rises at about ([\d.]+) m/s\^2 initially", rise_acceleration_at_rest),
    ("docs/study.md", r"accelerates upwards at about ([\d.]+) m/s\^2", rise_acceleration_at_rest),
    ("docs/model.md", r"The vehicle displaces ([\d.]+) kg of seawater",
     lambda: displaced_mass("vehicle")),
    ("docs/model.md", r"Each link displaces ([\d.]+) kg", lambda: displaced_mass("shoulder_link")),
    ("docs/model.md", r"of the nominal system is ([\d.]+) %", volume_ratio_percent),
    ("docs/study.md", r"\| nominal ratio \| ([\d.]+) %", volume_ratio_percent),
    ("docs/study.md", r"\(([\d.]+) % without the jaws\)", lambda: volume_ratio_percent(False)),
    ("docs/kane.md", r"the vehicle's\s+buoyancy of ([\d.]+) N", vehicle_buoyancy),
    ("docs/actuation.md", r"\| (-[\d.]+) N m, 406 N push",
     lambda: payload_torque("upper_arm_lift")),
    ("docs/actuation.md", r"-10.16 N m, ([\d.]+) N push",
     lambda: static_payload()[1]["upper_arm_lift"]["max_push_N"]),
    ("docs/actuation.md", r"406 N push, ([\d.]+) MPa",
     lambda: static_payload()[1]["upper_arm_lift"]["max_pressure_Pa"] / 1e6),
    ("docs/actuation.md", r"0.51 MPa \| (-[\d.]+) N m", lambda: payload_torque("elbow_rotate")),
    ("docs/actuation.md", r"claw: grip ([\d.]+) N", lambda: static_payload()[0].grip_force),
    # the mechanism of the ~2.9 % limit (python sims/mechanism.py --switch 0.5)
    *[_switch_row(name, end)
      for name in ("nominal", "added mass off", "links neutrally buoyant (1025 kg/m^3)",
                   "arm rigid inertia x2", "motion 2x slower (segments 5 s)")
      for end in ("lower", "upper")],
    ("docs/study.md", r"the critical ratio goes from 2\.9\s+to ([\d.]+) - 6\.41 %",
     lambda: switching_percent("links neutrally buoyant (1025 kg/m^3)", "lower")),
    ("docs/study.md", r"\(segments of 5 s\) lowers it to\s+([\d.]+) - 1\.79 %",
     lambda: switching_percent("motion 2x slower (segments 5 s)", "lower")),
    ("docs/study.md", r"the roll period \(about ([\d.]+) s at the critical ratio\)",
     lambda: rocking_period(0.001, 0.0294, "roll")),
    # the upright band between the two capsize routes (python sims/mechanism.py --scan)
    ("docs/study.md", r"\| 0\.29 \| 86\.5 deg \| 89\.4 deg \| \*\*12\.6 s\*\* \| "
     r"\*\*12\.7 s\*\* \| 86\.8 deg \| ([\d.]+) deg", lambda: peak_tilt_deg(0.00029, 0.024)),
    ("docs/study.md", r"\(([\d.]+) deg at 2\.1 % for 0\.3 mm\)",
     lambda: peak_tilt_deg(0.0003, 0.021)),
    ("docs/study.md", r"is gone at 0\.299 mm \(([\d.]+) deg at 2\.15 %\)",
     lambda: peak_tilt_deg(0.000299, 0.0215)),
]


#: Numbers quoted in the comments of a page's Python blocks, against an expression evaluated
#: in the namespace of that page's blocks once they ran (tests/test_docs_blocks.py):
#: (page, pattern with one group: the quoted number, expression).
BLOCK_QUOTES = [
    ("docs/conventions.md", r"# 4\.03 \+ 18\.18 \* 0\.5 = ([\d.]+)", "D_FRD[0, 0]"),
    ("docs/urdf.md", r"# 1028\.0 ([\d.]+): from the block",
     'rexrov.bodies["rexrov/base_link"].volume'),
    ("docs/urdf.md", r"# ([\d.]+) -409\.44: FRD",
     'rexrov.bodies["rexrov/base_link"].added_mass_L[0, 1]'),
    ("docs/urdf.md", r"# 6\.8773 (-[\d.]+): FRD",
     'rexrov.bodies["rexrov/base_link"].added_mass_L[1, 3]'),
    ("docs/urdf.md", r"# 74\.82 \+ 748\.22 \* \|u\| = ([\d.]+)", "fossen.D[0, 0]"),
    ("docs/urdf.md", r"# -<xDotU> \.\.\. = ([\d.]+)",
     'tethys.bodies["base_link"].added_mass_L[0, 0]'),
    ("docs/urdf.md", r"# -<xDotU> \.\.\. = 4\.876 ([\d.]+)",
     'tethys.bodies["base_link"].added_mass_L[1, 1]'),
    ("docs/urdf.md", r"126\.3 126\.3 0 ([\d.]+)", 'tethys.bodies["base_link"].added_mass_L[4, 4]'),
]


@functools.cache
def page_namespace(page: str) -> dict:
    """The namespace of a page's Python blocks after they ran in a fresh folder."""
    import os
    import tempfile

    from test_docs_blocks import run_page

    cwd = Path.cwd()
    with tempfile.TemporaryDirectory() as folder:
        os.chdir(folder)
        try:
            return run_page(ROOT / page, Path(folder))
        finally:
            os.chdir(cwd)


def quoted(page: str, pattern: str) -> str:
    text = (ROOT / page).read_text(encoding="utf-8")
    match = re.search(pattern, text)
    assert match, f"{page}: the quoted text /{pattern}/ is no longer on the page"
    return match.group(1)


def half_unit(number: str) -> float:
    """Half a unit of the last quoted digit ("6.0" -> 0.05, "1758" -> 0.5)."""
    return 0.5 * 10.0 ** Decimal(number).as_tuple().exponent


#: The computations that run the study (term-switching searches, 20 s cases): slow tier.
STUDY_RUNS = {"switching_percent", "peak_tilt_deg", "rocking_period"}


def _quote_params(quotes: list) -> list:
    """QUOTES as parameters, those that run the study marked ``slow`` and run in the
    worker of tests/studies/test_switching.py (helpers.switching_at_half_mm is cached there)."""
    return [pytest.param(*quote, marks=[pytest.mark.slow, pytest.mark.xdist_group("switching")])
            if STUDY_RUNS & set(getattr(getattr(quote[2], "__code__", None), "co_names", ()))
            else quote for quote in quotes]


@pytest.mark.parametrize(("page", "pattern", "compute"), _quote_params(QUOTES),
                         ids=[f"{p}:{pat[:30]}" for p, pat, _ in QUOTES])
def test_quoted_number_is_computed(page, pattern, compute):
    number = quoted(page, pattern)
    value = compute()
    assert abs(float(number) - value) <= half_unit(number), (
        f"{page} quotes {number}, the code computes {value:.6g}")


@pytest.mark.parametrize(("page", "pattern", "expression"), BLOCK_QUOTES,
                         ids=[f"{p}:{e[:40]}" for p, _, e in BLOCK_QUOTES])
def test_number_quoted_in_a_block_comment_is_computed(page, pattern, expression, capsys):
    number = quoted(page, pattern)
    value = float(eval(expression, page_namespace(page)))
    capsys.readouterr()
    assert abs(float(number) - value) <= half_unit(number), (
        f"{page} quotes {number} for {expression}, the blocks compute {value:.6g}")


def test_the_rule_catches_a_drift():
    assert half_unit("6.0") == pytest.approx(0.05)
    assert abs(10.0 - rise_acceleration_at_rest()) > half_unit("10")  # the old "about 10"
