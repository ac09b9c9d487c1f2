"""How random draws map to configurations: blocks of configurations, one stream per block.

Configurations are grouped in fixed blocks of ``B = block_configs(N)`` (:data:`BLOCK` = 8192
for packings of up to 8192 grains, fewer for longer ones so that a block holds at most
:data:`BLOCK_VALUES` draws): block ``b`` holds configurations ``B b .. B b + B - 1`` and has
its own bit generator ``numpy.random.SFC64(numpy.random.SeedSequence(seed, spawn_key=(b,)))``.
Its 64-bit outputs (``random_raw``) come contact after contact, ``B`` per contact: contact
``i`` of configuration ``B b + r`` uses output ``x`` number ``i B + r``, whose high 32 bits
give ``u = (x >> 32) / 2**32`` for ``mu`` and whose low 32 bits give
``u = (x & (2**32 - 1)) / 2**32`` for ``sigma``; then ``mu = lo + (hi - lo) u`` (the same for
``sigma``).  The uniforms are thus multiples of ``2**-32`` in ``[0, 1)``, and they come out
already laid out as the sweep uses them (one row per contact, the configurations along the
row).  Configuration ``k`` depends only on ``seed``, ``k``, ``N`` and the ranges: not on the
chunk size, the number of workers or the number of configurations.

Examples
--------
>>> mu, sigma = draw_packings(3, 4, (0.63, 0.73), (0.25, 0.27), seed=7)
>>> mu.shape, bool(((mu >= 0.63) & (mu <= 0.73)).all())
((3, 4), True)
>>> bool((draw_packings(2, 4, (0.63, 0.73), (0.25, 0.27), seed=7)[0] == mu[:2]).all())
True
>>> block_configs(1000), block_configs(100_000)
(8192, 512)
"""

from __future__ import annotations

import sys
from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

from mumodel.numeric.ensemble.spec import EnsembleSpec, check_range
from mumodel.numeric.errors import check_int
from mumodel.numeric.limits import check_seed

__all__ = [
    "BLOCK",
    "BLOCK_VALUES",
    "SCALE",
    "block_configs",
    "block_stream",
    "draw_packings",
    "draw_uniform",
    "halves",
]

Array = NDArray[np.float64]

BLOCK = 8192
"""Configurations per random-number block for packings of up to 8192 grains (part of the
draw mapping; never changes)."""

BLOCK_VALUES = 2**26
"""Most outputs of one block (``B * N``); part of the draw mapping."""

_ROWS = 1024
"""Contacts drawn at once by :func:`draw_uniform` (bounds its scratch memory)."""


def block_configs(grains: int) -> int:
    """Configurations per block: :data:`BLOCK`, halved while ``B * N`` exceeds
    :data:`BLOCK_VALUES` (a function of ``N`` only, at least 1)."""
    b = BLOCK
    while b > 1 and b * int(grains) > BLOCK_VALUES:
        b //= 2
    return b


def block_stream(seed: int, block: int) -> np.random.SFC64:
    """The bit generator of block ``block``."""
    return np.random.SFC64(np.random.SeedSequence(seed, spawn_key=(block,)))


HIGH = 1 if sys.byteorder == "little" else 0
"""Index of the high 32-bit half of a 64-bit output viewed as two ``uint32``."""

SCALE = 2.0**-32
"""``u = k * SCALE`` for the 32-bit integer ``k`` of a half."""


def halves(raw: NDArray[np.uint64]) -> tuple[NDArray[np.uint32], NDArray[np.uint32]]:
    """``(high, low)`` 32-bit halves of 64-bit outputs (views along the last axis)."""
    v = raw.view(np.uint32)
    return v[..., HIGH::2], v[..., 1 - HIGH :: 2]


def draw_uniform(seed: int, start: int, stop: int, grains: int, out: Array | None = None) -> Array:
    """Raw uniforms ``u`` of configurations ``start .. stop - 1``, shape ``(stop - start, 2, N)``.

    ``u[r, 0]`` gives ``mu`` and ``u[r, 1]`` gives ``sigma`` of configuration ``start + r``
    (one configuration per row: the layout of a :class:`~mumodel.numeric.packing.Packing`,
    not the one the sweep draws in).
    """
    shape = (stop - start, 2, grains)
    buf = np.empty(shape) if out is None else out
    if buf.shape != shape:
        raise ValueError(f"out must have shape {shape}")
    width = block_configs(grains)
    k = start
    while k < stop:
        block = k // width
        c0 = k - block * width
        c1 = min(stop, (block + 1) * width) - block * width
        bits = block_stream(seed, block)
        for i0 in range(0, grains, _ROWS):
            i1 = min(grains, i0 + _ROWS)
            raw = bits.random_raw((i1 - i0, width))
            for t, half in enumerate(halves(raw)):
                buf[k - start : k - start + c1 - c0, t, i0:i1] = half[:, c0:c1].T * SCALE
        k += c1 - c0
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
        s = check_seed("seed", seed)
        (mlo, mhi), (slo, shi) = check_range("mu", mu_range), check_range("sigma", sigma_range)
    u = draw_uniform(s, 0, k, n)
    return mlo + (mhi - mlo) * u[:, 0, :], slo + (shi - slo) * u[:, 1, :]
