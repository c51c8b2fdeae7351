"""Real arms from the example-robot-data wheel, mounted on the paper's vehicle as they are.

The UR5 (14 mesh references, massless frames, a ``world`` root) and the Panda (mesh
collisions, massless frames, mimic fingers) load without edits, the Pinocchio path
equals the Kane path on them, their collision-mesh volumes equal trimesh's own, and
they simulate and export to HTML with their meshes. Skipped only when the wheel is
not installed (it is in the ``[test]`` extra).
"""

from pathlib import Path

import numpy as np
import pytest
import trimesh

from uvms_pin.cli import main
from uvms_pin.kane.check import run_check
from uvms_pin.presets import mount
from uvms_pin.readers import installed_package_roots
from uvms_pin.system import UVMS

ROOTS = installed_package_roots()
pytestmark = pytest.mark.skipif("example-robot-data" not in ROOTS,
                                reason="example-robot-data is not installed")
ARMS = {
    "ur5": "robots/ur_description/urdf/ur5_robot.urdf",
    "panda": "robots/panda_description/urdf/panda.urdf",
}
MOUNT_POSE = (0.3, 0.0, -0.25, np.pi, 0.0, 0.0)  # under the vehicle's front, hanging down


def _arm_path(name: str) -> Path:
    return ROOTS["example-robot-data"] / ARMS[name]


@pytest.fixture(scope="module", params=sorted(ARMS))
def mounted(request, tmp_path_factory):
    out = tmp_path_factory.mktemp(request.param) / f"{request.param}_on_paper.urdf"
    out.write_text(mount(_arm_path(request.param), on="paper", at=MOUNT_POSE,
                         output_dir=out.parent))
    return request.param, out


def test_arm_alone_loads_without_edits():
    uvms = UVMS.from_urdf(_arm_path("ur5"))
    assert uvms.nv == 6 + 6
    assert "ee_link" in uvms.bodies.names  # the massless frame on a fixed joint keeps its box


@pytest.mark.slow
def test_mounted_arm_loads_and_the_two_paths_agree(mounted):
    name, path = mounted
    uvms = UVMS.from_urdf(path)
    assert uvms.description.root_link == "vehicle"
    assert "world" not in uvms.description.links
    report = run_check(path, n_states=2, seed=1)
    assert report.passed, report


def test_mesh_volumes_equal_trimesh(mounted):
    _, path = mounted
    uvms = UVMS.from_urdf(path)
    checked = 0
    for link in uvms.description.links.values():
        for c in link.collisions:
            if c.kind != "mesh":
                continue
            # trimesh subtracts the shells that face inward; those of these meshes are sealed
            # cavities inside solid parts, which the water does not reach (issue 33: a
            # nested shell is not counted): the volume is the outward shells' sum
            parts = trimesh.load(c.mesh_path, force="mesh").split(only_watertight=False)
            outer = sum(p.volume for p in parts if p.volume > 0.0)
            assert c.shape.volume == pytest.approx(outer, rel=1e-9), c.mesh_path
            checked += 1
        if any(c.kind == "mesh" for c in link.collisions):
            row = uvms.bodies[link.name]
            assert row.volume == pytest.approx(sum(c.shape.volume for c in link.collisions))
    assert checked >= 7


@pytest.mark.slow
@pytest.mark.cli
def test_mounted_arm_simulates_and_exports_html(mounted, tmp_path):
    name, path = mounted
    traj = tmp_path / "t.npz"
    html = tmp_path / "t.html"
    code = main(["simulate", str(path), "--duration", "0.2", "--dt", "0.01",
                 "--output-dt", "0.05", "--quiet", "-o", str(traj)])
    assert code == 0
    share = ROOTS["example-robot-data"].parent
    code = main(["export-html", str(traj), "-o", str(html),
                 "--mesh-dir", str(share)])
    assert code == 0
    page = html.read_text()
    # the page embeds every mesh the arm's links draw (meshcat packs each file's bytes):
    # it is larger than all of them together, and dropping the meshes would shrink it below
    from uvms_pin.viz.visuals import link_visuals

    visuals = link_visuals(UVMS.from_urdf(path).description, mesh_dirs=[share])
    meshes = {v.mesh_file for specs in visuals.values() for v in specs if v.kind == "mesh"}
    assert len(meshes) >= 7 and all(m is not None and m.is_file() for m in meshes)
    assert len(page) > sum(m.stat().st_size for m in meshes)


@pytest.mark.slow
def test_docs_urdf_example_runs(tmp_path, monkeypatch, capsys):
    import re

    docs = Path(__file__).resolve().parents[2] / "docs" / "urdf.md"
    blocks = [b for b in re.findall(r"```python\n(.*?)```", docs.read_text(), re.S)
              if "mount(" in b]  # the mounting example (other blocks run from the repo root)
    assert len(blocks) == 1
    monkeypatch.chdir(tmp_path)
    for block in blocks:
        exec(compile(block, "docs/urdf.md", "exec"), {})
    out = capsys.readouterr().out.split()
    assert out[:3] == ["12", "mesh", "upperarm.stl"] and out[-1] == "True"


@pytest.mark.cli
def test_cli_mount_and_info_sources(tmp_path, capsys):
    out = tmp_path / "panda_on_paper.urdf"
    assert main(["mount", str(_arm_path("panda")), "--on", "paper", "--at",
                 "0.3 0 -0.25 3.14159 0 0", "-o", str(out)]) == 0
    assert main(["info", str(out)]) == 0
    text = capsys.readouterr().out
    assert "inferred from collision meshes" in text
    assert "divergence theorem over the closed mesh 'link3.stl'" in text
    assert main(["mount", str(_arm_path("panda")), "--at", "1 2 3"]) == 2  # argparse: one line
    assert "expected 6 finite numbers" in capsys.readouterr().err


def test_panda_mimic_fingers_are_locked_with_their_leader(tmp_path):
    path = tmp_path / "panda_on_paper.urdf"
    path.write_text(mount(_arm_path("panda"), on="paper", at=MOUNT_POSE, output_dir=tmp_path))
    uvms = UVMS.from_urdf(path)
    assert set(uvms.locked_joints) == {"panda_finger_joint1", "panda_finger_joint2"}
    assert uvms.nv == 6 + 7
    from uvms_pin.errors import URDFStructureError

    with pytest.raises(URDFStructureError, match=r"joint 'panda_finger_joint2'.*mimics joint "
                                                 r"'panda_finger_joint1'.*lock both"):
        UVMS.from_urdf(path, locked_joints=())
