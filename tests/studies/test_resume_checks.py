"""Resuming a study trusts no saved file it did not check.

Before: a case file whose summary was edited (fingerprint kept) moved the reported
critical ratio; a truncated, empty or corrupt case file, a list as meta or a
summary without 'capsized' aborted the resume with a traceback; a foreign file
was recomputed without a word.
"""

from __future__ import annotations

import io
import json
import shutil

import numpy as np
import pytest

import uvms_pin.studies.volume_ratio as study
from uvms_pin.sim import Trajectory
from uvms_pin.sweep import Case, CaseResult, InlineExecutor

CALLS: list[str] = []


def fake_case(case):
    """Capsizes above a volume ratio of 3.1 %, with a peak growing with the ratio."""
    CALLS.append(case.key)
    ratio = case.params["ratio"]
    t = np.array([0.0, 1.0])
    q = np.zeros((2, 11))
    q[:, 6] = 1.0
    z = np.zeros((2, 10))
    tr = Trajectory(t=t, q=q, v=z, a=z, tau=z, kinetic_energy=np.zeros(2),
                    potential_energy=np.full(2, ratio))
    peak = 90.0 * ratio / 0.031
    return CaseResult({"ratio": ratio, "max_tilt_deg": peak, "max_abs_phi_deg": peak,
                       "max_abs_theta_deg": peak, "capsized": ratio > 0.031}, tr)


def run(out):
    CALLS.clear()
    config = study.StudyConfig(tolerance=0.05)
    return study.run_study(config, out, InlineExecutor(), progress=False)


def rewrite_meta(path, change):
    with np.load(path, allow_pickle=False) as npz:
        arrays = {k: npz[k] for k in npz.files}
    arrays["meta"] = np.array(json.dumps(change(json.loads(str(arrays["meta"])))))
    buffer = io.BytesIO()
    np.savez_compressed(buffer, **arrays)
    path.write_bytes(buffer.getvalue())


def edit_summary(**changes):
    def change(meta):
        meta["sweep"]["summary"].update(changes)  # the fingerprint is kept
        return meta
    return change


def drop_capsized(meta):
    del meta["sweep"]["summary"]["capsized"]
    return meta


def damage(kind, path, other):
    data = path.read_bytes()
    if kind == "edited_summary":
        rewrite_meta(path, edit_summary(capsized=True, max_tilt_deg=120.0))
    elif kind == "summary_without_capsized":
        rewrite_meta(path, drop_capsized)
    elif kind == "meta_is_a_list":
        rewrite_meta(path, lambda meta: [meta])
    elif kind == "truncated":
        path.write_bytes(data[: len(data) // 2])
    elif kind == "empty":
        path.write_bytes(b"")
    elif kind == "corrupt":
        flipped = bytearray(data)
        for i in range(len(data) // 3, len(data) // 3 + 16):
            flipped[i] ^= 0x5A
        path.write_bytes(bytes(flipped))
    elif kind == "foreign":
        shutil.copyfile(other, path)
    else:
        raise AssertionError(kind)


KINDS = ["edited_summary", "summary_without_capsized", "meta_is_a_list", "truncated", "empty",
         "corrupt", "foreign"]


@pytest.mark.parametrize("kind", KINDS)
def test_damaged_case_file_is_recomputed_and_said_so(tmp_path, monkeypatch, capsys, kind):
    monkeypatch.setattr(study.cases, "run_case", fake_case)
    first = run(tmp_path)
    assert first.search.converged and first.search.lower < 0.031 < first.search.upper
    ratios = sorted(first.sweep)
    target = first.folder / f"{first.config.case(ratios[0]).key}.npz"
    other = first.folder / f"{first.config.case(ratios[-1]).key}.npz"
    damage(kind, target, other)
    capsys.readouterr()

    again = run(tmp_path)

    assert again.search.upper == first.search.upper  # the critical ratio did not move
    assert again.search.lower == first.search.lower
    assert again.search.evaluated == first.search.evaluated
    assert CALLS == [target.stem]  # only the damaged case was computed again
    err = capsys.readouterr().err
    assert str(target) in err and "computing it again" in err
    assert Trajectory.load(target).meta["sweep"]["summary"] == first.sweep[ratios[0]]


def test_checksum_covers_arrays_summary_and_parameters():
    from uvms_pin.sweep import case_checksum

    case = Case("c", {"x": 1})
    tr = fake_case(Case("k", {"ratio": 0.02})).trajectory
    tr.meta["sweep"] = {"key": "c", "params": case.params, "fingerprint": case.fingerprint,
                        "summary": {"capsized": False}}
    base = case_checksum(tr, case)
    assert case_checksum(tr, Case("c", {"x": 2})) != base
    tr.meta["sweep"]["sha256"] = base
    assert case_checksum(tr, case) == base  # the stored checksum is not part of it
    tr.meta["sweep"]["summary"]["capsized"] = True
    assert case_checksum(tr, case) != base
    tr.meta["sweep"]["summary"]["capsized"] = False
    tr.q[1, 0] += 1e-15
    assert case_checksum(tr, case) != base
