"""The examples of docs/models.md and docs/replay.md run as written."""

import re
import shlex
from pathlib import Path

import pytest

from uvms_pin.cli import main

ROOT = Path(__file__).resolve().parents[1]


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


def test_replay_command_on_the_vendored_subset_runs(monkeypatch, tmp_path):
    monkeypatch.chdir(ROOT)
    (command, _full_set) = _blocks("replay.md", "bash")
    args = shlex.split(command.replace("\\\n", " "))
    assert args[:2] == ["uvms", "replay"]
    out = args.index("--out") + 1
    args[out] = str(tmp_path / args[out])
    assert main([*args[1:], "--quiet", "--workers", "1"]) == 0
    assert (tmp_path / "replay_results" / "summary.json").is_file()
