"""Requirements along a simulated motion, and ``uvms actuation`` end to end."""

import csv
import math

import numpy as np
import pytest

from uvms_pin import cli
from uvms_pin.actuation import PAPER_ACTUATION, requirements_from_trajectory
from uvms_pin.cli import actuation as cli_actuation
from uvms_pin.cli.app import COMMANDS
from uvms_pin.sim import QuinticWaypoints, Trajectory, simulate

JOINTS = ("shoulder_rotate", "upper_arm_lift", "elbow_rotate", "wrist_rotate", "claw")


@pytest.fixture(scope="module")
def trajectory(bundled):
    """1.2 s of motion: every joint out to 80 % of its limit and back."""
    upper = bundled.joint_upper_limits
    motion = QuinticWaypoints([0.1, 0.6, 1.1], [np.zeros(4), 0.8 * upper, np.zeros(4)])
    return simulate(bundled, bundled.neutral(), None, 1.2, motion=motion, dt=0.01,
                    output_dt=0.05)


@pytest.fixture(scope="module")
def trajectory_file(trajectory, tmp_path_factory):
    return trajectory.save(tmp_path_factory.mktemp("traj") / "motion.npz")


@pytest.fixture
def uvms_main():
    """uvms_pin.cli.main (the actuation command is registered: uvms_pin.cli.app.COMMANDS)."""
    assert cli_actuation in COMMANDS
    return cli.main


def test_requirements_along_a_trajectory_conserve_power(trajectory):
    req = requirements_from_trajectory(trajectory)
    assert tuple(h.joint for h in req.histories) == JOINTS
    for i, name in enumerate(trajectory.joint_names):
        h = req.history(name)
        np.testing.assert_allclose(h.power, trajectory.tau[:, 6 + i] * trajectory.v[:, 6 + i],
                                   rtol=1e-10, atol=1e-12)
        np.testing.assert_allclose(h.stroke, h.drive.stroke(trajectory.q[:, 7 + i]))
        assert np.all(h.pressure >= 0)
    lift = req.history("upper_arm_lift")
    moved = np.abs(lift.angle_rate) > 0
    assert moved.any() and np.all(lift.stroke_rate[moved] * lift.angle_rate[moved] < 0)
    claw = req.history("claw")  # locked: constant stroke, no load without a grip
    assert np.all(claw.stroke == claw.stroke[0]) and np.all(claw.force == 0)
    gripped = requirements_from_trajectory(trajectory, grip_force=200.0).history("claw")
    np.testing.assert_allclose(gripped.force, PAPER_ACTUATION.claw.grip_cylinder_force(200.0, 0))


@pytest.mark.slow
@pytest.mark.cli
def test_cli_on_a_trajectory_prints_the_table_and_writes_csv_and_png(
        uvms_main, trajectory, trajectory_file, tmp_path, capsys):
    out = tmp_path / "results"
    assert uvms_main(["actuation", str(trajectory_file), "-o", str(out)]) == 0
    printed = capsys.readouterr().out
    assert "push N" in printed and "p MPa" in printed
    for joint in JOINTS:
        assert joint in printed
    history = out / "actuation_motion.csv"
    with history.open() as fh:
        rows = list(csv.DictReader(fh))
    assert len(rows) == len(trajectory)
    lift_force = np.array([float(r["upper_arm_lift_force_N"]) for r in rows])
    i = trajectory.joint_names.index("upper_arm_lift")
    np.testing.assert_allclose(lift_force, trajectory.tau[:, 6 + i] / -0.025, rtol=1e-8,
                               atol=1e-9)
    with (out / "actuation_motion_peaks.csv").open() as fh:
        peaks = list(csv.DictReader(fh))
    assert [p["joint"] for p in peaks] == list(JOINTS)
    assert float(peaks[1]["max_abs_force_N"]) == pytest.approx(np.abs(lift_force).max(),
                                                               rel=1e-8)
    assert (out / "actuation_motion.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert not list(out.glob(".*.tmp"))


@pytest.mark.slow
@pytest.mark.cli
def test_cli_hold_payload_task(uvms_main, tmp_path, capsys):
    out = tmp_path / "hold"
    assert uvms_main(["actuation", "--task", "hold-payload", "-o", str(out)]) == 0
    printed = capsys.readouterr().out
    assert "net weight in water 85.2 N" in printed
    assert "406.3" in printed  # lift push: 10.16 N m / 25 mm
    with (out / "actuation_hold_payload_bundled_peaks.csv").open() as fh:
        peaks = {p["joint"]: p for p in csv.DictReader(fh)}
    assert float(peaks["upper_arm_lift"]["max_push_N"]) == pytest.approx(406.26, abs=0.01)
    assert (out / "actuation_hold_payload_bundled.png").is_file()


def _one_line_error(capsys):
    captured = capsys.readouterr()
    err = captured.err.strip()
    assert err.startswith("uvms actuation: error: ") and "\n" not in err, err
    assert "Traceback" not in captured.err
    return err


@pytest.mark.cli
def test_cli_bad_input_gives_one_line_errors(uvms_main, trajectory, tmp_path, capsys):
    assert uvms_main(["actuation", str(tmp_path / "missing.npz")]) == 2
    assert "missing.npz" in _one_line_error(capsys)
    assert uvms_main(["actuation", "-o", str(tmp_path)]) == 2
    assert "TRAJECTORY_FILE or --task" in _one_line_error(capsys)
    assert uvms_main(["actuation", str(tmp_path / "x.npz"), "--task", "hold-payload"]) == 2
    _one_line_error(capsys)
    assert uvms_main(["actuation", "--task", "hold-payload", "--payload-mass", "-3"]) == 2
    assert "mass" in _one_line_error(capsys)
    blocker = tmp_path / "file"
    blocker.write_text("")
    assert uvms_main(["actuation", "--task", "hold-payload", "-o", str(blocker / "sub")]) == 2
    assert "cannot create the output folder" in _one_line_error(capsys)

    not_npz = tmp_path / "text.npz"
    not_npz.write_text("hello")
    assert uvms_main(["actuation", str(not_npz)]) == cli.EXIT_ERROR  # the file's content
    _one_line_error(capsys)

    foreign = Trajectory(t=trajectory.t, q=trajectory.q, v=trajectory.v, a=trajectory.a,
                         tau=trajectory.tau, kinetic_energy=trajectory.kinetic_energy,
                         potential_energy=trajectory.potential_energy,
                         meta={**trajectory.meta, "joint_names": ["a", "b", "c", "d"]})
    path = foreign.save(tmp_path / "foreign.npz")
    assert uvms_main(["actuation", str(path), "-o", str(tmp_path)]) == cli.EXIT_ERROR
    assert "no actuator model" in _one_line_error(capsys)

    q = trajectory.q.copy()
    q[-1, 7 + trajectory.joint_names.index("wrist_rotate")] = math.radians(100.0)
    too_far = Trajectory(t=trajectory.t, q=q, v=trajectory.v, a=trajectory.a,
                         tau=trajectory.tau, kinetic_energy=trajectory.kinetic_energy,
                         potential_energy=trajectory.potential_energy, meta=trajectory.meta)
    path = too_far.save(tmp_path / "too_far.npz")
    assert uvms_main(["actuation", str(path), "-o", str(tmp_path)]) == cli.EXIT_ERROR
    err = _one_line_error(capsys)
    assert "joint 'wrist_rotate'" in err and "+100.00 deg at t = 1.2 s" in err


@pytest.mark.slow
def test_figures_read(trajectory):
    """Issue 18: every figure has labelled ticks on each axis, labels and a legend."""
    from uvms_pin.actuation.report import requirements_figure

    from helpers import check_figure_reads

    check_figure_reads(requirements_figure(requirements_from_trajectory(trajectory)))
    static = Trajectory(t=trajectory.t[:1], q=trajectory.q[:1], v=trajectory.v[:1],
                        a=trajectory.a[:1], tau=trajectory.tau[:1],
                        kinetic_energy=trajectory.kinetic_energy[:1],
                        potential_energy=trajectory.potential_energy[:1], meta=trajectory.meta)
    check_figure_reads(requirements_figure(requirements_from_trajectory(static)))
