"""Every ``uvms`` command and option explains itself in ``--help`` (issue 18).

The test walks the whole parser, including the commands registered from other
modules (``check``, ``paper``, ``export-html``, ``actuation``, ``bench``), and fails on:

* a command without a one-line description or without an example in its epilog;
* an option without help text;
* an option with a default whose help does not show it (``%(default)s``);
* a number option whose help gives no unit in brackets (``[m]``, ``[-]`` dimensionless);
* an option with choices whose help (or metavar) hides them.
"""

from __future__ import annotations

import argparse
import re

import pytest

from uvms_pin.cli import build_parser, main

pytestmark = pytest.mark.cli


def _commands() -> dict[str, argparse.ArgumentParser]:
    parser = build_parser()
    sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    return dict(sub.choices)


COMMANDS = _commands()


def _options(p: argparse.ArgumentParser) -> list[argparse.Action]:
    return [a for a in p._actions if not isinstance(a, argparse._HelpAction)]


def _is_number(action: argparse.Action) -> bool:
    name = getattr(action.type, "__name__", "")
    return name.startswith(("float", "finite_float", "integer"))


def _shows_default(action: argparse.Action) -> bool:
    """Whether the option's default appears in its help (or needs not)."""
    default = action.default
    if default is None or default is False or default == [] or default is argparse.SUPPRESS:
        return True  # nothing to show (a flag off, an option not given)
    text = action.help or ""
    if isinstance(default, list):  # shown as "default: a b c" rather than "['a', 'b', 'c']"
        return "%(default)s" in text or f"default: {' '.join(map(str, default))}" in text
    return "%(default)s" in text


def test_the_parser_has_every_command():
    assert {"info", "urdf", "simulate", "paper", "check", "export-html", "actuation",
            "bench"} <= set(COMMANDS)


@pytest.mark.parametrize("name", sorted(COMMANDS))
def test_command_has_a_description_and_an_example(name):
    p = COMMANDS[name]
    assert p.description and p.description.strip(), f"uvms {name}: no description"
    assert p.epilog and re.search(rf"examples?:\s+uvms {re.escape(name)}\b", p.epilog), (
        f"uvms {name}: no 'example: uvms {name} ...' in the epilog")


@pytest.mark.parametrize("name", sorted(COMMANDS))
def test_every_option_has_help_with_default_unit_and_choices(name):
    problems = []
    for action in _options(COMMANDS[name]):
        label = f"uvms {name} {'/'.join(action.option_strings) or action.dest}"
        text = action.help or ""
        if not text.strip() or text is argparse.SUPPRESS:
            problems.append(f"{label}: no help")
            continue
        if not _shows_default(action):
            problems.append(f"{label}: default {action.default!r} not shown (%(default)s)")
        if _is_number(action) and not getattr(action.type, "__name__", "").startswith(
                "integer") and not re.search(r"\[[^\]]+\]", text):
            problems.append(f"{label}: number without a unit in brackets")
        if action.choices and action.metavar is not None:
            hidden = [c for c in action.choices if str(c) not in text]
            if hidden:
                problems.append(f"{label}: choices {hidden} hidden by the metavar")
    assert not problems, "\n".join(problems)


@pytest.mark.parametrize("name", sorted(COMMANDS))
def test_help_renders(name, capsys):
    assert main([name, "--help"]) == 0
    out = capsys.readouterr().out
    assert "%(" not in out and "example" in out.lower()


def test_urdf_preset_lists_the_presets(capsys):
    from uvms_pin.presets import PRESETS

    assert main(["urdf", "--help"]) == 0
    out = capsys.readouterr().out
    for preset in PRESETS:
        assert preset in out


def test_simulate_says_where_it_writes(capsys):
    assert main(["simulate", "--help"]) == 0
    assert "trajectory.npz" in " ".join(capsys.readouterr().out.split())
