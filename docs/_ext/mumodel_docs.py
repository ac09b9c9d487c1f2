"""Sphinx directives that build pages from the code, so the documentation cannot drift from it.

``mumodel-cli``
    The command-line reference: the ``--help`` of ``mumodel`` and of every subcommand, read
    from the parser that :func:`mumodel.numeric.cli.build_parser` returns.
``mumodel-api``
    ``automodule`` for a package and every public module below it (no name component starting
    with an underscore, no ``__main__``), found with :func:`pkgutil.walk_packages`.
"""

from __future__ import annotations

import argparse
import functools
import importlib
import inspect
import pkgutil
from typing import Any

from docutils import nodes
from docutils.statemachine import StringList
from sphinx.application import Sphinx
from sphinx.util.docutils import SphinxDirective
from sphinx.util.nodes import nested_parse_with_titles

from mumodel.numeric.cli import build_parser

HELP_WIDTH = 88
"""Column width of the rendered help (argparse would otherwise read the terminal's)."""


def _fixed_width(parser: argparse.ArgumentParser) -> None:
    parser.formatter_class = functools.partial(parser.formatter_class, width=HELP_WIDTH)


def subcommands(parser: argparse.ArgumentParser) -> list[tuple[str, str, argparse.ArgumentParser]]:
    """``(name, one-line help, parser)`` of every subcommand, in the order ``--help`` lists them."""
    out = []
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            summary = {a.dest: a.help or "" for a in action._choices_actions}
            for name, sub in action.choices.items():
                out.append((name, summary.get(name, ""), sub))
    return out


def _section(document: Any, title: str, *body: nodes.Node) -> nodes.section:
    section = nodes.section()
    section["ids"].append(nodes.make_id(title))
    section += nodes.title(title, title)
    for node in body:
        section += node
    document.note_implicit_target(section)
    return section


class CliReference(SphinxDirective):
    """Render ``mumodel --help`` and each ``mumodel COMMAND --help`` as literal blocks."""

    has_content = False

    def run(self) -> list[nodes.Node]:
        parser = build_parser()
        _fixed_width(parser)
        commands = subcommands(parser)
        if not commands:
            raise self.error("mumodel-cli: the parser has no subcommands")
        out: list[nodes.Node] = [
            _section(self.state.document, "mumodel", nodes.literal_block(text=parser.format_help()))
        ]
        for name, summary, sub in commands:
            _fixed_width(sub)
            body: list[nodes.Node] = []
            if summary:
                body.append(nodes.paragraph(text=summary[0].upper() + summary[1:] + "."))
            body.append(nodes.literal_block(text=sub.format_help()))
            out.append(_section(self.state.document, f"mumodel {name}", *body))
        return out


def public_modules(package: str) -> list[str]:
    """``package`` and its public submodules, sorted by name."""
    pkg = importlib.import_module(package)
    names = [package]
    for info in pkgutil.walk_packages(pkg.__path__, prefix=package + "."):
        parts = info.name.split(".")
        if any(part.startswith("_") for part in parts):
            continue
        names.append(info.name)
    return sorted(names)


def own_members(module: str) -> list[str]:
    """The public names of ``module`` (its ``__all__``) less classes and functions it imports.

    A re-exported class is documented where it is defined, once.
    """
    mod = importlib.import_module(module)
    names = getattr(mod, "__all__", None) or [n for n in vars(mod) if not n.startswith("_")]
    out = []
    for name in names:
        obj = getattr(mod, name)
        if inspect.ismodule(obj):
            continue
        if (inspect.isclass(obj) or inspect.isroutine(obj)) and obj.__module__ != module:
            continue
        out.append(name)
    return out


class ApiReference(SphinxDirective):
    """``automodule`` of a package (its docstring) and of each public submodule (members)."""

    required_arguments = 1

    def run(self) -> list[nodes.Node]:
        package = self.arguments[0]
        lines = [f".. automodule:: {package}", "   :no-members:", ""]
        for name in public_modules(package)[1:]:
            members = own_members(name)
            option = f":members: {', '.join(members)}" if members else ":no-members:"
            lines += [name, "-" * len(name), "", f".. automodule:: {name}", f"   {option}", ""]
        container = nodes.section()
        container.document = self.state.document
        nested_parse_with_titles(self.state, StringList(lines, source=package), container)
        return container.children


def setup(app: Sphinx) -> dict[str, Any]:
    app.add_directive("mumodel-cli", CliReference)
    app.add_directive("mumodel-api", ApiReference)
    return {"version": "1", "parallel_read_safe": True, "parallel_write_safe": True}
