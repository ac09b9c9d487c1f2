"""Output files written completely or not at all (README, "Output folders").

Every writer stages its output in a scratch folder beside the target
(:mod:`mumodel.numeric.scratch`: :func:`tempfile.mkdtemp` with this program's marker) and moves
it into place with :func:`os.replace`, so a reader never sees half a file and a failing or
stopped run leaves the old file (or nothing).  :func:`staged_files` does the same for a set
of files, :func:`staged_tree` for a whole output folder.  Nothing but this program's scratch
folders and the files a previous output lists in its :data:`MARKER` is ever removed.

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
import json
import math
import os
import tempfile
from collections.abc import Iterator, Mapping, Sequence
from pathlib import Path, PurePosixPath
from typing import Any

from mumodel.numeric import scratch
from mumodel.numeric.errors import InternalError, MuModelError, OutputError
from mumodel.numeric.interrupt import deferred, raise_if_interrupted

__all__ = [
    "MARKER",
    "atomic_path",
    "check_folder",
    "check_target",
    "check_writable",
    "staged_files",
    "staged_tree",
    "write_bytes",
    "write_csv",
    "write_json",
    "write_text",
]

MARKER = ".mumodel-output"
"""File that marks a folder written by :func:`staged_tree` and lists the files it wrote."""
_LISTED = "written by mumodel; the next run may replace the files listed below\nfiles:\n"
_CLAIMED = "claimed by a running mumodel (pid {pid}); it lists no files yet\nfiles:\n"


@contextlib.contextmanager
def _reported(what: str) -> Iterator[None]:
    """An :class:`OSError` in the block (a folder that takes no file, a full disk) becomes an
    output error (status 74) of one line: ``what cannot be written: why``."""
    try:
        yield
    except OSError as exc:
        raise OutputError(f"{what} cannot be written: {exc.strerror or exc}") from None


def _refuse_link(path: Path, option: str = "--out") -> None:
    if path.is_symlink():
        raise OutputError(
            f"{option}: {path} is a symbolic link; mumodel replaces output files and does not "
            "write through links to files: remove the link or choose another folder"
        )


def _refuse_folder(path: Path, option: str) -> None:
    if path.is_dir():
        raise OutputError(f"{option}: {path} is a folder; give the name of a file to write")


def check_target(target: str | os.PathLike[str], option: str) -> None:
    """Fail at once (:class:`~mumodel.numeric.errors.OutputError`, naming ``option``) where
    :func:`atomic_path` would fail on writing ``target`` after the work: a link, a folder, a
    path under a file, or a folder in which no file can be created."""
    path = Path(target)
    _refuse_link(path, option)
    _refuse_folder(path, option)
    try:
        check_writable(path.parent)
    except OSError as exc:
        raise OutputError(
            f"{option} {target}: cannot write to {path.parent} ({exc.strerror or exc})"
        ) from None


def check_folder(out_dir: str | os.PathLike[str], option: str = "--out") -> None:
    """Fail at once where :func:`staged_files` would fail on ``out_dir`` after the work: an
    existing file, or a folder (or the nearest existing one above it) that takes no file."""
    final = Path(out_dir)
    if final.exists() and not final.is_dir():
        raise MuModelError(f"{option} {final} exists and is not a directory")
    try:
        check_writable(final)
    except OSError as exc:
        raise OutputError(f"{option} {final} cannot be written: {exc.strerror or exc}") from None


class StagedFiles:
    """Files staged in a scratch folder; see :func:`staged_files`."""

    def __init__(self, stage: Path, final: Path, option: str) -> None:
        self.stage, self.final, self.option = stage, final, option
        self.staged: dict[str, Path] = {}

    @property
    def names(self) -> list[str]:
        """The names staged so far, in order."""
        return list(self.staged)

    def path(self, name: str, suffix: str = "") -> Path:
        """Where to write ``name`` now (inside the stage, with ``suffix`` if given); it moves
        to ``final/name`` when the block ends."""
        if Path(name).name != name or name in (".", ".."):
            raise ValueError(f"a staged file name must be a plain file name (got {name!r})")
        target = self.final / name
        _refuse_link(target, self.option)
        _refuse_folder(target, self.option)
        tmp = name if name.endswith(suffix) else name + suffix
        return self.staged.setdefault(name, self.stage / tmp)


@contextlib.contextmanager
def _staged(
    final: Path, role: str, option: str, error: type[MuModelError], target: str = ""
) -> Iterator[StagedFiles]:
    """Stage files in a scratch folder in ``final`` (made if missing, dead runs' scratch
    swept first); move them in by :func:`os.replace` only if the block succeeds and no stop
    arrived.  Else nothing new appears (a folder made here is removed again)."""
    if final.exists() and not final.is_dir():
        raise error(f"{option} {final} exists and is not a directory")
    missing = _missing_folders(final, option, error)  # made here, removed again on failure
    ok = False
    try:
        with contextlib.ExitStack() as holding:
            with _reported(f"{option} {final}"):
                final.mkdir(parents=True, exist_ok=True)
                holder = holding.enter_context(scratch.held(final, role, target))
            staged = StagedFiles(holder / "files", final, option)
            staged.stage.mkdir()
            yield staged
            raise_if_interrupted()
            for name, tmp in staged.staged.items():
                _refuse_link(final / name, option)
                if not tmp.is_file():
                    raise InternalError(f"internal error: {name} was staged but never written")
            names = list(staged.staged)
            whole = f"{final / names[0]}" if len(names) == 1 else f"{final}/ ({len(names)} files)"
            # a file staged for a larger output is not the output (a stop discards its stage)
            staging = any(part.startswith(scratch.PREFIX) for part in final.parts)
            with deferred("" if staging else whole), _reported(f"{option} {final}"):
                for name, tmp in staged.staged.items():  # all move in, or (before the first) none
                    os.replace(tmp, final / name)
                ok = True
    finally:
        if not ok:
            for folder in missing:  # the deepest first, each only if still empty
                with contextlib.suppress(OSError):
                    folder.rmdir()


def _missing_folders(final: Path, option: str, error: type[Exception] = OutputError) -> list[Path]:
    """The folders of ``final`` that do not exist yet, the deepest first; an existing
    ancestor that is not a folder is refused (``mkdir`` would say only "File exists")."""
    missing: list[Path] = []
    # the absolute, normalised path: in new/../existing/out, "new/.." is the existing folder,
    # which a walk by name would list as missing and remove again
    folder = Path(os.path.abspath(final))
    while not folder.exists() and folder != folder.parent:
        missing.append(folder)
        folder = folder.parent
    if not folder.is_dir():
        where = f"{option} {final}: " if option else ""
        raise error(f"{where}{folder} is not a folder")
    return missing


def staged_files(
    out_dir: str | os.PathLike[str], option: str = "--out"
) -> contextlib.AbstractContextManager[StagedFiles]:
    """Stage files for ``out_dir``; move them all in only if the body succeeds.

    Other files in ``out_dir`` are left alone and files of the same names replaced; an
    output *file* that is a symbolic link is refused, while ``out_dir`` itself may be a link
    to a folder (files are written through it).  Errors name ``out_dir`` as ``option`` (the
    command's flag, or a library function's parameter).
    """
    return _staged(Path(out_dir), "stage", option, MuModelError)


@contextlib.contextmanager
def atomic_path(
    target: str | os.PathLike[str], suffix: str = "", option: str = "--out"
) -> Iterator[Path]:
    """Yield a temporary path for ``target``; on success move it onto ``target``.

    ``suffix`` (default: the target's) keeps the extension for writers that infer a format
    from it (matplotlib).  A ``target`` that is a symbolic link or a folder is refused
    (:class:`~mumodel.numeric.errors.OutputError`, naming ``option``); on failure or a stop
    ``target`` is untouched.
    """
    target = Path(target)
    with _staged(target.parent, "file", option, OutputError, target.name) as stage:
        yield stage.path(target.name, suffix or target.suffix)


def check_writable(out_dir: Path) -> None:
    """Fail at once (``OSError``) unless files can be created in ``out_dir``, or in the
    nearest existing folder above it where it is missing (nothing is made: a stop or a
    failure later leaves no empty folder behind).

    Derivation takes seconds; a read-only target is found before that work, by creating and
    removing a probe file.
    """
    missing = _missing_folders(out_dir, "", NotADirectoryError)
    where = missing[-1].parent if missing else out_dir
    fd, probe = tempfile.mkstemp(prefix=f".mumodel-probe-{os.getpid()}-", dir=where)
    os.close(fd)
    os.unlink(probe)


def write_bytes(target: str | os.PathLike[str], data: bytes) -> Path:
    """Write ``data`` to ``target`` atomically; returns the path."""
    with atomic_path(target) as tmp:
        tmp.write_bytes(data)
    return Path(target)


def write_text(target: str | os.PathLike[str], text: str) -> Path:
    """Write UTF-8 ``text`` to ``target`` atomically; returns the path."""
    return write_bytes(target, text.encode("utf-8"))


def write_json(target: str | os.PathLike[str], payload: Mapping[str, Any]) -> Path:
    """Write ``payload`` as indented JSON; a number that is not finite is an internal error
    (:class:`~mumodel.numeric.errors.InternalError`) and nothing is written."""
    with atomic_path(target) as tmp, tmp.open("w", encoding="utf-8") as fh:
        try:
            json.dump(payload, fh, indent=2, allow_nan=False)
        except ValueError as exc:
            raise InternalError(f"internal error: {Path(target).name}: {exc}") from None
        fh.write("\n")
    return Path(target)


def write_csv(
    target: str | os.PathLike[str],
    columns: Sequence[str],
    rows: Sequence[Sequence[Any]],
    comments: Sequence[str] = (),
) -> Path:
    """Write a CSV table atomically (``csv``: floats in their shortest exact form, NaN and
    ``None`` as empty cells); ``comments`` become leading ``# ...`` lines."""
    with atomic_path(target) as tmp, tmp.open("w", encoding="utf-8", newline="") as fh:
        fh.writelines(f"# {line}\n" for line in comments)
        w = csv.writer(fh, lineterminator="\n")
        w.writerow(columns)
        for row in rows:
            if len(row) != len(columns):
                raise ValueError(f"row has {len(row)} cells, expected {len(columns)}")
            w.writerow(["" if isinstance(v, float) and math.isnan(v) else v for v in row])
    return Path(target)


def _inside(rel: str) -> bool:
    """Whether a marker's line names a path inside the folder: relative, without ``..``,
    in the normal form :func:`staged_tree` writes (anything else is no file of ours)."""
    p = PurePosixPath(rel)
    return bool(rel) and not p.is_absolute() and ".." not in p.parts and str(p) == rel


def _listed(folder: Path) -> set[str] | None:
    """The files ``folder``'s :data:`MARKER` lists (``None`` without a marker); a line that
    does not name a path inside the folder (``/elsewhere``, ``../beside``) is ignored, so it
    can never be deleted."""
    try:
        text = (folder / MARKER).read_text("utf-8", errors="replace")
    except OSError:
        return None
    _, found, files = text.partition("\nfiles:\n")
    return {f for f in files.splitlines() if _inside(f)} if found else set()


def _foreign(folder: Path) -> list[str]:
    """Entries of ``folder`` its marker does not list: files (and folders) mumodel did not
    write, a linked folder included."""
    listed = (_listed(folder) or set()) | {MARKER}
    dirs = {str(p) for f in listed for p in Path(f).parents}
    out = []
    for root, dnames, fnames in os.walk(folder):
        rel = Path(root).relative_to(folder)
        for d in list(dnames):
            if str(rel / d) not in dirs or Path(root, d).is_symlink():
                out.append(f"{rel / d}/")
                dnames.remove(d)
        out += [str(rel / f) for f in fnames if str(rel / f) not in listed]
    return sorted(out)


def _remove_listed(folder: Path) -> None:
    """Delete the files ``folder``'s marker lists, the marker, then the emptied folders."""
    real = os.path.realpath(folder)
    for rel in [*sorted(_listed(folder) or ()), MARKER]:
        path = folder / rel
        if os.path.commonpath([real, os.path.realpath(path.parent)]) != real:
            continue  # a listed file behind a linked folder lies elsewhere: never deleted
        with contextlib.suppress(FileNotFoundError, IsADirectoryError, NotADirectoryError):
            path.unlink()
    for root, _, _ in os.walk(folder, topdown=False):
        with contextlib.suppress(OSError):
            os.rmdir(root)


def _describe(names: list[str]) -> str:
    return names[0] + (f" and {len(names) - 1} more" if len(names) > 1 else "")


@contextlib.contextmanager
def staged_tree(target: str | os.PathLike[str]) -> Iterator[Path]:
    """Build a whole output folder beside ``target``, then rename it in (README, "Output
    folders").

    ``target`` must be missing (then it is claimed at once: an atomic ``mkdir`` with a
    :data:`MARKER` that lists nothing, given back if the run fails), empty, or a previous
    output whose marker lists every file it holds; anything else, or a link, is refused
    before any work.  On success the previous output is renamed aside: if it gained a file
    meanwhile it is renamed back and :class:`~mumodel.numeric.errors.OutputError` names the
    kept file, else the new folder is renamed in and only the listed files are deleted.  A
    previous output that a killed run left aside is put back first.
    """
    # normalised: in t1/sub/.. the build folder went inside the target itself, and a missing
    # sub was made and left behind (as _missing_folders reads the path)
    target = Path(os.path.abspath(target))
    if target.is_symlink():
        raise MuModelError(
            f"--out {target} is a symbolic link; reproduce replaces the folder as a whole and "
            "refuses links: give the folder's real path"
        )
    with contextlib.suppress(OSError):
        for stale, record in scratch.stale(target.parent):
            if (record["role"], record["target"]) != ("aside", target.name):
                continue
            previous = stale / "previous"
            if previous.is_dir() and not target.exists():
                os.rename(previous, target)
            elif previous.is_dir() and not _foreign(previous):
                _remove_listed(previous)
            if not previous.exists():
                scratch.discard(stale)
    if target.exists() and not target.is_dir():
        raise MuModelError(f"--out {target} exists and is not a directory")
    if target.exists() and any(target.iterdir()) and _listed(target) is None:
        raise MuModelError(
            f"--out {target} is not empty and was not written by mumodel; choose a new or "
            "empty directory"
        )
    if target.exists() and (foreign := _foreign(target)):
        raise MuModelError(
            f"--out {target} holds files mumodel did not write ({_describe(foreign)}); they "
            "are never deleted: move them away or choose another directory"
        )
    claimed = not target.exists()
    parents = _missing_folders(target, "--out", MuModelError)[1:] if claimed else []
    if claimed:
        with _reported(f"--out {target}"):
            target.parent.mkdir(parents=True, exist_ok=True)
            try:
                target.mkdir()
            except FileExistsError:
                raise MuModelError(f"--out {target} appeared while starting; run again") from None
            (target / MARKER).write_text(_CLAIMED.format(pid=os.getpid()), "utf-8")
    try:
        with contextlib.ExitStack() as holding:
            with _reported(f"--out {target}"):
                build = holding.enter_context(scratch.held(target.parent, "build", target.name))
                (stage := build / "tree").mkdir()
            yield stage
            raise_if_interrupted()
            files = sorted(str(p.relative_to(stage)) for p in stage.rglob("*") if p.is_file())
            (stage / MARKER).write_text(_LISTED + "".join(f + "\n" for f in files), "utf-8")
            with deferred(f"{target}/"):
                _swap(stage, target)
    except BaseException:
        # give the claim back while it holds nothing but its marker (not another run's output)
        if claimed and _listed(target) == set() and not _foreign(target):
            _remove_listed(target)
            for folder in parents:  # and the folders made for it, each only if empty
                with contextlib.suppress(OSError):
                    folder.rmdir()
        raise


def _swap(stage: Path, target: Path) -> None:
    """Rename the previous ``target`` aside and ``stage`` in; then delete what the previous
    output listed (a previous output left aside after a kill is put back by the next run)."""
    old = scratch.make(target.parent, "aside", target.name)
    previous = old / "previous"
    try:
        with contextlib.suppress(FileNotFoundError):  # a removed claim: the target is free
            os.rename(target, previous)
        if previous.exists() and (foreign := _foreign(previous)):
            os.rename(previous, target)
            raise OutputError(
                f"--out {target} gained files during the run ({_describe(foreign)}); they are "
                "kept and the new output was not moved in"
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
        if not previous.exists():
            scratch.discard(old)
