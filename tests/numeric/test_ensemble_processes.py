"""The ensemble on a process pool: when it forks, errors and signals in workers, progress in
order, exact quantiles from the workers' values, no child left behind."""

from __future__ import annotations

import contextlib
import os
import signal
import subprocess
import sys
import threading
import time
from collections.abc import Callable, Iterator
from pathlib import Path

import numpy as np
import pytest
from bench_cases import _WRAPPER, _peak
from processes import alive

from mumodel.numeric.cli import main
from mumodel.numeric.ensemble import BLOCK, EnsembleSpec, run_ensemble
from mumodel.numeric.ensemble import sweep as sweep_module
from mumodel.numeric.ensemble.parallel import Spans
from mumodel.numeric.errors import InadmissibleError
from mumodel.numeric.pool import children_started, process_pool
from mumodel.numeric.progress import progress_bar

SPEC = EnsembleSpec(configs=4 * BLOCK + 11, grains=40, seed=21)
"""Five chunks of one block: enough for every worker to sweep some."""

FIELDS = ("mean", "std", "minimum", "maximum", "quantiles")


@pytest.fixture
def parent_pid(children_of: Callable[[int], list[int]]) -> Iterator[int]:
    """This process, with no child before the test; the test must leave none either."""
    pid = os.getpid()
    before = set(children_of(pid))
    yield pid
    assert set(children_of(pid)) <= before, "a worker outlived the run"


def _same(a: object, b: object) -> None:
    for f in FIELDS:
        np.testing.assert_array_equal(getattr(a, f), getattr(b, f))


@pytest.mark.parametrize("method", ["exact", "histogram", "auto"])
def test_workers_fork_and_give_the_same_bits(method: str, parent_pid: int) -> None:
    ref = run_ensemble(SPEC, quantile_method=method)
    before = children_started()
    for workers in (1, 2, 3):
        with process_pool(workers) as pool:
            st = run_ensemble(SPEC, executor=pool, quantile_method=method)
        _same(ref, st)
    assert children_started() == before + 1 + 2 + 3  # the pools' workers, none beyond


def test_one_chunk_runs_without_a_fork(parent_pid: int) -> None:
    before = children_started()
    with process_pool(8) as pool:
        small = run_ensemble(EnsembleSpec(configs=BLOCK, grains=40, seed=21), executor=pool)
        big_chunk = run_ensemble(SPEC, executor=pool, chunk=10 * BLOCK)
    assert children_started() == before  # a pool forks at its first task
    _same(run_ensemble(SPEC), big_chunk)
    assert small.configs == BLOCK


def test_progress_comes_in_configuration_order(parent_pid: int) -> None:
    calls: list[tuple[int, int]] = []
    with process_pool(3) as pool:
        run_ensemble(SPEC, executor=pool, progress=lambda d, t: calls.append((d, t)))
    k = SPEC.configs
    assert calls == [(min(j * BLOCK, k), k) for j in range(1, 6)]


def test_a_progress_bar_starts_no_thread_so_the_next_run_still_forks(parent_pid: int) -> None:
    with process_pool(2) as pool, progress_bar(SPEC.configs, "ensemble", always=True) as bar:
        run_ensemble(SPEC, executor=pool, progress=lambda done, total: bar.update(done - bar.n))
    assert threading.active_count() == 1  # tqdm's monitor thread was not started
    before = children_started()
    with process_pool(2) as pool:
        run_ensemble(SPEC, executor=pool)
    assert children_started() == before + 2


def test_the_shared_tqdm_bar_starts_no_monitor_thread() -> None:
    """``reproduce`` forks its figures while its own bar is shown (numeric/progress.py).  In
    fresh interpreters: a plain tqdm bar starts its monitor thread (the control), ours not."""
    code = (
        "import io, threading, tqdm\n"
        "from mumodel.numeric.progress import tqdm_bar\n"
        "bar = {}(total=2, file=io.StringIO())\n"
        "bar.update()\n"
        "print(threading.active_count())\n"
    )
    counts = [
        subprocess.run(
            [sys.executable, "-c", code.format(make)],
            capture_output=True,
            text=True,
            check=True,
            timeout=60,
        ).stdout.strip()
        for make in ("tqdm.tqdm", "tqdm_bar")
    ]
    assert counts == ["2", "1"]


def test_no_fork_while_another_thread_runs(parent_pid: int) -> None:
    stop = threading.Event()
    t = threading.Thread(target=stop.wait)
    t.start()
    try:
        before = children_started()
        with process_pool(2) as pool:
            assert pool is None  # in process
            st = run_ensemble(SPEC, executor=pool)
        assert children_started() == before
    finally:
        stop.set()
        t.join()
    with process_pool(2) as pool:
        _same(st, run_ensemble(SPEC, executor=pool))


def _fail_in_children(monkeypatch: pytest.MonkeyPatch, how: str) -> None:
    """Make every chunk a child sweeps fail as ``how`` says (the control: in the parent they
    run)."""
    parent = os.getpid()
    original = sweep_module.Workspace.sweep

    def sweep(self: sweep_module.Workspace, start: int, *args: object, **kw: object) -> object:
        if os.getpid() != parent:
            if how == "inadmissible":
                raise InadmissibleError(
                    f"inadmissible: configuration {start}: contact (3,4) is not compressive"
                )
            if how == "bug":
                raise ZeroDivisionError("float division by zero")
            os.kill(os.getpid(), signal.SIGKILL)
        return original(self, start, *args, **kw)  # type: ignore[arg-type]

    monkeypatch.setattr(sweep_module.Workspace, "sweep", sweep)


def test_an_inadmissible_configuration_in_a_worker_is_raised_in_the_parent(
    monkeypatch: pytest.MonkeyPatch, parent_pid: int
) -> None:
    _fail_in_children(monkeypatch, "inadmissible")
    run_ensemble(SPEC)  # here, the chunks sweep
    with pytest.raises(InadmissibleError) as exc, process_pool(2) as pool:
        run_ensemble(SPEC, executor=pool)
    assert str(exc.value).startswith("inadmissible: configuration ")
    assert str(exc.value).endswith(": contact (3,4) is not compressive")


@pytest.mark.parametrize(
    ("how", "status", "message"),
    [
        ("inadmissible", 2, "mumodel: error: inadmissible: configuration "),
        ("bug", 70, "mumodel: internal error: ensemble worker: ZeroDivisionError: float "),
        ("kill", 70, "ended without a result: signal 9 (SIGKILL)"),
    ],
)
def test_worker_failures_are_one_line_on_the_command_line(
    monkeypatch: pytest.MonkeyPatch,
    capsys: pytest.CaptureFixture[str],
    parent_pid: int,
    how: str,
    status: int,
    message: str,
) -> None:
    _fail_in_children(monkeypatch, how)
    argv = ["ensemble", "--configs", str(SPEC.configs), "--grains", "40", "--workers", "2"]
    assert main(argv) == status
    cap = capsys.readouterr()
    assert cap.out == ""
    assert message in cap.err
    assert cap.err.count("\n") == 1
    assert "Traceback" not in cap.err


@pytest.mark.parametrize(
    ("sig", "group"),
    [(signal.SIGINT, False), (signal.SIGTERM, False), (signal.SIGINT, True)],
)
def test_a_stopped_run_leaves_no_worker_behind(
    sig: int, group: bool, children_of: Callable[[int], list[int]]
) -> None:
    """The signal to the command alone (its workers are killed by it) or to its whole process
    group, as Ctrl-C does (the workers take the default action and die with it)."""
    argv = [sys.executable, "-m", "mumodel.numeric.cli", "ensemble", "--configs", "10000000"]
    argv += ["--grains", "1000", "--workers", "2", "--no-quantiles", "--format", "json"]
    proc = subprocess.Popen(
        argv,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        start_new_session=True,
        env=dict(os.environ, MPLBACKEND="Agg"),
    )
    try:
        end = time.monotonic() + 120
        workers: list[int] = []
        while not workers:
            assert proc.poll() is None, proc.communicate()
            assert time.monotonic() < end, "the run never forked a worker"
            workers = children_of(proc.pid)
            time.sleep(0.05)
        time.sleep(0.3)  # inside the sweep
        if group:
            os.killpg(proc.pid, sig)
        else:
            proc.send_signal(sig)
        out, err = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.communicate()
    assert proc.returncode == 128 + sig, err
    assert out == ""
    assert err.strip().splitlines() == [f"mumodel: interrupted by {signal.Signals(sig).name}"]
    for pid in workers:
        assert not Path(f"/proc/{pid}").exists(), f"worker {pid} outlived the run"


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="prctl is Linux's")
def test_a_command_killed_by_sigkill_leaves_no_worker_behind(
    children_of: Callable[[int], list[int]],
) -> None:
    """SIGKILL runs no clean-up in the command, so the system must end its workers (without,
    they waited on the pool's queue for ever)."""
    argv = [sys.executable, "-m", "mumodel.numeric.cli", "ensemble", "--configs", "10000000"]
    argv += ["--grains", "1000", "--workers", "3", "--no-quantiles", "--format", "json"]
    proc = subprocess.Popen(argv, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    workers: list[int] = []
    try:
        end = time.monotonic() + 120
        while len(workers) < 2:  # this process sweeps too: two forked workers
            assert proc.poll() is None, "the run ended before it forked its workers"
            assert time.monotonic() < end, "the run never forked its workers"
            workers = children_of(proc.pid)
            time.sleep(0.05)
        time.sleep(0.3)  # inside the sweep
        proc.kill()
        proc.wait(timeout=60)
        end = time.monotonic() + 30
        while any(alive(pid) for pid in workers) and time.monotonic() < end:
            time.sleep(0.05)
        left = [pid for pid in workers if alive(pid)]
    finally:
        for pid in workers:  # a failing run must not leave its workers spinning
            with contextlib.suppress(OSError):
                os.kill(pid, signal.SIGKILL)
    assert left == [], f"workers {left} outlived the command"


def test_the_benchmark_peak_counts_the_pool_workers() -> None:
    """The wrapper the benchmarks run adds (children) x (the largest child's peak) to the
    process's own peak; both parts are reported and parsed back."""
    argv = ["ensemble", "--configs", str(3 * BLOCK), "--grains", "300", "--workers", "3"]
    proc = subprocess.run(
        [sys.executable, "-c", _WRAPPER, *argv, "--format", "json"],
        capture_output=True,
        text=True,
        check=False,
        timeout=300,
    )
    assert proc.returncode == 0, proc.stderr
    values = dict(line.split("=") for line in proc.stderr.splitlines() if "=" in line)
    total, kids, child = (int(values[k]) for k in ("PEAK_KIB", "CHILDREN", "CHILD_PEAK_KIB"))
    assert kids == 2  # the pool's workers (this process sweeps too)
    assert child > 10 * 1024  # a child holds at least NumPy (and its scratch arrays)
    own = total - kids * child
    assert own > 10 * 1024
    peak, how = _peak(proc.stderr)
    assert peak == total / 1024
    assert "+ 2 forked children x" in how
    one = subprocess.run(
        [sys.executable, "-c", _WRAPPER, "ensemble", "--configs", "10", "--grains", "5"],
        capture_output=True,
        text=True,
        check=False,
        timeout=300,
    )
    assert "CHILDREN=0" in one.stderr  # one chunk: no fork, nothing added
    assert _peak(one.stderr)[1] == ""


def test_counters_sent_as_spans_add_up_to_the_same_integers() -> None:
    """A task's counters travel as spans of bins (16 bits when they fit): added to a total
    they give exactly the sum of the whole arrays, for empty depths and counts beyond 2^16
    too (the control: the plain array sum)."""
    rng = np.random.default_rng(5)
    bins = 16
    for high in (3, 70_000):
        counts = np.zeros(6 * bins, dtype=np.int32)
        counts[rng.integers(0, counts.size, 20)] = rng.integers(1, high, 20)
        counts[2 * bins : 3 * bins] = 0  # a depth that counted nothing
        spans = Spans.of(counts, bins)
        assert spans.values.dtype == (np.uint16 if high < 2**16 else np.int32)
        assert spans.values.size <= counts.size
        total = rng.integers(0, 100, counts.size).astype(np.int32)
        expected = total + counts
        spans.add_to(total, bins)
        np.testing.assert_array_equal(total, expected)
