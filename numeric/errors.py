"""Errors with one-line messages that name the parameter and the allowed range."""

from __future__ import annotations

__all__ = [
    "DataError",
    "InadmissibleError",
    "InternalError",
    "MuModelError",
    "OutputError",
    "ParameterError",
]


class MuModelError(ValueError):
    """Base class: the message is one line, fit to print after ``mumodel: error:``."""


class ParameterError(MuModelError):
    """An input outside the model's domain (names the parameter and the allowed range)."""


class InadmissibleError(MuModelError):
    """A configuration the model cannot hold: a wall or contact in tension (names the grain)."""


class DataError(MuModelError):
    """Input data that cannot be used (names the file, the row and the column)."""


class OutputError(MuModelError):
    """Writing the output failed or would lose a file (exit status 74, ``EX_IOERR``)."""


class InternalError(MuModelError):
    """A result the package cannot print, e.g. a non-finite number (exit status 70)."""
