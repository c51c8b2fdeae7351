"""What two examples of docs/urdf.md give (tests/test_docs_blocks.py runs the blocks)."""

import re
from pathlib import Path

import pytest

pytestmark = pytest.mark.docs

DOCS = Path(__file__).resolve().parents[1] / "docs"


def test_urdf_damping_and_lumped_example_loads():
    from uvms_pin import UVMS

    (example,) = [b for b in re.findall(r"```xml\n(.*?)```", (DOCS / "urdf.md").read_text(), re.S)
                  if b.startswith("<robot")]
    uvms = UVMS.from_urdf_text(example)
    row = uvms.bodies["vehicle"]
    assert row.mass == pytest.approx(12.6) and row.volume == pytest.approx(0.0119)
    assert row.hydro.has_damping_law and len(row.hydro.segments) == 0


def test_urdf_fluid_example_says_where_the_density_came_from(capsys, monkeypatch):
    from uvms_pin.cli import main

    monkeypatch.chdir(DOCS.parent)
    (command,) = re.findall(r"```bash\n(.*?)```", (DOCS / "urdf.md").read_text(), re.S)
    argv = command.split()
    assert argv[:2] == ["uvms", "info"]
    assert main(argv[1:]) == 0
    assert ("(--fresh-water, overriding the file's 1000 kg/m^3 (gz block "
            "<uniform_fluid_density>))") in capsys.readouterr().out
