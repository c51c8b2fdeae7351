"""Crafted .npz files: each loads correctly or raises a project error, everywhere.

Bounded fuzz (hypothesis, derandomized): mutations of a real trajectory file
(members dropped, added, retyped, reshaped, NaN/inf, times reversed or repeated,
metadata replaced by arbitrary JSON, bytes truncated or flipped) go to
``Trajectory.load``, the HTML export and the actuation analysis. Each must give a
right answer or a :class:`~uvms_pin.errors.UVMSError`; never another exception.
"""

from __future__ import annotations

import contextlib
import functools
import io
import json
import warnings
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from uvms_pin.actuation.requirements import requirements_from_trajectory
from uvms_pin.errors import UVMSError
from uvms_pin.sim import Trajectory, model_for_trajectory, simulate
from uvms_pin.viz import export_html

import models


@functools.cache
def base_arrays() -> dict[str, np.ndarray]:

    uvms = models.uvms()
    q0 = uvms.neutral()
    q0[7:] = [0.1, 0.2, -0.1, 0.3][: uvms.nq - 7]
    trajectory = simulate(uvms, q0, None, 0.2, dt=0.01, output_dt=0.05)
    with np.load(io.BytesIO(trajectory.to_bytes()), allow_pickle=False) as npz:
        return {k: npz[k] for k in npz.files}


@functools.cache
def cached_model(meta_key: str):
    return model_for_trajectory(Trajectory.load(Path(meta_key)))


json_values = st.recursive(
    st.none() | st.booleans() | st.integers(-10**6, 10**6) | st.floats(allow_nan=False)
    | st.text(max_size=8),
    lambda children: st.lists(children, max_size=4)
    | st.dictionaries(st.text(max_size=8), children, max_size=4),
    max_leaves=12,
)
META_KEYS = ["format", "version", "joint_names", "locked_joints", "nq", "nv", "fluid",
             "hydro", "urdf_text", "notes", "dt"]
NAMES = ["t", "q", "v", "a", "tau", "kinetic_energy", "potential_energy", "force_total",
         "force_drag", "meta"]


@st.composite
def mutations(draw):
    ops = []
    for _ in range(draw(st.integers(1, 3))):
        kind = draw(st.sampled_from(["drop", "add", "dtype", "shape", "nonfinite", "time",
                                     "meta_value", "meta_drop", "meta_whole", "truncate",
                                     "flip"]))
        ops.append((kind, draw(st.sampled_from(NAMES)), draw(st.integers(0, 10**6)),
                    draw(json_values), draw(st.sampled_from(META_KEYS))))
    return ops


def apply(ops) -> bytes:
    arrays = dict(base_arrays())
    raw_edits = []
    for kind, name, number, value, key in ops:
        if kind == "drop":
            arrays.pop(name, None)
        elif kind == "add":
            arrays[f"extra{number % 3}" if number % 2 else "force_extra"] = np.zeros(
                (number % 5, 3))
        elif kind == "dtype" and name in arrays and name != "meta":
            dtype = ["int64", "float32", "complex128", "bool", "<U3", ">f8"][number % 6]
            with contextlib.suppress(ValueError, TypeError), warnings.catch_warnings():
                warnings.simplefilter("ignore")
                arrays[name] = arrays[name].astype(dtype)
        elif kind == "shape" and name in arrays and arrays[name].ndim:
            array = arrays[name]
            cut = number % (array.shape[0] + 1)
            arrays[name] = array[:cut] if number % 2 else array.reshape(-1)
        elif kind == "nonfinite" and name in arrays and arrays[name].size \
                and arrays[name].dtype.kind == "f":
            array = arrays[name].copy()
            array.flat[number % array.size] = [np.nan, np.inf, -np.inf][number % 3]
            arrays[name] = array
        elif kind == "time" and "t" in arrays and arrays["t"].dtype.kind == "f":
            t = arrays["t"].copy()
            arrays["t"] = t[::-1].copy() if number % 2 else np.full_like(t, float(number))
        elif kind in ("meta_value", "meta_drop", "meta_whole") and "meta" in arrays \
                and arrays["meta"].shape == ():
            meta = json.loads(str(arrays["meta"]))
            if kind == "meta_whole" or not isinstance(meta, dict):
                meta = value
            elif kind == "meta_value":
                meta[key] = value
            else:
                meta.pop(key, None)
            arrays["meta"] = np.array(json.dumps(meta))
        elif kind in ("truncate", "flip"):
            raw_edits.append((kind, number))
    buffer = io.BytesIO()
    np.savez_compressed(buffer, **arrays)
    data = bytearray(buffer.getvalue())
    for kind, number in raw_edits:
        if kind == "truncate":
            data = data[: number % (len(data) + 1)]
        elif data:
            data[number % len(data)] ^= 1 + number % 255
    return bytes(data)


def consume(path: Path, base_file: Path, out: Path) -> None:
    try:
        trajectory = Trajectory.load(path)
    except UVMSError:
        return
    assert np.all(np.isfinite(trajectory.q)) and np.all(np.diff(trajectory.t) > 0)
    meta = trajectory.meta
    same_model = all(meta.get(k) == json.loads(str(base_arrays()["meta"])).get(k)
                     for k in ("urdf_text", "fluid", "hydro", "locked_joints"))
    try:
        uvms = cached_model(str(base_file)) if same_model else model_for_trajectory(trajectory)
        export_html(uvms, trajectory, out, fps=20.0)
    except UVMSError:
        pass
    try:
        requirements = requirements_from_trajectory(trajectory)
    except UVMSError:
        return
    for history in requirements.histories:
        assert np.all(np.isfinite(history.force))


@pytest.fixture(scope="module")
def workdir(tmp_path_factory):
    folder = tmp_path_factory.mktemp("npz-fuzz")
    (folder / "base.npz").write_bytes(apply([]))
    return folder


@pytest.mark.slow
@settings(max_examples=150, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.too_slow])
@given(ops=mutations())
def test_crafted_npz_loads_or_raises_a_project_error(workdir, ops):
    path = workdir / "crafted.npz"
    path.write_bytes(apply(ops))
    consume(path, workdir / "base.npz", workdir / "page.html")


def test_the_unmutated_file_goes_all_the_way(workdir):
    trajectory = Trajectory.load(workdir / "base.npz")
    page = export_html(cached_model(str(workdir / "base.npz")), trajectory,
                       workdir / "base.html")
    assert page.is_file()
    assert requirements_from_trajectory(trajectory).histories
