"""The audit's LaTeX prose: special characters escaped, ``$...$`` kept as math."""

from __future__ import annotations

from mumodel.symbolic.audit.report import tex_prose
from mumodel.symbolic.latex.builder import escape_text


def test_an_escaped_dollar_is_a_printed_dollar_not_the_start_of_math() -> None:
    assert tex_prose(r"costs \$5 and $x_1$") == r"costs \$5 and $x_1$"


def test_prose_is_escaped_as_the_derivation_escapes_text() -> None:
    prose = "50% of P_0 & 45° {more} #1 ~ a^b \\ c"
    assert tex_prose(prose) == escape_text(prose)
    assert "$^\\circ$" in escape_text(prose)
