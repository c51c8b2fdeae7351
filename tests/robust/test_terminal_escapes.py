"""What a file holds reaches the terminal escaped: errors, warnings and info's tables."""

import pytest

from uvms_pin.cli import EXIT_ERROR, EXIT_USAGE, main

from helpers import box, link, robot

RLO = "\u202e"  # RIGHT-TO-LEFT OVERRIDE: turns the rest of the line around
ESC = "\x1b"


@pytest.mark.cli
def test_an_escape_sequence_in_a_file_name_is_shown_escaped(tmp_path, capsys):
    path = tmp_path / f"we{ESC}[2Jird.urdf"
    path.write_text("not xml")
    assert main(["info", str(path)]) == EXIT_ERROR
    err = capsys.readouterr().err
    assert ESC not in err and "we\\x1b[2Jird.urdf" in err and len(err.splitlines()) == 1


@pytest.mark.cli
def test_an_escape_sequence_in_an_argument_is_shown_escaped(capsys):
    assert main(["info", "--rho", f"1{ESC}[2J"]) == EXIT_USAGE
    err = capsys.readouterr().err
    assert ESC not in err and "\\x1b[2J" in err


@pytest.mark.cli
def test_a_bidirectional_override_in_a_link_name_is_shown_escaped(write_urdf, capsys):
    path = write_urdf(robot(link(f"ba{RLO}se", box(), mass=10.0), name=f"r{RLO}obot"))
    assert main(["info", str(path)]) == 0
    out = capsys.readouterr().out
    assert RLO not in out
    assert "ba\\u202ese" in out and "r\\u202eobot" in out
