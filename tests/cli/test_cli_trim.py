"""``--trim`` of ``uvms info`` / ``uvms simulate``, and ``uvms info``'s table widths (issue 18)."""

from __future__ import annotations

import re

import numpy as np
import pytest

from uvms_pin.cli import main
from uvms_pin.presets import PAPER_PRESET, preset_to_urdf

pytestmark = pytest.mark.cli


def _net_buoyancy_kg(out: str) -> float:
    return float(re.search(r"net buoyancy ([+-][\d.e+-]+) kg", out).group(1))


def test_info_says_which_model_and_trim_makes_it_neutral(capsys):
    assert main(["info"]) == 0
    literal = capsys.readouterr().out
    assert re.search(r"^which\s+literal: the paper's Table 40.2", literal, re.M)
    assert _net_buoyancy_kg(literal) == pytest.approx(109.6, abs=0.1)  # rho V - m [kg]
    assert main(["info", "--trim"]) == 0
    trimmed = capsys.readouterr().out
    assert re.search(r"^which\s+trimmed: .*BG = 0.02 m", trimmed, re.M)
    assert abs(_net_buoyancy_kg(trimmed)) < 1e-6


def test_trim_of_a_urdf_file_is_refused_in_one_line(tmp_path, capsys):
    urdf = tmp_path / "u.urdf"
    urdf.write_text(preset_to_urdf(PAPER_PRESET))
    assert main(["info", str(urdf), "--trim"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "argument --trim" in err and str(urdf) in err


@pytest.mark.parametrize("trim, rises", [(False, True), (True, False)])
def test_simulate_trimmed_stays_at_rest(tmp_path, trim, rises):
    """Literal: about 110 kg buoyant, it rises; trimmed: neutral, it stays within 1 cm.

    (The free arm settles under its own small net buoyancy, so the trimmed vehicle
    moves by a fraction of a millimetre, not exactly zero.)
    """
    from uvms_pin.sim import Trajectory

    out = tmp_path / "t.npz"
    argv = ["simulate", "--motion", "none", "--duration", "1", "--quiet", "-o", str(out)]
    assert main(argv + (["--trim"] if trim else [])) == 0
    traj = Trajectory.load(out)
    rise_m = traj.q[-1, 2] - traj.q[0, 2]
    if rises:
        assert rise_m > 0.5
    else:
        assert abs(rise_m) < 1e-2 and np.all(np.isfinite(traj.q))
    assert ("trimmed" in traj.meta["urdf_text"]) == trim


def test_info_columns_hold_long_link_names(tmp_path, capsys):
    long = "a_very_long_shoulder_link_name_of_forty_"
    urdf = tmp_path / "long.urdf"
    urdf.write_text(preset_to_urdf(PAPER_PRESET).replace('"shoulder_link"', f'"{long}"'))
    assert main(["info", str(urdf)]) == 0
    out = capsys.readouterr().out
    rows = [line for line in out.splitlines() if line.strip().startswith(long)]
    assert len(rows) == 2  # the bodies table and the parameter-source table
    header = next(line for line in out.splitlines() if line.strip().startswith("link "))
    body = rows[0]
    # every column starts where its header does, and cells are separated by spaces
    assert body.index("shoulder_rotate") == header.index("joint")
    assert body.index("cylinder") == header.index("shape")
    assert re.match(rf"\s+{long}\s{{2,}}shoulder_rotate\s{{2,}}cylinder", body)
