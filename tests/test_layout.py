"""The architecture as a specification: the import graph of ``cli/`` and ``spline/``.

Every ``import`` and ``from ... import`` statement of every module (lazy ones
inside functions too) is an edge; an edge to a package is an edge to its
``__init__``, and ``from package import name`` is an edge to the module
``package.name`` when there is one.  The graph is read from the source
(``ast``), not by importing, so a lazy import counts as much as one at the top.
Imports under ``if TYPE_CHECKING:`` are left out: they never run (an
annotation may name a type of a module that imports this one).
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
PACKAGES = ("cli", "spline")


def _modules() -> dict[str, Path]:
    found = {}
    for package in PACKAGES:
        for path in sorted((ROOT / package).rglob("*.py")):
            parts = list(path.relative_to(ROOT).with_suffix("").parts)
            if parts[-1] == "__init__":
                parts.pop()
            found[".".join(parts)] = path
    return found


MODULES = _modules()


def _imports(name: str, path: Path) -> set[str]:
    """Every module ``name`` imports: ours by module name, others by their top package."""
    package = name.split(".") if path.name == "__init__.py" else name.split(".")[:-1]
    found: set[str] = set()
    for node in _running(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            for alias in node.names:
                found.add(alias.name if alias.name in MODULES else alias.name.split(".")[0])
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package[: len(package) - node.level + 1]
                target = ".".join(base + ([node.module] if node.module else []))
            else:
                target = node.module or ""
            for alias in node.names:
                inner = f"{target}.{alias.name}"
                found.add(inner if inner in MODULES else target)
    found.discard(name)
    return {m if m in MODULES else m.split(".")[0] for m in found}


def _running(tree: ast.AST) -> list[ast.AST]:
    """Every node of ``tree`` but those under ``if TYPE_CHECKING:``."""
    out: list[ast.AST] = []
    todo = [tree]
    while todo:
        node = todo.pop()
        out.append(node)
        for child in ast.iter_child_nodes(node):
            typing_only = isinstance(child, ast.If) and ast.unparse(child.test) in (
                "TYPE_CHECKING", "typing.TYPE_CHECKING"
            )  # fmt: skip
            if typing_only:
                todo.extend(child.orelse)
            else:
                todo.append(child)
    return out


GRAPH = {name: _imports(name, path) for name, path in MODULES.items()}


def _cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """The strongly connected components of more than one module (Tarjan's algorithm)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on: set[str] = set()
    found: list[list[str]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in sorted(graph[v] & graph.keys()):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            part = []
            while True:
                w = stack.pop()
                on.discard(w)
                part.append(w)
                if w == v:
                    break
            if len(part) > 1:
                found.append(sorted(part))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return found


def _users(imported: str, where: str = "") -> set[str]:
    return {m for m, deps in GRAPH.items() if m.startswith(where) and imported in deps}


def test_the_graph_is_read():
    # the reader itself: known edges are there (a broken reader would pass everything)
    assert "cli.read.model" in GRAPH["cli.read.csv"]
    assert "cli.numtext.parser" in GRAPH["cli.read.csv"]  # `from ..numtext import parser`
    assert "click" in GRAPH["cli.main"]
    assert "shapely" in GRAPH["spline.analysis.crossings"]  # imported lazily, inside functions
    assert _cycles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [["a", "b", "c"]]
    typed = ast.parse("if TYPE_CHECKING:\n    import a\nelse:\n    import b\nimport c\n")
    names = {a.name for n in _running(typed) if isinstance(n, ast.Import) for a in n.names}
    assert names == {"b", "c"}


def test_no_import_cycles():
    assert _cycles(GRAPH) == []


@pytest.mark.parametrize("banned", ["click", "svgwrite", "cli"])
def test_the_library_never_imports_the_front_end(banned):
    assert _users(banned, "spline") == set()


def test_shapely_only_in_the_crossings_adapter():
    # the search within one curve, and between the curves of a set, and the segments
    # near points (one box tree, for the distance to a curve); and the adapter of
    # shapely's geometry arrays (spline.ragged), whose currency they are
    assert _users("shapely", "spline") == {
        "spline.analysis.crossings",
        "spline.analysis.crossings.between",
        "spline.analysis.crossings.near",
        "spline.ragged",
    }


def test_svgwrite_only_in_the_svg_document():
    assert _users("svgwrite") == {"cli.write.svgdoc"}


def test_click_only_at_the_command_line():
    # the commands and their options, and the messages of the one error boundary
    assert _users("click") <= {"cli.main", "cli.options", "cli.errors"}


def test_numtext_is_a_library_of_its_own():
    # numbers <-> text: numpy and the standard library only, nothing else of cli/
    for name in (m for m in GRAPH if m.startswith("cli.numtext")):
        ours = {d for d in GRAPH[name] if d.startswith(("cli", "spline"))}
        assert ours <= {m for m in GRAPH if m.startswith("cli.numtext")}, name
        assert not GRAPH[name] & {"click", "svgwrite", "shapely"}, name


def test_the_writers_and_readers_do_not_import_the_commands():
    for name in (m for m in GRAPH if m.startswith(("cli.write", "cli.read", "cli.numtext"))):
        assert not GRAPH[name] & {"cli.commands", "cli.main", "cli.options"}, name


def test_every_package_is_listed_for_the_wheel():
    # setuptools installs only the packages pyproject.toml lists: a new folder must be there
    import tomllib

    project = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))
    listed = set(project["tool"]["setuptools"]["packages"])
    found = {name for name, path in MODULES.items() if path.name == "__init__.py"}
    assert listed == found
