"""The facts of the force network ensemble, stated once: the measure (help, README, JSON), the
default column and seed, the sampler, and the chains of its figure.  It imports nothing, so
the command line reads it without loading the sampler."""

from __future__ import annotations

__all__ = [
    "ALGORITHM",
    "CHAINS_DEFAULT",
    "DEFAULT_GRAINS",
    "DEFAULT_SEED",
    "ENSEMBLE_CONFIGS",
    "FIGURE_CHAINS",
    "MAX_STEPS_DEFAULT",
    "MEASURE",
    "NETWORK_MEASURE",
    "SAMPLERS",
    "START_PULL",
]

MEASURE = (
    "uniform (flat, Lebesgue) on the polytope of admissible force configurations in the "
    "force coordinates P_i, F_i, N_i, W_i of every grain, F_{-1,0} of the top contact when "
    "P0 > 0, and the rolling couples C_i, Cw_i (C_{-1,0} when P0 > 0) with rolling "
    "resistance; restricted to the affine hull of the balances"
)

NETWORK_MEASURE = (
    "uniform (flat, Lebesgue) on the polytope of admissible force configurations of a "
    "packing in the coordinates N, T (normal and tangential force) of every contact; "
    "restricted to the affine hull of the balances"
)

START_PULL = 0.9
"""A chain starts this fraction of the way from the rounded frame's centre to a random vertex
(:mod:`mumodel.numeric.sampling.hitandrun`)."""

SAMPLERS = ("mumodel", "hopsy")
"""The chains' engines: :mod:`~mumodel.numeric.sampling.hitandrun` (bit-identical for any
number of workers), or hopsy (the optional extra,
:mod:`~mumodel.numeric.sampling.hopsy_chains`: the same walk in the same frame, its own
streams, in one process)."""

ALGORITHM = (
    "coordinate hit-and-run in the null space of the balances, in the frame of the "
    "polytope's maximum-volume inscribed ellipsoid (PolyRound; where it does not converge, "
    "the polytope's own axes at its Chebyshev centre: sampler.rounded false), chains started "
    f"at interior points spread over the polytope ({START_PULL:.0%} of the way from the "
    "frame's centre to random LP vertices, HiGHS)"
)
"""The sampler, as the help and the JSON state it (:mod:`mumodel.numeric.sampling.hitandrun`)."""

DEFAULT_GRAINS = 10
"""Grains by default: the top of Fig. 4's column (every contact converges in seconds)."""

DEFAULT_SEED = 2004
"""Default root seed (our choice; the year of the force network ensemble's paper)."""

CHAINS_DEFAULT = 4
"""Chains by default (``RunSpec`` and ``sample --chains``): R-hat compares them."""

MAX_STEPS_DEFAULT = 5_000_000
"""Steps per chain after the warm-up at most, by default (``RunSpec`` and ``sample
--max-steps``): 50 grains, dimension 101, converge within about a million."""

FIGURE_CHAINS = 4
"""Chains of the ``fne`` figure; they run until every contact converges, as ``sample`` does
by default, and the caption states the draws and the diagnostics they reach."""

ENSEMBLE_CONFIGS = 20_000
"""Packings of the mu-model ensemble in the figure and beside ``sample --compare-ensemble``."""
