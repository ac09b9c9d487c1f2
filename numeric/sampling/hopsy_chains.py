"""The same chains run by hopsy (optional extra ``mumodel[hopsy]``): an independent sampler of
the flat measure, to check ours against and to use where it is faster.

hopsy (Paul et al., Bioinformatics 40, btae430 (2024)) is a maintained C++ library of Markov
chains on polytopes.  Its uniform coordinate hit-and-run runs in the same rounded frame
(:mod:`.rounding`) from the same starting points (:func:`.hitandrun.start`), with hopsy's own
random streams (``RandomNumberGenerator(seed, stream=j)`` for chain ``j``), so its draws
are another sample of the same measure, not the same numbers: :mod:`.hitandrun` and hopsy
agree in law (tested), never bit for bit.  hopsy steps its chains in this process.

Examples
--------
>>> import numpy as np
>>> from mumodel.numeric.sampling.polytope import Polytope, chart
>>> box = chart(Polytope(np.zeros((0, 2)), np.zeros(0), np.zeros((0, 2)), np.zeros(0),
...                      np.zeros(2), np.array([1.0, 2.0])))
>>> chains = HopsyChains(box, seed=1, chains=3, warm_up_steps=1000)    # doctest: +SKIP
>>> chains.advance(draws=500, thin=2).shape                             # doctest: +SKIP
(3, 500, 2)
"""

from __future__ import annotations

import importlib
import warnings
from typing import Any

import numpy as np
from numpy.typing import NDArray

from mumodel.numeric.errors import ParameterError
from mumodel.numeric.sampling.hitandrun import start
from mumodel.numeric.sampling.polytope import Chart

__all__ = ["HopsyChains", "available"]

Array = NDArray[np.float64]


def _hopsy() -> Any:
    """The hopsy module, or a one-line error saying how to install it."""
    try:
        with warnings.catch_warnings():
            # hopsy imports the legacy arviz, which announces its successor on import
            warnings.simplefilter("ignore", FutureWarning)
            return importlib.import_module("hopsy")
    except ImportError:
        raise ParameterError(
            "sampler hopsy needs the optional extra: pip install 'mumodel[hopsy]'"
        ) from None


def available() -> bool:
    """Whether hopsy can be imported."""
    try:
        _hopsy()
    except ParameterError:
        return False
    return True


class HopsyChains:
    """``chains`` hopsy chains of uniform coordinate hit-and-run on ``ch``'s rounded frame,
    started where :func:`.hitandrun.start` starts ours and run ``warm_up_steps`` steps."""

    def __init__(self, ch: Chart, seed: int, chains: int, warm_up_steps: int) -> None:
        hp = _hopsy()
        self._hp = hp
        self._chart = ch
        fr = ch.frame
        problem = hp.Problem(fr.g, fr.h)
        self._chains = [
            hp.MarkovChain(
                problem,
                proposal=hp.UniformCoordinateHitAndRunProposal,
                starting_point=start(ch, seed, j).z,
            )
            for j in range(chains)
        ]
        self._rngs = [hp.RandomNumberGenerator(seed=seed, stream=j) for j in range(chains)]
        if warm_up_steps > 0 and ch.dimension > 0:
            hp.sample(self._chains, self._rngs, n_samples=1, thinning=warm_up_steps)

    def advance(self, draws: int, thin: int) -> Array:
        """The next ``draws`` recorded states of every chain, every ``thin`` steps, in the
        chart's coordinates: ``(chains, draws, d)``."""
        d = self._chart.dimension
        if d == 0:
            return np.zeros((len(self._chains), draws, 0))
        _, zs = self._hp.sample(self._chains, self._rngs, n_samples=draws, thinning=thin)
        z = np.asarray(zs, dtype=np.float64).reshape(len(self._chains), draws, d)
        return np.asarray(self._chart.frame.point(z), dtype=np.float64)
