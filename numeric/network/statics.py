"""The static problem of a contact network: sparse balances and Coulomb cones.

Every contact ``k`` carries a normal force ``N_k >= 0`` (compressive) and a tangential force
``T_k`` along ``t_k = (-n_y, n_x)``, ``n_k`` its unit normal from grain ``i`` to the other
body.  The force on grain ``i`` is ``-n N + t T``; on grain ``j`` (Newton's third law) ``n N
- t T``; both feel the torque ``+T`` times their radius (derived in
:mod:`mumodel.symbolic.model.disk`, which also shows the zigzag's balances to be the special
case of three contacts).  Each grain has three balances::

    sum_k (force on the grain)_x = 0,   sum_k (force on the grain)_y = m,   sum_k T_k = 0

(the last over the radius, with ``torque``; forces in g).  A piston's contacts carry its
load: ``sum N_k = load``.  Cones: ``|T| <= mu N`` (exact linear constraints in 2D), and
``T >= 0`` or ``T <= 0`` where a contact's friction sense is given.

Unknown order (documented, fixed): ``N_0 .. N_{C-1}, T_0 .. T_{C-1}``.  Equality rows: the
x balances of grains ``0 .. G-1``, their y balances, their moments (with ``torque``), then
one row per piston.

Examples
--------
>>> from mumodel.numeric.network.packing import Boundary, Network
>>> floor = Boundary((0.0, 0.0), (0.0, 1.0), 0.5, name="floor")
>>> net = Network.build([(0.0, 1.0, 1.0, 2.0)], [floor], [(0, -1)])
>>> s = network_system(net, torque=True)
>>> s.a_eq.toarray().tolist(), s.b_eq.tolist()
([[0.0, 1.0], [1.0, 0.0], [0.0, 1.0]], [0.0, 2.0, 0.0])
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy.sparse import coo_matrix, csr_matrix

from mumodel.numeric.network.packing import Network

__all__ = ["NetworkSystem", "network_system"]

Array = NDArray[np.float64]


@dataclass(frozen=True)
class NetworkSystem:
    """``a_eq x = b_eq``, ``a_ub x <= b_ub``, ``lower <= x <= upper`` over ``x = (N, T)``."""

    network: Network
    torque: bool
    a_eq: csr_matrix
    b_eq: Array
    a_ub: csr_matrix
    b_ub: Array
    lower: Array
    upper: Array

    @property
    def size(self) -> int:
        """Number of unknowns (two per contact)."""
        return int(self.a_eq.shape[1])

    def rank(self) -> int:
        """Rank of the equalities (dense SVD: for reports of small and medium packings)."""
        return int(np.linalg.matrix_rank(self.a_eq.toarray())) if self.a_eq.shape[0] else 0


def _balances(net: Network, torque: bool) -> tuple[csr_matrix, Array]:
    C, G = net.contacts, net.grains
    n = net.normals()
    nx, ny = n[:, 0], n[:, 1]
    i, j = net.pair[:, 0], net.pair[:, 1]
    k = np.arange(C)
    rows: list[NDArray[np.intp]] = []
    cols: list[NDArray[np.intp]] = []
    vals: list[Array] = []

    def put(r: NDArray[np.intp], c: NDArray[np.intp], v: Array) -> None:
        rows.append(r)
        cols.append(c)
        vals.append(v)

    # grain i: force -n N + t T, t = (-n_y, n_x)
    put(i, k, -nx)
    put(i, C + k, -ny)
    put(G + i, k, -ny)
    put(G + i, C + k, nx)
    g = j >= 0
    jg, kg = j[g], k[g]
    # grain j: the opposite force
    put(jg, kg, nx[g])
    put(jg, C + kg, ny[g])
    put(G + jg, kg, ny[g])
    put(G + jg, C + kg, -nx[g])
    nrows = 2 * G
    if torque:
        put(2 * G + i, C + k, np.ones(C))
        put(2 * G + jg, C + kg, np.ones(kg.size))
        nrows = 3 * G
    pistons = [b for b, bd in enumerate(net.boundaries) if bd.load is not None]
    b_eq = np.zeros(nrows + len(pistons))
    b_eq[G : 2 * G] = net.mass
    for r, b in enumerate(pistons):
        ks = net.boundary_contacts(b)
        put(np.full(ks.size, nrows + r), ks, np.ones(ks.size))
        b_eq[nrows + r] = float(net.boundaries[b].load or 0.0)
    shape = (nrows + len(pistons), 2 * C)
    a = coo_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))), shape)
    return a.tocsr(), b_eq


def _cones(net: Network) -> tuple[csr_matrix, Array, Array, Array]:
    """``|T| <= mu N`` as rows (the side a sense fixes becomes a bound instead)."""
    C = net.contacts
    k = np.arange(C)
    up = net.sense >= 0  # T - mu N <= 0 needed unless T <= 0 is imposed
    dn = net.sense <= 0  # -T - mu N <= 0 needed unless T >= 0 is imposed
    ku, kd = k[up], k[dn]
    r_up = np.arange(ku.size)
    r_dn = ku.size + np.arange(kd.size)
    rows = np.concatenate([r_up, r_up, r_dn, r_dn])
    cols = np.concatenate([C + ku, ku, C + kd, kd])
    vals = np.concatenate([np.ones(ku.size), -net.mu[ku], -np.ones(kd.size), -net.mu[kd]])
    a = coo_matrix((vals, (rows, cols)), (ku.size + kd.size, 2 * C)).tocsr()
    lower = np.r_[np.zeros(C), np.where(net.sense > 0, 0.0, -np.inf)]
    upper = np.r_[np.full(C, np.inf), np.where(net.sense < 0, 0.0, np.inf)]
    return a, np.zeros(a.shape[0]), lower, upper


def network_system(net: Network, torque: bool = False) -> NetworkSystem:
    """The balances (with the moment balance when ``torque``) and cones of ``net``."""
    a_eq, b_eq = _balances(net, torque)
    a_ub, b_ub, lower, upper = _cones(net)
    return NetworkSystem(net, torque, a_eq, b_eq, a_ub, b_ub, lower, upper)
