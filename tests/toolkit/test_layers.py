"""The package is layered: its import graph has no circle, the command line sits on top, and one module reads logs.

The graph counts every import of ``python/pfsph``, the ones inside functions too (a lazy import is
still a dependency).  Importing ``pfsph.a.b`` depends on ``pfsph.a.b``; ``from . import x`` on the
module ``x`` where there is one.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
PACKAGE = REPO / "python" / "pfsph"
#: modules at the top: they import the package, nothing in it imports them
TOP = ("pfsph.cli",)
#: what only pfsph.lammps_log may say: the lines of a LAMMPS log it reads, and LAMMPS's own log reader
LOG_PHRASES = ("Loop time of", "Total wall time", "Neighbor list builds", "memory allocation", "% CPU use")


def module_names(root: Path = PACKAGE) -> dict:
    """Module name -> file, for every .py file under ``root`` (a package's ``__init__`` named as the package)."""
    out = {}
    for path in root.rglob("*.py"):
        parts = list(path.relative_to(root.parent).with_suffix("").parts)
        if parts[-1] == "__init__":
            parts = parts[:-1]
        out[".".join(parts)] = path
    return out


def imports_of(name: str, path: Path, modules: dict) -> set:
    """The package modules that module ``name`` (file ``path``) imports anywhere in its body."""
    package = name.split(".") if path.name == "__init__.py" else name.split(".")[:-1]
    found = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            targets = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                base = ".".join(package[:len(package) - node.level + 1] + ([node.module] if node.module else []))
            targets = [f"{base}.{a.name}" if f"{base}.{a.name}" in modules else base for a in node.names]
        else:
            continue
        for target in targets:
            while target and target not in modules:
                target = target.rpartition(".")[0]
            if target and target != name:
                found.add(target)
    return found


def import_graph() -> dict:
    modules = module_names()
    return {name: imports_of(name, path, modules) for name, path in modules.items()}


def circles(graph: dict) -> list:
    """The strongly connected components of more than one module (Tarjan), each sorted."""
    index, low, stack, on_stack, found = {}, {}, [], set(), []

    def visit(v):
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in sorted(graph[v]):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                component.append(w)
                if w == v:
                    break
            if len(component) > 1:
                found.append(sorted(component))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return found


def test_the_graph_finds_a_circle_where_there_is_one(tmp_path):
    pkg = tmp_path / "demo"
    (pkg / "sub").mkdir(parents=True)
    (pkg / "__init__.py").write_text("")
    (pkg / "sub" / "__init__.py").write_text("")
    (pkg / "a.py").write_text("def f():\n    from .sub import b\n")
    (pkg / "sub" / "b.py").write_text("from ..c import x\n")
    (pkg / "c.py").write_text("import demo.a\n")
    (pkg / "d.py").write_text("from . import c\n")
    modules = module_names(pkg)
    graph = {name: imports_of(name, path, modules) for name, path in modules.items()}
    assert graph["demo.a"] == {"demo.sub.b"} and graph["demo.sub.b"] == {"demo.c"}
    assert circles(graph) == [["demo.a", "demo.c", "demo.sub.b"]]


def test_the_package_has_no_import_circle():
    assert circles(import_graph()) == []


@pytest.mark.parametrize("top", TOP)
def test_nothing_in_the_package_imports_the_command_line(top):
    importers = sorted(name for name, deps in import_graph().items() if top in deps)
    assert importers == [], f"{top} sits on top; these import it: {importers}"


def test_only_lammps_log_reads_logs():
    trees = [PACKAGE, REPO / "calibration", REPO / "workflow"]
    offenders = []
    for path in (p for tree in trees for p in tree.rglob("*.py")):
        if path == PACKAGE / "lammps_log.py":
            continue
        tree = ast.parse(path.read_text(encoding="utf-8"))
        docstrings = {id(n.body[0].value) for n in ast.walk(tree)
                      if isinstance(n, (ast.Module, ast.FunctionDef, ast.ClassDef)) and n.body
                      and isinstance(n.body[0], ast.Expr) and isinstance(n.body[0].value, ast.Constant)}
        for node in ast.walk(tree):
            if isinstance(node, ast.ImportFrom) and node.module == "lammps.formats":
                offenders.append(f"{path.relative_to(REPO)}:{node.lineno}: imports lammps.formats")
            if isinstance(node, ast.Constant) and isinstance(node.value, str) and id(node) not in docstrings:
                said = [p for p in LOG_PHRASES if p in node.value and ("(" in node.value or "\\" in node.value)]
                if said:
                    offenders.append(f"{path.relative_to(REPO)}:{node.lineno}: parses {said[0]!r}")
    assert offenders == [], "logs are read by pfsph.lammps_log:\n" + "\n".join(offenders)


def test_every_analysis_has_the_one_summary_shape():
    import importlib
    import pkgutil

    import pfsph.analysis
    from pfsph.analysis.base import DropAnalysis

    for info in pkgutil.iter_modules(pfsph.analysis.__path__):
        importlib.import_module(f"pfsph.analysis.{info.name}")

    def subclasses(cls):
        for sub in cls.__subclasses__():
            yield sub
            yield from subclasses(sub)

    analyses = sorted({c for c in subclasses(DropAnalysis) if c.__module__.startswith("pfsph.")}, key=lambda c: c.__name__)
    assert len(analyses) >= 8
    missing = [c.__name__ for c in analyses if c._summary is DropAnalysis._summary]
    assert missing == [], f"analyses without _summary(): {missing}"


def test_the_command_line_reads_an_analysis_through_its_summary_only():
    tree = ast.parse((PACKAGE / "cli.py").read_text(encoding="utf-8"))
    picked = sorted({f"{node.attr} (line {node.lineno})" for node in ast.walk(tree)
                     if isinstance(node, ast.Attribute) and isinstance(node.value, ast.Attribute)
                     and node.value.attr == "results" and node.attr != "summary"})
    assert picked == [], f"pfsph analyze picks these out of results instead of results.summary: {picked}"
