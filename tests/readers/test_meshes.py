"""Mesh collisions in a URDF: the file rule, repair, open meshes, hulls, massless frames."""


import numpy as np
import pytest
import trimesh

from hydrodynamics import Cuboid
from uvms_pin.errors import HydroModelError, URDFStructureError
from uvms_pin.presets import mount
from uvms_pin.system import UVMS

INERTIAL = ('<inertial><mass value="{m}"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" '
            'izz="1"/></inertial>')


def _urdf(filename: str, extra: str = "", mass: float = 50.0) -> str:
    return (f'<robot name="r"><link name="body">{INERTIAL.format(m=mass)}'
            f'<collision><geometry><mesh filename="{filename}"/></geometry></collision>'
            f'</link>{extra}</robot>')


def _write(folder, name, text):
    path = folder / name
    path.write_text(text)
    return path


@pytest.fixture
def box_stl(tmp_path):
    mesh = trimesh.creation.box(extents=(0.7, 0.5, 0.4))
    path = tmp_path / "meshes" / "box.stl"
    path.parent.mkdir()
    mesh.export(path)
    return path


def test_relative_mesh_gives_the_box(tmp_path, box_stl):
    uvms = UVMS.from_urdf(_write(tmp_path, "r.urdf", _urdf("meshes/box.stl")))
    row = uvms.bodies["body"]
    box = Cuboid((0.7, 0.5, 0.4))
    assert row.volume == pytest.approx(box.volume, rel=1e-6)  # STL stores float32
    np.testing.assert_allclose(row.added_mass_L, box.added_mass(1025.0), rtol=1e-5,
                               atol=1e-5 * 1025)


def test_package_path_and_unknown_package(tmp_path, box_stl):
    path = _write(tmp_path, "r.urdf", _urdf("package://mypkg/meshes/box.stl"))
    with pytest.raises(HydroModelError, match=r"link 'body'.*unknown package 'mypkg'.*"
                                              r"--package-path mypkg=DIR"):
        UVMS.from_urdf(path)
    uvms = UVMS.from_urdf(path, package_paths={"mypkg": tmp_path})
    assert uvms.bodies["body"].volume == pytest.approx(0.14, rel=1e-6)


def test_meshes_outside_the_roots_are_not_read(tmp_path, box_stl):
    inner = tmp_path / "robot"
    inner.mkdir()
    for name in ("../meshes/box.stl", f"file://{box_stl}", str(box_stl)):
        path = _write(inner, "r.urdf", _urdf(name))
        with pytest.raises(HydroModelError, match="outside the allowed folders"):
            UVMS.from_urdf(path)
    (inner / "link.stl").symlink_to(box_stl)  # a symlink out of the folder
    with pytest.raises(HydroModelError, match="outside the allowed folders"):
        UVMS.from_urdf(_write(inner, "r.urdf", _urdf("link.stl")))


def test_open_mesh_refused_or_hulled(tmp_path):
    mesh = trimesh.creation.box(extents=(1, 1, 1))
    mesh.update_faces(np.arange(len(mesh.faces)) != 0)  # one triangle removed
    mesh.export(tmp_path / "open.stl")
    path = _write(tmp_path, "r.urdf", _urdf("open.stl", mass=500.0))
    uvms = UVMS.from_urdf(path)  # a single missing triangle is filled by the repair
    assert uvms.bodies["body"].volume == pytest.approx(1.0, rel=1e-6)
    cup = trimesh.creation.cylinder(radius=0.5, height=1.0, sections=32)
    top = cup.triangles_center[:, 2] > 0.49
    cup.update_faces(~top)  # the top cap removed: a 32-edge hole, not a small one
    cup.export(tmp_path / "cup.stl")
    path = _write(tmp_path, "r.urdf", _urdf("cup.stl", mass=500.0))
    with pytest.raises(HydroModelError, match=r"cup.stl.*not a closed surface.*32 open edges"
                                              r".*--mesh-volume hull"):
        UVMS.from_urdf(path)
    uvms = UVMS.from_urdf(path, mesh_volume="hull")
    closed = trimesh.creation.cylinder(radius=0.5, height=1.0, sections=32)
    assert uvms.bodies["body"].volume == pytest.approx(closed.volume, rel=1e-6)


def test_unreadable_mesh_is_one_error(tmp_path):
    (tmp_path / "junk.stl").write_bytes(b"\x00garbage" * 10)
    with pytest.raises(HydroModelError, match="junk.stl"):
        UVMS.from_urdf(_write(tmp_path, "r.urdf", _urdf("junk.stl")))


def test_massless_frames(tmp_path, box_stl):
    frame = ('<link name="tool">' + INERTIAL.format(m=0).replace('"1"', '"0"') + "</link>"
             '<joint name="j" type="revolute"><parent link="body"/><child link="tool"/>'
             '<limit lower="-1" upper="1" effort="1" velocity="1"/></joint>')
    UVMS.from_urdf(_write(tmp_path, "r.urdf", _urdf("meshes/box.stl", frame)))  # a frame
    shaped = frame.replace("</link>", '<collision><geometry><box size="0.1 0.1 0.1"/>'
                                      "</geometry></collision></link>", 1)
    with pytest.raises(URDFStructureError, match=r"link 'tool'.*mass must be > 0, got 0"):
        UVMS.from_urdf(_write(tmp_path, "r.urdf", _urdf("meshes/box.stl", shaped)))
    fixed = shaped.replace('type="revolute"', 'type="fixed"')
    uvms = UVMS.from_urdf(_write(tmp_path, "r.urdf", _urdf("meshes/box.stl", fixed)))
    assert uvms.bodies["tool"].volume == pytest.approx(1e-3)


def test_mount_renames_clashes_drops_world_and_keeps_meshes(tmp_path, box_stl):
    arm = ('<robot name="arm"><link name="world"/>'
           '<joint name="world_joint" type="fixed"><parent link="world"/>'
           '<child link="vehicle"/></joint>'
           f'<link name="vehicle">{INERTIAL.format(m=1)}<collision><geometry>'
           '<mesh filename="meshes/box.stl" scale="0.1 0.1 0.1"/></geometry></collision></link>'
           "</robot>")
    arm_path = _write(tmp_path, "arm.urdf", arm)
    out_dir = tmp_path / "out"
    out_dir.mkdir()
    text = mount(arm_path, on="paper", at=(0.1, 0, -0.3, 0, 0, 0), output_dir=out_dir)
    assert "world" not in text
    assert 'link name="arm_vehicle"' in text and 'filename="../meshes/box.stl"' in text
    out = _write(out_dir, "m.urdf", text)
    with pytest.raises(HydroModelError, match="outside the allowed folders"):
        UVMS.from_urdf(out)  # the arm's meshes lie beside the arm, not the output
    uvms = UVMS.from_urdf(out, package_paths={"arm": tmp_path})
    assert uvms.bodies["arm_vehicle"].volume == pytest.approx(0.14e-3, rel=1e-6)
    assert uvms.description.root_link == "vehicle"
    with pytest.raises(URDFStructureError, match="6 finite numbers"):
        mount(arm_path, on="paper", at=(0, 0, 0))


@pytest.mark.cli
def test_trajectory_of_a_mesh_model_replays_with_the_mesh_folder(tmp_path, box_stl):
    from uvms_pin.cli import EXIT_ERROR, main

    path = _write(tmp_path, "r.urdf", _urdf("meshes/box.stl", mass=100.0))
    traj, html = tmp_path / "t.npz", tmp_path / "t.html"
    assert main(["simulate", str(path), "--duration", "0.1", "--quiet", "-o", str(traj)]) == 0
    # the trajectory carries the URDF text, which has no folder: the meshes' folder is given
    assert main(["export-html", str(traj), "-o", str(html)]) == EXIT_ERROR
    assert main(["export-html", str(traj), "-o", str(html), "--mesh-dir", str(tmp_path)]) == 0
    assert html.stat().st_size > 0


# ------------------------------------------------ open meshes whose values are given
DIAGONAL_36 = " ".join(" ".join(str(v) if i == j else "0" for j in range(6))
                       for i, v in enumerate((10, 20, 30, 1, 2, 3)))
GIVEN = {
    "volume": '<volume value="0.05"/>',
    "center of buoyancy": '<center_of_buoyancy xyz="0 0 0.1"/>',
    "added mass": f"<added_mass>{DIAGONAL_36}</added_mass>",
    "damping": '<linear_damping value="1 2 3 0.1 0.2 0.3"/>',
}


@pytest.fixture
def cup_stl(tmp_path):
    cup = trimesh.creation.cylinder(radius=0.5, height=1.0, sections=32)
    cup.update_faces(~(cup.triangles_center[:, 2] > 0.49))  # no lid: 32 open edges
    cup.export(tmp_path / "cup.stl")
    return "cup.stl"


def _hydro(*names: str, extra: str = "") -> str:
    return "<hydrodynamics>" + "".join(GIVEN[n] for n in names) + extra + "</hydrodynamics>"


def test_an_open_mesh_is_accepted_where_its_link_is_given_every_value(tmp_path, cup_stl):
    from uvms_pin.kane import KaneUVMS

    text = _urdf(cup_stl).replace("</link>", _hydro(*GIVEN) + "</link>")
    path = _write(tmp_path, "r.urdf", text)
    uvms = UVMS.from_urdf(path)  # refused before, though nothing is taken from the mesh
    row = uvms.bodies["body"]
    assert row.volume == 0.05 and row.hydro.shapes == () and len(row.hydro.strips.r_L) == 0
    np.testing.assert_array_equal(row.hydro.center_of_buoyancy_L, [0, 0, 0.1])
    np.testing.assert_array_equal(np.diag(row.added_mass_L), [10, 20, 30, 1, 2, 3])
    (collision,) = uvms.description.links["body"].collisions
    assert collision.kind == "mesh" and collision.shape is None
    assert collision.unused == "32 open edges"
    kane = KaneUVMS.from_urdf(path)  # the Kane path reads it alike (its check passes)
    assert kane.tree.links[0].has_mesh and kane.tree.links[0].shapes == ()


def test_an_open_mesh_is_accepted_where_a_uuv_block_gives_every_value(tmp_path, cup_stl):
    fossen = (f"<hydrodynamic_model><type>fossen</type><added_mass>{DIAGONAL_36}</added_mass>"
              "<linear_damping>-1 -2 -3 -1 -1 -1</linear_damping></hydrodynamic_model>")
    block = ('<gazebo><plugin name="uuv" filename="libuuv_underwater_object_ros_plugin.so">'
             '<link name="body"><neutrally_buoyant>1</neutrally_buoyant>'
             f"<center_of_buoyancy>0 0 0.2</center_of_buoyancy>{fossen}</link></plugin>"
             "</gazebo>")
    uvms = UVMS.from_urdf(_write(tmp_path, "r.urdf", _urdf(cup_stl, block)))
    row = uvms.bodies["body"]
    assert rho_volume(uvms, row) == pytest.approx(50.0, rel=1e-12)  # neutrally buoyant
    np.testing.assert_array_equal(row.hydro.center_of_buoyancy_L, [0, 0, 0.2])


def rho_volume(uvms, row) -> float:
    return uvms.fluid.rho * row.volume


@pytest.mark.parametrize(("given", "extra", "missing"), [
    ((), "", "volume, center of buoyancy, added mass or damping"),
    (("volume", "added mass"), "", "center of buoyancy or damping"),
    (("volume", "center of buoyancy", "added mass"), "", "damping"),
    # a drag coefficient beside the damping law brings the shapes' strips back
    (tuple(GIVEN), '<drag coefficient="1.1"/>', "damping"),
])
def test_an_open_mesh_whose_values_are_needed_is_refused_naming_them(tmp_path, cup_stl,
                                                                    given, extra, missing):
    text = _urdf(cup_stl).replace("</link>", _hydro(*given, extra=extra) + "</link>")
    with pytest.raises(HydroModelError) as info:
        UVMS.from_urdf(_write(tmp_path, "r.urdf", text))
    message = str(info.value)
    assert "\n" not in message and "link 'body'" in message and "cup.stl" in message
    assert (f"not a closed surface after repair (32 open edges), so it gives no {missing}, "
            "which the link is given nowhere else") in message


def test_a_mesh_link_given_a_volume_gets_the_mesh_added_mass_without_a_warning(tmp_path,
                                                                               box_stl):
    import warnings

    text = _urdf("meshes/box.stl").replace("</link>", _hydro("volume") + "</link>")
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # warned "gets no added mass" before
        row = UVMS.from_urdf(_write(tmp_path, "r.urdf", text)).bodies["body"]
    assert row.volume == 0.05
    np.testing.assert_allclose(row.added_mass_L, Cuboid((0.7, 0.5, 0.4)).added_mass(1025.0),
                               rtol=1e-5, atol=1e-5 * 1025)


def test_a_visual_shape_gives_no_added_mass_and_is_warned_about(tmp_path):
    from uvms_pin.errors import HydroModelWarning

    text = (f'<robot name="r"><link name="body">{INERTIAL.format(m=5)}<visual><geometry>'
            f'<box size="1 1 1"/></geometry></visual>{_hydro("volume")}</link></robot>')
    with pytest.warns(HydroModelWarning, match=r"link 'body'.*gets no added mass"):
        row = UVMS.from_urdf(_write(tmp_path, "r.urdf", text)).bodies["body"]
    assert not np.any(row.added_mass_L)  # not warned before: the visual box was counted
