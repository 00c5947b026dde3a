"""The import contract of docs/architecture.md, checked on the source (no module is imported).

Every module under src/jumpgen is parsed with `ast`; every import in it counts (top level,
inside functions, under ``TYPE_CHECKING``). Each module belongs to one layer, and a layer
imports only itself and the layers to its left; planning imports only config (the planning
purity test in tests/planning checks its third-party imports) and report only config, robot
and results; and the file-level import graph has no cycles.
"""

from __future__ import annotations

import ast
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
SRC = ROOT / "src"
PACKAGE = "jumpgen"

LAYERS = (
    "errors",
    "vocabulary",
    "jumpgen",
    "config",
    "robot",
    "results",
    "planning",
    "wholebody",
    "sim",
    "experiments",
    "report",
    "cli",
)
"""The layers, left to right: ``errors`` (jumpgen/errors.py), ``jumpgen`` (the package root:
the version), then the subpackages as docs/architecture.md orders them."""

ONLY: dict[str, frozenset[str]] = {
    "planning": frozenset({"errors", "vocabulary", "jumpgen", "config"}),
    "report": frozenset({"errors", "vocabulary", "jumpgen", "config", "robot", "results"}),
}
"""Layers allowed fewer imports than all layers to their left: planning is pure numerics, and
the report draws saved files only (it never imports experiments, which never imports it)."""


@dataclass(frozen=True)
class Import:
    """One import statement's target inside the package.

    Attributes:
        source: The importing module, e.g. ``jumpgen.report.load``.
        target: The imported module (a file of the package), e.g. ``jumpgen.results.csvfile``.
        line: Line of the statement in the importing file.
    """

    source: str
    target: str
    line: int


def _module_name(path: Path) -> str:
    parts = list(path.relative_to(SRC).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def _modules() -> dict[str, Path]:
    """Every module of the package by dotted name."""
    return {_module_name(p): p for p in sorted((SRC / PACKAGE).rglob("*.py"))}


MODULES = _modules()


def _resolve(name: str) -> str | None:
    """The module file an imported dotted name lands in (None outside the package)."""
    while name and name not in MODULES:
        name = name.rpartition(".")[0]
    return name or None


def _absolute(module: str, node: ast.ImportFrom) -> str:
    """The absolute module of a (possibly relative) ``from ... import``."""
    if node.level == 0:
        return node.module or ""
    is_package = MODULES[module].name == "__init__.py"
    base = module.split(".")
    base = base if is_package else base[:-1]
    base = base[: len(base) - (node.level - 1)]
    return ".".join([*base, *([node.module] if node.module else [])])


def imports_of(module: str) -> Iterator[Import]:
    """The package-internal imports of one module, wherever they stand in it."""
    tree = ast.parse(MODULES[module].read_text(encoding="utf-8"), str(MODULES[module]))
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names = [alias.name for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = _absolute(module, node)
            # ``from pkg import sub`` imports the submodule file when there is one
            names = [
                f"{base}.{a.name}" if f"{base}.{a.name}" in MODULES else base for a in node.names
            ]
        else:
            continue
        targets = {
            _resolve(name) for name in names if name == PACKAGE or name.startswith(PACKAGE + ".")
        }
        for target in sorted(t for t in targets if t is not None and t != module):
            yield Import(module, target, node.lineno)


def layer_of(module: str) -> str:
    """The layer of a module: its subpackage, ``errors`` or ``jumpgen`` (the root)."""
    parts = module.split(".")
    return parts[1] if len(parts) > 1 else PACKAGE


GRAPH = {m: sorted({i.target for i in imports_of(m)}) for m in MODULES}


def test_every_module_belongs_to_a_layer() -> None:
    unplaced = sorted(m for m in MODULES if layer_of(m) not in LAYERS)
    assert not unplaced, f"modules outside the layers of docs/architecture.md: {unplaced}"


def test_the_import_graph_sees_through_type_checking_and_functions() -> None:
    """The parser counts lazy and type-only imports (the cli imports its layers lazily)."""
    targets = {i.target for i in imports_of("jumpgen.cli.commands")}
    assert "jumpgen.report" in targets  # inside a function
    assert "jumpgen.robot" in targets  # under TYPE_CHECKING


@pytest.mark.parametrize("layer", LAYERS)
def test_layer_imports_only_layers_to_its_left(layer: str) -> None:
    allowed = ONLY.get(layer, frozenset(LAYERS[: LAYERS.index(layer) + 1]))
    wrong = [
        f"{i.source} (line {i.line}) imports {i.target} ({layer_of(i.target)})"
        for m in MODULES
        if layer_of(m) == layer
        for i in imports_of(m)
        if layer_of(i.target) not in allowed | {layer}
    ]
    assert not wrong, f"{layer} may import only {sorted(allowed)}:\n" + "\n".join(wrong)


def _cycles(graph: dict[str, list[str]]) -> list[frozenset[str]]:
    """The strongly connected components of more than one module (Tarjan's algorithm)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    out: list[frozenset[str]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in graph.get(v, []):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = set()
            while True:
                w = stack.pop()
                on_stack.discard(w)
                component.add(w)
                if w == v:
                    break
            if len(component) > 1:
                out.append(frozenset(component))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return out


def test_cycle_finder_finds_a_cycle() -> None:
    graph = {"a": ["b"], "b": ["c"], "c": ["a"], "d": ["a"]}
    assert _cycles(graph) == [frozenset({"a", "b", "c"})]
    assert _cycles({"a": ["b"], "b": []}) == []


def test_no_import_cycles_between_files() -> None:
    cycles = _cycles(GRAPH)
    assert not cycles, "import cycles between files: " + "; ".join(
        " <-> ".join(sorted(c)) for c in cycles
    )


def test_docs_show_the_same_layer_order() -> None:
    text = (ROOT / "docs" / "architecture.md").read_text(encoding="utf-8")
    chain = next(line for line in text.splitlines() if line.startswith("`config` →"))
    assert [name.strip(" `") for name in chain.split("→")] == list(LAYERS[3:])
