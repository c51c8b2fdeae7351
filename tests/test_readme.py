"""The README's two commands are what CI runs, and its example prints what it shows."""

import re
from pathlib import Path

import pytest

pytestmark = pytest.mark.docs

ROOT = Path(__file__).resolve().parents[1]


def readme_blocks(lang):
    return re.findall(rf"```{lang}\n(.*?)```", (ROOT / "README.md").read_text(), re.S)


def test_ci_runs_the_readme_commands():
    # the lines carry a trailing "# not run by the docs test: ..." (tests/test_docs_blocks.py)
    install, tests = (re.sub(r"\s+#.*$", "", b.strip()) for b in readme_blocks("bash")[:2])
    ci = (ROOT / ".ci" / "run").read_text()
    assert install in ci
    assert tests in ci


def test_readme_example_prints_what_the_readme_shows(capsys):
    """The example's output block is what it prints (numbers to their shown digits)."""
    from test_docs_blocks import OUTPUT, compare_output, page_blocks

    blocks = page_blocks(ROOT / "README.md")
    (k,) = [i for i, (language, _, _) in enumerate(blocks) if language == "python"]
    language, shown, _ = blocks[k + 1]
    assert language == OUTPUT
    exec(compile(blocks[k][1], "README.md", "exec"), {})
    printed = capsys.readouterr().out
    compare_output(shown, printed, "README.md")
    assert "1.7656e+03" in shown  # the buoyancy on the heave axis [N], as the page shows it
