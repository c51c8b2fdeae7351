"""`uvms replay` applies the model's <measurement>: the IMU's mounting and the clock shift."""

import dataclasses
import json
from pathlib import Path

import numpy as np
import pytest

from uvms_pin.cli import main
from uvms_pin.data import read_trial, sample_trial
from uvms_pin.readers import bundled_urdf_path
from uvms_pin.readers.measurement import MeasurementSpec
from uvms_pin.readers.rpy import rpy_to_matrix
from uvms_pin.sim import Trajectory
from uvms_pin.studies.replay import ReplayConfig, ReplayError, imu_roll_pitch_deg, replay_setup
from uvms_pin.studies.replay.setup import equilibrium_roll_pitch_deg, imu_rotation_in_body
from uvms_pin.studies.replay.trial import attitude_errors, load_model, simulate_trial
from uvms_pin.system import UVMS

pytestmark = [pytest.mark.xdist_group("replay")]

BLUEROV = bundled_urdf_path("bluerov2_heavy_alpha5").read_text()
PITCH = 0.02  # [rad], the IMU's mounting of the tests


def _model(tmp_path: Path, element: str) -> Path:
    path = tmp_path / "measured.urdf"
    path.write_text(BLUEROV.replace("</robot>", element + "\n</robot>"))
    return path


def _quaternions(roll, pitch, yaw):
    """Unit quaternions (x, y, z, w) of ZYX Euler angles [rad], each shape (N,)."""
    from hydrodynamics.conventions import matrix_to_quaternion

    return np.array([matrix_to_quaternion(rpy_to_matrix(a)) for a in zip(roll, pitch, yaw)])


def test_the_imu_reads_the_body_attitude_turned_by_its_mounting():
    """Analytic: a body at pitch theta, no roll, any yaw; the IMU pitched by 0.02 rad on it
    reads pitch theta + 0.02 and roll 0; without a mounting, the body's own angles."""
    theta = np.linspace(-0.4, 0.5, 7)
    psi = np.linspace(-3.0, 3.0, 7)
    q = np.zeros((7, 11))
    q[:, 3:7] = _quaternions(np.zeros(7), theta, psi)
    roll, pitch = imu_roll_pitch_deg(q, rpy_to_matrix((0.0, PITCH, 0.0)))
    np.testing.assert_allclose(pitch, np.degrees(theta + PITCH), rtol=0, atol=1e-12)
    np.testing.assert_allclose(roll, 0.0, rtol=0, atol=1e-12)
    body = imu_roll_pitch_deg(q)
    np.testing.assert_allclose(body[1], np.degrees(theta), rtol=0, atol=1e-12)
    trajectory = Trajectory(t=np.arange(7.0), q=q, v=np.zeros((7, 10)), a=np.zeros((7, 10)),
                            tau=np.zeros((7, 10)), kinetic_energy=np.zeros(7),
                            potential_energy=np.zeros(7))
    euler = np.degrees(trajectory.euler_zyx)
    assert np.array_equal(body[0], euler[:, 0]) and np.array_equal(body[1], euler[:, 1])
    assert equilibrium_roll_pitch_deg(0.0, 0.1, rpy_to_matrix((0, PITCH, 0)))[1] == (
        pytest.approx(np.degrees(0.1 + PITCH), abs=1e-12))


def test_the_initial_body_attitude_is_the_imus_rest_attitude_turned_back(tmp_path):
    """R_WB0 = R_WI_rest R_BI^T: with a roll-free rest attitude, the body starts pitched
    0.02 rad less than the IMU reads; the IMU reads its rest attitude at t = 0."""
    uvms = UVMS.from_urdf(_model(tmp_path, f'<measurement><imu link="vehicle" '
                                           f'rpy="0 {PITCH} 0"/></measurement>'))
    trial = read_trial(sample_trial())
    n = trial.imu_times.size
    theta = np.radians(4.0) + 0.01 * np.sin(np.arange(n))
    level = dataclasses.replace(trial, imu_quat_xyzw=_quaternions(np.zeros(n), theta,
                                                                   np.full(n, 0.3)))
    setup = replay_setup(level, ReplayConfig(), uvms)
    np.testing.assert_allclose(setup.R_BI, rpy_to_matrix((0, PITCH, 0)), rtol=0, atol=1e-15)
    body_roll, body_pitch = imu_roll_pitch_deg(setup.q0[None])
    rest_pitch = np.degrees(np.mean(theta[setup.rest]))
    assert body_pitch[0] == pytest.approx(rest_pitch - np.degrees(PITCH), abs=1e-6)
    assert body_roll[0] == pytest.approx(0.0, abs=1e-12)
    imu = imu_roll_pitch_deg(setup.q0[None], setup.R_BI)
    assert imu[1][0] == pytest.approx(body_pitch[0] + np.degrees(PITCH), abs=1e-12)
    # without the element: the rest quaternion itself, exactly as before; and so with a
    # mounting that is exactly the identity
    plain = replay_setup(level, ReplayConfig(), load_model("bluerov2_heavy_alpha5"))
    assert not plain.has_imu_rotation and np.array_equal(plain.R_BI, np.eye(3))
    assert plain.time_shift == 0.0 and plain.time_shift_source.startswith("default")
    level_imu = UVMS.from_urdf(_model(tmp_path, '<measurement><imu link="vehicle"/>'
                                                '</measurement>'))
    assert np.array_equal(replay_setup(level, ReplayConfig(), level_imu).q0, plain.q0)


def test_an_imu_on_a_link_fixed_to_the_vehicle_composes_its_placement(tmp_path):
    uvms = UVMS.from_urdf(_model(tmp_path, '<measurement><imu link="alpha_base_link" '
                                           'rpy="0.1 0 0"/></measurement>'))
    assert uvms.measurement.imu_link == "alpha_base_link"
    R_BL = uvms.model.frames[uvms.model.getFrameId("alpha_base_link")].placement.rotation
    np.testing.assert_allclose(imu_rotation_in_body(uvms, uvms.measurement),
                               R_BL @ rpy_to_matrix((0.1, 0, 0)), rtol=0, atol=1e-15)
    moving = MeasurementSpec("alpha_shoulder_link", np.eye(3))
    with pytest.raises(ReplayError, match="moves relative to the vehicle"):
        imu_rotation_in_body(uvms, moving)


def _replay(tmp_path, model, *args):
    out = tmp_path / ("out" + "".join(a.replace(".", "") for a in args))
    assert main(["replay", "--sample", "--model", str(model), "--out", str(out), "--workers",
                 "1", "--quiet", *args]) == 0
    doc = json.loads((out / "summary.json").read_text())
    return doc, doc["trials"]["sample_alt_002-0"], out


@pytest.mark.slow
@pytest.mark.cli
def test_replay_applies_the_mounting_and_the_clock_shift_and_says_so(tmp_path, capsys):
    model = _model(tmp_path, f'<measurement><imu link="vehicle" rpy="0 {PITCH} 0"/>'
                             '<clock_shift value="0.12"/></measurement>')
    doc, s, out = _replay(tmp_path, model)
    assert doc["config"]["time_shift"] is None
    assert s["time_shift"] == 0.12
    assert s["time_shift_source"] == f"model (<measurement><clock_shift> of {model})"
    assert s["imu_link"] == "vehicle"
    np.testing.assert_allclose(s["imu_rotation_B"], rpy_to_matrix((0, PITCH, 0)), atol=1e-15)
    # the fit's path (replay_setup, simulate_trial, imu_roll_pitch_deg, attitude_errors)
    # gives the replay's numbers exactly
    trial = read_trial(sample_trial())
    config = ReplayConfig(model=str(model))
    uvms = load_model(str(model))
    setup = replay_setup(trial, config, uvms)
    trajectory, _ = simulate_trial(trial, config, setup)
    sim = imu_roll_pitch_deg(trajectory.q, setup.R_BI)
    err = attitude_errors(trajectory.t + setup.t0, *sim, trial.imu_times,
                          *trial.imu_roll_pitch_deg, setup.window, setup.time_shift)
    assert err["pitch_rmse_deg"] == s["pitch_rmse_deg"]
    assert err["roll_rmse_deg"] == s["roll_rmse_deg"]
    # the IMU reads its rest attitude (the mean rest quaternion) at the start
    saved = Trajectory.load(next((out / "cases").glob("*.npz")))
    quats = trial.imu_quat_xyzw[setup.rest]
    mean = quats.mean(axis=0) / np.linalg.norm(quats.mean(axis=0))  # signs agree at rest
    measured = imu_roll_pitch_deg(np.concatenate([np.zeros(3), mean])[None])
    started = imu_roll_pitch_deg(saved.q[:1], s["imu_rotation_B"])
    np.testing.assert_allclose(np.ravel(started), np.ravel(measured), rtol=0, atol=1e-12)
    assert abs(imu_roll_pitch_deg(saved.q[:1])[1][0] - measured[1][0]) > 1.0  # the body's
    assert "time shift not given: model (<measurement><clock_shift>" in (
        out / "report.md").read_text()
    # a shift given on the command line wins, and says so
    _, given, _ = _replay(tmp_path, model, "--time-shift", "0.05")
    assert given["time_shift"] == 0.05 and given["time_shift_source"].startswith("given")
    _, auto, _ = _replay(tmp_path, model, "--time-shift", "auto")
    assert auto["time_shift_source"].startswith("auto") and -1.0 <= auto["time_shift"] <= 1.0


def test_a_fit_can_replace_the_models_measurement(tmp_path):
    uvms = UVMS.from_urdf(_model(tmp_path, '<measurement><clock_shift value="0.3"/>'
                                           '</measurement>'))
    trial = read_trial(sample_trial())
    assert replay_setup(trial, ReplayConfig(), uvms).time_shift == 0.3
    candidate = MeasurementSpec("vehicle", (0.0, -0.01, 0.0), 0.07)
    setup = replay_setup(trial, ReplayConfig(), uvms, measurement=candidate)
    assert setup.time_shift == 0.07 and setup.imu_link == "vehicle"
    np.testing.assert_allclose(setup.R_BI, rpy_to_matrix((0, -0.01, 0)), atol=1e-15)
    assert replay_setup(trial, ReplayConfig(time_shift=0.0), uvms).time_shift_source.startswith(
        "given")
