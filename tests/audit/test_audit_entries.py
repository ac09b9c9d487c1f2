"""The audit of the paper: statuses on the unchanged paper, numbers from independent
hand computations, and altered copies of the paper that must flip statuses."""

from __future__ import annotations

import io
import json
import math
import re
import shutil
import subprocess
import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest

from mumodel.numeric.cli import main
from mumodel.symbolic.audit import STATUSES, AuditEntry, render, run_audit
from mumodel.symbolic.audit.context import AuditContext
from mumodel.symbolic.audit.entry import MissingError
from mumodel.symbolic.audit.janssen import eq_lambda
from mumodel.symbolic.audit.stated_numbers import (
    fig6_fig7_overweights,
    num_ensemble,
    num_overweight,
)
from mumodel.symbolic.parsing.source import default_paper_path, read_paper

# The statuses established for the unchanged paper (see the README):
EXPECTED = {
    "eq:janss": "ambiguous",  # R called the width; Janssen's R is the radius
    "eq:eq1": "agrees",
    "eq:eq2.vartheta": "agrees",
    "eq:eq2.theta": "agrees",
    "eq:eq2.1": "agrees",
    "eq:eq2.2": "agrees",
    "eq:eq3": "agrees",
    "eq:eq3.T": "agrees",
    "eq:eq3.eta": "agrees",
    "eq:ph": "differs",  # exponent with the printed effective height
    # rho g lambda = P_sat (1 - x + ...): 76.67 g against the 80.8 g the paper uses itself
    "eq:ph.saturation": "differs",
    "eq:lambda.eta": "agrees",
    "eq:lambda.vartheta": "agrees",
    "eq:lambda.zeta": "agrees",
    "eq:lambda": "agrees",
    "eq:lambda.htilde": "differs",  # printed htilde = h vartheta (mu_w + eta) is inverted
    "eq:ph1": "agrees",
    "eq:myjanss": "agrees",
    "eq:kj": "agrees",
    "eq:kj.length": "differs",  # length in htilde compared with a length in depth
    "eq:mui": "agrees",
    "eq:mui1": "agrees",
    "eq:mu0": "ambiguous",  # an ansatz
    "num:fig2-ensemble": "agrees",
    "num:overweight-80.8": "agrees",
    "num:fig4-parameters": "agrees",
    "num:fig6-80.32": "differs",
    "num:fig7-80.83": "ambiguous",  # not the saturation at its precision, but Sec. 2.2's 80.8
    "num:fig5-mu-range": "agrees",
    "claim:pascal": "agrees",
    "claim:tan-alpha-mu": "agrees",
    "claim:flat-overweight": "agrees",
    "claim:fig4-maximum": "differs",
    "claim:fig6-family": "differs",
    "claim:no-universal-curve": "agrees",
    "claim:no-overweight-same": "ambiguous",
    "claim:moment": "differs",
}


@pytest.fixture(scope="module")
def entries(audit_serial: tuple[AuditEntry, ...]) -> dict[str, AuditEntry]:
    out = list(audit_serial)
    ids = [e.id for e in out]
    assert len(ids) == len(set(ids)), "audit ids must be unique"
    return {e.id: e for e in out}


def test_statuses_of_the_unchanged_paper(entries: dict[str, AuditEntry]) -> None:
    assert {k: e.status for k, e in entries.items()} == EXPECTED


def test_every_entry_has_evidence(entries: dict[str, AuditEntry]) -> None:
    for e in entries.values():
        assert e.status in STATUSES
        assert e.source, e.id
        assert e.printed, e.id
        assert e.derived, e.id
        assert len(e.detail) > 30, e.id
        assert e.printed != "(not read)", e.id


def test_the_figures_show_the_audits_verdicts(entries: dict[str, AuditEntry]) -> None:
    """One judgement (:mod:`mumodel.numeric.verdicts`), fed with the facts of
    ``numeric/paper.py`` (the figures) or with the values the audit reads from the paper's
    source, gives the same verdicts: the facts module and the source agree."""
    from mumodel.numeric.verdicts import findings

    shown = findings()
    assert len(shown) >= 8
    for v in shown:
        e = entries[v.id]
        assert e.status == v.status, v.id
        if v.id == "claim:moment":  # the audit adds the balance in LaTeX and the column bound
            assert e.detail.startswith(v.detail)
        else:
            assert e.derived == v.derived, v.id


# -- numbers, each against an independent computation in this file ------------------------------


def test_equations_are_cited_by_their_printed_numbers(entries: dict[str, AuditEntry]) -> None:
    """The id keeps the LaTeX label; the source cites the number printed in the paper."""
    from mumodel.numeric.paper import EQUATION_NUMBERS

    checked = 0
    for entry_id, e in entries.items():
        if not entry_id.startswith("eq:"):
            continue
        label = entry_id[3:].split(".")[0]
        assert label in EQUATION_NUMBERS, entry_id
        assert f"({EQUATION_NUMBERS[label]})" in e.source, (entry_id, e.source)
        assert f"({label})" not in e.source.replace(f"({EQUATION_NUMBERS[label]})", ""), e.source
        checked += 1
    assert checked >= 10


def _fig4_consts() -> tuple[float, float, float]:
    a = math.pi / 4  # caption of Fig. 4: alpha = pi/4
    return a, math.sin(a) - 0.65 * math.cos(a), (1 + 0.65 * math.tan(a)) / (math.tan(a) - 0.65)


def _hand_recursion(mu: list[float], sigma: float, P0: float, top_mu: float) -> list[float]:
    """P_i = (m + P_{i-1}(theta_{i-1} - sigma vartheta_{i-1}))/(theta_i + sigma vartheta_i)."""
    a = math.pi / 4
    s, co = math.sin(a), math.cos(a)
    prev_mu, prev, out = top_mu, P0, []
    for u in mu:
        th_p, vt_p = co + prev_mu * s, s - prev_mu * co
        th, vt = co + u * s, s - u * co
        prev = (10.0 + prev * (th_p - sigma * vt_p)) / (th + sigma * vt)
        out.append(prev)
        prev_mu = u
    return out


def test_saturation_numbers(entries: dict[str, AuditEntry]) -> None:
    _, vt, _ = _fig4_consts()
    sat = 10 / (2 * 0.25 * vt)  # m g/(2 sigma vartheta), Sec. 2.2 parameters
    assert f"{sat:.3f}" in entries["num:overweight-80.8"].derived
    assert "80.812" in entries["num:fig7-80.83"].derived
    t = (_fig4_consts()[2] - 0.25) / (_fig4_consts()[2] + 0.25)
    p50 = sat * (1 - t**50)  # homogeneous, no overweight, 50 grains
    assert f"{p50:.3f}" in entries["num:fig6-80.32"].detail
    p48 = sat * (1 - t**48)
    assert abs(p48 - 80.32) < 0.005
    assert "48 grains" in entries["num:fig6-80.32"].detail


def test_kj_numbers(entries: dict[str, AuditEntry]) -> None:
    a, vt, et = _fig4_consts()
    zeta = (1 + math.sin(a)) / math.cos(a)
    x = et / 0.25
    k_paper = vt * zeta / 2 * (x + 1) * math.log((x + 1) / (x - 1))  # eq. (kj)
    k_depth = zeta * math.log((et + 0.25) / (et - 0.25)) / (2 * 0.25)
    d = entries["eq:kj.length"].detail
    assert f"{k_paper:.4f}" in d
    assert f"{k_depth:.4f}" in d


def test_fig4_top_curve_numbers_against_a_hand_recursion(entries: dict[str, AuditEntry]) -> None:
    prof = [0.65 - 0.1 * math.exp(-0.5 * j) for j in range(50)]
    P = _hand_recursion(prof, 0.25, 80.8, 0.65)
    j_min = min(range(50), key=lambda j: P[j])
    interior = [j for j in range(1, 49) if P[j - 1] < P[j] >= P[j + 1]]
    assert interior == []  # no interior maximum with the printed sign
    d = entries["claim:fig4-maximum"].detail
    assert f"{P[0]:.2f}" in d
    assert f"{P[j_min]:.2f}" in d
    assert f"contact {j_min}" in d
    mirrored = _hand_recursion(
        [0.65 + 0.1 * math.exp(-0.5 * j) for j in range(50)], 0.25, 80.8, 0.65
    )
    j_max = max(range(50), key=lambda j: mirrored[j])
    assert 0 < j_max < 49
    assert f"{mirrored[j_max]:.2f}" in d


def test_moment_residual_against_a_hand_computation(entries: dict[str, AuditEntry]) -> None:
    prof = [0.65 - 0.1 * math.exp(-0.5 * j) for j in range(50)]
    P = _hand_recursion(prof, 0.25, 80.8, 0.65)
    a = math.pi / 4
    vt_top = math.sin(a) - 0.65 * math.cos(a)
    vt0 = math.sin(a) - prof[0] * math.cos(a)
    N0 = 80.8 * vt_top + P[0] * vt0
    r0 = prof[0] * P[0] - 0.65 * 80.8 - 0.25 * N0
    assert f"{r0:.4g}" in entries["claim:moment"].detail


def test_no_overweight_comparison_numbers(entries: dict[str, AuditEntry]) -> None:
    prof = [0.65 - 0.1 * math.exp(-0.5 * j) for j in range(50)]
    a0 = _hand_recursion([0.65] * 50, 0.25, 0.0, 0.65)
    a1 = _hand_recursion(prof, 0.25, 0.0, 0.65)
    rel = max(abs(x - y) / x for x, y in zip(a0, a1, strict=True))
    assert f"{100 * rel:.1f} %" in entries["claim:no-overweight-same"].derived


# -- altered copies of the paper --------------------------------------------------------------

EDITS_A = [
    # eq. (kj): the factor 1/2 becomes 1/4
    (r"{\frac{{\vartheta \cdot \zeta}}{{2}}}", r"{\frac{{\vartheta \cdot \zeta}}{{4}}}"),
    # Sec. 2.2: the overweight
    (r"$P_{0}=80.8 g$", r"$P_{0}=90.8 g$"),
    # Fig. 6: the saturation quoted as the true one
    (r"equals $80.32$ g", r"equals $80.81$ g"),
    # eq. (2): a sign in the horizontal balance
    (r"N_{i} - P_{i - 1,i} \vartheta_{i-1,i}", r"N_{i} + P_{i - 1,i} \vartheta_{i-1,i}"),
    # T: a sign in the factor
    (r"{{\frac{{\eta_{n - 1,n} - \sigma _{n}}}", r"{{\frac{{\eta_{n - 1,n} + \sigma _{n}}}"),
    # Fig. 4: the mirrored sign of the profile
    (r"0.65-0.1 e^{-\,0.5\, i}", r"0.65+0.1 e^{-\,0.5\, i}"),
    # eq. (ph1)
    (r"P(h) = \rho gh \cdot \cos \alpha", r"P(h) = \rho gh / \cos \alpha"),
]

EDITS_B = [
    # the effective height corrected
    (
        r"$\tilde {h} = h \cdot" + "\n" + r"\vartheta \cdot (\mu _{w} + \eta )$",
        r"$\tilde {h} = h / (\vartheta \cdot (\mu _{w} + \eta ))$",
    ),
    # eq. (1) altered
    (r"F_{\tau}  = \mu \cdot F_{n}", r"F_{\tau}  = \mu^{2} \cdot F_{n}"),
    # eq. (myjanss) made unreadable
    (r"\f{d}{2 \mu k_J}", r"\f{d}{2 \mu k_J \foo}"),
    # eq. (mu0) removed
    (r"\label{mu0}", ""),
]


def _altered(tmp_path: Path, edits: list[tuple[str, str]]) -> Path:
    text = default_paper_path().read_text(encoding="utf-8")
    for old, new in edits:
        assert text.count(old) == 1, f"edit target not unique in the paper: {old!r}"
        text = text.replace(old, new)
    out = tmp_path / "altered.tex"
    out.write_text(text, encoding="utf-8")
    return out


def test_altered_paper_a_flips_statuses(tmp_path: Path) -> None:
    got = {e.id: e for e in run_audit(_altered(tmp_path, EDITS_A))}
    assert list(got) == list(EXPECTED)
    flips = {
        "eq:kj": "differs",
        "num:overweight-80.8": "differs",
        "num:fig4-parameters": "differs",
        "num:fig6-80.32": "agrees",
        "eq:eq2.1": "differs",
        "eq:eq3.T": "differs",
        "eq:eq3": "differs",
        "claim:fig4-maximum": "agrees",
        "num:fig5-mu-range": "differs",
        "eq:ph1": "differs",
    }
    for key, status in flips.items():
        assert got[key].status == status, (key, got[key].detail)
    # equations are cited by their printed numbers, never by their labels
    assert "does not follow from eq. (6) and eq. (8)" in got["eq:kj"].detail
    # untouched entries keep their status
    for key in ("eq:eq2.2", "eq:lambda", "eq:lambda.htilde", "claim:moment", "claim:pascal"):
        assert got[key].status == EXPECTED[key], key


def test_altered_paper_b_flips_statuses(tmp_path: Path) -> None:
    got = {e.id: e for e in run_audit(_altered(tmp_path, EDITS_B))}
    assert got["eq:lambda.htilde"].status == "agrees"
    assert got["eq:ph"].status == "agrees"
    assert got["eq:eq1"].status == "differs"
    assert got["eq:myjanss"].status == "ambiguous"
    assert "could not be read" in got["eq:myjanss"].detail
    assert got["eq:kj"].status == "ambiguous"
    assert got["eq:mu0"].status == "ambiguous"
    assert "not found" in got["eq:mu0"].detail
    assert got["eq:kj.length"].status == "differs"  # does not need eq. (myjanss)
    assert [e for e in got if e not in EXPECTED] == []  # ids are stable


@pytest.mark.parametrize(
    ("edit", "reason"),
    [
        (
            ("contains 50 grains", "contains 0 grains"),
            "the grains of Sec. 2.2 must lie in 1 to 200",
        ),
        (("contains 50 grains", "contains 20000000 grains"), "the grains of Sec. 2.2 must lie in"),
        (
            ("curves $\\sigma_{i} = 0.25$", "curves $\\sigma_{i} = 5$"),
            "lie outside the model's domain",
        ),
        (
            (
                "curves $\\sigma_{i} = 0.25$, \\,$\\alpha _{i,i + 1} = \\pi / 4$",
                "curves $\\sigma_{i} = 0.25$, \\,$\\alpha _{i,i + 1} = \\pi / 0$",
            ),
            "alpha = pi/n of Fig. 4",
        ),
    ],
)
def test_printed_parameters_the_audit_cannot_compute_with_are_not_read(
    tmp_path: Path, edit: tuple[str, str], reason: str
) -> None:
    # each was an internal error (a ValueError, ZeroDivisionError, complex saturation or an
    # index past Fig. 6's column) or, for 2e7 grains, a run without end
    ctx = AuditContext(read_paper(_altered(tmp_path, [edit])))
    with pytest.raises(MissingError, match=re.escape(reason)):
        _ = ctx.fig4


@pytest.mark.parametrize(
    ("edit", "reason"),
    [
        (
            ("$P_{0}=80.8 g$", "$P_{0}=80.8.8 g$"),
            "the overweight of Sec. 2.2 '80.8.8' is not a number",
        ),
        (("$P_{0}=80.8 g$", "$P_{0}=1e999 g$"), "the overweight of Sec. 2.2 must lie in"),
        (
            ("use $\\sigma_{i}=0.25$", "use $\\sigma_{i}=\\frac{1}{3}$"),
            "sigma of Sec. 2.2 '\\frac{1}{3}' is",
        ),
        (("use $\\sigma_{i}=0.25$", "use $\\sigma_{i}=-5$"), "sigma of Sec. 2.2 must lie in"),
    ],
)
def test_an_unreadable_statement_of_the_text_concerns_only_the_entries_comparing_it(
    tmp_path: Path, edit: tuple[str, str], reason: str
) -> None:
    # the text's sigma is its own, not the caption's (the section holds the caption, which
    # was read in its place), and an unreadable one made every entry ambiguous
    ctx = AuditContext(read_paper(_altered(tmp_path, [edit])))
    assert ctx.fig4.sigma == 0.25  # the caption's
    with pytest.raises(MissingError, match=re.escape(reason)):
        ctx.require_text()
    with pytest.raises(MissingError, match=re.escape(reason)):
        num_overweight(ctx)
    assert eq_lambda(ctx)[0].status == EXPECTED["eq:lambda.eta"]  # needs the caption only


@pytest.mark.parametrize(
    ("middle", "top"),
    [
        ("0.65", r"0.65-0.1 \cdot e^{-0.5 i}"),
        (".65", r".65-.1 e^{-.5 i}"),
        ("0.65", r"0.65 - 0.1\exp(-0.5\, i)"),
        ("0.65", r"0.65-\frac{1}{10} \exp\left(-\frac{i}{2}\right)"),
    ],
)
def test_the_fig4_profile_is_read_however_it_is_written(
    tmp_path: Path, middle: str, top: str
) -> None:
    """The caption's mu0 + b e^(-c i) with a product sign, points without a leading digit or
    exp: the printed profile's numbers (mu0 = 0.65, b = -0.1, c = 0.5) each time."""
    edits = [("$\\mu_{i,\\,i+1}=0.65$", f"$\\mu_{{i,\\,i+1}}={middle}$"),
             ("0.65-0.1 e^{-\\,0.5\\, i}", top)]  # fmt: skip
    f = AuditContext(read_paper(_altered(tmp_path, edits))).fig4
    assert (f.mu0, f.b, f.c) == (0.65, -0.1, 0.5)


def test_the_identities_after_eq6_are_decided_without_a_readable_fig4_caption(
    tmp_path: Path,
) -> None:
    """The definitions of eta, vartheta, zeta and lambda are identities: an unreadable alpha
    in the caption of Fig. 4 made them ambiguous; only the number quoted at its parameters
    is left out."""
    edit = (r"\,$\alpha _{i,i + 1} = \pi / 4$,", r"\,$\alpha _{i,i + 1} = $,")
    ctx = AuditContext(read_paper(_altered(tmp_path, [edit])))
    with pytest.raises(MissingError, match=r"alpha in Fig\. 4"):
        ctx.fig4  # noqa: B018 - the caption is unreadable
    got = {e.id: e for e in eq_lambda(ctx)}
    for key, entry in got.items():
        assert entry.status == EXPECTED[key], key
    assert "not evaluated at the parameters of Fig. 4" in got["eq:lambda.htilde"].detail


def test_the_texts_sigma_is_not_read_from_the_caption_whatever_its_label(tmp_path: Path) -> None:
    # a \label inside the caption is stripped from the caption but stood in the section, so
    # the caption stayed in the text and its sigma was read as the text's
    edits = [("}\\label{fig4}", "}"), ("Middle curve:", "\\label{fig4}Middle curve:"),
             ("use $\\sigma_{i}=0.25$", "use $\\sigma$")]  # fmt: skip
    ctx = AuditContext(read_paper(_altered(tmp_path, edits)))
    assert ctx.fig4.text_sigma is None
    with pytest.raises(MissingError, match=r"sigma of Sec\. 2\.2"):
        ctx.require_text()


@pytest.mark.parametrize(
    "edit",
    [
        ("$P_{0}=80.8 g$", "$P_{0}=80.8\\,\\mathrm{g}$"),
        ("$P_{0}=80.8 g$", "$P_{0}=80.8\\ g$"),
        ("$m_{i} = 10(g)$", "$m_{i} = 10\\mathrm{g}$"),
        ("$m_{i} = 10(g)$", "$m_{i} = 10$~{\\rm g}"),
        ("with 80.8 g overweight for\n", "with $80.8\\,\\text{g}$ overweight for\n"),
        ("$m_{i}=10 g $", "$m_{i}=10\\,\\mathrm{g}$"),
        ("$80.32$ g", "$80.32\\,\\mathrm{g}$"),
    ],
)
def test_the_unit_gram_may_be_set_any_usual_way(tmp_path: Path, edit: tuple[str, str]) -> None:
    # \mathrm{g}, \text{g}, {\rm g} and "\ g" were not read: 26 entries became ambiguous
    base = AuditContext(read_paper(default_paper_path()))
    ctx = AuditContext(read_paper(_altered(tmp_path, [edit])))
    assert ctx.fig4 == base.fig4
    ctx.require_text()
    assert fig6_fig7_overweights(ctx) == fig6_fig7_overweights(base)
    assert num_ensemble(ctx).status == num_ensemble(base).status


def test_the_overweight_of_the_text_may_carry_its_unit_outside_the_math(tmp_path: Path) -> None:
    ctx = AuditContext(read_paper(_altered(tmp_path, [("$P_{0}=80.8 g$", "$P_{0}=80.8$~g")])))
    ctx.require_text()
    assert (ctx.fig4.text_overweight, ctx.fig4.text_sigma) == ("80.8", 0.25)


@pytest.mark.parametrize(
    ("edit", "reason"),
    [
        (
            ("$\\alpha _{i,i + 1} = \\pi / 4$.", "$\\alpha _{i,i + 1} = \\pi / 0$."),
            "alpha = pi/n of Sec. 2",
        ),
        (
            ("over the 100 configurations", "over the 0 configurations"),
            "the configurations of Sec. 2",
        ),
    ],
)
def test_printed_ensemble_parameters_outside_their_range_are_not_read(
    tmp_path: Path, edit: tuple[str, str], reason: str
) -> None:
    ctx = AuditContext(read_paper(_altered(tmp_path, [edit])))
    with pytest.raises(MissingError, match=re.escape(reason)):
        num_ensemble(ctx)


# -- renderers and the command line ------------------------------------------------------------


def test_json_and_markdown(entries: dict[str, AuditEntry]) -> None:
    items = list(entries.values())
    payload = json.loads(render(items, "json"))
    assert [p["id"] for p in payload] == [e.id for e in items]
    assert all(
        set(p) == {"id", "source", "printed", "derived", "status", "detail"} for p in payload
    )
    md = render(items, "markdown")
    assert md.count("\n| `") == len(items)
    table = render(items, "table")
    assert all(e.id in table for e in items)


def test_cli_verify_json(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["verify", "--format", "json"]) == 0
    payload = json.loads(capsys.readouterr().out)
    assert {p["id"]: p["status"] for p in payload} == EXPECTED


def test_cli_verify_bad_paper(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    assert main(["verify", "--paper", str(tmp_path / "missing.tex")]) == 2
    err = capsys.readouterr().err
    assert err.startswith("mumodel: error: paper")
    assert err.count("\n") == 1


def test_cli_verify_reads_the_paper_from_standard_input(
    capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch, tmp_path: Path
) -> None:
    # `... | mumodel verify --paper -`: the altered paper's flips show it was the one read
    data = _altered(tmp_path, EDITS_A).read_bytes()
    monkeypatch.setattr(sys, "stdin", io.TextIOWrapper(io.BytesIO(data)))
    assert main(["verify", "--paper", "-", "--format", "json"]) == 0
    payload = {p["id"]: p["status"] for p in json.loads(capsys.readouterr().out)}
    assert payload["eq:kj"] == "differs"
    assert payload["num:fig6-80.32"] == "agrees"


@pytest.mark.tex
def test_tex_section_compiles(entries: dict[str, AuditEntry], tmp_path: Path) -> None:
    import os

    if shutil.which("pdflatex") is None:
        if os.environ.get("CI") == "true":
            pytest.fail("pdflatex is required on CI")
        pytest.skip("pdflatex not installed")
    body = render(list(entries.values()), "tex")
    assert "\\section" not in body
    assert "\\documentclass" not in body
    (tmp_path / "body.tex").write_text(body, encoding="utf-8")
    # the preamble of the derivation document that includes this section (11pt, A4, 2.5 cm)
    (tmp_path / "doc.tex").write_text(
        "\\documentclass[11pt,a4paper]{article}\n\\usepackage[margin=2.5cm]{geometry}\n"
        "\\usepackage{amsmath}\n\\begin{document}\n"
        "\\section{Where the derivation and the printed paper differ}\n\\input{body.tex}\n"
        "\\end{document}\n",
        encoding="utf-8",
    )
    run = subprocess.run(
        ["pdflatex", "-interaction=nonstopmode", "-halt-on-error", "doc.tex"],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=120,
        check=False,
    )
    assert run.returncode == 0, run.stdout[-2000:]
    log = (tmp_path / "doc.log").read_text(encoding="latin-1")
    wide = [float(w) for w in re.findall(r"Overfull \\hbox \(([0-9.]+)pt too wide", log)]
    assert [w for w in wide if w > 10.0] == []
    assert (tmp_path / "doc.pdf").stat().st_size > 1000


# -- the audit in two processes --------------------------------------------------------------------
@pytest.fixture(scope="module")
def serial(audit_serial: tuple[AuditEntry, ...]) -> list[AuditEntry]:
    """Every entry computed in this process, in one run (:func:`audit_serial` of conftest)."""
    return list(audit_serial)


def test_audit_in_two_processes_gives_the_same_entries(
    monkeypatch: pytest.MonkeyPatch, serial: list[AuditEntry]
) -> None:
    """Half of the entries computed by a pool's worker: the same entries, in the same order,
    as all of them computed here (the process cache is emptied so both really run)."""
    from mumodel.numeric.pool import children_started, process_pool
    from mumodel.symbolic.audit import entries as audit_entries

    here = serial
    monkeypatch.setattr(audit_entries, "_RUNS", {})
    forks = children_started()
    with process_pool(1) as pool:
        assert pool is not None
        split = run_audit(executor=pool)
    assert children_started() == forks + 1  # the other half did run in a worker
    assert split == here
    assert [e.id for e in split] == list(EXPECTED)


def _with_a_thread_running(work: Callable[[], Any]) -> Any:
    """``work()`` while another thread runs (so nothing may fork)."""
    import threading

    stop = threading.Event()
    t = threading.Thread(target=stop.wait)
    t.start()
    try:
        return work()
    finally:
        stop.set()
        t.join()


def test_audit_without_fork_gives_the_same_entries(
    monkeypatch: pytest.MonkeyPatch, serial: list[AuditEntry]
) -> None:
    from mumodel.symbolic.audit import entries as audit_entries

    monkeypatch.setattr(audit_entries, "_RUNS", {})
    assert _with_a_thread_running(_in_a_pool) == serial


def _in_a_pool() -> Any:
    """The audit with a pool of one worker: in process when one cannot be made."""
    from mumodel.numeric.pool import process_pool

    with process_pool(1) as pool:
        return run_audit(executor=pool)


def _without_fork() -> Any:
    return _with_a_thread_running(_in_a_pool)


@pytest.mark.parametrize("fork", [True, False])
def test_a_bug_in_either_half_is_the_same_internal_error(
    monkeypatch: pytest.MonkeyPatch, fork: bool
) -> None:
    """eq. (1) (the forked half) and eq. (2) (this process's half) failing with an unexpected
    error give the same InternalError, forked or not."""
    from mumodel.numeric.errors import InternalError
    from mumodel.symbolic.audit import entries as audit_entries

    def broken(ctx: object) -> None:
        raise KeyError("a bug")

    for name in ("eq_janss", "eq1"):
        monkeypatch.setattr(audit_entries, "_RUNS", {})
        with monkeypatch.context() as m:
            m.setattr(audit_entries, name, broken)
            audit = _in_a_pool if fork else _without_fork
            with pytest.raises(InternalError, match="internal error: audit: KeyError: 'a bug'"):
                audit()


def test_an_inconsistency_in_the_other_process_is_raised_here(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """eq. (1) is computed in the forked half: its inconsistency keeps its class here."""
    from mumodel.symbolic.audit import entries as audit_entries
    from mumodel.symbolic.audit.entry import AuditConsistencyError

    def broken(ctx: object) -> None:
        raise AuditConsistencyError("two computations of the Janssen length disagree")

    monkeypatch.setattr(audit_entries, "_RUNS", {})
    monkeypatch.setattr(audit_entries, "eq_janss", broken)
    with pytest.raises(AuditConsistencyError, match="Janssen length disagree"):
        _in_a_pool()


def test_an_overweight_that_is_not_the_saturation_is_named_where_it_is_printed(
    tmp_path: Path,
) -> None:
    # the caption's middle curve at 90.8 g, the text still at 80.8 g (the saturation to its
    # printed precision): the detail blamed the text's value
    edit = ("with 80.8 g overweight for\n", "with 90.8 g overweight for\n")
    ctx = AuditContext(read_paper(_altered(tmp_path, [edit])))
    stated = num_overweight(ctx)[0]
    assert stated.status == "differs"
    assert "The printed overweight 90.8 g (caption of Fig. 4) is not" in stated.detail
    assert "80.8 g" not in stated.detail


def test_a_top_curve_with_a_maximum_is_described_as_having_one(tmp_path: Path) -> None:
    # the sign of b mirrored in the paper: the entry agrees, and its detail said "no maximum
    # inside the column" all the same (85.13 g at 60 g filled: an independent 30-digit solver)
    from mumodel.numeric.verdicts import fig4_maximum

    edit = ("=0.65-0.1 e^{-\\,0.5", "=0.65+0.1 e^{-\\,0.5")
    verdict = fig4_maximum(AuditContext(read_paper(_altered(tmp_path, [edit]))).fig4)
    assert verdict.status == "agrees"
    assert "a maximum inside the column: 85.13 g at contact 5" in verdict.detail
    assert "no maximum" not in verdict.detail


def test_the_captions_top_curve_overweight_is_read_and_compared(tmp_path: Path) -> None:
    # the top curve at 90.8 g, the middle one at 80.8 g: the caption disagrees with itself,
    # which went unnoticed (only the first "g overweight" was read)
    from mumodel.numeric.verdicts import fig4_maximum

    edit = (
        "Top curve: force distribution with 80.8 g",
        "Top curve: force distribution with 90.8 g",
    )
    ctx = AuditContext(read_paper(_altered(tmp_path, [edit])))
    assert (ctx.fig4.overweight, ctx.fig4.top_overweight) == ("80.8", "90.8")
    parameters = num_overweight(ctx)[1]
    assert parameters.status == "differs"
    assert "80.8 g for the middle curve, 90.8 g for the top curve" in parameters.detail
    assert "90.8 g overweight" in fig4_maximum(ctx.fig4).printed
