"""Smoke run of the benchmark suite (tiny repeat counts; no timing is asserted)."""

import json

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


def test_mujoco_equivalent_model_has_the_same_mass_and_dofs():
    # the test extra installs mujoco (the 'bench' extra for users)
    from uvms_benchmarks.mujoco_model import load_mujoco
    from uvms_pin import UVMS

    uvms = UVMS.from_urdf()
    model, _ = load_mujoco(uvms)
    assert model.nv == uvms.nv
    assert abs(model.body_mass.sum() - uvms.total_mass) < 1e-5
    assert model.ngeom == sum(len(r.hydro.shapes) for r in uvms.bodies)
