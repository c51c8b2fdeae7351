"""Regression tests: the model simulated is the one the file describes (issue 12).

Each test failed on the code before the robustness work: the project's reader took
numbers urdfdom refuses (urdfdom then dropped the element, so Pinocchio had mass or
inertia 0 while ``uvms info`` and the Kane path had the file's), defaulted missing
inertia entries to 0, and let values overflow at load.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

from uvms_pin import UVMS
from uvms_pin.errors import HydroModelError, URDFError, URDFStructureError
from uvms_pin.kane import KaneUVMS

ARM6 = (Path(__file__).resolve().parent.parent / "data" / "arm6.urdf").read_text()
BASE_INERTIA = '<inertia ixx="1.6" ixy="0.02" ixz="-0.01" iyy="2.4" iyz="0.03" izz="2.9"/>'

_PROBE = """<robot name="probe"><link name="base"><inertial><mass value="{value}"/>
<inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link></robot>"""


def _urdfdom_reads(text: str) -> bool:
    """True when urdfdom (through Pinocchio) keeps a mass written as ``text``."""
    model = pin.buildModelFromXML(_PROBE.format(value=text))
    return float(model.inertias[0].mass) != 0.0


_GRAMMAR_CORNERS = [
    " 1", "1 ", " 1 ", "+1", "1e3", "1E3", ".5", "5.", "+.5e-3", "00012", "\t1", "1e-0",
    "0x10", "1_0", "\u0661", "\uff11", "1,5", "", " ", "inf", "nan", "Infinity", "1e400",
    "1e", "1e+", "e3", ".", "1.5.", "1d3", "0x1p3", "1e3.5", "\u00a01", "1\t",
]


@pytest.mark.parametrize("text", _GRAMMAR_CORNERS)
def test_reader_accepts_exactly_the_numbers_urdfdom_accepts(text):
    from uvms_pin.readers import parse_description, parse_urdf_text

    escaped = text.replace("\t", "&#9;")
    try:
        parse_description(parse_urdf_text(_PROBE.format(value=escaped)))
        ours = True
    except URDFStructureError as exc:
        assert "link 'base'" in str(exc) and "mass" in str(exc)
        ours = False
    assert ours == _urdfdom_reads(escaped), repr(text)


@pytest.mark.parametrize("text", _GRAMMAR_CORNERS)
def test_vector_pieces_follow_the_same_grammar(text):
    from uvms_pin.readers.numbers import NumberSyntaxError, parse_double, parse_vector

    try:
        expected = parse_double(text)
    except NumberSyntaxError:
        expected = None
    if expected is None or text.strip() == "" or text != text.lstrip(" "):
        return
    np.testing.assert_array_equal(parse_vector(f"0  {text} 2", 3), [0.0, expected, 2.0])
    with pytest.raises(NumberSyntaxError, match="numbers, 3 expected"):
        parse_vector(f"0 {text}", 3)


def test_vector_is_split_at_spaces_only():
    from uvms_pin.readers.numbers import NumberSyntaxError, parse_vector

    np.testing.assert_array_equal(parse_vector("\t1  2 3", 3), [1.0, 2.0, 3.0])
    with pytest.raises(NumberSyntaxError):
        parse_vector("1\t2 3", 3)  # urdfdom: piece '1\t2' is not a number


def _both_refuse(tmp_path, text: str, error: type[URDFError], match: str) -> None:
    path = tmp_path / "model.urdf"
    path.write_text(text)
    for cls in (UVMS, KaneUVMS):
        with pytest.raises(error, match=match):
            cls.from_urdf(path)


def test_missing_inertia_entry_is_refused_not_zero(tmp_path):
    # before: description kept ixy = 0 and I = diag(1.6, 2.4, 2.9); urdfdom dropped the
    # inertia (0); roll acceleration 50.3 from UVMS and 5.9 from the Kane path
    text = ARM6.replace(BASE_INERTIA, BASE_INERTIA.replace('ixy="0.02" ', ""))
    _both_refuse(tmp_path, text, URDFStructureError, r"link 'base'.*lacks ixy")


@pytest.mark.parametrize("mass", [" 40.0 ", "40.0 ", "4_0", "\u0664\u0660", "40,0"])
def test_mass_text_urdfdom_refuses_is_refused(tmp_path, mass):
    text = ARM6.replace('<mass value="40.0"/>', f'<mass value="{mass}"/>')
    _both_refuse(tmp_path, text, URDFStructureError, r"link 'base'.*mass must be a number")


@pytest.mark.parametrize(
    ("old", "new", "error", "match"),
    [
        ('<box size="0.6 0.4 0.3"/>', '<box size="1e120 0.4 0.3"/>', URDFStructureError,
         r"link 'base'.*lx must lie in"),
        ('<mass value="40.0"/>', '<mass value="1e308"/>', URDFStructureError,
         r"link 'base'.*mass .* exceeds the limit"),
        ('<origin xyz="0.3 0 -0.15"', '<origin xyz="1e300 0 -0.15"', URDFStructureError,
         r"joint 'j1'.*origin xyz .* exceeds the limit"),
        ('<cylinder radius="0.05" length="0.12"/>', '<cylinder radius="1e308" length="0.12"/>',
         URDFStructureError, r"link 'l1'.*radius must lie in"),
        ('<center_of_buoyancy xyz="0 0 0.02"/>', '<center_of_buoyancy xyz="-1e308 0 0.02"/>',
         HydroModelError, r"link 'base'.*center_of_buoyancy .* exceeds the limit"),
        ('<axis xyz="0 1 0"/>', '<axis xyz="0 -1e308 1"/>', URDFStructureError,
         r"joint 'j2'.*axis .* is longer than the limit"),
    ],
)
def test_values_that_overflow_are_refused_at_load(tmp_path, old, new, error, match):
    assert old in ARM6
    _both_refuse(tmp_path, ARM6.replace(old, new, 1), error, match)


@pytest.mark.parametrize(
    ("old", "new", "match"),
    [
        # urdfdom refuses a <limit> without effort; the Kane path used to load it
        ('effort="100" velocity="2"/></joint>\n  <joint name="j2"',
         'velocity="2"/></joint>\n  <joint name="j2"', r"joint 'j1'.*limit effort is missing"),
        # urdfdom reads only the first <inertial>; the second one was silently ignored
        ("<inertial><origin xyz=\"0 0 0.06\"/>",
         '<inertial><mass value="9"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" '
         'izz="1"/></inertial><inertial><origin xyz="0 0 0.06"/>',
         r"link 'l1'.*2 <inertial> elements"),
        ('<limit lower="-2.5" upper="2.5" effort="100"', '<limit lower="-2.5" upper="2.5" '
         'effort="-1"', r"joint 'j1'.*effort must be >= 0"),
    ],
)
def test_what_one_parser_reads_differently_is_refused(tmp_path, old, new, match):
    assert old in ARM6
    _both_refuse(tmp_path, ARM6.replace(old, new, 1), URDFStructureError, match)


def test_pinocchio_model_that_differs_from_the_description_is_refused():
    from uvms_pin.model.consistency import check_pinocchio_model

    uvms = UVMS.from_urdf_text(ARM6)
    desc = uvms.description
    link = desc.links["l3"]
    changed = dataclasses.replace(
        desc, links={**desc.links, "l3": dataclasses.replace(link, mass=link.mass * 1.5)}
    )
    with pytest.raises(URDFStructureError,
                       match=r"joint 'j3' \(links l3\).*mass \[kg\] is 1 in Pinocchio, 1.5"):
        check_pinocchio_model(changed, uvms.model, {})
    joint = desc.joints["j2"]
    moved = dataclasses.replace(
        desc, joints={**desc.joints, "j2": dataclasses.replace(joint, xyz=joint.xyz + 1e-6)}
    )
    with pytest.raises(URDFStructureError, match=r"joint 'j2'.*origin xyz"):
        check_pinocchio_model(moved, uvms.model, {})


def test_lumped_bodies_match_pinocchio_after_fixed_and_locked_joints():
    from uvms_pin.model.consistency import expected_bodies

    uvms = UVMS.from_urdf()  # the claw is locked, the jaw mount is fixed
    _, bodies, _ = expected_bodies(uvms.description, uvms.locked_joints)
    wrist = bodies["wrist_rotate"]
    assert len(wrist.links) >= 2
    inertia = uvms.model.inertias[uvms.model.getJointId("wrist_rotate")]
    np.testing.assert_allclose(inertia.mass, wrist.mass, rtol=1e-12)
    np.testing.assert_allclose(inertia.lever, wrist.com, rtol=1e-9, atol=1e-15)
    np.testing.assert_allclose(inertia.inertia, wrist.inertia_c, rtol=1e-9, atol=1e-15)


def test_kane_reading_that_differs_from_the_description_is_refused():
    from uvms_pin.kane.consistency import check_link

    spec = UVMS.from_urdf_text(ARM6).description.links["l2"]
    with pytest.raises(URDFStructureError, match=r"link 'l2'.*mass \[kg\] is 0 \(yourdfpy\)"):
        check_link("arm6.urdf", spec, 0.0, spec.com_L, spec.inertia_L, (), False)


@pytest.mark.cli
def test_info_prints_the_simulated_bodies(capsys):
    from uvms_pin.cli import main

    assert main(["info"]) == 0
    out = capsys.readouterr().out
    assert "rigid bodies as simulated" in out
    model = UVMS.from_urdf().model
    for jid in range(1, model.njoints):
        assert f"{model.inertias[jid].mass:>10.4g}" in out


def test_visual_reader_uses_the_same_grammar():
    # before: the viewer read rgba "0.5 0.5 0.5 \u0661" (an Arabic-Indic one) as alpha 1;
    # urdfdom refuses the color
    from uvms_pin.viz.errors import VisualizationError
    from uvms_pin.viz.visuals import link_visuals

    text = ARM6.replace(
        "<robot name=\"arm6\">",
        '<robot name="arm6"><material name="grey"><color rgba="0.5 0.5 0.5 \u0661"/></material>',
    )
    uvms = UVMS.from_urdf_text(text)
    with pytest.raises(VisualizationError, match=r"color rgba must be 4 numbers"):
        link_visuals(uvms.description)


@pytest.mark.parametrize(
    "make",
    [
        lambda: __import__("hydrodynamics").Cuboid((1e120, 0.4, 0.3)),
        lambda: __import__("hydrodynamics").Cuboid((1e-7, 0.4, 0.3)),
        lambda: __import__("hydrodynamics").Cylinder(1e308, 0.1),
        lambda: __import__("hydrodynamics").Sphere(2e6),
        lambda: __import__("hydrodynamics").HydroOverride(volume=1e300),
        lambda: __import__("hydrodynamics").HydroOverride(added_mass=np.eye(6) * 1e300),
    ],
)
def test_hydrodynamic_parameters_that_overflow_are_refused(make):
    # before: a 1e120 m box had volume inf, a 1e308 m cylinder raised OverflowError
    from hydrodynamics import HydrodynamicsError

    with pytest.raises(HydrodynamicsError, match="must lie in|must not exceed"):
        make()
