"""The ``mumodel`` command line.

Each subcommand lives in its own module exposing ``register(subparsers)``; modules import
only what their parser needs, and their handlers import the heavy parts (SymPy,
matplotlib) lazily, so ``mumodel solve`` never pays for SymPy.  Every subcommand module is
part of the package: a missing one is an installation error that fails loudly.

Exit statuses (README, "Exit statuses"):

* 0 success; 1 a negative answer (``check-formula``: different; ``derive``: a step failed
  verification or no PDF; ``verify``: the package's own computations disagree);
* 2 bad input: one line ``mumodel: error: ...`` naming the option and its range;
* 70 internal error (``EX_SOFTWARE``), e.g. a result that is not finite: nothing is printed;
* 74 input/output error (``EX_IOERR``): standard output closed or full, an output file that
  cannot be written, or an output folder that changed during the run;
* 128 + n: stopped by signal n (SIGINT 130, SIGTERM 143, SIGHUP 129), after removing staged
  output and child processes (:mod:`mumodel.numeric.interrupt`).
"""

from __future__ import annotations

import argparse
import contextlib
import os
import re
import sys
from collections.abc import Sequence
from typing import Any

from mumodel.numeric.cli import (
    check_formula,
    derive,
    ensemble,
    envelope,
    figures,
    fit,
    kj,
    network,
    pack,
    reproduce,
    sample,
    solve,
    verify,
)
from mumodel.numeric.errors import InternalError, MuModelError, OutputError
from mumodel.numeric.interrupt import (
    Interrupted,
    raise_if_interrupted,
    received,
    settle,
    stop_on_signals,
)

__all__ = [
    "COMMANDS",
    "EXIT_INTERNAL",
    "EXIT_IO",
    "EXIT_USAGE",
    "build_parser",
    "command_name",
    "main",
]

COMMANDS = (
    solve,
    envelope,
    sample,
    network,
    pack,
    kj,
    fit,
    ensemble,
    derive,
    verify,
    check_formula,
    figures,
    reproduce,
)
"""Subcommand modules, in the order ``--help`` lists them."""

EXIT_USAGE = 2
EXIT_INTERNAL = 70
EXIT_IO = 74

# argparse takes "-inf" or "-1e-5" for an option name; every token that starts with "-" and a
# digit, a point or inf/nan is a (negative) number here, so it reaches the option's range check
_NEGATIVE_NUMBER = re.compile(r"^-(?:[0-9]|\.[0-9]|inf|nan)", re.IGNORECASE)


class _Parser(argparse.ArgumentParser):
    def __init__(self, *args: object, **kwargs: object) -> None:
        super().__init__(*args, **kwargs)  # type: ignore[arg-type]
        self._negative_number_matcher = _NEGATIVE_NUMBER

    def error(self, message: str) -> None:  # type: ignore[override]
        # "argument --mass: --mass must ..." says the name twice: keep the type's sentence
        message = re.sub(r"^argument (\S+): (?=\1 )", "", message)
        self.exit(EXIT_USAGE, f"mumodel: error: {message}\n")


def command_name(module: Any) -> str:
    """The subcommand a module of :data:`COMMANDS` registers (``check_formula``:
    ``check-formula``)."""
    return str(module.__name__).rsplit(".", 1)[-1].replace("_", "-")


def build_parser(command: str | None = None) -> argparse.ArgumentParser:
    """The argument parser with every subcommand, or with ``command``'s alone.

    :func:`main` parses a command line that names a subcommand with that one alone: the
    other twelve's arguments are not built (argparse takes about 20 ms for all of them, most of
    an in-process call of a quick command); the parse is the same.
    """
    parser = _Parser(
        prog="mumodel",
        description="The mu-model of dry granular statics: derive, verify, compute. Exit "
        "status: 0 ok, 1 negative answer, 2 bad input, 70 internal error, 74 I/O error, "
        "128+n stopped by signal n.",
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    sub.required = True
    for module in COMMANDS:
        if command is None or command_name(module) == command:
            module.register(sub)
    return parser


def _say(text: str) -> None:
    if sys.stderr is not None:
        with contextlib.suppress(OSError, ValueError):
            sys.stderr.write(text + "\n")
            sys.stderr.flush()


def _silence_stdout() -> None:
    """Point file descriptor 1 at /dev/null so that the interpreter's final flush is quiet."""
    with contextlib.suppress(OSError, ValueError, AttributeError):
        fd = os.open(os.devnull, os.O_WRONLY)
        os.dup2(fd, sys.stdout.fileno())
        os.close(fd)


def _io_error(exc: OSError) -> int:
    if isinstance(exc, BrokenPipeError):
        _silence_stdout()
        _say("mumodel: error: cannot write output: standard output was closed")
    elif exc.filename is None:  # standard output (a full disk): the final flush would fail too
        _silence_stdout()
        _say(f"mumodel: error: cannot write output: {exc.strerror or exc}")
    else:
        _say(f"mumodel: error: cannot write output ({exc.filename}): {exc.strerror or exc}")
    return EXIT_IO


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the exit status (see the module docstring)."""
    if sys.stdout is None:
        _say("mumodel: error: cannot write output: standard output is closed")
        return EXIT_IO
    given = list(sys.argv[1:] if argv is None else argv)
    names = [command_name(m) for m in COMMANDS]
    parser = build_parser(given[0] if given and given[0] in names else None)
    return _run(parser, argv)


def _run(parser: argparse.ArgumentParser, argv: Sequence[str] | None) -> int:
    # argv None: the process ends after this, so stops are ignored from the block's end on
    with stop_on_signals(final=argv is None):
        try:
            return _attempt(parser, argv)
        except Interrupted as exc:  # the first stop, while an error was being reported
            settle()
            return _interrupted(exc)


def _attempt(parser: argparse.ArgumentParser, argv: Sequence[str] | None) -> int:
    """The command's status; every way out settles it first (:func:`settle`)."""
    try:
        args = parser.parse_args(list(sys.argv[1:] if argv is None else argv))
        status = int(args.handler(args))
        sys.stdout.flush()
        raise_if_interrupted()
        settle()
        return status
    except Interrupted as exc:
        settle()
        return _interrupted(exc)
    except KeyboardInterrupt:  # raised outside the policy's handler (e.g. by a test)
        settle()
        _say("mumodel: interrupted by SIGINT")
        return 130
    except MuModelError as exc:
        settle()
        internal = isinstance(exc, InternalError)
        _say(f"mumodel: {exc}" if internal else f"mumodel: error: {exc}")
        if internal:
            return EXIT_INTERNAL
        return EXIT_IO if isinstance(exc, OutputError) else EXIT_USAGE
    except OSError as exc:  # a full disk, an unwritable file, a closed pipe: one line
        settle()
        if received() is None:
            return _io_error(exc)
        return _interrupted(Interrupted(received() or 0))
    except Exception:
        # a library's clean-up may fail in its own way while the stop unwinds it (e.g.
        # matplotlib finishing a half-written PDF): the stop is the cause, report it
        signum = received()
        if signum is None:
            raise
        settle()
        return _interrupted(Interrupted(signum))


def _interrupted(exc: Interrupted) -> int:
    _say(f"mumodel: interrupted by {exc.name}")
    return exc.status


if __name__ == "__main__":
    raise SystemExit(main())
