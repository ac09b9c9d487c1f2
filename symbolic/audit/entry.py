"""The record of one audit finding, its statuses, and the errors computing an entry can raise.

>>> AuditEntry("eq:x", "eq. (x)", "$a$", "$a$", "agrees", "identity").status
'agrees'
"""

from __future__ import annotations

from mumodel.numeric.comparison import STATUSES, Comparison, ConsistencyError

__all__ = ["STATUSES", "AuditConsistencyError", "AuditEntry"]

AuditConsistencyError = ConsistencyError
"""Two of the package's own computations of the same quantity disagree (a package bug)."""

AuditEntry = Comparison
"""An audit entry is a :class:`~mumodel.numeric.comparison.Comparison` (the verdicts the
figures show, :mod:`mumodel.numeric.verdicts`, are audit entries)."""


class MissingError(Exception):
    """A statement the entry needs could not be found or read in the paper."""
