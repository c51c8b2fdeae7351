"""A Fluid's values left out keep the description's (uvms_pin.fluid_choice.fluid_over_file)."""

import numpy as np
import pytest

from hydrodynamics import SEAWATER_DENSITY, Fluid
from uvms_pin.kane import KaneUVMS
from uvms_pin.system import UVMS

BLUEROV = "bluerov2_heavy_alpha5"
"""The bundled BlueROV2 Heavy + Alpha 5: fresh water (997 kg/m^3) in its UUV block."""


def test_fluid_remembers_what_was_given():
    assert Fluid().given == frozenset()
    assert Fluid(current=(0.2, 0, 0)).given == {"current"}
    assert Fluid(rho=997.0, g=9.81).given == {"rho", "g"}
    # the laws still read the defaults of what was not given
    f = Fluid(current=(0.2, 0, 0))
    assert f.rho == SEAWATER_DENSITY and f.g == 9.8
    # equality is by value
    assert Fluid() == Fluid(rho=SEAWATER_DENSITY, g=9.8, current=(0, 0, 0))


def test_over_takes_the_given_values_and_the_base_for_the_others():
    merged = Fluid(current=(0.2, 0, 0)).over(Fluid(rho=997.0, g=9.81))
    assert merged.rho == 997.0 and merged.g == 9.81
    np.testing.assert_array_equal(merged.current, [0.2, 0, 0])
    assert merged.given == {"rho", "g", "current"}
    assert Fluid().over(Fluid()).given == frozenset()
    assert Fluid(rho=1000.0).with_current((0, 1, 0)).given == {"rho", "current"}


def test_a_current_alone_keeps_the_bundled_models_fresh_water():
    uvms = UVMS.from_urdf(BLUEROV, fluid=Fluid(current=(0.2, 0, 0)))
    assert uvms.fluid.rho == 997.0
    np.testing.assert_array_equal(uvms.fluid.current, [0.2, 0, 0])
    assert uvms.fluid_sources["current"] == "given"
    assert "fluid_density" in uvms.fluid_sources["rho"]
    assert uvms.fluid_sources["g"].startswith("default")
    kane = KaneUVMS.from_urdf(BLUEROV, fluid=Fluid(current=(0.2, 0, 0)))
    assert kane.fluid == uvms.fluid


def test_a_given_density_replaces_the_files():
    uvms = UVMS.from_urdf(BLUEROV, fluid=Fluid(rho=SEAWATER_DENSITY))
    assert uvms.fluid.rho == SEAWATER_DENSITY
    assert uvms.fluid_sources["rho"] == ("given, overriding the file's 997 kg/m^3 "
                                         "(UUV block <fluid_density>)")
    same = UVMS.from_urdf(BLUEROV, fluid=Fluid(rho=997.0))
    assert same.fluid_sources["rho"] == "given"  # nothing of the file's overridden


def test_an_empty_fluid_is_refused_as_ambiguous():
    """Fluid() once meant the defaults; with values kept it would mean no change."""
    from uvms_pin.fluid_choice import FluidError

    for load in (lambda: UVMS.from_urdf(BLUEROV, fluid=Fluid()),
                 lambda: KaneUVMS.from_urdf(BLUEROV, fluid=Fluid()),
                 lambda: UVMS.from_urdf(BLUEROV).with_options(fluid=Fluid()),
                 lambda: KaneUVMS.from_urdf(BLUEROV).with_options(fluid=Fluid())):
        with pytest.raises(FluidError, match=r"Fluid\(\) gives no value.*fluid=None"):
            load()
    assert UVMS.from_urdf(BLUEROV, fluid=None).fluid.rho == 997.0


def test_kane_with_options_keeps_the_values_not_given():
    kane = KaneUVMS.from_urdf(BLUEROV).with_options(fluid=Fluid(current=(0, 0.3, 0)))
    assert kane.fluid.rho == 997.0


def test_with_options_keeps_the_values_not_given():
    uvms = UVMS.from_urdf(BLUEROV)
    moved = uvms.with_options(fluid=Fluid(current=(0, 0.3, 0)))
    assert moved.fluid.rho == 997.0
    assert moved.fluid_sources["rho"] == uvms.fluid_sources["rho"]
    assert moved.fluid_sources["current"] == "given"
    a = moved.forward_dynamics(moved.neutral(), np.zeros(moved.nv), np.zeros(moved.nv))
    same = UVMS.from_urdf(BLUEROV, fluid=Fluid(rho=997.0, current=(0, 0.3, 0)))
    np.testing.assert_array_equal(
        a, same.forward_dynamics(same.neutral(), np.zeros(same.nv), np.zeros(same.nv)))


def test_a_bad_given_value_is_still_refused():
    from hydrodynamics import HydrodynamicsError

    with pytest.raises(HydrodynamicsError, match="rho"):
        Fluid(rho=-1.0)
