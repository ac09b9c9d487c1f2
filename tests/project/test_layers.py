"""The import layers of the package: import-linter's contracts in ``pyproject.toml``.

Layers, lowest first (a module may import its own layer and the layers below it): the numeric
base (SymPy-free computation), the numeric figures, the symbolic side (symbols < model < latex <
derivation < codegen < parsing < audit and formulas < document), and the command line, the only
layer that imports both sides. The contracts also forbid import cycles
between the modules of a package. What import-linter does not check is checked here: imports of
mumodel modules sit at module level except in the command line (which imports SymPy-heavy
modules lazily so numeric commands start fast), and every package is installed.
"""

from __future__ import annotations

import ast
import copy
from pathlib import Path
from typing import Any

import grimp
import pytest
from importlinter.api import read_configuration
from importlinter.contracts.acyclic_siblings import AcyclicSiblingsContract
from importlinter.contracts.forbidden import ForbiddenContract
from importlinter.contracts.layers import LayersContract

ROOT = Path(__file__).resolve().parents[2]
FOLDERS = {"symbolic": "mumodel.symbolic", "numeric": "mumodel.numeric"}
CONFIG = read_configuration(str(ROOT / "pyproject.toml"))
CONTRACT_TYPES: dict[str, Any] = {
    "layers": LayersContract,
    "forbidden": ForbiddenContract,
    "acyclic_siblings": AcyclicSiblingsContract,
}
LAZY_ALLOWED = ("mumodel.numeric.cli", "mumodel.numeric.launch")
LAZY_ALLOWED_EXACT = ("mumodel.numeric", "mumodel.numeric.figures")
"""The numeric package front loads its names on first use (start-up: numeric/launch.py), and
the figures' registry the figures beyond the paper's when they are drawn (their SciPy)."""


def _modules() -> dict[str, Path]:
    out = {}
    for folder, package in FOLDERS.items():
        for path in sorted((ROOT / folder).rglob("*.py")):
            rel = path.relative_to(ROOT / folder).with_suffix("")
            parts = [p for p in rel.parts if p != "__init__"]
            out[".".join([package, *parts])] = path
    return out


MODULES = _modules()


@pytest.fixture(scope="module")
def graph() -> grimp.ImportGraph:
    """The import graph of the package, as import-linter builds it."""
    return grimp.build_graph(*CONFIG["session_options"]["root_packages"], cache_dir=None)


def _broken(graph: grimp.ImportGraph) -> list[str]:
    """Names of the contracts of ``pyproject.toml`` that ``graph`` breaks."""
    broken = []
    for options in CONFIG["contracts_options"]:
        cls = CONTRACT_TYPES[options["type"]]
        contract = cls(
            name=options["name"],
            session_options=CONFIG["session_options"],
            contract_options={k: v for k, v in options.items() if k not in ("name", "type")},
        )
        if not contract.check(copy.deepcopy(graph), verbose=False).kept:
            broken.append(options["name"])
    return broken


def _contract(word: str) -> str:
    (name,) = (o["name"] for o in CONFIG["contracts_options"] if o["name"].startswith(word))
    return str(name)


def test_every_contract_is_kept(graph: grimp.ImportGraph) -> None:
    assert _broken(graph) == []


def test_every_contract_type_is_known() -> None:
    assert {o["type"] for o in CONFIG["contracts_options"]} <= set(CONTRACT_TYPES)


@pytest.mark.parametrize(
    ("importer", "imported", "contract"),
    [
        ("mumodel.numeric.packing", "mumodel.numeric.cli.common", "numeric"),
        ("mumodel.numeric.solvers.closed", "mumodel.numeric.figures.data", "numeric"),
        ("mumodel.numeric.io", "mumodel.symbolic.model.contact", "the numeric side"),
        ("mumodel.numeric.figures.data", "mumodel.symbolic.symbols", "the numeric side"),
        ("mumodel.symbolic.model.contact", "mumodel.symbolic.audit.claims", "symbolic"),
        ("mumodel.symbolic.latex.printer", "mumodel.symbolic.parsing.safeparse", "symbolic"),
        ("mumodel.symbolic.audit.claims", "mumodel.numeric.cli.common", "the symbolic side"),
    ],
)
def test_an_upward_import_breaks_its_contract(
    graph: grimp.ImportGraph, importer: str, imported: str, contract: str
) -> None:
    changed = copy.deepcopy(graph)
    changed.add_import(importer=importer, imported=imported)
    # (the same edge may break others too: a cycle, or a chain the symbolic side imports)
    assert _contract(contract) in _broken(changed)


def test_a_cycle_between_modules_breaks_a_contract(graph: grimp.ImportGraph) -> None:
    changed = copy.deepcopy(graph)
    changed.add_import(importer="mumodel.numeric.paper", imported="mumodel.numeric.packing")
    changed.add_import(importer="mumodel.numeric.packing", imported="mumodel.numeric.paper")
    assert _contract("no import cycles") in _broken(changed)


def test_a_module_in_no_layer_breaks_its_contract(graph: grimp.ImportGraph) -> None:
    changed = copy.deepcopy(graph)
    changed.add_module("mumodel.numeric.unplaced")
    assert _broken(changed) == [_contract("numeric")]


def _imports(module: str) -> list[tuple[str, int, bool]]:
    """(imported mumodel module, line, at module level) for every mumodel import of ``module``."""
    tree = ast.parse(MODULES[module].read_text(encoding="utf-8"))
    top = {id(n) for n in tree.body}
    top |= {id(n) for stmt in tree.body if isinstance(stmt, ast.If) for n in stmt.body}
    out = []
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom) and not node.level and node.module:
            names = [node.module]
        elif isinstance(node, ast.Import):
            names = [a.name for a in node.names]
        else:
            continue
        out += [(n, node.lineno, id(node) in top) for n in names if n.startswith("mumodel")]
    return out


@pytest.mark.parametrize("module", sorted(MODULES))
def test_no_lazy_imports_outside_the_command_line(module: str) -> None:
    if module.startswith(LAZY_ALLOWED) or module in LAZY_ALLOWED_EXACT:
        return
    for target, line, at_top in _imports(module):
        assert at_top, f"{module}:{line} imports {target} inside a function"


def test_the_lazy_import_check_sees_an_import_inside_a_function(tmp_path: Path) -> None:
    path = tmp_path / "lazy.py"
    path.write_text("def f():\n    from mumodel.numeric import io\n", encoding="utf-8")
    MODULES["mumodel.numeric.lazy_example"] = path
    try:
        assert _imports("mumodel.numeric.lazy_example") == [("mumodel.numeric", 2, False)]
    finally:
        del MODULES["mumodel.numeric.lazy_example"]


def test_every_package_is_installed() -> None:
    """pyproject.toml lists every folder with an ``__init__.py`` (a missing one is not shipped)."""
    import tomllib  # Python 3.11 on; the tests' interpreter

    config = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))
    listed = set(config["tool"]["setuptools"]["packages"])
    packages = {m for m, p in MODULES.items() if p.name == "__init__.py"}
    assert packages == listed, (sorted(packages - listed), sorted(listed - packages))
