"""Smoke run of the benchmark suite (tiny repeat counts; no timing is asserted)."""

import json

from uvms_benchmarks.suite import CHAIN_LINKS
from uvms_benchmarks.targets import TARGETS, judge
from uvms_pin.cli import main


def test_benchmark_smoke_run(tmp_path, capsys):
    out = tmp_path / "bench.json"
    argv = ["bench", "--quick", "--no-paper", "--repeat", "1", "--target", "0.001",
            "--batch", "20", "-o", str(out)]
    assert main(argv) == 0
    table = capsys.readouterr().out
    assert "forward_dynamics" in table and "pin.aba" in table
    results = json.loads(out.read_text())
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
    from uvms_benchmarks.mujoco_model import load_mujoco
    from uvms_pin import UVMS

    uvms = UVMS.from_urdf()
    model, _ = load_mujoco(uvms)
    assert model.nv == uvms.nv
    assert abs(model.body_mass.sum() - uvms.total_mass) < 1e-5
    assert model.ngeom == sum(len(r.hydro.shapes) for r in uvms.bodies)
