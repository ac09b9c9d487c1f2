"""The derivation document: staleness, structure, verification before writing, the CLI."""

from __future__ import annotations

import os
import re
import shutil
from dataclasses import replace
from pathlib import Path

import pytest
import sympy as sp

from mumodel.numeric.cli import main
from mumodel.symbolic import document as docmod
from mumodel.symbolic.derivation import Derivation
from mumodel.symbolic.derivation.checks import Check, VerificationError
from mumodel.symbolic.derivation.sections import SECTIONS
from mumodel.symbolic.derivation.sections import recursion as recursion_section
from mumodel.symbolic.derivation.steps import Definition, Step, expand_definitions
from mumodel.symbolic.derivation.verify import verified_step
from mumodel.symbolic.document import (
    TEX_NAME,
    compile_pdf,
    log_problems,
    render_document,
    write_document,
)
from mumodel.symbolic.model.recursion import vartheta
from mumodel.symbolic.symbols import N, P, i

REPO = Path(__file__).resolve().parents[2]
COMMITTED = REPO / "derivations" / TEX_NAME


@pytest.fixture(scope="module")
def text() -> str:
    """The document as ``mumodel derive`` writes it (audit section included)."""
    return render_document()


@pytest.fixture(scope="module")
def own_text() -> str:
    """The document with the differences section built from the derivation alone."""
    return render_document(use_audit=False)


def require_pdflatex() -> None:
    """Skip without pdflatex, except in CI (CI=true), where TeX must be installed."""
    if shutil.which("pdflatex") is None:
        if os.environ.get("CI") == "true":
            pytest.fail("pdflatex is required in CI (texlive-latex-base, -recommended)")
        pytest.skip("pdflatex not installed")


# -- staleness and determinism --------------------------------------------------------------------
def test_committed_derivation_is_current(text: str) -> None:
    """derivations/ holds exactly what `mumodel derive` writes (regenerate with it if not)."""
    assert COMMITTED.exists(), "run: mumodel derive"
    assert COMMITTED.read_text(encoding="utf-8") == text, "stale: run `mumodel derive`"


def test_rendering_is_deterministic(own_text: str) -> None:
    assert render_document(use_audit=False) == own_text
    assert not re.search(r"\\today|20\d\d-\d\d-\d\d|\d+\.\d+ ?s\b", own_text)


# -- structure ------------------------------------------------------------------------------------
def test_every_step_and_every_line_is_in_the_document(derivation: Derivation, text: str) -> None:
    for step in derivation.steps:
        assert f"\\label{{step:{step.key}}}" in text, step.key
        for j in range(len(step.lines)):
            label = f"eq:{step.key}" if j == 0 else f"eq:{step.key}:{j + 1}"
            assert f"\\label{{{label}}}" in text, label
            # ... and the document says how that line was verified
            assert re.search(r"Verified [^\n]*\\eqref\{" + re.escape(label) + r"\}", text), label


def test_required_sections(text: str) -> None:
    for title in (
        "Symbols",
        "Conventions and assumptions",
        "Geometry and contact forces",
        "Force and moment balance",
        "The closed form",
        "Homogeneous packing",
        "Continuum limit",
        "The Janssen coefficient",
        "Limits",
        "Where the derivation and the printed paper differ",
    ):
        assert re.search(r"\\section\{" + re.escape(title), text), title
    assert text.startswith("\\documentclass[11pt,a4paper]{article}")
    for package in ("amsmath", "amssymb", "geometry", "hyperref"):
        assert re.search(r"\\usepackage(\[[^]]*\])?\{" + package + "}", text), package


def test_every_reference_has_a_label(text: str) -> None:
    labels = set(re.findall(r"\\label\{([^}]+)\}", text))
    refs = set(re.findall(r"\\(?:eq)?ref\{([^}]+)\}", text))
    assert refs - labels == set()


def test_paper_notation_not_sympy_defaults(text: str) -> None:
    assert "\\ln" in text
    assert "\\log" not in text
    assert "\\tan" in text
    assert "\\operatorname{tg}" not in text
    for symbol in ("\\vartheta", "\\theta", "\\eta", "\\zeta", "T_{", "\\mu_{w}"):
        assert symbol in text, symbol
    # SymPy's bracket style around single symbols is gone
    assert "\\sin{\\left(\\alpha" not in text


def test_own_differences_section_cites_the_derivation(own_text: str) -> None:
    section = own_text.split("Where the derivation and the printed paper differ", 1)[1]
    for ref in ("eq:htilde-printed", "eq:saturation-ratio:2", "eq:kJ-depth", "eq:moment"):
        assert f"\\eqref{{{ref}}}" in section, ref
    # the numbers are computed from the results (independent values: the lead's hand values)
    assert "k_J=0.6298" in section
    assert "0.5126" in section
    assert "80.812" in section


def test_audit_section_is_used_when_available(
    monkeypatch: pytest.MonkeyPatch, derivation: Derivation
) -> None:
    from mumodel.symbolic import audit

    monkeypatch.setattr(audit, "run_audit", lambda: ["entry"], raising=False)
    monkeypatch.setattr(
        audit, "render", lambda entries, fmt: f"AUDIT {entries} {fmt}", raising=False
    )
    assert docmod.differences_section(derivation.results) == "AUDIT ['entry'] tex"
    assert "\\begin{itemize}" in docmod.differences_section(derivation.results, use_audit=False)


# -- verification before writing ------------------------------------------------------------------
def _wrong_wall_force() -> Step:
    """The wall force with a wrong sign: verification must stop it."""
    return verified_step(
        "wall-force",
        "Elimination of the wall force",
        "",
        N[i],
        P[i - 1] * vartheta[i - 1] - P[i] * vartheta[i],
        where=recursion_section.build_wall_force().where,
    )


def _WrongWallForce() -> Derivation:
    sections = [
        replace(s, builders=(_wrong_wall_force, *s.builders[1:])) if s.key == "recursion" else s
        for s in SECTIONS
    ]
    return Derivation(sections)


def test_a_wrong_step_raises_naming_the_step() -> None:
    with pytest.raises(VerificationError, match=r"step 'wall-force' \(Elimination of the wall"):
        _WrongWallForce().form()


def test_a_wrong_definition_is_caught() -> None:
    x, y = sp.symbols("x y")
    with pytest.raises(VerificationError, match="step 'k'"):
        verified_step("k", "t", "", x, 2 * y, where=[Definition(x, 3 * y)])
    # and the right one passes, recording that definitions were substituted
    step = verified_step("k", "t", "", x, 2 * y, where=[Definition(x, y + y)])
    assert step.check.method == "identity"
    assert "definitions" in step.check.detail


def test_a_wrong_link_of_a_chain_is_caught_with_its_line() -> None:
    x = sp.Symbol("x")
    with pytest.raises(VerificationError, match="line 3"):
        verified_step("c", "t", "", 2 * x, x + x, extra=((None, 2 * x), (None, 3 * x)))


def test_the_fne_density_pieces_are_checked_against_the_section_length(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """The pieces were only shown to integrate to 1; now each is compared with the section
    length computed anew, so a section one part in 1000 longer is caught."""
    from mumodel.symbolic.derivation.sections import fne

    true_section = fne._section
    monkeypatch.setattr(fne, "_section", lambda *a: true_section(*a) * sp.Rational(1001, 1000))
    with pytest.raises(VerificationError, match="fne-density: piece 1 is off"):
        fne.build_fne()


def test_an_fne_density_piece_that_is_not_linear_is_refused(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """The three points prove a linear piece only: a cubic term that vanishes at them (and
    integrates to 0) had passed as 'piecewise linear'."""
    from mumodel.symbolic.derivation.sections import fne
    from mumodel.symbolic.model.fne import one_grain_density

    def bent(*args: sp.Expr) -> object:
        d = one_grain_density(*args)
        (p1, c1), *rest = d.density.args
        x0, x1 = d.breaks[0], d.breaks[1]
        cubic = (d.P - x0) * (d.P - (x0 + x1) / 2) * (d.P - x1) / 10
        return replace(d, density=sp.Piecewise((p1 + cubic, c1), *rest))

    monkeypatch.setattr(fne, "one_grain_density", bent)
    with pytest.raises(VerificationError, match="piece 1 is not linear in P"):
        fne.build_fne()


def test_a_contacts_printed_force_components_are_checked(monkeypatch: pytest.MonkeyPatch) -> None:
    """The components f_x, f_y had a hand-set label; now they are compared with -n N + t T
    written out, so a force with its tangential part reversed is caught."""
    from mumodel.symbolic.derivation.sections import network
    from mumodel.symbolic.model.disk import contact_force as true_force

    monkeypatch.setattr(network, "contact_force", lambda n, nn, tt: true_force(n, nn, -tt))
    with pytest.raises(VerificationError):
        network.build_network()


def test_expand_definitions_rejects_circular_definitions() -> None:
    x, y = sp.symbols("x y")
    with pytest.raises(ValueError, match="terminate"):
        expand_definitions(x, [Definition(x, y + 1), Definition(y, x + 1)])


def test_cli_stops_on_a_failing_step(
    monkeypatch: pytest.MonkeyPatch, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    monkeypatch.setattr(docmod, "derive", lambda: _WrongWallForce().form())
    status = main(["derive", "--out", str(tmp_path)])
    err = capsys.readouterr().err
    assert status == 1
    assert err.count("\n") == 1
    assert err.startswith("mumodel: error: step 'wall-force'")
    assert not (tmp_path / TEX_NAME).exists()  # nothing written


# -- the command ----------------------------------------------------------------------------------
def test_cli_writes_the_document(
    tmp_path: Path, text: str, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["derive", "--out", str(tmp_path / "out")]) == 0
    assert (tmp_path / "out" / TEX_NAME).read_text(encoding="utf-8") == text
    assert capsys.readouterr().out.startswith("wrote ")
    assert not [p for p in (tmp_path / "out").iterdir() if p.name != TEX_NAME]  # no temp files


def test_cli_cdot_option(tmp_path: Path) -> None:
    assert main(["derive", "--out", str(tmp_path), "--mul", "cdot"]) == 0
    assert "m_{i} \\cdot g" in (tmp_path / TEX_NAME).read_text(encoding="utf-8")


def test_cli_pdf_without_tex_engine(
    monkeypatch: pytest.MonkeyPatch, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    monkeypatch.setattr(shutil, "which", lambda name: None)
    stale = tmp_path / (Path(TEX_NAME).stem + ".pdf")
    stale.write_bytes(b"%PDF- from an earlier .tex")
    assert main(["derive", "--out", str(tmp_path), "--pdf"]) == 1
    captured = capsys.readouterr()
    assert captured.out == ""  # the message is an error: standard error only
    assert "apt-get install texlive-latex-base texlive-latex-recommended" in captured.err
    assert captured.err.startswith("mumodel: error:")
    assert captured.err.count("\n") == 1
    assert (tmp_path / TEX_NAME).exists()  # the .tex is still written
    assert not stale.exists()  # no PDF that does not belong to the new .tex


def test_cli_out_must_be_a_folder(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    target = tmp_path / "file"
    target.write_text("x")
    assert main(["derive", "--out", str(target)]) == 2
    err = capsys.readouterr().err
    assert err == f"mumodel: error: --out {target} exists and is not a directory\n"
    assert err.count("\n") == 1


def test_log_problems_finds_errors_and_references() -> None:
    log = "! Undefined control sequence.\nLaTeX Warning: Reference `eq:x' on page 3 undefined"
    assert log_problems(log) == ["error: Undefined control sequence.", "undefined reference: eq:x"]


# -- notebooks ------------------------------------------------------------------------------------
def test_repr_latex(derivation: Derivation) -> None:
    step = derivation.step("balance-horizontal")
    text = step._repr_latex_()
    assert text.startswith("$\\displaystyle \\begin{aligned}")
    assert text.endswith("$")
    assert "\\text{where }" in text
    assert "\\vartheta_{i,i + 1}" in text
    simple = Step("s", "t", "", sp.Symbol("x"), sp.Integer(2), Check("identity", ""))
    assert simple._repr_latex_() == "$\\displaystyle x = 2$"
    whole = derivation._repr_latex_()
    assert whole.count("$\\displaystyle") == len(derivation.steps)
    assert Derivation()._repr_latex_() == "$\\text{Derivation (not formed)}$"
    assert derivation.latex("kJ_depth").startswith("\\frac{")


# -- TeX ------------------------------------------------------------------------------------------
def _compile(tmp_path: Path, content: str) -> list[str]:
    tex = tmp_path / TEX_NAME
    tex.write_text(content, encoding="utf-8")
    result = compile_pdf(tex)
    assert result.pdf is not None, result.problems
    assert result.pdf.exists()
    return list(result.problems)


@pytest.mark.tex
def test_pdflatex_own_document(tmp_path: Path, own_text: str) -> None:
    """Compiles twice with no error, no undefined reference, no line more than 10pt too wide."""
    require_pdflatex()
    assert _compile(tmp_path, own_text) == []


@pytest.mark.tex
def test_pdflatex_full_document(tmp_path: Path, text: str) -> None:
    """The document `mumodel derive` writes, audit section included, compiles cleanly."""
    require_pdflatex()
    assert _compile(tmp_path, text) == []


@pytest.mark.tex
def test_write_document_pdf(tmp_path: Path) -> None:
    require_pdflatex()
    out = write_document(tmp_path, pdf=True, use_audit=False)
    assert out.pdf is not None
    assert out.pdf.read_bytes().startswith(b"%PDF")
    assert out.tex.exists()
    assert "wrote" in out.message


def test_a_pdflatex_that_runs_too_long_gives_no_pdf_and_says_why(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """subprocess.run's TimeoutExpired went up as a traceback; the run is stopped, there is
    no PDF, and the problem names the time."""
    import mumodel.symbolic.document as document

    slow = tmp_path / "bin" / "slowtex"
    slow.parent.mkdir()
    slow.write_text("#!/bin/sh\nsleep 30\n", encoding="utf-8")
    slow.chmod(0o755)
    monkeypatch.setenv("PATH", f"{slow.parent}:{os.environ['PATH']}")
    monkeypatch.setattr(document, "PDFLATEX_SECONDS", 0.5)
    tex = tmp_path / "doc.tex"
    tex.write_text("\\documentclass{article}\\begin{document}x\\end{document}\n", encoding="utf-8")
    result = document.compile_pdf(tex, engine="slowtex")
    assert result.pdf is None
    assert result.problems == ("pdflatex ran longer than 0.5 s and was stopped",)
    assert not (tmp_path / "doc.pdf").exists()
