"""Every generated text reads the paper's facts from :mod:`mumodel.numeric.paper`.

In a fresh interpreter the facts are perturbed (every parameter, printed number and the seed)
before anything else is imported; then the figure captions and parameter files, the verdicts
the figures show, the derivation document's own section on the differences and the audit's ensemble
entry are generated.  A value typed in by hand somewhere shows up as the original number; a
value read from the facts module shows up as the perturbed one.  The audit otherwise quotes
the paper's own LaTeX (which is not perturbed), so of the audit only the entry that uses a
fact the paper does not print (the ensemble seed) is checked.
"""

from __future__ import annotations

import json
import re
import subprocess
import sys
import textwrap

import pytest

from mumodel.numeric import paper
from mumodel.numeric.figures import PAPER_FIGURES

# one worker forms the texts (a fresh interpreter, about 6 s) for every test of the module
pytestmark = pytest.mark.xdist_group("paper-facts")

# field -> perturbed value (each changed enough to be told apart, and still admissible)
PERTURBED: dict[str, dict[str, object]] = {
    "FIG4": {
        "grains": 47,
        "mass": 11.0,
        "sigma": 0.26,
        "mu0": 0.64,
        "overweight": 81.3,
        "b": -0.12,
        "c": 0.6,
    },
    "FIG2": {
        "seed": 4242,
        "configs": 90,
        "grains": 47,
        "mass": 11.0,
        "mu_range": (0.62, 0.71),
        "sigma_range": (0.24, 0.28),
    },
    "FIG6": {"stated_saturation": 80.37, "stated_overweight_fig7": 80.88, "b_step": 0.025},
    "FIG5": {"stated_mu_range": (0.54, 0.66)},
    # derived from FIG4 when the facts module is imported (its largest mu and its sigma), so
    # perturbed along with FIG4's mu0 and sigma
    "ENVELOPE": {"mu_max": 0.64, "sigma_max": 0.26},
}

SCRIPT = textwrap.dedent(
    """
    import json, sys
    import mumodel.numeric.paper as paper

    for name, fields in json.loads(sys.argv[1]).items():
        obj = getattr(paper, name)
        for key, value in fields.items():
            object.__setattr__(obj, key, tuple(value) if isinstance(value, list) else value)

    import functools
    import mumodel.numeric.figures.fne_data as fne_data
    from mumodel.numeric.verdicts import findings
    from mumodel.numeric.figures import PAPER_FIGURES, figure_data

    # short chains: the facts the texts print do not depend on the chains' length
    fne_data.RunSpec = functools.partial(fne_data.RunSpec, samples=120)
    from mumodel.symbolic.audit.context import AuditContext
    from mumodel.symbolic.audit.stated_numbers import num_ensemble
    from mumodel.symbolic.derivation import results
    from mumodel.symbolic.document import differences_section
    from mumodel.symbolic.parsing.source import read_paper

    texts = {}
    for fig in PAPER_FIGURES:  # the poured packings show no fact of the paper
        fd = figure_data(fig)
        texts[fig] = fd.title + "\\n" + json.dumps(fd.payload())
    texts["findings"] = json.dumps([f.as_dict() for f in findings()])
    # the results the steps verify, without forming the steps (the numbers are the facts)
    texts["document"] = differences_section(results(), use_audit=False)
    texts["audit-ensemble"] = json.dumps(num_ensemble(AuditContext(read_paper())).as_dict())
    print(json.dumps(texts))
    """
)


def _originals() -> dict[str, str]:
    """Each perturbed fact's original value as text would print it -> the fact's name."""
    out = {}
    for name, fields in PERTURBED.items():
        obj = getattr(paper, name)
        for key in fields:
            value = getattr(obj, key)
            values: tuple[float, ...] = value if isinstance(value, tuple) else (value,)
            for v in values:
                out[f"{v:g}"] = f"{name}.{key}"
    return out


# numbers that coincide with an original fact but are not copies of it, per text, with reason
ALLOWED: dict[str, dict[str, str]] = {
    "fig3": {"0.02": "the smallest wall friction of the k_J curves (Fig3Choices), not the b step"},
    "figkj": {"0.5": "the largest wall friction of the k_J curves (FigKjChoices), not c"},
    "fne": {
        "10": "the top grains the ensemble samples (sampling.measure), not the mass",
        "0.5": "an edge of the histogram of f, not c",
    },
}


@pytest.fixture(scope="module")
def texts() -> dict[str, str]:
    run = subprocess.run(
        [sys.executable, "-c", SCRIPT, json.dumps(PERTURBED)],
        capture_output=True,
        text=True,
        check=False,
        timeout=600,
    )
    assert run.returncode == 0, run.stderr[-3000:]
    out: dict[str, str] = json.loads(run.stdout)
    return out


def test_the_perturbation_reaches_every_text(texts: dict[str, str]) -> None:
    assert "81.3" in texts["fig4"]
    assert "4242" in texts["fig2"]
    assert "seed 4242" in texts["audit-ensemble"]
    assert "81.3" in texts["document"]
    assert "80.37" in texts["fig6"]
    assert "80.88" in texts["fig7"]
    assert "0.54" in texts["findings"]


@pytest.mark.parametrize("name", [*PAPER_FIGURES, "findings", "document"])
def test_no_original_fact_is_left(texts: dict[str, str], name: str) -> None:
    text = texts[name]
    numbers = set(re.findall(r"(?<![\w.])\d+(?:\.\d+)?(?![\d.]*\d)", text))
    left = {
        n: fact
        for n, fact in _originals().items()
        if n in numbers and n not in ALLOWED.get(name, {})
    }
    assert not left, f"{name} still prints the original {left}"


def test_the_audit_prints_the_seed_of_the_facts_module(texts: dict[str, str]) -> None:
    assert f"seed {paper.FIG2.seed}" not in texts["audit-ensemble"]


def test_equation_numbers_are_read_from_the_paper_source() -> None:
    """The printed numbers of the paper, counted by hand in its PDF: the friction law is (2),
    the force balances (3), the closed form (4), lambda (6) and k_J (9)."""
    from mumodel.numeric.paper import EQUATION_NUMBERS, equation_numbers, vendored_paper_path

    assert (EQUATION_NUMBERS["eq1"], EQUATION_NUMBERS["eq2"], EQUATION_NUMBERS["eq3"]) == (2, 3, 4)
    assert (EQUATION_NUMBERS["lambda"], EQUATION_NUMBERS["kj"]) == (6, 9)
    source = vendored_paper_path().read_text("utf-8")
    shifted = source.replace(
        r"\begin{equation}", r"\begin{equation}x\end{equation}" "\n" r"\begin{equation}", 1
    )
    assert equation_numbers(shifted)["kj"] == 10
    assert equation_numbers(source.replace("{equation}", "{equation*}")) == {}


def test_help_texts_cite_printed_equation_numbers() -> None:
    """No command's help names an equation by its LaTeX label (eq. (kj), eq. 3 for eq3)."""
    import re

    from mumodel.numeric.cli import build_parser

    parser = build_parser()
    texts = [parser.format_help()]
    for action in parser._subparsers._group_actions:  # type: ignore[union-attr]
        texts += [p.format_help() for p in action.choices.values()]  # type: ignore[union-attr]
    labels = "|".join(["kj", "lambda", "ph1?", "mui1?", "mu0", "janss", "myjanss", "eq[0-9]"])
    for text in texts:
        assert not re.search(rf"\b[Ee]qs?\. \(?({labels})\b", text), text[:200]
        assert not re.search(r"\b[Ee]q\. [0-9]", text), text[:200]  # printed numbers in parentheses
