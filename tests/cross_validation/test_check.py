"""``uvms check``: run_check and the check subcommand (uvms_pin.kane.check)."""

import argparse

import numpy as np
import pytest

import uvms_pin.kane.system as kane_system
from uvms_pin import UVMSError
from uvms_pin.cli.check import add_command as add_check_command
from uvms_pin.dynamics.options import TERMS
from uvms_pin.kane.check import CheckError, run_check
from uvms_pin.kane.generalized import GeneralizedForce

import models
from conftest import TEST_URDFS


def parser():
    p = argparse.ArgumentParser(prog="uvms")
    add_check_command(p.add_subparsers(dest="command", required=True))
    return p


def run_cli(argv):
    args = parser().parse_args(argv)
    return args.handler(args)


@pytest.mark.slow
def test_check_passes_on_a_test_urdf():
    report = run_check(TEST_URDFS["shapes"], n_states=4, seed=3)
    assert report.passed
    assert report.worst.worst <= 1e-9
    labels = {(row.terms, row.quantity) for row in report.rows}
    for terms in ("all", *TERMS):
        for quantity in ("mass_matrix", "nonlinear_effects", "forward_dynamics"):
            assert (terms, quantity) in labels
        assert (terms, terms if terms != "all" else "total") in labels
    assert all(0 <= row.state < 4 for row in report.rows)
    assert all(row.worst > 0.0 for row in report.rows)  # round-off, but not nothing
    assert report.speed_names[:6] == ("u", "v", "w", "p", "q", "r")
    table = report.format_table()
    assert "PASS" in table and "FAIL" not in table and "shapes.urdf" in table


@pytest.mark.slow
@pytest.mark.cli
def test_check_command_exit_status(capsys):
    assert run_cli(["check", str(TEST_URDFS["arm6"]), "--states", "3", "--seed", "1"]) == 0
    out = capsys.readouterr().out
    assert "PASS" in out and "forward_dynamics" in out and "j6" in out
    assert run_cli(["check", str(TEST_URDFS["arm6"]), "--states", "3", "--tolerance", "0"]) == 1
    out = capsys.readouterr().out
    assert "FAIL" in out


@pytest.mark.slow
@pytest.mark.cli
def test_wrong_term_is_flagged(monkeypatch, capsys):
    original = kane_system.drag_force

    def wrong_drag(*args, **kwargs):
        force = original(*args, **kwargs)
        return GeneralizedForce(force.value * (1 + 1e-6), force.scale)

    monkeypatch.setattr(kane_system, "drag_force", wrong_drag)
    report = run_check(TEST_URDFS["branched"], n_states=3, seed=2)
    assert not report.passed
    failed = {(row.terms, row.quantity) for row in report.rows if row.worst > report.tolerance}
    assert ("drag", "drag") in failed and ("all", "drag") in failed
    assert not any(terms in ("added_mass", "buoyancy", "gravity") for terms, _ in failed)
    assert run_cli(["check", str(TEST_URDFS["branched"]), "--states", "2"]) == 1
    assert "FAIL" in capsys.readouterr().out


@pytest.mark.slow
def test_keep_claw_and_reproducibility():
    a = run_check(None, n_states=2, seed=7, keep_claw=True)
    b = run_check(None, n_states=2, seed=7, keep_claw=True)
    assert a.speed_names[-1] == "claw"
    for s, t in zip(a.states, b.states):
        np.testing.assert_array_equal(s.q, t.q)
        np.testing.assert_array_equal(s.current_W, t.current_W)
    assert [r.worst for r in a.rows] == [r.worst for r in b.rows]
    assert "claw" not in run_check(None, n_states=1).speed_names


@pytest.mark.slow
def test_states_cover_the_hard_cases():
    report = run_check(TEST_URDFS["branched"], n_states=9, seed=0)
    pitches = []
    for state in report.states:
        x, y, z, w = state.q[3:7]
        pitches.append(np.arcsin(np.clip(2 * (w * y - z * x), -1, 1)))
        assert np.linalg.norm(state.current_W) <= 2.0
    assert sum(abs(abs(p) - np.pi / 2) < 2e-3 for p in pitches) >= 3
    kane = models.kane("branched")
    joints = np.array([s.q[7:] for s in report.states])
    outside = (joints < kane.joint_lower_limits) | (joints > kane.joint_upper_limits)
    assert outside.any() and (~outside).any()
    assert np.abs(joints[:, ~np.isfinite(kane.joint_upper_limits)]).max() > np.pi


@pytest.mark.parametrize("kwargs", [dict(n_states=0), dict(tolerance=-1.0),
                                    dict(tolerance=float("nan"))])
def test_bad_arguments(kwargs):
    with pytest.raises(CheckError) as error:
        run_check(TEST_URDFS["arm6"], **kwargs)
    assert isinstance(error.value, UVMSError)


@pytest.mark.slow
def test_through_the_uvms_entry_point(monkeypatch, capsys):
    """Wired into uvms_pin.cli (registered in uvms_pin.cli.app.COMMANDS)."""
    import uvms_pin.cli as cli
    from uvms_pin.cli import check
    from uvms_pin.cli.app import COMMANDS

    assert check in COMMANDS
    assert cli.main(["check", str(TEST_URDFS["arm6"]), "--states", "2"]) == 0
    assert "PASS" in capsys.readouterr().out
    assert cli.main(["check", str(TEST_URDFS["arm6"]), "--states", "0"]) == 2
    assert capsys.readouterr().err.startswith("uvms check: error: ")
    assert cli.main(["check", "/nonexistent.urdf", "--states", "2"]) == 2
    assert "nonexistent.urdf" in capsys.readouterr().err
