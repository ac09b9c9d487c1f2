"""The one rule for numbers a user writes: on the command line and in data files alike.

A number is an ASCII decimal literal, ``[+-]digits[.[digits]][e[+-]digits]`` or
``[+-].digits[e[+-]digits]`` (``1.`` and ``.5`` are numbers), of at most
:data:`MAX_CHARS` characters (surrounding white space is ignored).  Full-width or other
non-ASCII digits (``５``, ``٥``), the Unicode minus U+2212, digit-group underscores (``1_5``,
which Python's ``float`` accepts) and hexadecimal are refused, each with a sentence that says
so; ``inf`` and ``nan`` are recognised only to be refused as not finite, and a literal that
is not 0 but reads as 0 (``1e-400``, below the smallest double) is refused too.

:func:`read_number` raises :class:`NumberRuleError`, whose message completes the sentence
``"NAME must ..."``, so that every caller names what it reads: the command line the option,
the data reader the row and the column.

Examples
--------
>>> read_number(" -1.5e3 ")
-1500.0
>>> read_number("1_5")
Traceback (most recent call last):
...
mumodel.numeric.number_rule.NumberRuleError: be a number (got '1_5')
>>> read_number("\\u0662\\u0661")  # doctest: +ELLIPSIS
Traceback (most recent call last):
...
mumodel.numeric.number_rule.NumberRuleError: be written with ASCII digits with '-' ...
"""

from __future__ import annotations

import math
import re

__all__ = ["FLOAT", "MAX_CHARS", "NONFINITE", "RULE", "NumberRuleError", "read_number"]

MAX_CHARS = 100
"""Longest number (characters, white space around it not counted)."""

FLOAT = re.compile(r"[+-]?(?:[0-9]+(?:\.[0-9]*)?|\.[0-9]+)(?:[eE][+-]?[0-9]+)?")
INT = re.compile(r"[+-]?[0-9]+")
NONFINITE = re.compile(r"[+-]?(?:inf|infinity|nan)", re.IGNORECASE)
RULE = "ASCII digits with '-' (hyphen-minus) as the sign, '.' and 'e'"


class NumberRuleError(ValueError):
    """A text that breaks the number rule; the message completes ``"NAME must ..."``."""


def read_number(text: str, integer: bool = False) -> float | int:
    """The number ``text`` writes, by the rule of the module docstring.

    ``integer`` asks for an integer literal (no point, no exponent).  A literal beyond the
    largest double is refused as not finite.
    """
    s = text.strip()
    kind = "an integer" if integer else "a number"
    if len(s) > MAX_CHARS:
        raise NumberRuleError(f"be {kind} of at most {MAX_CHARS} characters")
    if not s.isascii():
        raise NumberRuleError(f"be written with {RULE} (got {text!r})")
    if NONFINITE.fullmatch(s):
        raise NumberRuleError(f"be a finite number (got {text!r})")
    if integer:
        if not INT.fullmatch(s):
            raise NumberRuleError(f"be an integer (got {text!r})")
        return int(s)
    if not FLOAT.fullmatch(s):
        raise NumberRuleError(f"be a number (got {text!r})")
    value = float(s)
    if not math.isfinite(value):
        raise NumberRuleError(f"be a finite number (got {text!r}, beyond the largest double)")
    mantissa = re.split("[eE]", s)[0]
    if value == 0 and mantissa.strip("+-.0"):
        raise NumberRuleError(
            f"be a number a double holds (got {s}: below the smallest double, it would read as 0)"
        )
    return value
