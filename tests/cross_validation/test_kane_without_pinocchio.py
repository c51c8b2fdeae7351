"""uvms_pin.kane works where Pinocchio cannot be imported, and its sources never import it."""

import ast
import json
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest

from hydrodynamics import Fluid
from uvms_pin.kane import KaneUVMS

from conftest import TEST_URDFS

ROOT = Path(__file__).resolve().parents[2]
KANE = ROOT / "uvms_pin" / "kane"
FORBIDDEN = ("pinocchio", "uvms_pin.system", "uvms_pin.model", "uvms_pin.dynamics.kinematics",
             "uvms_pin.dynamics.environment", "uvms_pin.dynamics.body_arrays")

SCRIPT = textwrap.dedent("""
    import json, sys
    sys.modules["pinocchio"] = None          # any `import pinocchio` raises ImportError
    try:
        import pinocchio  # noqa: F401
    except ImportError:
        pass
    else:
        raise SystemExit("pinocchio is still importable")
    import numpy as np
    from uvms_pin.kane import KaneUVMS
    from hydrodynamics import Fluid
    out = {}
    for path in sys.argv[1:]:
        kane = KaneUVMS.from_urdf(None if path == "-" else path, fluid=Fluid(current=(0.5, 0, 0)))
        q = kane.neutral()
        q[3:7] = [0.1, 0.2, 0.3, 0.927]
        q[3:7] /= np.linalg.norm(q[3:7])
        v = np.linspace(-1.0, 1.0, kane.nv)
        out[path] = {"a": kane.forward_dynamics(q, v, np.ones(kane.nv)).tolist(),
                     "names": list(kane.joint_names)}
    import argparse
    from uvms_pin.cli.check import add_command   # registering `uvms check` is free
    add_command(argparse.ArgumentParser().add_subparsers())
    loaded = sorted(m for m, module in sys.modules.items()
                    if module is not None and m.startswith(("pinocchio", "uvms_pin")))
    out["modules"] = loaded
    print(json.dumps(out))
""")


@pytest.mark.slow
def test_kane_runs_without_pinocchio():
    paths = ["-", str(TEST_URDFS["branched"])]
    result = subprocess.run([sys.executable, "-c", SCRIPT, *paths], capture_output=True,
                            text=True, cwd=ROOT, check=False)
    assert result.returncode == 0, result.stderr
    out = json.loads(result.stdout)
    for module in out["modules"]:
        assert not module.startswith(FORBIDDEN), module
    assert "uvms_pin.kane.system" in out["modules"]
    for path in paths:
        kane = KaneUVMS.from_urdf(None if path == "-" else path, fluid=Fluid(current=(0.5, 0, 0)))
        q = kane.neutral()
        q[3:7] = np.array([0.1, 0.2, 0.3, 0.927]) / np.linalg.norm([0.1, 0.2, 0.3, 0.927])
        v = np.linspace(-1.0, 1.0, kane.nv)
        np.testing.assert_array_equal(out[path]["a"],
                                      kane.forward_dynamics(q, v, np.ones(kane.nv)))
        assert tuple(out[path]["names"]) == kane.joint_names


def _imports(tree: ast.AST, *, top_level_only: bool) -> list[str]:
    nodes = tree.body if top_level_only else list(ast.walk(tree))
    names = []
    for node in nodes:
        if isinstance(node, ast.Import):
            names += [alias.name for alias in node.names]
        elif isinstance(node, ast.ImportFrom) and node.module:
            names.append(node.module)
    return names


def test_kane_sources_do_not_import_the_pinocchio_path():
    files = sorted(KANE.glob("*.py"))
    assert {f.name for f in files} >= {"__init__.py", "system.py", "check.py"}
    for file in files:
        tree = ast.parse(file.read_text())
        # check.py compares both paths: it may import the Pinocchio path inside a function
        names = _imports(tree, top_level_only=file.name == "check.py")
        bad = [n for n in names if n.startswith(FORBIDDEN)]
        assert not bad, f"{file.name} imports {bad}"
    init = ast.parse((KANE / "__init__.py").read_text())
    assert not any("check" in n for n in _imports(init, top_level_only=False))
