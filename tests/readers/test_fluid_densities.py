"""The file's density: which blocks decide it, what is reported, and the user's override.

gz-sim's Hydrodynamics system never uses ``<water_density>`` for a force (read into a
variable nothing used at gazebosim/gz-sim 57e28a00^, src/systems/hydrodynamics/
Hydrodynamics.cc:296, removed by 57e28a00); UUV Simulator's fin plugin's
``<liftdrag><fluid_density>`` is the fin's lift and drag model's (LiftDragModel.cc:175-184).
"""

from __future__ import annotations

import re
import warnings

import pytest

from hydrodynamics import Fluid
from uvms_pin import UVMS
from uvms_pin.errors import HydroModelError, HydroModelWarning
from uvms_pin.kane import KaneUVMS
from uvms_pin.readers import parse_urdf_text, read_hydro_parameters

from helpers import box, joint, link, robot

UUV_1028 = ('<gazebo><plugin name="uuv_plugin" filename="libuuv_underwater_object_ros_plugin.so">'
            "<fluid_density>1028</fluid_density><link name=\"body\"><volume>0.02</volume>"
            "</link></plugin></gazebo>")
GZ_BUOYANCY_1000 = ('<gazebo><plugin filename="gz-sim-buoyancy-system" '
                    'name="gz::sim::systems::Buoyancy"><uniform_fluid_density>1000'
                    "</uniform_fluid_density></plugin></gazebo>")


def gz_hydro(link_name: str, density: float) -> str:
    return ('<gazebo><plugin filename="gz-sim-hydrodynamics-system" '
            f'name="gz::sim::systems::Hydrodynamics"><link_name>{link_name}</link_name>'
            f"<xU>-1</xU><water_density>{density:g}</water_density></plugin></gazebo>")


def fin(filename: str) -> str:
    return (f'<gazebo><plugin name="fin0" filename="{filename}"><link_name>body</link_name>'
            "<liftdrag><type>Twodlinear</type><fluid_density>1000</fluid_density>"
            "<area>0.0064</area></liftdrag></plugin></gazebo>")


@pytest.mark.parametrize("filename", ["libuuv_fin_ros_plugin.so", "libuuv_fin_plugin.so",
                                      "uuv_fin_ros_plugin", "libuuv_thruster_ros_plugin.so"])
def test_fin_and_thruster_plugins_take_no_part_in_the_density(filename):
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        params = read_hydro_parameters(parse_urdf_text(robot(link("body", box()), UUV_1028,
                                                             fin(filename))))
    assert params.fluid.rho == 1028.0 and params.fluid.conflict is None
    assert params.blocks == ("<gazebo><plugin filename='libuuv_underwater_object_ros_plugin.so'"
                             " name='uuv_plugin'>",)


def test_other_uuv_plugins_with_a_density_still_look_hydrodynamic():
    with pytest.raises(HydroModelError, match=r"libuuv_finned_plugin.so'.*looks hydrodynamic"):
        UVMS.from_urdf_text(robot(link("body", box()), fin("libuuv_finned_plugin.so")))


def test_water_density_that_disagrees_is_reported_not_refused():
    text = robot(link("body", box()), GZ_BUOYANCY_1000, gz_hydro("body", 1025.0))
    with pytest.warns(HydroModelWarning, match=r"gz block <water_density> 1025 kg/m\^3 disagrees "
                                               r"with the file's density 1000 kg/m\^3 \(gz "
                                               r"block <uniform_fluid_density>\); read, no "
                                               r"effect"):
        uvms = UVMS.from_urdf_text(text)
    assert uvms.fluid.rho == 1000.0
    hint = uvms.description.hydro_parameters.links["body"].hints["water_density"]
    assert hint.startswith("water_density 1025 kg/m^3 (gz-sim never uses it")


def test_water_density_alone_is_the_density_and_agreeing_says_nothing():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        alone = UVMS.from_urdf_text(robot(link("body", box()), gz_hydro("body", 1025.0)))
        agree = UVMS.from_urdf_text(robot(link("body", box()), GZ_BUOYANCY_1000,
                                          gz_hydro("body", 1000.0)))
    assert alone.fluid.rho == 1025.0
    assert alone.fluid_sources["rho"] == "gz block <water_density>"
    assert agree.fluid_sources["rho"] == "gz block <uniform_fluid_density>"


def test_densities_with_an_effect_that_disagree_need_the_users(write_urdf):
    path = write_urdf(robot(link("body", box()), UUV_1028, GZ_BUOYANCY_1000))
    for loader in (UVMS.from_urdf, KaneUVMS.from_urdf):
        with pytest.raises(HydroModelError) as info:
            loader(path)
        message = str(info.value)
        assert re.search(r"fluid densities disagree: 1028 kg/m\^3 \(UUV block <fluid_density> "
                         r"of .*uuv_plugin'>\); 1000 kg/m\^3 \(gz block <uniform_fluid_density>"
                         r" of .*Buoyancy'>\); give the density \(--rho KG_M3, or "
                         r"fluid=Fluid\(rho=\.\.\.\)\)", message), message
        assert "\n" not in message and str(path) in message
    uvms = UVMS.from_urdf(path, fluid=Fluid(rho=1010.0))
    assert uvms.fluid.rho == 1010.0
    assert uvms.fluid_sources["rho"] == (
        "given, overriding the file's 1000 kg/m^3 (gz block <uniform_fluid_density>), "
        "1028 kg/m^3 (UUV block <fluid_density>)")
    assert KaneUVMS.from_urdf(path, fluid=Fluid(rho=1010.0)).fluid.rho == 1010.0
    assert uvms.fluid.rho * uvms.bodies["body"].volume == pytest.approx(20.2)


def test_two_water_densities_alone_that_disagree_give_the_first_and_a_warning(write_urdf):
    """gz-sim never uses <water_density>: densities without effect have nothing to settle."""
    path = write_urdf(robot(link("a", box()), link("b", box()), joint("j", "a", "b"),
                            gz_hydro("a", 1000.0), gz_hydro("b", 1025.0)))
    for loader in (UVMS.from_urdf, KaneUVMS.from_urdf):
        with pytest.warns(HydroModelWarning) as record:
            system = loader(path)
        assert system.fluid.rho == 1000.0
        (message,) = {str(w.message) for w in record if "disagrees" in str(w.message)}
        assert re.search(r"gz block <water_density> 1025 kg/m\^3 disagrees with the file's "
                         r"density 1000 kg/m\^3 \(gz block <water_density>, the first of the "
                         r"file's disagreeing densities, none of which gz-sim uses\); read, no "
                         r"effect", message), message
        assert "\n" not in message
    with pytest.warns(HydroModelWarning, match="read, no effect"):
        assert UVMS.from_urdf(path, fluid=Fluid(rho=1025.0)).fluid.rho == 1025.0


def gz_hydro_current(link_name: str, current: str) -> str:
    return ('<gazebo><plugin filename="gz-sim-hydrodynamics-system" '
            f'name="gz::sim::systems::Hydrodynamics"><link_name>{link_name}</link_name>'
            f"<xU>-1</xU><default_current>{current}</default_current></plugin></gazebo>")


def test_currents_that_disagree_need_the_users_which_overrides_them_with_a_note(write_urdf):
    text = robot(link("a", box()), link("b", box()), joint("j", "a", "b"),
                 gz_hydro_current("a", "0.1 0 0"), gz_hydro_current("b", "0 0.2 0"))
    path = write_urdf(text)
    for loader in (UVMS.from_urdf, KaneUVMS.from_urdf):
        with pytest.raises(HydroModelError) as info:
            loader(path)
        message = str(info.value)
        assert re.search(r"currents disagree: \[0\.1, 0\.0, 0\.0\] m/s \(.*\); "
                         r"\[0\.0, 0\.2, 0\.0\] m/s \(.*\); give the current \(--current X Y Z, "
                         r"or fluid=Fluid\(current=\.\.\.\)\)", message), message
        assert "\n" not in message
    uvms = UVMS.from_urdf_text(text, fluid=Fluid(current=(0.1, 0.0, 0.0)))
    assert uvms.fluid.current.tolist() == [0.1, 0.0, 0.0]
    assert uvms.fluid_sources["current"].startswith("given, overriding the file's "
                                                    "[0.0, 0.2, 0.0] m/s (")
    kane = KaneUVMS.from_urdf(path, fluid=Fluid(current=(0.0, 0.0, 0.3)))
    assert kane.fluid.current.tolist() == [0.0, 0.0, 0.3]


def test_currents_that_agree_are_the_files():
    text = robot(link("a", box()), link("b", box()), joint("j", "a", "b"),
                 gz_hydro_current("a", "0.1 0 0"), gz_hydro_current("b", "0.1 0 0"))
    uvms = UVMS.from_urdf_text(text)
    assert uvms.fluid.current.tolist() == [0.1, 0.0, 0.0]
    assert "given" not in uvms.fluid_sources["current"]
