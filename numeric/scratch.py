"""Scratch folders: where a command keeps what it writes until it moves it into place.

A scratch folder is made by :func:`tempfile.mkdtemp` inside the folder of its target (so that
:func:`os.replace` into place stays on one file system) and holds a marker file,
:data:`MARKER`, that records that this program made it, for which process, in which role and
for which target.  A folder is taken for a scratch folder only when it holds that marker, so a
user's files are never touched, whatever their names (``.fit.png.2024-01-05.bak``,
``.mumodel-stage-1999-mine/``).  A run killed before it could clean up (SIGKILL) leaves its
scratch folder behind; the next run that writes into the same folder removes those whose
process is gone (:func:`sweep`), except a previous output a killed run had put aside, which
:func:`mumodel.numeric.io.staged_tree` puts back.

Examples
--------
>>> import pathlib, tempfile
>>> parent = pathlib.Path(tempfile.mkdtemp())
>>> with held(parent, "file", "fit.png") as folder:
...     owner(folder)["role"], owner(parent) is None
('file', True)
>>> list(parent.iterdir())
[]
"""

from __future__ import annotations

import contextlib
import json
import os
import shutil
import tempfile
from collections.abc import Iterator
from pathlib import Path
from typing import Any

from mumodel.numeric.interrupt import deferred

__all__ = ["MARKER", "PREFIX", "ROLES", "discard", "held", "make", "owner", "stale", "sweep"]

PREFIX = ".mumodel-scratch-"
"""Start of every scratch folder's name (the name alone identifies nothing: the marker does)."""

MARKER = ".mumodel-scratch"
"""The marker file inside a scratch folder: one JSON line, ``program``, ``pid``, ``role``,
``target``."""

ROLES = ("file", "stage", "build", "aside", "tex")
"""``file``: one file being written (:func:`~mumodel.numeric.io.atomic_path`); ``stage``: the
files of a command (``staged_files``); ``build``: a whole output tree (``staged_tree``);
``aside``: a previous output moved aside during the final swap; ``tex``: pdflatex's work."""

_PROGRAM = "mumodel"
_MARKER_MAX = 4096


def make(parent: Path, role: str, target: str = "") -> Path:
    """A new scratch folder in ``parent`` for ``role`` (one of :data:`ROLES`) and ``target``
    (the name of what it is for), with its marker; a stop meanwhile leaves nothing."""
    if role not in ROLES:
        raise ValueError(f"role must be one of {ROLES} (got {role!r})")
    record = {"program": _PROGRAM, "pid": os.getpid(), "role": role, "target": target}
    folder: Path | None = None
    try:
        with deferred():
            folder = Path(tempfile.mkdtemp(prefix=PREFIX, dir=parent))
            (folder / MARKER).write_text(json.dumps(record) + "\n", "utf-8")
    except BaseException:
        if folder is not None:
            discard(folder)
        raise
    return folder


@contextlib.contextmanager
def held(parent: Path, role: str, target: str = "") -> Iterator[Path]:
    """A scratch folder (:func:`make`) for the block, removed when it ends; the scratch
    folders that dead processes left in ``parent`` are swept first."""
    sweep(parent)
    folder = make(parent, role, target)
    try:
        yield folder
    finally:
        discard(folder)


def owner(folder: Path) -> dict[str, Any] | None:
    """The marker's record when ``folder`` is a scratch folder of this program (a real folder,
    not a link, with a marker file this program wrote), else ``None``."""
    marker = folder / MARKER
    if folder.is_symlink() or marker.is_symlink() or not marker.is_file():
        return None
    try:
        with marker.open("rb") as f:
            record = json.loads(f.read(_MARKER_MAX).decode("utf-8"))
    except (OSError, ValueError):
        return None
    if not isinstance(record, dict) or record.get("program") != _PROGRAM:
        return None
    if not isinstance(record.get("pid"), int) or record.get("role") not in ROLES:
        return None
    return record


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except (PermissionError, OverflowError, ValueError):  # another user's, or no process id
        return True
    return True


def stale(parent: Path) -> list[tuple[Path, dict[str, Any]]]:
    """The scratch folders in ``parent`` of processes that no longer run, with their markers'
    records.  A folder without this program's marker is never one."""
    try:
        names = sorted(n for n in os.listdir(parent) if n.startswith(PREFIX))
    except OSError:
        return []
    found = [(parent / name, owner(parent / name)) for name in names]
    return [(folder, rec) for folder, rec in found if rec is not None and not _alive(rec["pid"])]


def sweep(parent: Path) -> None:
    """Remove the scratch folders of dead processes in ``parent`` (a previous output put
    aside is left for :func:`~mumodel.numeric.io.staged_tree` to put back)."""
    for folder, record in stale(parent):
        if record["role"] != "aside":
            discard(folder)


def discard(folder: Path) -> None:
    """Remove a scratch folder and what it holds.  The marker goes last, so a folder that a
    stop leaves half removed is still recognised (and removed) by the next run."""
    try:
        entries = list(os.scandir(folder))
    except OSError:
        return
    for entry in entries:  # each on its own: one that cannot go leaves the others to go
        if entry.is_dir(follow_symlinks=False):
            shutil.rmtree(entry.path, ignore_errors=True)
        elif entry.name != MARKER:
            with contextlib.suppress(OSError):
                os.unlink(entry.path)
    shutil.rmtree(folder, ignore_errors=True)
