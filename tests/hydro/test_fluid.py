"""hydrodynamics.fluid.Fluid: stored types, named fields, equality, hash, with_current."""

from __future__ import annotations

import numpy as np
import pytest

from hydrodynamics import Fluid
from hydrodynamics.errors import HydrodynamicsError


def _message(fn, *args, **kwargs) -> str:
    with pytest.raises(HydrodynamicsError) as err:
        fn(*args, **kwargs)
    return str(err.value)


# --------------------------------------------------------------------- Fluid
def test_fluid_stores_converted_values_and_names_its_fields():
    fluid = Fluid(rho=1000, g=9, current=[1, 0, 0])
    assert type(fluid.rho) is float and type(fluid.g) is float
    assert isinstance(fluid.current, np.ndarray) and fluid.current.dtype == np.float64
    assert _message(Fluid, rho=-1.0) == "Fluid: rho (fluid density) must be finite and > 0, " \
                                        "got -1.0"
    assert _message(Fluid, g=-1.0) == "Fluid: g (gravity) must be finite and >= 0, got -1.0"
    assert _message(Fluid, current=(0.0, np.nan, 0.0)) == (
        "Fluid: current (v_c_W) must be finite, got [0.0, nan, 0.0]")


def test_with_current_keeps_the_density_and_gravity():
    fluid = Fluid(rho=1000.0, g=9.81).with_current((0.2, -0.1, 0.0))
    assert (fluid.rho, fluid.g) == (1000.0, 9.81)
    np.testing.assert_array_equal(fluid.current, [0.2, -0.1, 0.0])


def test_fluid_hash_follows_its_value():
    assert hash(Fluid(current=(0.1, 0.0, 0.0))) == hash(Fluid(current=[0.1, 0, 0]))
    assert len({hash(Fluid()), hash(Fluid(rho=1000.0)), hash(Fluid(g=9.81)),
                hash(Fluid(current=(0.1, 0.0, 0.0)))}) == 4


def test_fluid_equality_compares_every_field():
    base = Fluid(rho=1025.0, g=9.8, current=(0.1, 0.0, 0.0))
    assert base == Fluid(rho=1025.0, g=9.8, current=(0.1, 0.0, 0.0))
    assert base != Fluid(rho=1000.0, g=9.8, current=(0.1, 0.0, 0.0))
    assert base != Fluid(rho=1025.0, g=9.81, current=(0.1, 0.0, 0.0))
    assert base != Fluid(rho=1025.0, g=9.8, current=(0.2, 0.0, 0.0))
    assert base != Fluid(rho=1000.0, g=9.81, current=(0.1, 0.0, 0.0))
    assert hash(base) == hash(Fluid(rho=1025.0, g=9.8, current=(0.1, 0.0, 0.0)))
