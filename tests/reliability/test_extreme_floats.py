"""Property: every numeric option, fed extreme floats, gives exit 0 with finite output or exit 2
with one line (``mumodel: error: ...``) -- never a traceback, never inf or NaN printed.

Floats include infinities, NaN, subnormals, signed zeros and the largest doubles; they reach
the command line as ``repr`` text and in exponent notation, as a user would type them.
"""

from __future__ import annotations

import math
import re
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from mumodel.numeric.cli import main

EXTREME = st.floats(allow_nan=True, allow_infinity=True, allow_subnormal=True, width=64)
NEAR_EDGES = st.sampled_from(
    [0.0, -0.0, 5e-324, -5e-324, 2.2250738585072014e-308, 1e-300, 1e300, 1.7976931348623157e308,
     -1.7976931348623157e308, 89.99999999999999, 90.0, 1e-15, 1.0, 0.9999999999999999,
     1.0000000000000002, 709.0, -709.0, 1e6, -1e6, 1000001.0]
)  # fmt: skip
NUMBER = st.one_of(EXTREME, NEAR_EDGES)


def _text(x: float, style: int) -> str:
    return repr(x) if style == 0 else f"{x:.17e}" if style == 1 else f"{x:g}"


TEXT = st.builds(_text, NUMBER, st.integers(0, 2))
INT_TEXT = st.one_of(st.integers(-(10**30), 10**30).map(str), TEXT)

SOLVE_FLOATS = (
    "--mass",
    "--alpha",
    "--mu",
    "--mu-b",
    "--mu-c",
    "--sigma",
    "--overweight",
    "--top-mu",
    "--top-alpha",
)
_NUMBER_WORD = re.compile(r"(?i)\b-?(inf|infinity|nan)\b")


def _run(capsys: pytest.CaptureFixture[str], argv: list[str]) -> tuple[int, str, str]:
    try:
        code = main(argv)
    except SystemExit as exc:
        code = int(exc.code or 0)
    out, err = capsys.readouterr()
    return code, out, err


def _check(code: int, out: str, err: str, argv: list[str]) -> None:
    assert "Traceback" not in err, argv
    if code == 0:
        assert not _NUMBER_WORD.search(out), (argv, out[:300])
        assert err == "", (argv, err)
        return
    assert code == 2, (argv, code, err)
    assert out == "", argv
    lines = err.strip().splitlines()
    assert len(lines) == 1, (argv, lines)
    assert lines[0].startswith("mumodel: error: "), (argv, lines)


SETTINGS = settings(
    max_examples=400,
    deadline=None,
    suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow],
    derandomize=True,
)


@SETTINGS
@given(
    values=st.dictionaries(st.sampled_from(SOLVE_FLOATS), TEXT, min_size=1, max_size=4),
    grains=st.one_of(st.just("4"), INT_TEXT.filter(lambda s: len(s) < 40)),
    method=st.sampled_from(["iterative", "closed", "linear", "mpmath"]),
    fmt=st.sampled_from(["table", "csv", "json"]),
)
def test_solve_options(
    capsys: pytest.CaptureFixture[str], values: dict[str, str], grains: str, method: str, fmt: str
) -> None:
    try:
        small = int(grains) <= 5000
    except ValueError:
        small = True
    argv = ["solve", "--grains", grains if small else "4", "--method", method, "--format", fmt]
    for option, text in values.items():
        argv.append(f"{option}={text}")
    _check(*_run(capsys, argv), argv)


@SETTINGS
@given(
    mu=st.lists(TEXT, min_size=1, max_size=3),
    mu_w=st.lists(TEXT, min_size=1, max_size=3),
    alpha=st.one_of(st.just("45"), TEXT),
    fmt=st.sampled_from(["table", "csv", "json"]),
)
def test_kj_options(
    capsys: pytest.CaptureFixture[str], mu: list[str], mu_w: list[str], alpha: str, fmt: str
) -> None:
    argv = [
        "kj",
        f"--mu={','.join(mu)}",
        f"--mu-w={','.join(mu_w)}",
        f"--alpha={alpha}",
        "--format",
        fmt,
    ]
    _check(*_run(capsys, argv), argv)


@SETTINGS
@given(start=TEXT, stop=TEXT, num=st.integers(1, 50))
def test_kj_range_syntax(
    capsys: pytest.CaptureFixture[str], start: str, stop: str, num: int
) -> None:
    argv = ["kj", "--mu", "0.5", f"--mu-w={start}:{stop}:{num}", "--format", "json"]
    _check(*_run(capsys, argv), argv)


@settings(max_examples=60, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.function_scoped_fixture])  # fmt: skip
@given(timeout=TEXT)
def test_check_formula_timeout(capsys: pytest.CaptureFixture[str], timeout: str) -> None:
    value = float(timeout) if re.fullmatch(r"[-+0-9.e]+", timeout) else math.nan
    if 1.0 <= value <= 3600.0:
        timeout = "0.5"  # a valid bound would run the check: keep the example about ranges
    argv = ["check-formula", "x", "--against", "eta", f"--timeout={timeout}"]
    _check(*_run(capsys, argv), argv)


@settings(max_examples=100, deadline=None, derandomize=True)
@given(text=INT_TEXT)
def test_integer_option_types(text: str) -> None:
    """``--seed``, ``--repeat``: the argparse types accept exactly the documented integers."""
    import argparse

    from mumodel.numeric.cli.common import positive_int, seed_int
    from mumodel.numeric.limits import SEED_MAX

    cases = ((seed_int("--seed"), 0, SEED_MAX), (positive_int("--repeat", 100), 1, 100))
    for parse, lo, hi in cases:
        try:
            value = parse(text)
        except argparse.ArgumentTypeError as exc:
            message = str(exc)
        else:
            assert lo <= value <= hi
            assert value == int(text)
            continue
        assert "\n" not in message
        assert message.startswith("--")


FIT_FLOATS = ("--mass", "--alpha", "--overweight", "--top-mu", "--top-alpha", "--sigma")
FIT_DATA = "filled_mass,apparent_mass,uncertainty\n10,8,1\n20,15,1\n30,21,1\n"


@settings(max_examples=120, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.function_scoped_fixture])  # fmt: skip
@given(
    values=st.dictionaries(st.sampled_from(FIT_FLOATS), TEXT, min_size=1, max_size=3),
    fmt=st.sampled_from(["table", "json"]),
)
def test_fit_options(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, values: dict[str, str], fmt: str
) -> None:
    data = tmp_path / "d.csv"
    data.write_text(FIT_DATA, encoding="utf-8")
    argv = ["fit", str(data), "--model", "homogeneous", "--format", fmt]
    for option, text in values.items():
        argv.append(f"{option}={text}")
    _check(*_run(capsys, argv), argv)


@settings(max_examples=120, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.function_scoped_fixture])  # fmt: skip
@given(cells=st.lists(TEXT, min_size=3, max_size=3))
def test_fit_data_cells(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, cells: list[str]
) -> None:
    data = tmp_path / "d.csv"
    data.write_text(FIT_DATA + ",".join(cells) + "\n", encoding="utf-8")
    argv = ["fit", str(data), "--model", "homogeneous", "--format", "json"]
    _check(*_run(capsys, argv), argv)


ENVELOPE_FLOATS = (
    "--mass",
    "--alpha",
    "--mu-max",
    "--sigma-max",
    "--overweight",
    "--top-mu-max",
    "--rolling",
)


@settings(max_examples=80, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.function_scoped_fixture])  # fmt: skip
@given(
    values=st.dictionaries(st.sampled_from(ENVELOPE_FLOATS), TEXT, min_size=1, max_size=3),
    cones=st.sampled_from(["paper", "coulomb"]),
)
def test_envelope_options(
    capsys: pytest.CaptureFixture[str], values: dict[str, str], cones: str
) -> None:
    argv = ["envelope", "--grains", "3", "--torque", "--cones", cones, "--format", "json"]
    for option, text in values.items():
        argv.append(f"{option}={text}")
    _check(*_run(capsys, argv), argv)


PACK_FLOATS = ("--width", "--polydispersity", "--mu", "--load")


@settings(max_examples=60, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.function_scoped_fixture])  # fmt: skip
@given(values=st.dictionaries(st.sampled_from(PACK_FLOATS), TEXT, min_size=1, max_size=4))
def test_pack_options(
    capsys: pytest.CaptureFixture[str], tmp_path_factory: pytest.TempPathFactory,
    values: dict[str, str],
) -> None:  # fmt: skip
    out = tmp_path_factory.mktemp("pack") / "p"
    argv = ["pack", "--grains", "3", "--max-steps", "3000", "--out", str(out), "--format", "json"]
    for option, text in values.items():
        argv.append(f"{option}={text}")
    code, stdout, err = _run(capsys, argv)
    if code == 1:  # a pour the cap stops: said in one line, nothing written
        assert err.startswith("mumodel: not settled: "), (argv, err)
        assert err.count("\n") == 1
        assert stdout == ""
        assert not out.exists()
        return
    _check(code, stdout, err, argv)


@pytest.mark.parametrize(
    ("mu", "mu_w", "alpha"),
    [
        (math.tan(math.pi / 4) * (1 - 1e-6), 0.25, math.pi / 4),  # the edge of mu
        (0.5, 3.0 * (1 - 1e-6), math.pi / 4),  # the edge of mu_w: eta (1 - 1e-6), eta = 3
        (0.0, 0.1, 1.745329251994e-7),  # a small angle: vartheta is small and exact
        (0.65, 0.25, math.pi / 4),  # the paper's values
    ],
)
def test_kj_keeps_its_digits_at_the_edges_of_its_range(
    mu: float, mu_w: float, alpha: float
) -> None:
    """k_J against eq. (9) as SymPy derives it (its logarithm form, not the kernels' atanh)
    at 60 digits, on the same doubles: at the edges of the accepted band rounding costs at
    most KJ_ROUNDING of the value (at mu = 1 - 1e-14 it had cost 0.4 %, now refused)."""
    import sympy as sp

    from mumodel.numeric.janssen import KJ_ROUNDING, kj_curve
    from mumodel.symbolic.derivation import result
    from mumodel.symbolic.symbols import alpha_s, mu_s
    from mumodel.symbolic.symbols import mu_w as w

    got = float(kj_curve([mu], [mu_w], alpha).kJ_paper[0, 0])
    exact = result("kJ").subs(
        {mu_s: sp.Float(mu, 60), w: sp.Float(mu_w, 60), alpha_s: sp.Float(alpha, 60)}
    )
    assert abs(got / float(sp.N(exact, 60)) - 1) < KJ_ROUNDING
