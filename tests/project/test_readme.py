"""The README stays true: its Python example runs and its set-up commands are the real ones."""

from __future__ import annotations

import re
import shlex
from pathlib import Path

import pytest

from mumodel.numeric.cli import build_parser

README = (Path(__file__).resolve().parents[2] / "README.md").read_text(encoding="utf-8")


def _blocks(lang: str) -> list[str]:
    return re.findall(rf"```{lang}\n(.*?)```", README, flags=re.S)


def test_python_example_runs() -> None:
    (code,) = _blocks("python")
    namespace: dict[str, object] = {}
    exec(compile(code, "README.md", "exec"), namespace)  # our own file, not user input
    assert namespace["res"].admissible  # type: ignore[attr-defined]


def test_setup_commands() -> None:
    setup = _blocks("bash")[0]
    (extras,) = re.findall(r"pip install -e ('\.\[[a-z,]+\]')", setup)
    assert "mumodel reproduce" in setup
    (command,) = (line.split("#")[0].strip() for line in setup.splitlines() if "pytest" in line)
    assert command.startswith("python -m pytest")
    ci = (Path(__file__).resolve().parents[2] / ".ci" / "run").read_text(encoding="utf-8")
    assert command in ci.splitlines()  # CI runs the README's test command
    installs = [line for line in ci.splitlines() if "pip install" in line]
    assert any(f"-e {extras}" in line for line in installs)  # with the README's extras


def _cli_examples() -> list[list[str]]:
    out = []
    for block in _blocks("bash"):
        for line in block.splitlines():
            line = line.split("#")[0].strip()
            if line.startswith("mumodel ") and "[" not in line:
                out.append(shlex.split(line)[1:])
    return out


@pytest.mark.parametrize("argv", _cli_examples(), ids=lambda a: " ".join(a)[:60])
def test_cli_examples_parse(argv: list[str]) -> None:
    """Every example command line of the README is accepted by the parser."""
    args = build_parser().parse_args(argv)
    assert callable(args.handler)
    # main() builds the named subcommand alone: the same parse
    assert vars(build_parser(argv[0]).parse_args(argv)) == vars(args)


def test_every_subcommand_is_registered_under_its_modules_name() -> None:
    import argparse

    from mumodel.numeric.cli import COMMANDS, command_name

    (sub,) = (a for a in build_parser()._actions if isinstance(a, argparse._SubParsersAction))
    assert list(sub.choices) == [command_name(m) for m in COMMANDS]
    for module in COMMANDS:
        alone = build_parser(command_name(module))
        (one,) = (a for a in alone._actions if isinstance(a, argparse._SubParsersAction))
        assert list(one.choices) == [command_name(module)]
