"""Public functions of the library that no test runs, from a coverage data file.

Run after ``coverage run -m pytest -n 0`` (one process) from the repository root (docs/testing.md)::

    python .ci/coverage_report.py            # markdown on stdout

A function counts as public when its name and its class's name (for a method) have no
leading underscore and its module is not private (``_name.py``); it is "not run" when
none of the lines of its body was executed. Abstract methods and protocol stubs (a body of
``...``, ``raise NotImplementedError`` or ``@abstractmethod``) are left out. The compiled
core is C++ (``uvms_pin/native/src``), outside what coverage measures; its Python boundary
(``uvms_pin/dynamics/fast.py``, ``uvms_pin/native/__init__.py``) is measured like the rest.
"""

from __future__ import annotations

import ast
import sys
from pathlib import Path

import coverage

ROOT = Path(__file__).resolve().parents[1]
PACKAGES = ("hydrodynamics", "uvms_pin", "sims")
CORE: set[str] = set()  # files listed apart (none since the numba kernel left, issue 13)


def is_stub(node) -> bool:
    """An abstract method or a protocol's ``...``: nothing to run."""
    if any("abstractmethod" in ast.unparse(d) for d in node.decorator_list):
        return True
    body = [b for b in node.body
            if not (isinstance(b, ast.Expr) and isinstance(b.value, ast.Constant))]
    return (not body or all(isinstance(b, ast.Raise) and "NotImplementedError" in ast.unparse(b)
                            for b in body))


def is_compiled(node) -> bool:
    """A function compiled by numba (coverage cannot see it run)."""
    return any("njit" in ast.unparse(d) or "jit(" in ast.unparse(d)
               for d in node.decorator_list)


def public_functions(path: Path):
    """(qualified name, first body line, last line) of each public function of a module."""
    tree = ast.parse(path.read_text(encoding="utf-8"))

    def visit(node, prefix):
        for child in ast.iter_child_nodes(node):
            if isinstance(child, ast.ClassDef) and not child.name.startswith("_"):
                yield from visit(child, f"{prefix}{child.name}.")
            elif isinstance(child, (ast.FunctionDef, ast.AsyncFunctionDef)):
                if child.name.startswith("_") or is_stub(child):
                    continue
                body = child.body
                if (body and isinstance(body[0], ast.Expr)
                        and isinstance(getattr(body[0], "value", None), ast.Constant)):
                    body = body[1:] or body  # skip the docstring
                yield (f"{prefix}{child.name}", body[0].lineno, child.end_lineno,
                       is_compiled(child))

    yield from visit(tree, "")


def main() -> int:
    """Print the public functions no test ran, as markdown, from ``.coverage``."""
    data = coverage.Coverage(data_file=str(ROOT / ".coverage"))
    data.load()
    measured = data.get_data()
    files = {Path(f).resolve(): f for f in measured.measured_files()}
    missing, compiled = [], []
    count = 0
    for package in PACKAGES:
        for path in sorted((ROOT / package).rglob("*.py")):
            rel = path.relative_to(ROOT).as_posix()
            if path.name.startswith("_") and path.name != "__init__.py":
                continue
            lines = set(measured.lines(files[path.resolve()]) or ()) if path.resolve() in files \
                else set()
            for name, first, last, jit in public_functions(path):
                count += 1
                if not lines & set(range(first, last + 1)):
                    (compiled if jit or rel in CORE else missing).append(f"{rel}::{name}")
    print(f"public functions: {count}; run by no test: {len(missing)} (+ {len(compiled)} "
          "listed apart)")
    for item in missing:
        print(f"- `{item}`")
    print("\ncompiled or in the core being replaced:")
    for item in compiled:
        print(f"- `{item}`")
    return 0


if __name__ == "__main__":
    sys.exit(main())
