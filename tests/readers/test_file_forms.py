"""One small model written in every form a valid XML file may take; every reader agrees.

The forms: an XML declaration with ``encoding="utf-8"`` (what SolidWorks, Onshape and
xacro write) and with ``encoding="ISO-8859-1"``, a UTF-8 byte order mark, a UTF-16
file, CRLF line ends, comments and processing instructions before the root. The
model's link and joint names are not ASCII ("bras_épaule"). ``from_urdf``,
``KaneUVMS.from_urdf`` and each ``uvms`` command that reads a model file (info,
simulate, check, export-html of the simulated trajectory, mount as the arm) must
read each form and find the same model as the plain file.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from uvms_pin import UVMS
from uvms_pin.cli import main
from uvms_pin.kane import KaneUVMS

from helpers import box, cylinder, joint, link

ARM_LINK = "bras_épaule"
ARM_JOINT = "épaule_tourne"
BODY = "\n".join([
    '<robot name="véhicule">',
    "  " + link("coque", box("0.6 0.4 0.3"), mass=40.0),
    "  " + link(ARM_LINK, cylinder(0.04, 0.3, '<origin xyz="0 0 0.15"/>'), mass=1.5,
                com="0 0 0.15"),
    "  " + joint(ARM_JOINT, "coque", ARM_LINK, xyz="0.3 0 -0.15", limits="-2 2"),
    "</robot>",
    "",
])
PLAIN = BODY
FORMS: dict[str, bytes] = {
    "plain": PLAIN.encode("utf-8"),
    "declared_utf8": ('<?xml version="1.0" encoding="utf-8"?>\n' + BODY).encode("utf-8"),
    "declared_latin1": ('<?xml version="1.0" encoding="ISO-8859-1"?>\n' + BODY).encode(
        "iso-8859-1"),
    "bom_utf8": ('\ufeff<?xml version="1.0" encoding="UTF-8"?>\n' + BODY).encode("utf-8"),
    "bom_only": ("\ufeff" + BODY).encode("utf-8"),
    "utf16": ('<?xml version="1.0" encoding="UTF-16"?>\n' + BODY).encode("utf-16"),
    "crlf": ('<?xml version="1.0" encoding="utf-8"?>\r\n' + BODY.replace("\n", "\r\n")).encode(
        "utf-8"),
    "prolog": ('<?xml version="1.0" encoding="utf-8"?>\n<!-- exported by hand -->\n'
               '<?xml-stylesheet type="text/xsl" href="robot.xsl"?>\n<!-- é -->\n'
               + BODY).encode("utf-8"),
}


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    folder = tmp_path_factory.mktemp("forms")
    paths = {}
    for name, raw in FORMS.items():
        paths[name] = folder / f"{name}.urdf"
        paths[name].write_bytes(raw)
    return paths


@pytest.fixture(scope="module")
def plain_model(files):
    return UVMS.from_urdf(files["plain"])


def _summary(uvms) -> tuple:
    q = uvms.neutral()
    q[7] = 0.4
    v = np.linspace(-0.3, 0.4, uvms.nv)
    return (uvms.joint_names, tuple(sorted(uvms.description.links)),
            np.round(uvms.mass_matrix(q), 12).tobytes(),
            np.round(uvms.nonlinear_effects(q, v), 12).tobytes())


def test_the_forms_differ_in_bytes():
    assert len(set(FORMS.values())) == len(FORMS)
    assert "é".encode("iso-8859-1") in FORMS["declared_latin1"]  # one byte, not UTF-8


@pytest.mark.parametrize("form", sorted(FORMS))
def test_from_urdf_reads_each_form_alike(files, plain_model, form):
    uvms = UVMS.from_urdf(files[form])
    assert uvms.joint_names == (ARM_JOINT,)
    assert ARM_LINK in uvms.description.links
    assert _summary(uvms) == _summary(plain_model)
    raw = files[form].read_bytes()
    text = raw.decode({"declared_latin1": "iso-8859-1", "utf16": "utf-16"}.get(form, "utf-8"))
    for given in (raw, text):  # the bytes, and the text with its declaration
        assert _summary(UVMS.from_urdf_text(given)) == _summary(plain_model)


@pytest.mark.parametrize("form", sorted(FORMS))
def test_kane_path_reads_each_form(files, plain_model, form):
    kane = KaneUVMS.from_urdf(files[form])
    q = plain_model.neutral()
    q[7] = 0.4
    np.testing.assert_allclose(kane.mass_matrix(q), plain_model.mass_matrix(q),
                               rtol=1e-12, atol=1e-12)


def _commands(path: Path, out: Path, capsys) -> dict[str, object]:
    """What each command that reads a model file makes of ``path`` (outputs in ``out``)."""
    from uvms_pin.sim import Trajectory

    found: dict[str, object] = {}
    assert main(["info", str(path)]) == 0, capsys.readouterr().err
    found["info"] = capsys.readouterr().out.replace(str(path), "MODEL")
    assert main(["check", str(path), "--states", "2"]) == 0, capsys.readouterr().err
    found["check"] = capsys.readouterr().out.replace(str(path), "MODEL")
    npz = out / "run.npz"
    assert main(["simulate", str(path), "--duration", "0.05", "--quiet", "-o", str(npz)]) == 0
    trajectory = Trajectory.load(npz)
    found["simulate"] = (trajectory.q.tobytes(), trajectory.meta["model"])
    html = out / "run.html"
    assert main(["export-html", str(npz), "-o", str(html)]) == 0
    found["export-html"] = len(html.read_bytes())
    mounted = out / "mounted.urdf"
    assert main(["mount", str(path), "-o", str(mounted)]) == 0
    found["mount"] = _summary(UVMS.from_urdf(mounted))
    capsys.readouterr()
    return found


_PLAIN: dict[str, object] = {}
"""The commands' results on the plain file, computed by the first test that needs them."""


@pytest.mark.slow
@pytest.mark.cli
@pytest.mark.parametrize("form", sorted(set(FORMS) - {"plain"}))
def test_every_model_command_reads_each_form(files, form, tmp_path, capsys):
    if not _PLAIN:
        (tmp_path / "plain").mkdir()
        _PLAIN.update(_commands(files["plain"], tmp_path / "plain", capsys))
    found = _commands(files[form], tmp_path, capsys)
    plain = _PLAIN
    assert ARM_JOINT in found["info"] and ARM_LINK in found["info"]
    assert found["simulate"][1] == "véhicule"
    assert found == plain
