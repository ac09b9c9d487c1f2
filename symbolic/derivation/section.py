"""A section of the derivation: its title, its introduction and the builders of its steps.

>>> from mumodel.symbolic.derivation.sections import SECTIONS
>>> SECTIONS[0].title
'Geometry and contact forces'
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

from mumodel.symbolic.derivation.steps import Step

__all__ = ["Builder", "Section"]

Builder = Callable[[], "Step | list[Step]"]


@dataclass(frozen=True)
class Section:
    """One section of the derivation document.

    Attributes
    ----------
    key : str
        Identifier (``"closed_form"``).
    title : str
        Section title (LaTeX).
    label : str
        LaTeX label of the section (``"sec:closed"``).
    introduction : str
        The paragraph that opens the section (LaTeX).
    builders : tuple of callables
        Each returns one verified :class:`Step` or a list of them, in document order.
    """

    key: str
    title: str
    label: str
    introduction: str
    builders: Sequence[Builder]

    def build(self) -> list[Step]:
        """Run the builders: every step is verified before it is returned."""
        steps: list[Step] = []
        for build in self.builders:
            out = build()
            steps.extend(out if isinstance(out, list) else [out])
        return steps
