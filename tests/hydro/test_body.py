"""What mutation testing found untested in hydrodynamics/body.py (issue 19 item 6).

The link's hydrodynamic description (``PlacedShape``, ``HydroOverride``,
``HydroBody.from_shapes``) validates and normalizes what a URDF gives: every value is
stored converted (float, float64 arrays, tuples), errors name their argument exactly
(as a word: a renamed argument inside a longer word does not pass) and the link, the
bounds are inclusive (MIN/MAX_DIMENSION of hydrodynamics.shapes, MAX_ADDED_MASS_ENTRY),
a mesh needs both the volume and the added mass, the arrays a body holds are read-only,
and the lumped volumes move the center of buoyancy by their weighted mean only when
there are any (docs/mutation_survivors.md lists the mutants that remain, all equivalent).
"""

from __future__ import annotations

import re

import numpy as np
import pytest

from hydrodynamics.body import MAX_ADDED_MASS_ENTRY, HydroBody, HydroOverride, PlacedShape
from hydrodynamics.errors import HydrodynamicsError
from hydrodynamics.lumped import LumpedLoad
from hydrodynamics.shapes import MAX_DIMENSION, MIN_DIMENSION, Cuboid, Sphere

RHO = 1025.0


def _raises_naming(word: str, fn, *args, **kwargs) -> str:
    with pytest.raises(HydrodynamicsError) as err:
        fn(*args, **kwargs)
    message = str(err.value)
    assert re.search(rf"(?<![\w]){re.escape(word)}(?![\w])", message), message
    assert "\n" not in message
    return message


# ------------------------------------------------------------------ PlacedShape
def test_placed_shape_stores_float_arrays():
    placed = PlacedShape(Sphere(0.1), [[1, 0, 0], [0, 1, 0], [0, 0, 1]], [1, 2, 3])
    assert isinstance(placed.R_LS, np.ndarray) and placed.R_LS.dtype == np.float64
    assert isinstance(placed.p_LS, np.ndarray) and placed.p_LS.dtype == np.float64
    np.testing.assert_array_equal(placed.p_LS, [1.0, 2.0, 3.0])


def test_placed_shape_errors_name_the_argument():
    message = _raises_naming("PlacedShape.shape", PlacedShape, "box", np.eye(3), np.zeros(3))
    assert "must be a Shape, got 'box'" in message
    message = _raises_naming("R_LS", PlacedShape, Sphere(0.1), 2.0 * np.eye(3), np.zeros(3))
    assert message.startswith("PlacedShape: R_LS ")
    message = _raises_naming("p_LS", PlacedShape, Sphere(0.1), np.eye(3), [0.0, np.nan, 0.0])
    assert message.startswith("PlacedShape: p_LS ")


# ---------------------------------------------------------------- HydroOverride
def test_override_stores_converted_values():
    load = LumpedLoad("float", mass=1.0, volume=0.001)
    override = HydroOverride(drag_coefficient=2, volume=1, center_of_buoyancy=[0, 0, 1],
                             added_mass=np.diag([1, 1, 1, 2, 2, 2]).tolist(), lumped=[load])
    assert type(override.drag_coefficient) is float and override.drag_coefficient == 2.0
    assert type(override.volume) is float and override.volume == 1.0
    assert isinstance(override.center_of_buoyancy, np.ndarray)
    assert override.center_of_buoyancy.dtype == np.float64
    assert isinstance(override.added_mass, np.ndarray)
    assert override.added_mass.dtype == np.float64
    assert override.lumped == (load,) and isinstance(override.lumped, tuple)


def test_override_volume_bounds_are_inclusive_and_named_with_their_unit():
    for volume in (MIN_DIMENSION**3, MAX_DIMENSION**3):
        assert HydroOverride(volume=volume).volume == volume
    for volume in (MIN_DIMENSION**3 / 100.0, MAX_DIMENSION**3 * 100.0):
        message = _raises_naming("volume", HydroOverride, volume=volume)
        assert "[1e-18, 1e+18] m^3" in message


def test_override_center_of_buoyancy_limit_is_inclusive():
    at_limit = HydroOverride(center_of_buoyancy=(MAX_DIMENSION, 0.0, -MAX_DIMENSION))
    np.testing.assert_array_equal(at_limit.center_of_buoyancy, [MAX_DIMENSION, 0, -MAX_DIMENSION])
    message = _raises_naming("center_of_buoyancy", HydroOverride,
                             center_of_buoyancy=(0.0, 2.0 * MAX_DIMENSION, 0.0))
    assert message == "center_of_buoyancy [0.0, 2000000.0, 0.0] exceeds the limit of 1e+06 m"
    _raises_naming("center_of_buoyancy", HydroOverride, center_of_buoyancy=(0.0, np.inf, 0.0))


def test_override_added_mass_limit_is_inclusive_and_reported():
    at_limit = HydroOverride(added_mass=MAX_ADDED_MASS_ENTRY * np.eye(6))
    assert at_limit.added_mass[0, 0] == MAX_ADDED_MASS_ENTRY
    message = _raises_naming("added_mass", HydroOverride, added_mass=2.0 * MAX_ADDED_MASS_ENTRY
                             * np.eye(6))
    assert message == ("added_mass entries must not exceed 1e+36 [kg, kg m, kg m^2], "
                       "got 2e+36")
    asymmetric = np.eye(6)
    asymmetric[0, 1] = 0.5
    _raises_naming("added_mass", HydroOverride, added_mass=asymmetric)


@pytest.mark.parametrize("field, value", [
    ("drag_coefficient", -1.0),
    ("linear_damping", -np.ones(6)),
    ("quadratic_damping", -np.ones(6)),
    ("linear_damping_forward_speed", np.ones(5)),
])
def test_override_errors_name_the_field(field, value):
    word = "drag coefficient" if field == "drag_coefficient" else field
    message = _raises_naming(word, HydroOverride, **{field: value})
    assert message.startswith(word + " ")


def test_forward_speed_damping_need_not_be_dissipative():
    # D_LFS multiplies the signed surge: either sign of its eigenvalues is physical
    override = HydroOverride(linear_damping_forward_speed=-np.ones(6))
    np.testing.assert_array_equal(np.diag(override.linear_damping_forward_speed), -np.ones(6))


# ------------------------------------------------------------- HydroBody.from_shapes
def _box() -> PlacedShape:
    return PlacedShape(Cuboid((0.3, 0.2, 0.1)), np.eye(3), np.array([0.1, 0.0, 0.0]))


def test_body_keeps_its_name_and_mass_and_read_only_arrays():
    body = HydroBody.from_shapes("hull", [_box()], rho=RHO)
    assert body.name == "hull"
    assert body.displaced_mass(RHO) == pytest.approx(RHO * 0.3 * 0.2 * 0.1, rel=1e-15)
    assert not body.center_of_buoyancy_L.flags.writeable
    assert not body.added_mass_L.flags.writeable
    given = HydroBody.from_shapes("hull", [_box()], rho=RHO, override=HydroOverride(
        center_of_buoyancy=(0.0, 0.0, 0.1), added_mass=np.eye(6)))
    assert not given.center_of_buoyancy_L.flags.writeable
    assert not given.added_mass_L.flags.writeable


def test_unknown_cuboid_method_is_named_with_the_link():
    message = _raises_naming("cuboid drag method", HydroBody.from_shapes, "hull", [_box()],
                             rho=RHO, cuboid_method="exact")
    assert message.startswith("link 'hull': cuboid drag method must be one of ")
    assert message.endswith("got 'exact'")


MESH = ("link 'arm': its collision geometry is a mesh, whose hydrodynamic shape cannot be "
        "inferred; use box/cylinder/sphere collision geometry, or give <volume> and "
        "<added_mass> in a <hydrodynamics> element")


@pytest.mark.parametrize("given", ["none", "volume", "added_mass"])
def test_a_mesh_needs_both_volume_and_added_mass(given):
    override = HydroOverride(volume=0.01 if given == "volume" else None,
                             added_mass=np.eye(6) if given == "added_mass" else None)
    with pytest.raises(HydrodynamicsError) as err:
        HydroBody.from_shapes("arm", [_box()], rho=RHO, override=override,
                              has_unsupported_geometry=True)
    assert str(err.value) == MESH


def test_a_mesh_with_volume_and_added_mass_is_accepted():
    body = HydroBody.from_shapes("arm", [], rho=RHO, override=HydroOverride(
        volume=0.01, added_mass=np.eye(6)), has_unsupported_geometry=True)
    assert body.volume == 0.01
    np.testing.assert_array_equal(body.added_mass_L, np.eye(6))


def test_no_geometry_and_no_volume_is_refused_with_the_remedy():
    with pytest.raises(HydrodynamicsError) as err:
        HydroBody.from_shapes("arm", [], rho=RHO)
    assert str(err.value) == (
        "link 'arm': it has no collision geometry, so its hydrodynamic shape cannot be "
        "inferred; add box/cylinder/sphere collision geometry or a <hydrodynamics> element "
        "with <volume>")


def test_without_lumped_loads_the_center_of_buoyancy_is_the_shapes_exactly():
    # V c / V is not c in floating point for these numbers: no lumped load, no rescaling
    placed = PlacedShape(Sphere(0.1), np.eye(3), np.array([0.1, 0.7, 0.3]))
    body = HydroBody.from_shapes("s", [placed], rho=RHO)
    np.testing.assert_array_equal(body.center_of_buoyancy_L, placed.p_LS)


def test_lumped_volumes_weight_the_center_of_buoyancy():
    # 0.5 + 0.5 m^3: a total of exactly 1 m^3
    placed = PlacedShape(Cuboid((1.0, 1.0, 0.5)), np.eye(3), np.zeros(3))
    load = LumpedLoad("float", mass=1.0, volume=0.5, position_L=(2.0, 0.0, 0.0))
    body = HydroBody.from_shapes("s", [placed], rho=RHO, override=HydroOverride(lumped=(load,)))
    assert body.volume == 1.0
    np.testing.assert_allclose(body.center_of_buoyancy_L, [1.0, 0.0, 0.0], rtol=0, atol=1e-15)


def test_lumped_loads_without_volume_leave_a_zero_volume_body_finite():
    load = LumpedLoad("weight", mass=2.0, volume=0.0, position_L=(0.0, 0.0, -0.1))
    body = HydroBody.from_shapes("s", [], rho=RHO, override=HydroOverride(lumped=(load,)))
    assert body.volume == 0.0
    np.testing.assert_array_equal(body.center_of_buoyancy_L, np.zeros(3))


def test_a_massless_link_with_a_float_keeps_its_inertia():
    """A link of mass 0 whose only load is a volume: nothing to average (no division by a
    zero total mass)."""
    from hydrodynamics.lumped import LumpedLoad, merge_lumped_inertia

    foam = LumpedLoad("foam", mass=0.0, volume=0.01, position_L=(0, 0, 1))
    m, c, inertia = merge_lumped_inertia(0.0, [0.1, 0, 0], np.zeros((3, 3)), [foam])
    assert m == 0.0
    np.testing.assert_array_equal(c, [0.1, 0.0, 0.0])
    np.testing.assert_array_equal(inertia, 0.0)
