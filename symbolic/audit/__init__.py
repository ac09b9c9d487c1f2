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

from mumodel.symbolic.audit.entries import (
    STATUSES,
    AuditConsistencyError,
    AuditEntry,
    run_audit,
    start_audit,
)
from mumodel.symbolic.audit.report import FORMATS, render

__all__ = [
    "FORMATS",
    "STATUSES",
    "AuditConsistencyError",
    "AuditEntry",
    "render",
    "run_audit",
    "start_audit",
]
