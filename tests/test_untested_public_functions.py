"""Public functions that no test ran (branch coverage, docs/testing.md), each checked.

``python tests/coverage_report.py`` after ``coverage run -m pytest`` lists them; each test
below checks one against an independent value.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from hydrodynamics import Sphere
from hydrodynamics.mesh_shape import MeshShape


def test_displaced_mass_and_total_mass_of_the_bundled_model(bundled):
    vehicle = bundled.bodies["vehicle"]
    assert vehicle.hydro.displaced_mass(1000.0) == pytest.approx(1000.0 * vehicle.volume)
    assert bundled.bodies.total_mass == pytest.approx(sum(row.mass for row in bundled.bodies))
    assert bundled.bodies.total_mass == pytest.approx(bundled.total_mass)


def test_projected_areas_of_a_sphere_and_a_box_mesh():
    np.testing.assert_allclose(Sphere(0.2).projected_areas, [math.pi * 0.04] * 3)
    import trimesh

    box = trimesh.creation.box(extents=(0.8, 0.3, 0.2))
    vertices, faces = np.asarray(box.vertices), np.asarray(box.faces)
    mesh = MeshShape.from_arrays(vertices, faces, label="box")
    assert isinstance(mesh, MeshShape) and mesh.label == "box"
    assert mesh.volume == pytest.approx(0.048, rel=1e-13)
    np.testing.assert_allclose(sorted(mesh.projected_areas), sorted([0.06, 0.16, 0.24]),
                               rtol=1e-12)


def test_a_pivot_cylinder_length_is_retracted_length_plus_stroke():
    from uvms_pin.actuation.preset import paper_lift_drive

    drive = paper_lift_drive()
    lo, hi = drive.usable_range()
    theta = np.linspace(lo, hi, 5)
    np.testing.assert_allclose(drive.cylinder_length(theta),
                               drive.cylinder.retracted_length + drive.stroke(theta))


def test_preset_field_names_are_its_fields():
    from uvms_pin.presets import PAPER_PRESET, UVMSPreset

    names = UVMSPreset.field_names()
    assert {"vehicle_mass", "mount_point", "fluid_density"} <= set(names)
    assert all(hasattr(PAPER_PRESET, name) for name in names)


def test_quintic_waypoints_duration_and_trajectory_accessors(bundled):
    from uvms_pin.sim import QuinticWaypoints, simulate

    amplitude = 0.1 * np.ones(bundled.nv - 6)
    motion = QuinticWaypoints.back_and_forth(amplitude, center=np.zeros(bundled.nv - 6),
                                             start=0.2, move_time=0.3, repeats=1)
    assert motion.duration == pytest.approx(0.2 + 3 * 0.3)
    np.testing.assert_allclose(motion.positions(motion.duration), 0.0, atol=1e-12)
    tr = simulate(bundled, bundled.neutral(), None, 0.2, dt=0.01, output_dt=0.1)
    np.testing.assert_array_equal(tr.position_W, tr.q[:, :3])
    np.testing.assert_array_equal(tr.joint_velocities, tr.v[:, 6:])


def test_hybrid_solution_splits_vehicle_and_joints(bundled):
    q, v = bundled.neutral(), np.zeros(bundled.nv)
    solution = bundled.prescribed_joint_dynamics(q, v, np.ones(bundled.nv - 6))
    np.testing.assert_array_equal(solution.vehicle_acceleration, solution.a[:6])
    np.testing.assert_array_equal(solution.joint_torques, solution.tau[6:])
    # the joints' torques are what inverse dynamics needs for the full acceleration
    np.testing.assert_allclose(bundled.inverse_dynamics(q, v, solution.a)[6:],
                               solution.joint_torques, atol=1e-9)


def test_animation_duration_and_recorder_size():
    from uvms_pin.viz.animation import TransformAnimation
    from uvms_pin.viz.recorder import CommandRecorder

    assert TransformAnimation(np.array([0.0, 15.0, 60.0]), fps=30.0).duration == 2.0
    recorder = CommandRecorder()
    recorder.packets += [b"abc", b"de"]
    assert recorder.size == 5 and len(recorder) == 2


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


def test_mesh_primitives_rows_agree_with_the_primitives():
    from uvms_pin.studies.mesh_primitives import rows

    table = rows()
    assert len(table) == 5
    for case, mesh, v_exact, v_mesh, _, error in table:
        assert v_mesh == pytest.approx(v_exact, rel=0.02), case
        assert 0.0 <= error < 0.05, (case, mesh)
    assert table[0][5] < 1e-12  # the box mesh is exact


@pytest.mark.parametrize("module", ["sims/paper.py", "sims/replay.py", "sims/plan.py",
                                    "uvms_pin.benchmarks.__main__"])
def test_module_entry_points_show_their_help(module, capsys):
    """The scripts of sims/ and ``python -m uvms_pin.benchmarks`` (the docs run them in a
    subprocess, which coverage does not follow) parse their options in process:
    ``--help`` exits with status 0."""
    import importlib

    from helpers import sims_script

    main = (sims_script(module[len("sims/"):-len(".py")]).main if module.startswith("sims/")
            else importlib.import_module(module).main)
    try:
        status = main(["--help"])
    except SystemExit as exc:
        status = exc.code
    assert status == 0
    assert "usage" in capsys.readouterr().out.lower()


def test_mesh_primitives_entry_point_prints_the_table(capsys):
    from uvms_pin.studies.mesh_primitives import main

    assert main([]) == 0
    out = capsys.readouterr().out
    assert "box 0.7x0.5x0.5" in out and "icosphere 5" in out


def test_dask_executor_names_an_unreachable_scheduler():
    from uvms_pin.errors import UVMSError
    from uvms_pin.sweep import dask_executor

    with pytest.raises(UVMSError, match="127.0.0.1:9"):
        with dask_executor("tcp://127.0.0.1:9"):
            pass
