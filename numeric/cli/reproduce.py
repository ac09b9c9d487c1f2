"""``mumodel reproduce``: the main job, with the paper's parameters built in.

Writes, into one folder (default ``mumodel-output``):

* ``derivation/``: the machine-checked derivation as LaTeX, and PDF when ``pdflatex`` exists
  (``mumodel.symbolic.document.write_document``);
* ``audit/``: the audit of the paper's printed equations and numbers as ``audit.md``,
  ``audit.json``, ``audit.tex`` and ``audit.txt`` (``mumodel.symbolic.audit``);
* ``figures/``: figures 2 to 7, figkj, the envelope, fne and janssen2d-small figures with
  data, parameters and captions (:data:`mumodel.numeric.figures.REPRODUCED`);
* ``SUMMARY.md``: what matched the paper and what did not, and ``summary.json``, the same
  machine-readable.

The folder is built beside the target and moved into place only when every part succeeded
(:func:`mumodel.numeric.io.staged_tree`): output is written completely or not at all.
"""

from __future__ import annotations

import argparse
import os
import re
import shutil
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from mumodel.numeric.cli.common import add_cache_argument, add_quiet_argument, one_line, out_path
from mumodel.numeric.cli.figures import add_format_argument, figure_list
from mumodel.numeric.paper import FIG4, equation_number

__all__ = ["PARTS", "ReproduceResult", "register", "reproduce", "summary_markdown"]

PARTS = ("derivation", "audit", "figures")

ENTRY_FIELDS = ("id", "source", "printed", "derived", "status", "detail")
"""The fields of an audit entry in ``summary.json``."""


@dataclass
class ReproduceResult:
    """What a run wrote (paths relative to the output folder) and what it found."""

    out: Path
    files: list[str] = field(default_factory=list)
    derivation_message: str = ""
    pdf: bool = False
    audit: list[Any] = field(default_factory=list)
    findings: list[Any] = field(default_factory=list)
    captions: dict[str, str] = field(default_factory=dict)
    skipped: list[str] = field(default_factory=list)


def _bullet(origin: str, e: Any) -> str:
    detail = one_line(getattr(e, "detail", ""))
    detail = detail[:1].upper() + detail[1:]
    text = (
        f"- **{one_line(e.id)}** ({one_line(e.source)}; {origin}). Paper: {one_line(e.printed)}. "
        f"Model: {one_line(getattr(e, 'derived', ''))}." + (f" {detail}." if detail else "")
    )
    return text.replace("..", ".")


_SENTENCE_END = re.compile(r"(?<!\beq)(?<!\bSec)(?<!\bFig)(?<!\bRef)(?<!\bvs)\.\s")


def _first_sentence(text: str, limit: int = 320) -> str:
    text = one_line(text)
    m = _SENTENCE_END.search(text)
    if m is not None and m.start() < limit:
        return text[: m.start() + 1]
    return text if len(text) <= limit else text[: limit - 3].rstrip() + "..."


def summary_markdown(res: ReproduceResult) -> str:
    """The Markdown of ``SUMMARY.md``: what matched the paper and what did not.

    The verdicts the figures show are audit entries (:mod:`mumodel.numeric.verdicts`): each
    statement is listed once, from the audit when it ran, else from the figures.
    """
    from mumodel.numeric.figures.data import FigureOptions

    opts = FigureOptions()
    audit_ids = {str(getattr(e, "id", "")) for e in res.audit}
    items: list[tuple[str, Any]] = [("audit", e) for e in res.audit]
    items += [("figures", f) for f in res.findings if f.id not in audit_ids]
    by = {
        s: [t for t in items if getattr(t[1], "status", "") == s]
        for s in ("differs", "agrees", "ambiguous")
    }
    lines = [
        "# mu-model: what matched the paper and what did not",
        "",
        "Paper: K. S. Glavatskiy and V. L. Kulinskii, *mu-model for the statics of dry granular "
        "medium*. Written by `mumodel reproduce` with the paper's printed parameters built in; "
        "no parameter was tuned to match the paper, and each convention is chosen on the "
        "paper's own evidence, stated under Conventions, with the alternatives as options.",
        "",
        f"**{len(by['differs'])} differ, {len(by['agrees'])} agree, {len(by['ambiguous'])} "
        "cannot be decided** (status `ambiguous`; "
        + (
            "audit skipped"
            if "audit" in res.skipped
            else f"{len(res.audit)} audit entries, one per printed equation, number or claim, "
            "so that one cause can show in several"
        )
        + "; "
        + (
            "figures skipped"
            if "figures" in res.skipped
            else f"the figures' captions repeat {len(res.findings)} of these verdicts"
        )
        + ")."
        + _details(res.skipped),
    ]
    lines += ["", "## Did not match", ""]
    lines += [_bullet(*t) for t in by["differs"]] or ["Nothing."]
    lines += ["", "## Matched", ""]
    lines += [
        f"- **{one_line(e.id)}** ({one_line(e.source)}): {_first_sentence(e.derived)}"
        for _, e in by["agrees"]
    ] or ["Nothing."]
    lines += ["", "## Cannot be decided from the paper", ""]  # with the reason: the detail
    lines += [_bullet(*t) for t in by["ambiguous"]] or ["Nothing."]
    lines += ["", "## The full static problem (moment balance)", ""]
    lines += [
        "With an independent tangential force at every contact and the moment balance of every "
        "grain imposed (the paper omits it), summing the balances of the grains above a contact "
        "gives P cos(alpha) + F (1 + sin(alpha)) = (filled mass) g + P_0 cos(alpha) + F_top "
        "(1 + sin(alpha)) whatever the walls carry, so Coulomb's bound F <= mu_max P forces "
        "P >= B_i, linear in the filled mass: **within this model, rigid grains without "
        "rolling resistance cannot saturate**. What does the work is the model's contact law "
        "and geometry: point contacts between circular grains, no rolling resistance, exactly "
        "one wall contact and two neighbour contacts per grain, and no friction from front and "
        "back plates (which real quasi-2D cells have); any rolling resistance R > 0 levels the "
        "minimum off (derivation, section on the full static problem; audit entry "
        "claim:moment).",
    ]
    if "envelope" in res.captions:
        lines += ["", "Envelope figure (`figures/envelope.*`): " + res.captions["envelope"]]
    if "fne" in res.captions:
        lines += ["", "Force network ensemble (`figures/fne.*`): " + res.captions["fne"]]
    if "janssen2d-small" in res.captions:
        lines += ["", "## Poured 2D packings", ""]
        lines += ["`figures/janssen2d-small.*`: " + res.captions["janssen2d-small"]]
    lines += ["", "## Outputs", ""]
    if "derivation" in res.skipped:
        lines.append("- `derivation/`: skipped (`--skip derivation`).")
    else:
        der = [f for f in res.files if f.startswith("derivation/")]
        lines.append(
            "- `derivation/`: "
            + ", ".join(f"`{Path(f).name}`" for f in der)
            + (
                ""
                if res.pdf
                else ". No PDF: no TeX engine (pdflatex) was found or --no-pdf"
                + (f" ({one_line(res.derivation_message)})" if res.derivation_message else "")
                + "."
            )
        )
    if "audit" in res.skipped:
        lines.append("- `audit/`: skipped (`--skip audit`).")
    else:
        aud = [f for f in res.files if f.startswith("audit/")]
        lines.append(
            "- `audit/`: the audit of the printed equations and numbers: "
            + ", ".join(f"`{Path(f).name}`" for f in aud)
            + "."
        )
    if "figures" in res.skipped:
        lines.append("- `figures/`: skipped (`--skip figures`).")
    else:
        exts = sorted({f.split(".", 1)[1] for f in res.files if f.startswith("figures/fig")})
        lines.append(
            f"- `figures/`: {', '.join(sorted(res.captions))}, each as "
            + ", ".join(f"`.{e}`" for e in exts)
            + "; the captions say where the model does not give what the paper describes. "
            f"Options: b sign {opts.b_sign}, apparent mass {opts.convention}, overweight of "
            f"Figs. 6 and 7 from their {opts.overweight_source}s, Fig. 2 seed {opts.seed}; "
            "`mumodel figures --b-sign mirrored` draws the mirrored sign of b (not the paper's)."
        )
    lines.append("- `summary.json`: every entry above, machine-readable.")
    lines += [
        "",
        "## Conventions",
        "",
        "- Grain 0 is on top; contact i joins grains i and i+1 (P[i] = P_{i,i+1}).",
        "- The top contact (-1,0) carries the overweight P_0 as its normal force; its friction "
        "is the bulk mu0 and its angle alpha.",
        "- Forces in mass units (force / g, grams). Apparent mass = the normal force P_{i,i+1} "
        "of the bottom contact of a column of i+1 grains (evidence: the paper's "
        f"{FIG4.overweight:g} g equals the saturation of the normal force, m/(2 sigma vartheta), "
        "to its printed precision; `mumodel figures --apparent vertical` draws the vertical "
        "load instead).",
        "- Symbols beyond the paper's: $P_\\infty = m g/(2\\mu_w\\vartheta)$ the saturation of "
        "the normal force (the recursion's fixed point); $\\lambda_h$ its decay length in "
        "depth and $h$ the depth of a contact; $s$ the factor between the paper's $\\lambda$ "
        "and $\\lambda_h$; $B_i$ the least normal force the moment balance allows at contact "
        f"i; R the rolling resistance (not the silo width $R$ of the paper's eq. "
        f"({equation_number('janss')})); R-hat and "
        "ESS the chains' convergence and effective sample size (`mumodel sample`).",
        "- Audit ids keep the paper's LaTeX labels (`eq:eq3` is the printed eq. "
        f"({equation_number('eq3')})); `mumodel verify --format table` lists every entry in "
        "full.",
        "",
        "## Next",
        "",
        "- `derivation/mu-model-derivation.pdf` derives every result the audit compares with, "
        "each step checked by SymPy, and ends with the audit itself.",
        "- `mumodel check-formula 'LATEX' --against NAME` checks a formula of yours against the "
        "model's; `mumodel solve`, `envelope`, `sample` and `network` compute beyond the paper "
        "(README); `examples/` shows the library from a script or a notebook.",
        "",
    ]
    return "\n".join(lines)


def reproduce(
    out: str | Path = "mumodel-output",
    *,
    skip: Sequence[str] = (),
    pdf: bool | None = None,
    formats: Sequence[str] = ("png", "pdf"),
    only: Sequence[str] | None = None,
    quiet: bool = True,
    cache: bool = True,
) -> ReproduceResult:
    """Run the main job; returns what was written (all of it, or raises and writes nothing).

    ``formats`` are the figures' image formats, ``only`` the figures to draw (names of
    :data:`mumodel.numeric.figures.FIGURES`; all by default). ``quiet=False`` shows a progress
    bar on standard error when it is a terminal; ``cache=False`` computes the audit even when
    the cache folder holds it (:mod:`mumodel.symbolic.audit.cache`).
    """
    from mumodel.numeric.errors import MuModelError
    from mumodel.numeric.formats import AUDIT_FILES
    from mumodel.numeric.io import staged_tree, write_json, write_text
    from mumodel.numeric.pool import call, process_pool, usable_cores
    from mumodel.numeric.progress import progress_bar
    from mumodel.numeric.verdicts import findings

    for s in skip:
        if s not in PARTS:
            raise MuModelError(f"skip must name parts among {', '.join(PARTS)} (got {s!r})")
    parts = [p for p in PARTS if p not in skip]
    want_pdf = shutil.which("pdflatex") is not None if pdf is None else pdf
    res = ReproduceResult(Path(out), skipped=list(skip))
    audit = "audit" in parts or "derivation" in parts  # the document's differences need it
    # the workers compute half of the audit (with two usable cores) and then draw the figures
    # while this process audits and derives
    drawn = "figures" in parts
    split = audit and usable_cores() >= 2
    workers = _workers(drawn, split, only)  # (imports the figures, matplotlib with them,
    # before the workers fork at the first submit: they do not import it again)
    with (
        staged_tree(out) as stage,
        progress_bar(len(parts), "reproduce", quiet) as progress,
        process_pool(workers) as pool,
    ):
        finish_audit = None
        if audit:  # its worker's half first, not behind the figures
            from mumodel.symbolic.audit import render, start_audit

            finish_audit = start_audit(executor=pool if split else None, cache=cache)
        figures = None
        if drawn:  # (matplotlib only when drawing)
            from mumodel.numeric.figures import REPRODUCED, figure_tasks, write_figures
            from mumodel.numeric.figures.data import FigureOptions

            names = list(REPRODUCED if only is None else only)
            figures = figure_tasks(pool, names, FigureOptions(), formats)
        entries: list[Any] = []
        if finish_audit is not None:
            progress.set_description("audit")
            entries = finish_audit()
        if "derivation" in parts:
            from mumodel.symbolic.document import write_document

            progress.set_description("derivation")
            d = write_document(stage / "derivation", pdf=want_pdf)
            # paths relative to the output folder: SUMMARY.md stays true when it is moved
            res.derivation_message = d.message.replace(f"{stage}{os.sep}", "")
            res.pdf = d.pdf is not None
            progress.update()
            if want_pdf and not res.pdf:
                raise MuModelError(f"the derivation PDF was not built: {res.derivation_message}")
        if "audit" in parts:
            res.audit = entries
            adir = stage / "audit"
            adir.mkdir()
            for fmt, name in AUDIT_FILES.items():
                text = str(render(entries, fmt))
                write_text(adir / name, text if text.endswith("\n") else text + "\n")
            progress.update()
        if figures is not None:  # computed here now when there is no pool
            progress.set_description("figures")
            # (the error policy of the workers also where the figures are drawn here)
            paths = call("figures", write_figures, stage / "figures", names, figures)
            res.captions = {
                p.name[: -len(".caption.txt")]: p.read_text("utf-8").strip()
                for p in paths
                if p.name.endswith(".caption.txt")
            }
            res.findings = list(findings())
            progress.update()
        write_json(
            stage / "summary.json",
            {
                "skipped": list(skip),
                "pdf": res.pdf,
                "audit": [_entry_dict(e) for e in res.audit],
                "figures": [f.as_dict() for f in res.findings],
            },
        )
        found = sorted(str(p.relative_to(stage)) for p in stage.rglob("*") if p.is_file())
        res.files = [*found, "SUMMARY.md"]
        write_text(stage / "SUMMARY.md", summary_markdown(res))
    return res


def _workers(drawn: bool, split: bool, only: Sequence[str] | None) -> int:
    """The pool's workers: the usable cores, but no more than the figures (and the audit's
    half) can keep busy."""
    if not drawn:
        return int(split)
    from mumodel.numeric.figures import REPRODUCED
    from mumodel.numeric.pool import default_workers

    return min(default_workers(), len(REPRODUCED if only is None else only) + split)


def _entry_dict(e: Any) -> dict[str, str]:
    return {k: str(getattr(e, k, "")) for k in ENTRY_FIELDS}


def _details(skipped: Sequence[str]) -> str:
    """Where the verdicts are detailed: the files of the parts that ran."""
    files = [f for part, f in (("audit", "`audit/audit.md`"), ("figures", "`figures/*.json`"))
             if part not in skipped]  # fmt: skip
    return f" Details: {' and '.join(files)}." if files else ""


def _skip_list(text: str) -> list[str]:
    items = [s.strip() for s in text.split(",")]
    if not any(items):
        raise argparse.ArgumentTypeError(f"skip must list at least one of {', '.join(PARTS)}")
    if not all(items):
        raise argparse.ArgumentTypeError(f"skip must be names separated by commas (got {text!r})")
    for s in items:
        if s not in PARTS:
            raise argparse.ArgumentTypeError(f"skip must list parts among {', '.join(PARTS)}")
    return list(dict.fromkeys(items))  # each part once, as --figures and --format


def register(sub: Any) -> None:
    p = sub.add_parser(
        "reproduce",
        help="the main job: derivation (.tex/.pdf), audit, figures 2-7, kj, envelope, fne and "
        "janssen2d-small with data, SUMMARY.md and summary.json",
        description="Reproduces the paper with its printed parameters built in: writes the "
        "machine-checked derivation (LaTeX, and PDF when pdflatex exists), the audit of the "
        "paper's equations and numbers, figures 2 to 7, figkj, the envelope, fne and "
        "janssen2d-small figures with CSV/JSON data and captions, and "
        "SUMMARY.md (what matched the paper and what did not). The folder is built beside "
        "--out and moved into place only when everything succeeded.",
    )
    p.add_argument(
        "--out", type=out_path, default="mumodel-output", help="output folder (default %(default)s)"
    )
    p.add_argument(
        "--skip", type=_skip_list, default=[], help="parts to leave out: derivation,audit,figures"
    )
    p.add_argument(
        "--no-pdf", action="store_true", help="no derivation PDF even when pdflatex exists"
    )
    p.add_argument(
        "--figures",
        type=figure_list,
        default=None,
        help="figures to draw, e.g. 4,kj (default: all but janssen2d; as mumodel figures --only)",
    )
    add_format_argument(p)
    add_quiet_argument(p)
    add_cache_argument(p)
    p.set_defaults(handler=run)


def run(args: argparse.Namespace) -> int:
    if args.figures is not None and "figures" in args.skip:
        from mumodel.numeric.errors import ParameterError

        raise ParameterError(
            "--figures names figures to draw and --skip figures draws none: give one"
        )
    res = reproduce(
        args.out,
        skip=args.skip,
        pdf=False if args.no_pdf else None,
        formats=args.format,
        only=args.figures,
        quiet=args.quiet,
        cache=not args.no_cache,
    )
    out = res.out
    print(f"wrote {out}/ ({len(res.files)} files); see {out}/SUMMARY.md")
    for name in res.files:
        print(f"  {name}")
    return 0
