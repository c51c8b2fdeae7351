"""The damping-law and lumped-load parameters of HydroOverride check themselves."""

from __future__ import annotations

import numpy as np
import pytest

from hydrodynamics import HydrodynamicsError, HydroOverride, LumpedLoad

BLUEROV2_LINEAR = [4.03, 6.22, 5.18, 0.07, 0.07, 0.07]


def test_six_vector_becomes_diagonal_and_36_is_row_major():
    o = HydroOverride(linear_damping=BLUEROV2_LINEAR, quadratic_damping=np.arange(1.0, 7.0))
    np.testing.assert_array_equal(o.linear_damping, np.diag(BLUEROV2_LINEAR))
    np.testing.assert_array_equal(o.quadratic_damping, np.diag(np.arange(1.0, 7.0)))
    full = 10.0 * np.eye(6)
    full[0, 1] = 1.0  # row 0, column 1
    o = HydroOverride(linear_damping=full.reshape(-1))
    assert o.linear_damping.shape == (6, 6)
    assert o.linear_damping[0, 1] == 1.0 and o.linear_damping[1, 0] == 0.0
    assert not o.linear_damping.flags.writeable
    assert o.has_damping_law and not HydroOverride().has_damping_law


@pytest.mark.parametrize(
    ("field", "value", "message"),
    [
        ("linear_damping", [1.0] * 5, "6 .diagonal. or 36"),
        ("linear_damping", [1.0, 1.0, np.nan, 1.0, 1.0, 1.0], "finite"),
        ("linear_damping", [-1.0, 1.0, 1.0, 1.0, 1.0, 1.0], "dissipative"),
        ("quadratic_damping", [1.0, -0.5, 1.0, 1.0, 1.0, 1.0], "diagonal must be >= 0"),
        ("quadratic_damping", np.eye(6) + 0.5 * np.ones((6, 6)), "surely dissipative"),
        ("linear_damping_forward_speed", [np.inf] * 6, "finite"),
    ],
)
def test_bad_damping_is_refused_naming_it(field, value, message):
    with pytest.raises(HydrodynamicsError, match=message) as info:
        HydroOverride(**{field: value})
    assert field in str(info.value)


def test_forward_speed_damping_may_have_any_sign():
    o = HydroOverride(linear_damping_forward_speed=[-1.0, 2.0, 0.0, 0.0, 0.0, 0.0])
    assert o.linear_damping_forward_speed[0, 0] == -1.0


def test_dominance_bound_guarantees_dissipation():
    rng = np.random.default_rng(3)
    q = np.diag([3.0, 3.0, 3.0, 3.0, 3.0, 3.0])
    q[0, 1], q[2, 0], q[5, 4] = -1.0, 1.2, 0.9
    o = HydroOverride(quadratic_damping=q)
    for _ in range(2000):
        nu = rng.normal(size=6) * rng.uniform(0.01, 10.0)
        assert nu @ (o.quadratic_damping @ (np.abs(nu) * nu)) >= 0.0


def test_lumped_load_validation_and_inertia():
    load = LumpedLoad("dvl", mass=2.0, volume=1e-3, position_L=(0.1, -0.2, 0.3))
    p = np.array([0.1, -0.2, 0.3])
    np.testing.assert_allclose(
        load.inertia_about_link_origin(), 2.0 * (p @ p * np.eye(3) - np.outer(p, p)), rtol=1e-15
    )
    with pytest.raises(HydrodynamicsError, match="lumped load 'foam': mass must be finite"):
        LumpedLoad("foam", mass=-1.0, volume=0.01)
    with pytest.raises(HydrodynamicsError, match="both 0"):
        LumpedLoad("nothing", mass=0.0, volume=0.0)
    with pytest.raises(HydrodynamicsError, match="xyz"):
        LumpedLoad("ballast", mass=1.0, volume=0.0, position_L=(0.0, 0.0))
    with pytest.raises(HydrodynamicsError, match="used twice"):
        HydroOverride(lumped=(load, load))
    with pytest.raises(HydrodynamicsError, match="LumpedLoad"):
        HydroOverride(lumped=("dvl",))
    for bad in (load, "dvl", 3):
        with pytest.raises(HydrodynamicsError, match="tuple of LumpedLoad"):
            HydroOverride(lumped=bad)


def test_lumped_load_normalizes_and_names_its_fields():
    from hydrodynamics.lumped import LumpedLoad, merge_lumped_inertia

    load = LumpedLoad("dvl", mass=2, volume="0.001", position_L=[1, 0, 0])
    assert type(load.mass) is float and type(load.volume) is float
    assert load.volume == 0.001
    assert isinstance(load.position_L, np.ndarray) and not load.position_L.flags.writeable
    for kwargs, message in (
        ({"mass": -1.0, "volume": 0.0}, r"^lumped load 'dvl': mass must be finite and >= 0"),
        ({"mass": 1.0, "volume": -1.0}, r"^lumped load 'dvl': volume must be finite and >= 0"),
        ({"mass": 1.0, "volume": "big"}, r"^lumped load 'dvl': volume must be a number"),
        ({"mass": 1.0, "volume": 0.0, "position_L": (1, 2)},
         r"^lumped load 'dvl': xyz must have 3 entries"),
        ({"mass": 1.0, "volume": 0.0, "position_L": ("a", 0, 0)},
         r"^lumped load 'dvl': xyz must be 3 numbers"),
        ({"mass": 0.0, "volume": 0.0}, "mass and volume are both 0"),
    ):
        with pytest.raises(HydrodynamicsError, match=message):
            LumpedLoad("dvl", **kwargs)
    for name in ("", "  ", 3):
        with pytest.raises(HydrodynamicsError,
                           match=r"^lumped load name must be a non-empty string, got "):
            LumpedLoad(name, mass=1.0, volume=0.0)
    # only loads with mass move the center of mass; a volume-only load leaves it as it was
    float_only = LumpedLoad("foam", mass=0.0, volume=0.01, position_L=(0, 0, 1))
    m, c, inertia = merge_lumped_inertia(3, [0, 0, 0], np.eye(3), [float_only])
    assert type(m) is float and m == 3.0
    np.testing.assert_array_equal(c, 0.0)
    m, c, inertia = merge_lumped_inertia(3.0, [0, 0, 0], np.eye(3), [load, float_only])
    assert m == 5.0
    np.testing.assert_allclose(c, [0.4, 0.0, 0.0])
    # about the new center: 3 kg at -0.4 m and 2 kg at +0.6 m along x
    expected = np.eye(3) + (3 * 0.4**2 + 2 * 0.6**2) * np.diag([0.0, 1.0, 1.0])
    np.testing.assert_allclose(inertia, expected, atol=1e-15)
