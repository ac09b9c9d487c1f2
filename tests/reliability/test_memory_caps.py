"""Inputs at their caps are refused or run within 1 GiB of address space
(``resource.setrlimit``): a MemoryError or a kill would fail the test.  The peaks of the
commands at their size caps (solve, kj) are measured by ``benchmarks/run.py --only caps``."""

from __future__ import annotations

import json
import os
import resource
import subprocess
import sys
from pathlib import Path

import pytest

LIMIT = 2**30


def _limited() -> None:
    resource.setrlimit(resource.RLIMIT_AS, (LIMIT, LIMIT))


BENCHMARKS = Path(__file__).resolve().parents[2] / "benchmarks" / "run.py"


def _run(*argv: str, keep: bool = False) -> subprocess.CompletedProcess[bytes]:
    command = (
        [str(BENCHMARKS), *argv[1:]] if argv[0] == "bench" else ["-m", "mumodel.numeric.cli", *argv]
    )
    return subprocess.run(
        [sys.executable, *command],
        stdout=subprocess.PIPE if keep else subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        preexec_fn=_limited,
        env=dict(os.environ, MPLBACKEND="Agg", OPENBLAS_NUM_THREADS="1"),
        check=False,
    )


def test_bench_ensemble_fits_1_gib() -> None:
    """``--quick`` runs ``mumodel ensemble`` and the baseline script as processes (10^4 x 10^3)."""
    from bench_cases import find_baseline

    if find_baseline() is None:
        pytest.skip("../shared/bench/ensemble_baseline.py is not present")
    proc = _run(
        "bench", "--only", "ensemble", "--quick", "--repeat", "1", "--format", "json", keep=True
    )
    assert proc.returncode == 0, proc.stderr.decode()[-500:]
    row = json.loads(proc.stdout)["results"][0]  # mumodel ensemble against the baseline script
    assert not row["note"].startswith(("exit", "baseline exit"))  # both ran within the limit
    assert row["baseline_seconds"] > 0


def test_paper_at_the_size_cap_fits_1_gib(tmp_path: Path) -> None:
    from mumodel.symbolic.parsing.source import PAPER_MAX_BYTES

    paper = tmp_path / "p.tex"
    paper.write_text("\\[" + "{" * (PAPER_MAX_BYTES - 4) + "\\]")
    proc = _run("verify", "--paper", str(paper))
    assert proc.returncode == 2  # none of the paper's labels: one line, within the limit
    assert proc.stderr.decode().count("\n") == 1


def test_kj_compare_adds_no_column_per_pair() -> None:
    """The classical ratios depend on mu alone, so ``--compare`` must not store one value per
    (mu, mu_w) pair: four such columns of doubles add 64 MB at the pair cap, enough to take
    ``kj --compare`` beyond the README's 0.2 GiB.  Measured with tracemalloc (NumPy reports its
    buffers to it) as the growth of the peak while the command's columns are built, here
    under 4 bytes per pair -- one column of doubles is 8."""
    import tracemalloc

    import numpy as np

    from mumodel.numeric.cli.kj import columns

    pairs = 10**6
    mu, mu_w = np.array([0.5, 0.6]), np.linspace(0.01, 0.2, pairs // 2)

    def peak(compare: bool) -> int:
        tracemalloc.start()
        try:
            cols = columns(mu, mu_w, np.pi / 4, compare=compare)
            assert len(cols["mu"]) == pairs
            return tracemalloc.get_traced_memory()[1]
        finally:
            tracemalloc.stop()

    plain, compared = peak(False), peak(True)
    assert compared - plain < 4 * pairs, (plain, compared)
