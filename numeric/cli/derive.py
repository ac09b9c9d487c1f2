"""``mumodel derive``: write the machine-checked LaTeX derivation (and its PDF)."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

from mumodel.numeric.cli.common import add_cache_argument, add_quiet_argument, one_line, out_path

__all__ = ["register", "run"]


def register(sub: Any) -> None:
    p = sub.add_parser(
        "derive",
        help="write the machine-checked LaTeX derivation of the model",
        description="Derive the mu-model with SymPy, verify every displayed equation, and "
        "write mu-model-derivation.tex to --out. With --pdf also compile it with pdflatex "
        "(twice); without a TeX engine the .tex is still written, the command says how to "
        "install one on standard error and exits with status 1. A PDF left from an earlier .tex is "
        "removed when no new PDF replaces it. An unwritable --out fails before any work.",
    )
    p.add_argument(
        "--out", type=out_path, default="derivations", help="output folder (default: derivations)"
    )
    p.add_argument("--pdf", action="store_true", help="also compile the PDF with pdflatex")
    p.add_argument(
        "--mul",
        choices=("juxtaposition", "cdot"),
        default="juxtaposition",
        help="products as 'm g' (default) or 'm \\cdot g'",
    )
    add_quiet_argument(p)
    add_cache_argument(p)
    p.set_defaults(handler=run)


def run(args: argparse.Namespace) -> int:
    from mumodel.numeric.errors import OutputError, ParameterError
    from mumodel.numeric.io import check_folder
    from mumodel.numeric.pool import process_pool, usable_cores
    from mumodel.symbolic.audit import run_audit
    from mumodel.symbolic.derivation.checks import VerificationError
    from mumodel.symbolic.document import TEX_NAME, write_document
    from mumodel.symbolic.latex.config import LatexConfig

    out = Path(args.out)
    check_folder(out)  # before the seconds of derivation: can files be created there at all?
    for name in (TEX_NAME, Path(TEX_NAME).stem + ".pdf"):
        if (out / name).is_dir():
            raise ParameterError(f"--out: {out / name} is a folder, where derive writes a file")

    try:
        # the document's section on the differences is the audit's: half of it on a second core
        with process_pool(1 if usable_cores() >= 2 else 0) as pool:
            run_audit(executor=pool, cache=not args.no_cache)
        result = write_document(
            out,
            pdf=args.pdf,
            config=LatexConfig(mul_symbol=args.mul),
            quiet=args.quiet,
            option="--out",
        )
    except VerificationError as exc:
        print(f"mumodel: error: {one_line(str(exc))}", file=sys.stderr)
        return 1
    except OSError as exc:
        raise OutputError(f"--out {out} cannot be written: {exc.strerror or exc}") from None
    if args.pdf and result.pdf is None:
        print(f"mumodel: error: {one_line(result.message)}", file=sys.stderr)
        return 1
    print(result.message)
    return 0
