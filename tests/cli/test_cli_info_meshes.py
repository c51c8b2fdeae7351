"""``uvms info``'s mesh tables: columns as wide as their content, open meshes listed."""

from __future__ import annotations

import pytest
import trimesh

from uvms_pin.cli import main

pytestmark = pytest.mark.cli

INERTIAL = ('<inertial><mass value="5"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" '
            'izz="1"/></inertial>')
LONG = "a_link_name_of_thirty_two_chars"
OPEN = "an_open_mesh_link_with_a_long_name"
GIVEN = ('<hydrodynamics><volume value="0.01"/><center_of_buoyancy xyz="0 0 0"/><added_mass>'
         + " ".join(" ".join("1" if i == j else "0" for j in range(6)) for i in range(6))
         + '</added_mass><linear_damping value="1 1 1 1 1 1"/></hydrodynamics>')


def _link(name: str, mesh: str, extra: str = "") -> str:
    return (f'<link name="{name}">{INERTIAL}<collision><geometry><mesh filename="{mesh}"/>'
            f"</geometry></collision>{extra}</link>")


def _joint(child: str) -> str:
    return (f'<joint name="j_{child}" type="fixed"><parent link="b"/><child link="{child}"/>'
            "</joint>")


@pytest.fixture
def urdf(tmp_path):
    trimesh.creation.box(extents=(0.3, 0.2, 0.1)).export(tmp_path / "box.stl")
    cup = trimesh.creation.cylinder(radius=0.1, height=0.2, sections=16)
    cup.update_faces(~(cup.triangles_center[:, 2] > 0.09))
    cup.export(tmp_path / "cup.stl")
    path = tmp_path / "r.urdf"
    path.write_text('<robot name="r">' + _link("b", "box.stl") + _link(LONG, "box.stl")
                    + _link(OPEN, "cup.stl", GIVEN) + _joint(LONG) + _joint(OPEN) + "</robot>")
    return path


def _section(out: str, title: str) -> list[str]:
    lines = out.split("\n")
    start = next(i for i, line in enumerate(lines) if line.startswith(title)) + 1
    end = next((i for i in range(start, len(lines)) if not lines[i].startswith("  ")),
               len(lines))
    return lines[start:end]


def test_the_mesh_tables_fit_long_link_names(urdf, capsys):
    assert main(["info", str(urdf)]) == 0
    out = capsys.readouterr().out
    rows = _section(out, "inferred from collision meshes")
    assert {r.split()[0] for r in rows} == {"b", LONG}
    # the second column starts at one place, two spaces after the longest link name
    column = 2 + len(LONG) + 2
    for row in rows:
        assert row[:column] == f"  {row.split()[0]:<{len(LONG)}}  " and row[column] != " "
    quantities = {row[column:].split("  ")[0] for row in rows}
    assert quantities == {"volume", "center of buoyancy", "added mass", "drag"}
    unused = _section(out, "collision meshes not used for hydrodynamics")
    assert unused[0].split() == ["link", "mesh", "why"]
    assert unused[1].startswith(f"  {OPEN}  cup.stl  open surface (16 open edges): contact "
                                "and visuals only")
    assert unused[0].index("mesh") == unused[1].index("cup.stl") == 2 + len(OPEN) + 2
