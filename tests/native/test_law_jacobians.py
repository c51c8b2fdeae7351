"""The hand-written Jacobians of the compiled laws against automatic differentiation.

``native/src/law_autodiff.cpp`` instantiates the laws of ``laws.hpp`` with Eigen's
``AutoDiffScalar`` (the laws' scalar template, made real): at random relative twists,
currents and attitudes, on every joint of the test models, the drag Jacobian (strips,
closed-form lines, damping laws), the added-mass velocity terms' Jacobians in the twist
and the current, and buoyancy's and gravity's in the frame's turn equal the derivatives
forward-mode AD takes of the laws' values, to round-off.
"""

from __future__ import annotations

import numpy as np
import pytest
from test_core import MODELS, system

from uvms_pin import native
from uvms_pin.native import _core


@pytest.mark.parametrize("name", MODELS)
def test_hand_written_law_jacobians_equal_autodiff(name):
    core = system(name).core.core
    rng = np.random.default_rng(28)
    checked = 0
    for j in range(1, core.njoints):
        for _ in range(3):
            nu_r = rng.normal(scale=1.5, size=6)
            c_J = rng.normal(scale=0.5, size=3)
            z_J = rng.normal(size=3)
            z_J /= np.linalg.norm(z_J)
            hand, ad = np.empty((6, 21)), np.empty((6, 21))
            assert _core._law_jacobians(core, j, nu_r, c_J, z_J, hand, ad) == native.OK
            scale = 1.0 + np.abs(ad).max()
            np.testing.assert_allclose(hand, ad, rtol=1e-11, atol=1e-11 * scale,
                                       err_msg=f"joint {j}")
            checked += 1
    assert checked >= 3


def test_law_jacobians_refuse_wrong_sizes():
    core = system("bundled").core.core
    out = np.empty((6, 21)), np.empty((6, 21))
    assert _core._law_jacobians(core, 1, np.zeros(5), np.zeros(3), np.ones(3), *out) == (
        native.BAD_ARRAY)
    assert _core._law_jacobians(core, core.njoints, np.zeros(6), np.zeros(3), np.ones(3),
                                *out) == native.BAD_ARRAY
