"""The ``mumodel`` command line.

Each subcommand lives in its own module exposing ``register(subparsers)``; modules import
only what their parser needs, and their handlers import the heavy parts (SymPy,
matplotlib) lazily, so ``mumodel solve`` never pays for SymPy.

Errors of the user's making print one line, ``mumodel: error: ...``, and exit with status 2.
"""

from __future__ import annotations

import argparse
import importlib
import sys
from collections.abc import Sequence

from mumodel.numeric.errors import MuModelError

__all__ = ["COMMANDS", "build_parser", "main"]

COMMANDS = (
    "solve",
    "envelope",
    "kj",
    "fit",
    "ensemble",
    "derive",
    "verify",
    "check_formula",
    "figures",
    "reproduce",
    "bench",
)
"""Subcommand modules in ``mumodel.numeric.cli``, in the order ``--help`` lists them."""


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> None:  # type: ignore[override]
        self.exit(2, f"mumodel: error: {message}\n")


def build_parser() -> argparse.ArgumentParser:
    """The argument parser with every available subcommand."""
    parser = _Parser(
        prog="mumodel",
        description="The mu-model of dry granular statics: derive, verify, compute.",
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    sub.required = True
    for name in COMMANDS:
        try:
            module = importlib.import_module(f"mumodel.numeric.cli.{name}")
        except ModuleNotFoundError as exc:
            if exc.name == f"mumodel.numeric.cli.{name}":
                continue
            raise
        module.register(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the exit status."""
    parser = build_parser()
    args = parser.parse_args(list(sys.argv[1:] if argv is None else argv))
    try:
        status = int(args.handler(args))
    except MuModelError as exc:
        print(f"mumodel: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("mumodel: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:
        return 0
    except OSError as exc:  # e.g. a full disk or an unwritable file: one line, no traceback
        where = f" ({exc.filename})" if exc.filename else ""
        print(f"mumodel: error: cannot write output{where}: {exc.strerror or exc}", file=sys.stderr)
        return 1
    return status


if __name__ == "__main__":
    raise SystemExit(main())
