"""``check-formula`` never executes its input: injection attempts give exit 2 and do nothing."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

from mumodel.numeric.cli import main
from mumodel.symbolic.formula import FormulaError, check_formula

ROOT = Path(__file__).resolve().parents[2]


def _attempts(sentinel: Path) -> list[str]:
    s = str(sentinel)
    return [
        f"__import__('os').system('touch {s}')",
        f'__import__("os").system("touch {s}")',
        f"exec(open('{s}','w'))",
        r"\input{/etc/passwd}",
        r"\include{/etc/passwd}",
        r"\write18{touch " + s + "}",
        r"\immediate\write18{ls}",
        r"\def\x{y}\x",
        r"\newcommand{\x}{m}",
        r"\catcode`\^^@=11",
        r"\mathit{__import__}",
        r"\operatorname{eval}(m)",
        r"\text{$(rm -rf /)$}",
        "m; import os",
        "m\x00g",
        "m\x1bg",
        "m g" + "\u202e",
        "2^{2^{2^{99}}}",
        "2^{2^{60}}",
        r"m^{10000}",
        r"\mu_w^{99999999999999999999}",
        "9" * 400,
        "{" * 300 + "m" + "}" * 300,
        "(" * 100 + "m" + ")" * 100,
        "m+" * 1200 + "m",
        r"\sum_{k=0}^{1000000000} m",
        r"\prod_{n=0}^{10^{9}} m",
        r"\frac{}{}",
        r"m = g = \mu",
        "",
        "   ",
        "$",
        r"\int_0^1 m\,dx",
        r"\lim_{x\to 0} m",
        r"|m|",
        r"m!",
        r"f(m)",
        r"\frac{d}{dx} m",
        r"m g / 0",
        "m'",
        "m % comment",
        "m & g",
        "m # g",
    ]


def test_injection_attempts_are_rejected_without_side_effects(tmp_path: Path) -> None:
    sentinel = tmp_path / "pwned"
    for text in _attempts(sentinel):
        with pytest.raises(FormulaError) as exc:
            check_formula(text, "saturation", timeout=20)
        msg = str(exc.value)
        assert msg, text
        assert "\n" not in msg, (text, msg)
    assert not sentinel.exists()


@pytest.mark.parametrize(
    "text",
    [
        "__import__('os').system('true')",
        r"\input{/etc/passwd}",
        "2^{2^{2^{99}}}",
        "{" * 300 + "m" + "}" * 300,
        "m\x00g",
    ],
)
def test_cli_gives_exit_2_and_one_line(text: str, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["check-formula", text, "--against", "kJ"]) == 2
    captured = capsys.readouterr()
    assert captured.out == ""
    assert captured.err.startswith("mumodel: error: ")
    assert captured.err.count("\n") == 1


@pytest.mark.parametrize(
    "text", [r"0 = \frac{m g}{2 \sigma \vartheta}", r"m g = \frac{m g}{2 \sigma \vartheta}"]
)
def test_a_left_side_that_is_not_a_name_is_refused_not_dropped(text: str) -> None:
    # the left side was thrown away: "0 = (the saturation)" was "equal"
    with pytest.raises(FormulaError, match=r"^the left side of '=' must be a name"):
        check_formula(text, "saturation")


@pytest.mark.parametrize(
    ("text", "needle"),
    [
        (r"\left\{ m g \right.", r"^unclosed '\{' in the formula: a one-sided delimiter"),
        (r"\left. m g \right)", r"^unbalanced '\)' in the formula: a one-sided delimiter"),
        (r"( m g", r"^unclosed '\(' in the formula$"),  # no hint without \left. or \right.
    ],
)
def test_a_one_sided_delimiter_is_named_in_the_message(text: str, needle: str) -> None:
    with pytest.raises(FormulaError, match=needle):
        check_formula(text, "saturation")


@pytest.mark.parametrize("text", ["2^{2^{2}}", r"\sum_{k=1}^{10^{9}} k"])
def test_a_power_in_a_superscript_is_refused_as_exponent_or_upper_limit(text: str) -> None:
    with pytest.raises(FormulaError, match=r"^a superscript \(an exponent or an upper limit\)"):
        check_formula(text, "kJ")


@pytest.mark.parametrize(
    ("text", "needle"),
    [
        # LaTeX refuses a^b^c and a_b_c; read as a^{bc} they went round the exponent caps
        ("m^2^3", "double superscript"),
        ("m^{100}^{100}^{100}^{100}", "double superscript"),
        ("m_1_2", "double subscript"),  # the message named an internal placeholder
        # {a^b}^c is a^{bc}: the product of the exponents is bounded as one exponent is
        ("{m^{100}}^{100}", r"exponent 10000 is too large \(at most 100\)"),
    ],
)
def test_stacked_scripts_are_refused_at_once(text: str, needle: str) -> None:
    with pytest.raises(FormulaError, match=needle):
        check_formula(text, "kJ")


@pytest.mark.slow
def test_time_is_bounded() -> None:
    import time

    from mumodel.symbolic.formula import _run_bounded

    # the machinery: work that would take 60 s is killed at the bound
    with pytest.raises(FormulaError, match="no verdict within 1 s"):
        _run_bounded(time.sleep, (60,), timeout=1)
    # end to end: a tower of exponentials passes the screening but cannot be evaluated; it is
    # either killed at the bound or overflows -- both are reported as invalid input
    with pytest.raises(FormulaError, match=r"no verdict within 3 s|could not be evaluated"):
        check_formula(r"\exp(\exp(\exp(\exp(100))))", "saturation", timeout=3)


def _calls(path: Path) -> list[tuple[str, bool, ast.Call]]:
    """(called name, called as an attribute, node) for every call in a source file."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    out = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Call):
            f = node.func
            if isinstance(f, ast.Name):
                out.append((f.id, False, node))
            elif isinstance(f, ast.Attribute):
                out.append((f.attr, True, node))
    return out


SOURCES = [
    ROOT / "symbolic" / "formula.py",
    *sorted((ROOT / "symbolic" / "audit").glob("*.py")),
    *sorted((ROOT / "symbolic" / "parsing").glob("*.py")),
    ROOT / "numeric" / "cli" / "check_formula.py",
    ROOT / "numeric" / "cli" / "verify.py",
]


@pytest.mark.parametrize("path", SOURCES, ids=lambda p: p.name)
def test_no_code_execution_primitives(path: Path) -> None:
    bare = {"eval", "exec", "compile", "sympify", "parse_expr", "S", "__import__", "lambdify"}
    attribute = {"eval", "exec", "sympify", "parse_expr", "lambdify", "S"}
    for name, is_attr, node in _calls(path):
        assert name not in (attribute if is_attr else bare), f"{path.name}:{node.lineno}: {name}"


def test_parse_latex_is_called_in_strict_mode() -> None:
    calls = [
        n
        for name, _, n in _calls(ROOT / "symbolic" / "parsing" / "safeparse.py")
        if name == "parse_latex"
    ]
    assert calls, "parse_latex must be used"
    for node in calls:
        strict = [k for k in node.keywords if k.arg == "strict"]
        assert strict
        assert isinstance(strict[0].value, ast.Constant)
        assert strict[0].value.value is True
