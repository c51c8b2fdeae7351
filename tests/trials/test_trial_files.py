"""A trial's files: read from its folder only; messages for what is missing; map files."""

import shutil
from pathlib import Path

import pytest

from uvms_pin.data import StreamMapping, TrialDataError, get_mapping, read_trial
from uvms_pin.data.mapping import MAX_MAPPING_BYTES, substitute_placeholders

HINSDALE = Path(__file__).resolve().parents[1] / "data" / "hinsdale"
NAME = "traj_alt_002-0"
STREAMS = ("_joint_states.csv", "_imu.csv", "_mocap.csv")


def _copy(folder, name=NAME, streams=STREAMS):
    folder.mkdir(parents=True, exist_ok=True)
    for suffix in streams:
        shutil.copy(HINSDALE / f"{name}{suffix}", folder / f"{name}{suffix}")
    return folder / name


def test_a_missing_folder_is_named(tmp_path):
    with pytest.raises(TrialDataError, match=r"trial '.*/nowhere/traj_x': the folder "
                                             r"'.*/nowhere' does not exist"):
        read_trial(tmp_path / "nowhere" / "traj_x")


def test_a_wrong_prefix_lists_the_trials_of_the_folder(tmp_path):
    _copy(tmp_path)
    _copy(tmp_path, "traj_alt_009-0", STREAMS[:2])
    with pytest.raises(TrialDataError) as info:
        read_trial(tmp_path / "traj_alt_02-0")
    assert str(info.value) == (
        f"no trial 'traj_alt_02-0' in the folder '{tmp_path}' (no file "
        "'traj_alt_02-0_joint_states.csv'); the trials there (files '*_joint_states.csv'): "
        "traj_alt_002-0, traj_alt_009-0; closest: traj_alt_002-0, traj_alt_009-0")


def test_a_folder_without_trials_says_so(tmp_path):
    (tmp_path / "notes.txt").write_text("x")
    with pytest.raises(TrialDataError, match=r"no trial 'run1' in the folder '.*': no file "
                                             r"'run1_joint_states.csv', and no "
                                             r"'\*_joint_states.csv' file there"):
        read_trial(tmp_path / "run1")


def test_a_missing_file_is_named_with_the_files_of_the_trial(tmp_path):
    prefix = _copy(tmp_path, streams=("_joint_states.csv", "_mocap.csv"))
    with pytest.raises(TrialDataError) as info:
        read_trial(prefix)
    assert str(info.value) == (
        f"trial '{NAME}': no IMU file '{NAME}_imu.csv' in the folder '{tmp_path}'; the files "
        f"there that start with '{NAME}': {NAME}_joint_states.csv, {NAME}_mocap.csv")


def test_a_missing_column_lists_the_columns_escaped(tmp_path):
    prefix = _copy(tmp_path)
    path = tmp_path / f"{NAME}_imu.csv"
    path.write_text(path.read_text().replace("w_ori", "w_\x1b[2J\x1b]8;;http://x\x07ori", 1))
    with pytest.raises(TrialDataError) as info:
        read_trial(prefix)
    message = str(info.value)
    assert message.startswith(f"{path}: column 'w_ori' is missing (the columns: 'time_secs', "
                              "'x_ori', 'y_ori', 'z_ori', 'w_\\x1b[2J\\x1b]8;;http://x\\x07ori'")
    assert message.isprintable()


@pytest.mark.parametrize("link", ["_imu.csv", "_mocap.csv", "metadata"])
def test_a_symbolic_link_out_of_the_trial_folder_is_refused(tmp_path, link):
    prefix = _copy(tmp_path / "trial")
    outside = tmp_path / "elsewhere"
    outside.mkdir()
    if link == "metadata":
        name = "metadata__alt_002-0.yml"
        shutil.copy(HINSDALE / name, outside / "secret.yml")
    else:
        name = f"{NAME}{link}"
        (tmp_path / "trial" / name).rename(outside / "secret.yml")
    (tmp_path / "trial" / name).symlink_to(outside / "secret.yml")
    with pytest.raises(TrialDataError, match=rf"'.*/trial/{name}' leads outside the trial's "
                                             r"folder '.*/trial' \(a symbolic link\); refused") \
            as info:
        read_trial(prefix)
    assert "secret" not in str(info.value) and "elsewhere" not in str(info.value)


def test_a_symbolic_link_inside_the_trial_folder_is_read(tmp_path):
    prefix = _copy(tmp_path)
    (tmp_path / f"{NAME}_imu.csv").rename(tmp_path / "imu-data.csv")
    (tmp_path / f"{NAME}_imu.csv").symlink_to(tmp_path / "imu-data.csv")
    assert read_trial(prefix).imu_times.size == 401


def _map(tmp_path, text):
    path = tmp_path / "m.toml"
    path.write_text(text)
    return path


JOINTS = '[joints]\nsuffix = "_joint_states.csv"\ntime = "time_secs"\ncolumns = ["axis_b_pos"]\n'
IMU = ('[imu]\nsuffix = "_imu.csv"\ntime = "time_secs"\n'
       'quaternion = ["x_ori", "y_ori", "z_ori", "w_ori"]\n')


@pytest.mark.parametrize("suffix", ["/../x.csv", "_imu/x.csv", "\\\\..\\\\x.csv", "..",
                                    "_imu\\u001b.csv", ""])
def test_a_suffix_must_be_a_plain_file_name_part(tmp_path, suffix):
    """The audit's case: a suffix with a slash ended in a ValueError (an internal error)."""
    path = _map(tmp_path, JOINTS + IMU.replace('"_imu.csv"', f'"{suffix}"'))
    with pytest.raises(TrialDataError, match=r"m.toml \[imu\] suffix = .*: must be a plain "
                                             r"file-name part") as info:
        get_mapping(str(path))
    assert str(info.value).isprintable()
    with pytest.raises(TrialDataError, match="suffix = .*: must be a plain file-name part"):
        StreamMapping(suffix.replace("\\\\", "\\"), "t")


def test_a_deeply_nested_map_file_is_a_project_error(tmp_path):
    """The audit's case: a RecursionError (an internal error)."""
    path = _map(tmp_path, "a = " + "[" * 5000 + "]" * 5000 + "\n" + JOINTS + IMU)
    with pytest.raises(TrialDataError, match="not a readable TOML file: arrays or tables "
                                             "nested too deeply"):
        get_mapping(str(path))


def test_a_huge_map_file_is_refused(tmp_path):
    path = _map(tmp_path, JOINTS + IMU + "# " + "x" * MAX_MAPPING_BYTES + "\n")
    with pytest.raises(TrialDataError, match=f"larger than {MAX_MAPPING_BYTES} bytes"):
        get_mapping(str(path))


def test_a_key_of_another_section_is_not_ignored(tmp_path):
    path = _map(tmp_path, JOINTS + IMU + 'unit = "deg"\n')
    with pytest.raises(TrialDataError, match=r"\[imu\]: unknown key 'unit'"):
        get_mapping(str(path))


@pytest.mark.parametrize("pattern, message", [
    ("{trial}.yml", r"unknown placeholder '\{trial\}' \(the placeholders are \{name\}, "
                    r"\{code\}, \{prefix\}, replaced literally\)"),  # was "case failed: 'trial'"
    ("{name.__class__}.yml", r"unknown placeholder '\{name.__class__\}'"),
    ("{0}.yml", r"unknown placeholder '\{0\}'"),
    ("{{name}}.yml", "a brace that is not part of a placeholder"),
    ("meta_{code.yml", "a brace that is not part of a placeholder"),
    ("../../etc/{name}", "must be a plain file-name part"),
    ("/etc/passwd", "must be a plain file-name part"),
])
def test_a_metadata_pattern_has_explicit_placeholders_and_stays_in_the_folder(
        tmp_path, pattern, message):
    path = _map(tmp_path, f'metadata = "{pattern}"\n' + JOINTS + IMU)
    with pytest.raises(TrialDataError, match=rf"m.toml: metadata = .*: {message}"):
        get_mapping(str(path))


def test_placeholders_are_replaced_literally_in_one_pass():
    assert substitute_placeholders("metadata_{code}.yml", "traj_alt_002-0") == \
        "metadata__alt_002-0.yml"
    assert substitute_placeholders("{name}-{prefix}.yml", "x{code}") == "x{code}-x{code}.yml"


def test_a_map_with_a_metadata_pattern_reads_the_start_time(tmp_path):
    prefix = _copy(tmp_path)
    (tmp_path / f"{NAME}.meta").write_text("start_time: 2.75\n")
    mapping = get_mapping(str(_map(tmp_path, 'metadata = "{name}.meta"\n' + JOINTS + IMU)))
    trial = read_trial(prefix, mapping)
    assert trial.motion_start == pytest.approx(2.75 - 0.011913537979125977)
