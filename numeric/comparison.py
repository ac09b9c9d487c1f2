"""One comparison of the paper with the model, and the rules both the audit and the figures use.

A :class:`Comparison` records a statement of the paper (``printed``), what the model gives
(``derived``), a status and the evidence.  The audit (:mod:`mumodel.symbolic.audit`) and the
figures read the verdicts of :mod:`mumodel.numeric.verdicts`, which the audit also reports; printed
numbers are judged by one rule, :func:`agrees_at_printed_precision`.

Examples
--------
>>> c = Comparison("num:x", "Sec. 2.2", "80.8 g", "80.812 g", "agrees", "rounds to it")
>>> c.status, c.as_dict()["derived"]
('agrees', '80.812 g')
>>> agrees_at_printed_precision(80.812, "80.8"), agrees_at_printed_precision(80.812, "80.83")
(True, False)
>>> interior_maxima([1.0, 3.0, 2.0, 2.5, 2.5, 1.0])
[1, 3]
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import asdict, dataclass

__all__ = [
    "STATUSES",
    "Comparison",
    "ConsistencyError",
    "agrees_at_printed_precision",
    "decimals",
    "fixed",
    "interior_maxima",
    "sig",
]

STATUSES = ("agrees", "differs", "ambiguous")
"""``agrees``: the model gives what the paper prints; ``differs``: it does not; ``ambiguous``:
the paper's statement is not precise enough to decide."""


@dataclass(frozen=True)
class Comparison:
    """One statement of the paper against the model.

    Attributes
    ----------
    id : str
        Stable identifier, e.g. ``"eq:ph"``, ``"num:overweight-80.8"``, ``"claim:pascal"``.
    source : str
        Where in the paper: ``"eq. (5)"``, ``"caption of Fig. 6"``, ``"Sec. 2.2"``.
    printed : str
        What the paper prints (LaTeX in ``$...$`` or plain text).
    derived : str
        What the model gives (LaTeX in ``$...$`` or plain text).
    status : str
        One of :data:`STATUSES`.
    detail : str
        The evidence: the check that was made, the corrected form, a counterexample, or the
        numbers on both sides.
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

    def as_dict(self) -> dict[str, str]:
        """JSON-friendly, in field order."""
        return asdict(self)


class ConsistencyError(RuntimeError):
    """Two of the package's own computations of the same quantity disagree (a package bug)."""


def sig(x: float, digits: int = 4) -> str:
    """``x`` to ``digits`` significant digits, as the comparisons print numbers.

    >>> sig(80.8123), fixed(80.8123, 3)
    ('80.81', '80.812')
    """
    return f"{x:.{digits}g}"


def fixed(x: float, places: int = 2) -> str:
    """``x`` with ``places`` decimals."""
    return f"{x:.{places}f}"


def decimals(printed: str | float) -> int:
    """Number of decimals of a printed number (``"80.32"`` -> 2, ``"50"`` -> 0).

    >>> decimals("80.32"), decimals(80.8), decimals("50")
    (2, 1, 0)
    """
    text = printed if isinstance(printed, str) else repr(float(printed)).removesuffix(".0")
    return len(text.split(".")[1]) if "." in text else 0


def agrees_at_printed_precision(value: float, printed: str | float) -> bool:
    """``value`` rounds to the printed number: within half a unit of its last printed digit.

    ``printed`` is the paper's text (``"80.8"``) or the number as the paper states it; a
    float is read at its shortest representation, so ``80.8`` has one decimal.
    """
    p = float(printed)
    return abs(value - p) <= 0.5 * 10.0 ** (-decimals(printed)) + 1e-12


def interior_maxima(values: Sequence[float]) -> list[int]:
    """Indices ``j`` (neither first nor last) with ``v[j-1] < v[j] >= v[j+1]``."""
    return [
        j
        for j in range(1, len(values) - 1)
        if values[j] > values[j - 1] and values[j] >= values[j + 1]
    ]
