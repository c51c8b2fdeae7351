"""Fuzz the ``uvms`` command line: every subcommand, every option (issue 12).

The subcommands and their options are read from the argparse parser itself, so a
new option is fuzzed without touching this file. Each example runs
``uvms_pin.cli.main(argv)`` in-process with random values (numbers including nan,
inf, negative and huge ones, empty strings, garbage, paths to files, folders,
nonexistent places, symbolic links, valid inputs) and asserts: no traceback, exit
status 0 or 2 (``check``: 1 too, a difference above the tolerance), and a failure
is one line ``uvms <command>: error: ...``.

Work is bounded through the arguments (a tiny ``--duration`` and ``--states 1``
appended last: argparse still checks the fuzzed value first); only ``paper``, ``bench``
and ``plan``, which run for minutes whatever their arguments, have their work replaced
after parsing by a stub that records the checked arguments (``plan``'s stub still builds
its configuration, whose checks refuse options that do not fit together; its run is
tested end to end by tests/studies/test_plan.py).
"""

from __future__ import annotations

import argparse
import shutil
import warnings
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from uvms_pin import cli

pytestmark = pytest.mark.cli

DATA = Path(__file__).resolve().parents[1] / "data"

NUMBERS = ("0", "1", "2", "-1", "-3", "0.5", "2.5", "1e308", "-1e308", "1e-300", "nan",
           "inf", "-inf", "1_0", " 1 ", "0x10")
GARBAGE = ("", " ", "garbage", "--", "-", "%s%n", "\u0661", "a" * 300)
PATH_KINDS = ("file", "folder", "missing", "below_file", "link_to_file", "dangling",
              "proc", "urdf", "trajectory", "new_file", "new_folder")
BOUNDS = {"simulate": ["--duration", "0.04", "--quiet"], "check": ["--states", "1"]}
"""Appended after the fuzzed options (the last value wins; the fuzzed one is checked)."""
ALLOWED_EXIT = {"check": (0, 1, 2)}
"""``uvms check`` exits 1 when a difference exceeds the tolerance (``--tolerance 0``);
every command may exit ``EXIT_ERROR`` (a project error while it ran, one line) or 2."""


def _commands() -> dict[str, list[argparse.Action]]:
    parser = cli.build_parser()
    (sub,) = [a for a in parser._actions if isinstance(a, argparse._SubParsersAction)]
    return {name: [a for a in p._actions if not isinstance(a, argparse._HelpAction)]
            for name, p in sub.choices.items()}


COMMANDS = _commands()


@pytest.fixture(scope="module")
def places(tmp_path_factory: pytest.TempPathFactory) -> dict[str, str]:
    """Paths of every kind; outputs of earlier examples land here too."""
    root = tmp_path_factory.mktemp("fuzz")
    (root / "file.txt").write_text("not a model\n")
    (root / "folder").mkdir()
    (root / "link").symlink_to(root / "file.txt")
    (root / "dangling").symlink_to(root / "nowhere")
    urdf = root / "arm6.urdf"  # a copy: `uvms urdf -o @urdf` may overwrite it
    shutil.copyfile(DATA / "arm6.urdf", urdf)
    trajectory = root / "run.npz"
    assert cli.main(["simulate", "--duration", "0.1", "--move-time", "0.05", "--motion-start",
                     "0", "-o", str(trajectory), "--quiet"]) == 0
    return {
        "file": str(root / "file.txt"),
        "folder": str(root / "folder"),
        "missing": str(root / "missing" / "x.npz"),
        "below_file": str(root / "file.txt" / "sub"),
        "link_to_file": str(root / "link"),
        "dangling": str(root / "dangling"),
        "proc": "/proc/uvms-fuzz/out",
        "urdf": str(urdf),
        "trajectory": str(trajectory),
        "new_file": str(root / "out" / "new.html"),
        "new_folder": str(root / "results"),
    }


def _plausible(action: argparse.Action) -> list[str]:
    """Values that may well be valid: the default, the right kind of path, the choices."""
    values: list[str] = []
    default = action.default
    for item in default if isinstance(default, list) else [default]:
        if isinstance(item, (str, int, float, Path)) and not isinstance(item, bool):
            values.append(str(item))
    dest = action.dest.lower()
    for word, place in (("urdf", "@urdf"), ("trajectory", "@trajectory"),
                        ("html", "@new_file"), ("out", "@new_folder")):
        if word in dest:
            values.append(place)
    if action.choices:
        values += [str(c) for c in action.choices]
    return values


def _value(action: argparse.Action) -> st.SearchStrategy[str]:
    hostile = st.one_of(st.sampled_from(NUMBERS), st.sampled_from(GARBAGE),
                        st.sampled_from(PATH_KINDS).map(lambda k: f"@{k}"))
    plausible = _plausible(action)
    if not plausible:
        return hostile
    # about half of the values plausible, so that valid runs (exit 0) happen too
    return st.one_of(hostile, st.sampled_from(plausible))


def _nargs(action: argparse.Action) -> st.SearchStrategy[int]:
    if isinstance(action.nargs, int):
        return st.sampled_from([action.nargs, action.nargs, max(0, action.nargs - 1)])
    if action.nargs == "?":
        return st.integers(0, 1)
    if action.nargs in ("+", "*"):
        return st.integers(0 if action.nargs == "*" else 1, 3)
    return st.just(1)


@st.composite
def invocations(draw: st.DrawFn, command: str) -> list[str]:
    """One argv of ``command``: a random subset of its options with random values."""
    argv = [command]
    options = [a for a in COMMANDS[command] if a.option_strings]
    rarely = max(3, len(options) // 3)  # about three options per run
    for action in COMMANDS[command]:
        if not action.option_strings:  # positional: usually given
            if action.nargs == "?" and not draw(st.booleans()):
                continue
            argv += [draw(_value(action))]
            continue
        if draw(st.integers(0, rarely - 1)) != 0:
            continue
        argv.append(draw(st.sampled_from(action.option_strings)))
        if action.nargs == 0:
            continue
        argv += [draw(_value(action)) for _ in range(draw(_nargs(action)))]
    return argv


@pytest.fixture
def stubbed(monkeypatch: pytest.MonkeyPatch, tmp_path: Path) -> dict[str, list]:
    """Replace the minutes-long work of ``paper``, ``bench`` and ``plan`` after parsing."""
    import uvms_pin.cli.bench as bench
    import uvms_pin.cli.paper as paper
    import uvms_pin.cli.plan as plan

    calls: dict[str, list] = {"paper": [], "bench": [], "plan": []}
    monkeypatch.setattr(paper, "run_from_args", lambda args: calls["paper"].append(args) or 0)
    monkeypatch.setattr(bench, "run_from_args", lambda args: calls["bench"].append(args) or 0)
    monkeypatch.setattr(plan, "run_from_args",
                        lambda args: calls["plan"].append(plan.config_from_args(args)) or 0)
    monkeypatch.chdir(tmp_path)  # default outputs (trajectory.npz, uvms-results/) go here
    return calls


@pytest.mark.slow
@pytest.mark.parametrize("command", sorted(COMMANDS))
def test_every_option_of_every_command(command, places, stubbed, capsys):
    before = {p: p.read_bytes() for p in DATA.rglob('*') if p.is_file()}
    @settings(max_examples=40, deadline=None, derandomize=True, database=None,
              suppress_health_check=list(HealthCheck))
    @given(invocations(command))
    def run(argv: list[str]) -> None:
        argv = [places[a[1:]] if a.startswith("@") else a for a in argv]
        argv += BOUNDS.get(command, [])
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # numpy overflow warnings are not tracebacks
            code = cli.main(argv)
        captured = capsys.readouterr()
        assert "Traceback" not in captured.err, (argv, captured.err)
        assert code in ALLOWED_EXIT.get(command, (0, cli.EXIT_ERROR, 2)), (argv, code,
                                                                            captured.err)
        check_failed = command == "check" and code == 1 and not captured.err.strip()
        if code in (cli.EXIT_ERROR, 2) and not check_failed:
            lines = captured.err.strip().splitlines()
            assert len(lines) == 1 and lines[0].startswith(f"uvms {command}: error: "), (
                argv, captured.err)

    run()
    after = {p: p.read_bytes() for p in DATA.rglob("*") if p.is_file()}
    assert after == before  # nothing outside tmp


def test_the_walk_finds_every_option():
    """The parser walk sees the options (a new option is fuzzed automatically)."""
    assert {"info", "urdf", "simulate", "paper", "check", "export-html", "actuation",
            "bench"} <= set(COMMANDS)
    options = {s for a in COMMANDS["simulate"] for s in a.option_strings}
    assert {"--duration", "--output-dt", "--thrust", "--html", "-o"} <= options
    paper = {s for a in COMMANDS["paper"] for s in a.option_strings}
    assert {"--out", "--workers", "--dask", "--vehicle-cd"} <= paper
