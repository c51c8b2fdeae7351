"""The nesting depth of XML and the link count of a URDF are bounded, with stated limits.

Before: 200,000 nested elements in a URDF, or in the URDF text inside a trajectory
file, crashed ``uvms info`` and ``uvms export-html`` (a segmentation fault); a few
thousand were blamed on "Pinocchio cannot build the model"; 10^5 links took 282 s and
6.6 GB before a MemoryError.
"""

from __future__ import annotations

import os
import subprocess
import sys
import time

import pytest

from uvms_pin import UVMS
from uvms_pin.cli import EXIT_ERROR
from uvms_pin.errors import URDFError, URDFStructureError
from uvms_pin.kane import KaneUVMS
from uvms_pin.readers.xml_text import XMLDepthError, check_nesting_depth

from helpers import box, joint, link, robot
from hostile_files import still_trajectory

SMALL = robot(link("base", box()), link("arm", box("0.1 0.1 0.1")), joint("j", "base", "arm"))


def _deep(levels: int) -> str:
    """A URDF whose base link holds ``levels`` nested elements (depth levels + 2)."""
    return SMALL.replace("</link>", "<a>" * levels + "</a>" * levels + "</link>", 1)


def _uvms(*argv: str) -> subprocess.CompletedProcess:
    env = {k: v for k, v in os.environ.items() if not k.startswith("UVMS_MAX_")}
    return subprocess.run([sys.executable, "-m", "uvms_pin.cli", *argv], capture_output=True,
                          text=True, timeout=300, env=env)


def _one_line(result: subprocess.CompletedProcess, *parts: str) -> None:
    assert result.returncode == EXIT_ERROR, (result.returncode, result.stderr[-500:])
    assert result.stderr.count("\n") == 1 and "Traceback" not in result.stderr
    for part in parts:
        assert part in result.stderr


@pytest.mark.slow
def test_deep_urdf_file_is_refused_by_info_not_crashed(tmp_path):
    path = tmp_path / "deep.urdf"
    path.write_text(_deep(200_000))
    start = time.perf_counter()
    _one_line(_uvms("info", str(path)), "deep.urdf",
              "nesting depth 200,002 exceeds the limit 100")
    assert time.perf_counter() - start < 60.0


@pytest.mark.slow
def test_deep_urdf_inside_a_trajectory_is_refused_by_export_html(tmp_path):
    uvms = UVMS.from_urdf_text(SMALL)
    npz = tmp_path / "deep.npz"
    still_trajectory(uvms, meta={"urdf_text": _deep(200_000)}).save(npz)
    _one_line(_uvms("export-html", str(npz), "-o", str(tmp_path / "page.html")),
              "nesting depth 200,002 exceeds the limit 100")
    assert not (tmp_path / "page.html").exists()


@pytest.mark.parametrize("loader", [UVMS.from_urdf, KaneUVMS.from_urdf])
def test_deep_nesting_is_named_as_such_not_blamed_on_pinocchio(write_urdf, loader):
    path = write_urdf(_deep(3000))
    with pytest.raises(XMLDepthError, match=r"model.urdf.*nesting depth 3,002 exceeds the "
                                            r"limit 100 .*UVMS_MAX_XML_DEPTH") as info:
        loader(path)
    assert "Pinocchio" not in str(info.value)
    assert isinstance(info.value, URDFError)


def test_the_depth_limit_is_stated_and_overridable(monkeypatch):
    assert check_nesting_depth(_deep(98)) == 100  # at the limit: accepted
    UVMS.from_urdf_text(_deep(98))
    with pytest.raises(XMLDepthError, match="nesting depth 101 exceeds the limit 100"):
        UVMS.from_urdf_text(_deep(99))
    monkeypatch.setenv("UVMS_MAX_XML_DEPTH", "2")
    with pytest.raises(XMLDepthError, match="nesting depth 4 exceeds the limit 2"):
        UVMS.from_urdf_text(SMALL)
    monkeypatch.setenv("UVMS_MAX_XML_DEPTH", "200")
    UVMS.from_urdf_text(_deep(99))


def test_the_depth_scan_skips_what_is_not_an_element():
    text = ('<a x="<b>" y=\'<c>\'><!-- <d><d> --><![CDATA[<e><e>]]><?pi <f>?><g/>'
            "<h><i></i></h></a>")
    assert check_nesting_depth(text) == 3


def _many_links(n: int) -> str:
    links = "".join(link(f"l{i}", box("0.1 0.1 0.1"), mass=1.0) for i in range(n))
    joints = "".join(joint(f"j{i}", "l0", f"l{i}", kind="fixed") for i in range(1, n))
    return robot(links, joints)


@pytest.mark.slow
def test_the_link_count_is_bounded_before_the_model_is_built(tmp_path):
    path = tmp_path / "many.urdf"
    path.write_text(_many_links(10_001))
    start = time.perf_counter()
    _one_line(_uvms("info", str(path)), "many.urdf", "<link>: 10,001 elements exceed the limit "
              "of 10,000 elements on the links (or joints) of one URDF", "UVMS_MAX_LINKS")
    assert time.perf_counter() - start < 30.0


def test_the_link_limit_counts_joints_too_and_is_overridable(monkeypatch):
    text = _many_links(4)
    UVMS.from_urdf_text(text)
    monkeypatch.setenv("UVMS_MAX_LINKS", "3")
    with pytest.raises(URDFStructureError, match=r"<link>: 4 elements exceed the limit of 3 "):
        UVMS.from_urdf_text(text)
    from uvms_pin.readers import parse_urdf_text

    assert len(parse_urdf_text(text, max_links=4).root.findall("link")) == 4
    with pytest.raises(URDFStructureError, match=r"<joint>: 3 elements exceed the limit of 2"):
        parse_urdf_text(robot(link("a"), *(joint(f"j{i}", "a", "a") for i in range(3))),
                        max_links=2)


def test_the_documented_limits_are_the_code_s():
    from pathlib import Path

    from uvms_pin.limits import MAX_LINKS, MAX_MESH_BYTES, MAX_XML_DEPTH

    docs = Path(__file__).parents[2] / "docs"
    urdf = (docs / "urdf.md").read_text(encoding="utf-8")
    table = (docs / "robustness.md").read_text(encoding="utf-8")
    assert f"at most {MAX_XML_DEPTH.default} deep" in urdf
    assert f"at most {MAX_LINKS.default:,} links and {MAX_LINKS.default:,} joints" in urdf
    assert f"at most {MAX_MESH_BYTES.default // 2**20} MiB" in urdf
    for limit, shown in ((MAX_XML_DEPTH, f"{MAX_XML_DEPTH.default}"),
                         (MAX_LINKS, f"{MAX_LINKS.default:,}")):
        assert f"| `{limit.env}` | `{limit.keyword}` | {shown} |" in table
