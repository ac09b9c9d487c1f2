"""Progress goes to standard error as a tqdm bar, only on a terminal; ``--quiet`` silences it;
standard output carries results only."""

from __future__ import annotations

import fcntl
import os
import pty
import struct
import subprocess
import sys
import termios
from pathlib import Path

import pytest

from mumodel.numeric import progress as progress_module
from mumodel.numeric.progress import progress_bar

CLI = [sys.executable, "-m", "mumodel.numeric.cli"]
ENV = dict(os.environ, MPLBACKEND="Agg")


def _run_with_tty_stderr(argv: list[str]) -> tuple[int, str, str]:
    master, slave = pty.openpty()
    fcntl.ioctl(slave, termios.TIOCSWINSZ, struct.pack("HHHH", 30, 100, 0, 0))
    proc = subprocess.Popen([*CLI, *argv], stdout=subprocess.PIPE, stderr=slave, env=ENV)
    os.close(slave)
    chunks = []
    while True:
        try:
            chunk = os.read(master, 65536)
        except OSError:  # the child closed the terminal
            break
        if not chunk:
            break
        chunks.append(chunk)
    out, _ = proc.communicate(timeout=300)
    os.close(master)
    return proc.returncode, out.decode(), b"".join(chunks).decode(errors="replace")


@pytest.mark.parametrize(
    "argv",
    [
        ["envelope", "--grains", "30"],
        ["reproduce", "--skip", "audit,derivation", "--figures", "5", "--format", "png"],
    ],
    ids=["envelope", "reproduce"],
)
def test_progress_on_a_terminal_only(tmp_path: Path, argv: list[str]) -> None:
    # reproduce, the composite command, once on a terminal; the quiet and the piped runs on
    # a quick command (the rule is the one progress_bar for every command)
    out_dir = ["--out", str(tmp_path / "a")] if argv[0] == "reproduce" else []
    code, out, err = _run_with_tty_stderr([*argv, *out_dir])
    assert code == 0
    assert "%|" in err  # tqdm's bar
    assert "%|" not in out
    assert "\r" not in out
    if argv[0] == "reproduce":
        return
    code, out, err = _run_with_tty_stderr([*argv, "--quiet"])
    assert code == 0
    assert err == ""
    proc = subprocess.run([*CLI, *argv], capture_output=True, text=True, env=ENV, check=False)
    assert proc.returncode == 0
    assert proc.stderr == ""  # not a terminal: no bar


def test_a_bar_starts_no_thread(monkeypatch: pytest.MonkeyPatch) -> None:
    """Commands fork workers after showing progress: a bar must leave no thread behind."""
    import threading

    monkeypatch.setattr(progress_module, "wanted", lambda quiet: True)
    before = threading.active_count()
    with progress_bar(3, "work") as bar:
        bar.update()
        assert threading.active_count() == before
    assert threading.active_count() == before
