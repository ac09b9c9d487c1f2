"""The facts of the force network ensemble, stated once: the measure (help, README, JSON), the
default column and seed, and the chains of its figure."""

from __future__ import annotations

from mumodel.numeric.sampling.hitandrun import START_PULL

__all__ = [
    "ALGORITHM",
    "DEFAULT_GRAINS",
    "DEFAULT_SEED",
    "ENSEMBLE_CONFIGS",
    "FIGURE_CHAINS",
    "MEASURE",
]

MEASURE = (
    "uniform (flat, Lebesgue) on the polytope of admissible force configurations in the "
    "force coordinates P_i, F_i, N_i, W_i of every grain, F_{-1,0} of the top contact when "
    "P0 > 0, and the rolling couples C_i, Cw_i (C_{-1,0} when P0 > 0) with rolling "
    "resistance; restricted to the affine hull of the balances"
)

ALGORITHM = (
    "coordinate hit-and-run in the null space of the balances, in the frame of the "
    "polytope's maximum-volume inscribed ellipsoid (PolyRound), chains started at interior "
    f"points spread over the polytope ({START_PULL:.0%} of the way from the ellipsoid's centre "
    "to random LP vertices, HiGHS)"
)
"""The sampler, as the help and the JSON state it (:mod:`mumodel.numeric.sampling.hitandrun`)."""

DEFAULT_GRAINS = 10
"""Grains by default: the top of Fig. 4's column (every contact converges in seconds)."""

DEFAULT_SEED = 2004
"""Default root seed (our choice; the year of the force network ensemble's paper)."""

FIGURE_CHAINS = 4
"""Chains of the ``fne`` figure; they run until every contact converges, as ``sample`` does
by default, and the caption states the draws and the diagnostics they reach."""

ENSEMBLE_CONFIGS = 20_000
"""Packings of the mu-model ensemble in the figure and beside ``sample --compare-ensemble``."""
