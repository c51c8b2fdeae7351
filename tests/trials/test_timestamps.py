"""Time stamps and cells of a trial: strict numbers, time order, repeats, outliers, clocks."""

import random
import shutil
import warnings
from pathlib import Path

import numpy as np
import pytest

from uvms_pin.data import TrialDataError, TrialDataWarning, get_mapping, read_trial
from uvms_pin.data.timestamps import out_of_order

HINSDALE = Path(__file__).resolve().parents[1] / "data" / "hinsdale"
NAME = "traj_alt_002-0"


def _copy(tmp_path):
    for path in HINSDALE.glob(f"{NAME}_*.csv"):
        shutil.copy(path, tmp_path / path.name)
    shutil.copy(HINSDALE / "metadata__alt_002-0.yml", tmp_path)
    return tmp_path / NAME


def _edit_cell(path, row, column, text):
    """Set the cell of file row ``row`` (the header is row 1) in ``column``."""
    lines = path.read_text().splitlines()
    cells = lines[row - 1].split(",")
    cells[lines[0].split(",").index(column)] = text
    lines[row - 1] = ",".join(cells)
    path.write_text("\n".join(lines) + "\n")


@pytest.mark.parametrize("text, message", [
    ("1_0", "'1_0' is not a number"),            # float() reads it as 10.0
    ("0x10", "'0x10' is not a number"),
    ("\uff11\uff10", "is not a number"),         # full-width digits: float() reads 10.0
    ("1.5\u00a0", "is not a number"),            # a no-break space: float() strips it
    ("nan", "'nan' is not a time stamp"),        # was: the row dropped
    ("", "'' is not a time stamp"),
    ("1e999", "out of the float range"),
])
def test_time_cells_are_plain_finite_numbers(tmp_path, text, message):
    prefix = _copy(tmp_path)
    _edit_cell(tmp_path / f"{NAME}_joint_states.csv", 58, "time_secs", text)
    with pytest.raises(TrialDataError, match=f"row 58, column 'time_secs': .*{message}"):
        read_trial(prefix)


def test_data_cells_are_strict_too(tmp_path):
    prefix = _copy(tmp_path)
    _edit_cell(tmp_path / f"{NAME}_imu.csv", 7, "y_ori", "-0_039")
    with pytest.raises(TrialDataError, match=r"_imu.csv: row 7, column 'y_ori': '-0_039' is "
                                             r"not a number"):
        read_trial(prefix)


def test_metadata_start_time_is_strict(tmp_path):
    prefix = _copy(tmp_path)
    (tmp_path / "metadata__alt_002-0.yml").write_text("start_time: 2_75\n")
    with pytest.raises(TrialDataError, match=r"metadata__alt_002-0.yml: line 1, key "
                                             r"'start_time': ' 2_75' is not a number"):
        read_trial(prefix)


@pytest.mark.slow
def test_rows_out_of_time_order_are_sorted_with_one_warning(tmp_path):
    """The audit's case: the IMU rows shuffled were dropped (392 of 401), silently."""
    prefix = _copy(tmp_path)
    path = tmp_path / f"{NAME}_imu.csv"
    header, *rows = path.read_text().splitlines()
    random.Random(7).shuffle(rows)
    path.write_text("\n".join([header, *rows]) + "\n")
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        trial = read_trial(prefix)
    said = [str(w.message) for w in caught if issubclass(w.category, TrialDataWarning)]
    assert len(said) == 1
    assert f"_imu.csv: {out_of_order(np.array([float(r.split(',')[0]) for r in rows]))} of " \
           "401 rows were out of time order" in said[0]
    reference = read_trial(HINSDALE / NAME)
    np.testing.assert_array_equal(trial.imu_times, reference.imu_times)
    np.testing.assert_array_equal(trial.imu_quat_xyzw, reference.imu_quat_xyzw)
    assert trial.dropped == reference.dropped


def test_out_of_order_counts_the_rows_to_move():
    assert out_of_order(np.array([0.0, 1.0, 2.0, 3.0])) == 0
    assert out_of_order(np.array([0.0, 1.0, 9.0, 2.0, 3.0, 4.0])) == 1  # one stray row
    assert out_of_order(np.array([5.0, 0.0, 1.0, 2.0])) == 1
    assert out_of_order(np.arange(10.0)[::-1]) == 9
    assert out_of_order(np.array([0.0, 1.0, 1.0, 2.0])) == 0  # a repeat is in order


def test_one_time_stamp_with_two_sets_of_values_is_refused(tmp_path):
    prefix = _copy(tmp_path)
    path = tmp_path / f"{NAME}_joint_states.csv"
    lines = path.read_text().splitlines()
    cells = lines[9].split(",")
    cells[2] = "0.5"  # same time as line 10 (file row 10), another axis_b_pos
    lines.insert(10, ",".join(cells))
    path.write_text("\n".join(lines) + "\n")
    with pytest.raises(TrialDataError, match=r"rows 10 and 11 have the same time stamp "
                                             r"\('time_secs' = .*\) and different values"):
        read_trial(prefix)


@pytest.mark.parametrize("stream, row, value, refused_row", [
    ("_joint_states.csv", 58, "30000", 58),       # the audit's case: a 97 s, 322 MB replay
    ("_joint_states.csv", 2, "-30000", 2),
    ("_imu.csv", 401, "30000", 401),
    ("_mocap.csv", 300, "1e5", 300),
])
def test_an_outlier_time_stamp_is_refused_with_its_row(tmp_path, stream, row, value,
                                                       refused_row):
    prefix = _copy(tmp_path)
    _edit_cell(tmp_path / f"{NAME}{stream}", row, "time_secs", value)
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # refused before any warning about the order
        with pytest.raises(TrialDataError, match=rf"{stream}: row {refused_row}: time stamp "
                                                 r"'time_secs' = .* s is .* s from the nearest "
                                                 r"other one, more than 1000 median steps"):
            read_trial(prefix)


def test_a_gap_below_the_outlier_rule_is_kept(tmp_path):
    """A 6 s mocap dropout (real ones last up to 0.6 s) is below 10 s: read as it is."""
    prefix = _copy(tmp_path)
    path = tmp_path / f"{NAME}_mocap.csv"
    header, *rows = path.read_text().splitlines()
    kept = [r for r in rows if not 6.0 < float(r.split(",")[0]) < 12.0]
    path.write_text("\n".join([header, *kept]) + "\n")
    trial = read_trial(prefix)
    assert trial.mocap_times.size == len(kept)
    assert np.max(np.diff(trial.mocap_times)) > 5.9


def _mapping(tmp_path, joints_extra="", imu_extra="", top=""):
    path = tmp_path / "m.toml"
    path.write_text(
        f'{top}[joints]\nsuffix = "_joint_states.csv"\ntime = "time_secs"\n{joints_extra}'
        'columns = ["axis_a_pos", "axis_b_pos", "axis_c_pos", "axis_d_pos", "axis_e_pos"]\n'
        f'[imu]\nsuffix = "_imu.csv"\ntime = "time_secs"\n{imu_extra}'
        'quaternion = ["x_ori", "y_ori", "z_ori", "w_ori"]\n')
    return get_mapping(str(path))


@pytest.mark.parametrize("joints_extra, imu_extra, span", [
    ("", "time_offset = 1e16\n", r"\[1e\+16, 1e\+16\]"),     # the audit's case
    ("time_offset = 1e16\n", "", r"\[-1e\+16, -1e\+16\]"),
])
def test_a_stream_that_misses_the_joint_span_is_refused(tmp_path, joints_extra, imu_extra,
                                                        span):
    prefix = _copy(tmp_path)
    mapping = _mapping(tmp_path, joints_extra, imu_extra)
    with pytest.raises(TrialDataError, match=rf"_imu.csv: its time stamps span {span} s on the "
                                             r"trial clock, outside the joint states' \[0, "
                                             r"19.9891\] s"):
        read_trial(prefix, mapping)


def test_equal_offsets_cancel_exactly(tmp_path):
    """Equal offsets on every stream change nothing, however large (only differences
    matter); 1e12 s: float64 times there are 1.2e-4 s apart."""
    prefix = _copy(tmp_path)
    offset = "time_offset = 1e12\n"
    trial = read_trial(prefix, _mapping(tmp_path, offset, offset))
    reference = read_trial(prefix, _mapping(tmp_path))
    np.testing.assert_array_equal(trial.joint_times, reference.joint_times)
    np.testing.assert_array_equal(trial.imu_times, reference.imu_times)
