"""Shared test configuration."""

from __future__ import annotations

import fcntl
import os
from collections.abc import Callable
from pathlib import Path

import matplotlib
import processes
import pytest
from hypothesis import HealthCheck, settings

matplotlib.use("Agg")

# the commands keep the audit in the user's cache folder; the tests (and the commands they
# start) compute it and leave no cache behind, but for the cache's own tests
os.environ["MUMODEL_NO_CACHE"] = "1"

settings.register_profile(
    "default", deadline=None, max_examples=60, suppress_health_check=[HealthCheck.too_slow]
)
settings.register_profile("ci", deadline=None, max_examples=120, derandomize=True)
settings.load_profile("ci" if os.environ.get("CI") == "true" else "default")


SYMBOLIC = "symbolic"
"""The group of tests that form the derivation or run the audit in their own process (each
takes 10 to 15 s, cached for the rest of the process): with ``--dist loadgroup`` they share one
worker, which forms them once, instead of every worker forming them again.  The docstrings
listed are those whose examples call ``derive()``, ``render_document`` or ``run_audit``."""
_SYMBOLIC_FIXTURES = {"derivation", "reproduced", "audit_serial"}
_SYMBOLIC_TESTS = (
    "tests/audit/test_audit_cache.py::",
    "tests/audit/test_audit_entries.py::",
    "tests/model/test_derivation_object.py::",
    "tests/model/test_derive_document.py::",
    "tests/model/test_latex_width.py::test_estimate_is_close_and_errs_wide",
    "tests/project/test_docstrings.py::test_docstring_examples[mumodel.symbolic.derivation]",
    "tests/project/test_docstrings.py::test_docstring_examples[mumodel.symbolic.derivation.sections.statics]",
    "tests/project/test_docstrings.py::test_docstring_examples[mumodel.symbolic.document]",
    "tests/project/test_readme.py::test_python_example_runs",
)


def pytest_collection_modifyitems(items: list[pytest.Item]) -> None:
    """Put the tests that form the derivation or the audit in one group (:data:`SYMBOLIC`),
    and the tests marked ``slow`` first (pytest-xdist hands out the rest in this order: a long
    test at the end would leave one worker idle while the other finishes it)."""
    items.sort(key=lambda item: item.get_closest_marker("slow") is None)  # stable
    for item in items:
        uses = _SYMBOLIC_FIXTURES & set(getattr(item, "fixturenames", ()))
        if uses or item.nodeid.startswith(_SYMBOLIC_TESTS):
            item.add_marker(pytest.mark.xdist_group(SYMBOLIC))


@pytest.fixture(scope="session")
def derivation():  # type: ignore[no-untyped-def]
    """The formed derivation (formed once per test session)."""
    from mumodel.symbolic import derive

    return derive()


@pytest.fixture(scope="session")
def audit_serial():  # type: ignore[no-untyped-def]
    """The vendored paper's audit, every entry computed in this process in one run (formed once
    per test session, after dropping any run of it some other test made in two processes); it
    stays in the process cache for the tests after it."""
    from mumodel.symbolic.audit import entries, run_audit
    from mumodel.symbolic.parsing.source import read_paper

    entries._RUNS.pop(read_paper(None).sha256, None)
    return tuple(run_audit())


@pytest.fixture(scope="session")
def reproduced(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The main job's output with its built-in defaults (``mumodel reproduce --out ...``),
    written once per test run: the first worker to ask writes it under a lock in the run's
    shared temporary folder, the others read it (tests only read it)."""
    from mumodel.numeric.cli import main

    base = tmp_path_factory.getbasetemp()
    root = base.parent if os.environ.get("PYTEST_XDIST_WORKER") else base  # shared by workers
    out = root / "reproduced" / "mumodel-output"
    with (root / "reproduced.lock").open("w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)  # released when the file closes
        if not (out / "SUMMARY.md").is_file():
            out.parent.mkdir(exist_ok=True)
            assert main(["reproduce", "--out", str(out)]) == 0
    return out


@pytest.fixture
def children_of() -> Callable[[int], list[int]]:
    """Processes whose parent is the given pid, from /proc (zombies included: not reaped)."""
    return processes.children_of
