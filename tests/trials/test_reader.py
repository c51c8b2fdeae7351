"""uvms_pin.data: the Hinsdale 2023 reader, TOML mappings, cleaning and error messages."""

import shutil
from pathlib import Path

import numpy as np
import pytest

from uvms_pin.data import TrialDataError, get_mapping, read_trial, roll_pitch_deg

HINSDALE = Path(__file__).resolve().parents[1] / "data" / "hinsdale"


def _copy_trial(tmp_path, name="traj_alt_002-0", rows=None):
    for suffix in ("_imu.csv", "_joint_states.csv", "_mocap.csv"):
        lines = (HINSDALE / f"{name}{suffix}").read_text().splitlines()
        if rows is not None:
            lines = lines[: rows + 1]
        (tmp_path / f"{name}{suffix}").write_text("\n".join(lines) + "\n")
    meta = HINSDALE / f"metadata_{name[4:]}.yml"
    if meta.is_file():
        shutil.copy(meta, tmp_path / meta.name)
    return tmp_path / name


def test_reads_a_hinsdale_trial_on_one_clock():
    trial = read_trial(HINSDALE / "traj_alt_002-0")
    assert trial.name == "traj_alt_002-0"
    assert trial.joint_times[0] == 0.0
    assert trial.joint_times.size == 1085
    assert set(trial.joint_columns) == {f"axis_{c}_pos" for c in "abcde"}
    # metadata start_time 2.75 s on the joint clock, which starts at 0.0119 s
    assert trial.motion_start == pytest.approx(2.75 - 0.011913537979125977)
    assert trial.imu_times[0] == pytest.approx(0.030629873275756836 - 0.011913537979125977)
    roll, pitch = trial.imu_roll_pitch_deg
    assert np.mean(roll[:10]) == pytest.approx(4.34, abs=0.01)
    assert np.mean(pitch[:10]) == pytest.approx(3.94, abs=0.01)
    assert trial.mocap_times is not None and trial.dropped["mocap_flip_samples"] == 0
    assert trial.dropped["joints_repeated_time_rows"] == 0


def test_baseline_without_metadata():
    trial = read_trial(HINSDALE / "baseline1")
    assert trial.motion_start is None
    assert trial.joint_end < 15.0


def test_drops_nan_and_repeated_stamps_and_counts_them(tmp_path):
    prefix = _copy_trial(tmp_path, rows=60)
    path = tmp_path / "traj_alt_002-0_joint_states.csv"
    lines = path.read_text().splitlines()
    lines.insert(10, lines[9])                       # a repeated time stamp
    cells = lines[20].split(",")
    cells[3] = "nan"
    lines[20] = ",".join(cells)                      # a NaN cell
    path.write_text("\n".join(lines) + "\n")
    trial = read_trial(prefix)
    assert trial.dropped["joints_repeated_time_rows"] == 1
    assert trial.dropped["joints_nan_rows"] == 1
    assert trial.joint_times.size == 60 - 1
    assert np.all(np.diff(trial.joint_times) > 0)


def test_rejects_mocap_flips(tmp_path):
    prefix = _copy_trial(tmp_path, rows=300)
    path = tmp_path / "traj_alt_002-0_mocap.csv"
    lines = path.read_text().splitlines()
    header = lines[0].split(",")
    ix, iy, iz, iw = (header.index(c) for c in ("x_ori", "y_ori", "z_ori", "w_ori"))
    for r in range(100, 105):                        # a tracking flip: half turn about x
        cells = lines[r].split(",")
        x, y, z, w = (float(cells[i]) for i in (ix, iy, iz, iw))
        # (1, 0, 0, 0) * (x, y, z, w): Hamilton product with the x half turn
        cells[ix], cells[iy], cells[iz], cells[iw] = (repr(w), repr(-z), repr(y), repr(-x))
        lines[r] = ",".join(cells)
    path.write_text("\n".join(lines) + "\n")
    trial = read_trial(prefix)
    assert trial.dropped["mocap_flip_samples"] == 5
    roll, _ = trial.mocap_roll_pitch_deg
    assert np.abs(roll).max() < 20.0


@pytest.mark.parametrize("edit, match", [
    (lambda cells: cells.__setitem__(2, "abc"), r"_joint_states.csv: row 6, column "
                                                r"'axis_b_pos': 'abc' is not a number"),
    (lambda cells: cells.__setitem__(2, "inf"), "row 6, column 'axis_b_pos': 'inf' is infinite"),
])
def test_bad_cells_name_file_row_and_column(tmp_path, edit, match):
    prefix = _copy_trial(tmp_path, rows=40)
    path = tmp_path / "traj_alt_002-0_joint_states.csv"
    lines = path.read_text().splitlines()
    cells = lines[5].split(",")
    edit(cells)
    lines[5] = ",".join(cells)
    path.write_text("\n".join(lines) + "\n")
    with pytest.raises(TrialDataError, match=match):
        read_trial(prefix)


def test_missing_file_and_column(tmp_path):
    with pytest.raises(TrialDataError, match="no trial 'nothing' in the folder"):
        read_trial(tmp_path / "nothing")
    prefix = _copy_trial(tmp_path, rows=20)
    path = tmp_path / "traj_alt_002-0_imu.csv"
    path.write_text(path.read_text().replace("w_ori", "w"))
    with pytest.raises(TrialDataError, match="_imu.csv: column 'w_ori' is missing"):
        read_trial(prefix)


def _write_other_log(tmp_path, trial):
    """The same trial as another logger would write it: ms, degrees, wxyz, NED/FRD IMU."""
    js = np.column_stack([trial.joint_times * 1e3 + 5000.0] +
                         [np.degrees(trial.joint_columns[f"axis_{c}_pos"]) for c in "bcde"])
    np.savetxt(tmp_path / "run7_joints.csv", js, delimiter=",", comments="",
               header="stamp,jb,jc,jd,je")
    q = trial.imu_quat_xyzw * np.array([1.0, -1.0, -1.0, 1.0])  # FLU/z-up -> FRD/NED
    imu = np.column_stack([trial.imu_times * 1e3 + 5000.0, q[:, 3], q[:, 0], q[:, 1], q[:, 2]])
    np.savetxt(tmp_path / "run7_imu.csv", imu, delimiter=",", comments="",
               header="stamp,qw,qx,qy,qz")
    mapping = tmp_path / "other.toml"
    mapping.write_text(
        '[joints]\nsuffix = "_joints.csv"\ntime = "stamp"\ntime_unit = "ms"\n'
        'columns = ["jb", "jc", "jd", "je"]\nunit = "deg"\n\n'
        '[joints.map]\nalpha_axis_e = ["je", -175.898]\nalpha_axis_d = ["jd", 0.0]\n'
        'alpha_axis_c = ["jc", 0.0]\nalpha_axis_b = ["jb", -164.955]\n\n'
        '[imu]\nsuffix = "_imu.csv"\ntime = "stamp"\ntime_unit = "ms"\n'
        'quaternion = ["qw", "qx", "qy", "qz"]\norder = "wxyz"\nframe = "ned-frd"\n')
    return tmp_path / "run7", mapping


@pytest.mark.slow
def test_toml_mapping_reads_another_log_to_the_same_arrays(tmp_path):
    trial = read_trial(HINSDALE / "traj_alt_002-0")
    prefix, mapping_file = _write_other_log(tmp_path, trial)
    mapping = get_mapping(str(mapping_file))
    other = read_trial(prefix, mapping)
    np.testing.assert_allclose(other.joint_times, trial.joint_times, atol=1e-9)
    np.testing.assert_allclose(other.imu_times, trial.imu_times, atol=1e-9)
    np.testing.assert_allclose(other.joint_columns["jd"], trial.joint_columns["axis_d_pos"],
                               rtol=1e-12)
    for a, b in zip(other.imu_roll_pitch_deg, trial.imu_roll_pitch_deg):
        np.testing.assert_allclose(a, b, atol=1e-9)
    assert mapping.joint_map["alpha_axis_e"] == ("je", pytest.approx(np.radians(-175.898)))
    assert other.mocap_times is None and other.motion_start is None


def test_frd_pitch_is_the_opposite_of_flu_pitch():
    half = np.radians(5.0) / 2
    q_frd = np.array([[0.0, np.sin(half), 0.0, np.cos(half)]])  # nose up 5 deg in FRD
    q_flu = q_frd * np.array([1.0, -1.0, -1.0, 1.0])
    roll, pitch = roll_pitch_deg(q_flu)
    assert pitch[0] == pytest.approx(-5.0) and roll[0] == pytest.approx(0.0, abs=1e-12)


@pytest.mark.parametrize("text, match", [
    ('[imu]\nsuffix = "x"\n', r"\[joints\] and \[imu\] are required"),
    ('[joints]\nsuffix = "a"\ntime = "t"\ncolumns = ["j"]\nunit = "grad"\n'
     '[imu]\nsuffix = "b"\ntime = "t"\nquaternion = ["a", "b", "c", "d"]\n',
     r"\[joints\]: unit = 'grad' is not one of"),
    ('[joints]\nsuffix = "a"\ntime = "t"\ncolumns = ["j"]\n'
     '[imu]\nsuffix = "b"\ntime = "t"\nquaternion = ["a", "b"]\n',
     r"\[imu\]: quaternion must be 4 column names"),
    ('[joints]\nsuffix = "a"\ntime = "t"\ncolumns = ["j"]\ncolour = 1\n'
     '[imu]\nsuffix = "b"\ntime = "t"\nquaternion = ["a", "b", "c", "d"]\n',
     r"\[joints\]: unknown key 'colour'"),
    ("not toml = = 1", "not a readable TOML file"),
])
def test_bad_mapping_files(tmp_path, text, match):
    path = tmp_path / "m.toml"
    path.write_text(text)
    with pytest.raises(TrialDataError, match=match):
        get_mapping(str(path))
    with pytest.raises(TrialDataError, match="unknown trial format 'nope'"):
        get_mapping("nope")
