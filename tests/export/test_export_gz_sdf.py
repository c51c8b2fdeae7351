"""gz-sdf export read back as SDF (``UVMS.from_urdf("x.sdf")``): M, D(v), g(q) (issue 32).

gz-sim's Buoyancy takes each link's collision volume at its centre: by default each link
gets one non-colliding sphere of its volume at its centre of buoyancy, so g(q) comes back
exactly; with ``collisions="source"`` a model with explicit volumes comes back with its
collisions' buoyancy, checked against an independent sum of ``buoyancy_wrench`` over the
collision shapes. Thrusters: gz's force mode, limits and the thrust at the curve's points.
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import warnings
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

from hydrodynamics import buoyancy_wrench
from uvms_pin import UVMS
from uvms_pin.errors import URDFError
from uvms_pin.export.errors import ExportModelError
from uvms_pin.export.fit import FitRange
from uvms_pin.export.gz_thrusters import quadratic_coefficient
from uvms_pin.export.plan import plan_bodies
from uvms_pin.export.targets import export_model
from uvms_pin.readers import bundled_urdf_path

import models

MODELS = ("bluerov2_heavy_alpha5", None, "rexrov_uuv")
SDF_1_9 = Path("/usr/share/sdformat12/1.9")  # Debian's sdformat-sdf (12.3.0+ds-2)


def _read_back(path):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return UVMS.from_urdf(path)


def _generalized(uvms, q, wrench_of_row):
    data = uvms.model.createData()
    pin.computeJointJacobians(uvms.model, data, q)
    pin.updateFramePlacements(uvms.model, data)
    out = np.zeros(uvms.nv)
    for row in uvms.bodies:
        J = pin.getFrameJacobian(uvms.model, data, row.frame_id, pin.LOCAL)
        out += J.T @ wrench_of_row(row, data.oMf[row.frame_id].rotation, J)
    return out


def _collision_buoyancy_change(uvms, q):
    """sum_b J_b^T (B(V_shapes, c_shapes) - B(V, c)) [N, N m]: what gz's Buoyancy changes."""
    rho, g = uvms.fluid.rho, uvms.fluid.g

    def change(row, R, J):
        shapes = row.hydro.shapes
        V = sum(s.shape.volume for s in shapes)
        c = (sum(s.shape.volume * s.center_of_buoyancy_L for s in shapes) / V if V > 0
             else np.zeros(3))
        return (buoyancy_wrench(R, V, c, rho, g)
                - buoyancy_wrench(R, row.volume, row.center_of_buoyancy_L, rho, g))

    return _generalized(uvms, q, change)


def _damping(uvms, bodies, q, v):
    return -_generalized(uvms, q, lambda row, R, J: next(
        (b.wrench(J @ v) for b in bodies if b.body.link == row.name), np.zeros(6)))


@pytest.mark.parametrize("collisions", ["buoyancy", "source"])
@pytest.mark.parametrize("name", MODELS)
def test_sdf_round_trip_gives_m_d_and_g(name, collisions, tmp_path, rng):
    """buoyancy: g(q) the project's; source: the collision shapes' buoyancy instead."""
    uvms = models.uvms(name)
    back = _read_back(export_model(uvms, "gz-sdf", tmp_path / "m.sdf",
                                   collisions=collisions).path)
    bodies = plan_bodies(uvms, FitRange(), holds_forward_speed=False, merge_fixed=False)
    assert back.nv == uvms.nv and back.fluid.rho == uvms.fluid.rho
    for _ in range(3):
        q = uvms.integrate(uvms.neutral(), rng.normal(size=uvms.nv) * 0.4)
        v = rng.normal(size=uvms.nv)
        M = uvms.mass_matrix(q)
        np.testing.assert_allclose(back.mass_matrix(q), M, rtol=0, atol=1e-12 * np.abs(M).max())
        D = _damping(uvms, bodies, q, v)
        np.testing.assert_allclose(back.damping_forces(q, v), D, rtol=0,
                                   atol=1e-12 * max(np.abs(D).max(), 1.0))
        g = uvms.restoring_forces(q)
        if collisions == "source":
            g = g - _collision_buoyancy_change(uvms, q)
        np.testing.assert_allclose(back.restoring_forces(q), g, rtol=0,
                                   atol=1e-12 * max(np.abs(g).max(), 1.0))


def _gz_volumes(path):
    """Per link, gz-sim's Buoyancy volume and centre (Buoyancy.cc:316-388): the sum of the
    collision spheres' 4/3 pi r^3 and their volume-weighted pose positions; and whether
    every collision has collide and category bitmasks 0."""
    out = {}
    for link in ET.parse(path).getroot().iter("link"):
        V, moment, inert = 0.0, np.zeros(3), True
        for c in link.findall("collision"):
            r = float(c.find("geometry/sphere/radius").text)
            V_k = 4.0 / 3.0 * np.pi * r**3
            V += V_k
            moment += V_k * np.array(c.find("pose").text.split()[:3], dtype=float)
            inert &= all(c.find(f"surface/contact/{m}").text == "0"
                         for m in ("collide_bitmask", "category_bitmask"))
        if V > 0:
            out[link.get("name")] = (V, moment / V, inert)
    return out


@pytest.mark.parametrize("name", MODELS)
def test_each_link_gets_one_sphere_of_its_volume_that_collides_with_nothing(name, tmp_path):
    uvms = models.uvms(name)
    path = export_model(uvms, "gz-sdf", tmp_path / "m.sdf").path
    volumes = _gz_volumes(path)
    expected = {row.name: row for row in uvms.bodies if row.volume > 0}
    assert set(volumes) == set(expected)
    for link, (V, c, inert) in volumes.items():
        assert inert
        assert V == pytest.approx(expected[link].volume, rel=1e-14)
        np.testing.assert_allclose(c, expected[link].center_of_buoyancy_L, rtol=0, atol=1e-15)
    root = ET.parse(path).getroot()
    assert all(c.get("name", "").endswith("_buoyancy") for c in root.iter("collision"))


def test_the_papers_model_comes_back_with_its_own_restoring_forces(tmp_path, rng):
    uvms = models.uvms()
    back = _read_back(export_model(uvms, "gz-sdf", tmp_path / "p.sdf").path)
    q = uvms.integrate(uvms.neutral(), rng.normal(size=uvms.nv))
    g = uvms.restoring_forces(q)
    np.testing.assert_allclose(back.restoring_forces(q), g, rtol=0, atol=1e-12 * np.abs(g).max())


def test_a_massless_link_is_reported_lost(tmp_path):
    """The paper's elbow_link has no mass: an explicit <inertial> of mass 0 (SDFormat
    makes a link without one 1 kg), named in the report's lost list."""
    result = export_model(models.uvms(), "gz-sdf", tmp_path / "p.sdf")
    elbow = next(x for x in ET.parse(result.path).getroot().iter("link")
                 if x.get("name") == "elbow_link")
    assert float(elbow.find("inertial/mass").text) == 0.0
    assert any(item.startswith("massless links ['elbow_link']")
               for item in result.report["lost"])
    bluerov = export_model(models.uvms("bluerov2_heavy_alpha5"), "gz-sdf", tmp_path / "b.sdf")
    assert not any("massless" in item for item in bluerov.report["lost"])


def test_thrusters_come_back_from_the_gz_thruster_systems(tmp_path, rng):
    uvms = models.uvms("bluerov2_heavy_alpha5")
    result = export_model(uvms, "gz-sdf", tmp_path / "t.sdf")
    back = _read_back(result.path)
    q = uvms.integrate(uvms.neutral(), rng.normal(size=uvms.nv))
    np.testing.assert_allclose(back.thruster_matrix(q), uvms.thruster_matrix(q), rtol=0,
                               atol=1e-12)
    plugins = [p for p in ET.parse(result.path).getroot().iter("plugin")
               if p.get("name") == "gz::sim::systems::Thruster"]
    assert len(plugins) == len(uvms.thrusters) == 8
    for mine, theirs, plugin, entry in zip(uvms.thrusters, back.thrusters, plugins,
                                           result.report["thrusters"]):
        c, f = np.array(mine.curve.command), np.array(mine.curve.thrust)
        assert (theirs.min_thrust_cmd, theirs.max_thrust_cmd) == (f[0], f[-1])
        # gz's force mode: the command f gives the force f; the round trip's thrust at the
        # curve's points is the curve's
        np.testing.assert_allclose(theirs.force(mine.force(c)), f, rtol=0, atol=1e-12)
        # the coefficient: K = C_T rho D^4, the least-squares f = K |c| c (independent)
        K = np.linalg.lstsq((np.abs(c) * c)[:, None], f, rcond=None)[0][0]
        Ct, D = (float(plugin.find(t).text) for t in ("thrust_coefficient",
                                                       "propeller_diameter"))
        assert Ct * float(plugin.find("fluid_density").text) * D**4 == pytest.approx(K, 1e-12)
        assert plugin.find("use_angvel_cmd") is None  # gz's default: the force mode
        assert plugin.find("velocity_control").text == "true"
        diff = np.abs(K * np.abs(c) * c - f).max()  # what use_angvel_cmd would give
        assert entry["use_angvel_cmd law K|c|c vs the curve: max |diff| [N]"] == pytest.approx(
            diff, 1e-12)
        assert diff > 1.0  # the T200 curve is not one odd quadratic
    assert "## Thrusters\n\n- thruster1: mode: force command" in result.report_md.read_text()


def test_a_quadratic_curve_has_its_own_coefficient():
    from uvms_pin.readers.thrusters import ThrustCurve, ThrusterSpec

    c = np.linspace(-2.0, 2.0, 9)
    spec = ThrusterSpec("t", "base", (0.0, 0.0, 0.0), (1.0, 0.0, 0.0), -2.0, 2.0,
                        ThrustCurve(tuple(c), tuple(3.5 * np.abs(c) * c)))
    assert quadratic_coefficient(spec) == pytest.approx(3.5, rel=1e-15)


def test_use_angvel_cmd_is_refused_by_name(tmp_path):
    path = export_model(models.uvms("bluerov2_heavy_alpha5"), "gz-sdf", tmp_path / "t.sdf").path
    path.write_text(path.read_text().replace("<velocity_control>", "<use_angvel_cmd>true"
                                             "</use_angvel_cmd><velocity_control>", 1))
    with pytest.raises(URDFError, match="<use_angvel_cmd> true") as info:
        UVMS.from_urdf(path)
    assert "\n" not in str(info.value)


@pytest.mark.parametrize(("target", "collisions", "message"), [
    ("uuv-urdf", "source", "only the gz-sdf target takes it"),
    ("gz-sdf", "none", r"collisions 'none' is not one of \['buoyancy', 'source'\]"),
])
def test_a_wrong_collisions_option_is_one_line_error(target, collisions, message, tmp_path):
    with pytest.raises(ExportModelError, match=message):
        export_model(models.uvms(), target, tmp_path / "m.x", collisions=collisions)
    assert not list(tmp_path.iterdir())


def test_a_link_posed_off_its_joint_is_refused(tmp_path):
    path = export_model(models.uvms(), "gz-sdf", tmp_path / "p.sdf").path
    text = path.read_text().replace('<pose relative_to="shoulder_rotate">0 0 0 0 0 0',
                                    '<pose relative_to="shoulder_rotate">0.1 0 0 0 0 0', 1)
    path.write_text(text)
    with pytest.raises(URDFError, match="<link name='shoulder_link'>: its <pose> must be the "
                                        "identity relative_to 'shoulder_rotate'"):
        UVMS.from_urdf(path)


# --------------------------------------------------------------- the SDFormat schema
TYPES_XSD = r"""<xsd:schema xmlns:xsd='http://www.w3.org/2001/XMLSchema'>
  <xsd:simpleType name='vector3'><xsd:restriction base='xsd:string'>
    <xsd:pattern value='\s*(\S+\s+){2}\S+\s*'/></xsd:restriction></xsd:simpleType>
  <xsd:simpleType name='vector2d'><xsd:restriction base='xsd:string'>
    <xsd:pattern value='\s*\S+\s+\S+\s*'/></xsd:restriction></xsd:simpleType>
  <xsd:simpleType name='color'><xsd:restriction base='xsd:string'>
    <xsd:pattern value='\s*(\S+\s+){3}\S+\s*'/></xsd:restriction></xsd:simpleType>
  <xsd:simpleType name='pose'><xsd:restriction base='xsd:string'>
    <xsd:pattern value='\s*(\S+\s+){5}\S+\s*'/></xsd:restriction></xsd:simpleType>
  <xsd:simpleType name='time'><xsd:restriction base='xsd:string'>
    <xsd:pattern value='\s*\S+(\s+\S+)?\s*'/></xsd:restriction></xsd:simpleType>
</xsd:schema>"""
"""The five simple types Debian's schema files name but do not ship (types.xsd), written
here: n whitespace-separated values each."""

MODEL_ROOT_XSD = """<xsd:schema xmlns:xsd='http://www.w3.org/2001/XMLSchema'>
  <xsd:include schemaLocation='model.xsd'/>
  <xsd:element name='sdf'><xsd:complexType><xsd:sequence><xsd:element ref='model'/>
  </xsd:sequence><xsd:attribute name='version' type='xsd:string' use='required'/>
  </xsd:complexType></xsd:element></xsd:schema>"""
"""An ``<sdf version>`` holding one model (the shipped root.xsd also includes world.xsd,
whose state.xsd declares a second global ``model``, which libxml2 refuses)."""


@pytest.fixture(scope="module")
def sdf_schema(tmp_path_factory):
    """Debian's SDFormat 1.9 schema, its includes made local (not copied into the repo)."""
    etree = pytest.importorskip("lxml.etree")
    if not (SDF_1_9 / "model.xsd").is_file():
        reason = "Debian's sdformat-sdf is not installed (apt-get install sdformat-sdf)"
        if os.environ.get("UVMS_REQUIRE_SDF_SCHEMA") == "1":  # .ci/run installs it
            pytest.fail(reason)
        pytest.skip(reason)
    folder = tmp_path_factory.mktemp("sdf_schema")
    names = set()
    for xsd in SDF_1_9.glob("*.xsd"):
        text = xsd.read_text().replace("http://sdformat.org/schemas/", "")
        names |= set(re.findall(r"schemaLocation='([^']+)'", text))
        (folder / xsd.name).write_text(text)
    (folder / "types.xsd").write_text(TYPES_XSD)
    for name in sorted(n for n in names if not (folder / n).exists()):  # navsat.xsd
        (folder / name).write_text("<xsd:schema xmlns:xsd='http://www.w3.org/2001/XMLSchema'>"
                                   f"<xsd:element name='{name[:-4]}'/></xsd:schema>")
    (folder / "root_model.xsd").write_text(MODEL_ROOT_XSD)
    return etree, etree.XMLSchema(etree.parse(str(folder / "root_model.xsd")))


def _validate(sdf_schema, text: str) -> list[str]:
    """The schema's errors; the values of ``<pose>`` outside ``<inertial>`` are removed first:
    the shipped pose.xsd declares that ``<pose>`` (value and ``relative_to``) empty, a
    defect of its generator, so its values are checked by reading the file back instead."""
    etree, schema = sdf_schema
    doc = etree.fromstring(text.encode())
    for parent in doc.iter():
        if parent.tag != "inertial":
            for pose in parent.findall("pose"):
                pose.text = None
    schema.validate(doc)
    return [f"{e.line}: {e.message}" for e in schema.error_log]


def _sdformat_check():
    """``ign sdf -k`` (Debian's ignition-tools with libsdformat-dev's ``sdf`` command,
    SDFormat 12.3), or a skip (a failure under UVMS_REQUIRE_SDF_SCHEMA=1)."""
    ign = shutil.which("ign")
    found = ign is not None and subprocess.run(
        [ign, "sdf", "--help"], capture_output=True, text=True).returncode == 0
    if not found:
        reason = ("Debian's SDFormat checker is not installed "
                  "(apt-get install ignition-tools libsdformat-dev)")
        if os.environ.get("UVMS_REQUIRE_SDF_SCHEMA") == "1":  # .ci/run installs it
            pytest.fail(reason)
        pytest.skip(reason)
    return lambda path: subprocess.run([ign, "sdf", "-k", str(path)], capture_output=True,
                                       text=True, timeout=60)


@pytest.mark.parametrize(("name", "collisions"), [(m, "buoyancy") for m in MODELS]
                         + [("bluerov2_heavy_alpha5", "source")])
def test_gz_sdf_check_says_the_exported_sdf_is_valid(name, collisions, tmp_path):
    check = _sdformat_check()
    path = export_model(models.uvms(name), "gz-sdf", tmp_path / "m.sdf",
                        collisions=collisions).path
    result = check(path)
    assert result.returncode == 0 and "Valid." in result.stdout, result.stdout + result.stderr


def test_gz_sdf_check_refuses_a_damaged_sdf(tmp_path):
    check = _sdformat_check()
    path = export_model(models.uvms("bluerov2_heavy_alpha5"), "gz-sdf", tmp_path / "m.sdf").path
    bad = tmp_path / "bad.sdf"
    bad.write_text(re.sub(r"<mass>[^<]*</mass>", "<mass>heavy</mass>", path.read_text()))
    assert check(bad).returncode != 0


@pytest.mark.parametrize(("name", "collisions"), [(m, "buoyancy") for m in MODELS]
                         + [("bluerov2_heavy_alpha5", "source")])
def test_the_sdf_validates_against_the_sdformat_schema(name, collisions, tmp_path,
                                                        sdf_schema):
    path = export_model(models.uvms(name), "gz-sdf", tmp_path / "m.sdf",
                        collisions=collisions).path
    assert _validate(sdf_schema, path.read_text()) == []


def test_the_schema_check_can_fail(tmp_path, sdf_schema):
    text = export_model(models.uvms(), "gz-sdf", tmp_path / "m.sdf").path.read_text()
    assert any("masss" in e for e in _validate(sdf_schema, text.replace("mass>", "masss>")))
    assert _validate(sdf_schema, text.replace("<size>0.7 0.5 0.5</size>", "<size>0.7</size>"))


@pytest.mark.parametrize(("text", "message"), [
    ("<sdf version='1.9'><world name='w'/></sdf>", "needs the root <sdf> with one <model>"),
    ("<sdf version='1.9'><model name='m'><include/><link name='a'/></model></sdf>",
     "<model name='m'>: <include> is not read"),
    ("<sdf version='1.9'><model name='m'><link name='a'><pose>1 2</pose></link></model></sdf>",
     "<link name='a'> <pose>: needs 6 numbers"),
    ("<sdf version='1.9'><model name='m'><link name='a'/><plugin name='x' filename='y'/>"
     "</model></sdf>", "is not one of the gz systems read"),
])
def test_sdf_this_reader_does_not_take_is_one_line_error(text, message, tmp_path):
    path = tmp_path / "bad.sdf"
    path.write_text(text)
    with pytest.raises(URDFError, match=message) as info:
        UVMS.from_urdf(path)
    assert "\n" not in str(info.value)


def test_a_mesh_collision_under_gz_buoyancy_is_read_with_a_warning():
    """gz puts a mesh's buoyancy at the collision's pose, this project at its centroid."""
    from uvms_pin.errors import HydroModelWarning
    from uvms_pin.readers.sdf_source import sdf_to_urdf_text

    text = ("<sdf version='1.9'><model name='m'><link name='hull'><collision name='c'>"
            "<geometry><mesh><uri>hull.stl</uri></mesh></geometry></collision></link>"
            "<plugin filename='gz-sim-buoyancy-system' name='gz::sim::systems::Buoyancy'>"
            "<uniform_fluid_density>1000</uniform_fluid_density></plugin></model></sdf>")
    with pytest.warns(HydroModelWarning, match="link 'hull': a mesh collision's buoyancy acts "
                                               "at its centroid here"):
        sdf_to_urdf_text(text, "m.sdf")
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no Buoyancy system: no warning
        sdf_to_urdf_text(re.sub("<plugin.*</plugin>", "", text), "m.sdf")


def test_a_massless_link_is_written_with_mass_0_and_read_back_massless(tmp_path):
    path = export_model(models.uvms(None), "gz-sdf", tmp_path / "m.sdf").path
    root = ET.fromstring(path.read_text())
    elbow = next(link for link in root.iter("link") if link.get("name") == "elbow_link")
    assert float(elbow.find("inertial/mass").text) == 0.0  # not SDFormat's default 1 kg
    back = UVMS.from_urdf(path)
    assert back.description.links["elbow_link"].mass == 0.0


def test_a_link_without_inertial_is_read_as_sdformat_defaults_it(tmp_path):
    path = export_model(models.uvms(None), "gz-sdf", tmp_path / "m.sdf").path
    text = path.read_text()
    start = text.index("<link name=\"elbow_link\">")
    end = text.index("</link>", start)
    link = text[start:end]
    bare = link[:link.index("<inertial>")] + link[link.index("</inertial>") + len("</inertial>"):]
    path.write_text(text[:start] + bare + text[end:])
    spec = UVMS.from_urdf(path).description.links["elbow_link"]
    assert spec.mass == 1.0 and np.allclose(spec.inertia_L, np.eye(3))


def test_a_urdf_limit_without_bounds_keeps_urdfdoms_zero_bounds(tmp_path):
    """urdfdom reads an absent lower/upper as 0 (a revolute joint locked at 0), SDFormat
    as -/+1e16: the export writes the 0s, so the joint comes back locked, not free."""
    text = bundled_urdf_path().read_text()
    line = '<limit lower="-1.0471975511965976" upper="1.0471975511965976" effort="200.0"'
    assert text.count(line) == 1
    source = UVMS.from_urdf_text(text.replace(line, '<limit effort="200.0"'))
    path = export_model(source, "gz-sdf", tmp_path / "m.sdf").path
    back = UVMS.from_urdf(path)
    assert back.nv == source.nv and back.joint_names == source.joint_names
