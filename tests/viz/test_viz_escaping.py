"""Names from the model are escaped for where they land in the page; textures stay out.

Before: a joint named ``<!--<script>`` put ``<!--<script>`` into the overlay's JSON
``<script>`` element, which makes the HTML tokenizer read on past ``</script>`` and
blanks the page; a COLLADA texture hidden in an XML entity survived the stripping of
``<library_images>`` (the browser expands the entity), so the "offline" page fetched a
URL.
"""

from __future__ import annotations

import html
import json
import re

import numpy as np
import pytest
from viz_support import decode_commands, kinematic_trajectory, set_objects

from uvms_pin import UVMS
from uvms_pin.viz import VisualizationError, export_html
from uvms_pin.viz.page import OVERLAY_ELEMENT_ID

from helpers import box, joint, link, robot

JOINT = "<!--<script>"
LINK = "</script><b>bold</b>\u2028&amp;"
ROBOT = "<i>r</i> & co"


def _attr(name: str) -> str:
    return html.escape(name, quote=True)


@pytest.fixture(scope="module")
def page(tmp_path_factory):
    text = robot(link("base", box()), link(_attr(LINK), box("0.1 0.1 0.1")),
                 joint(_attr(JOINT), "base", _attr(LINK)), name=_attr(ROBOT))
    uvms = UVMS.from_urdf_text(text)
    assert uvms.joint_names == (JOINT,) and LINK in uvms.description.links
    t = np.linspace(0.0, 1.0, 3)
    path = tmp_path_factory.mktemp("escaping") / "page.html"
    export_html(uvms, kinematic_trajectory(uvms, t, np.zeros((3, 1))), path)
    return path.read_text(encoding="utf-8")


def _script_texts(page: str) -> list[tuple[str, str]]:
    """(start tag, text) of each <script>, cut where an HTML tokenizer would cut it."""
    out = []
    for start in re.finditer(r"<script\b[^>]*>", page):
        end = page.lower().find("</script", start.end())
        out.append((start.group(0), page[start.end():end]))
    return out


def test_json_scripts_hold_nothing_that_changes_the_tokenizer(page):
    data = [(tag, body) for tag, body in _script_texts(page) if "application/json" in tag]
    assert len(data) == 2  # the overlay table and the commands
    for tag, body in data:
        assert not re.search(r"<!--|<script|</|[<>&\u2028\u2029]", body, re.IGNORECASE), tag
        json.loads(body)  # each element's text is the whole JSON document


def test_names_survive_the_escaping(page):
    overlay = next(body for tag, body in _script_texts(page) if OVERLAY_ELEMENT_ID in tag)
    assert json.loads(overlay)["joint_names"] == [JOINT]
    assert f"<title>{html.escape(ROBOT)} (uvms-pin)</title>" in page
    assert html.escape(ROBOT) + ":" in page  # the caption
    assert ROBOT not in page and "<b>bold</b>" not in page


def test_every_script_element_ends_where_it_should(page):
    assert len(re.findall(r"<script\b", page)) == 4
    assert page.count("</script>") == 4
    assert page.rstrip().endswith("</html>")


DAE = """<?xml version="1.0"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  {images}
  <library_geometries/>
</COLLADA>
"""
HIDDEN = ('<!DOCTYPE COLLADA [<!ENTITY images "&#60;library_images>&#60;image id=\'t\'>'
          '&#60;init_from>https://example.com/t.png&#60;/init_from>&#60;/image>'
          '&#60;/library_images>">]>')


def _meshy(tmp_path, dae: str):
    (tmp_path / "hull.dae").write_text(dae, encoding="utf-8")
    text = robot(link("base", box() + '<visual><geometry><mesh filename="hull.dae"/>'
                              "</geometry></visual>"),
                 link("arm", box("0.1 0.1 0.1")), joint("j", "base", "arm"))
    (tmp_path / "m.urdf").write_text(text)
    uvms = UVMS.from_urdf(tmp_path / "m.urdf")
    t = np.linspace(0.0, 1.0, 3)
    return uvms, kinematic_trajectory(uvms, t, np.zeros((3, 1)))


def test_a_texture_hidden_in_an_entity_is_refused_not_fetched(tmp_path):
    dae = DAE.format(images="&images;").replace("<COLLADA", HIDDEN + "\n<COLLADA", 1)
    uvms, trajectory = _meshy(tmp_path, dae)
    out = tmp_path / "page.html"
    with pytest.raises(VisualizationError, match=r"link 'base': mesh '.*hull.dae': .*DTD or "
                                                 r"entities, which are refused"):
        export_html(uvms, trajectory, out)
    assert not out.exists()


def test_images_are_stripped_whatever_their_form(tmp_path):
    images = ('<library_images><image id="a"/><image id="b"><init_from>'
              "https://example.com/b.png</init_from></image></library_images>"
              "<library_images/>")
    uvms, trajectory = _meshy(tmp_path, DAE.format(images=images))
    page = export_html(uvms, trajectory, tmp_path / "page.html").read_text()
    geometry = set_objects(decode_commands(page))["/meshcat/world/links/base/visual_0"][
        "geometries"][0]
    assert geometry["format"] == "dae" and "<library_geometries/>" in geometry["data"]
    assert "example.com" not in geometry["data"] and "library_images" not in geometry["data"]
    assert "example.com" not in page
