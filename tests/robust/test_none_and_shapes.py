"""None, columns, rows and np.matrix are refused by name in every array-taking method.

Before: nanobind's raw TypeError ("incompatible function arguments") for None in the
methods whose hot path hands the array to the compiled core, and (nq, 1) columns,
(1, nq) rows and np.matrix silently read as vectors.
"""

import warnings

import numpy as np
import pytest
from test_array_inputs import KANE_METHODS, SEED, UVMS_METHODS, _kane_calls, _uvms_calls

from uvms_pin.errors import StateError

import models

NONE_MEANS_DEFAULT = {("prescribed_joint_dynamics", 3), ("body_wrenches", 2),
                      ("joint_external_forces", 2), ("generalized_forces", 2),
                      ("kane_forces", 2),
                      ("simulate", 1), ("simulate", 2)}
"""Arguments for which None is documented: zero thrust, a = 0, rest, no thrust (UVMS and
the Kane path)."""

_BATCH = ("forward_dynamics_batch", "inverse_dynamics_batch", "mass_matrix_batch",
          "nonlinear_effects_batch")


@pytest.fixture(scope="module")
def kane():
    return models.kane()


def _forms(x: np.ndarray) -> dict[str, object]:
    forms = {"None": None}
    if x.ndim == 1 and x.size > 1:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", PendingDeprecationWarning)  # np.matrix itself
            forms.update(column=x[:, None], row=x[None, :], matrix=np.matrix(x))
    return forms


def _refused(calls, name):
    function, args = calls[name]
    for k, arg in enumerate(args):
        for label, bad in _forms(np.asarray(arg, dtype=np.float64)).items():
            if label == "None" and (name, k) in NONE_MEANS_DEFAULT:
                continue
            changed = list(args)
            changed[k] = bad
            with pytest.raises(StateError) as err:
                function(*changed)
            message = str(err.value)
            assert "\n" not in message, (name, k, label)
            if label == "None":
                assert "got None" in message, (name, k, message)
            else:
                assert "must have shape" in message or "must be" in message, (name, message)


@pytest.mark.parametrize("name", [m for m in UVMS_METHODS if m not in _BATCH])
def test_uvms_refuses_none_and_two_dimensional_vectors(bundled, name):
    _refused(_uvms_calls(bundled, np.random.default_rng(SEED)), name)


@pytest.mark.parametrize("name", _BATCH)
def test_uvms_batches_refuse_none(bundled, name):
    function, args = _uvms_calls(bundled, np.random.default_rng(SEED))[name]
    for k in range(len(args)):
        changed = list(args)
        changed[k] = None
        with pytest.raises(StateError, match="got None"):
            function(*changed)


@pytest.mark.parametrize("name", KANE_METHODS)
def test_kane_refuses_none_and_two_dimensional_vectors(kane, name):
    _refused(_kane_calls(kane, np.random.default_rng(SEED)), name)


def test_a_column_names_the_fix(bundled):
    q = bundled.neutral()
    with pytest.raises(StateError, match=r"got \(11, 1\) \(a column: pass a 1-D array"):
        bundled.mass_matrix(q[:, None])
