"""Running the command line in-process for the CLI tests."""

from __future__ import annotations

import pytest

from mumodel.numeric.cli import main


def run_exit(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str, str]:
    """``(status, stdout, stderr)`` of ``mumodel ARGV``, argparse's errors (SystemExit)
    included."""
    try:
        code = main(list(argv))
    except SystemExit as exc:
        code = int(exc.code or 0)
    out, err = capsys.readouterr()
    return code, out, err
