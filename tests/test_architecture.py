"""The import contract of docs/architecture.md, checked on the source.

Every module under src/jumpgen is parsed with `ast`; every import in it counts (top level,
inside functions, under ``TYPE_CHECKING``). Each module belongs to one layer, and a layer
imports only itself and the layers to its left; errors.py and vocabulary.py import only the
standard library, planning imports only config (the planning purity test in tests/planning
checks its third-party imports) and report only config, robot and results; and the file-level
import graph has no cycles.

The vocabulary is defined once (`jumpgen.vocabulary`, the only module imported here; it needs
only the standard library): no other source file spells the gravity constant, a scenario key,
or a collection of every role or every violation kind.
"""

from __future__ import annotations

import ast
import sys
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

import pytest

from jumpgen.vocabulary import GRAVITY_M_S2, Role, ScenarioKey, ViolationKind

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
    "dynamics",
    "sim",
    "experiments",
    "report",
    "cli",
)
"""The layers, left to right: ``errors`` (jumpgen/errors.py), ``vocabulary``
(jumpgen/vocabulary.py), ``jumpgen`` (the package root: the version), then the subpackages as
docs/architecture.md orders them."""

ONLY: dict[str, frozenset[str]] = {
    "errors": frozenset(),
    "vocabulary": frozenset(),
    "planning": frozenset({"errors", "vocabulary", "jumpgen", "config"}),
    "report": frozenset({"errors", "vocabulary", "jumpgen", "config", "robot", "results"}),
}
"""Layers allowed fewer imports than all layers to their left: errors and the vocabulary sit
below everything, planning is pure numerics, and the report draws saved files only (it never
imports experiments, which never imports it)."""
STDLIB_ONLY = ("jumpgen.errors", "jumpgen.vocabulary")
"""The modules every layer may import: they import nothing but the standard library."""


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
    """The layer of a module: its subpackage, ``errors``, ``vocabulary`` or ``jumpgen``."""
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
    assert [name.strip(" `") for name in chain.split("→")] == list(LAYERS[LAYERS.index("config") :])


def _top_level_imports(module: str) -> set[str]:
    """The top-level package of every import of a module (relative ones as ``jumpgen``)."""
    out = set()
    for node in ast.walk(ast.parse(MODULES[module].read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            out |= {alias.name.partition(".")[0] for alias in node.names}
        elif isinstance(node, ast.ImportFrom):
            out.add(PACKAGE if node.level else (node.module or "").partition(".")[0])
    return out


@pytest.mark.parametrize("module", STDLIB_ONLY)
def test_errors_and_the_vocabulary_import_only_the_standard_library(module: str) -> None:
    outside = sorted(_top_level_imports(module) - set(sys.stdlib_module_names))
    assert not outside, f"{module} imports {outside}"


def test_the_stdlib_check_sees_a_third_party_import() -> None:
    assert "numpy" in _top_level_imports("jumpgen.robot.roles")
    assert PACKAGE in _top_level_imports("jumpgen.robot.roles")


VOCABULARY = "jumpgen.vocabulary"
ENUMERATIONS = {"roles": set(Role), "violation kinds": set(ViolationKind)}
"""Vocabularies no collection literal outside jumpgen/vocabulary.py may list in full."""


def _string_elements(node: ast.AST) -> set[str]:
    """The string constants a tuple, list or set literal holds, or a dict literal's keys."""
    items = node.keys if isinstance(node, ast.Dict) else getattr(node, "elts", [])
    return {i.value for i in items if isinstance(i, ast.Constant) and isinstance(i.value, str)}


def vocabulary_literals(source: str) -> list[str]:
    """What a module's source spells that only the vocabulary may define: the gravity constant
    as a number, a scenario key as a string, every role or every violation kind in one
    collection literal (``("shoulder", …, "ankle")``, a dict keyed by every kind)."""
    found = []
    for node in ast.walk(ast.parse(source)):
        line = getattr(node, "lineno", 0)
        if isinstance(node, ast.Constant) and type(node.value) is float:
            if node.value == GRAVITY_M_S2:
                found.append(f"line {line}: gravity {node.value!r}")
        elif isinstance(node, ast.Constant) and node.value in set(ScenarioKey):
            found.append(f"line {line}: scenario key {node.value!r}")
        elif isinstance(node, ast.Tuple | ast.List | ast.Set | ast.Dict):
            held = _string_elements(node)
            found += [
                f"line {line}: every one of the {name}"
                for name, values in ENUMERATIONS.items()
                if values <= held
            ]
    return found


def test_the_vocabulary_guard_finds_each_kind_of_duplicate() -> None:
    roles = ", ".join(f'"{r}"' for r in Role)
    kinds = ", ".join(f'"{k}": 1' for k in ViolationKind)
    source = f"G = 9.81\nKEY = 'arm_swing'\nR = [{roles}]\nU = {{{kinds}}}\nOK = ('hip', 9.8)\n"
    assert vocabulary_literals(source) == [
        "line 1: gravity 9.81",
        "line 2: scenario key 'arm_swing'",
        "line 3: every one of the roles",
        "line 4: every one of the violation kinds",
    ]


def test_only_the_vocabulary_defines_roles_scenarios_violation_kinds_and_gravity() -> None:
    found = [
        f"{module} {hit}"
        for module, path in MODULES.items()
        if module != VOCABULARY
        for hit in vocabulary_literals(path.read_text(encoding="utf-8"))
    ]
    assert not found, "defined outside jumpgen/vocabulary.py:\n" + "\n".join(found)
