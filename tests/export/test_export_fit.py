"""The diagonal Fossen fit: exact on laws of its form, couplings reported (issue 32)."""

from __future__ import annotations

import numpy as np
import pytest

from uvms_pin.export.errors import ExportModelError
from uvms_pin.export.fit import FitRange, fit_diagonal


def test_a_diagonal_law_is_recovered_with_zero_residual():
    d = np.array([1.0, 2.0, 0.0, 0.3, 0.0, 0.5])
    q = np.array([10.0, 0.0, 3.0, 0.0, 0.2, 1.5])
    fit = fit_diagonal(lambda nu: -(d * nu + q * np.abs(nu) * nu), FitRange())
    np.testing.assert_allclose(fit.linear, d, atol=1e-9)
    np.testing.assert_allclose(fit.quadratic, q, atol=1e-9)
    assert np.all(fit.residual < 1e-9) and np.all(fit.coupling_rms == 0.0)


def test_a_cubic_law_leaves_a_residual_and_a_coupling_is_reported():
    def wrench(nu):
        out = -(nu**3)
        out[5] -= 2.0 * nu[0]  # a surge-yaw coupling a diagonal cannot hold
        return out

    fit = fit_diagonal(wrench, FitRange(points=21))
    assert np.all(fit.residual > 0.01) and np.all(fit.linear >= 0) and np.all(fit.quadratic >= 0)
    assert fit.coupling_rms[0] > 1.0 and fit.coupling_rms[1] == 0.0


@pytest.mark.parametrize("kwargs", [{"linear": 0.0}, {"angular": float("nan")}, {"points": 2}])
def test_a_bad_range_is_one_line_error(kwargs):
    with pytest.raises(ExportModelError, match="fit range"):
        FitRange(**kwargs)
