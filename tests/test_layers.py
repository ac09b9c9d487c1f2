"""The import layers of the package, enforced by walking the sources' syntax trees.

Layers, lowest first (a module may import its own layer and the layers below it):

0. numeric base: errors, io, the paper's facts, packing, kernels, solvers, results, janssen,
   ensembles, experiments and every other SymPy-free computation;
1. numeric figures (data and rendering of the paper's figures);
2. symbolic core: symbols, the model's equations, the LaTeX notation (printer, builder),
   the verified derivation steps and the kernel generator;
3. parsing of LaTeX (the paper's source and user formulas);
4. the audit and the formula checker;
5. the derivation document;
6. the command line and the benchmarks, the only layer that imports both sides.

Inside the core the order is symbols < model < latex < derivation < codegen.  Imports of
mumodel modules sit at module level everywhere except in the command line, which imports
SymPy-heavy modules lazily so numeric commands start fast; and the module graph has no cycle.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
FOLDERS = {"symbolic": "mumodel.symbolic", "numeric": "mumodel.numeric"}

# (layer name, module prefixes), lowest first; the first matching prefix wins, longest first
LAYERS: list[tuple[str, tuple[str, ...]]] = [
    ("numeric base", ("mumodel.numeric",)),
    ("numeric figures", ("mumodel.numeric.figures",)),
    ("symbols", ("mumodel.symbolic.symbols",)),
    ("model", ("mumodel.symbolic.model",)),
    ("latex notation", ("mumodel.symbolic.latex",)),
    ("derivation", ("mumodel.symbolic.derivation",)),
    ("codegen", ("mumodel.symbolic.codegen",)),
    ("parsing", ("mumodel.symbolic.parsing",)),
    ("audit and formulas", ("mumodel.symbolic.audit", "mumodel.symbolic.formula")),
    ("document", ("mumodel.symbolic.document",)),
    ("package front", ("mumodel.symbolic",)),
    ("command line", ("mumodel.numeric.cli", "mumodel.numeric.bench", "mumodel.numeric.launch")),
]
LAZY_ALLOWED = ("mumodel.numeric.cli", "mumodel.numeric.bench", "mumodel.numeric.launch")
LAZY_ALLOWED_EXACT = ("mumodel.numeric",)
"""The numeric package front loads its names on first use (start-up: numeric/launch.py)."""


def _modules() -> dict[str, Path]:
    out = {}
    for folder, package in FOLDERS.items():
        for path in sorted((ROOT / folder).rglob("*.py")):
            rel = path.relative_to(ROOT / folder).with_suffix("")
            parts = [p for p in rel.parts if p != "__init__"]
            out[".".join([package, *parts])] = path
    return out


MODULES = _modules()


def layer(module: str) -> int:
    """Index of the layer of ``module`` (longest matching prefix)."""
    best, best_len = -1, -1
    for rank, (_, prefixes) in enumerate(LAYERS):
        for prefix in prefixes:
            if (module == prefix or module.startswith(prefix + ".")) and len(prefix) > best_len:
                best, best_len = rank, len(prefix)
    if best < 0:
        raise AssertionError(f"{module} belongs to no layer")
    return best


def _resolve(module: str, node: ast.ImportFrom | ast.Import) -> list[str]:
    """The mumodel modules an import statement names (a submodule where it names one)."""
    if isinstance(node, ast.Import):
        return [a.name for a in node.names if a.name.startswith("mumodel")]
    base = node.module or ""
    if node.level:
        pkg = module.split(".")
        if MODULES[module].name != "__init__.py":
            pkg = pkg[:-1]
        pkg = pkg[: len(pkg) - node.level + 1]
        base = ".".join([*pkg, base]) if base else ".".join(pkg)
    if not base.startswith("mumodel"):
        return []
    return [f"{base}.{a.name}" if f"{base}.{a.name}" in MODULES else base for a in node.names]


def _imports(module: str) -> list[tuple[str, int, bool]]:
    """(imported module, line, at module level) for every mumodel import of ``module``."""
    tree = ast.parse(MODULES[module].read_text(encoding="utf-8"))
    top = {id(n) for n in tree.body}
    top |= {
        id(n)
        for stmt in tree.body
        if isinstance(stmt, ast.If)  # `if TYPE_CHECKING:` blocks
        for n in stmt.body
    }
    out = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import | ast.ImportFrom):
            for target in _resolve(module, node):
                out.append((target, node.lineno, id(node) in top))
    return out


def test_every_module_has_a_layer() -> None:
    assert MODULES
    for module in MODULES:
        layer(module)


@pytest.mark.parametrize("module", sorted(MODULES))
def test_imports_follow_the_layers(module: str) -> None:
    own = layer(module)
    for target, line, _ in _imports(module):
        assert layer(target) <= own, (
            f"{module}:{line} imports {target}: layer {LAYERS[layer(target)][0]!r} is above "
            f"{LAYERS[own][0]!r}"
        )


@pytest.mark.parametrize("module", sorted(MODULES))
def test_no_lazy_imports_outside_the_command_line(module: str) -> None:
    if module.startswith(LAZY_ALLOWED) or module in LAZY_ALLOWED_EXACT:
        return
    for target, line, at_top in _imports(module):
        assert at_top, f"{module}:{line} imports {target} inside a function"


def test_the_module_graph_has_no_cycle() -> None:
    graph = {m: sorted({t for t, _, top in _imports(m) if top and t in MODULES}) for m in MODULES}
    state: dict[str, int] = {}

    def visit(node: str, path: list[str]) -> None:
        state[node] = 1
        for nxt in graph[node]:
            if nxt == node:
                continue
            if state.get(nxt) == 1:
                cycle = [*path[path.index(nxt) :], nxt] if nxt in path else [node, nxt]
                raise AssertionError("import cycle: " + " -> ".join(cycle))
            if nxt not in state:
                visit(nxt, [*path, nxt])
        state[node] = 2

    for m in sorted(graph):
        if m not in state:
            visit(m, [m])


def test_the_layer_rules_can_fail() -> None:
    """The checker itself: an upward edge and a lazy import are found."""
    assert layer("mumodel.symbolic.audit.claims") > layer("mumodel.symbolic.parsing.safeparse")
    assert layer("mumodel.numeric.solvers.closed") < layer("mumodel.symbolic.model.contact")
    assert layer("mumodel.numeric.figures.data") > layer("mumodel.numeric.ensemble")
    assert layer("mumodel.numeric.cli.solve") == len(LAYERS) - 1


def test_every_package_is_installed() -> None:
    """pyproject.toml lists every folder with an ``__init__.py`` (a missing one is not shipped)."""
    import tomllib

    config = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))
    listed = set(config["tool"]["setuptools"]["packages"])
    packages = {m for m, p in MODULES.items() if p.name == "__init__.py"}
    assert packages == listed, (sorted(packages - listed), sorted(listed - packages))
