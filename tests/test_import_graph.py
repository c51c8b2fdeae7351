"""The import graph of the packages: no circle, and each layer imports only from below.

The graph is read from the source (every ``import`` and ``from ... import`` at any depth
of a module, except under ``if TYPE_CHECKING:``), as docs/design.md draws it: a name
imported from a package counts as its submodule when there is one, else as the package.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PACKAGES = ("hydrodynamics", "uvms_pin")


def _modules() -> dict[str, Path]:
    found = {}
    for package in PACKAGES:
        for path in (ROOT / package).rglob("*.py"):
            parts = list(path.relative_to(ROOT).with_suffix("").parts)
            if parts[-1] == "__init__":
                parts = parts[:-1]
            found[".".join(parts)] = path
    return found


MODULES = _modules()


def _facade_names() -> dict[str, dict[str, str]]:
    """Per package: the names its ``__init__`` imports -> the module they come from."""
    names: dict[str, dict[str, str]] = {}
    for module, path in MODULES.items():
        if path.name != "__init__.py":
            continue
        table = names.setdefault(module, {})
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, ast.ImportFrom) and node.module in MODULES:
                for alias in node.names:
                    table[alias.asname or alias.name] = node.module
    return names


FACADES = _facade_names()


def _resolve(base: str, name: str) -> str:
    """The module a ``from base import name`` reads: a submodule, the module a package's
    ``__init__`` takes the name from (followed through facades), or ``base``."""
    seen = set()
    while f"{base}.{name}" not in MODULES and name in FACADES.get(base, {}) and base not in seen:
        seen.add(base)
        base = FACADES[base][name]
    return f"{base}.{name}" if f"{base}.{name}" in MODULES else base


def _imported(tree: ast.AST, module: str, is_package: bool) -> set[str]:
    """Module names imported by a parsed module (outside ``if TYPE_CHECKING:``)."""
    names: set[str] = set()
    skipped = {id(n) for node in ast.walk(tree) if isinstance(node, ast.If)
               and "TYPE_CHECKING" in ast.unparse(node.test) for n in ast.walk(node)}
    for node in ast.walk(tree):
        if id(node) in skipped:
            continue
        if isinstance(node, ast.Import):
            names.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:  # a relative import
                anchor = module.split(".") if is_package else module.split(".")[:-1]
                anchor = anchor[: len(anchor) - node.level + 1]
                base = ".".join([*anchor, base] if base else anchor)
            for alias in node.names:
                names.add(_resolve(base, alias.name))
    return {n for n in names if n in MODULES}


def _graph() -> dict[str, set[str]]:
    graph = {}
    for module, path in MODULES.items():
        tree = ast.parse(path.read_text(encoding="utf-8"))
        edges = _imported(tree, module, path.name == "__init__.py")
        graph[module] = {e for e in edges if e != module}
    return graph


GRAPH = _graph()


def _circles(graph: dict[str, set[str]]) -> list[list[str]]:
    """Strongly connected sets of two or more modules (Tarjan), a package's __init__ left
    out as a facade (its own imports are not followed, as cycles.py does)."""
    facades = {m for m, p in MODULES.items() if p.name == "__init__.py"}
    edges = {m: ({e for e in out if e not in facades} if m not in facades else set())
             for m, out in graph.items()}
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    found: list[list[str]] = []

    def visit(node: str) -> None:
        index[node] = low[node] = len(index)
        stack.append(node)
        on_stack.add(node)
        for nxt in edges[node]:
            if nxt not in index:
                visit(nxt)
                low[node] = min(low[node], low[nxt])
            elif nxt in on_stack:
                low[node] = min(low[node], index[nxt])
        if low[node] == index[node]:
            group = []
            while True:
                top = stack.pop()
                on_stack.discard(top)
                group.append(top)
                if top == node:
                    break
            if len(group) > 1:
                found.append(sorted(group))

    for node in edges:
        if node not in index:
            visit(node)
    return found


def test_the_walk_finds_a_planted_circle():
    graph = {m: set(e) for m, e in GRAPH.items()}
    graph["uvms_pin.readers.numbers"].add("uvms_pin.system")
    assert any("uvms_pin.system" in c and "uvms_pin.readers.numbers" in c
               for c in _circles(graph))


def test_there_is_no_import_circle():
    assert _circles(GRAPH) == []


def _importers_of(prefix: str) -> set[str]:
    return {m for m, out in GRAPH.items()
            if any(e == prefix or e.startswith(prefix + ".") for e in out)}


@pytest.mark.parametrize("layer, allowed", [
    ("uvms_pin.cli", ("uvms_pin.cli", "uvms_pin.benchmarks.__main__")),
    ("uvms_pin.studies", ("uvms_pin.studies", "uvms_pin.identify", "uvms_pin.cli",
                          "uvms_pin.benchmarks")),
    ("uvms_pin.identify", ("uvms_pin.identify", "uvms_pin.cli", "uvms_pin.benchmarks")),
    ("uvms_pin.benchmarks", ("uvms_pin.benchmarks", "uvms_pin.cli")),
])
def test_the_top_layers_are_imported_only_from_above(layer, allowed):
    outside = {m for m in _importers_of(layer) if not m.startswith(allowed)}
    assert outside == set(), f"{layer} imported by {sorted(outside)}"


def test_the_laws_and_the_readers_import_nothing_above_them():
    laws = {m for m in GRAPH if m.startswith("hydrodynamics")}
    assert not any(e.startswith("uvms_pin") for m in laws for e in GRAPH[m])
    readers = {m for m in GRAPH if m.startswith("uvms_pin.readers")}
    above = ("uvms_pin.model", "uvms_pin.dynamics", "uvms_pin.system", "uvms_pin.sim",
             "uvms_pin.kane", "uvms_pin.studies", "uvms_pin.cli")
    assert not {(m, e) for m in readers for e in GRAPH[m] if e.startswith(above)}


def test_the_model_layer_does_not_import_the_simulation():
    below = [m for m in GRAPH if m == "uvms_pin.system" or m.startswith(
        ("uvms_pin.model", "uvms_pin.dynamics", "uvms_pin.native"))]
    assert not {(m, e) for m in below for e in GRAPH[m] if e.startswith("uvms_pin.sim")}
