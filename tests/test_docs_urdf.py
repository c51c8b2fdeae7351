"""The Python examples of docs/urdf.md run as written (from the repository root)."""

import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
BLOCKS = re.findall(r"```python\n(.*?)```", (ROOT / "docs" / "urdf.md").read_text(), re.S)


@pytest.mark.parametrize("index", range(len(BLOCKS)))
def test_docs_urdf_example_runs(index, capsys, monkeypatch):
    monkeypatch.chdir(ROOT)
    exec(compile(BLOCKS[index], f"docs/urdf.md block {index}", "exec"), {})
    assert capsys.readouterr().out


def test_docs_urdf_bash_example_runs(capsys, monkeypatch):
    from uvms_pin.cli import main

    monkeypatch.chdir(ROOT)
    (command,) = re.findall(r"```bash\n(.*?)```", (ROOT / "docs" / "urdf.md").read_text(), re.S)
    argv = command.split()
    assert argv[0] == "uvms"
    assert main(argv[1:]) == 0
    assert "(--fresh-water)" in capsys.readouterr().out
