"""Layers point one way: no library module imports the CLI, no package imports a package of a
higher layer (docs/architecture.md), and the import graph of the package has no cycle; every
import counts, those inside functions included."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

SRC = Path(__file__).resolve().parents[1] / "src"


def _module_name(path: Path) -> str:
    parts = list(path.relative_to(SRC).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def _import_graph() -> dict[str, set[str]]:
    modules = {_module_name(p): p for p in SRC.rglob("*.py")}
    graph: dict[str, set[str]] = {}
    for name, path in modules.items():
        targets: set[str] = set()
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
                # ``from pkg import submodule`` depends on the submodule, not on pkg's names
                candidates = [
                    f"{node.module}.{a.name}"
                    if f"{node.module}.{a.name}" in modules
                    else node.module
                    for a in node.names
                ]
            elif isinstance(node, ast.Import):
                candidates = [a.name for a in node.names]
            else:
                continue
            targets.update(c for c in candidates if c in modules and c != name)
        graph[name] = targets
    return graph


GRAPH = _import_graph()


def test_the_graph_is_read() -> None:
    campbell = "spindyn.analyses.campbell"
    assert campbell in GRAPH and "spindyn.solvers.sweep" in GRAPH[campbell]


LIBRARY = sorted(m for m in GRAPH if not m.startswith(("spindyn.cli", "spindyn.__main__")))


@pytest.mark.parametrize("module", LIBRARY)
def test_no_library_module_imports_the_cli(module: str) -> None:
    assert not any(t == "spindyn.cli" or t.startswith("spindyn.cli.") for t in GRAPH[module])


def test_no_import_cycles() -> None:
    """Depth-first search for a back edge."""
    state: dict[str, int] = {}
    stack: list[str] = []
    cycles: list[list[str]] = []

    def visit(node: str) -> None:
        state[node] = 1
        stack.append(node)
        for nxt in sorted(GRAPH[node]):
            if state.get(nxt) == 1:
                cycles.append(stack[stack.index(nxt) :] + [nxt])
            elif nxt not in state:
                visit(nxt)
        stack.pop()
        state[node] = 2

    for node in sorted(GRAPH):
        if node not in state:
            visit(node)
    assert not cycles, cycles


LAYERS: tuple[frozenset[str], ...] = tuple(
    frozenset(layer)
    for layer in (
        {"infra"},
        {"elements", "fluid_film", "dofs", "assembly"},
        {"pencil", "modeset"},
        {"superelements"},
        {"substructures"},
        {"floating_frame", "synthesis", "system"},
        {"model"},
        {"harmonics"},
        {"solvers"},
        {"results"},
        {"modal"},
        {"analyses"},
        {"plotting"},
        {"cli"},
        {"spindyn", "__main__"},
    )
)
"""The packages (and root modules) of each layer, bottom first: a unit imports only units of
its own layer or of the layers below."""


def _unit(module: str) -> str:
    parts = module.split(".")
    return parts[1] if len(parts) > 1 else "spindyn"


def _layer(unit: str) -> int:
    return next(i for i, layer in enumerate(LAYERS) if unit in layer)


def test_every_package_has_a_layer() -> None:
    units = {_unit(m) for m in GRAPH}
    assert units <= set().union(*LAYERS), units - set().union(*LAYERS)


def _upward(graph: dict[str, set[str]]) -> list[str]:
    return sorted(
        f"{module} -> {target}"
        for module, targets in graph.items()
        for target in targets
        if _layer(_unit(target)) > _layer(_unit(module))
    )


def test_no_package_imports_a_higher_layer() -> None:
    assert not _upward(GRAPH), _upward(GRAPH)


def test_an_upward_import_is_found() -> None:
    graph = {"spindyn.solvers.sweep": {"spindyn.analyses.campbell", "spindyn.pencil"}}
    assert _upward(graph) == ["spindyn.solvers.sweep -> spindyn.analyses.campbell"]


def test_the_package_functions_are_not_shadowed_by_submodules():
    """``spindyn.modes`` and ``spindyn.stability`` stay the functions after every package
    module is imported (no submodule of that name exists to bind over them)."""
    import subprocess
    import sys

    code = (
        "import spindyn, spindyn.modal.naming, spindyn.analyses.stability; "
        "from spindyn.modal.tracking import ModeTracker; "
        "assert callable(spindyn.modes) and callable(spindyn.stability), "
        "(spindyn.modes, spindyn.stability)"
    )
    subprocess.run([sys.executable, "-c", code], check=True, timeout=120)


MODULE_MAX_LINES = 500
"""No module of the package is longer (issue 21: small modules, each one idea)."""

SOLVER_LAYER_MAX_LINES = 2500
"""The solver layer (``solvers/``: the paths, the kernel, the certification and the chain
runner) stays readable in one sitting (issue 21: it was 4.4k lines in 19 files)."""


def _lines(path: Path) -> int:
    return len(path.read_text(encoding="utf-8").splitlines())


def test_no_module_is_over_the_line_limit() -> None:
    long = {str(p.relative_to(SRC)): _lines(p) for p in SRC.rglob("*.py")}
    assert not {p: n for p, n in long.items() if n > MODULE_MAX_LINES}


def test_the_solver_layer_is_within_its_line_budget() -> None:
    total = sum(_lines(p) for p in (SRC / "spindyn" / "solvers").rglob("*.py"))
    assert 0 < total <= SOLVER_LAYER_MAX_LINES, total
