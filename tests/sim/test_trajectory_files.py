"""Trajectory files are checked member by member, sizes first (crafted .npz files).

Before: np.load decompressed a zip bomb before anything looked at its size,
damaged files raised zipfile/zlib/EOF errors, a list as meta an AttributeError,
and NaN samples or reversed times were accepted (uvms actuation used them).
"""

from __future__ import annotations

import io
import json
import tracemalloc
import zipfile

import numpy as np
import pytest

from uvms_pin.sim import Trajectory, TrajectoryFileError

import models
from hostile_files import still_trajectory


@pytest.fixture(scope="module")
def good_bytes():
    uvms = models.uvms()
    trajectory = still_trajectory(uvms, n=5, meta={"urdf_text": uvms.description.source.text})
    trajectory.q[:, 7:] = np.linspace(0.0, 0.3, 5)[:, None]
    return trajectory.to_bytes()


def members(data: bytes) -> dict[str, np.ndarray]:
    with np.load(io.BytesIO(data), allow_pickle=False) as npz:
        return {k: npz[k] for k in npz.files}


def npz_bytes(arrays: dict[str, np.ndarray], allow_pickle: bool = False) -> bytes:
    buffer = io.BytesIO()
    np.savez_compressed(buffer, **arrays)
    return buffer.getvalue()


def write(tmp_path, data: bytes, name: str = "crafted.npz"):
    path = tmp_path / name
    path.write_bytes(data)
    return path


def with_meta(arrays, **changes):
    meta = json.loads(str(arrays["meta"]))
    meta.update(changes)
    return {**arrays, "meta": np.array(json.dumps(meta))}


def crafted(good: bytes) -> dict[str, tuple[bytes, str]]:
    """Name -> (file content, what the error must name)."""
    a = members(good)
    n = len(a["t"])
    nan_q = a["q"].copy()
    nan_q[2, 8] = np.nan
    flipped = bytearray(good)
    flipped[len(good) // 2] ^= 0xFF
    return {
        "empty": (b"", "not a .npz file"),
        "truncated": (good[: len(good) // 2], "crafted.npz"),
        "garbage": (b"PK\x03\x04" + bytes(range(256)) * 4, "crafted.npz"),
        "bit_flip": (bytes(flipped), "crafted.npz"),
        "meta_list": (npz_bytes({**a, "meta": np.array(json.dumps([1, 2]))}),
                      "member 'meta': expected a JSON object, got list"),
        "meta_number_array": (npz_bytes({**a, "meta": np.zeros(3)}), "member 'meta'"),
        "meta_not_json": (npz_bytes({**a, "meta": np.array("{nope")}), "not valid JSON"),
        "meta_nan": (npz_bytes({**a, "meta": np.array('{"format": "uvms-pin-trajectory", '
                                                      '"dt": NaN}')}), "not valid JSON"),
        "meta_missing": (npz_bytes({k: v for k, v in a.items() if k != "meta"}),
                         "no trajectory metadata (no member 'meta')"),
        "other_format": (npz_bytes(with_meta(a, format="something-else")), "not a uvms-pin"),
        "joint_names_numbers": (npz_bytes(with_meta(a, joint_names=[1, 2])), "joint_names"),
        "locked_not_number": (npz_bytes(with_meta(a, locked_joints={"claw": "open"})),
                              "locked joint 'claw'"),
        "locked_huge": (npz_bytes(with_meta(a, locked_joints={"claw": 10**400})),
                        "locked joint 'claw'"),
        "fluid_extra": (npz_bytes(with_meta(a, fluid={"rho": 1000.0, "viscosity": 1})),
                        "fluid entry 'viscosity'"),
        "nq_lies": (npz_bytes(with_meta(a, nq=13)), "member 'q': shape"),
        "missing_t": (npz_bytes({k: v for k, v in a.items() if k != "t"}), "['t']"),
        "unknown_member": (npz_bytes({**a, "extra": np.zeros(3)}), "member 'extra'"),
        "int_dtype": (npz_bytes({**a, "t": np.arange(n)}), "member 't': dtype int64"),
        "complex_dtype": (npz_bytes({**a, "v": a["v"] + 0j}), "member 'v': dtype complex"),
        "text_array": (npz_bytes({**a, "tau": np.array(["x"] * n)}), "member 'tau': dtype"),
        "short_v": (npz_bytes({**a, "v": a["v"][:-1]}), "member 'v': shape"),
        "flat_q": (npz_bytes({**a, "q": a["q"].ravel()}), "member 'q': shape"),
        "scalar_t": (npz_bytes({**a, "t": np.array(1.0)}), "member 't': shape"),
        "empty_t": (npz_bytes({**a, "t": a["t"][:0]}), "member 't': shape"),
        "force_shape": (npz_bytes({**a, "force_total": a["force_total"][:, :3]}),
                        "member 'force_total': shape"),
        "nan_sample": (npz_bytes({**a, "q": nan_q}), "member 'q': not finite at sample 2"),
        "inf_energy": (npz_bytes({**a, "kinetic_energy": np.full(n, np.inf)}),
                       "member 'kinetic_energy': not finite at sample 0"),
        "reversed_time": (npz_bytes({**a, "t": a["t"][::-1].copy()}),
                          "times must increase strictly"),
        "repeated_time": (npz_bytes({**a, "t": np.zeros(n)}), "times must increase strictly"),
    }


CASES = ["empty", "truncated", "garbage", "bit_flip", "meta_list", "meta_number_array",
         "meta_not_json", "meta_nan", "meta_missing", "other_format", "joint_names_numbers",
         "locked_not_number", "locked_huge", "fluid_extra", "nq_lies", "missing_t",
         "unknown_member", "int_dtype", "complex_dtype", "text_array", "short_v", "flat_q",
         "scalar_t", "empty_t", "force_shape", "nan_sample", "inf_energy", "reversed_time",
         "repeated_time"]


def test_the_case_list_is_complete(good_bytes):
    assert sorted(crafted(good_bytes)) == sorted(CASES)


@pytest.mark.parametrize("name", CASES)
def test_crafted_file_is_a_one_line_trajectory_file_error(tmp_path, good_bytes, name):
    data, expected = crafted(good_bytes)[name]
    path = write(tmp_path, data)
    with pytest.raises(TrajectoryFileError) as info:
        Trajectory.load(path)
    message = str(info.value)
    assert expected in message
    assert "crafted.npz" in message and "\n" not in message


def test_good_file_still_loads(tmp_path, good_bytes):
    trajectory = Trajectory.load(write(tmp_path, good_bytes))
    np.testing.assert_array_equal(trajectory.q, members(good_bytes)["q"])
    assert trajectory.q.dtype == np.float64 and trajectory.q.flags.c_contiguous


def test_pickled_member_is_never_unpickled(tmp_path, good_bytes):
    arrays = members(good_bytes)
    buffer = io.BytesIO()
    np.savez(buffer, **{**arrays, "t": np.array([object()] * len(arrays["t"]), dtype=object)})
    with pytest.raises(TrajectoryFileError, match=r"member 't\.npy': dtype object"):
        Trajectory.load(write(tmp_path, buffer.getvalue()))


def zip_bomb(path, decompressed_bytes: int) -> None:
    """A .npz whose one member is a float64 array of zeros, written in chunks."""
    count = decompressed_bytes // 8
    header = io.BytesIO()
    np.lib.format.write_array_header_1_0(
        header, {"descr": "<f8", "fortran_order": False, "shape": (count,)})
    chunk = bytes(1 << 20)
    with zipfile.ZipFile(path, "w", zipfile.ZIP_DEFLATED) as archive:
        with archive.open("t.npy", "w", force_zip64=True) as fh:
            fh.write(header.getvalue())
            left = count * 8
            while left:
                fh.write(chunk[: min(left, len(chunk))])
                left -= min(left, len(chunk))


def test_zip_bomb_is_refused_from_the_zip_directory(tmp_path, monkeypatch):
    path = tmp_path / "bomb.npz"
    zip_bomb(path, 48 << 20)  # 48 MiB of zeros in about 50 KB
    assert path.stat().st_size < 100_000
    monkeypatch.setenv("UVMS_MAX_NPZ_BYTES", str(16 << 20))
    tracemalloc.start()
    try:
        with pytest.raises(TrajectoryFileError, match=r"bomb\.npz.*exceed the limit of "
                                                      r"16,777,216 bytes.*max_bytes=.*"
                                                      r"UVMS_MAX_NPZ_BYTES"):
            Trajectory.load(path)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert peak < 2 << 20  # nothing was decompressed
    with pytest.raises(TrajectoryFileError, match="limit of 1,048,576 bytes"):
        Trajectory.load(path, max_bytes=1 << 20)  # the keyword wins over the variable


def test_header_that_asks_for_more_than_the_member_holds(tmp_path):
    header = io.BytesIO()
    np.lib.format.write_array_header_1_0(
        header, {"descr": "<f8", "fortran_order": False, "shape": (10**12,)})
    path = tmp_path / "liar.npz"
    with zipfile.ZipFile(path, "w", zipfile.ZIP_DEFLATED) as archive:
        archive.writestr("t.npy", header.getvalue() + bytes(80))
    with pytest.raises(TrajectoryFileError, match=r"member 't\.npy': its header asks for "
                                                  r"8,000,000,000,000 bytes"):
        Trajectory.load(path)


def test_member_names_must_be_plain_arrays(tmp_path, good_bytes):
    path = tmp_path / "names.npz"
    with zipfile.ZipFile(path, "w") as archive:
        archive.writestr("../t.npy", b"")
    with pytest.raises(TrajectoryFileError, match=r"member '\.\./t\.npy': not an array name"):
        Trajectory.load(path)
    with zipfile.ZipFile(path, "w") as archive, pytest.warns(UserWarning, match="Duplicate"):
        archive.writestr("t.npy", b"")
        archive.writestr("t.npy", b"")
    with pytest.raises(TrajectoryFileError, match="appears more than once"):
        Trajectory.load(path)


@pytest.mark.cli
def test_actuation_command_refuses_nan_samples_and_reversed_time(tmp_path, good_bytes, capsys):
    from uvms_pin.cli import EXIT_ERROR, main

    for name in ("nan_sample", "reversed_time"):
        data, expected = crafted(good_bytes)[name]
        path = write(tmp_path, data, f"{name}.npz")
        assert main(["actuation", str(path), "--out", str(tmp_path / "out")]) == EXIT_ERROR
        err = capsys.readouterr().err.strip()
        assert len(err.splitlines()) == 1 and expected in err and f"{name}.npz" in err
