"""Every Python and shell block of README.md and docs/*.md runs as written.

One mechanism for every page (a new page is collected automatically):

* the blocks of a page run in document order, in one fresh temporary folder, the Python
  blocks in one namespace, so a block may use what an earlier block of the page made;
* a ``bash`` (or ``sh``/``shell``/``console``) block runs its ``uvms ...`` command lines
  through the console script's entry point and its ``python -m ...`` lines in a fresh
  interpreter; each must exit with status 0;
* a line (shell) or a block (Python) is skipped only when it carries the visible comment
  ``# not run by the docs test: <reason>`` with a reason;
* a fence without a language fails: say what it is (``text``, ``xml``, ...) so no shell
  command hides in an unlabeled block;
* files and folders of the repository's ``tests/data`` that a page's blocks name are copied into the
  temporary folder under the same path (the pages say these examples run from a checkout);
* a block that prints shows what it prints: the next block is a ``text output`` block
  (the fence ```` ```text output ````), compared with what the block printed: the words
  exactly (whitespace aside), each number to half a unit of its last shown digit plus a
  round-off of 1e-9 relative ("1.83826" means 1.838255-1.838265). A block whose output
  cannot be shown (timings) says so with the comment ``# output not shown: <reason>``.
"""

from __future__ import annotations

import contextlib
import io
import re
import shlex
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

pytestmark = pytest.mark.docs

ROOT = Path(__file__).resolve().parents[1]
PAGES = sorted([ROOT / "README.md", *(ROOT / "docs").glob("*.md")])
FENCE = re.compile(r"^```([^\n`]*)\n(.*?)^```[ \t]*$", re.S | re.M)
PYTHON = {"python", "py"}
SHELL = {"bash", "sh", "shell", "console"}
NOT_RUN = re.compile(r"#\s*not run by the docs test:\s*(\S.*)$", re.I | re.M)
DATA_FILE = re.compile(r"tests/data/[\w.\-/]*[\w]")
OUTPUT = "text output"
OUTPUT_NOT_SHOWN = re.compile(r"#.*output not shown:\s*(\S.*)$", re.I | re.M)
NUMBER = re.compile(r"(?<![\w.])[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?(?![\w.])")


def page_blocks(page: Path) -> list[tuple[str, str, int]]:
    """The fenced blocks of a page: (language, text, line number of the fence)."""
    text = page.read_text(encoding="utf-8")
    return [(match.group(1).strip().lower(), match.group(2),
             text.count("\n", 0, match.start()) + 1)
            for match in FENCE.finditer(text)]


def shell_commands(block: str) -> list[tuple[list[str], str]]:
    """The command lines of a shell block (continuations joined): (argv, raw line)."""
    commands = []
    for line in block.replace("\\\n", " ").splitlines():
        if not line.strip() or line.lstrip().startswith("#"):
            continue
        commands.append((shlex.split(line, comments=True), line))
    return commands


def run_shell_block(block: str, where: str) -> None:
    """Run the ``uvms`` command lines of a shell block; anything else must be marked."""
    from uvms_pin.cli import main

    for argv, line in shell_commands(block):
        if NOT_RUN.search(line):
            continue
        if argv[:2] == ["python", "-m"]:  # a module of this project, in a fresh interpreter
            done = subprocess.run([sys.executable, *argv[1:]], check=False, text=True,
                                  stdout=subprocess.PIPE)
            sys.stdout.write(done.stdout)
            assert done.returncode == 0, (
                f"{where}: `{line.strip()}` exited with status {done.returncode}")
            continue
        assert argv and argv[0] == "uvms", (
            f"{where}: `{line.strip()}` is not a `uvms` or `python -m` command: run it or "
            "mark it `# not run by the docs test: <reason>`")
        status = main(argv[1:])
        assert status == 0, f"{where}: `{line.strip()}` exited with status {status}"


def half_unit(number: str) -> float:
    """Half a unit of the last digit of a shown number ("6.0" -> 0.05, "1e-3" -> 0.0005)."""
    mantissa, _, exponent = number.lower().partition("e")
    decimals = len(mantissa.partition(".")[2])
    return 0.5 * 10.0 ** (int(exponent or 0) - decimals)


def compare_output(shown: str, printed: str, where: str) -> None:
    """The printed text is the shown one: the same words, numbers to their shown digits."""
    def words(text: str) -> str:
        return " ".join(NUMBER.sub("#", text).split())

    assert words(printed) == words(shown), (
        f"{where}: the block prints\n{printed}\nbut the page shows\n{shown}")
    for a, b in zip(NUMBER.findall(shown), NUMBER.findall(printed)):
        tolerance = half_unit(a.lstrip("+-")) + 1e-9 * abs(float(b))
        assert abs(float(a) - float(b)) <= tolerance, (
            f"{where}: the page shows {a}, the block prints {b}")


def check_output(blocks: list[tuple[str, str, int]], k: int, printed: str, where: str) -> None:
    """Block k printed ``printed``: the next block must show it (or the block says why not)."""
    following = blocks[k + 1] if k + 1 < len(blocks) else None
    if following is not None and following[0] == OUTPUT:
        compare_output(following[1], printed, f"{where} (output block at line {following[2]})")
        return
    if printed.strip() and not OUTPUT_NOT_SHOWN.search(blocks[k][1]):
        raise AssertionError(
            f"{where}: the block prints {len(printed.splitlines())} lines that the page does "
            f"not show: add a ```{OUTPUT} block after it with\n{printed}")


def run_page(page: Path, folder: Path, root: Path = ROOT) -> dict:
    """Run every block of a page in ``folder``; returns the Python blocks' namespace."""
    name = page.relative_to(root).as_posix()
    blocks = page_blocks(page)
    for language, block, line in blocks:
        assert language, (f"{name}:{line}: a fence without a language; label it "
                          "(python, bash, text, xml, ...)")
    for path in sorted({m for _, b, _ in blocks for m in DATA_FILE.findall(b)}):
        if (root / path).is_file():
            (folder / path).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy(root / path, folder / path)
        elif (root / path).is_dir() and not (folder / path).exists():  # e.g. a data folder
            shutil.copytree(root / path, folder / path)
    namespace: dict = {"__name__": "__docs__"}
    for k, (language, block, line) in enumerate(blocks):
        where = f"{name}:{line}"
        if language not in PYTHON | SHELL:
            continue
        if language in PYTHON and NOT_RUN.search(block.split("\n", 1)[0]):
            continue
        printed = io.StringIO()
        with contextlib.redirect_stdout(printed):
            if language in PYTHON:
                exec(compile(block, where, "exec"), namespace)
            else:
                run_shell_block(block, where)
        check_output(blocks, k, printed.getvalue(), where)
    return namespace


def test_pages_are_collected():
    names = {page.relative_to(ROOT).as_posix() for page in PAGES}
    assert {"README.md", "docs/kane.md", "docs/actuation.md", "docs/urdf.md"} <= names


@pytest.mark.slow
@pytest.mark.parametrize("page", PAGES, ids=lambda p: p.relative_to(ROOT).as_posix())
def test_page_blocks_run(page, tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    run_page(page, tmp_path)
    capsys.readouterr()


def test_not_run_needs_a_reason_and_skips_only_that_line(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    block = "uvms no-such-command  # not run by the docs test: it does not exist\n"
    run_shell_block(block, "example")  # skipped, no error
    with pytest.raises(AssertionError, match="exited with status 2"):
        run_shell_block(block + "uvms no-such-command\n", "example")
    with pytest.raises(AssertionError, match="is not a `uvms` or `python -m` command"):
        run_shell_block("ls -l  # not run by the docs test:\n", "example")


def test_an_unlabeled_fence_fails(tmp_path):
    page = tmp_path / "page.md"
    page.write_text("text\n\n```\nuvms info\n```\n", encoding="utf-8")
    with pytest.raises(AssertionError, match="without a language"):
        run_page(page, tmp_path, root=tmp_path)


def test_a_failing_python_block_fails(tmp_path):
    page = tmp_path / "page.md"
    page.write_text("```python\nx = 1\n```\n\n```python\nprint(x + y)\n```\n",
                    encoding="utf-8")
    with pytest.raises(NameError, match="'y'"):
        run_page(page, tmp_path, root=tmp_path)


def test_a_block_that_prints_must_show_its_output(tmp_path):
    page = tmp_path / "page.md"
    page.write_text("```python\nprint(1.5)\n```\n", encoding="utf-8")
    with pytest.raises(AssertionError, match="prints 1 lines that the page does not show"):
        run_page(page, tmp_path, root=tmp_path)
    page.write_text("```python\nprint(1.5)  # output not shown: a timing\n```\n",
                    encoding="utf-8")
    run_page(page, tmp_path, root=tmp_path)


def test_the_output_block_is_compared_words_exactly_numbers_to_their_digits(tmp_path):
    page = tmp_path / "page.md"
    code = "```python\nprint('mass', 2 / 3, 'kg')\n```\n\n"
    for shown in ("mass 0.6667 kg", "mass 0.667 kg", "mass  0.66666666666667  kg"):
        page.write_text(code + f"```text output\n{shown}\n```\n", encoding="utf-8")
        run_page(page, tmp_path, root=tmp_path)
    for shown, message in (("mass 0.6666 kg", "shows 0.6666"), ("mass 0.67 g", "prints"),
                           ("mass 0.6667", "prints")):
        page.write_text(code + f"```text output\n{shown}\n```\n", encoding="utf-8")
        with pytest.raises(AssertionError, match=message):
            run_page(page, tmp_path, root=tmp_path)


def test_half_unit_of_the_last_shown_digit():
    assert half_unit("1.83826") == pytest.approx(5e-6)
    assert half_unit("1758") == pytest.approx(0.5)
    assert half_unit("1.7656e+03") == pytest.approx(0.05)
    assert half_unit("13.120000000000001") == pytest.approx(5e-16)
