"""A COLLADA file's <unit meter> is applied, as Gazebo applies it; its <up_axis> is not.

Before: trimesh kept the unit as metadata only, so a box drawn in centimetres
(30 x 20 x 15 cm, 0.009 m^3) was read as 9000 m^3 without a word. Gazebo scales a
COLLADA mesh by ``<asset><unit meter>`` (gazebo-classic ColladaLoader::Load) and then by
the URDF's scale; it ignores ``<up_axis>`` (gazebo-classic issue #1305), as trimesh does.
pycollada reads the coordinates as float32: values agree to about 1e-7.
"""

from __future__ import annotations

import bz2
import zipfile

import numpy as np
import pytest

from uvms_pin.errors import HydroModelError
from uvms_pin.system import UVMS

INERTIAL = ('<inertial><mass value="5"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" '
            'izz="1"/></inertial>')
CORNERS = [(x, y, z) for x in (-0.5, 0.5) for y in (-0.5, 0.5) for z in (-0.5, 0.5)]
TRIANGLES = [(0, 1, 3), (0, 3, 2), (4, 6, 7), (4, 7, 5), (0, 4, 5), (0, 5, 1),
             (2, 3, 7), (2, 7, 6), (0, 2, 6), (0, 6, 4), (1, 5, 7), (1, 7, 3)]


def collada_box(size, center=(0.0, 0.0, 0.0), asset="") -> str:
    """A COLLADA 1.4.1 box of ``size`` around ``center``, in the file's own units."""
    points = np.array(CORNERS) * np.asarray(size) + np.asarray(center)
    positions = " ".join(f"{v:g}" for v in points.ravel())
    indices = " ".join(str(i) for t in TRIANGLES for i in t)
    return f"""<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset>{asset}</asset>
  <library_geometries>
    <geometry id="box" name="box"><mesh>
      <source id="box-positions">
        <float_array id="box-positions-array" count="24">{positions}</float_array>
        <technique_common><accessor source="#box-positions-array" count="8" stride="3">
          <param name="X" type="float"/><param name="Y" type="float"/>
          <param name="Z" type="float"/></accessor></technique_common>
      </source>
      <vertices id="box-vertices"><input semantic="POSITION" source="#box-positions"/></vertices>
      <triangles count="12"><input semantic="VERTEX" source="#box-vertices" offset="0"/>
        <p>{indices}</p></triangles>
    </mesh></geometry>
  </library_geometries>
  <library_visual_scenes><visual_scene id="scene"><node id="n">
    <instance_geometry url="#box"/></node></visual_scene></library_visual_scenes>
  <scene><instance_visual_scene url="#scene"/></scene>
</COLLADA>
"""


CM = '<unit name="centimeter" meter="0.01"/><up_axis>Z_UP</up_axis>'


def _model(folder, mesh_name, scale=""):
    path = folder / "r.urdf"
    attr = f' scale="{scale}"' if scale else ""
    path.write_text(f'<robot name="r"><link name="body">{INERTIAL}<collision><geometry>'
                    f'<mesh filename="{mesh_name}"{attr}/></geometry></collision></link></robot>')
    return UVMS.from_urdf(path)


def test_a_box_in_centimetres_is_read_in_metres(tmp_path):
    (tmp_path / "cm.dae").write_text(collada_box((30, 20, 15), (50, 0, 10), CM))
    row = _model(tmp_path, "cm.dae").bodies["body"]
    assert row.volume == pytest.approx(0.009, rel=1e-6)  # was 9000 m^3
    np.testing.assert_allclose(row.hydro.center_of_buoyancy_L, [0.5, 0.0, 0.1], rtol=1e-6,
                               atol=1e-7)
    shape = row.hydro.shapes[0].shape
    assert dict(shape.sources)["unit"] == (
        'COLLADA <unit meter="0.01">: coordinates times 0.01 to metres, then the URDF scale '
        "(as Gazebo's ColladaLoader)")
    assert "up axis" not in dict(shape.sources)


def test_the_unit_and_the_urdf_scale_multiply(tmp_path):
    (tmp_path / "cm.dae").write_text(collada_box((30, 20, 15), (50, 0, 10), CM))
    row = _model(tmp_path, "cm.dae", scale="2 1 0.5").bodies["body"]
    assert row.volume == pytest.approx(0.009, rel=1e-6)  # 0.6 x 0.2 x 0.075 m
    np.testing.assert_allclose(row.hydro.center_of_buoyancy_L, [1.0, 0.0, 0.05], rtol=1e-6,
                               atol=1e-7)


def test_a_file_in_metres_or_without_a_unit_is_read_as_written(tmp_path):
    for name, asset in (("m.dae", '<unit name="meter" meter="1"/>'), ("none.dae", "")):
        (tmp_path / name).write_text(collada_box((0.3, 0.2, 0.15), asset=asset))
        shape = _model(tmp_path, name).bodies["body"].hydro.shapes[0].shape
        assert shape.volume == pytest.approx(0.009, rel=1e-6)
        assert "unit" not in dict(shape.sources)


@pytest.mark.parametrize("meter", ["0", "-0.01", "cm", "nan", "inf"])
def test_a_unit_that_is_not_a_positive_length_is_one_error(tmp_path, meter):
    asset = f'<unit name="x" meter="{meter}"/>'
    (tmp_path / "bad.dae").write_text(collada_box((1, 1, 1), asset=asset))
    with pytest.raises(HydroModelError) as info:
        _model(tmp_path, "bad.dae")
    message = str(info.value)
    assert "\n" not in message and "link 'body'" in message and "bad.dae" in message
    assert f'<asset><unit meter="{meter}"> must be a positive number of metres' in message


def test_the_up_axis_is_not_applied_and_says_so(tmp_path):
    # a box offset along y: Y_UP applied would move it to z (as an assimp-based reader does)
    asset = '<unit name="meter" meter="1"/><up_axis>Y_UP</up_axis>'
    (tmp_path / "y.dae").write_text(collada_box((0.2, 0.4, 0.1), (0, 0.5, 0), asset))
    row = _model(tmp_path, "y.dae").bodies["body"]
    np.testing.assert_allclose(row.hydro.center_of_buoyancy_L, [0.0, 0.5, 0.0], atol=1e-7)
    assert dict(row.hydro.shapes[0].shape.sources)["up axis"] == (
        "COLLADA <up_axis>Y_UP</up_axis> not applied, as in Gazebo (gazebo-classic issue "
        "#1305) and RViz: coordinates as written")


@pytest.mark.parametrize("name", ["box.zae", "box.zip", "box.dae.bz2"])
def test_compressed_collada_is_refused_not_read_without_its_unit(tmp_path, name):
    text = collada_box((30, 20, 15), asset=CM).encode()
    if name.endswith(".bz2"):
        (tmp_path / name).write_bytes(bz2.compress(text))
    else:
        with zipfile.ZipFile(tmp_path / name, "w") as archive:
            archive.writestr("box.dae", text)
    with pytest.raises(HydroModelError, match=r"link 'body'.*COLLADA file 'box.dae': "
                                              r"compressed COLLADA is not read"):
        _model(tmp_path, name)
