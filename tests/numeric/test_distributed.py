"""The parallel computations on a dask cluster (``client.get_executor()``): the ensemble and
the sampling chains give the same bits as in process, the figures the same files, and a
worker's error is this process's.

The cluster runs in a fresh interpreter: its threads outlive the client, and a process with
other threads must not fork (``numeric/pool.py``), so they must not stay in the test process.
Skipped only where ``distributed`` (the ``distributed`` extra) is not installed.
"""

from __future__ import annotations

import importlib.util
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

# found, not imported: the tests run the cluster in a child, and importing dask here would cost
# every worker that collects this module a second
pytestmark = pytest.mark.skipif(
    importlib.util.find_spec("distributed") is None, reason="the distributed extra is not installed"
)

SCRIPT = textwrap.dedent(
    """
    import tempfile

    import numpy as np
    import distributed

    from mumodel.numeric.ensemble import BLOCK, EnsembleSpec, run_ensemble
    from mumodel.numeric.envelope import StaticProblem
    from mumodel.numeric.errors import ParameterError
    from mumodel.numeric.figures import make_figures
    from mumodel.numeric.network.envelope import contact_normal, network_envelope
    from mumodel.numeric.network.statics import network_system
    from mumodel.numeric.network.zigzag import zigzag_network
    from mumodel.numeric.pool import result, run
    from mumodel.numeric.sampling.chains import extend_chains, start_chains
    from mumodel.numeric.sampling.polytope import Polytope, chart

    SPEC = EnsembleSpec(configs=5 * BLOCK + 37, grains=60, seed=13)  # six chunks
    n = 4  # uniform on the simplex {x >= 0, sum x = n}
    CHART = chart(Polytope(np.ones((1, n)), np.array([float(n)]), np.zeros((0, n)),
                           np.zeros(0), np.zeros(n), np.full(n, np.inf)))


    def refuse(grains):
        raise ParameterError(f"grains must be an integer >= 1\\n(got {grains})")


    def main():
        with (
            distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                     dashboard_address=":0") as cluster,
            distributed.Client(cluster) as client,
        ):
            ex = client.get_executor()
            for method in ("exact", "histogram"):
                here = run_ensemble(SPEC, quantile_method=method)
                there = run_ensemble(SPEC, executor=ex, quantile_method=method)
                for f in ("mean", "std", "minimum", "maximum", "quantiles"):
                    assert np.array_equal(getattr(here, f), getattr(there, f)), (method, f)
            a0 = start_chains(CHART, 5, 3, warm_up_steps=500, workers=1)
            b0 = start_chains(CHART, 5, 3, warm_up_steps=500, workers=3, executor=ex)
            _, a = extend_chains(CHART, a0, 200, 2, workers=1)
            _, b = extend_chains(CHART, b0, 200, 2, workers=2, executor=ex)
            assert np.array_equal(a, b), "chains"
            net = zigzag_network(StaticProblem.build(grains=8, mu_max=0.65, sigma_max=0.25,
                                                     torque=True, cones="coulomb"))
            sys_ = network_system(net, torque=True)
            qs = [contact_normal(net, k) for k in range(net.contacts)]
            one = network_envelope(sys_, qs)
            three = network_envelope(sys_, qs, workers=3, executor=ex)
            for f in ("lower", "upper", "witness_min", "witness_max"):
                assert np.array_equal(getattr(one, f), getattr(three, f), equal_nan=True), f
            with tempfile.TemporaryDirectory() as here, tempfile.TemporaryDirectory() as there:
                mine = make_figures(here, ("png",), only=["fig5"])
                theirs = make_figures(there, ("png",), only=["fig5"], executor=ex)
                assert [p.name for p in mine] == [p.name for p in theirs], "figure files"
                for p, q in zip(mine, theirs):
                    assert p.read_bytes() == q.read_bytes(), p.name
            messages = []
            for executor in (None, ex):
                try:
                    result(run(executor, "column", refuse, 0), "column")
                except ParameterError as exc:
                    messages.append(str(exc))
            assert messages == ["grains must be an integer >= 1 (got 0)"] * 2, messages
        print("same bits")


    if __name__ == "__main__":
        main()
    """
)


@pytest.mark.slow
def test_the_ensemble_and_the_chains_on_a_dask_cluster_give_the_same_bits(tmp_path: Path) -> None:
    """Two worker processes of one thread each; the ensemble's six chunks, both quantile
    methods, three chains in three groups, a network's envelope in three groups, a figure's
    files, and a ParameterError raised on a worker."""
    script = tmp_path / "on_a_cluster.py"
    script.write_text(SCRIPT, encoding="utf-8")
    proc = subprocess.run(
        [sys.executable, "-W", "error", str(script)],
        capture_output=True,
        text=True,
        check=False,
        timeout=600,
        cwd=tmp_path,
    )
    assert proc.returncode == 0, proc.stderr[-3000:]
    assert proc.stdout.strip() == "same bits"
