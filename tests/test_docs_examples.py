"""The Python examples of the interop docs run as written (docs/conventions.md)."""

import re
from pathlib import Path

import pytest

DOCS = Path(__file__).resolve().parents[1] / "docs"


def python_blocks(name):
    return re.findall(r"```python\n(.*?)```", (DOCS / name).read_text(), re.S)


@pytest.mark.parametrize("name", ["conventions.md"])
def test_python_examples_run(name, capsys):
    blocks = python_blocks(name)
    assert blocks
    for block in blocks:
        exec(compile(block, name, "exec"), {})
    assert capsys.readouterr().out


def test_urdf_damping_and_lumped_example_loads():
    from uvms_pin import UVMS

    (example,) = [b for b in re.findall(r"```xml\n(.*?)```", (DOCS / "urdf.md").read_text(), re.S)
                  if b.startswith("<robot")]
    uvms = UVMS.from_urdf_text(example)
    row = uvms.bodies["vehicle"]
    assert row.mass == pytest.approx(12.6) and row.volume == pytest.approx(0.0119)
    assert row.hydro.has_damping_law and len(row.hydro.segments) == 0
