"""``mumodel verify``: the audit of the printed paper against the model."""

from __future__ import annotations

import argparse
import contextlib
import sys
import tempfile
from pathlib import Path
from typing import Any

from mumodel.numeric.cli.common import add_cache_argument, write_out
from mumodel.numeric.formats import AUDIT_FORMATS
from mumodel.numeric.limits import PAPER_MAX_BYTES

__all__ = ["register"]


def register(sub: Any) -> None:
    p = sub.add_parser(
        "verify",
        help="audit the paper's equations, numbers and claims against the model",
        description="Parse every displayed equation of the paper (strict SymPy LaTeX parser), "
        "read its stated numbers and claims, and compare each with the verified derivation and "
        "the numeric solvers. Each entry: id, source, printed, derived, status (agrees, "
        "differs, ambiguous), detail. Exit 0 when the package's own computations are "
        "consistent, whatever the paper's status; 1 if two of them disagree.",
    )
    p.add_argument(
        "--paper",
        type=Path,
        default=None,
        help="LaTeX source of the paper (default: the copy shipped with the package; - reads "
        f"standard input); at most {PAPER_MAX_BYTES} bytes",
    )
    p.add_argument("--format", default="table", choices=AUDIT_FORMATS)
    add_cache_argument(p)
    p.set_defaults(handler=run)


def _paper_file(path: Path, holding: contextlib.ExitStack) -> Path:
    """``path`` when it is a regular file within the size cap; standard input (``-``), a pipe
    or a device read once, up to the cap, into a temporary file the audit can read again."""
    from mumodel.numeric.errors import ParameterError

    if path.is_file():
        if path.stat().st_size > PAPER_MAX_BYTES:
            raise ParameterError(
                f"--paper must be at most {PAPER_MAX_BYTES} bytes (got "
                f"{path.stat().st_size} bytes in {str(path)!r})"
            )
        return path
    try:
        if str(path) == "-":
            data = sys.stdin.buffer.read(PAPER_MAX_BYTES + 1)
        elif path.exists() and not path.is_dir():
            with path.open("rb") as fh:
                data = fh.read(PAPER_MAX_BYTES + 1)
        else:
            raise ParameterError(f"paper must be a readable LaTeX file (got {str(path)!r})")
    except OSError as exc:
        raise ParameterError(
            f"paper must be a readable LaTeX file (got {str(path)!r}: {exc.strerror or exc})"
        ) from None
    if len(data) > PAPER_MAX_BYTES:
        raise ParameterError(
            f"--paper must be at most {PAPER_MAX_BYTES} bytes (got more from {str(path)!r})"
        )
    copy = Path(holding.enter_context(tempfile.TemporaryDirectory(prefix="mumodel-paper-")))
    (copy / "paper.tex").write_bytes(data)
    return copy / "paper.tex"


def run(args: argparse.Namespace) -> int:
    with contextlib.ExitStack() as holding:
        shown = args.paper
        if args.paper is not None:
            args.paper = _paper_file(args.paper, holding)
        return _audit(args, shown)


def _audit(args: argparse.Namespace, shown: Path | None) -> int:
    """The audit of ``args.paper`` (a file the audit can read again); messages name the
    paper as the user gave it, ``shown``."""
    from mumodel.numeric.errors import ParameterError
    from mumodel.numeric.paper import EQUATION_NUMBERS
    from mumodel.numeric.pool import process_pool, usable_cores
    from mumodel.symbolic.audit import AuditConsistencyError, render, run_audit
    from mumodel.symbolic.derivation.checks import VerificationError
    from mumodel.symbolic.parsing.source import read_paper

    if args.paper is not None:
        try:
            labels = set(read_paper(args.paper).equations)
        except (OSError, ValueError) as exc:
            raise ParameterError(f"paper could not be read: {exc}") from None
        if not labels & set(EQUATION_NUMBERS):
            raise ParameterError(
                f"paper {str(shown)!r} holds none of the mu-model paper's labelled "
                f"equations ({', '.join(EQUATION_NUMBERS)})"
            )

    try:
        with process_pool(1 if usable_cores() >= 2 else 0) as pool:
            entries = run_audit(args.paper, executor=pool, cache=not args.no_cache)
    except (AuditConsistencyError, VerificationError) as exc:
        first = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        print(f"mumodel: internal inconsistency: {first[:300]}", file=sys.stderr)
        return 1
    except (OSError, UnicodeError) as exc:
        raise ParameterError(f"paper could not be read: {exc}") from None
    write_out(render(entries, args.format))
    return 0
