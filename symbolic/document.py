"""The derivation document: every verified step of :func:`~mumodel.symbolic.derive` as LaTeX.

:func:`render_document` returns the ``.tex`` text (deterministic: no dates, timings or random
content, so ``derivations/mu-model-derivation.tex`` can be checked for staleness);
:func:`write_document` writes it (atomically) and, on request, compiles it with ``pdflatex``.

The section "Where the derivation and the printed paper differ" is the audit's
(:func:`mumodel.symbolic.audit.render` of :func:`mumodel.symbolic.audit.run_audit`, format
``"tex"``) when that is available, else it is built from this derivation's own steps.
"""

from __future__ import annotations

import math
import re
import shutil
import subprocess
from dataclasses import dataclass
from pathlib import Path

import sympy as sp

from mumodel.numeric import scratch
from mumodel.numeric.io import check_folder, staged_files, write_bytes
from mumodel.numeric.paper import EQUATION_NUMBERS, FIG4
from mumodel.numeric.progress import Progress, progress_bar
from mumodel.symbolic import audit
from mumodel.symbolic.derivation import derive
from mumodel.symbolic.derivation import display as dv
from mumodel.symbolic.derivation.steps import Step
from mumodel.symbolic.latex.builder import DisplayLine, LatexDocument, align_block, escape_text
from mumodel.symbolic.latex.config import DEFAULT, LatexConfig
from mumodel.symbolic.latex.printer import add_terms, paper_latex
from mumodel.symbolic.model.equilibrium import grain_forces
from mumodel.symbolic.model.recursion import Q, eta, theta, vartheta
from mumodel.symbolic.symbols import (
    P0,
    N,
    P,
    alpha,
    d,
    g,
    h,
    i,
    k_J,
    lam,
    m,
    mu,
    mu_w,
    r,
    rho,
    sigma,
)

__all__ = [
    "TEX_NAME",
    "CompileResult",
    "DeriveOutput",
    "compile_pdf",
    "log_problems",
    "render_document",
    "write_document",
]

TEX_NAME = "mu-model-derivation.tex"
"""File name of the generated document."""

INSTALL_HINT = (
    "no pdflatex found; install a TeX engine, e.g. "
    "'apt-get install texlive-latex-base texlive-latex-recommended' (Debian/Ubuntu), "
    "then run 'mumodel derive --pdf' again"
)


# sections start at these step keys (steps added later fall into the section before them)

_METHODS = {
    "identity": "identity",
    "rational points": "exact at random rational points",
    "numeric (50 digits)": "numeric, 50 digits",
    "induction + unrolled recursion": "induction and unrolled recursion",
    "limit": "limit",
    "series": "series",
    "piecewise linear": "piecewise linear, exact at the ends and middle",
}


@dataclass(frozen=True)
class DeriveOutput:
    """What :func:`write_document` produced.

    Attributes
    ----------
    tex : Path
        The written ``.tex`` file.
    pdf : Path or None
        The compiled PDF, or ``None`` (not requested, or not possible: see ``message``).
    message : str
        One line for the user: what was written, or why there is no PDF.
    """

    tex: Path
    pdf: Path | None
    message: str


@dataclass(frozen=True)
class CompileResult:
    """Outcome of :func:`compile_pdf`.

    Attributes
    ----------
    pdf : Path or None
        The PDF (in the requested directory) or ``None`` when compilation failed.
    log : str
        The log of the last pdflatex run.
    problems : tuple of str
        Errors, undefined references and overfull boxes found in the log (:func:`log_problems`).
    """

    pdf: Path | None
    log: str
    problems: tuple[str, ...]


# -- text helpers ------------------------------------------------------------------------
def _detail(text: str) -> str:
    text = text.replace("simplify(lhs - rhs) = 0", "\\texttt{simplify(lhs\\,-\\,rhs)\\,=\\,0}")
    text = text.replace("lhs - rhs = 0 over", "$\\mathrm{lhs}-\\mathrm{rhs}=0$ over")
    return text.replace("sin^2 + cos^2 = 1", "$\\sin^2+\\cos^2=1$")


def _paper(label: str) -> str:
    number = EQUATION_NUMBERS.get(label)
    return f"the paper's Eq.~({number})" if number else f"the paper's {escape_text(label)}"


def _labels(key: str, count: int) -> list[str]:
    return [f"eq:{key}" if j == 0 else f"eq:{key}:{j + 1}" for j in range(count)]


def _checks_paragraph(step: Step, labels: list[str], paper: str = "") -> str:
    groups: list[tuple[list[str], str, str]] = []
    for label, line in zip(labels, step.lines, strict=True):
        method = _METHODS.get(line.check.method, escape_text(line.check.method))
        detail = _detail(line.check.detail)
        if groups and groups[-1][1] == method and groups[-1][2] == detail:
            groups[-1][0].append(label)
        else:
            groups.append(([label], method, detail))
    parts = []
    for labs, method, detail in groups:
        refs = ", ".join(f"\\eqref{{{lab}}}" for lab in labs)
        parts.append(f"Verified {refs}: \\textbf{{{method}}} --- {detail}.")
    compare = f"Compare {paper}. " if paper else ""
    return "\\verified{" + compare + " ".join(parts) + "}"


def render_step(step: Step, config: LatexConfig = DEFAULT) -> str:
    """The LaTeX of one step: title, statement, the broken display, definitions and checks.

    Examples
    --------
    >>> from mumodel.symbolic.derivation.checks import Check
    >>> x = sp.Symbol("x")
    >>> print(render_step(Step("s", "A step", "Prose.", x, 2 * x, Check("identity", "ok"))))
    \\subsection{A step}\\label{step:s}
    Prose.
    \\begin{align}
    x &= 2 x\\label{eq:s}
    \\end{align}
    \\verified{Verified \\eqref{eq:s}: \\textbf{identity} --- ok.}
    """
    labels = _labels(step.key, len(step.lines))
    lines = [
        DisplayLine(
            None if line.lhs is None else paper_latex(line.lhs, config),
            tuple(add_terms(line.rhs, config)),
            label,
        )
        for line, label in zip(step.lines, labels, strict=True)
    ]
    out = [f"\\subsection{{{step.title}}}\\label{{step:{step.key}}}"]
    out.append(step.statement)
    out.append(align_block(lines, config))
    shown = [d for d in step.where if d.shown]
    if shown:
        defs = ", ".join(
            f"$\\displaystyle {paper_latex(d.symbol, config)} = {paper_latex(d.value, config)}$"
            for d in shown
        )
        out.append(f"{{\\raggedright where {defs}.\\par}}")
    out.append(_checks_paragraph(step, labels, _paper(step.paper) if step.paper else ""))
    return "\n".join(out)


# -- fixed sections ----------------------------------------------------------------------
def _forces_table(config: LatexConfig) -> str:

    rows = []
    for f in grain_forces(i):
        vec = paper_latex(sp.ImmutableMatrix(f.vector), config)
        pt = paper_latex(sp.ImmutableMatrix(f.point), config)
        rows.append(f"{escape_text(f.name)} & ${vec}$ & ${pt}$ \\\\ \\addlinespace")
    return "\n".join(
        [
            "\\begin{table}[ht]",
            "\\centering",
            "\\caption{The forces on grain $i$ in its local frame and their points of "
            "application relative to its centre. Friction on the upper grain of a contact "
            "points up the contact plane; wall friction holds the grain up.}",
            "\\label{tab:forces}",
            "\\begin{tabular}{lcc}",
            "\\toprule",
            "force & vector & point of application \\\\",
            "\\midrule",
            *rows,
            "\\bottomrule",
            "\\end{tabular}",
            "\\end{table}",
        ]
    )


def _symbols_table(config: LatexConfig) -> str:

    def s(expr: sp.Basic) -> str:
        return f"${paper_latex(expr, config)}$"

    rows = [
        (s(P[i]), "normal force of contact $i$ (between grains $i$ and $i+1$)",
         "Table~\\ref{tab:forces}"),
        (s(mu[i]), "mobilised friction coefficient of contact $i$, $0\\le\\mu\\le\\mu_f$", ""),
        (s(alpha[i]), "angle of the line of centres of contact $i$ from the vertical", ""),
        (f"{s(N[i])}, {s(sigma[i])}", "wall normal force and wall friction of grain $i$", ""),
        (f"{s(m[i])}, {s(g)}", "mass of grain $i$, gravity (forces in mass units: $g=1$)", ""),
        (s(P0), "overweight: the normal force of the top contact $(-1,0)$", ""),
        (s(r), "grain radius ($D=2r$ the diameter)", ""),
        (f"{s(vartheta[i])}, {s(theta[i])}", "the paper's contact functions",
         "\\eqref{eq:balance-horizontal}, \\eqref{eq:balance-vertical}"),
        (s(eta[i]), "$\\theta_{i,i+1}/\\vartheta_{i,i+1}$", "\\eqref{eq:eta}"),
        (f"{s(Q[i])}, {s(dv.t_c[i])}", "$\\vartheta_{i,i+1}P_{i,i+1}$ and the factor of $T$",
         "\\eqref{eq:recursion-eta}"),
        (s(dv.T(dv.i1, dv.i2)), "the paper's product", "\\eqref{eq:closed-form}"),
        (f"{s(mu_w)}, {s(dv.t_h)}", "wall friction (homogeneous), decay factor per grain",
         "\\eqref{eq:homogeneous}"),
        (s(dv.P_inf), "saturation value of the contact force", "\\eqref{eq:saturation}"),
        (f"{s(d)}, {s(dv.zeta_s)}", "chute width, $d$ over the vertical grain spacing",
         "\\eqref{eq:zeta}"),
        (f"{s(h)}, {s(rho)}", "depth, mass per unit height", "\\eqref{eq:zeta:3}"),
        (s(dv.lam_h), "decay length in the real depth", "\\eqref{eq:lambda-depth}"),
        (s(lam), "the paper's $\\lambda$ (its Eq.~(6))", "\\eqref{eq:lambda-paper}"),
        (s(dv.htilde), "effective height consistent with the model",
         "\\eqref{eq:htilde-consistent}"),
        (s(dv.htilde_pr), "effective height as printed in the paper",
         "\\eqref{eq:htilde-printed}"),
        (f"{s(k_J)}, {s(dv.k_Jh)}", "Janssen coefficient: the paper's, depth-based",
         "\\eqref{eq:kJ-paper}, \\eqref{eq:kJ-depth}"),
        (f"{s(dv.tau_i)}, {s(dv.F_x)}, {s(dv.F_y)}", "torque and net force on grain $i$",
         "\\eqref{eq:balance-horizontal}, \\eqref{eq:balance-vertical}, \\eqref{eq:moment}"),
        ("$C_{i,i+1}$, $C^{w}_{i}$", "rolling couples (over $r$) at a contact and at the wall",
         "Sec.~\\ref{step:rolling-moment}"),
    ]  # fmt: skip
    body = [f"{a} & {b} & {c} \\\\" for a, b, c in rows]
    return "\n".join(
        [
            "\\begin{longtable}{@{}p{0.26\\textwidth}p{0.5\\textwidth}p{0.18\\textwidth}@{}}",
            "\\caption{Symbols, in the order they appear.}\\label{tab:symbols}\\\\",
            "\\toprule",
            "symbol & meaning & see \\\\",
            "\\midrule",
            "\\endhead",
            *body,
            "\\bottomrule",
            "\\end{longtable}",
        ]
    )


_CONVENTIONS = [
    "Grains are numbered $i=0,1,\\dots$ from the top down; contact $i$ joins grains $i$ and "
    "$i+1$ and carries the normal force $P_{i,i+1}$, friction coefficient $\\mu_{i,i+1}$ and "
    "angle $\\alpha_{i,i+1}$; $\\sigma_i$, $N_i$, $m_i$ belong to grain $i$.",
    "The overweight $P_0$ is the normal force of the top contact $(-1,0)$, which has its own "
    "angle $\\alpha_{-1,0}$ and friction $\\mu_{-1,0}$ (the paper's Eq.~(4) contains "
    "$\\vartheta_{-1,0}$); in the homogeneous packing the top contact is like the others.",
    "Grains alternate between the two walls; the local frame of grain $i+1$ is the mirror "
    "image of that of grain $i$ \\eqref{eq:third-law}.",
    "Friction is mobilised in the sense the paper's Eq.~(3) implies: on the upper grain of a "
    "contact it points up the contact plane, on the lower grain down, and wall friction holds "
    "every grain up. The coefficients are the mobilised ones, $0\\le\\mu_{i,i+1}\\le\\mu_f$, "
    "not necessarily at the Coulomb threshold (the paper's Eq.~(2)).",
    "The admissible range is $0\\le\\mu<\\tan\\alpha$ (so $\\vartheta>0$ and $\\eta>0$) and "
    "$\\mu_w<\\eta$ (so $0<t<1$); the limit $\\mu\\to\\tan\\alpha$ is taken separately.",
    "Forces are in mass units (force$/g$, grams), as on the paper's axes; $g$ is kept as a symbol.",
    "The contact below grain $i$ lies at the depth $h=(i+1)d/\\zeta$; the line density is "
    "$\\rho=m\\zeta/d$ \\eqref{eq:zeta}.",
    "The moment balance \\eqref{eq:moment} is derived but, as in the paper, not imposed: the "
    "paper's solution is the solution of the two force balances alone.",
]


def _value(expr: sp.Expr, **values: float) -> float:
    subs = {s: sp.Float(values[s.name], 30) for s in expr.free_symbols}
    return float(sp.N(expr.xreplace(subs), 30))


def _own_differences(results: dict[str, sp.Expr]) -> str:
    f = FIG4
    point = {
        "mu": f.mu0,
        "mu_w": f.sigma,
        "alpha": math.radians(f.alpha_deg),
        "g": 1.0,
        "m": f.mass,
    }
    at = f"$\\mu={f.mu0:g}$, $\\mu_w={f.sigma:g}$, $\\alpha={f.alpha_deg:g}^\\circ$"
    kj = _value(results["kJ"], **point)
    kjd = _value(results["kJ_depth"], **point)
    sat = _value(results["saturation"], **point)
    items = [
        "\\emph{Effective height.} With the printed $\\tilde h_{\\mathrm{printed}}="
        "h\\vartheta(\\mu_w+\\eta)$ the exponent of the paper's Eq.~(5) is "
        "$(\\vartheta(\\eta+\\mu_w))^2h/\\lambda_h$ \\eqref{eq:htilde-printed}, not the exact "
        "$h/\\lambda_h$, and at $\\tan\\alpha=\\mu$ Eq.~(5) tends to $\\rho g h/\\cos\\alpha$ "
        "\\eqref{eq:ph-limit:2}, contradicting the paper's Eq.~(7), which the model confirms "
        "\\eqref{eq:ph1}. With $\\tilde h=h/(\\vartheta(\\eta+\\mu_w))$ the exponent "
        "\\eqref{eq:htilde-consistent}, the initial slope \\eqref{eq:slope} and Eq.~(7) "
        "\\eqref{eq:ph-limit} all agree.",
        "\\emph{Saturation of Eq.~(5).} Its saturation $\\rho g\\lambda$ equals the exact "
        "$P_\\infty$ only to leading order in $x=\\mu_w/\\eta$ \\eqref{eq:saturation-ratio:2}.",
        "\\emph{Janssen coefficient.} The paper's Eq.~(9) follows exactly from its Eqs.~(6) and "
        "(8) \\eqref{eq:kJ-paper}, but it compares a length in $\\tilde h$ with a length in "
        "depth; the depth-based coefficient is \\eqref{eq:kJ-depth}. "
        f"At {at}: $k_J={kj:.4f}$ (paper) against "
        f"$k_J^{{(h)}}={kjd:.4f}$ (depth-based).",
        "\\emph{Moment balance.} The paper omits it \\eqref{eq:moment}; its solution does not "
        "satisfy it: in the saturated homogeneous column every grain is left with the torque "
        "$-m g r$ \\eqref{eq:moment-saturated:2}.",
        f"\\emph{{Overweight.}} The paper's $P_0={f.overweight:g}$\\,g (its Sec.~2.2) is the "
        f"saturation value $P_\\infty$ \\eqref{{eq:saturation}}: ${sat:.3f}$\\,g at "
        f"$m={f.mass:g}$\\,g, {at}.",
    ]
    body = "\n".join(f"\\item {it}" for it in items)
    return (
        "Found by the steps of this derivation (\\texttt{mumodel verify} audits every equation, "
        "number and claim of the paper):\n\\begin{itemize}\n" + body + "\n\\end{itemize}"
    )


def differences_section(results: dict[str, sp.Expr], use_audit: bool = True) -> str:
    """The body of "Where the derivation and the printed paper differ".

    The audit's (``mumodel.symbolic.audit.render(run_audit(), "tex")``) when ``use_audit``,
    else this derivation's own list.
    """
    if not use_audit:
        return _own_differences(results)
    return str(audit.render(audit.run_audit(), "tex"))


# -- the document --------------------------------------------------------------------------
def build_document(config: LatexConfig = DEFAULT, use_audit: bool = True) -> LatexDocument:
    """The derivation document as a :class:`LatexDocument` (forms the derivation).

    ``use_audit=False`` builds the section on the differences from this derivation alone.
    """

    dv = derive()
    doc = LatexDocument("article", [f"{config.font_size_pt}pt", "a4paper"])
    doc.use("geometry", f"margin={config.margin}")
    doc.use("amsmath")
    doc.use("amssymb")
    doc.use("array")
    doc.use("booktabs")
    doc.use("longtable")
    doc.use("hyperref", "hidelinks")
    doc.define("\\allowdisplaybreaks[1]")
    doc.define("\\setcounter{tocdepth}{1}")
    doc.define("\\setlength{\\parindent}{0pt}")
    doc.define("\\setlength{\\parskip}{0.5\\baselineskip}")
    doc.define(
        "\\newcommand{\\verified}[1]{\\par{\\small\\raggedright\\checkmark\\ #1\\par}\\medskip}"
    )
    doc.define(
        "\\title{The $\\mu$-model of dry granular statics:\\\\ a machine-checked derivation}"
    )
    doc.define("\\author{generated by \\texttt{mumodel derive}}")
    doc.define("\\date{}")
    doc.raw("\\maketitle")
    doc.paragraph(
        "This document derives the $\\mu$-model of K.~S.~Glavatskiy and V.~L.~Kulinskii "
        "(``$\\mu$-model for the statics of dry granular medium'') from the contact forces "
        "of a pseudo-one-dimensional packing. It is generated by \\texttt{mumodel derive} "
        "from the SymPy derivation in \\texttt{mumodel.symbolic}. \\textbf{Every displayed "
        "equation was verified before it was written}, and below each display it says how: "
        "\\textbf{identity} (\\texttt{simplify(lhs\\,-\\,rhs)} is 0), \\textbf{exact at random "
        "rational points} (the difference is exactly zero at seeded random rational points of "
        "the admissible domain, angles through $\\alpha=2\\arctan t$ with rational $t$), "
        "\\textbf{numeric} (zero to 40 of 50 digits at such points), \\textbf{limit} and "
        "\\textbf{series} (computed by SymPy), \\textbf{induction and unrolled recursion}, "
        "\\textbf{piecewise linear} (a linear piece exactly equal to a concave function at "
        "both ends and the middle of its interval, so on all of it). "
        "Symbols after ``where'' are definitions; they, and the results of earlier steps, were "
        "substituted before the check. A chain $a=b=c$ is checked link by link."
    )
    doc.paragraph(
        "Equation numbers $(n)$ are this document's. The paper's equations are cited by their "
        "printed numbers: (1) Janssen's law, (2) $F_\\tau=\\mu F_n$, (3) the force balance, "
        "(4) the closed form, (5) $P(\\tilde h)$, (6) $\\lambda$, (7) the limit "
        "$\\tan\\alpha=\\mu$, (8) the slab Janssen length, (9) $k_J$, (10)--(12) the $\\mu$ "
        "profile."
    )
    # the symbols follow the contents without a page break (a contents line that spills
    # over would otherwise be alone on its page)
    doc.raw("{\\setlength{\\parskip}{0pt}\\tableofcontents}")
    doc.section("Symbols", "sec:symbols")
    doc.raw(_symbols_table(config))
    doc.section("Conventions and assumptions", "sec:conventions")
    doc.raw("\\begin{itemize}")
    for item in _CONVENTIONS:
        doc.raw(f"\\item {item}")
    doc.raw("\\end{itemize}")
    for section, steps in dv.sections:
        doc.section(section.title, section.label)
        doc.paragraph(section.introduction)
        if section.key == "geometry":
            doc.raw(_forces_table(config))
        for step in steps:
            doc.raw(render_step(step, config))
    doc.section("Where the derivation and the printed paper differ", "sec:differences")
    doc.paragraph(
        "The entries below quote the paper: in them \\emph{eq.~(n)} and \\emph{Fig.~n} are "
        "the paper's numbers, not this document's."
    )
    doc.paragraph(differences_section(dv.results, use_audit))
    return doc


def render_document(config: LatexConfig = DEFAULT, use_audit: bool = True) -> str:
    """The full ``.tex`` text of the derivation document (deterministic).

    Examples
    --------
    >>> text = render_document(use_audit=False)
    >>> text.startswith("\\\\documentclass[11pt,a4paper]{article}")
    True
    >>> "Where the derivation and the printed paper differ" in text
    True
    """
    return build_document(config, use_audit).render()


PDFLATEX_SECONDS = 300
"""Longest pdflatex run (the derivation compiles in about 2 s); a longer one is stopped and
there is no PDF."""

_RERUN = re.compile(r"Rerun to get|Label\(s\) may have changed")
_OVERFULL = re.compile(r"Overfull \\hbox \(([\d.]+)pt too wide\)[^\n]*lines? (\d+)")


def log_problems(log: str, overfull_pt: float = 10.0) -> list[str]:
    """Errors, undefined references and overfull boxes wider than ``overfull_pt`` in a log.

    Examples
    --------
    >>> log_problems("Overfull \\\\hbox (12.5pt too wide) in paragraph at lines 7--8")
    ['overfull hbox 12.5pt at line 7']
    >>> log_problems("Overfull \\\\hbox (2.0pt too wide) in paragraph at lines 7--8")
    []
    """
    problems = []
    for line in log.splitlines():
        if line.startswith("! "):
            problems.append(f"error: {line[2:].strip()}")
    if re.search(r"Reference `[^']+' on page \d+ undefined", log):
        for name in sorted(set(re.findall(r"Reference `([^']+)' on page \d+ undefined", log))):
            problems.append(f"undefined reference: {name}")
    if "There were undefined references" in log and not any("undefined" in p for p in problems):
        problems.append("undefined references")
    for match in _OVERFULL.finditer(log):
        width = float(match.group(1))
        if width > overfull_pt:
            problems.append(f"overfull hbox {width}pt at line {match.group(2)}")
    return problems


def compile_pdf(
    tex: Path,
    out_dir: Path | None = None,
    engine: str = "pdflatex",
    progress: Progress | None = None,
) -> CompileResult:
    """Compile ``tex`` in a scratch folder beside it and move the PDF next to it (atomically).

    ``pdflatex`` runs twice, and up to twice more while the log asks for a rerun.  Each run
    is a child process (:func:`subprocess.run`): a stopping signal kills it and the scratch
    folder is removed.  The scratch folder
    (:mod:`mumodel.numeric.scratch`) records this process, so one that a run killed with
    SIGKILL leaves is removed by the next run in the same folder.

    Raises
    ------
    FileNotFoundError
        When ``engine`` is not installed.
    """
    exe = shutil.which(engine)
    if exe is None:
        raise FileNotFoundError(INSTALL_HINT)
    out_dir = tex.parent if out_dir is None else out_dir
    with scratch.held(tex.parent, "tex", tex.name) as work:
        shutil.copy(tex, Path(work) / tex.name)
        log = ""
        for attempt in range(4):
            if attempt >= 2 and not _RERUN.search(log):
                break
            if progress is not None:
                progress.set_description(f"pdflatex run {attempt + 1}")
            # subprocess.run kills the child on a timeout, a stop (Interrupted) or any other
            # exception, and reaps it before the exception goes on
            try:
                run = subprocess.run(
                    [exe, "-interaction=nonstopmode", "-halt-on-error", tex.name],
                    cwd=work,
                    stdin=subprocess.DEVNULL,
                    stdout=subprocess.PIPE,
                    stderr=subprocess.STDOUT,
                    text=True,
                    errors="replace",
                    timeout=PDFLATEX_SECONDS,
                    check=False,
                )
            except subprocess.TimeoutExpired:  # killed and reaped by subprocess.run
                return CompileResult(
                    None, log, (f"pdflatex ran longer than {PDFLATEX_SECONDS} s and was stopped",)
                )
            if progress is not None:
                progress.update()
            log_file = Path(work) / (tex.stem + ".log")
            log = log_file.read_text(errors="replace") if log_file.exists() else run.stdout
            if run.returncode != 0:
                break
        built = Path(work) / (tex.stem + ".pdf")
        problems = tuple(log_problems(log))
        if run.returncode != 0 or not built.exists():
            return CompileResult(None, log, problems or ("pdflatex failed",))
        target = out_dir / built.name
        write_bytes(target, built.read_bytes())
    return CompileResult(target, log, problems)


def _stale_pdf(out_dir: Path, text: str) -> Path | None:
    """The PDF beside the ``.tex`` if it was not built from ``text`` (so must not stay)."""
    pdf = out_dir / (Path(TEX_NAME).stem + ".pdf")
    tex = out_dir / TEX_NAME
    if not pdf.is_file() or pdf.is_symlink():
        return None
    try:
        same = tex.read_text("utf-8") == text and pdf.stat().st_mtime >= tex.stat().st_mtime
    except (OSError, UnicodeError):
        same = False
    return None if same else pdf


def write_document(
    out_dir: Path,
    *,
    pdf: bool = False,
    config: LatexConfig = DEFAULT,
    use_audit: bool = True,
    quiet: bool = True,
    option: str = "out_dir",
) -> DeriveOutput:
    """Write ``mu-model-derivation.tex`` to ``out_dir`` (and compile it when ``pdf``).

    The ``.tex`` is written completely or not at all.  Without ``pdflatex`` (or when it fails)
    ``pdf`` is ``None`` and ``message`` says why.  A PDF of that name left from another
    ``.tex`` is removed whenever no new PDF replaces it, so the folder never holds a PDF that
    does not match its ``.tex``.  ``quiet=False`` shows progress on standard error when it
    is a terminal.  Errors name the folder ``option`` (the command line passes its flag).
    """
    out_dir = Path(out_dir)
    check_folder(out_dir, option)
    steps = 1 + (4 if pdf else 0)
    tex = out_dir / TEX_NAME
    result: CompileResult | None = None
    missing = ""
    with progress_bar(steps, "derivation", quiet) as bar:
        bar.set_description("derive and verify")
        text = render_document(config, use_audit)
        bar.update()
        stale = _stale_pdf(out_dir, text)
        # the .tex and its PDF are staged together and move in only when both are done: a
        # stop while pdflatex runs leaves the previous pair as it was
        with staged_files(out_dir, option) as stage:
            staged = stage.path(TEX_NAME)
            staged.write_bytes(text.encode("utf-8"))
            if pdf:
                try:
                    result = compile_pdf(staged, progress=bar)
                except FileNotFoundError as exc:
                    missing = f"; {exc}"
                if result is not None and result.pdf is not None:
                    stage.path(result.pdf.name)  # built beside the staged .tex
    removed = ""
    if stale is not None and (result is None or result.pdf is None):
        stale.unlink(missing_ok=True)
        removed = f"; removed {stale.name}, which was built from an earlier .tex"
    if result is None:
        return DeriveOutput(tex, None, f"wrote {tex}{removed}{missing}")
    if result.pdf is None:
        return DeriveOutput(
            tex, None, f"wrote {tex}{removed}; pdflatex failed: {'; '.join(result.problems)}"
        )
    note = (
        f" ({len(result.problems)} warnings: {'; '.join(result.problems)})"
        if result.problems
        else ""
    )
    built = out_dir / result.pdf.name
    return DeriveOutput(tex, built, f"wrote {tex} and {built}{note}")
