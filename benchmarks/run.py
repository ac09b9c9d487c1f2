#!/usr/bin/env python
"""The benchmarks: ``python benchmarks/run.py [--only GROUP] [--quick] [--strict]``.

Benchmarks are not tests and are not part of the installed package: this script prints, for
every case of :mod:`bench_cases`, the best wall time over ``--repeat`` runs, the floor, the ratio
time/floor (below 1 meets it), the ratio against the case's baseline (a plain NumPy loop, a
bare Python start-up, or ``../shared/bench/ensemble_baseline.py``) and the peak memory.
Whole-process cases run the command line in a fresh interpreter, start-up included.
"""

from __future__ import annotations

import argparse
import math
import sys
from collections.abc import Sequence

from bench_cases import CASES, run_cases

from mumodel.numeric.cli.common import emit, positive_int

GROUPS = tuple(CASES)
"""The benchmark groups, in the order they run (:data:`bench_cases.CASES`)."""


def build_parser() -> argparse.ArgumentParser:
    """The options of the benchmark runner."""
    p = argparse.ArgumentParser(
        prog="benchmarks/run.py",
        description="Prints best-of-R wall times, floor ratios (time/floor, < 1 meets the "
        "floor) and baseline ratios. Benchmarks are not tests; exit 0 unless --strict.",
    )
    p.add_argument("--only", choices=GROUPS, action="append", help="run only these groups")
    p.add_argument("--repeat", type=positive_int("repeat", 100), default=3)
    p.add_argument("--quick", action="store_true", help="10x smaller sizes (smoke run)")
    p.add_argument("--strict", action="store_true", help="exit 1 if a floor is missed")
    p.add_argument("--format", default="table", choices=("table", "json"))
    return p


def _r(x: float | None, digits: int = 3) -> float | None:
    return None if x is None or math.isnan(x) else round(x, digits)


def run(args: argparse.Namespace) -> int:

    results = run_cases(args.only, args.repeat, args.quick)
    rows = []
    for r in results:
        rows.append(
            [
                r.name,
                _r(r.seconds),
                r.floor if r.floor is not None else "-",
                _r(r.floor_ratio, 2) if r.floor_ratio is not None else "-",
                r.baseline_name or "-",
                _r(r.baseline_ratio, 2) if r.baseline_ratio is not None else "-",
                _r(r.peak_mib, 1) if r.peak_mib is not None else "-",
                ("ok" if r.ok else "MISSED") + (f" ({r.note})" if r.note else ""),
            ]
        )
    payload = {
        "results": [
            {
                "name": r.name,
                "seconds": _r(r.seconds, 6),
                "floor_seconds": r.floor,
                "floor_ratio": _r(r.floor_ratio, 4),
                "baseline": r.baseline_name,
                "baseline_seconds": _r(r.baseline_seconds, 6),
                "baseline_ratio": _r(r.baseline_ratio, 4),
                "baseline_ratio_bound": r.baseline_floor_ratio,
                "peak_mib": _r(r.peak_mib, 1),
                "ok": r.ok,
                "note": r.note,
            }
            for r in results
        ]
    }
    cols = ["case", "seconds", "floor", "t/floor", "baseline", "t/base", "peak MiB", "status"]
    emit(args.format, cols, rows, payload, "# mumodel benchmarks (best of --repeat runs)")
    if args.strict and not all(r.ok for r in results):
        return 1
    return 0


def main(argv: Sequence[str] | None = None) -> int:
    """Run the benchmarks named by ``argv``; the exit status."""
    return run(build_parser().parse_args(argv))


if __name__ == "__main__":
    sys.exit(main())
