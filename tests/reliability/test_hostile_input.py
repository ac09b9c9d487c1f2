"""Hostile but fair input: ranges named before any work, nothing non-finite printed, one rule
for numbers, exit statuses."""

from __future__ import annotations

import json
import math
import os
import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

from mumodel.numeric.cli import EXIT_INTERNAL, EXIT_IO, main
from mumodel.numeric.cli.common import emit_columns
from mumodel.numeric.errors import InternalError

CLI = [sys.executable, "-m", "mumodel.numeric.cli"]


def run(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str, str]:
    try:
        code = main(list(argv))
    except SystemExit as exc:  # argparse errors
        code = int(exc.code or 0)
    out, err = capsys.readouterr()
    return code, out, err


def one_error_line(err: str) -> str:
    lines = err.strip().splitlines()
    assert len(lines) == 1, lines
    assert lines[0].startswith("mumodel: error:"), lines[0]
    assert "Traceback" not in err
    return lines[0]


def finite_text(text: str) -> bool:
    words = {w.strip(",[]{}:\"'").lower() for w in text.split()}
    return not words & {"inf", "-inf", "nan", "infinity", "-infinity"}


def test_figures_are_written_as_svg(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    code, _, err = run(capsys, "figures", "--out", str(tmp_path), "--only", "4", "--format", "svg")
    assert code == 0, err
    root = ET.parse(tmp_path / "fig4.svg").getroot()
    assert root.tag.endswith("svg")
    assert "<dc:date>" not in (tmp_path / "fig4.svg").read_text()  # reproducible: no date


@pytest.mark.parametrize("fmt", ["json", "table", "csv"])
def test_kj_refuses_a_subnormal_wall_friction_and_stays_finite_above(
    capsys: pytest.CaptureFixture[str], fmt: str
) -> None:
    code, out, err = run(capsys, "kj", "--mu", "0.5", "--mu-w", "1e-310", "--format", fmt)
    assert code == 2
    assert out == ""
    # lambda_depth/d <= eta/(2 zeta mu_w) (atanh x >= x): eta = 3, zeta = 1 + sqrt 2 at 45 deg
    assert "--mu-w must be >= " in one_error_line(err)
    code, out, _ = run(capsys, "kj", "--mu", "0.5", "--mu-w", "1e-200", "--format", "json")
    assert code == 0
    row = json.loads(out)["rows"][0]
    assert all(math.isfinite(v) for v in row.values())


@pytest.mark.parametrize("method", ["iterative", "closed", "linear", "mpmath"])
@pytest.mark.parametrize("fmt", ["table", "csv", "json"])
def test_a_huge_overweight_is_refused_naming_its_bound(
    capsys: pytest.CaptureFixture[str], method: str, fmt: str
) -> None:
    base = ["solve", "--grains", "5", "--method", method, "--format", fmt]
    code, out, err = run(capsys, *base, "--overweight", "1.79e308")
    assert (code, out) == (2, "")
    assert "--overweight must lie in [0, 1e+300]" in one_error_line(err)
    # within the static cap but beyond what the chain keeps below 1e300 g: the bound is named
    code, out, err = run(capsys, *base, "--overweight", "9e299")
    assert (code, out) == (2, "")
    assert "--overweight must lie in [0, " in one_error_line(err)
    assert "for these parameters" in err


def test_a_huge_mass_is_refused_before_work(capsys: pytest.CaptureFixture[str]) -> None:
    code, _, err = run(capsys, "solve", "--mass", "1e308")
    assert code == 2
    assert "--mass must lie in [1e-300, 1e+300]" in one_error_line(err)
    code, _, err = run(capsys, "solve", "--mass", "1e299")
    assert code == 2
    line = one_error_line(err)
    assert "--mass must lie in (0, " in line
    assert "inadmissible" not in line


def test_size_caps_are_checked_up_front(capsys: pytest.CaptureFixture[str]) -> None:
    code, _, err = run(capsys, "solve", "--grains", "10000000", "--format", "csv")
    assert code == 2
    assert "<= 2000000" in one_error_line(err)
    code, _, err = run(capsys, "kj", "--mu", "0.5", "--mu-w", "0.1:0.2:10000000")
    assert code == 2
    assert "<= 1000000" in one_error_line(err)
    code, _, err = run(capsys, "kj", "--mu", "0.5,0.6,0.7", "--mu-w", "0.1:0.2:1000000")
    assert code == 2
    assert "at most 2000000" in one_error_line(err)


def test_the_paper_size_cap_and_linear_reading(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    from mumodel.numeric.limits import PAPER_MAX_BYTES
    from mumodel.symbolic.parsing import source

    assert source.PAPER_MAX_BYTES is PAPER_MAX_BYTES  # one cap, read by the CLI and the reader
    big = tmp_path / "big.tex"
    with big.open("wb") as fh:
        fh.truncate(20 * 2**30)  # a 20 GB sparse file: never read
    code, _, err = run(capsys, "verify", "--paper", str(big))
    assert code == 2
    assert f"--paper must be at most {PAPER_MAX_BYTES} bytes" in one_error_line(err)
    # a file at the cap with as many labels as fit, and one with unclosed environments:
    # both are read in one pass (the non-greedy regular expressions rescanned the rest)
    unit = "\\begin{equation}x = 1\\label{e%d}\\end{equation}\n"
    labels = tmp_path / "labels.tex"
    text: list[str] = []
    n = size = 0
    while size < PAPER_MAX_BYTES - 100:
        text.append(unit % n)
        size += len(text[-1])
        n += 1
    labels.write_text("".join(text))
    assert len(source.read_paper(labels).equations) == n > 15_000
    unclosed = tmp_path / "unclosed.tex"
    unclosed.write_text("\\begin{equation}\\[" * (PAPER_MAX_BYTES // 20))
    assert source.read_paper(unclosed).equations == {}
    code, _, err = run(capsys, "verify", "--paper", str(labels))
    assert code == 2
    assert "holds none of the mu-model paper's labelled equations" in one_error_line(err)


def test_a_closed_stdout_is_the_io_status() -> None:
    proc = subprocess.run(
        [*CLI, "solve"],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        text=True,
        check=False,
        preexec_fn=lambda: os.close(1),
    )
    assert proc.returncode == EXIT_IO
    assert proc.stderr == "mumodel: error: cannot write output: standard output is closed\n"


def test_stdout_closed_by_the_reader_is_the_io_status() -> None:
    proc = subprocess.Popen(
        [*CLI, "solve", "--grains", "200000", "--format", "csv"],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    assert proc.stdout is not None
    assert proc.stdout.readline().startswith("i,mu")
    proc.stdout.close()
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == EXIT_IO
    assert err == "mumodel: error: cannot write output: standard output was closed\n"


def test_check_formula_write_error_is_the_io_status() -> None:
    if not Path("/dev/full").exists():
        pytest.skip("/dev/full is not available")
    with open("/dev/full", "w") as full:
        proc = subprocess.run(
            [*CLI, "check-formula", "\\eta", "--against", "eta"],
            stdout=full,
            stderr=subprocess.PIPE,
            text=True,
            check=False,
        )
    assert proc.returncode == EXIT_IO  # not 1, which means "different"
    assert one_error_line(proc.stderr) == (
        "mumodel: error: cannot write output: No space left on device"
    )


def test_nested_products_keep_every_limit(capsys: pytest.CaptureFixture[str]) -> None:
    from mumodel.symbolic.formula import _table
    from mumodel.symbolic.parsing.safeparse import parse_relation

    expr = parse_relation(r"\prod_{k=1}^{3}\prod_{n=1}^{3} (k+n)", _table("P")).rhs
    # by hand: (2*3*4)(3*4*5)(4*5*6) = 24 * 60 * 120
    assert expr.doit() == 172800
    expr = parse_relation(r"\sum_{k=1}^{2}\sum_{n=1}^{3} k n", _table("P")).rhs
    assert expr.doit() == (1 + 2) * (1 + 2 + 3)
    code, out, err = run(
        capsys, "check-formula", r"\prod_{k=1}^{3}\prod_{n=1}^{3} (k+n)", "--against", "P"
    )
    assert code == 1, err  # a verdict: different
    assert out.startswith("different:")
    assert "the formula gives 172800" in out


def test_wall_force_at_mu_equal_tan_alpha_is_exactly_zero(
    capsys: pytest.CaptureFixture[str],
) -> None:
    for method in ("iterative", "linear"):
        code, out, _ = run(
            capsys, "solve", "--mu", "1", "--grains", "3", "--method", method, "--format", "json"
        )
        assert code == 0
        data = json.loads(out)
        # at mu = tan(alpha) vartheta = 0, so N_i = vartheta P + vartheta P = 0 exactly
        assert data["N"] == [0.0, 0.0, 0.0]
        # and theta P_i = (i+1) m with theta = 1/cos(alpha): P_i = (i+1) m cos(alpha)
        assert data["P"] == pytest.approx([10 * k * math.sqrt(0.5) for k in (1, 2, 3)], 1e-14)
    code, out, _ = run(capsys, "solve", "--mu", "1", "--grains", "3")
    assert "-8.8" not in out
    header, *rows = out.splitlines()[1:]
    n_col = header.split().index("N")
    assert [line.split()[n_col] for line in rows] == ["0", "0", "0"]


def test_profile_error_names_mu_b_and_the_contact(capsys: pytest.CaptureFixture[str]) -> None:
    code, _, err = run(capsys, "solve", "--mu-b=-1")
    assert code == 2
    line = one_error_line(err)
    assert "--mu-b = -1" in line
    assert "contact (0,1)" in line
    assert "--mu-b must be >= -0.65" in line  # mu + b >= 0 at contact 0: b >= -0.65


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["solve", "--overweight", "-inf"], "--overweight must lie in [0, 1e+300] g (got -inf)"),
        (["solve", "--overweight", "-1e-5"], "--overweight must lie in [0, 1e+300] g (got -1e-5)"),
        (["solve", "--mu-b", "-1e400"], "--mu-b must lie in [-1e+06, 1e+06] (got -1e400)"),
        (["ensemble", "--mu-range", "-0.1", "0.5"], "-0.1"),
        (["kj", "--mu", "-.5", "--mu-w", "0.1"], "mu must lie in [0, tan(alpha))"),
    ],
)
def test_negative_numbers_are_numbers(
    capsys: pytest.CaptureFixture[str], argv: list[str], message: str
) -> None:
    code, _, err = run(capsys, *argv)
    assert code == 2
    line = one_error_line(err)
    assert "expected one argument" not in line
    assert "expected 2 arguments" not in line
    assert message in line


@pytest.mark.parametrize(
    "text", ["\uff15", "\u0665", "\u22120.1", "1_000", "0x10", "\u00bd", "１e3"]
)
def test_one_rule_for_numbers(capsys: pytest.CaptureFixture[str], text: str) -> None:
    for option in ("--grains", "--mass"):
        code, _, err = run(capsys, "solve", option, text)
        assert code == 2
        line = one_error_line(err)
        assert option in line
        if not text.isascii():
            assert "ASCII digits with '-' (hyphen-minus)" in line


def test_json_writer_refuses_non_finite_numbers(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(InternalError, match=r"the JSON field P\[1\] is not finite"):
        emit_columns("json", [], [], {"P": [1.0, math.inf]})
    with pytest.raises(InternalError, match="the column N at row"):
        emit_columns("table", ["N"], [[math.nan]], {})
    assert capsys.readouterr().out == ""  # checked before the first byte


def test_internal_error_status(
    capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    import numpy as np

    from mumodel.numeric import result

    monkeypatch.setattr(result.ForceProfile, "vertical", property(lambda self: self.P * np.inf))
    code, out, err = run(capsys, "solve", "--grains", "2", "--format", "csv")
    assert code == EXIT_INTERNAL
    assert out == ""
    assert err.startswith("mumodel: internal error: the column vertical")
    assert err.count("\n") == 1


def test_memory_exhausted_by_an_input_is_one_line_and_the_internal_status(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    """A packing too large for the memory the process may use (the csv reader's MemoryError
    on a 3 million row grains.csv under a 1.5 GB address space) ended in a traceback."""
    from mumodel.numeric.network import plain

    def exhausted(*a: object, **k: object) -> None:
        raise MemoryError

    (tmp_path / "grains.csv").write_text("id,x,y,r\n0,0,1,1\n", encoding="utf-8")
    (tmp_path / "boundaries.csv").write_text("id,x,y,nx,ny,mu\n-1,0,0,0,1,0.5\n", "utf-8")
    monkeypatch.setattr(plain, "read_rows", exhausted)
    code, out, err = run(capsys, "network", "info", str(tmp_path))
    assert (code, out) == (EXIT_INTERNAL, "")
    assert err == (
        "mumodel: error: out of memory: the input is too large for the memory this process "
        "may use\n"
    )


def test_help_states_the_caps(capsys: pytest.CaptureFixture[str]) -> None:
    for argv, needle in (
        (["solve", "--help"], "1 to 2000000"),
        (["kj", "--help"], "At most 2000000"),
        (["verify", "--help"], "at most 1048576 bytes"),
        (["solve", "--help"], "every force must stay below 1e+300 g"),
    ):
        code, out, _ = run(capsys, *argv)
        assert code == 0
        assert needle in " ".join(out.split())


def test_every_subcommand_module_is_imported_loudly() -> None:
    import mumodel.numeric.cli as cli

    names = {m.__name__.rsplit(".", 1)[1] for m in cli.COMMANDS}
    folder = Path(cli.__file__).parent
    modules = {p.stem for p in folder.glob("*.py")} - {"__init__", "__main__", "common"}
    assert names == modules
    assert "importlib" not in Path(cli.__file__).read_text()
    text = (folder / "reproduce.py").read_text()
    assert "importlib" not in text
    assert "MissingPartError" not in text
    assert "issue " not in text


def test_formats_are_listed_once() -> None:
    from mumodel.numeric import formats
    from mumodel.numeric.cli import common, verify
    from mumodel.numeric.figures import FORMATS as FIG
    from mumodel.symbolic.audit import FORMATS as AUD

    assert set(formats.AUDIT_FILES) == set(formats.AUDIT_FORMATS)
    assert common.FORMATS is formats.TABLE_FORMATS
    assert FIG is formats.FIGURE_FORMATS
    assert AUD is formats.AUDIT_FORMATS
    assert verify.AUDIT_FORMATS is formats.AUDIT_FORMATS  # type: ignore[attr-defined]
    root = Path(formats.__file__).resolve().parents[1]
    for path in [*root.joinpath("numeric").rglob("*.py"), *root.joinpath("symbolic").rglob("*.py")]:
        if path.name == "formats.py":
            continue
        text = path.read_text()
        assert '("png", "pdf", "svg")' not in text, path
        assert '("table", "json", "tex", "markdown")' not in text, path
        assert '("table", "csv", "json")' not in text, path


def test_one_atomic_writer() -> None:
    root = Path(__file__).resolve().parents[2]
    doc = (root / "symbolic" / "document.py").read_text()
    assert "os.replace" not in doc
    assert "mkstemp(dir=" not in doc
    assert "from mumodel.numeric.io import" in doc


@pytest.mark.parametrize(
    "argv",
    [
        ("derive",),
        ("figures", "--only", "4", "--format", "png"),
        ("figures", "--only", "4,5", "--format", "png", "--workers", "2"),
        ("pack", "--grains", "3"),
        ("reproduce", "--skip", "derivation,audit", "--figures", "4", "--format", "png"),
    ],
    ids=lambda argv: argv[0],
)
def test_an_out_folder_that_takes_no_file_is_an_output_error_before_any_work(
    argv: tuple[str, ...],
    tmp_path: Path,
    capsys: pytest.CaptureFixture[str],
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """A folder in which no file can be created is an output error (status 74, README "Exit
    statuses"), found before the work: /proc takes no new folder, even from root."""
    from mumodel.numeric import figures
    from mumodel.numeric.network import pour
    from mumodel.symbolic import document

    def never(*a: object, **k: object) -> str:
        raise AssertionError("the work ran before the target was checked")

    for module, name in ((document, "render_document"), (figures, "figure_data"), (pour, "pour")):
        monkeypatch.setattr(module, name, never)
    target = "/proc/mumodel-no-folder-here/out"
    code, out, err = run(capsys, *argv, "--out", target)
    assert (code, out) == (EXIT_IO, "")
    assert one_error_line(err).startswith(f"mumodel: error: --out {target} cannot be written")


def test_derive_refuses_a_folder_where_its_file_goes_before_any_work(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    import mumodel.symbolic.audit as audit
    from mumodel.symbolic import document

    def never(*a: object, **k: object) -> str:
        raise AssertionError("the audit or the derivation ran before the target was checked")

    monkeypatch.setattr(document, "render_document", never)
    monkeypatch.setattr(audit, "run_audit", never)
    (tmp_path / document.TEX_NAME).mkdir()  # it failed with 74 after the whole derivation
    code, out, err = run(capsys, "derive", "--out", str(tmp_path))
    assert (code, out) == (2, "")
    assert one_error_line(err) == (
        f"mumodel: error: --out: {tmp_path / document.TEX_NAME} is a folder, where derive "
        "writes a file"
    )


def test_readme_documents_the_exit_statuses_and_caps() -> None:
    from mumodel.numeric import limits
    from mumodel.numeric.cli import EXIT_USAGE

    readme = (Path(__file__).resolve().parents[2] / "README.md").read_text(encoding="utf-8")
    for status in (0, 1, EXIT_USAGE, EXIT_INTERNAL, EXIT_IO):
        assert f"\n| {status} | " in readme
    assert "| 128 + n | stopped by signal n" in readme
    assert f"1 to {limits.SOLVE_GRAINS_MAX:,}".replace(",", " ") in readme
    assert f"{limits.KJ_POINTS_MAX:,}".replace(",", " ") + " pairs" in readme
    assert "`.mumodel-output`, which lists every file" in readme


def test_an_integer_too_large_for_a_float_is_out_of_range_not_an_overflow() -> None:
    """``float(10**400)`` raises OverflowError; a range check says the value is outside."""
    import math

    from mumodel.numeric.errors import ParameterError
    from mumodel.numeric.limits import Interval
    from mumodel.numeric.sampling.run import RunSpec

    assert 10**400 not in Interval(0.0, 5.0)
    assert -(10**400) not in Interval(0.0, math.inf)
    assert 10**400 in Interval(0.0, math.inf)
    with pytest.raises(ParameterError, match="chains must be an integer from 2 to 64"):
        RunSpec(chains=10**400)


@pytest.mark.parametrize("alpha", ["5e-322", "1e-310"])
def test_kj_at_an_angle_whose_tangent_is_subnormal_is_one_error_without_warnings(
    capsys: pytest.CaptureFixture[str], alpha: str
) -> None:
    """eta = 1/tan(alpha) overflows there: numpy's RuntimeWarning printed a line before the
    error (the suite turns warnings into errors, so the check runs with them on); such angles
    now lie below the range of --alpha."""
    code, out, err = run(capsys, "kj", "--mu", "0", "--mu-w", "0.5", "--alpha", alpha)
    assert (code, out) == (2, "")
    assert f"--alpha must lie in [1e-300, 90) degrees (got {alpha})" in one_error_line(err)


def test_a_name_standard_output_cannot_encode_is_one_line_and_74(tmp_path: Path) -> None:
    """The folder name holds the byte 0xff (not UTF-8): printing it to a strict UTF-8 standard
    output raised UnicodeEncodeError, a traceback after the files were written."""
    out = os.fsdecode(b"bad\xff")
    env = {**os.environ, "PYTHONIOENCODING": "utf-8"}
    run = subprocess.run(
        [sys.executable, "-m", "mumodel.numeric.cli", "figures", "--only", "4", "--format",
         "png", "--out", out],
        cwd=tmp_path, env=env, capture_output=True, text=True, errors="replace", timeout=120,
    )  # fmt: skip
    assert run.returncode == 74
    assert "Traceback" not in run.stderr
    assert run.stderr.count("\n") == 1
    assert run.stderr.startswith("mumodel: error: cannot write output: standard output (utf-8)")
