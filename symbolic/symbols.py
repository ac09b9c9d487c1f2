"""The documented symbols of the derivation, in the paper's notation.

Indexing convention (see the README, "Conventions"):

* grains are numbered ``i = 0, 1, ..., N-1`` from the top down;
* contact ``i`` is the grain-grain contact between grains ``i`` and ``i+1``: its normal
  force is ``P[i]`` (the paper's :math:`P_{i,i+1}`), its friction coefficient ``mu[i]``
  (:math:`\\mu_{i,i+1}`) and its angle from the vertical ``alpha[i]`` (:math:`\\alpha_{i,i+1}`);
* contact ``-1`` is the top contact :math:`(-1,0)` that carries the overweight :math:`P_0`;
* ``sigma[i]``, ``N[i]`` and ``m[i]`` belong to grain ``i`` (wall friction, wall normal force,
  mass).

Scalar symbols (homogeneous packing) are positive reals so that SymPy may simplify
square roots and logarithms.
"""

from __future__ import annotations

import sympy as sp

__all__ = [
    "P0",
    "D",
    "N",
    "P",
    "W",
    "alpha",
    "alpha_s",
    "d",
    "ell",
    "g",
    "h",
    "i",
    "j",
    "k",
    "k_J",
    "lam",
    "m",
    "m_s",
    "mu",
    "mu_s",
    "mu_w",
    "n",
    "r",
    "rho",
    "sigma",
    "theta_s",
]

# indices (integers)
i, j, k, n = sp.symbols("i j k n", integer=True)
ell = sp.Symbol("l", integer=True)  # (l: E741, a name read as 1 or I)

# per-contact / per-grain quantities
P = sp.IndexedBase("P", real=True)
N = sp.IndexedBase("N", real=True)
mu = sp.IndexedBase("mu", nonnegative=True)
sigma = sp.IndexedBase("sigma", nonnegative=True)
alpha = sp.IndexedBase("alpha", positive=True)
m = sp.IndexedBase("m", positive=True)
F = sp.IndexedBase(
    "F", real=True
)  # tangential force of contact i (on the upper grain, up the plane > 0)
W = sp.IndexedBase("W", real=True)  # tangential force of the wall on grain i (up when > 0)

# scalars
g = sp.Symbol("g", positive=True)
r = sp.Symbol("r", positive=True)
P0 = sp.Symbol("P_0", nonnegative=True)

# homogeneous packing
mu_s = sp.Symbol("mu", positive=True)
mu_w = sp.Symbol("mu_w", positive=True)
alpha_s = sp.Symbol("alpha", positive=True)
m_s = sp.Symbol("m", positive=True)
d = sp.Symbol("d", positive=True)
h = sp.Symbol("h", positive=True)
rho = sp.Symbol("rho", positive=True)
D = sp.Symbol("D", positive=True)  # grain diameter
theta_s = sp.Symbol("theta", positive=True)  # homogeneous theta, as a name
lam = sp.Symbol("lambda", positive=True)  # the paper's lambda, as a name
k_J = sp.Symbol("k_J", positive=True)  # the Janssen coefficient, as a name
