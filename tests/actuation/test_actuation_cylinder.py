"""HydraulicCylinder: lengths, areas, pressures, flows and validation."""

import math

import numpy as np
import pytest

from uvms_pin import UVMSError
from uvms_pin.actuation import ActuationError, HydraulicCylinder


def test_lengths_and_areas_of_a_single_rod_cylinder():
    c = HydraulicCylinder(bore=0.032, rod=0.016, stroke=0.09, dead_length=0.1)
    assert c.retracted_length == pytest.approx(0.19)
    assert c.extended_length == pytest.approx(0.28)
    assert c.extended_length < 2.0 * c.retracted_length
    assert c.push_area == pytest.approx(math.pi * 0.032**2 / 4)
    assert c.pull_area == pytest.approx(math.pi * (0.032**2 - 0.016**2) / 4)
    assert c.swept_volume == pytest.approx(c.push_area * 0.09)


def test_through_rod_cylinder_has_the_annulus_on_both_sides():
    c = HydraulicCylinder(bore=0.025, rod=0.016, stroke=0.04, dead_length=0.07, rod_sides=2)
    assert c.push_area == pytest.approx(c.pull_area)
    assert c.push_area == pytest.approx(math.pi * (0.025**2 - 0.016**2) / 4)


def test_pressure_uses_cap_side_for_push_and_annulus_for_pull():
    c = HydraulicCylinder(bore=0.04, rod=0.02, stroke=0.1, dead_length=0.1)
    np.testing.assert_allclose(c.pressure([1000.0, -1000.0, 0.0]),
                               [1000.0 / (math.pi * 0.04**2 / 4),
                                1000.0 / (math.pi * (0.04**2 - 0.02**2) / 4), 0.0])
    push, pull = c.force_capacity(10e6)
    assert push == pytest.approx(10e6 * c.push_area)
    assert pull == pytest.approx(10e6 * c.pull_area)
    assert pull < push


def test_pressure_times_flow_is_mechanical_power(rng):
    c = HydraulicCylinder(bore=0.025, rod=0.012, stroke=0.1, dead_length=0.08)
    force = rng.normal(scale=2000.0, size=200)
    rate = rng.normal(scale=0.05, size=200)
    power = c.pressure(force) * c.flow(force, rate)
    np.testing.assert_allclose(power, force * rate, rtol=1e-12, atol=1e-12)
    # the flow goes into the pressurized chamber when the cylinder does work on the load
    assert np.all(c.flow(force, rate)[force * rate > 0] > 0)


@pytest.mark.parametrize("kwargs, words", [
    (dict(bore=0.02, rod=0.02, stroke=0.1, dead_length=0.1), "smaller than the bore"),
    (dict(bore=0.02, rod=0.01, stroke=-0.1, dead_length=0.1), "stroke"),
    (dict(bore=0.02, rod=0.01, stroke=0.1, dead_length=0.0), "dead_length"),
    (dict(bore="wide", rod=0.01, stroke=0.1, dead_length=0.1), "bore"),
    (dict(bore=0.02, rod=0.01, stroke=0.1, dead_length=0.1, rod_sides=3), "rod_sides"),
    (dict(bore=0.02, rod=0.01, stroke=math.nan, dead_length=0.1), "stroke"),
])
def test_invalid_cylinders_raise_the_project_error(kwargs, words):
    with pytest.raises(ActuationError, match=words) as info:
        HydraulicCylinder(name="lift cylinder", **kwargs)
    assert isinstance(info.value, UVMSError) and isinstance(info.value, ValueError)
    assert "lift cylinder" in str(info.value)
