"""The benchmark suite's results have the structure they claim (no timing is asserted).

A smoke run (tiny repeat counts) is checked against the registry of rows in
``uvms_pin/benchmarks/rows.py``: no registered row is missing (MuJoCo's rows too, since the test
extra installs MuJoCo), no row is unregistered, every row names its baseline and carries
the baseline's measurement from the same run with the ratio of the two, and the machine and
the versions are recorded.
"""

import importlib.util
import json
import math

import pytest

from uvms_pin.benchmarks.rows import EXPECTED_ROWS, expected_rows
from uvms_pin.benchmarks.suite import CHAIN_LINKS
from uvms_pin.benchmarks.targets import TARGETS, judge
from uvms_pin.cli import main

import models

pytestmark = [pytest.mark.slow, pytest.mark.xdist_group("bench")]

HAVE_MUJOCO = importlib.util.find_spec("mujoco") is not None


@pytest.fixture(scope="module")
def bench_results(tmp_path_factory):
    out = tmp_path_factory.mktemp("bench") / "bench.json"
    argv = ["bench", "--quick", "--no-paper", "--repeat", "1", "--target", "0.001",
            "--batch", "20", "-o", str(out)]
    assert main(argv) == 0
    return json.loads(out.read_text())


def positive(x) -> bool:
    return isinstance(x, (int, float)) and math.isfinite(x) and x > 0


@pytest.mark.slow
@pytest.mark.cli
def test_no_row_missing_and_none_unregistered(bench_results):
    names = [r["name"] for r in bench_results["rows"]]
    assert len(names) == len(set(names)), "a row name twice"
    expected = expected_rows(mujoco=HAVE_MUJOCO)
    assert set(expected) <= set(names), f"missing rows: {set(expected) - set(names)}"
    registered = {row.name for row in EXPECTED_ROWS}
    assert set(names) <= registered, (
        f"rows not in uvms_pin/benchmarks/rows.py: {set(names) - registered}")


def test_mujoco_is_installed_for_the_tests():
    """The test extra installs MuJoCo: its rows are never silently skipped in CI."""
    assert HAVE_MUJOCO


@pytest.mark.cli
def test_every_row_has_its_baseline_measured_in_the_same_run(bench_results):
    registry = {row.name: row for row in EXPECTED_ROWS}
    for row in bench_results["rows"]:
        spec = registry[row["name"]]
        if spec.ratio_only:  # a ratio of the chains' rows (test_scaling_tables_... below)
            assert positive(row["ratio"]) and row["ratio_is"], row
            continue
        ours_key, base_key = (("us", "baseline_us") if spec.per_call
                              else (spec.ours, spec.base))
        assert positive(row[ours_key]), row
        if spec.needs_mujoco and not HAVE_MUJOCO:
            assert base_key not in row
            continue
        assert row["baseline"].startswith(spec.baseline), row
        assert positive(row[base_key]), row
        assert "target" in row, row
        if spec.per_call:  # ratio of the medians; us and baseline_us are the medians
            assert row["ratio"] == pytest.approx(row["us"] / row["baseline_us"], rel=1e-9)
            low, high = row["spread_us"]
            assert low <= row["us"] <= high, row
        else:
            scale = row["threads"] if spec.per_thread else 1
            assert row["ratio"] == pytest.approx(row[ours_key] / (scale * row[base_key]),
                                                 rel=1e-9)


@pytest.mark.cli
def test_machine_and_versions_are_recorded(bench_results):
    machine = bench_results["machine"]
    for key in ("platform", "python", "processor", "pinocchio", "numpy", "uvms_pin"):
        assert isinstance(machine[key], str) and machine[key], key
    assert isinstance(machine["cpus"], int) and machine["cpus"] >= 1
    if HAVE_MUJOCO:
        import mujoco

        assert machine["mujoco"] == mujoco.__version__
    import numpy
    import pinocchio

    import uvms_pin

    assert (machine["pinocchio"], machine["numpy"], machine["uvms_pin"]) == (
        pinocchio.__version__, numpy.__version__, uvms_pin.__version__)
    assert bench_results["settings"]["repeat"] == 1 and bench_results["settings"]["quick"]


@pytest.mark.cli
def test_scaling_tables_have_their_baselines(bench_results):
    links = bench_results["scaling_links"]
    assert [s["links"] for s in links] == [4, 8]
    for s in links:
        assert positive(s["forward_dynamics_us"]) and positive(s["aba_us"])
        assert s["ratio"] == pytest.approx(s["forward_dynamics_us"] / s["aba_us"], rel=1e-9)
    for s in bench_results["scaling_quadrature"]:
        assert positive(s["forward_dynamics_us"]) and positive(s["ratio_to_aba"])


@pytest.mark.cli
def test_table_prints_every_row(bench_results):
    from uvms_pin.benchmarks.suite import format_table

    table = format_table(bench_results)
    for row in bench_results["rows"]:
        assert row["name"] in table


@pytest.mark.cli
def test_the_target_rows_of_issue_13(bench_results):
    """A row per line of issue 13's target table, each with its peer, target and verdict."""
    from uvms_pin.benchmarks.suite import format_table

    results = bench_results
    table = format_table(results)
    names = [r["name"] for r in results["rows"]]
    for expected in ("forward_dynamics", "inverse_dynamics", "mass_matrix", "nonlinear_effects",
                     "Kane forward_dynamics", "forward_dynamics_batch (per state)",
                     "simulate RK4 steps/s", "Simulator.step, Python PD, control_dt = 10 dt",
                     "Simulator.step, Python PD, control_dt = 1 dt",
                     "allocate, 8 thrusters, within limits", "allocate, 8 thrusters, saturated"):
        assert expected in names
    assert all(r["ratio"] > 0 for r in results["rows"] if "ratio" in r)
    assert [s["links"] for s in results["scaling_links"]] == [4, 8]
    # issue 13: a row per line of its target table, each with its peer, target and verdict
    rows = {r["name"]: r for r in results["rows"]}
    for name, peer in (("forward_dynamics", "pin.aba"), ("inverse_dynamics", "pin.rnea"),
                       ("mass_matrix", "pin.crba"), ("forward_dynamics vs MuJoCo", "mj_forward"),
                       ("simulate RK4 steps/s", "mj_step"),
                       ("simulate recording every step", "recording the end only"),
                       ("forward_dynamics_batch threads", "threads=1"),
                       ("rollout vs mujoco.rollout", "mujoco.rollout")):
        assert peer in rows[name]["baseline"], name
        assert rows[name]["ratio"] > 0 and isinstance(rows[name]["met"], bool), name
        assert rows[name]["target"] == TARGETS[name].text() and name in table, name
    assert rows["forward_dynamics"]["moonshot"] == "<= 1.5x"
    assert isinstance(rows["simulate RK4 steps/s"]["moonshot_met"], bool)
    assert rows["forward_dynamics_batch threads"]["threads"] == 2
    assert rows["rollout vs mujoco.rollout"]["threads"] == 2
    chains = rows["forward_dynamics / pin.aba across chains"]
    assert chains["links"] == [4, 8] and isinstance(chains["met"], bool)
    assert "met" in table


def test_full_run_covers_chains_up_to_64_links():
    assert CHAIN_LINKS == (4, 8, 16, 32, 64)


def test_the_targets_judge_both_senses():
    fd = judge({"name": "forward_dynamics", "ratio": 1.9})
    assert (fd["met"], fd["moonshot_met"], fd["target"]) == (True, False, "<= 2x")
    sim = judge({"name": "simulate RK4 steps/s", "ratio": 1.1})
    assert (sim["met"], sim["moonshot_met"]) == (False, False)
    assert judge({"name": "simulate RK4 steps/s", "ratio": 2.5})["moonshot_met"] is True
    assert judge({"name": "rollout vs mujoco.rollout"})["met"] is None  # no peer: no verdict
    assert judge({"name": "Kane forward_dynamics", "ratio": 500.0, "target": "ref"})["met"] is None


def test_mujoco_equivalent_model_has_the_same_mass_and_dofs():
    # the test extra installs mujoco (the 'bench' extra for users)
    from uvms_pin.benchmarks.mujoco_model import load_mujoco

    uvms = models.uvms()
    model, _ = load_mujoco(uvms)
    assert model.nv == uvms.nv
    assert abs(model.body_mass.sum() - uvms.total_mass) < 1e-5
    assert model.ngeom == sum(len(r.hydro.shapes) for r in uvms.bodies)
