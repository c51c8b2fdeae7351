"""The examples of docs/models.md and docs/replay.md run as written."""

import re
import shlex
from pathlib import Path

import numpy as np
import pytest

from uvms_pin.cli import main

pytestmark = pytest.mark.docs

ROOT = Path(__file__).resolve().parents[1]
EXAMPLE_MAP = ROOT / "tests" / "data" / "hinsdale" / "hinsdale-2023.toml"


def _blocks(name, lang):
    return re.findall(rf"```{lang}\n(.*?)```", (ROOT / "docs" / name).read_text(), re.S)


@pytest.mark.parametrize("name", ["models.md", "replay.md"])
def test_python_examples_run(name, monkeypatch, capsys):
    monkeypatch.chdir(ROOT)
    blocks = _blocks(name, "python")
    assert blocks
    for block in blocks:
        exec(compile(block, f"docs/{name}", "exec"), {})
    assert capsys.readouterr().out


def _replay_commands():
    """The `uvms replay` commands of docs/replay.md that the docs test runs."""
    commands = [shlex.split(block.replace("\\\n", " "), comments=True)
                for block in _blocks("replay.md", "bash")
                if "not run by the docs test" not in block]
    assert all(args[:2] == ["uvms", "replay"] for args in commands)
    return commands


@pytest.mark.slow
def test_replay_commands_on_the_vendored_subset_and_the_sample_run(monkeypatch, tmp_path):
    monkeypatch.chdir(ROOT)
    commands = _replay_commands()
    assert any("--sample" in args for args in commands)
    assert any("--map" in args for args in commands)
    for args in commands:
        out = args.index("--out") + 1
        args[out] = str(tmp_path / args[out])
        assert main([*args[1:], "--quiet", "--workers", "1"]) == 0
        assert Path(args[out], "summary.json").is_file()


@pytest.mark.slow
def test_the_map_example_is_the_file_the_docs_run_and_reads_as_the_builtin_format():
    """The TOML block of docs/replay.md is tests/data/hinsdale/hinsdale-2023.toml, which
    the page's --map command replays; it reads the trial exactly as the built-in format."""
    from uvms_pin.data import HINSDALE_2023, get_mapping, read_trial

    (shown,) = _blocks("replay.md", "toml")
    assert shown == EXAMPLE_MAP.read_text()
    map_command = next(a for a in _replay_commands() if "--map" in a)
    assert map_command[map_command.index("--map") + 1] == "tests/data/hinsdale/hinsdale-2023.toml"
    mapping = get_mapping(str(EXAMPLE_MAP))
    for key in ("joints", "imu", "mocap"):
        assert getattr(mapping, key) == getattr(HINSDALE_2023, key)
    assert mapping.metadata == HINSDALE_2023.metadata
    from uvms_pin.presets.bluerov2_alpha5 import HINSDALE_JOINT_MAP

    assert mapping.joint_map == HINSDALE_JOINT_MAP
    a = read_trial(EXAMPLE_MAP.parent / "traj_alt_002-0", mapping)
    b = read_trial(EXAMPLE_MAP.parent / "traj_alt_002-0")
    np.testing.assert_array_equal(a.imu_quat_xyzw, b.imu_quat_xyzw)
    np.testing.assert_array_equal(a.mocap_times, b.mocap_times)
    assert a.motion_start == b.motion_start


def test_every_mapping_key_is_in_the_docs_table(tmp_path):
    """The keys the mapping reader knows (as its errors list them) are the table's rows."""
    import ast

    from uvms_pin.data import TrialDataError, get_mapping

    stream = 'suffix = "a"\ntime = "t"\n'
    joints = f'[joints]\n{stream}columns = ["j"]\n'
    imu = f'[imu]\n{stream}quaternion = ["a", "b", "c", "d"]\n'
    known = set()
    for text in (f"bogus = 1\n{joints}{imu}", f"{joints}bogus = 1\n{imu}",
                 f"{joints}{imu}bogus = 1\n"):
        path = tmp_path / "m.toml"
        path.write_text(text)
        with pytest.raises(TrialDataError, match="unknown key 'bogus'") as info:
            get_mapping(str(path))
        known |= set(ast.literal_eval(str(info.value).rsplit("(known: ", 1)[1][:-1]))
    known -= {"joints", "imu", "mocap"}  # the sections
    table = re.findall(r"^\| `(\w+)` \|", (ROOT / "docs" / "replay.md").read_text(), re.M)
    assert known == set(table)
