"""uvms_pin.studies.mesh_primitives: the mesh-versus-primitive table and its entry point."""

from __future__ import annotations

import pytest


def test_mesh_primitives_rows_agree_with_the_primitives():
    from uvms_pin.studies.mesh_primitives import rows

    table = rows()
    assert len(table) == 5
    for case, mesh, v_exact, v_mesh, _, error in table:
        assert v_mesh == pytest.approx(v_exact, rel=0.02), case
        assert 0.0 <= error < 0.05, (case, mesh)
    assert table[0][5] < 1e-12  # the box mesh is exact


def test_mesh_primitives_entry_point_prints_the_table(capsys):
    from uvms_pin.studies.mesh_primitives import main

    assert main([]) == 0
    out = capsys.readouterr().out
    assert "box 0.7x0.5x0.5" in out and "icosphere 5" in out
