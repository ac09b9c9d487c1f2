"""The measure the force network ensemble samples, stated once (help, README, JSON)."""

from __future__ import annotations

__all__ = ["MEASURE"]

MEASURE = (
    "uniform (flat, Lebesgue) on the polytope of admissible force configurations in the "
    "force coordinates P_i, F_i, N_i, W_i of every grain, F_{-1,0} of the top contact when "
    "P0 > 0, and the rolling couples C_i, Cw_i (C_{-1,0} when P0 > 0) with rolling "
    "resistance; restricted to the affine hull of the balances"
)
