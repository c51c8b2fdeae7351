"""Meshes of several shells: each turned outward on its own, nested shells not counted.

Before: the whole mesh's normals were fixed as one body, so a second shell written facing
inward was subtracted (a wrong volume) or made a second moment zero (ZeroDivisionError in
the equivalent ellipsoid). Now each closed shell is oriented by its own signed volume, a
shell inside another is not wetted and not counted, and overlapping shells are reported.
"""

from __future__ import annotations

import warnings

import numpy as np
import pytest
import trimesh

from uvms_pin.errors import HydroModelError, HydroModelWarning
from uvms_pin.readers.meshes import load_mesh_shape
from uvms_pin.system import UVMS

INERTIAL = ('<inertial><mass value="50"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" '
            'izz="1"/></inertial>')


def _box(size, center=(0.0, 0.0, 0.0), inward=False) -> trimesh.Trimesh:
    box = trimesh.creation.box(extents=size)
    box.apply_translation(center)
    if inward:
        box.invert()
    return box


def _write(folder, name, *shells) -> object:
    path = folder / name
    trimesh.util.concatenate(list(shells)).export(path)
    return path


def _model(folder, mesh_name) -> UVMS:
    path = folder / "r.urdf"
    path.write_text(f'<robot name="r"><link name="body">{INERTIAL}<collision><geometry>'
                    f'<mesh filename="{mesh_name}"/></geometry></collision></link></robot>')
    return UVMS.from_urdf(path)


def test_an_inward_second_shell_is_turned_and_added(tmp_path):
    # crashed before (ZeroDivisionError): the inward shell was subtracted
    _write(tmp_path, "two.stl", _box((1, 1, 1)), _box((0.5, 0.5, 0.5), (3, 0, 0), inward=True))
    row = _model(tmp_path, "two.stl").bodies["body"]
    assert row.volume == pytest.approx(1.125, rel=1e-12)
    np.testing.assert_allclose(row.hydro.center_of_buoyancy_L, [1.0 / 3.0, 0, 0], atol=1e-12)
    (placed,) = row.hydro.shapes
    shells = dict(placed.shape.sources)["shells"]
    assert shells.startswith("2 closed shells, each oriented outward on its own")
    assert "shell 2 turned outward (faced inward)" in shells


def test_an_inward_shell_that_did_not_crash_was_subtracted(tmp_path):
    # before: 1 - 0.216 = 0.784 m^3 and a center of buoyancy pulled the wrong way, silently
    _write(tmp_path, "two.stl", _box((1, 1, 1)), _box((0.6, 0.6, 0.6), (1, 0, 0), inward=True))
    row = _model(tmp_path, "two.stl").bodies["body"]
    assert row.volume == pytest.approx(1.216, rel=1e-6)  # STL stores float32
    np.testing.assert_allclose(row.hydro.center_of_buoyancy_L, [0.216 / 1.216, 0, 0],
                               rtol=1e-6, atol=1e-7)


@pytest.mark.parametrize("outer_inward", [False, True])
@pytest.mark.parametrize("inner_inward", [False, True])
def test_a_nested_shell_is_not_wetted_whichever_way_it_faces(tmp_path, outer_inward,
                                                              inner_inward):
    # a cavity (inner facing inward) was subtracted before, a solid inside a housing added
    _write(tmp_path, "nest.stl", _box((1, 1, 1), inward=outer_inward),
           _box((0.5, 0.5, 0.5), (0.1, 0, 0), inward=inner_inward))
    row = _model(tmp_path, "nest.stl").bodies["body"]
    assert row.volume == pytest.approx(1.0, rel=1e-12)
    np.testing.assert_allclose(row.hydro.center_of_buoyancy_L, 0.0, atol=1e-12)
    shape = row.hydro.shapes[0].shape
    assert len(shape.faces) == 12  # the outer box only
    kind = "a cavity facing inward" if inner_inward else "facing outward"
    assert (f"shell 2 (12 triangles, {kind}) lies inside shell 1: not wetted, not counted"
            in dict(shape.sources)["shells"])
    np.testing.assert_allclose(row.added_mass_L, _model_of_box(tmp_path).added_mass_L,
                               rtol=1e-12, atol=1e-9)


def _model_of_box(folder) -> object:
    _write(folder, "one.stl", _box((1, 1, 1)))
    return _model(folder, "one.stl").bodies["body"]


def test_a_shell_inside_a_cavity_is_not_counted_either(tmp_path):
    _write(tmp_path, "deep.stl", _box((2, 2, 2)), _box((1, 1, 1), inward=True),
           _box((0.5, 0.5, 0.5)))
    shape = _model(tmp_path, "deep.stl").bodies["body"].hydro.shapes[0].shape
    assert shape.volume == pytest.approx(8.0, rel=1e-12)
    text = dict(shape.sources)["shells"]
    assert "shell 2 (12 triangles, a cavity facing inward) lies inside shell 1" in text
    assert "shell 3 (12 triangles, facing outward) lies inside shell 1" in text


def test_overlapping_shells_are_summed_and_reported(tmp_path):
    # the boxes share 0.5 m^3, which every point of the 8^3 grid over it finds
    _write(tmp_path, "lap.stl", _box((1, 1, 1)), _box((1, 1, 1), (0.5, 0, 0)))
    with pytest.warns(HydroModelWarning, match=r"file '.*r.urdf', link 'body': mesh 'lap.stl': "
                                               r"shells 1-2 overlap: about 0.5 m\^3 \(25 % of "
                                               r"2 m\^3, on a 8\^3 grid\) is counted twice"):
        row = _model(tmp_path, "lap.stl").bodies["body"]
    assert row.volume == pytest.approx(2.0, rel=1e-12)  # the union is 1.5: an upper bound


def test_shells_that_touch_or_barely_overlap_are_noted_not_warned(tmp_path):
    # 1 mm of 1 m: 0.1 % of the volume, below the 1 % at which the reader warns
    _write(tmp_path, "hair.stl", _box((1, 1, 1)), _box((1, 1, 1), (0.999, 0, 0)))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        shape = _model(tmp_path, "hair.stl").bodies["body"].hydro.shapes[0].shape
    assert shape.volume == pytest.approx(2.0, rel=1e-7)  # 1.499 is not exact in float32
    assert "shells 1-2 overlap: about 0.001 m^3 (0.05 % of 2 m^3" in dict(shape.sources)["shells"]


def test_one_outward_shell_has_no_shell_note(tmp_path):
    shape = _model_of_box(tmp_path).hydro.shapes[0].shape
    assert "shells" not in dict(shape.sources)
    _write(tmp_path, "inv.stl", _box((1, 1, 1), inward=True))
    inverted = _model(tmp_path, "inv.stl").bodies["body"].hydro.shapes[0].shape
    assert inverted.volume == pytest.approx(1.0, rel=1e-12)
    assert dict(inverted.sources)["shells"] == ("1 closed shell, each oriented outward on its "
                                                "own; shell 1 turned outward (faced inward)")


def test_a_flat_mesh_is_one_error_naming_it(tmp_path):
    flat = _box((1, 1, 1))
    flat.vertices[:, 2] = 0.0  # every face in one plane
    flat.export(tmp_path / "flat.stl")
    with pytest.raises(HydroModelError) as info:
        _model(tmp_path, "flat.stl")
    message = str(info.value)
    assert "\n" not in message and "link 'body'" in message and "flat.stl" in message


def test_no_mesh_of_boxes_gives_anything_but_a_shape_or_one_error(tmp_path):
    # two or three boxes, each maybe inward, maybe squashed flat, at random places
    rng = np.random.default_rng(7)
    for trial in range(24):
        shells = []
        for _ in range(rng.integers(2, 4)):
            size = rng.uniform(0.1, 1.0, 3)
            if rng.random() < 0.25:
                size[rng.integers(3)] = 1e-13
            shells.append(_box(size, rng.uniform(-1, 1, 3), inward=bool(rng.random() < 0.5)))
        path = _write(tmp_path, f"m{trial}.stl", *shells)
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", HydroModelWarning)  # overlapping boxes
                shape = load_mesh_shape(path, label="f.urdf", where="link 'l'")
        except HydroModelError as exc:
            assert "\n" not in str(exc) and f"m{trial}.stl" in str(exc)
            continue
        assert shape.volume > 0.0 and np.all(np.isfinite(shape.added_mass(1025.0)))


@pytest.mark.parametrize("scale", ["-1 1 1", "-1 -1 -1", "2 -0.5 1"])
def test_a_mirroring_scale_gives_the_mirrored_shells_outward(tmp_path, scale):
    _write(tmp_path, "two.stl", _box((1, 1, 1), (0.25, 0, 0)),
           _box((0.5, 0.5, 0.5), (3, 0.5, 0), inward=True))
    path = tmp_path / "r.urdf"
    path.write_text(f'<robot name="r"><link name="body">{INERTIAL}<collision><geometry>'
                    f'<mesh filename="two.stl" scale="{scale}"/></geometry></collision></link>'
                    "</robot>")
    factors = np.array([float(x) for x in scale.split()])
    row = UVMS.from_urdf(path).bodies["body"]
    assert row.volume == pytest.approx(1.125 * abs(np.prod(factors)), rel=1e-12)
    expected = factors * (np.array([0.25, 0, 0]) + 0.125 * np.array([3, 0.5, 0])) / 1.125
    np.testing.assert_allclose(row.hydro.center_of_buoyancy_L, expected, atol=1e-12)
