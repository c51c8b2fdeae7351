"""The README's two commands are what CI runs, and its example works."""

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def readme_blocks(lang):
    return re.findall(rf"```{lang}\n(.*?)```", (ROOT / "README.md").read_text(), re.S)


def test_ci_runs_the_readme_commands():
    # the lines carry a trailing "# not run by the docs test: ..." (tests/test_docs_blocks.py)
    install, tests = (re.sub(r"\s+#.*$", "", b.strip()) for b in readme_blocks("bash")[:2])
    ci = (ROOT / ".ci" / "run").read_text()
    assert install in ci
    assert tests in ci


def test_readme_example_runs(capsys):
    (example,) = readme_blocks("python")
    exec(compile(example, "README.md", "exec"), {})
    assert capsys.readouterr().out
