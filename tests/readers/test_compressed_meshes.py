"""Compressed collision meshes: read as trimesh reads them, within the mesh size limit.

Before: the 64 MiB limit was checked on the file as stored, and trimesh decompressed
``.stl.bz2``, ``.zip`` and ``.tar.gz`` meshes whole, so 402 bytes became 1.76 GB.
Now the content is counted while it is decompressed and refused past the limit.
"""

from __future__ import annotations

import bz2
import io
import tarfile
import time
import tracemalloc
import zipfile

import pytest
import trimesh

from uvms_pin.errors import HydroModelError
from uvms_pin.system import UVMS

MiB = 1 << 20
INERTIAL = ('<inertial><mass value="50"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" '
            'izz="1"/></inertial>')


def _urdf(filename: str) -> str:
    return (f'<robot name="r"><link name="body">{INERTIAL}'
            f'<collision><geometry><mesh filename="{filename}"/></geometry></collision>'
            "</link></robot>")


def _load(folder, mesh_name: str) -> UVMS:
    path = folder / "r.urdf"
    path.write_text(_urdf(mesh_name))
    return UVMS.from_urdf(path)


def _box_stl() -> bytes:
    return trimesh.creation.box(extents=(0.7, 0.5, 0.4)).export(file_type="stl")


def _tar_gz(members: dict[str, bytes]) -> bytes:
    out = io.BytesIO()
    with tarfile.open(fileobj=out, mode="w:gz") as archive:
        for name, data in members.items():
            info = tarfile.TarInfo(name)
            info.size = len(data)
            archive.addfile(info, io.BytesIO(data))
    return out.getvalue()


def _zip(members: dict[str, bytes]) -> bytes:
    out = io.BytesIO()
    with zipfile.ZipFile(out, "w", zipfile.ZIP_DEFLATED) as archive:
        for name, data in members.items():
            archive.writestr(name, data)
    return out.getvalue()


@pytest.mark.parametrize(("name", "pack"), [
    ("box.stl.bz2", lambda stl: bz2.compress(stl)),
    ("box.zip", lambda stl: _zip({"box.stl": stl})),
    ("box.tar.gz", lambda stl: _tar_gz({"box.stl": stl})),
])
def test_compressed_meshes_still_read_alike(tmp_path, name, pack):
    (tmp_path / "box.stl").write_bytes(_box_stl())
    plain = _load(tmp_path, "box.stl").bodies["body"]
    (tmp_path / name).write_bytes(pack(_box_stl()))
    packed = _load(tmp_path, name).bodies["body"]
    assert packed.volume == pytest.approx(plain.volume, rel=1e-12)
    assert packed.added_mass_L.tolist() == plain.added_mass_L.tolist()


def _zeros_bz2(size: int) -> bytes:
    packer = bz2.BZ2Compressor(9)
    return b"".join(packer.compress(bytes(MiB)) for _ in range(size // MiB)) + packer.flush()


def _zeros_zip(size: int) -> bytes:
    out = io.BytesIO()
    with zipfile.ZipFile(out, "w", zipfile.ZIP_DEFLATED) as archive, \
            archive.open("bomb.stl", "w", force_zip64=True) as member:
        for _ in range(size // MiB):
            member.write(bytes(MiB))
    return out.getvalue()


class _Zeros(io.RawIOBase):
    def readable(self) -> bool:
        return True

    def readinto(self, buffer) -> int:
        buffer[:] = bytes(len(buffer))
        return len(buffer)


def _zeros_tar_bz2(size: int) -> bytes:
    out = io.BytesIO()
    with tarfile.open(fileobj=out, mode="w:bz2") as archive:
        info = tarfile.TarInfo("bomb.stl")
        info.size = size
        archive.addfile(info, io.BufferedReader(_Zeros()))
    return out.getvalue()


@pytest.mark.slow
@pytest.mark.parametrize(("name", "bomb"), [
    ("bomb.stl.bz2", _zeros_bz2), ("bomb.zip", _zeros_zip),
    ("bomb.tar.bz2", _zeros_tar_bz2),
])
def test_a_decompression_bomb_is_refused_while_decompressing(tmp_path, name, bomb):
    data = bomb(80 * MiB)  # 80 MiB of content, over the 64 MiB limit
    assert len(data) < 200_000
    (tmp_path / name).write_bytes(data)
    tracemalloc.start()
    start = time.perf_counter()
    try:
        with pytest.raises(HydroModelError, match=rf"link 'body'.*mesh '.*{name}'.*decompressed"
                                                  r".*exceed the limit of 67,108,864 bytes .*"
                                                  r"UVMS_MAX_MESH_BYTES"):
            _load(tmp_path, name)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert peak < 16 * MiB  # streamed: never the whole content in memory
    assert time.perf_counter() - start < 30.0


def test_the_limit_on_decompressed_content_follows_the_mesh_limit(tmp_path, monkeypatch):
    (tmp_path / "box.stl.bz2").write_bytes(bz2.compress(_box_stl()))
    _load(tmp_path, "box.stl.bz2")
    monkeypatch.setenv("UVMS_MAX_MESH_BYTES", "500")
    with pytest.raises(HydroModelError, match="stopped after .* exceed the limit of 500 bytes"):
        _load(tmp_path, "box.stl.bz2")


def test_an_archive_inside_an_archive_is_refused(tmp_path):
    inner = _zip({"box.stl": _box_stl()})
    (tmp_path / "box.tar.gz").write_bytes(_tar_gz({"inner.zip": inner}))
    with pytest.raises(HydroModelError, match=r"compressed file 'inner.zip' \(an archive inside"):
        _load(tmp_path, "box.tar.gz")
    (tmp_path / "box.zip.bz2").write_bytes(bz2.compress(inner))
    with pytest.raises(HydroModelError, match="compressed file 'box.zip'"):
        _load(tmp_path, "box.zip.bz2")


def test_a_broken_archive_is_one_error(tmp_path):
    (tmp_path / "box.stl.bz2").write_bytes(b"BZh9 not really")
    with pytest.raises(HydroModelError, match=r"mesh '.*box.stl.bz2'.*cannot be decompressed "
                                              r"as .bz2"):
        _load(tmp_path, "box.stl.bz2")


def test_a_collada_mesh_with_entities_is_refused(tmp_path):
    dae = ('<?xml version="1.0"?><!DOCTYPE COLLADA [<!ENTITY e "x">]>'
           '<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">'
           "<asset>&e;</asset></COLLADA>")
    (tmp_path / "m.dae").write_text(dae)
    with pytest.raises(HydroModelError, match=r"mesh '.*m.dae'.*DTD, entities"):
        _load(tmp_path, "m.dae")
