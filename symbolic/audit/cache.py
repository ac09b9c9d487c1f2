"""The audit's entries on disk, for the next run of ``verify``, ``derive`` or ``reproduce``.

An audit takes seconds and depends only on the package's code and on the paper's source, so
its entries (six strings each) are kept as JSON in the user's cache folder
(:func:`platformdirs.user_cache_path` of ``mumodel``, or the folder ``MUMODEL_CACHE_DIR``
names) under a key that hashes both: the SHA-256 of every source file of the package (its
Python modules and the vendored paper, :func:`code_digest`) and the SHA-256 of the paper
read.  Any change of either is another key.  ``--no-cache`` or ``MUMODEL_NO_CACHE=1`` turns
the cache off.

A file that is missing, unreadable or not an audit of that key is a miss, and the entries are
computed; a cache folder that cannot be written is passed over (the entries are returned all
the same).  The files are read as data (JSON of strings), never as code.  The folder keeps the
:data:`KEEP` most recent audits and removes older ``audit-*.json`` files of its own.

Examples
--------
>>> import tempfile
>>> from mumodel.symbolic.audit.entry import AuditEntry
>>> e = AuditEntry("eq:x", "eq. (x)", "$a$", "$a$", "agrees", "identity")
>>> with tempfile.TemporaryDirectory() as d:
...     _ = store("0" * 64, [e], Path(d))
...     load("0" * 64, Path(d)) == [e], load("1" * 64, Path(d))
(True, None)
"""

from __future__ import annotations

import hashlib
import json
import os
from collections.abc import Sequence
from functools import cache
from pathlib import Path

import platformdirs

from mumodel.numeric import io as numeric_io
from mumodel.numeric.io import write_text
from mumodel.symbolic.audit.entry import AuditEntry

__all__ = ["KEEP", "code_digest", "folder", "load", "store"]

KEEP = 16
"""Audits kept in the cache folder (the most recently written)."""

_FIELDS = ("id", "source", "printed", "derived", "status", "detail")
_KIND = "mumodel audit entries"


@cache
def code_digest() -> str:
    """SHA-256 of the package's source: every ``.py`` and ``.tex`` file of its two packages,
    with its path, in a fixed order."""
    h = hashlib.sha256()
    packages = {"numeric": Path(numeric_io.__file__).parent, "symbolic": Path(__file__).parents[1]}
    for name, root in packages.items():
        for path in sorted(p for p in root.rglob("*") if p.suffix in (".py", ".tex")):
            h.update(f"{name}/{path.relative_to(root).as_posix()}\0".encode())
            h.update(path.read_bytes())
            h.update(b"\0")
    return h.hexdigest()


def folder() -> Path | None:
    """The cache folder, or None when the cache is off (``MUMODEL_NO_CACHE`` set and not 0)."""
    if os.environ.get("MUMODEL_NO_CACHE", "0") not in ("", "0"):
        return None
    named = os.environ.get("MUMODEL_CACHE_DIR")
    return Path(named) if named else platformdirs.user_cache_path("mumodel")


def _key(paper_sha256: str) -> str:
    return hashlib.sha256(f"{_KIND}\0{code_digest()}\0{paper_sha256}".encode()).hexdigest()


def _path(root: Path, key: str) -> Path:
    return root / f"audit-{key[:32]}.json"


def load(paper_sha256: str, root: Path | None = None) -> list[AuditEntry] | None:
    """The cached entries of the paper with this SHA-256 (None: a miss; ``root``: the cache
    folder, default :func:`folder`)."""
    root = folder() if root is None else root
    if root is None:
        return None
    key = _key(paper_sha256)
    try:
        data = json.loads(_path(root, key).read_text(encoding="utf-8"))
        if data["kind"] != _KIND or data["key"] != key:
            return None
        rows = data["entries"]
        if not all(isinstance(r, dict) and set(r) == set(_FIELDS) for r in rows):
            return None
        if not all(isinstance(r[f], str) for r in rows for f in _FIELDS):
            return None
        return [AuditEntry(*(r[f] for f in _FIELDS)) for r in rows]
    except (OSError, UnicodeError, ValueError, KeyError, TypeError):
        return None  # missing, unreadable, not JSON or not an audit: computed again


def store(paper_sha256: str, entries: Sequence[AuditEntry], root: Path | None = None) -> bool:
    """Keep ``entries`` for the paper with this SHA-256; False when the cache is off or its
    folder cannot be written (nothing else happens then)."""
    root = folder() if root is None else root
    if root is None:
        return False
    key = _key(paper_sha256)
    rows = [{f: getattr(e, f) for f in _FIELDS} for e in entries]
    text = json.dumps({"kind": _KIND, "key": key, "entries": rows}, indent=1)
    try:
        root.mkdir(parents=True, exist_ok=True)
        write_text(_path(root, key), text + "\n")
        older = sorted(root.glob("audit-*.json"), key=lambda p: p.stat().st_mtime)[:-KEEP]
        for old in older:
            old.unlink(missing_ok=True)
    except OSError:
        return False
    return True
