"""How random draws map to configurations: fixed blocks of 256, one generator per block.

Configurations are grouped in fixed blocks of :data:`BLOCK` = 256: block ``b`` holds
configurations ``256 b .. 256 b + 255`` and has its own generator
``numpy.random.default_rng(numpy.random.SeedSequence(seed, spawn_key=(b,)))`` (PCG64).  The
block's stream gives, configuration after configuration, ``N`` uniforms for ``mu`` and then
``N`` for ``sigma``, so configuration ``r`` of the block uses the stream's values
``2 N r .. 2 N (r + 1) - 1``: ``mu = lo + (hi - lo) u[r, 0]``, ``sigma = lo + (hi - lo) u[r, 1]``.
Configuration ``k`` thus depends only on ``seed``, ``k``, ``N`` and the ranges: not on the
chunk size, the number of threads or the number of configurations.  A piece of a block that
starts at configuration ``r`` advances a fresh copy of the block's generator by ``2 N r`` values
(``PCG64.advance``), so any piece can be drawn on its own.

Examples
--------
>>> mu, sigma = draw_packings(3, 4, (0.63, 0.73), (0.25, 0.27), seed=7)
>>> mu.shape, bool(((mu >= 0.63) & (mu <= 0.73)).all())
((3, 4), True)
>>> bool((draw_packings(2, 4, (0.63, 0.73), (0.25, 0.27), seed=7)[0] == mu[:2]).all())
True
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

from mumodel.numeric.ensemble.spec import EnsembleSpec, check_int, check_range

__all__ = ["BLOCK", "draw_packings", "draw_uniform"]

Array = NDArray[np.float64]

BLOCK = 256
"""Configurations per random-number block (part of the draw mapping; never changes)."""


def draw_uniform(seed: int, start: int, stop: int, grains: int, out: Array | None = None) -> Array:
    """Raw uniforms ``u`` of configurations ``start .. stop - 1``, shape ``(stop - start, 2, N)``.

    ``u[r, 0]`` gives ``mu`` and ``u[r, 1]`` gives ``sigma`` of configuration ``start + r``.
    """
    shape = (stop - start, 2, grains)
    buf = np.empty(shape) if out is None else out
    if buf.shape != shape:
        raise ValueError(f"out must have shape {shape}")
    k = start
    while k < stop:
        block = k // BLOCK
        end = min(stop, (block + 1) * BLOCK)
        bits = np.random.PCG64(np.random.SeedSequence(seed, spawn_key=(block,)))
        offset = k - block * BLOCK
        if offset:
            bits.advance(offset * 2 * grains)
        np.random.Generator(bits).random(out=buf[k - start : end - start])
        k = end
    return buf


def draw_packings(
    spec_or_configs: EnsembleSpec | int,
    grains: int | None = None,
    mu_range: Sequence[float] | None = None,
    sigma_range: Sequence[float] | None = None,
    seed: int | None = None,
) -> tuple[Array, Array]:
    """``(mu, sigma)``, each ``(configs, grains)``: the draws of an ensemble.

    Give an :class:`EnsembleSpec`, or ``configs, grains, mu_range, sigma_range, seed``
    (the draws do not depend on the angle, the mass or the overweight).
    """
    if isinstance(spec_or_configs, EnsembleSpec):
        spec = spec_or_configs
        k, n, (mlo, mhi), (slo, shi), s = (
            spec.configs,
            spec.grains,
            spec.mu_range,
            spec.sigma_range,
            spec.seed,
        )
    else:
        if grains is None or mu_range is None or sigma_range is None or seed is None:
            raise TypeError("draw_packings needs a spec or configs, grains, ranges and seed")
        k = check_int("configs", spec_or_configs, 1)
        n = check_int("grains", grains, 1)
        s = check_int("seed", seed, 0)
        (mlo, mhi), (slo, shi) = check_range("mu", mu_range), check_range("sigma", sigma_range)
    u = draw_uniform(s, 0, k, n)
    return mlo + (mhi - mlo) * u[:, 0, :], slo + (shi - slo) * u[:, 1, :]
