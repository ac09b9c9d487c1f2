"""Progress bars on standard error (tqdm), only when standard error is a terminal.

Standard output carries results only: progress never goes there.  ``quiet`` (the commands'
``--quiet``) silences it, and so does a standard error that is a file or a pipe, unless the
bar is asked for ``always`` (the ensemble's ``--progress always``).

Examples
--------
>>> with progress_bar(2, "work", quiet=True) as bar:
...     bar.update()
...     bar.set_description("more")
...     bar.update()
"""

from __future__ import annotations

import contextlib
import sys
from collections.abc import Iterator
from typing import Any, Protocol

__all__ = ["Progress", "progress_bar", "tqdm_bar", "wanted"]


class Progress(Protocol):
    """What the writers call on a bar; ``n`` is the count so far (0 on the silent one)."""

    n: int

    def update(self, n: int = 1) -> Any: ...

    def set_description(self, desc: str | None = None, refresh: bool = True) -> Any: ...


class _Silent:
    n = 0

    def update(self, n: int = 1) -> None:
        return None

    def set_description(self, desc: str | None = None, refresh: bool = True) -> None:
        return None


def wanted(quiet: bool) -> bool:
    """Whether to show progress: not ``quiet`` and standard error is a terminal."""
    if quiet or sys.stderr is None:
        return False
    try:
        return bool(sys.stderr.isatty())
    except (AttributeError, ValueError):
        return False


def tqdm_bar(**options: Any) -> Any:
    """A ``tqdm`` bar made with ``options``, without tqdm's monitor thread.

    tqdm starts a thread that watches its bars unless ``tqdm.monitor_interval`` is 0; a
    running thread makes forking unsafe (:mod:`mumodel.numeric.pool`), and the ensemble
    and ``reproduce`` fork while a bar is shown.  (tqdm is imported here, when a bar is
    shown: it costs start-up time.)
    """
    from tqdm import tqdm

    tqdm.monitor_interval = 0
    return tqdm(**options)


@contextlib.contextmanager
def progress_bar(
    total: int, desc: str, quiet: bool = False, *, always: bool = False, **options: Any
) -> Iterator[Progress]:
    """A tqdm bar of ``total`` steps on standard error, or a silent stand-in.

    Shown when :func:`wanted`, or with ``always`` on any standard error (unless ``quiet``).
    ``options`` go to tqdm: by default the bar counts parts and is removed when it ends; the
    ensemble keeps its bar and shows it only after ``delay`` seconds.
    """
    if quiet or not (always or wanted(quiet)):
        yield _Silent()
        return
    options = {"leave": False, "unit": "part", **options}
    bar = tqdm_bar(total=total, desc=desc, file=sys.stderr, **options)
    try:
        yield bar
    finally:
        bar.close()
