"""A file named inside another file is read only from the folders the user gave.

uvms export-html used to embed any local file a URDF named (file://, absolute
paths, symbolic links, '..'), also from the URDF text inside a trajectory file.
"""

from __future__ import annotations

import pytest

from uvms_pin import UVMS
from uvms_pin.errors import ExportError
from uvms_pin.sim import Trajectory, model_for_trajectory
from uvms_pin.viz import VisualizationError, export_html
from uvms_pin.viz.visuals import link_visuals

from hostile_files import MESH_URDF, SECRET, still_trajectory, write_stl


@pytest.fixture
def secret(tmp_path):
    """A file outside every folder a test passes (named like a mesh)."""
    path = tmp_path / "elsewhere" / "passwd.stl"
    path.parent.mkdir()
    path.write_bytes(SECRET)
    return path


def model_in(folder, mesh):
    folder.mkdir(parents=True, exist_ok=True)
    urdf = folder / "model.urdf"
    urdf.write_text(MESH_URDF.format(mesh=mesh))
    return UVMS.from_urdf(urdf)


def assert_not_in_page(page_path):
    assert not page_path.exists()


@pytest.mark.parametrize("kind", ["file_uri", "absolute", "dotdot"])
def test_trajectory_metadata_cannot_embed_a_local_file(tmp_path, secret, kind):
    name = {"file_uri": f"file://{secret}", "absolute": str(secret),
            "dotdot": "../" * 12 + str(secret).lstrip("/")}[kind]
    uvms = UVMS.from_urdf_text(MESH_URDF.format(mesh="x.stl"))
    trajectory = still_trajectory(uvms, meta={"urdf_text": MESH_URDF.format(mesh=name)})
    file = trajectory.save(tmp_path / "crafted.npz")
    loaded = Trajectory.load(file)
    out = tmp_path / "page.html"
    (tmp_path / "meshes").mkdir()
    # a mesh folder given for other meshes does not open the rest of the disk
    with pytest.raises(ExportError, match=r"passwd\.stl.*outside the allowed folders"):
        export_html(model_for_trajectory(loaded), loaded, out, mesh_dirs=[tmp_path / "meshes"])
    assert_not_in_page(out)


def test_symlink_inside_the_urdf_folder_pointing_outside_is_refused(tmp_path, secret):
    uvms = model_in(tmp_path / "robot", "meshes/hull.stl")
    (tmp_path / "robot" / "meshes").mkdir()
    (tmp_path / "robot" / "meshes" / "hull.stl").symlink_to(secret)
    with pytest.raises(ExportError) as info:
        export_html(uvms, still_trajectory(uvms), tmp_path / "page.html")
    message = str(info.value)
    assert "hull.stl" in message and "refused" in message
    assert str(secret) not in message  # the link's target is not told (issue 27)
    assert "\n" not in message
    assert not (tmp_path / "page.html").exists()


def test_absolute_and_file_uri_meshes_inside_the_urdf_folder_are_read(tmp_path):
    folder = tmp_path / "robot"
    data = write_stl(folder / "meshes" / "hull.stl")
    for name in (str(folder / "meshes" / "hull.stl"), f"file://{folder}/meshes/hull.stl",
                 "meshes/hull.stl"):
        uvms = model_in(folder, name)
        (mesh,) = link_visuals(uvms.description)["base"]
        assert mesh.mesh_file.read_bytes() == data
    assert export_html(uvms, still_trajectory(uvms), tmp_path / "page.html").is_file()


def test_package_paths_map_package_uris_and_bound_them(tmp_path, secret):
    root = tmp_path / "pkgs" / "my_robot"
    data = write_stl(root / "meshes" / "hull.stl")
    uvms = model_in(tmp_path / "robot", "package://my_robot/meshes/hull.stl")
    (mesh,) = link_visuals(uvms.description, package_paths={"my_robot": root})["base"]
    assert mesh.mesh_file.read_bytes() == data
    # a package root bounds its package: '..' and links out of it are refused
    escape = model_in(tmp_path / "robot2", "package://my_robot/../../elsewhere/passwd.stl")
    with pytest.raises(ExportError, match="outside the allowed folders"):
        link_visuals(escape.description, package_paths={"my_robot": root})
    (root / "meshes" / "link.stl").symlink_to(secret)
    linked = model_in(tmp_path / "robot3", "package://my_robot/meshes/link.stl")
    with pytest.raises(ExportError, match="outside the allowed folders"):
        link_visuals(linked.description, package_paths={"my_robot": root})


def test_oversized_mesh_is_refused_before_it_is_read(tmp_path, monkeypatch):
    folder = tmp_path / "robot"
    write_stl(folder / "hull.stl")
    uvms = model_in(folder, "hull.stl")
    with pytest.raises(VisualizationError, match=r"134 bytes exceed the limit of 100 bytes.*"
                                                 r"max_mesh_bytes.*UVMS_MAX_MESH_BYTES"):
        link_visuals(uvms.description, max_mesh_bytes=100)
    monkeypatch.setenv("UVMS_MAX_MESH_BYTES", "100")
    with pytest.raises(VisualizationError, match="UVMS_MAX_MESH_BYTES"):
        export_html(uvms, still_trajectory(uvms), tmp_path / "page.html")


def test_resolve_inside_is_the_one_rule(tmp_path):
    from uvms_pin._files import resolve_inside

    inside = tmp_path / "root" / "a" / "b.stl"
    write_stl(inside)
    assert resolve_inside(inside, [tmp_path / "root"], what="x") == inside.resolve()
    assert resolve_inside(tmp_path / "root" / "a" / ".." / "a" / "b.stl", [tmp_path / "root"],
                          what="x") == inside.resolve()
    # a sibling whose name starts like the root is not inside it
    write_stl(tmp_path / "root2" / "c.stl")
    with pytest.raises(ExportError, match="x: .*outside"):
        resolve_inside(tmp_path / "root2" / "c.stl", [tmp_path / "root"], what="x")
    with pytest.raises(ExportError, match="none given"):
        resolve_inside(inside, [], what="x")


@pytest.mark.cli
def test_export_html_command_refuses_in_one_line(tmp_path, secret, capsys):
    from uvms_pin.cli import EXIT_ERROR, main

    uvms = UVMS.from_urdf_text(MESH_URDF.format(mesh="x.stl"))
    trajectory = still_trajectory(uvms, meta={"urdf_text": MESH_URDF.format(
        mesh=f"file://{secret}")})
    file = trajectory.save(tmp_path / "crafted.npz")
    assert main(["export-html", str(file), "-o", str(tmp_path / "page.html")]) == EXIT_ERROR
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "passwd.stl" in err and "refused" in err
    assert not (tmp_path / "page.html").exists()
