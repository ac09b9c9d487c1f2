"""Errors with one-line messages that name the parameter and the allowed range."""

from __future__ import annotations

import decimal
import math
import numbers
from decimal import ROUND_CEILING, ROUND_FLOOR, Decimal
from typing import Any

__all__ = [
    "DataError",
    "InadmissibleError",
    "InternalError",
    "MuModelError",
    "OutputError",
    "ParameterError",
    "check_int",
    "finite_real",
    "given",
    "limit_text",
    "listed",
    "real_array",
    "shown",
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


def shown(value: object) -> str:
    """``value`` as ``%g``, or in full where ``%g`` would round it (0.9999999999999999 is not
    shown as the bound 1 it falls short of).

    Examples
    --------
    >>> shown(0.5), shown(0.9999999999999999), shown(1e300), shown("x")
    ('0.5', '0.9999999999999999', '1e+300', "'x'")
    """
    if isinstance(value, (bool, str, bytes)) or getattr(value, "dtype", None) == "bool":
        return repr(value)  # not the number float() would make of it
    try:
        number = float(value)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        return repr(value)
    text = f"{number:g}"
    return text if math.isnan(number) or float(text) == number else repr(number)


def given(value: object, width: int = 60) -> str:
    """``repr(value)`` for a message, cut to ``width`` characters with ``...`` (a long string
    or array keeps the line short).

    Examples
    --------
    >>> given("x" * 100)
    "'xxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxx...'"
    """
    text = repr(value)
    if len(text) <= width:
        return text
    quote = text[-1] if text[-1] in "'\"" else ""
    return text[: width - 3 - len(quote)] + "..." + quote


def limit_text(bound: float, up: bool, digits: int = 6) -> str:
    """``bound`` to ``digits`` significant digits, rounded towards the allowed side (``up``
    for a lower bound, else down), so that the printed bound is itself allowed.

    Examples
    --------
    >>> limit_text(-8.0590556, up=True), limit_text(-8.0590556, up=False)
    ('-8.05905', '-8.05906')
    >>> limit_text(10.0001, up=True, digits=3), limit_text(2.5e-290, up=False, digits=3)
    ('10.1', '2.5e-290')
    >>> limit_text(-0.0, up=True)
    '0'

    """
    if bound == 0 or not math.isfinite(bound):
        return f"{abs(bound) if bound == 0 else bound:g}"  # a bound of 0 is "0", never "-0"
    exact = Decimal(bound)
    step = Decimal(1).scaleb(exact.adjusted() - digits + 1)
    rounded = exact.quantize(step, rounding=ROUND_CEILING if up else ROUND_FLOOR)
    # the text is read back as the nearest double, which among the subnormal numbers may lie
    # on the wrong side of the bound: step on until it does not
    while True:
        text = f"{float(rounded):.{digits}g}"
        if (float(text) >= bound) if up else (float(text) <= bound):
            return text
        rounded += step if up else -step


_REAL = (numbers.Real, decimal.Decimal)
"""Real numbers: a :class:`~decimal.Decimal` is none of :mod:`numbers`' (it does not mix with
floats) but converts to the nearest float, as a Fraction does."""


def finite_real(name: str, value: object) -> float:
    """``value`` as a finite float: a real number (a NumPy scalar or 0-d array too), not a
    bool, a string or an array of several, else a :class:`ParameterError` naming ``name``.

    Examples
    --------
    >>> finite_real("b", -0.1)
    -0.1
    >>> finite_real("b", "0.1")
    Traceback (most recent call last):
    ...
    mumodel.numeric.errors.ParameterError: b must be a number (got '0.1')
    """
    if getattr(value, "ndim", None) == 0 and hasattr(value, "item"):
        value = value.item()
    if isinstance(value, bool) or not isinstance(value, _REAL):
        raise ParameterError(f"{name} must be a number (got {given(value)})")
    try:
        x = float(value)
    except OverflowError:  # an int or a Fraction beyond the floats
        raise ParameterError(
            f"{name} must be a finite number (got {given(value)}, beyond the floats)"
        ) from None
    except ValueError:  # a signalling Decimal NaN
        raise ParameterError(f"{name} must be a finite number (got {given(value)})") from None
    if isinstance(value, decimal.Decimal) and value.is_finite() and not math.isfinite(x):
        raise ParameterError(  # a finite Decimal beyond the floats converts to infinity
            f"{name} must be a finite number (got {given(value)}, beyond the floats)"
        )
    if not math.isfinite(x):
        raise ParameterError(f"{name} must be a finite number (got {shown(x)})")
    return x


def check_int(
    name: str, value: object, minimum: int, maximum: int | None = None, top: str = ""
) -> int:
    """``value`` as an int from ``minimum`` to ``maximum`` (``top``: how to write it; None: no
    bound above): a Python or NumPy integer or a 0-d integer array, not a bool, a float or a
    string, else a :class:`ParameterError` naming ``name``.

    Examples
    --------
    >>> check_int("grains", 3, 1), check_int("seed", 2**70, 0, 2**128 - 1, "2**128 - 1")
    (3, 1180591620717411303424)
    >>> check_int("grains", 2.0, 1, 200)
    Traceback (most recent call last):
    ...
    mumodel.numeric.errors.ParameterError: grains must be an integer from 1 to 200 (got 2.0)
    """
    if getattr(value, "ndim", None) == 0 and hasattr(value, "item"):
        value = value.item()
    span = f">= {minimum}" if maximum is None else f"from {minimum} to {top or maximum}"
    if (
        isinstance(value, bool)
        or not isinstance(value, numbers.Integral)
        or int(value) < minimum
        or (maximum is not None and int(value) > maximum)
    ):
        raise ParameterError(f"{name} must be an integer {span} (got {given(value)})")
    return int(value)


def listed(name: str, value: object, what: str, hint: bool = True) -> list[Any]:
    """``value`` as a list of ``what`` (read once: an iterator too); one string is refused,
    naming ``name``: iterated, its letters would be the items (``hint``: the message shows
    it written as a list, for names).

    Examples
    --------
    >>> listed("formats", ("png",), "names")
    ['png']
    >>> listed("formats", "png", "names")
    Traceback (most recent call last):
    ...
    mumodel.numeric.errors.ParameterError: formats must be a list of names (got 'png': ...)
    """
    if isinstance(value, (str, bytes)):
        write = f": write [{value!r}]" if hint else ""
        raise ParameterError(f"{name} must be a list of {what} (got {value!r}{write})")
    try:
        return list(value)  # type: ignore[call-overload, no-any-return]
    except TypeError:
        raise ParameterError(f"{name} must be a list of {what} (got {given(value)})") from None


def real_array(raw: Any) -> bool:
    """Whether the NumPy array ``raw`` holds real numbers: integers or floats, or objects
    that are all real numbers (Fractions, Decimals), never bools or strings, which NumPy
    would convert to 1.0 and to the number they spell."""
    kind = raw.dtype.kind
    if kind in "iuf":
        return True
    return kind == "O" and all(isinstance(v, _REAL) and not isinstance(v, bool) for v in raw.flat)
