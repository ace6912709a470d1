"""The package's import graph: no cycles, counting imports inside functions too (a cycle hidden
by a function-local import still ties the two modules together)."""
from __future__ import annotations

import ast
from pathlib import Path

import networkx as nx

import pacman_lab

ROOT = Path(pacman_lab.__file__).parent


def _module(path: Path) -> tuple[str, str]:
    parts = ("pacman_lab",) + path.relative_to(ROOT).with_suffix("").parts
    if parts[-1] == "__init__":
        return ".".join(parts[:-1]), ".".join(parts[:-1])
    return ".".join(parts), ".".join(parts[:-1])


def import_graph() -> nx.DiGraph:
    g = nx.DiGraph()
    modules = {_module(p)[0] for p in ROOT.rglob("*.py")}
    for path in ROOT.rglob("*.py"):
        mod, pkg = _module(path)
        g.add_node(mod)
        for node in ast.walk(ast.parse(path.read_text())):
            targets = []
            if isinstance(node, ast.Import):
                targets = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom):
                base = node.module or ""
                if node.level:
                    anchor = pkg.split(".")[: len(pkg.split(".")) - (node.level - 1)]
                    base = ".".join(anchor + ([node.module] if node.module else []))
                # ``from . import x`` names a submodule x when there is one
                targets = [f"{base}.{a.name}" if f"{base}.{a.name}" in modules else base for a in node.names]
            for t in targets:
                if t in modules and t != mod:
                    g.add_edge(mod, t)
    return g


def test_no_import_cycles():
    g = import_graph()
    # a package's __init__ re-exporting its submodules is not a cycle of code
    g.remove_edges_from([(a, b) for a, b in list(g.edges) if b.startswith(a + ".")])
    cycles = sorted(sorted(c) for c in nx.simple_cycles(g))
    assert cycles == [], "import cycles: " + "; ".join(" <-> ".join(c) for c in cycles)
