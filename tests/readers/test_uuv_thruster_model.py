"""UUV Simulator's conversions, rotor dynamics and input -> thrust chain against hand values.

Hand values from the formulas of ThrusterConversionFcn.cc (Basic 87-90, Bessa 159-175,
LinearInterp 268-297), Dynamics.cc (steady states of 109-125, 160-173, 232-246) and
ThrusterPlugin.cc (213-236) at commit bfb40cb1.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET

import numpy as np
import pytest

from uvms_pin.errors import URDFStructureError, UVMSError
from uvms_pin.readers._actuator_xml import ActuatorContext
from uvms_pin.readers.uuv_dynamics import UUVDynamics, read_uuv_dynamics
from uvms_pin.readers.uuv_thruster_model import (
    BasicConversion,
    BessaConversion,
    LinearInterpConversion,
    UUVThrusterModel,
)

CTX = ActuatorContext("f.urdf", "<gazebo><plugin ...>")


def test_basic_conversion_by_hand():
    basic = BasicConversion(0.0002)
    np.testing.assert_array_equal(basic.thrust([100.0, -50.0, 0.0]), [2.0, -0.5, 0.0])
    np.testing.assert_allclose(basic.speed([2.0, -0.5]), [100.0, -50.0], rtol=1e-15)


def test_bessa_conversion_dead_zone_by_hand():
    bessa = BessaConversion(0.5, 0.8, -4.0, 9.0)
    # x|x| = 1 (dead zone), 16 (right), -9 (left), 9 and -4 (the ends: 0)
    np.testing.assert_allclose(bessa.thrust([1.0, 4.0, -3.0, 3.0, -2.0]),
                               [0.0, 0.8 * 7.0, 0.5 * -5.0, 0.0, 0.0], rtol=1e-15)
    np.testing.assert_allclose(bessa.speed([5.6, -2.5, 0.0]), [4.0, -3.0, 0.0], rtol=1e-15)
    assert bessa.knots() == (-2.0, 3.0)


def test_linear_interp_keeps_the_last_of_a_repeated_input_and_is_constant_beyond():
    table = LinearInterpConversion.from_lists([0.0, -10.0, 10.0, 0.0], [5.0, -30.0, 40.0, 0.0])
    assert table == LinearInterpConversion((-10.0, 0.0, 10.0), (-30.0, 0.0, 40.0))
    np.testing.assert_allclose(table.thrust([-20.0, -10.0, -5.0, 2.5, 10.0, 15.0, math.inf]),
                               [-30.0, -30.0, -15.0, 10.0, 40.0, 40.0, 40.0], rtol=1e-15)
    np.testing.assert_allclose(table.speed([10.0, -15.0]), [2.5, -5.0], rtol=1e-15)
    single = LinearInterpConversion.from_lists([3.0], [7.0])
    np.testing.assert_array_equal(single.thrust([-1e9, 3.0, 1e9]), [7.0, 7.0, 7.0])
    with pytest.raises(UVMSError, match="not strictly increasing"):
        LinearInterpConversion((0.0, 1.0, 2.0), (0.0, 2.0, 1.0)).speed(1.5)


def test_steady_states_of_the_dynamics_by_hand():
    first = UUVDynamics("FirstOrder", (("timeConstant", 0.05),))
    np.testing.assert_array_equal(first.steady_state([3.0, -2.0]), [3.0, -2.0])
    yoerger = UUVDynamics("Yoerger", (("alpha", 2.0), ("beta", 8.0)))  # 2 x|x| = 8 u
    np.testing.assert_allclose(yoerger.steady_state([1.0, -2.0, 0.0]),
                               [2.0, -math.sqrt(8.0), 0.0], rtol=1e-15)
    np.testing.assert_allclose(yoerger.input_for([2.0, -math.sqrt(8.0)]), [1.0, -2.0])
    # 2 x + x|x| = u 3 / 1.5: u = 4 -> x^2 + 2x - 8 = 0 -> x = 2
    bessa = UUVDynamics("Bessa", (("Jmsp", 1.0), ("Kv1", 2.0), ("Kv2", 1.0), ("Kt", 3.0),
                                  ("Rm", 1.5)))
    np.testing.assert_allclose(bessa.steady_state([4.0, -4.0, 0.0, math.inf]),
                               [2.0, -2.0, 0.0, math.inf], rtol=1e-15)
    np.testing.assert_allclose(bessa.input_for([2.0, -2.0]), [4.0, -4.0], rtol=1e-15)
    linear = UUVDynamics("Bessa", (("Jmsp", 1.0), ("Kv1", 2.0), ("Kv2", 0.0), ("Kt", 1.0),
                                   ("Rm", 1.0)))
    np.testing.assert_allclose(linear.steady_state([3.0, 0.0]), [1.5, 0.0], rtol=1e-15)
    quadratic = UUVDynamics("Bessa", (("Jmsp", 1.0), ("Kv1", 0.0), ("Kv2", 1.0), ("Kt", 1.0),
                                      ("Rm", 1.0)))
    assert not np.any(np.isnan(quadratic.steady_state([0.0, 4.0])))
    np.testing.assert_allclose(quadratic.steady_state([4.0]), [2.0], rtol=1e-15)


def test_the_input_to_thrust_chain_and_back_by_hand():
    model = UUVThrusterModel("p", 0, "t", "j", UUVDynamics("FirstOrder", (("timeConstant", 1.0),)),
                             BasicConversion(0.1), gain=2.0, clamp_min=-10.0, clamp_max=10.0,
                             thrust_min=-5.0, thrust_max=6.0, thrust_efficiency=0.8,
                             propeller_efficiency=0.5)
    # u = 3: c = 6, x = 3, F = 0.8 0.1 9 = 0.72; u = 20: clamp 10, x = 10, F = 8 -> 6
    np.testing.assert_allclose(model.rotor_speed([3.0, 20.0]), [3.0, 10.0])
    np.testing.assert_allclose(model.thrust([3.0, 20.0, -20.0]), [0.72, 6.0, -5.0], rtol=1e-15)
    np.testing.assert_allclose(model.input_for_thrust(0.72), 3.0, rtol=1e-15)
    np.testing.assert_allclose(model.speed_for_thrust(0.72), 3.0, rtol=1e-15)
    assert model.force_limits() == (-5.0, 6.0)


def test_a_chain_that_cannot_be_inverted_is_one_error_not_inf():
    dyn = UUVDynamics("ZeroOrder")
    for kwargs, name in (({"thrust_efficiency": 0.0}, "thrust_efficiency is 0"),
                         ({"gain": 0.0}, "gain is 0"),
                         ({"propeller_efficiency": 0.0}, "propeller_efficiency is 0")):
        held = UUVThrusterModel("<plugin t>", 0, "t", "j", dyn, BasicConversion(1.0), **kwargs)
        with pytest.raises(UVMSError, match=name):
            held.input_for_thrust(10.0)
    dead = UUVThrusterModel("<plugin t>", 0, "t", "j", dyn, BessaConversion(0.0, 2.0, -1.0, 1.0))
    # a positive thrust is reachable: x|x| = f / kR + deltaR = 2 / 2 + 1
    np.testing.assert_allclose(dead.speed_for_thrust(2.0), math.sqrt(2.0), rtol=1e-15)
    with pytest.raises(UVMSError, match=r"no finite rotor speed gives the thrust \[-3.0\] N"):
        dead.speed_for_thrust(-3.0)  # rotorConstantL 0: no negative thrust


def test_force_limits_of_a_held_thruster_are_zero():
    dyn = UUVDynamics("ZeroOrder")
    assert UUVThrusterModel("p", 0, "t", "j", dyn, BasicConversion(1.0),
                            gain=0.0).force_limits() == (0.0, 0.0)
    assert UUVThrusterModel("p", 0, "t", "j", dyn, BasicConversion(1.0),
                            thrust_efficiency=0.0).force_limits() == (0.0, 0.0)
    assert UUVThrusterModel("p", 0, "t", "j", dyn, BessaConversion(0.0, 2.0, -1.0, 1.0)
                            ).force_limits() == (0.0, math.inf)


@pytest.mark.parametrize(("xml", "message"), [
    ("<dynamics><timeConstant>1</timeConstant></dynamics>", r"<type> is missing"),
    ("<dynamics><type>Yoerger</type><alpha>0</alpha><beta>1</beta></dynamics>",
     r"needs alpha > 0 and beta != 0"),
    ("<dynamics><type>Yoerger</type><alpha>1</alpha></dynamics>", r"<beta> is missing"),
    ("<dynamics><type>Bessa</type><Jmsp>1</Jmsp><Kv1>1</Kv1><Kv2>1</Kv2><Kt>0</Kt><Rm>1</Rm>"
     "</dynamics>", r"Kt != 0"),
    ("<dynamics><type>ZeroOrder</type><timeConstant>1</timeConstant></dynamics>",
     r"unknown element <timeConstant>"),
])
def test_bad_dynamics_are_refused(xml, message):
    with pytest.raises(URDFStructureError, match=message):
        read_uuv_dynamics(ET.fromstring(xml), CTX)


def test_dynamics_parameters_are_read_by_name_whatever_their_order():
    dyn = read_uuv_dynamics(ET.fromstring(
        "<dynamics><type>Bessa</type><Rm>1.5</Rm><Jmsp>1</Jmsp><Kv1>2</Kv1><Kv2>1</Kv2>"
        "<Kt>3</Kt></dynamics>"), CTX)
    assert dyn.parameters == (("Jmsp", 1.0), ("Kv1", 2.0), ("Kv2", 1.0), ("Kt", 3.0),
                              ("Rm", 1.5))
    assert "not simulated" in dyn.describe()
