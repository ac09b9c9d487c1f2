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
import signal
import sys
from collections.abc import Sequence
from typing import Any, NamedTuple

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


class _Outcome(NamedTuple):
    """How the command ends: its exit status and at most one line on standard error."""

    status: int
    line: str | None = None
    silence_stdout: bool = False  # standard output failed: its final flush would fail again


def _io_error(exc: OSError) -> _Outcome:
    if isinstance(exc, BrokenPipeError):
        reason = "standard output was closed"
    elif exc.filename is None:  # standard output (a full disk): the final flush would fail too
        reason = f"{exc.strerror or exc}"
    else:
        return _Outcome(
            EXIT_IO, f"mumodel: error: cannot write output ({exc.filename}): {exc.strerror or exc}"
        )
    return _Outcome(EXIT_IO, f"mumodel: error: cannot write output: {reason}", silence_stdout=True)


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
    """The command's outcome, decided (:func:`_attempt`), settled once and then reported.

    Once settled (:func:`settle`) a stop changes nothing, so a signal that arrives while the
    line is printed leaves the status as it is.  The first stop before that is the outcome,
    and no stop is raised after the first one, so none can interrupt its report.
    """
    # argv None: the process ends after this, so stops are ignored from the block's end on
    with stop_on_signals(final=argv is None):
        try:
            outcome = _attempt(parser, argv)
            settle()
        except Interrupted as exc:  # the first stop, before the outcome settled
            outcome = _stopped(exc)
        if outcome.silence_stdout:
            _silence_stdout()
        if outcome.line is not None:
            _say(outcome.line)
        return outcome.status


def _attempt(parser: argparse.ArgumentParser, argv: Sequence[str] | None) -> _Outcome:
    """Run the command; the outcome of whatever ended it (:func:`_failure`)."""
    try:
        args = parser.parse_args(list(sys.argv[1:] if argv is None else argv))
        status = int(args.handler(args))
        sys.stdout.flush()
        raise_if_interrupted()
        return _Outcome(status)
    except BaseException as exc:
        outcome = _failure(exc)
        if outcome is None:  # argparse's exit, or a failure no stop explains: as it is
            raise
        return outcome


def _failure(exc: BaseException) -> _Outcome | None:
    """The outcome of a command that ``exc`` ended, or None when it is not the command's to
    report."""
    if isinstance(exc, Interrupted):
        return _stopped(exc)
    if isinstance(exc, KeyboardInterrupt):  # raised outside the policy's handler (e.g. by a test)
        return _stopped(Interrupted(signal.SIGINT))
    if isinstance(exc, InternalError):
        return _Outcome(EXIT_INTERNAL, f"mumodel: {exc}")
    if isinstance(exc, MuModelError):
        status = EXIT_IO if isinstance(exc, OutputError) else EXIT_USAGE
        return _Outcome(status, f"mumodel: error: {exc}")
    if not isinstance(exc, Exception):  # argparse's exit (SystemExit) and the like
        return None
    signum = received()
    if signum is not None:
        # a library's clean-up may fail in its own way while the stop unwinds it (e.g.
        # matplotlib finishing a half-written PDF): the stop is the cause, report it
        return _stopped(Interrupted(signum))
    if isinstance(exc, OSError):  # a full disk, an unwritable file, a closed pipe: one line
        return _io_error(exc)
    if isinstance(exc, MemoryError):  # an input too large for the memory this process may use
        return _Outcome(
            EXIT_INTERNAL,
            "mumodel: error: out of memory: the input is too large for the memory this "
            "process may use",
        )
    if isinstance(exc, UnicodeEncodeError):  # a name standard output's encoding cannot hold
        return _Outcome(
            EXIT_IO,
            f"mumodel: error: cannot write output: standard output ({exc.encoding}) cannot "
            f"hold the text {exc.object[exc.start : exc.end]!r}",
        )
    return None


def _stopped(exc: Interrupted) -> _Outcome:
    after = f" after {exc.written} was written in full" if exc.written else ""
    return _Outcome(exc.status, f"mumodel: interrupted by {exc.name}{after}")


if __name__ == "__main__":
    raise SystemExit(main())
