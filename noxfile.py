#!/usr/bin/env python3
# /// script
# dependencies = ["nox>=2025.10.14"]
# ///
"""Developer sessions: ``nox -s tests``, ``nox -s lint``, ``nox -s docs``, ``nox -s bench``.

Each session installs the package with the extra it needs into its own virtual environment.
``nox`` (or ``./noxfile.py``) alone runs tests, lint and docs; the benchmarks run only when
asked for.  The built pages are in ``docs/_build/html`` (the worked examples in
``docs/_build/html/auto_examples/index.html``).
"""

from __future__ import annotations

import shutil

import nox

nox.needs_version = ">=2025.10.14"
nox.options.default_venv_backend = "venv"


@nox.session
def tests(session: nox.Session) -> None:
    """The test suite (arguments after ``--`` go to pytest)."""
    session.install("-e", ".[test,hopsy,distributed]")
    session.run(
        "python",
        "-m",
        "pytest",
        "-n",
        "auto",
        "--dist",
        "loadgroup",
        *session.posargs,
        env={"MPLBACKEND": "Agg"},
    )


@nox.session
def lint(session: nox.Session) -> None:
    """Ruff (lint and format check) and mypy over the sources and the tests."""
    session.install("-e", ".[test]")
    session.run("ruff", "check", ".")
    session.run("ruff", "format", "--check", ".")
    session.run("bash", ".ci/typecheck", external=True)


@nox.session
def docs(session: nox.Session) -> None:
    """The documentation as CI builds it: HTML and the pages' doctests, warnings as errors.

    The gallery's pages are removed first, so that every example in ``examples/`` runs (the
    build would otherwise run again only the scripts that changed).
    """
    session.install("-e", ".[docs]")
    shutil.rmtree("docs/auto_examples", ignore_errors=True)
    for builder in ("html", "doctest"):
        out = f"docs/_build/{builder}"
        session.run("python", "-m", "sphinx", "-W", "--keep-going", "-b", builder, "docs", out)


@nox.session(default=False)
def bench(session: nox.Session) -> None:
    """``python benchmarks/run.py --quick``; arguments after ``--`` replace ``--quick``."""
    session.install("-e", ".")
    session.run("python", "benchmarks/run.py", *(session.posargs or ["--quick"]))


if __name__ == "__main__":
    nox.main()
