"""The parallel computations on a dask cluster (``client.get_executor()``): the ensemble and
the sampling chains give the same bits as in process, and a worker's error is this process's.

Skipped only where ``distributed`` (the ``distributed`` extra) is not installed.
"""

from __future__ import annotations

from collections.abc import Iterator
from concurrent.futures import Executor

import numpy as np
import pytest

from mumodel.numeric.ensemble import BLOCK, EnsembleSpec, run_ensemble
from mumodel.numeric.errors import ParameterError
from mumodel.numeric.pool import result, run
from mumodel.numeric.sampling.chains import extend_chains, start_chains
from mumodel.numeric.sampling.polytope import Polytope, chart

distributed = pytest.importorskip("distributed")

SPEC = EnsembleSpec(configs=5 * BLOCK + 37, grains=60, seed=13)
"""Six chunks: the cluster's two workers each sweep some."""


@pytest.fixture(scope="module")
def executor() -> Iterator[Executor]:
    """Two worker processes of one thread each (processes: BLAS is limited per process)."""
    with (
        distributed.LocalCluster(
            n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
        ) as cluster,
        distributed.Client(cluster) as client,
    ):
        yield client.get_executor()


@pytest.mark.parametrize("method", ["exact", "histogram"])
def test_the_ensemble_on_a_dask_cluster_gives_the_same_bits(
    executor: Executor, method: str
) -> None:
    here = run_ensemble(SPEC, quantile_method=method)
    there = run_ensemble(SPEC, executor=executor, quantile_method=method, chunk=BLOCK)
    for field in ("mean", "std", "minimum", "maximum", "quantiles"):
        np.testing.assert_array_equal(getattr(here, field), getattr(there, field))


def test_sampling_chains_on_a_dask_cluster_give_the_same_draws(executor: Executor) -> None:
    n = 4  # uniform on the simplex {x >= 0, sum x = n}
    ch = chart(
        Polytope(
            np.ones((1, n)), np.array([float(n)]), np.zeros((0, n)), np.zeros(0),
            np.zeros(n), np.full(n, np.inf),
        )
    )  # fmt: skip
    here = start_chains(ch, 5, 3, warm_up_steps=500, workers=1)
    there = start_chains(ch, 5, 3, warm_up_steps=500, workers=3, executor=executor)
    _, a = extend_chains(ch, here, 200, 2, workers=1)
    _, b = extend_chains(ch, there, 200, 2, workers=2, executor=executor)
    assert np.array_equal(a, b)


def _refuse(grains: int) -> None:
    raise ParameterError(f"grains must be an integer >= 1\n(got {grains})")


def test_an_error_on_a_dask_worker_is_the_same_one_line_error(executor: Executor) -> None:
    with pytest.raises(ParameterError) as here:
        result(run(None, "column", _refuse, 0), "column")
    with pytest.raises(ParameterError) as there:
        result(run(executor, "column", _refuse, 0), "column")
    assert str(there.value) == str(here.value) == "grains must be an integer >= 1 (got 0)"
