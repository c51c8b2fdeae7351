"""uvms_pin.dynamics.batch: the batch checks name the argument and normalize like a single call."""

from __future__ import annotations

import numpy as np
import pytest

from uvms_pin import StateError
from uvms_pin.dynamics.batch import check_configurations, check_rows, check_states


def test_the_batch_checks_name_the_argument_and_normalize_like_a_single_call(bundled):
    q = bundled.neutral()
    Q = np.tile(q, (3, 1))
    Q[1, 3:7] *= 1.0 + 1e-9  # nearly unit: normalized as check_configuration does
    checked = check_configurations(Q, bundled.nq)
    np.testing.assert_array_equal(checked[1], bundled.check_configuration(Q[1]))
    with pytest.raises(StateError, match="X must have shape"):
        check_rows("X", np.zeros((3, 2)), 4)
    with pytest.raises(StateError, match="Q0 has 3 rows but V0 has 2"):
        check_states(Q, np.zeros((2, bundled.nv)), bundled.nq, bundled.nv, "V0", "Q0")
