"""The audit entries: each printed equation, number and claim against what the model gives.

Every entry is computed when the audit runs: the printed side is parsed from the paper's
source (:mod:`~mumodel.symbolic.parsing.source`, :mod:`~mumodel.symbolic.parsing.safeparse`), the
derived side comes from the derivation (:func:`mumodel.symbolic.derive`) and from the numeric
solvers (:func:`mumodel.numeric.solvers.solve`).  The entries are kept for the rest of the
process and, when asked (``cache=True``, as the commands do), on disk for the next run
(:mod:`~mumodel.symbolic.audit.cache`).

Statuses: ``agrees``; ``differs`` (the printed paper is inconsistent with the model or with
itself -- the detail shows why); ``ambiguous`` (the paper leaves a convention open, states an
approximation, or a statement could not be read -- the detail shows both computations).

The entries are built in :mod:`~mumodel.symbolic.audit.equations` (the discrete model's
equations), :mod:`~mumodel.symbolic.audit.janssen` (the continuum equations),
:mod:`~mumodel.symbolic.audit.stated_numbers` and :mod:`~mumodel.symbolic.audit.claims`; this
module assembles them in the paper's order.

Where two of the package's own code paths compute the same quantity, they are compared; a
disagreement raises :class:`AuditConsistencyError` (``mumodel verify`` then exits 1).
"""

from __future__ import annotations

import functools
import itertools
from collections.abc import Callable, Sequence
from concurrent.futures import Executor, Future
from pathlib import Path
from typing import Any

from mumodel.numeric.errors import InadmissibleError, ParameterError, given
from mumodel.numeric.paper import stated_number_id
from mumodel.numeric.pool import call, result, run
from mumodel.numeric.verdicts import fig4_maximum, no_overweight_same
from mumodel.symbolic.audit import cache as disk
from mumodel.symbolic.audit.claims import (
    claim_fig6,
    claim_flat,
    claim_pascal,
    claim_tan,
    claim_universal,
    moment_claim,
)
from mumodel.symbolic.audit.context import AuditContext
from mumodel.symbolic.audit.entry import STATUSES, AuditConsistencyError, AuditEntry, MissingError
from mumodel.symbolic.audit.equations import eq1, eq2, eq3, eq_mu0, eq_mui
from mumodel.symbolic.audit.janssen import (
    eq_janss,
    eq_kj,
    eq_kj_length,
    eq_lambda,
    eq_myjanss,
    eq_ph,
    eq_ph1,
)
from mumodel.symbolic.audit.stated_numbers import (
    num_ensemble,
    num_fig5,
    num_fig6_fig7,
    num_overweight,
)
from mumodel.symbolic.derivation.checks import VerificationError
from mumodel.symbolic.model.equilibrium import moment_balance
from mumodel.symbolic.parsing.safeparse import load_parser
from mumodel.symbolic.parsing.source import Paper, read_paper
from mumodel.symbolic.symbols import i

__all__ = ["STATUSES", "AuditConsistencyError", "AuditEntry", "run_audit", "start_audit"]


def _failed(entry_id: str, source: str, why: str) -> AuditEntry:
    return AuditEntry(entry_id, source, "(not read)", "(not computed)", "ambiguous", why)


def run_audit(
    paper: Path | None = None, *, executor: Executor | None = None, cache: bool = False
) -> list[AuditEntry]:
    """Audit the paper (default: the vendored copy) against the model.

    Parameters
    ----------
    paper : pathlib.Path, optional
        A LaTeX source of the paper; the vendored copy of ``mu-model.tex`` by default.
    executor : concurrent.futures.Executor, optional
        Without one (default) every entry is computed here; with one, about half of them are
        computed by a worker of it at the same time (:mod:`mumodel.numeric.pool`).  The
        entries are the same either way, and an unexpected error is the same
        :class:`~mumodel.numeric.errors.InternalError` whichever process meets it.
    cache : bool, optional
        Read the entries from the cache folder when an earlier run of the same code on the same
        paper left them there, and leave them there after computing them
        (:mod:`~mumodel.symbolic.audit.cache`); off by default.

    Returns
    -------
    list of AuditEntry
        Equations in the paper's order, then stated numbers, then claims.

    Raises
    ------
    AuditConsistencyError
        If two of the package's own computations of the same quantity disagree.

    Notes
    -----
    The entries of a paper are computed once per process and reused for the same source text
    (keyed by its SHA-256): ``mumodel reproduce`` writes the audit and the derivation
    document's section on the differences from one run.
    """
    return start_audit(paper, executor=executor, cache=cache)()


def start_audit(
    paper: Path | None = None, *, executor: Executor | None = None, cache: bool = False
) -> Callable[[], list[AuditEntry]]:
    """:func:`run_audit` in two steps: with an executor its worker's half is submitted now,
    and the call returned computes the rest here and returns the entries.

    A caller that gives the same executor more work submits it after this, so that the
    audit's half does not wait behind it.
    """
    if not isinstance(cache, bool):
        raise ParameterError(f"cache must be True or False (got {given(cache)})")
    source = read_paper(paper)
    if source.sha256 not in _RUNS and cache:
        kept = disk.load(source.sha256)
        if kept is not None:
            _RUNS[source.sha256] = tuple(kept)
    other = None
    if source.sha256 not in _RUNS and executor is not None:
        load_parser()  # both halves with the parser loaded here
        other = run(executor, "audit", _audit_part, source, _OTHER)
    return functools.partial(_finish, source, other, cache)


def _finish(source: Paper, other: Future[Any] | None, cache: bool) -> list[AuditEntry]:
    """The entries: this process's half (all without ``other``) and the other's."""
    if source.sha256 not in _RUNS:
        if other is None:  # the error policy of a worker's half (numeric/pool.py)
            halves = [call("audit", _audit_part, source, None)]
        else:
            halves = [call("audit", _audit_part, source, _HERE), result(other, "audit")]
        parts = []
        for kind, got in halves:
            if kind == "inconsistent":
                raise AuditConsistencyError(str(got))
            if kind == "unverified":
                raise VerificationError(str(got))
            parts.extend(got)
        parts.sort(key=lambda part: part[0])
        _RUNS[source.sha256] = tuple(e for _, entries in parts for e in entries)
        if cache:
            disk.store(source.sha256, _RUNS[source.sha256])
    return list(_RUNS[source.sha256])


_RUNS: dict[str, tuple[AuditEntry, ...]] = {}

_HERE, _OTHER = 0, 1
"""The two halves of the entries when the audit runs in two processes (the calling process
keeps the closed form, which the derivation reuses)."""


def _audit_part(source: Paper, part: int | None) -> tuple[str, Any]:
    """The entries of one half, or the message of an inconsistency (raised by the parent
    with its class: these are not one-line user errors)."""
    try:
        return "entries", _audit(source, part)
    except AuditConsistencyError as exc:
        return "inconsistent", str(exc)
    except VerificationError as exc:
        return "unverified", str(exc)


def _audit(source: Paper, part: int | None = None) -> list[tuple[int, list[AuditEntry]]]:
    """The entries, numbered by their place in the audit, of one half (all by default)."""
    ctx = AuditContext(source)
    out: list[tuple[int, list[AuditEntry]]] = []
    places = itertools.count()

    def add(ids: Sequence[str], source: str, build: Callable[[], Any], half: int = _HERE) -> Any:
        place = next(places)
        if part is not None and half != part:
            return None
        extra = None
        try:
            got = build()
        except (MissingError, InadmissibleError) as exc:
            out.append((place, [_failed(entry_id, source, str(exc)) for entry_id in ids]))
            return None
        if isinstance(got, tuple):
            got, extra = got
        produced = got if isinstance(got, list) else [got]
        by_id = {e.id: e for e in produced}
        entries = [
            by_id.pop(entry_id)
            if entry_id in by_id
            else _failed(entry_id, source, f"the statement for {entry_id} was not found")
            for entry_id in ids
        ]
        if by_id:
            raise AuditConsistencyError(f"unexpected audit entries {sorted(by_id)}")
        out.append((place, entries))
        return extra

    add(["eq:janss"], "eq. (1)", lambda: eq_janss(ctx), _OTHER)
    add(["eq:eq1"], "eq. (2)", lambda: eq1(ctx))
    add(
        ["eq:eq2.vartheta", "eq:eq2.theta", "eq:eq2.1", "eq:eq2.2"],
        "eq. (3)",
        lambda: eq2(ctx),
    )
    add(["eq:eq3", "eq:eq3.T", "eq:eq3.eta"], "eq. (4)", lambda: eq3(ctx))
    add(["eq:ph", "eq:ph.saturation"], "eq. (5)", lambda: eq_ph(ctx), _OTHER)
    add(
        ["eq:lambda.eta", "eq:lambda.vartheta", "eq:lambda.zeta", "eq:lambda", "eq:lambda.htilde"],
        "eq. (6)",
        lambda: eq_lambda(ctx),
        _OTHER,
    )
    add(["eq:ph1"], "eq. (7)", lambda: eq_ph1(ctx), _OTHER)
    length = add(["eq:myjanss"], "eq. (8)", lambda: eq_myjanss(ctx))
    add(["eq:kj"], "eq. (9)", lambda: eq_kj(ctx, length))
    add(["eq:kj.length"], "eq. (9)", lambda: eq_kj_length(ctx), _OTHER)
    add(["eq:mui", "eq:mui1"], "eqs. (10), (12)", lambda: eq_mui(ctx))
    add(["eq:mu0"], "eq. (11)", lambda: eq_mu0(ctx))
    add(["num:fig2-ensemble"], "Sec. 2 and Fig. 2", lambda: num_ensemble(ctx))
    add(
        [stated_number_id("overweight"), "num:fig4-parameters"],
        "Sec. 2.2 and Fig. 4",
        lambda: num_overweight(ctx),
    )
    add(
        [stated_number_id("fig6"), stated_number_id("fig7")],
        "captions of Figs. 6 and 7",
        lambda: num_fig6_fig7(ctx),
    )
    add(["num:fig5-mu-range"], "Sec. 3.1", lambda: num_fig5(ctx))
    add(["claim:pascal"], "Sec. 2", lambda: claim_pascal(ctx))
    add(["claim:tan-alpha-mu"], "Sec. 2.1", lambda: claim_tan(ctx))
    add(["claim:flat-overweight"], "Sec. 2.2", lambda: claim_flat(ctx))
    add(["claim:fig4-maximum"], "Sec. 2.2", lambda: fig4_maximum(ctx.fig4))
    add(["claim:fig6-family"], "Figs. 6 and 7", lambda: claim_fig6(ctx))
    add(["claim:no-universal-curve"], "Sec. 3.2", lambda: claim_universal(ctx))
    add(["claim:no-overweight-same"], "Sec. 3.1", lambda: no_overweight_same(ctx.fig4))
    add(["claim:moment"], "Sec. 1", lambda: moment_claim(ctx, moment_balance(i)), _OTHER)
    return out
