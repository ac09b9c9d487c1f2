"""Results a notebook shows and keeps: read-only arrays and short reprs.

A frozen dataclass keeps its fields, not the contents of its arrays: :func:`freeze_arrays`
makes every array field a read-only view, so neither a caller nor a later computation can
change a validated packing or a computed result in place (the caller's own arrays keep their
flags).  :func:`short_repr` is the ``__repr__`` of the result classes: a notebook cell that
ends in a result of 10 000 grains shows its shapes, not 10 000 numbers.

Examples
--------
>>> from dataclasses import dataclass
>>> import numpy as np
>>> @dataclass(frozen=True)
... class Demo:
...     a: np.ndarray
...     name: str = "x"
...     __repr__ = short_repr
...     def __post_init__(self) -> None:
...         freeze_arrays(self)
>>> d = Demo(np.zeros((3, 1000)))
>>> d
Demo(a=<array 3x1000 float64>, name='x')
>>> d.a.flags.writeable
False
>>> Demo(np.arange(3.0))
Demo(a=[0.0, 1.0, 2.0], name='x')
"""

from __future__ import annotations

import dataclasses
from typing import Any, TypeVar

import numpy as np

__all__ = ["FrozenArrays", "freeze_arrays", "read_only", "restore_frozen", "short_repr"]

T = TypeVar("T")

SHOWN_VALUES = 6
"""Arrays and sequences of at most this many elements are shown whole."""

TEXT_MAX = 80
"""Longest repr of one field shown; longer ones are cut with ``...``."""


def freeze_arrays(obj: Any) -> None:
    """Replace every NumPy array field of the dataclass ``obj`` by a read-only view of it
    (for ``__post_init__``; frozen dataclasses included)."""
    for f in dataclasses.fields(obj):
        value = getattr(obj, f.name)
        if isinstance(value, np.ndarray) and value.flags.writeable:
            object.__setattr__(obj, f.name, read_only(value))


def read_only(value: T) -> T:
    """``value`` with every NumPy array in it (itself, or the items of a tuple) as a read-only
    view: for a result's derived arrays, cached as its fields are kept."""
    if isinstance(value, tuple):
        return tuple(read_only(v) for v in value)  # type: ignore[return-value]
    if isinstance(value, np.ndarray) and value.flags.writeable:
        view = value.view()
        view.setflags(write=False)
        return view
    return value


def restore_frozen(obj: Any, state: dict[str, Any]) -> None:
    """``__setstate__`` of a class whose arrays :func:`freeze_arrays` froze: unpickling does
    not call ``__post_init__``, and pickle protocols before 5 give the arrays back writeable."""
    obj.__dict__.update({k: read_only(v) for k, v in state.items()})  # derived ones too
    freeze_arrays(obj)


class FrozenArrays:
    """Base of a frozen dataclass whose array fields are read-only views of its own, also
    after unpickling (a result read in a notebook, or sent to a worker, is not edited in
    place), and whose repr is :func:`short_repr`.  A subclass with a ``__post_init__`` of its
    own calls :func:`freeze_arrays`."""

    __setstate__ = restore_frozen

    def __init_subclass__(cls, **kwargs: Any) -> None:
        super().__init_subclass__(**kwargs)
        # set on the class before @dataclass sees it, which then keeps a __repr__ the class
        # defines instead of writing one that prints every number of every array
        if "__repr__" not in cls.__dict__:
            cls.__repr__ = short_repr  # type: ignore[method-assign]

    def __post_init__(self) -> None:
        freeze_arrays(self)


def _short(value: Any) -> str:
    if isinstance(value, np.ndarray):
        if value.size <= SHOWN_VALUES:
            return repr(value.tolist())
        return f"<array {'x'.join(map(str, value.shape))} {value.dtype}>"
    if isinstance(value, (list, tuple)) and len(value) > SHOWN_VALUES:
        return f"<{type(value).__name__} of {len(value)}>"
    if isinstance(value, dict) and len(value) > SHOWN_VALUES:
        return f"<dict of {len(value)} keys>"
    text = repr(value)
    return text if len(text) <= TEXT_MAX else text[: TEXT_MAX - 3] + "..."


def short_repr(obj: Any) -> str:
    """``Name(field=value, ...)`` of the dataclass ``obj`` with its fields that have
    ``repr=True``: small arrays and sequences whole, larger ones by their shape or length
    (an object that is no dataclass: ``object.__repr__``)."""
    if not dataclasses.is_dataclass(obj):
        return object.__repr__(obj)
    parts = [f"{f.name}={_short(getattr(obj, f.name))}" for f in dataclasses.fields(obj) if f.repr]
    return f"{type(obj).__name__}({', '.join(parts)})"
