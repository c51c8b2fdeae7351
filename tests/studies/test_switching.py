"""Term-switching experiments (issue 20, item 3): which term sets the ~2.9 % limit.

The conclusion of docs/study.md at BG = 0.5 mm, on the study's full 20 s runs (bracket
to the default 2 %, cached in helpers.switching_at_half_mm and shared with
tests/test_docs_numbers.py): changing the arm's rigid inertia or removing the added mass
leaves the critical ratio within its bracket; removing most of the arm's weight in water
(its posture moment) or holding each posture twice as long moves it far.
"""

import pytest

import uvms_pin.studies.volume_ratio as study
from uvms_pin.studies.sensitivity.plots import plot_switching
from uvms_pin.studies.switching import EXPERIMENTS, Experiment, switching_lines

from helpers import switching_at_half_mm

pytestmark = [pytest.mark.slow, pytest.mark.xdist_group("switching")]


@pytest.fixture(scope="module")
def rows():
    return switching_at_half_mm()


@pytest.mark.slow
def test_nominal_is_the_sensitivity_studys_bracket(rows):
    nominal = rows["nominal"]
    assert nominal.lower < nominal.upper <= 1.02 * nominal.lower * (1 + 1e-12)
    assert 0.027 < nominal.midpoint < 0.031  # "about 2.9 %" (issue 20)


def test_arm_inertia_and_added_mass_do_not_set_the_limit(rows):
    nominal = rows["nominal"].midpoint
    for name in ("arm rigid inertia x2", "added mass off"):
        assert abs(rows[name].midpoint / nominal - 1) < 0.03, name  # bracket width + 1 %


def test_arm_posture_moment_and_its_timing_set_the_limit(rows):
    nominal = rows["nominal"].midpoint
    assert rows["links neutrally buoyant (1025 kg/m^3)"].midpoint / nominal > 1.5
    assert rows["motion 2x slower (segments 5 s)"].midpoint / nominal < 0.75


def test_experiment_changes_apply_to_the_config():
    base = study.StudyConfig(bg=0.0005)
    by_name = {e.name: e for e in EXPERIMENTS}
    assert by_name["motion 2x slower (segments 5 s)"].apply(base).move_time == 5.0
    both = by_name["drag x2 (vehicle and arm)"].apply(base)
    assert both.vehicle_drag_coefficient == 2 * base.vehicle_drag_coefficient
    assert both.link_drag_coefficient == 2 * base.link_drag_coefficient
    assert Experiment("x", "x", {"added_mass": False}).apply(base).added_mass is False
    assert by_name["nominal"].apply(base) == base
    assert len(by_name) == len(EXPERIMENTS)  # names are unique


def test_table_and_figure(rows, tmp_path):
    lines = switching_lines(list(rows.values()))
    assert lines[0].startswith("| BG [mm] | change |")
    assert len(lines) == 2 + len(rows)
    assert "| 0.5 | nominal | nominal |" in lines[2] and lines[2].endswith("| 1 |  |")
    path = plot_switching(list(rows.values()), tmp_path / "switching.png")
    assert path.stat().st_size > 10_000
