"""Users' text files, read one way: capped in bytes, UTF-8, and CSV records with comments.

Every reader of a user's data or packing (``fit``'s data, the plain format's CSV files,
LAMMPS dumps, PeGS2 output) reads it with :func:`read_text`: at most ``max_bytes`` bytes *actually
read*, so a pipe or a device is capped like a file (a file of a million rows beyond every
command's cap used to take minutes to run out of memory); no NUL byte; UTF-8, a leading
byte-order mark dropped.  A CSV file's records come from :func:`records`: blank lines and
lines that start with ``#`` are skipped (the package's own CSV files carry such comments), a
quoted cell may span lines, and each record carries the line it began on; a broken record is
a one-line :class:`~mumodel.numeric.errors.DataError`.

Examples
--------
>>> list(records("# made by hand\\nx,y\\n\\n1,2\\n", "d.csv"))
[(2, ['x', 'y']), (4, ['1', '2'])]
>>> list(records('x\\n"1\\n', "d.csv"))
Traceback (most recent call last):
...
mumodel.numeric.errors.DataError: d.csv row 1 (line 2): not valid CSV: unexpected end of data
"""

from __future__ import annotations

import csv
import io
from collections.abc import Iterator
from pathlib import Path

from mumodel.numeric.errors import DataError

__all__ = ["present", "read_text", "records", "require_file"]


def present(path: Path) -> bool:
    """Whether something is at ``path`` (a broken link counts: it is not nothing)."""
    return path.exists() or path.is_symlink()


def require_file(path: Path) -> Path:
    """``path`` when it is a regular file (or a link to one); else a one-line
    :class:`DataError` naming its folder, its name and what it is: missing, a broken link,
    a folder, or a device, a pipe or a socket (this reader reads a file whole, a pipe could
    not be told from a file cut short)."""
    if path.is_file():
        return path
    if not present(path):
        raise DataError(f"{path.parent}: {path.name} is missing")
    what = ("a broken link" if not path.exists() else "a folder" if path.is_dir()
            else "a device, a pipe or a socket")  # fmt: skip
    raise DataError(f"{path.parent}: {path.name} is not a regular file ({what})")


def _read(path: Path, where: str, max_bytes: int, kind: str, hint: str) -> bytes:
    try:
        with path.open("rb") as stream:
            raw = stream.read(max_bytes + 1)
    except FileNotFoundError:
        raise DataError(f"{where} does not exist") from None
    except IsADirectoryError:
        raise DataError(f"{where} is a directory, not {kind}") from None
    except PermissionError:
        raise DataError(f"{where} cannot be read (permission denied)") from None
    except OSError as exc:
        raise DataError(f"{where} cannot be read: {exc.strerror or exc}") from None
    if len(raw) > max_bytes:
        raise DataError(
            f"{where} is larger than {max_bytes // 2**20} MiB (the cap of its reader){hint}"
        )
    return raw


def read_text(
    path: Path, where: str, max_bytes: int, kind: str = "a CSV file", hint: str = ""
) -> str:
    """The text of ``path``, read once; ``where`` names it in the messages, ``kind`` says
    what it should be (``a CSV file``) and ``hint`` (``: keep ...``) ends the message of a
    file beyond the cap.

    Raises
    ------
    DataError
        The file is missing, a folder, unreadable, larger than ``max_bytes``, binary or not
        UTF-8.
    """
    raw = _read(path, where, max_bytes, kind, hint)
    if b"\x00" in raw:
        raise DataError(f"{where} is a binary file, not {kind}")
    try:
        return raw.decode("utf-8-sig")
    except UnicodeDecodeError:
        raise DataError(f"{where} is not UTF-8 text (a binary file?), not {kind}") from None


class _Lines:
    """The text's lines without comments and blank lines, remembering where a record began."""

    def __init__(self, text: str) -> None:
        self.text = text
        self.first = 0
        self.fresh = True

    def __iter__(self) -> Iterator[str]:
        for no, line in enumerate(io.StringIO(self.text, newline=""), start=1):
            if not line.strip() or line.lstrip().startswith("#"):
                continue
            if self.fresh:
                self.first, self.fresh = no, False
            yield line


def records(text: str, where: str, by_line: bool = False) -> Iterator[tuple[int, list[str]]]:
    """``(line, cells)`` of every CSV record of ``text``, the header included; a broken
    record is a one-line :class:`DataError` naming ``where`` and the record: ``row k (line
    L)`` (data rows counted from 1), or ``row L`` with ``by_line`` (the plain format numbers
    its rows by their lines)."""
    lines = _Lines(text)
    reader = csv.reader(lines, strict=True)
    count = 0
    while True:
        try:
            cells = next(reader)
        except StopIteration:
            return
        except csv.Error as exc:
            if by_line:
                at = f"row {lines.first}"
            else:
                at = f"row {count} (line {lines.first})" if count else f"line {lines.first}"
            reason = str(exc)
            if "field larger than field limit" in reason:
                reason = (
                    f"a cell is longer than {csv.field_size_limit()} characters (a number has "
                    "at most 100)"
                )
            raise DataError(f"{where} {at}: not valid CSV: {reason}") from None
        yield lines.first, cells
        lines.fresh = True
        count += 1
