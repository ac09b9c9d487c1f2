"""Output files written completely or not at all.

Every writer stages its output in a scratch folder (:mod:`mumodel.numeric.scratch`) in the
*same directory* as the target and moves it into place with :func:`os.replace` (atomic on
POSIX and Windows for files on one file system), so a reader never sees half a file and a
failing run leaves the old file (or nothing) behind.  :func:`staged_files` and
:func:`staged_tree` do the same for a set of files and for a whole output tree.  Nothing but
this program's own scratch folders (recognised by their marker) is ever removed.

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
from collections.abc import Iterator, Mapping, Sequence
from pathlib import Path
from typing import Any

from mumodel.numeric import scratch
from mumodel.numeric.errors import MuModelError, OutputError
from mumodel.numeric.interrupt import deferred, raise_if_interrupted

__all__ = [
    "MARKER",
    "atomic_path",
    "format_cell",
    "staged_files",
    "staged_tree",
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
def atomic_path(
    target: str | os.PathLike[str], suffix: str = "", option: str = "--out"
) -> Iterator[Path]:
    """Yield a temporary path for ``target``; on success move it onto ``target``.

    The path lies in a scratch folder beside ``target``.  If the body raises (or a stopping
    signal arrived), the scratch folder is removed and ``target`` is untouched.  ``suffix``
    (default: the target's) keeps the extension for writers that infer a format from it
    (matplotlib).  A ``target`` that is a symbolic link or a folder is refused
    (:class:`~mumodel.numeric.errors.OutputError`, naming ``option``): output files are
    replaced, never written through links.  Scratch folders of killed runs are removed.
    """
    target = Path(target)
    _refuse_link(target, option)
    if target.is_dir():
        raise OutputError(f"{option}: {target} is a folder; give the name of a file to write")
    try:
        target.parent.mkdir(parents=True, exist_ok=True)
        scratch.sweep(target.parent)
        folder = scratch.make(target.parent, "file", target.name)
    except OSError as exc:
        raise OutputError(f"{option}: {target} cannot be written: {exc.strerror or exc}") from None
    tmp = folder / f"output{suffix or target.suffix}"
    try:
        yield tmp
        raise_if_interrupted()
        os.chmod(tmp, 0o666 & ~_umask())
        try:
            os.replace(tmp, target)
        except OSError as exc:
            raise OutputError(
                f"{option}: {target} cannot be written: {exc.strerror or exc}"
            ) from None
    finally:
        scratch.discard(folder)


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


def _refuse_link(path: Path, option: str = "--out") -> None:
    if path.is_symlink():
        raise OutputError(
            f"{option}: {path} is a symbolic link; mumodel replaces output files and does not "
            "write through links to files: remove the link or choose another folder"
        )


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
        _refuse_link(self.final / name)
        if name not in self.names:
            self.names.append(name)
        return self.stage / name


@contextlib.contextmanager
def staged_files(out_dir: str | os.PathLike[str]) -> Iterator[StagedFiles]:
    """Stage files for ``out_dir``; move them all in only if the body succeeds.

    Other files already in ``out_dir`` are left alone; files of the same names are replaced
    (each by one :func:`os.replace`); an existing output *file* that is a symbolic link is
    refused.  ``out_dir`` itself may be a link to a folder: files are written through it.
    The files are staged in a scratch folder inside ``out_dir``; scratch folders of killed
    runs are removed first.  On failure, or when a stopping signal arrived, nothing new
    appears in ``out_dir``.
    """
    final = Path(out_dir)
    if final.exists() and not final.is_dir():
        raise MuModelError(f"--out {final} exists and is not a directory")
    created = not final.exists()
    try:
        final.mkdir(parents=True, exist_ok=True)
        scratch.sweep(final)
        holder = scratch.make(final, "stage")
        stage = holder / "files"
        stage.mkdir()
    except OSError as exc:
        raise MuModelError(f"--out {final} cannot be written: {exc.strerror or exc}") from None
    ok = False
    try:
        staged = StagedFiles(stage, final)
        yield staged
        missing = [n for n in staged.names if not (stage / n).is_file()]
        if missing:
            raise MuModelError(f"internal: staged file {missing[0]} was never written")
        raise_if_interrupted()
        for name in staged.names:
            _refuse_link(final / name)
        with deferred():  # all files move in, or (before the first) none
            for name in staged.names:
                os.replace(stage / name, final / name)
            ok = True
    finally:
        scratch.discard(holder)
        if not ok and created:
            with contextlib.suppress(OSError):
                final.rmdir()  # only if still empty


_MANIFEST_HEAD = "written by mumodel; the next run may replace the files listed below\nfiles:\n"
_CLAIM_HEAD = "claimed by a running mumodel (pid {pid}); it lists no files yet\nfiles:\n"


def _manifest(folder: Path) -> set[str] | None:
    """The files listed in ``folder``'s :data:`MARKER` (``None`` without a marker)."""
    try:
        text = (folder / MARKER).read_text("utf-8", errors="replace")
    except OSError:
        return None
    if "\nfiles:\n" not in text:
        return set()
    return {line for line in text.split("\nfiles:\n", 1)[1].splitlines() if line}


def _foreign(folder: Path) -> list[str]:
    """Entries of ``folder`` that its marker does not list: files mumodel did not write."""
    listed = _manifest(folder) or set()
    dirs = {str(Path(f).parent) for f in listed} | {str(p) for f in listed for p in Path(f).parents}
    out = []
    for root, dnames, fnames in os.walk(folder):
        rel_root = Path(root).relative_to(folder)
        for d in dnames:
            rel = str(rel_root / d)
            if rel not in dirs or (Path(root) / d).is_symlink():
                out.append(rel + "/")
        dnames[:] = [d for d in dnames if str(rel_root / d) in dirs]
        for f in fnames:
            rel = str(rel_root / f)
            if rel != MARKER and rel not in listed:
                out.append(rel)
    return sorted(out)


def _remove_listed(folder: Path) -> None:
    """Delete the files ``folder``'s marker lists, then the emptied folders (nothing else)."""
    for rel in sorted(_manifest(folder) or set()):
        with contextlib.suppress(FileNotFoundError, IsADirectoryError, NotADirectoryError):
            (folder / rel).unlink()
    with contextlib.suppress(FileNotFoundError):
        (folder / MARKER).unlink()
    for root, _dirs, _files in sorted(os.walk(folder, topdown=False), key=lambda t: -len(t[0])):
        with contextlib.suppress(OSError):
            os.rmdir(root)


def _write_manifest(stage: Path) -> None:
    files = sorted(
        str(p.relative_to(stage)) for p in stage.rglob("*") if p.is_file() and p.name != MARKER
    )
    (stage / MARKER).write_text(_MANIFEST_HEAD + "".join(f + "\n" for f in files), "utf-8")


def _describe(names: list[str]) -> str:
    more = f" and {len(names) - 1} more" if len(names) > 1 else ""
    return f"{names[0]}{more}"


@contextlib.contextmanager
def staged_tree(target: str | os.PathLike[str]) -> Iterator[Path]:
    """Build a whole output tree in a temporary folder beside ``target``, then move it in.

    The rules (README, "Output folders"):

    * ``target`` must not exist, be empty, or be a previous output: it holds the
      :data:`MARKER` file, which lists every file that run wrote.  A ``target`` that holds
      any other file, or is a symbolic link, is refused before any work is done.
    * A missing ``target`` is claimed at once by creating it (an atomic ``mkdir``) with a
      marker that lists nothing.
    * On success the claimed or previous ``target`` is renamed aside; if it gained a file
      during the run that its marker does not list, it is renamed back, the new output is
      dropped and :class:`~mumodel.numeric.errors.OutputError` says which file was kept.
      Otherwise the new tree is renamed into place and only the listed files of the previous
      output are deleted.  No other file is ever deleted.
    * On failure or a stopping signal the temporary folder and the claim are removed and
      ``target`` is as before.  Scratch folders of killed runs beside the target are
      removed first; a previous output that a killed run had renamed aside is put back.
    """
    target = Path(target).absolute()
    if target.is_symlink():
        raise MuModelError(
            f"--out {target} is a symbolic link; reproduce replaces the folder as a whole and "
            "refuses links: give the folder's real path"
        )
    with contextlib.suppress(OSError):
        scratch.sweep(target.parent)
        for stale in scratch.stale(target.parent, "aside", target.name):
            previous = stale / "previous"
            if previous.is_dir() and not target.exists():
                os.rename(previous, target)
            elif previous.is_dir() and not _foreign(previous):
                _remove_listed(previous)
            if not previous.exists():
                scratch.discard(stale)
    claimed = False
    if target.exists():
        if not target.is_dir():
            raise MuModelError(f"--out {target} exists and is not a directory")
        if any(target.iterdir()):
            if _manifest(target) is None:
                raise MuModelError(
                    f"--out {target} is not empty and was not written by mumodel; choose a new "
                    "or empty directory"
                )
            foreign = _foreign(target)
            if foreign:
                raise MuModelError(
                    f"--out {target} holds files mumodel did not write ({_describe(foreign)}); "
                    "they are never deleted: move them away or choose another directory"
                )
    else:
        try:
            target.parent.mkdir(parents=True, exist_ok=True)
            target.mkdir()
            (target / MARKER).write_text(_CLAIM_HEAD.format(pid=os.getpid()), "utf-8")
            claimed = True
        except FileExistsError:
            raise MuModelError(f"--out {target} appeared while starting; run again") from None
        except OSError as exc:
            raise MuModelError(f"--out {target} cannot be written: {exc.strerror or exc}") from None
    try:
        build = scratch.make(target.parent, "build", target.name)
        stage = build / "tree"
        stage.mkdir()
    except OSError as exc:
        _drop_claim(target, claimed)
        raise MuModelError(f"--out {target} cannot be written: {exc.strerror or exc}") from None
    try:
        yield stage
        raise_if_interrupted()
        _write_manifest(stage)
        os.chmod(stage, 0o777 & ~_umask())
        with deferred():
            _swap(stage, target)
    except BaseException:
        _drop_claim(target, claimed)
        raise
    finally:
        scratch.discard(build)


def _drop_claim(target: Path, claimed: bool) -> None:
    """Remove the empty claim of ``target`` (only if it still holds nothing but the marker)."""
    if not claimed:
        return
    with contextlib.suppress(OSError):
        if os.listdir(target) == [MARKER] and "claimed by" in (target / MARKER).read_text():
            (target / MARKER).unlink()
            target.rmdir()


def _swap(stage: Path, target: Path) -> None:
    old = scratch.make(target.parent, "aside", target.name)
    previous = old / "previous"
    try:
        with contextlib.suppress(FileNotFoundError):  # a removed claim: the target is free
            os.rename(target, previous)
        if previous.exists():
            foreign = _foreign(previous)
            if foreign:
                os.rename(previous, target)
                raise OutputError(
                    f"--out {target} gained files during the run ({_describe(foreign)}); they "
                    "are kept and the new output was not moved in"
                )
        try:
            os.rename(stage, target)
        except OSError as exc:
            if previous.exists() and not target.exists():
                os.rename(previous, target)
            raise OutputError(
                f"--out {target} was created by someone else during the run "
                f"({exc.strerror or exc}); the new output was not moved in"
            ) from None
        if previous.exists():
            _remove_listed(previous)
    finally:
        with contextlib.suppress(OSError):
            os.rmdir(previous)
        if not previous.exists():  # else it holds a previous output: the next run puts it back
            scratch.discard(old)
