"""The scripts of sims/ and ``python -m uvms_pin.benchmarks`` parse their options in process."""

from __future__ import annotations

import pytest


@pytest.mark.parametrize("module", ["sims/paper.py", "sims/replay.py", "sims/plan.py",
                                    "uvms_pin.benchmarks.__main__"])
def test_module_entry_points_show_their_help(module, capsys):
    """The scripts of sims/ and ``python -m uvms_pin.benchmarks`` (the docs run them in a
    subprocess, which coverage does not follow) parse their options in process:
    ``--help`` exits with status 0."""
    import importlib

    from helpers import sims_script

    main = (sims_script(module[len("sims/"):-len(".py")]).main if module.startswith("sims/")
            else importlib.import_module(module).main)
    try:
        status = main(["--help"])
    except SystemExit as exc:
        status = exc.code
    assert status == 0
    assert "usage" in capsys.readouterr().out.lower()
