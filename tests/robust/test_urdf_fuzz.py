"""Fuzz: mutated URDFs are refused by both paths or simulated alike by both.

Each example is one of the test URDFs (``tests/data/*.urdf`` and the bundled model)
with one change (:mod:`urdf_mutants`): a number replaced by a crafted text — the
corners of urdfdom's number grammar, huge and tiny values —, an attribute
deleted, an element duplicated or removed. Both ``UVMS.from_urdf`` and
``KaneUVMS.from_urdf`` must then raise a project error (``UVMSError``), or both
load, Pinocchio's model holds the file's masses, and the mass matrix and the
forward dynamics at a fixed state agree to the cross-validation rule
(:mod:`uvms_pin.kane.tolerance`). Any other exception fails the test. On the code
before the robustness work, 126 of 800 such mutants failed (docs/robustness.md).
Derandomized: the same examples every run.
"""

from __future__ import annotations

import sys
from pathlib import Path

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

sys.path.insert(0, str(Path(__file__).resolve().parent))

import pytest
from urdf_mutants import mutate, verdict  # noqa: E402

_INDEX = st.integers(min_value=0, max_value=10_000)


@pytest.mark.slow
@settings(derandomize=True, deadline=None, database=None, max_examples=150,
          suppress_health_check=[HealthCheck.too_slow])
@given(source=_INDEX, kind=_INDEX, target=_INDEX, crafted=_INDEX, piece=_INDEX)
def test_mutant_is_refused_by_both_paths_or_agrees(source, kind, target, crafted, piece):
    mutant = mutate(source, kind, target, crafted, piece)
    outcome = verdict(mutant)
    assert outcome in ("refused", "agree"), f"{mutant.change}: {outcome}"
