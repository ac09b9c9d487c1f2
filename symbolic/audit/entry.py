"""The record of one audit finding, its statuses, and the errors computing an entry can raise.

>>> AuditEntry("eq:x", "eq. (x)", "$a$", "$a$", "agrees", "identity").status
'agrees'
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["STATUSES", "AuditConsistencyError", "AuditEntry"]

STATUSES = ("agrees", "differs", "ambiguous")


class AuditConsistencyError(RuntimeError):
    """Two of the package's own computations of the same quantity disagree (a package bug)."""


@dataclass(frozen=True)
class AuditEntry:
    """One finding of the audit.

    Attributes
    ----------
    id : str
        Stable identifier, e.g. ``"eq:ph"``, ``"num:overweight-80.8"``, ``"claim:pascal"``.
    source : str
        Where in the paper: ``"eq. (ph)"``, ``"caption of Fig. 6"``, ``"Sec. 2.2"``.
    printed : str
        What the paper prints (LaTeX in ``$...$`` or plain text).
    derived : str
        What the model gives (LaTeX in ``$...$`` or plain text).
    status : str
        ``"agrees"``, ``"differs"`` or ``"ambiguous"``.
    detail : str
        The evidence: the check that was made, the corrected form, a counterexample, or the
        numbers on both sides (plain text with inline ``$...$``).
    """

    id: str
    source: str
    printed: str
    derived: str
    status: str
    detail: str

    def __post_init__(self) -> None:
        if self.status not in STATUSES:
            raise ValueError(f"status must be one of {STATUSES} (got {self.status!r})")


class _MissingError(Exception):
    """A statement the entry needs could not be found or read in the paper."""
