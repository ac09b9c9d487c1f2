"""Benchmarks: wall time and peak memory against the issues' floors and against baselines.

Benchmarks are not tests: ``python benchmarks/run.py`` prints, for every case, the best time over
``repeat`` runs, the floor the issues set, the ratio time/floor, and where a case has a
baseline (a plain NumPy loop, or a bare Python start-up) the ratio against it.  Whole-process
cases run the command line in a fresh interpreter, start-up included.
"""

from __future__ import annotations

import json
import math
import os
import resource
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from mumodel.numeric import _kernels as kern
from mumodel.numeric.ensemble import (
    DEFAULT_QUANTILES,
    EnsembleSpec,
    EnsembleStats,
    draw_packings,
)
from mumodel.numeric.fit import FitSetup, make_model
from mumodel.numeric.io import write_csv
from mumodel.numeric.packing import Packing
from mumodel.numeric.paper import FIG4, FIT_BENCH_SEED
from mumodel.numeric.solvers import solve_P

__all__ = ["CASES", "BenchResult", "baseline_numpy", "find_baseline", "run_cases"]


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
    peak_bound_mib: float | None = None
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
        """Whether the floor, the baseline ratio bound and the memory bound (if any) are met."""
        fr = self.floor_ratio
        br, bound = self.baseline_ratio, self.baseline_floor_ratio
        pk, pb = self.peak_mib, self.peak_bound_mib
        return (
            (fr is None or fr <= 1.0)
            and (br is None or bound is None or br <= bound)
            and (pk is None or pb is None or pk <= pb)
            and not (bound is not None and br is None)
        )


def _best(fn: Callable[[], object], repeat: int) -> float:
    best = math.inf
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best


_WRAPPER = (
    "import resource, sys\n"
    "from mumodel.numeric.cli import main\n"
    "from mumodel.numeric.pool import children_started\n"
    "rc = main(sys.argv[1:])\n"
    "try:\n"
    "    hwm = [l for l in open('/proc/self/status') if l.startswith('VmHWM')][0].split()[1]\n"
    "except OSError:\n"
    "    hwm = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss\n"
    "kids = children_started()\n"
    "child = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss if kids else 0\n"
    "sys.stderr.write('\\nPEAK_KIB=%d\\nCHILDREN=%d\\nCHILD_PEAK_KIB=%d\\n'\n"
    "                 % (int(hwm) + kids * child, kids, child))\n"
    "raise SystemExit(rc)\n"
)
"""Runs the CLI and reports its peak resident memory: its own (VmHWM, reset by exec, unlike
``ru_maxrss`` which a forked child inherits from a large parent) plus, when it forked
children (:func:`~mumodel.numeric.pool.children_started`), that many times the largest
child's (``RUSAGE_CHILDREN``'s ``ru_maxrss``: the children are reaped by then).  A child's
peak counts the pages it shares with the parent too, so the sum is an upper bound."""


def _peak(stderr: str) -> tuple[float | None, str]:
    """The peak (MiB) a wrapper reported, and how it is made up when children ran."""
    found = {}
    for line in stderr.splitlines():
        key, sep, value = line.partition("=")
        if sep and key in ("PEAK_KIB", "CHILDREN", "CHILD_PEAK_KIB"):
            found[key] = int(value)
    if "PEAK_KIB" not in found:
        return None, ""
    total, kids, child = found["PEAK_KIB"], found.get("CHILDREN", 0), found.get("CHILD_PEAK_KIB", 0)
    how = ""
    if kids:
        how = (
            f"peak = this process {(total - kids * child) / 1024:.1f} MiB + {kids} forked "
            f"{'child' if kids == 1 else 'children'} x {child / 1024:.1f} MiB (the largest, "
            "RUSAGE_CHILDREN; pages shared with the parent counted in each)"
        )
    return total / 1024, how


def _process(argv: list[str], repeat: int, expect: int = 0) -> tuple[float, float | None, str]:
    """Best wall time of ``mumodel ARGV`` in a fresh interpreter, its peak RSS (MiB), note.

    The note reports an exit status other than ``expect``.
    """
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
        peak = _peak(proc.stderr)[0]
        if proc.returncode != expect:
            first = (proc.stderr.strip().splitlines() or [""])[0]
            note = f"exit {proc.returncode}: {first[:80]}"
    return best, peak, note


def _python_startup(repeat: int) -> float:
    return _best(lambda: subprocess.run([sys.executable, "-c", "pass"], check=True), repeat)


def case_single_chain(repeat: int, quick: bool) -> list[BenchResult]:
    """One configuration of 10^6 grains (floor: < 1 s)."""
    n = 10**5 if quick else 10**6
    p = Packing.profile(grains=n, b=-0.1, c=0.5, P0=80.8)
    base = _best(lambda: np.cumsum(p.mu, axis=1), repeat)
    out = []
    for method in ("closed", "iterative"):
        t = _best(lambda m=method: solve_P(p, m), repeat)  # type: ignore[misc]
        out.append(BenchResult(f"solve 1 x {n:.0e} ({method})", t, 1.0, "numpy cumsum of mu", base))
    return out


def case_many_chains(repeat: int, quick: bool) -> list[BenchResult]:
    """10^4 configurations x 10^3 grains (floor: < 1 s)."""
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


ENSEMBLE_ARGS = ("--mu-range", "0.63", "0.73", "--sigma-range", "0.25", "0.27")
"""The ranges of the ensemble floor (the paper's Fig. 2), as the baseline script uses them."""

ENSEMBLE_FLOOR_RATIO = 0.75
"""The ensemble floor: ``mumodel ensemble`` within 0.75 x the time of the baseline script."""

ENSEMBLE_PEAK_MIB = 256.0
"""The ensemble's memory bound at 10^5 x 10^3 (peak resident memory of the process plus its
forked workers')."""

BASELINE_SCRIPT = Path("shared") / "bench" / "ensemble_baseline.py"
"""The named baseline of the ensemble floor, looked for beside the repository (``../shared``)."""


def find_baseline(start: Path | None = None) -> Path | None:
    """``shared/bench/ensemble_baseline.py`` in the nearest folder above ``start`` that has it
    (default: this source file), or None."""
    here = (start or Path(__file__)).resolve()
    for folder in here.parents:
        candidate = folder / BASELINE_SCRIPT
        if candidate.is_file():
            return candidate
    return None


_SCRIPT_WRAPPER = (
    "import runpy, sys\n"
    "path = sys.argv[1]\n"
    "sys.argv = sys.argv[1:]\n"
    "runpy.run_path(path, run_name='__main__')\n"
    "hwm = [l for l in open('/proc/self/status') if l.startswith('VmHWM')][0].split()[1]\n"
    "sys.stderr.write('\\nPEAK_KIB=%s\\n' % hwm)\n"
)
"""Runs a script and reports its peak resident memory, as :data:`_WRAPPER` does for the CLI."""


def _children_cpu() -> float:
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def _timed(cmd: list[str]) -> tuple[float, float, float | None, str, str, str]:
    """Wall time, CPU time (user + system, all threads and children), peak RSS (MiB), stdout,
    a note (non-zero exit) and how the peak is made up, of one process."""
    env = dict(os.environ, MPLBACKEND="Agg")
    c0 = _children_cpu()
    t0 = time.perf_counter()
    proc = subprocess.run(cmd, capture_output=True, text=True, check=False, env=env)
    seconds = time.perf_counter() - t0
    cpu = _children_cpu() - c0
    peak, how = _peak(proc.stderr)
    note = ""
    if proc.returncode != 0:
        lines = proc.stderr.strip().splitlines() or [""]
        note = f"exit {proc.returncode}: {lines[0][:80]}"
    return seconds, cpu, peak, proc.stdout, note, how


def _agreement(ours: str, base: str, configs: int) -> str:
    """How far the two means are apart, in standard errors of their difference (the two
    programs draw different random packings, so they agree only statistically)."""
    try:
        a, b = json.loads(ours), json.loads(base)
        mean_a, mean_b = np.asarray(a["mean"]), np.asarray(b["mean"])
        std = np.maximum(np.asarray(a["std"]), np.asarray(b["std"]))
    except (ValueError, KeyError, TypeError):
        return "outputs not comparable"
    se = std * math.sqrt(2.0 / configs)
    z = float(np.max(np.abs(mean_a - mean_b) / np.where(se > 0, se, np.inf)))
    return f"means within {z:.1f} standard errors of the baseline's"


def case_ensemble(repeat: int, quick: bool) -> list[BenchResult]:
    """``mumodel ensemble`` 10^5 x 10^3 (default output: quantiles, min, max) and the named
    baseline script, both as whole processes, run alternately ``repeat`` times (best time of
    each).  Floor: at most 0.75 x the baseline's time; peak memory (the largest of the runs,
    forked workers included, :data:`_WRAPPER`) at most 256 MiB."""
    k = 10**4 if quick else 10**5
    name = f"ensemble {k:.0e} x 1e3 (process)"
    ours_cmd = [
        sys.executable,
        "-c",
        _WRAPPER,
        "ensemble",
        "--configs",
        str(k),
        "--grains",
        "1000",
        *ENSEMBLE_ARGS,
        "--format",
        "json",
    ]
    script = find_baseline()
    best, cpu, peak, note, out, how = math.inf, math.nan, None, "", "", ""
    base_best, base_cpu, base_peak, base_out = math.inf, math.nan, None, ""
    for _ in range(repeat):
        if script is not None:
            cmd = [sys.executable, "-c", _SCRIPT_WRAPPER, str(script), str(k), "1000"]
            t, c, p, base_run, base_note, _ = _timed(cmd)
            if base_note:
                note = f"baseline {base_note}"
            elif t < base_best:
                base_best, base_cpu, base_peak, base_out = t, c, p, base_run
        t, c, p, run, run_note, run_how = _timed(ours_cmd)
        note = run_note or note
        if t < best:
            best, cpu, out = t, c, run
        if p is not None and (peak is None or p > peak):  # memory: the largest of the runs
            peak, how = p, run_how
    if script is None:
        note = note or f"baseline {BASELINE_SCRIPT} not found above {Path(__file__).parent}"
    elif not note:
        note = (
            f"{_agreement(out, base_out, k)}; CPU {cpu:.2f} s (all processes) against "
            f"{base_cpu:.2f} s"
        )
    if how:
        note = f"{note}; {how}"
    rows = [
        BenchResult(
            name,
            best,
            None,
            "shared/bench/ensemble_baseline.py (process)",
            base_best if script is not None else None,
            baseline_floor_ratio=ENSEMBLE_FLOOR_RATIO,
            peak_mib=peak,
            peak_bound_mib=ENSEMBLE_PEAK_MIB,
            note=note,
        )
    ]
    if script is not None:
        rows.append(
            BenchResult(
                "  the baseline script itself",
                base_best,
                None,
                peak_mib=base_peak,
                note="plain NumPy loop over depth, mean and std only",
            )
        )
    return rows


def baseline_numpy(
    configs: int,
    grains: int,
    mu_range: tuple[float, float],
    sigma_range: tuple[float, float],
    alpha_rad: float,
    mass: float,
    seed: int,
    *,
    quantiles: Sequence[float] = DEFAULT_QUANTILES,
) -> EnsembleStats:
    """The ensemble's statistics as one plain NumPy program holding everything in memory.

    The same draws (:func:`~mumodel.numeric.ensemble.draw_packings`) with the recursion's
    ``mu``-form kernels, all ``K x N`` coefficients and forces at once (memory grows with
    ``K * N``), stepped along the grains over ``(N, K)`` arrays, and ``numpy.mean``,
    ``numpy.std``, ``numpy.quantile``.  An independent path for checking the streamed
    statistics on small ensembles; it is not the ensemble floor's baseline (that is the
    script :data:`BASELINE_SCRIPT`, timed as a process).

    Examples
    --------
    >>> from mumodel.numeric.ensemble import ensemble_stats
    >>> b = baseline_numpy(50, 10, (0.63, 0.73), (0.25, 0.27), math.pi / 4, 10.0, seed=2)
    >>> s = ensemble_stats(50, 10, (0.63, 0.73), (0.25, 0.27), math.pi / 4, 10.0, seed=2)
    >>> bool(np.allclose(b.mean, s.mean, rtol=1e-13, atol=0))
    True
    """
    spec = EnsembleSpec(configs, grains, mu_range, sigma_range, alpha_rad, mass, seed)
    levels = tuple(float(q) for q in quantiles)
    mu, sigma = draw_packings(spec)
    mu_prev = np.concatenate([mu[:, :1], mu[:, :-1]], axis=1)
    source = np.ascontiguousarray(kern.recursion_source(mass, 1.0, sigma, mu, alpha_rad).T)
    gain = np.ascontiguousarray(kern.recursion_gain(sigma, mu_prev, alpha_rad, mu, alpha_rad).T)
    P = np.empty((grains, configs))
    x = np.zeros(configs)
    for j in range(grains):
        x = source[j] + gain[j] * x
        P[j] = x
    qs = np.asarray(np.quantile(P, levels, axis=1)).reshape(len(levels), grains)
    return EnsembleStats(
        configs=configs,
        grains=grains,
        mean=P.mean(axis=1),
        std=P.std(axis=1),
        minimum=P.min(axis=1),
        maximum=P.max(axis=1),
        levels=levels,
        quantiles=qs,
        quantile_method="exact" if levels else "none",
        quantile_resolution=np.zeros(grains),
        filled_mass=mass * np.arange(1, grains + 1, dtype=np.float64),
        parameters={"baseline": True, "seed": seed},
    )


def case_documents(repeat: int, quick: bool) -> list[BenchResult]:
    """Whole processes: figures (floor 20 s), derive without PDF (30 s), check-formula equal and
    different (1.5 s each), verify --format json with the audit computed and read from the
    cache (5 s each) and reproduce (15 s; skipped by --quick).  The cache folder is a
    temporary one (never the user's); every run but the warm verify computes the audit."""
    with tempfile.TemporaryDirectory() as tmp:
        # the child processes' cache: a folder of this run's, and on
        changed = {"MUMODEL_CACHE_DIR": os.path.join(tmp, "cache"), "MUMODEL_NO_CACHE": "0"}
        before = {k: os.environ.get(k) for k in changed}
        os.environ.update(changed)
        try:
            out = _documents(tmp, repeat, quick)
        finally:
            for k, v in before.items():
                if v is None:
                    del os.environ[k]
                else:
                    os.environ[k] = v
    return out


def _documents(tmp: str, repeat: int, quick: bool) -> list[BenchResult]:
    out = []
    saturation = r"\frac{m g}{2 \mu_w \vartheta}"
    t, peak, note = _process(["figures", "--out", os.path.join(tmp, "fig")], 1)
    out.append(BenchResult("figures, all (process)", t, 20.0, peak_mib=peak, note=note))
    t, peak, note = _process(["derive", "--out", os.path.join(tmp, "der"), "--no-cache"], 1)
    out.append(BenchResult("derive, no pdf (process, cold)", t, 30.0, peak_mib=peak, note=note))
    for label, formula, status in (
        ("equal", saturation, 0),
        ("different", saturation.replace("2", "3"), 1),
    ):
        argv = ["check-formula", formula, "--against", "saturation"]
        t, peak, note = _process(argv, repeat, expect=status)
        out.append(BenchResult(f"check-formula, {label}", t, 1.5, peak_mib=peak, note=note))
    t, peak, note = _process(["verify", "--format", "json", "--no-cache"], 1)
    out.append(BenchResult("verify --format json (computed)", t, 5.0, peak_mib=peak, note=note))
    _process(["verify", "--format", "json"], 1)  # leaves the entries in the cache
    t, peak, note = _process(["verify", "--format", "json"], repeat)
    out.append(BenchResult("verify --format json (cached)", t, 5.0, peak_mib=peak, note=note))
    if not quick:
        argv = ["reproduce", "--out", os.path.join(tmp, "rep"), "--no-cache"]
        t, peak, note = _process(argv, 1)
        out.append(BenchResult("reproduce (with PDF)", t, 15.0, peak_mib=peak, note=note))
    return out


def _fit_data(path: str, kind: str, points: int, grains: int | None = None) -> None:
    """A synthetic curve from the model plus seeded noise (0.3 g), with an uncertainty column:
    one point per contact, or ``points`` evenly over ``grains`` grains (between contacts)."""
    if kind == "homogeneous":
        model, theta = make_model(kind, FitSetup()), [FIG4.mu0, FIG4.sigma]
    else:
        setup = FitSetup(overweight=FIG4.overweight, sigma=FIG4.sigma)
        model, theta = make_model(kind, setup), [FIG4.mu0, -FIG4.b, FIG4.c]
    if grains is None:
        x = FIG4.mass * np.arange(1, points + 1, dtype=np.float64)
    else:
        x = np.linspace(FIG4.mass / 3, FIG4.mass * grains, points)
    y, _ = model.evaluate(np.asarray(theta), x)
    y = y + np.random.default_rng(FIT_BENCH_SEED).normal(0.0, 0.3, points)
    rows = [[float(a), float(b), 0.3] for a, b in zip(x, y, strict=True)]
    write_csv(path, ["filled_mass", "apparent_mass", "uncertainty"], rows)


def case_fit(repeat: int, quick: bool) -> list[BenchResult]:
    """``mumodel fit``, whole process: a 60-point homogeneous and a 50-point profile fit
    (floor: under 2 s each), against a bare Python start-up; and the row cap, 10^6 points on
    2000 grains with the table report (10^5 with ``--quick``; floor 60 s, resp. 10 s, and a
    peak under 1 GiB): time linear in the rows."""
    py = _python_startup(repeat)
    out = []
    with tempfile.TemporaryDirectory() as tmp:
        for kind, points, extra in (
            ("homogeneous", 60, []),
            ("profile", 50, ["--overweight", "80.8", "--sigma", "0.25"]),
        ):
            path = os.path.join(tmp, f"{kind}.csv")
            _fit_data(path, kind, points)
            argv = ["fit", path, "--model", kind, *extra, "--format", "json"]
            t, peak, note = _process(argv, repeat)
            out.append(
                BenchResult(
                    f"fit {kind}, {points} points (process)",
                    t,
                    2.0,
                    "python -c pass",
                    py,
                    peak_mib=peak,
                    note=note,
                )
            )
        points, floor = (10**5, 10.0) if quick else (10**6, 60.0)
        path = os.path.join(tmp, "many.csv")
        _fit_data(path, "homogeneous", points, grains=2000)
        t, peak, note = _process(["fit", path, "--model", "homogeneous"], 1)
        out.append(
            BenchResult(
                f"fit homogeneous, {points} points on 2000 grains, table (process)",
                t,
                floor,
                peak_mib=peak,
                peak_bound_mib=1024.0,
                note=note,
            )
        )
    return out


def case_envelope(repeat: int, quick: bool) -> list[BenchResult]:
    """``mumodel envelope``, every contact min and max, as a whole process (floors: 50 grains
    under 3 s, 200 grains under 15 s; the caps, 2000 grains with the moment balance and 1000
    with rolling resistance, under 60 s)."""
    variants = [
        ("paper cones", []),
        ("paper cones + moment", ["--torque"]),
        ("Coulomb cones + moment + rolling 0.05", ["--torque", "--cones", "coulomb", "--rolling",
                                                   "0.05"]),
    ]  # fmt: skip
    sizes = [(50, 3.0)] if quick else [(50, 3.0), (200, 15.0)]
    py = _python_startup(repeat)
    out = []
    for grains, floor in sizes:
        for label, extra in variants:
            argv = ["envelope", "--grains", str(grains), "--format", "csv", *extra]
            t, peak, note = _process(argv, 1 if grains > 50 else repeat)
            out.append(
                BenchResult(
                    f"envelope {grains} grains, {label} (process)",
                    t,
                    floor,
                    "python -c pass",
                    py,
                    peak_mib=peak,
                    note=note,
                )
            )
    caps = [] if quick else [
        ("paper cones + moment, the cap", ["--grains", "2000", "--torque"]),
        ("paper cones + moment + rolling 0.2, the rolling cap",
         ["--grains", "1000", "--torque", "--rolling", "0.2"]),
    ]  # fmt: skip
    for label, extra in caps:
        t, peak, note = _process(["envelope", "--format", "csv", *extra], 1)
        out.append(
            BenchResult(
                f"envelope {label} (process)",
                t,
                60.0,
                "python -c pass",
                py,
                peak_mib=peak,
                note=note,
            )
        )
    return out


def case_sample(repeat: int, quick: bool) -> list[BenchResult]:
    """``mumodel sample``, paper cones, 4 chains until every contact's P has bulk and tail ESS
    >= 400 and R-hat <= 1.01, as a whole process (floors: 10 grains under 20 s, 50 grains
    under 3 min)."""
    sizes = [(10, 20.0)] if quick else [(10, 20.0), (50, 180.0)]
    out = []
    for grains, floor in sizes:
        argv = ["sample", "--grains", str(grains), "--format", "csv"]
        t, peak, note = _process(argv, 1 if grains > 10 else repeat)
        name = f"sample {grains} grains, ESS >= 400 (process)"
        out.append(BenchResult(name, t, floor, peak_mib=peak, note=note))
    return out


def case_pack(repeat: int, quick: bool) -> list[BenchResult]:
    """``mumodel pack``, 1000 grains in a box 30 mean diameters wide until settled, as a whole
    process (floor: under 60 s, peak memory under 1 GiB)."""
    grains = 100 if quick else 1000
    out = []
    with tempfile.TemporaryDirectory() as tmp:
        argv = ["pack", "--grains", str(grains), "--width", "30", "--out", f"{tmp}/p"]
        t, peak, note = _process(argv, 1 if grains > 100 else repeat)
        out.append(
            BenchResult(
                f"pack {grains} grains, width 30 (process)",
                t,
                60.0,
                peak_mib=peak,
                peak_bound_mib=1024.0,
                note=note,
            )
        )
    return out


def _triangular_packing(folder: str, width: int, rows: int) -> int:
    """A perfect triangular packing of equal disks (diameter 1) between a floor and two
    walls, ``width`` disks in the even rows and ``width - 1`` in the odd ones, friction 0.5
    everywhere, written in the plain format with its contacts found from the geometry; the
    number of grains.  The lattice is the most degenerate network there is (every grain
    with six contacts, walls and floor in a line of contacts): a hard case for the
    programmes."""
    from mumodel.numeric.network.packing import Boundary, Network
    from mumodel.numeric.network.plain import find_contacts, write_plain

    xy = [
        (0.5 + (r % 2) * 0.5 + c, 0.5 + r * math.sqrt(3) / 2)
        for r in range(rows)
        for c in range(width - r % 2)
    ]
    centres = np.array(xy)
    radius = np.full(len(xy), 0.5)
    bounds = (
        Boundary((0.0, 0.0), (0.0, 1.0), 0.5, name="floor"),
        Boundary((0.0, 0.0), (1.0, 0.0), 0.5, name="left"),
        Boundary((float(width), 0.0), (-1.0, 0.0), 0.5, name="right"),
    )
    pairs = find_contacts(centres, radius, bounds, 1e-6)
    grains = np.c_[centres, radius, math.pi * radius**2]
    write_plain(Network.build([tuple(g) for g in grains], bounds, pairs, mu=0.5), folder)
    return len(xy)


def case_network(repeat: int, quick: bool) -> list[BenchResult]:
    """The network commands as whole processes, on packings ``mumodel pack`` pours (seed 0)
    and on a triangular lattice, with the moment balance; peak memory under 1 GiB each.
    Floors: every contact's envelope of a 500-grain packing under 60 s on two workers; the
    force network ensemble of a 100-grain packing to ESS 400 under 5 min.  The lattice of
    390 grains is the degenerate case, without a floor (its maximum is beyond the cap, and
    a ray is looked for on a recession cone as degenerate): 25 s, where a poured packing of
    2000 grains takes 4 s."""
    big = (20, 20)
    poured = 100 if quick else 500
    out = []
    with tempfile.TemporaryDirectory() as tmp:
        n = _triangular_packing(f"{tmp}/lattice", *big)
        argv = ["network", "envelope", f"{tmp}/lattice", "--torque", "--quiet", "--format", "json"]
        t, peak, note = _process(argv, 1)
        out.append(BenchResult(f"network envelope, floor load, {n}-grain triangular lattice "
                               "(process)", t, None, peak_mib=peak, peak_bound_mib=1024.0,
                               note=note))  # fmt: skip
        for grains, width in ((poured, 20), (100, 8), (2000, 45)):
            _process(["pack", "--grains", str(grains), "--width", str(width), "--out",
                      f"{tmp}/p{grains}"], 1)  # fmt: skip
        argv = ["network", "envelope", f"{tmp}/p{poured}", "--torque", "--quantity", "contacts",
                "--workers", "2", "--quiet", "--format", "json"]  # fmt: skip
        t, peak, note = _process(argv, 1)
        out.append(BenchResult(f"network envelope, every contact, {poured} poured grains, "
                               "2 workers (process)", t, 60.0, peak_mib=peak,
                               peak_bound_mib=1024.0, note=note))  # fmt: skip
        argv = ["network", "envelope", f"{tmp}/p2000", "--torque", "--quiet", "--format", "json"]
        t, peak, note = _process(argv, 1)
        out.append(BenchResult("network envelope, floor load, 2000 poured grains (process)", t,
                               None, peak_mib=peak, peak_bound_mib=1024.0, note=note))  # fmt: skip
        argv = ["network", "sample", f"{tmp}/p100", "--torque", "--ess", "400", "--quiet",
                "--format", "json"]  # fmt: skip
        t, peak, note = _process(argv, 1)
        out.append(BenchResult("network sample, 100 poured grains, ESS >= 400 (process)", t,
                               300.0, peak_mib=peak, peak_bound_mib=1024.0, note=note))  # fmt: skip
    return out


def case_network_large(repeat: int, quick: bool) -> list[BenchResult]:
    """The floor-load envelope of 10 000 grains poured by ``mumodel pack`` (width 250 mean
    diameters, seed 0; the pour itself takes about five minutes and is not timed), as a
    whole process with the moment balance: under 60 s, peak memory under 1 GiB."""
    grains, width = (2000, 50) if quick else (10_000, 250)
    with tempfile.TemporaryDirectory() as tmp:
        _, _, note = _process(["pack", "--grains", str(grains), "--width", str(width),
                               "--out", f"{tmp}/p"], 1)  # fmt: skip
        argv = ["network", "envelope", f"{tmp}/p", "--torque", "--quiet", "--format", "json"]
        t, peak, run_note = _process(argv, 1)
    name = f"network envelope, floor load, {grains} poured grains, width {width} (process)"
    return [BenchResult(name, t, 60.0, peak_mib=peak, peak_bound_mib=1024.0,
                        note=note or run_note)]  # fmt: skip


def case_caps(repeat: int, quick: bool) -> list[BenchResult]:
    """Commands at their size caps, as whole processes: peak RSS under 1 GiB each (the caps of
    the README's "Ranges and caps" are chosen for it).  ``solve`` with the linear method (the
    largest peak: the banded 2N system) at the grain cap, ``kj`` at the pair cap."""
    from mumodel.numeric.cli.common import LIST_MAX
    from mumodel.numeric.limits import KJ_POINTS_MAX, SOLVE_GRAINS_MAX

    grains = SOLVE_GRAINS_MAX // 10 if quick else SOLVE_GRAINS_MAX
    mus = ",".join(str(0.4 + 0.1 * j) for j in range(KJ_POINTS_MAX // LIST_MAX))
    cases = [
        (f"solve --grains {grains} --method linear (process)",
         ["solve", "--grains", str(grains), "--method", "linear", "--format", "json"]),
        (f"kj at the pair cap, {KJ_POINTS_MAX} pairs (process)",
         ["kj", "--mu", mus, "--mu-w", f"0.01:0.2:{LIST_MAX}", "--format", "csv"]),
    ]  # fmt: skip
    out = []
    for name, argv in cases:
        t, peak, note = _process(argv, 1)
        out.append(BenchResult(name, t, None, peak_mib=peak, peak_bound_mib=1024.0, note=note))
    return out


CASES: dict[str, Callable[[int, bool], list[BenchResult]]] = {
    "single-chain": case_single_chain,
    "many-chains": case_many_chains,
    "cli": case_cli,
    "fit": case_fit,
    "ensemble": case_ensemble,
    "documents": case_documents,
    "envelope": case_envelope,
    "sample": case_sample,
    "pack": case_pack,
    "network": case_network,
    "network-large": case_network_large,
    "caps": case_caps,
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
