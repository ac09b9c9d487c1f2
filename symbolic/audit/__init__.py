"""Audit of the printed paper against the model, entry by entry (``mumodel verify``).

>>> from mumodel.symbolic.audit import AuditEntry, render
>>> e = AuditEntry("eq:x", "eq. (x)", "$a$", "$a$", "agrees", "identity")
>>> print(render([e], "json"))  # doctest: +NORMALIZE_WHITESPACE
[
  {
    "id": "eq:x",
    "source": "eq. (x)",
    "printed": "$a$",
    "derived": "$a$",
    "status": "agrees",
    "detail": "identity"
  }
]

:func:`run_audit` reads the paper (by default the copy vendored in this package) and computes
every entry; :func:`render` writes the entries as ``table``, ``json``, ``tex`` or ``markdown``.
"""

from __future__ import annotations

from pathlib import Path

from mumodel.numeric.formats import AUDIT_FORMATS
from mumodel.symbolic.audit.entries import STATUSES, AuditConsistencyError, AuditEntry

__all__ = ["FORMATS", "STATUSES", "AuditConsistencyError", "AuditEntry", "render", "run_audit"]

FORMATS = AUDIT_FORMATS


def run_audit(paper: Path | None = None) -> list[AuditEntry]:
    """Audit ``paper`` (default: the vendored ``mu-model.tex``); see :mod:`.entries`."""
    from mumodel.symbolic.audit.entries import run_audit as _run

    return _run(paper)


def render(entries: list[AuditEntry], fmt: str) -> str:
    """Render audit entries as ``table``, ``json``, ``tex`` or ``markdown``; see :mod:`.report`."""
    from mumodel.symbolic.audit.report import render as _render

    return _render(entries, fmt)
