"""Errors with one-line messages that name the parameter and the allowed range."""

from __future__ import annotations

__all__ = ["DataError", "InadmissibleError", "MuModelError", "ParameterError"]


class MuModelError(ValueError):
    """Base class: the message is one line, fit to print after ``mumodel: error:``."""


class ParameterError(MuModelError):
    """An input outside the model's domain (names the parameter and the allowed range)."""


class InadmissibleError(MuModelError):
    """A configuration the model cannot hold: a wall or contact in tension (names the grain)."""


class DataError(MuModelError):
    """Input data that cannot be used (names the file, the row and the column)."""
