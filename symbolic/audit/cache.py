"""The audit's entries on disk, for the next run of ``verify``, ``derive`` or ``reproduce``.

An audit takes seconds and depends only on the package's code, on the libraries that compute
and print its results and on the paper's source, so its entries (six strings each) are kept as
JSON in the folder ``audit`` of the user's cache folder (:func:`platformdirs.user_cache_path`
of ``mumodel``, or the folder ``MUMODEL_CACHE_DIR`` names) under a key that hashes all of them:
the SHA-256 of every source file of the package (its Python modules and the vendored paper,
:func:`code_digest`), the versions of Python and of the libraries the entries come from
(:data:`LIBRARIES`), and the SHA-256 of the paper read.  Any change of one is another key.
``--no-cache`` or ``MUMODEL_NO_CACHE=1`` turns the cache off.

A file that is missing, unreadable, too large, not owned by the user, or not an audit of that
key is a miss, and the entries are computed; a cache folder that cannot be written is passed
over (the entries are returned all the same).  The files are read as data (JSON of strings),
never as code; the folder is made readable by its owner only.  It keeps the :data:`KEEP` most
recent audits and removes older files of its own (named ``audit-`` and 32 hexadecimal digits).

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
import importlib.metadata
import json
import os
import re
import sys
import tempfile
from collections.abc import Mapping, Sequence
from functools import cache
from pathlib import Path

import platformdirs

from mumodel.numeric import io as numeric_io
from mumodel.symbolic.audit.entry import AuditEntry

__all__ = ["KEEP", "LIBRARIES", "code_digest", "folder", "load", "store"]

KEEP = 16
"""Audits kept in the cache folder (the most recently written)."""

LIBRARIES = ("mumodel", "sympy", "mpmath", "numpy", "scipy", "highspy", "antlr4-python3-runtime")
"""The distributions whose versions are part of the key: the entries are SymPy's printing and
parsing of the paper (ANTLR), and numbers of NumPy, SciPy and HiGHS."""

MAX_BYTES = 16 * 2**20
"""Largest cache file read (the paper's audit is about 100 kB)."""

_FIELDS = ("id", "source", "printed", "derived", "status", "detail")
_KIND = "mumodel audit entries"
_NAME = re.compile(r"audit-[0-9a-f]{32}\.json")


def source_digest(roots: Mapping[str, Path]) -> str:
    """SHA-256 of every ``.py`` and ``.tex`` file under the named ``roots``: each file's name
    and contents, length-prefixed, in a fixed order (empty string: no file was found)."""
    h = hashlib.sha256()
    files = 0
    for name, root in roots.items():
        for path in sorted(p for p in root.rglob("*") if p.suffix in (".py", ".tex")):
            label = f"{name}/{path.relative_to(root).as_posix()}".encode()
            data = path.read_bytes()
            h.update(len(label).to_bytes(8, "big") + label + len(data).to_bytes(8, "big") + data)
            files += 1
    return h.hexdigest() if files else ""


@cache
def code_digest() -> str:
    """:func:`source_digest` of the package's two packages (``numeric`` and ``symbolic``)."""
    return source_digest(
        {"numeric": Path(numeric_io.__file__).parent, "symbolic": Path(__file__).parents[1]}
    )


def _versions() -> str:
    out = [f"python {sys.version_info[:3]}"]
    for name in LIBRARIES:
        try:
            out.append(f"{name} {importlib.metadata.version(name)}")
        except importlib.metadata.PackageNotFoundError:
            out.append(f"{name} none")
    return "; ".join(out)


def folder() -> Path | None:
    """The cache folder of the audits, or None when the cache is off (``MUMODEL_NO_CACHE`` set
    and not 0, or no source file of the package found to key it by)."""
    if os.environ.get("MUMODEL_NO_CACHE", "0") not in ("", "0") or not code_digest():
        return None
    named = os.environ.get("MUMODEL_CACHE_DIR")
    return (Path(named) if named else platformdirs.user_cache_path("mumodel")) / "audit"


def _key(paper_sha256: str) -> str:
    text = f"{_KIND}\0{code_digest()}\0{_versions()}\0{paper_sha256}"
    return hashlib.sha256(text.encode()).hexdigest()


def _path(root: Path, key: str) -> Path:
    return root / f"audit-{key[:32]}.json"


def _digest(rows: object) -> str:
    """SHA-256 of the entries as JSON: a file whose entries are not all that was stored (cut
    short to a valid list, say) is not taken for the audit."""
    return hashlib.sha256(json.dumps(rows, sort_keys=True).encode()).hexdigest()


def load(paper_sha256: str, root: Path | None = None) -> list[AuditEntry] | None:
    """The cached entries of the paper with this SHA-256 (None: a miss; ``root``: the cache
    folder, default :func:`folder`)."""
    root = folder() if root is None else root
    if root is None:
        return None
    key = _key(paper_sha256)
    path = _path(root, key)
    try:
        st = path.lstat()
        if not path.is_file() or path.is_symlink() or st.st_size > MAX_BYTES:
            return None
        if hasattr(os, "getuid") and st.st_uid != os.getuid():
            return None  # another user's file is not trusted to speak for this user's audit
        data = json.loads(path.read_text(encoding="utf-8"))
        if data["kind"] != _KIND or data["key"] != key:
            return None
        rows = data["entries"]
        if not isinstance(rows, list) or not rows or data["digest"] != _digest(rows):
            return None  # a file cut short or edited, even to valid JSON
        if not all(isinstance(r, dict) and set(r) == set(_FIELDS) for r in rows):
            return None
        if not all(isinstance(r[f], str) for r in rows for f in _FIELDS):
            return None
        return [AuditEntry(*(r[f] for f in _FIELDS)) for r in rows]
    except (OSError, UnicodeError, ValueError, KeyError, TypeError, RecursionError, MemoryError):
        return None  # missing, unreadable, not JSON or not an audit: computed again


def store(paper_sha256: str, entries: Sequence[AuditEntry], root: Path | None = None) -> bool:
    """Keep ``entries`` for the paper with this SHA-256; False when the cache is off or its
    folder cannot be written (nothing else happens then)."""
    root = folder() if root is None else root
    if root is None or not entries:
        return False
    key = _key(paper_sha256)
    rows = [{f: getattr(e, f) for f in _FIELDS} for e in entries]
    doc = {"kind": _KIND, "key": key, "digest": _digest(rows), "entries": rows}
    text = json.dumps(doc, indent=1) + "\n"
    tmp = None
    try:
        root.mkdir(mode=0o700, parents=True, exist_ok=True)
        # a temporary file beside the target, then one rename: readers see all of it or none
        with tempfile.NamedTemporaryFile(
            "w", encoding="utf-8", dir=root, prefix=".audit-", suffix=".tmp", delete=False
        ) as fh:
            tmp = Path(fh.name)
            fh.write(text)
        os.replace(tmp, _path(root, key))
        tmp = None
        ours = [p for p in root.iterdir() if _NAME.fullmatch(p.name) and p.is_file()]
        ours.sort(key=lambda p: (p.stat().st_mtime_ns, p.name))
        for old in ours[:-KEEP]:
            old.unlink(missing_ok=True)
    except OSError:
        return False
    finally:
        if tmp is not None:
            tmp.unlink(missing_ok=True)
    return True
