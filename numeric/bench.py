"""Benchmarks: wall time and peak memory against the issues' floors and against baselines.

Benchmarks are not tests: ``mumodel bench`` prints, for every case, the best time over
``repeat`` runs, the floor the issues set, the ratio time/floor, and where a case has a
baseline (a plain NumPy loop, or a bare Python start-up) the ratio against it.  Whole-process
cases run the command line in a fresh interpreter, start-up included.
"""

from __future__ import annotations

import math
import os
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

__all__ = ["BASELINE_CHUNK", "CASES", "BenchResult", "run_cases"]


@dataclass(frozen=True)
class BenchResult:
    """One benchmark row."""

    name: str
    seconds: float
    floor: float | None
    baseline_name: str = ""
    baseline_seconds: float | None = None
    baseline_floor_ratio: float | None = None
    peak_mib: float | None = None
    note: str = ""

    @property
    def floor_ratio(self) -> float | None:
        """``seconds / floor`` (below 1 meets the floor)."""
        return None if self.floor is None else self.seconds / self.floor

    @property
    def baseline_ratio(self) -> float | None:
        """``seconds / baseline_seconds``."""
        if self.baseline_seconds is None or self.baseline_seconds == 0:
            return None
        return self.seconds / self.baseline_seconds

    @property
    def ok(self) -> bool:
        """Whether the floor (and the baseline ratio bound, if any) is met."""
        fr = self.floor_ratio
        br, bound = self.baseline_ratio, self.baseline_floor_ratio
        return (fr is None or fr <= 1.0) and (br is None or bound is None or br <= bound)


def _best(fn: Callable[[], object], repeat: int) -> float:
    best = math.inf
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best


_WRAPPER = (
    "import sys\n"
    "from mumodel.numeric.cli import main\n"
    "rc = main(sys.argv[1:])\n"
    "try:\n"
    "    hwm = [l for l in open('/proc/self/status') if l.startswith('VmHWM')][0].split()[1]\n"
    "except OSError:\n"
    "    import resource\n"
    "    hwm = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss\n"
    "sys.stderr.write('\\nPEAK_KIB=%s\\n' % hwm)\n"
    "raise SystemExit(rc)\n"
)
"""Runs the CLI and reports its peak resident memory (VmHWM, reset by exec, unlike
``ru_maxrss`` which a forked child inherits from a large parent)."""


def _process(argv: list[str], repeat: int) -> tuple[float, float | None, str]:
    """Best wall time of ``mumodel ARGV`` in a fresh interpreter, its peak RSS (MiB), note."""
    best, peak, note = math.inf, None, ""
    env = dict(os.environ, MPLBACKEND="Agg")
    for _ in range(repeat):
        t0 = time.perf_counter()
        proc = subprocess.run(
            [sys.executable, "-c", _WRAPPER, *argv],
            capture_output=True,
            text=True,
            check=False,
            env=env,
        )
        best = min(best, time.perf_counter() - t0)
        for line in proc.stderr.splitlines():
            if line.startswith("PEAK_KIB="):
                peak = int(line.split("=")[1]) / 1024
        if proc.returncode != 0:
            note = f"exit {proc.returncode}: {proc.stderr.strip().splitlines()[0][:80]}"
    return best, peak, note


def _python_startup(repeat: int) -> float:
    return _best(lambda: subprocess.run([sys.executable, "-c", "pass"], check=True), repeat)


def case_single_chain(repeat: int, quick: bool) -> list[BenchResult]:
    """One configuration of 10^6 grains (issue 2 floor: < 1 s)."""
    from mumodel.numeric.packing import Packing
    from mumodel.numeric.solvers import solve_P

    n = 10**5 if quick else 10**6
    p = Packing.profile(grains=n, b=-0.1, c=0.5, P0=80.8)
    base = _best(lambda: np.cumsum(p.mu, axis=1), repeat)
    out = []
    for method in ("closed", "iterative"):
        t = _best(lambda m=method: solve_P(p, m), repeat)  # type: ignore[misc]
        out.append(BenchResult(f"solve 1 x {n:.0e} ({method})", t, 1.0, "numpy cumsum of mu", base))
    return out


def case_many_chains(repeat: int, quick: bool) -> list[BenchResult]:
    """10^4 configurations x 10^3 grains (issue 2 floor: < 1 s)."""
    from mumodel.numeric.packing import Packing
    from mumodel.numeric.solvers import solve_P

    k = 10**3 if quick else 10**4
    rng = np.random.default_rng(1)
    p = Packing.from_arrays(
        mu=rng.uniform(0.63, 0.73, (k, 1000)), sigma=rng.uniform(0.25, 0.27, (k, 1000))
    )
    base = _best(lambda: np.cumsum(p.mu, axis=1), repeat)
    out = []
    for method in ("iterative", "closed"):
        t = _best(lambda m=method: solve_P(p, m), repeat)  # type: ignore[misc]
        out.append(
            BenchResult(f"solve {k:.0e} x 1e3 ({method})", t, 1.0, "numpy cumsum of mu", base)
        )
    return out


def case_cli(repeat: int, quick: bool) -> list[BenchResult]:
    """Whole-process CLI runs: start-up, one k_J curve of 1000 points (floor < 1 s)."""
    py = _python_startup(repeat)
    t_solve, peak_s, note_s = _process(["solve", "--grains", "1", "--format", "csv"], repeat)
    t_kj, peak_k, note_k = _process(
        ["kj", "--mu", "0.65", "--mu-w", "0.001:1:1000", "--format", "csv"], repeat
    )
    return [
        BenchResult(
            "cli start-up: solve --grains 1",
            t_solve,
            None,
            "python -c pass",
            py,
            peak_mib=peak_s,
            note=note_s,
        ),
        BenchResult(
            "cli kj, 1000 points", t_kj, 1.0, "python -c pass", py, peak_mib=peak_k, note=note_k
        ),
    ]


BASELINE_CHUNK = 10**4
"""Configurations per call of the in-memory ensemble baseline (about 0.6 GiB at 10^3 grains;
all 10^5 at once took 5.4 GB).  Its time is linear in K, so the chunks' sum is its time."""


def case_ensemble(repeat: int, quick: bool) -> list[BenchResult]:
    """``mumodel ensemble`` 10^5 x 10^3, whole process, against the plain NumPy baseline
    (floor: no slower than 1.5x the baseline; memory bounded).  The bench process itself
    stays below about 1 GiB: the baseline runs in chunks of :data:`BASELINE_CHUNK`."""
    try:
        from mumodel.numeric import ensemble
    except ImportError:
        return [BenchResult("ensemble", math.nan, None, note="mumodel.numeric.ensemble missing")]
    k = 10**4 if quick else 10**5
    chunk = min(k, BASELINE_CHUNK)

    def baseline() -> None:
        # no quantiles in the baseline (the ensemble computes them too): a conservative ratio;
        # the baseline holds all K x N numbers at once, so it runs on chunks of configurations
        for _ in range(k // chunk):
            ensemble.baseline_numpy(
                chunk, 1000, (0.63, 0.73), (0.25, 0.27), math.pi / 4, 10.0, 1, quantiles=()
            )

    base = _best(baseline, 1)
    t, peak, note = _process(
        [
            "ensemble",
            "--configs",
            str(k),
            "--grains",
            "1000",
            "--mu-range",
            "0.63",
            "0.73",
            "--sigma-range",
            "0.25",
            "0.27",
            "--seed",
            "1",
            "--format",
            "json",
        ],
        1,
    )
    return [
        BenchResult(
            f"ensemble {k:.0e} x 1e3 (process)",
            t,
            None,
            "plain NumPy loop, same draws, no quantiles",
            base,
            baseline_floor_ratio=1.5,
            peak_mib=peak,
            note=note,
        )
    ]


def case_documents(repeat: int, quick: bool) -> list[BenchResult]:
    """``mumodel figures`` (floor 20 s) and ``mumodel derive`` without PDF (floor 30 s)."""
    out = []
    with tempfile.TemporaryDirectory() as tmp:
        t, peak, note = _process(["figures", "--out", os.path.join(tmp, "fig")], 1)
        out.append(BenchResult("figures, all six (process)", t, 20.0, peak_mib=peak, note=note))
        t, peak, note = _process(["derive", "--out", os.path.join(tmp, "der")], 1)
        out.append(BenchResult("derive, no pdf (process, cold)", t, 30.0, peak_mib=peak, note=note))
    return out


CASES: dict[str, Callable[[int, bool], list[BenchResult]]] = {
    "single-chain": case_single_chain,
    "many-chains": case_many_chains,
    "cli": case_cli,
    "ensemble": case_ensemble,
    "documents": case_documents,
}
"""Benchmark groups in the order they run."""


def run_cases(
    names: list[str] | None = None, repeat: int = 3, quick: bool = False
) -> list[BenchResult]:
    """Run the named groups (all by default)."""
    out: list[BenchResult] = []
    for name in names or list(CASES):
        out.extend(CASES[name](repeat, quick))
    return out
