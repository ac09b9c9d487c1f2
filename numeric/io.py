"""Output files written completely or not at all.

Every writer stages its output in a temporary file in the *same directory* as the target and
moves it into place with :func:`os.replace` (atomic on POSIX and Windows for files on one
file system), so a reader never sees half a file and a failing run leaves the old file (or
nothing) behind.  :func:`staged_files` and :func:`staged_tree` do the same for a set of files
and for a whole output tree.

Examples
--------
>>> import json, pathlib, tempfile
>>> d = pathlib.Path(tempfile.mkdtemp())
>>> path = write_json(d / "p.json", {"mu": 0.65})
>>> json.loads((d / "p.json").read_text())
{'mu': 0.65}
>>> write_csv(d / "t.csv", ["i", "P"], [[0, 84.45]]).read_text()
'i,P\\n0,84.45\\n'
"""

from __future__ import annotations

import contextlib
import csv
import io
import json
import math
import os
import shutil
import signal
import tempfile
import threading
from collections.abc import Iterator, Mapping, Sequence
from pathlib import Path
from typing import Any

from mumodel.numeric.errors import MuModelError

__all__ = [
    "MARKER",
    "atomic_path",
    "format_cell",
    "staged_files",
    "staged_tree",
    "terminate_cleanly",
    "write_bytes",
    "write_csv",
    "write_json",
    "write_text",
]

MARKER = ".mumodel-output"
"""File that marks a directory written by :func:`staged_tree` (safe to replace as a whole)."""


def _umask() -> int:
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


@contextlib.contextmanager
def atomic_path(target: str | os.PathLike[str], suffix: str = "") -> Iterator[Path]:
    """Yield a temporary path next to ``target``; on success move it onto ``target``.

    If the body raises, the temporary file is removed and ``target`` is untouched.
    ``suffix`` keeps the extension for writers that infer a format from it (matplotlib).
    """
    target = Path(target)
    target.parent.mkdir(parents=True, exist_ok=True)
    fd, name = tempfile.mkstemp(
        prefix=f".{target.name}.", suffix=suffix or target.suffix, dir=target.parent
    )
    os.close(fd)
    tmp = Path(name)
    try:
        yield tmp
        os.chmod(tmp, 0o666 & ~_umask())
        os.replace(tmp, target)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            tmp.unlink()
        raise


def write_bytes(target: str | os.PathLike[str], data: bytes) -> Path:
    """Write ``data`` to ``target`` atomically; returns the path."""
    with atomic_path(target) as tmp:
        tmp.write_bytes(data)
    return Path(target)


def write_text(target: str | os.PathLike[str], text: str) -> Path:
    """Write UTF-8 ``text`` to ``target`` atomically; returns the path."""
    return write_bytes(target, text.encode("utf-8"))


def write_json(target: str | os.PathLike[str], payload: Mapping[str, Any]) -> Path:
    """Write ``payload`` as indented JSON (NaN and infinity refused: strict JSON)."""
    return write_text(target, json.dumps(payload, indent=2, allow_nan=False) + "\n")


def format_cell(value: Any) -> str:
    """A CSV cell: floats in their shortest round-trip form (exact), NaN as empty."""
    if isinstance(value, float):
        return "" if math.isnan(value) else repr(float(value))
    if value is None:
        return ""
    return str(value)


def write_csv(
    target: str | os.PathLike[str],
    columns: Sequence[str],
    rows: Sequence[Sequence[Any]],
    comments: Sequence[str] = (),
) -> Path:
    """Write a CSV table atomically; ``comments`` become leading ``# ...`` lines."""
    buf = io.StringIO()
    for line in comments:
        buf.write(f"# {line}\n")
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(columns)
    for row in rows:
        if len(row) != len(columns):
            raise ValueError(f"row has {len(row)} cells, expected {len(columns)}")
        w.writerow([format_cell(v) for v in row])
    return write_text(target, buf.getvalue())


class StagedFiles:
    """Files staged in a hidden folder; see :func:`staged_files`."""

    def __init__(self, stage: Path, final: Path) -> None:
        self.stage = stage
        self.final = final
        self.names: list[str] = []

    def path(self, name: str) -> Path:
        """Where to write ``name`` now (inside the stage); it moves to ``final/name`` later."""
        if Path(name).name != name or name in (".", ".."):
            raise ValueError(f"a staged file name must be a plain file name (got {name!r})")
        if name not in self.names:
            self.names.append(name)
        return self.stage / name


@contextlib.contextmanager
def staged_files(out_dir: str | os.PathLike[str]) -> Iterator[StagedFiles]:
    """Stage files for ``out_dir``; move them all in only if the body succeeds.

    Other files already in ``out_dir`` are left alone; files of the same names are replaced
    (each by one :func:`os.replace`).  On failure nothing new appears in ``out_dir``.
    """
    final = Path(out_dir)
    if final.exists() and not final.is_dir():
        raise MuModelError(f"--out {final} exists and is not a directory")
    created = not final.exists()
    try:
        final.mkdir(parents=True, exist_ok=True)
        stage = Path(tempfile.mkdtemp(prefix=".mumodel-stage-", dir=final))
    except OSError as exc:
        raise MuModelError(f"--out {final} cannot be written: {exc.strerror or exc}") from None
    ok = False
    try:
        staged = StagedFiles(stage, final)
        yield staged
        missing = [n for n in staged.names if not (stage / n).is_file()]
        if missing:
            raise MuModelError(f"internal: staged file {missing[0]} was never written")
        for name in staged.names:
            os.replace(stage / name, final / name)
        ok = True
    finally:
        shutil.rmtree(stage, ignore_errors=True)
        if not ok and created:
            with contextlib.suppress(OSError):
                final.rmdir()  # only if still empty


@contextlib.contextmanager
def staged_tree(target: str | os.PathLike[str]) -> Iterator[Path]:
    """Build a whole output tree in a temporary folder beside ``target``, then move it in.

    The body writes into the yielded folder.  On success the folder replaces ``target``: if
    ``target`` does not exist, by one rename; if it exists it must be empty or a previous
    output (it holds the :data:`MARKER` file), and is swapped out by two renames and then
    deleted.  On failure the temporary folder is removed and ``target`` is untouched.  A
    ``target`` that holds other files is refused before any work is done.
    """
    target = Path(target).absolute()
    if target.exists():
        if not target.is_dir():
            raise MuModelError(f"--out {target} exists and is not a directory")
        if any(target.iterdir()) and not (target / MARKER).is_file():
            raise MuModelError(
                f"--out {target} is not empty and was not written by mumodel; choose a new "
                "or empty directory"
            )
    try:
        target.parent.mkdir(parents=True, exist_ok=True)
        stage = Path(tempfile.mkdtemp(prefix=f".{target.name}.building-", dir=target.parent))
    except OSError as exc:
        raise MuModelError(f"--out {target} cannot be written: {exc.strerror or exc}") from None
    old: Path | None = None
    try:
        yield stage
        (stage / MARKER).write_text(
            "written by mumodel; the next run may replace this directory as a whole\n",
            encoding="utf-8",
        )
        os.chmod(stage, 0o777 & ~_umask())
        if target.exists():
            old = Path(tempfile.mkdtemp(prefix=f".{target.name}.old-", dir=target.parent))
            os.replace(target, old / "previous")
        os.replace(stage, target)
    except BaseException:
        if old is not None and (old / "previous").exists() and not target.exists():
            os.replace(old / "previous", target)
        raise
    finally:
        shutil.rmtree(stage, ignore_errors=True)
        if old is not None:
            shutil.rmtree(old, ignore_errors=True)


@contextlib.contextmanager
def terminate_cleanly() -> Iterator[None]:
    """Turn SIGTERM into ``SystemExit(143)`` inside the block, so staged output is removed.

    Without it a terminated process skips the ``finally`` clauses that delete half-built
    output.  Only the main thread can set signal handlers; elsewhere this does nothing.
    """
    if threading.current_thread() is not threading.main_thread():
        yield
        return

    def handler(signum: int, frame: object) -> None:
        raise SystemExit(128 + signum)

    previous = signal.signal(signal.SIGTERM, handler)
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, previous)
