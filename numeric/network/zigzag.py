"""The paper's zigzag column as a contact network: the first test case of the network statics.

Grain ``i`` touches the left wall for even ``i`` and the right wall for odd ``i`` (each its
own vertical boundary line, so that any profile of angles is exact); contact ``i`` joins
grain ``i`` to grain ``i + 1`` at the angle ``alpha_i`` from the vertical, and the last one
joins the bottom grain to a fixed support along the same direction.  The overweight ``P0``
is a piston on grain 0 along the top contact's direction.  In grain ``i``'s frame of
:mod:`mumodel.numeric.envelope` (mirrored for odd ``i``) the contact normals are ``(sin a,
-cos a)`` (below) and ``(sin a', cos a')`` (above), and the paper's cones (``F >= 0``, ``W >=
0``) become friction senses of the network's contacts.  Contact ``k`` of the network is
contact ``k`` of the column: its ``N_k`` is the column's ``P_k``.

Examples
--------
>>> from mumodel.numeric.envelope import StaticProblem
>>> net = zigzag_network(StaticProblem.build(grains=3, mu_max=0.65, sigma_max=0.25))
>>> net.grains, net.contacts, [b.name for b in net.boundaries][:3]
(3, 7, ['left 0', 'right 1', 'left 2'])
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from mumodel.numeric.envelope import StaticProblem
from mumodel.numeric.network.packing import Boundary, Network

__all__ = ["zigzag_network", "zigzag_rolling"]

Array = NDArray[np.float64]


def _global(v: tuple[float, float], grain: int) -> np.ndarray:
    """A vector of grain ``grain``'s local frame in the global frame (odd grains mirrored)."""
    return np.array([v[0] if grain % 2 == 0 else -v[0], v[1]])


def _sense(direction: np.ndarray, n: np.ndarray) -> int:
    """+1 when ``direction`` is along ``t = (-n_y, n_x)``, -1 when against it."""
    return 1 if float(direction @ np.array([-n[1], n[0]])) > 0 else -1


def zigzag_network(prob: StaticProblem, radius: float = 1.0) -> Network:
    """The column ``prob`` as a :class:`~mumodel.numeric.network.packing.Network` (see the
    module docstring)."""
    N = prob.grains
    paper = prob.cones == "paper"
    xy = np.zeros((N, 2))
    xy[0] = (radius, 0.0)
    for i in range(N - 1):
        a = float(prob.alpha[i])
        xy[i + 1] = xy[i] + 2 * radius * _global((math.sin(a), -math.cos(a)), i)
    bounds: list[Boundary] = []
    pair: list[tuple[int, int]] = []
    mu: list[float] = []
    sense: list[int] = []

    def contact(i: int, j: int, m: float, n: np.ndarray, along: np.ndarray) -> None:
        pair.append((i, j))
        mu.append(m)
        sense.append(_sense(along, n) if paper else 0)

    for i in range(N - 1):  # grain contacts: F_i >= 0 along the lower tangent (cos a, sin a)
        a = float(prob.alpha[i])
        n = _global((math.sin(a), -math.cos(a)), i)
        contact(i, i + 1, float(prob.mu_max[i]), n, _global((math.cos(a), math.sin(a)), i))
    for i in range(N):  # walls: W_i >= 0 up the wall
        side = "left" if i % 2 == 0 else "right"
        inward = (1.0, 0.0) if i % 2 == 0 else (-1.0, 0.0)
        wall = (xy[i, 0] - inward[0] * radius, xy[i, 1])
        bounds.append(Boundary(wall, inward, float(prob.sigma_max[i]), name=f"{side} {i}"))
        contact(i, -len(bounds), float(prob.sigma_max[i]), -np.asarray(inward), np.array([0, 1]))
    a = float(prob.alpha[N - 1])  # the support below the bottom grain, along contact N-1
    n = _global((math.sin(a), -math.cos(a)), N - 1)
    bounds.append(Boundary(tuple(xy[N - 1] + radius * n), tuple(-n), float(prob.mu_max[N - 1]),
                           name="support"))  # fmt: skip
    contact(N - 1, -len(bounds), float(prob.mu_max[N - 1]), n,
            _global((math.cos(a), math.sin(a)), N - 1))  # fmt: skip
    t = prob.top_alpha  # the piston above grain 0, along the top contact (sin a', cos a')
    n = _global((math.sin(t), math.cos(t)), 0)
    bounds.append(Boundary(tuple(xy[0] + radius * n), tuple(-n), prob.top_mu_max, prob.P0,
                           name="piston"))  # fmt: skip
    contact(0, -len(bounds), prob.top_mu_max, n, _global((math.cos(t), -math.sin(t)), 0))
    # contact k of the column first: grain contacts, the support, walls, piston
    order = [*range(N - 1), 2 * N - 1, *range(N - 1, 2 * N - 1), 2 * N]
    rows = np.c_[xy, np.full(N, radius), prob.mass]
    net = Network.build(
        [tuple(r) for r in rows], bounds, [pair[k] for k in order],
        mu=[mu[k] for k in order], sense=[sense[k] for k in order],
    )  # fmt: skip
    return net


def zigzag_rolling(prob: StaticProblem, net: Network) -> Array | None:
    """The network's rolling resistance of every contact equivalent to the column's ``R``
    (None without rolling).

    The column's couple is ``r C`` with ``|C| <= R P`` (``r`` the grain radius); the
    network's is ``r* K`` with ``|K| <= R' N``, ``r*`` the reduced radius: ``r / 2`` between
    two grains (so ``R' = 2 R``) and ``r`` at a wall, the support or the piston (``R' = R``).
    """
    if prob.rolling is None:
        return None
    grain = net.pair[:, 1] >= 0
    return np.where(grain, 2.0, 1.0) * float(prob.rolling)
