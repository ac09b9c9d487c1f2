"""Symbolic side of mumodel: the mu-model derived from first principles with SymPy.

The derivation is gathered in :class:`~mumodel.symbolic.derivation.Derivation`; each
step is a verified :class:`~mumodel.symbolic.derivation.steps.Step`.  Importing this package is
cheap: no SymPy work happens at import time.
"""

from __future__ import annotations

__all__ = ["Derivation", "Step", "derive"]

from mumodel.symbolic.derivation import Derivation, derive
from mumodel.symbolic.derivation.steps import Step
