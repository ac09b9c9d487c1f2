"""The static problem of a contact network: sparse balances and Coulomb cones.

Every contact ``k`` carries a normal force ``N_k >= 0`` (compressive) and a tangential force
``T_k`` along ``t_k = (-n_y, n_x)``, ``n_k`` its unit normal from grain ``i`` to the other
body; with rolling resistance also a couple ``r*_k K_k`` (on grain ``i``; ``-r*_k K_k`` on
grain ``j``), ``r*`` the reduced radius ``r_i r_j / (r_i + r_j)`` (``r_i`` at a boundary).
The coefficients of ``(N, T, K)`` in a disk's balances are derived in
:mod:`mumodel.symbolic.model.disk` (which also shows the zigzag's balances to be the special
case of three contacts) and generated into
:func:`mumodel.numeric._kernels.contact_coefficients`; grain ``j`` takes them at ``-n``.
Each grain has three balances::

    sum_k (force on the grain)_x = 0,   sum_k (force on the grain)_y = m,
    sum_k (T_k + s_k (r*_k / r) K_k) = 0

(the last, the moment over the radius ``r``, with ``torque``; ``s_k = +1`` on grain ``i``,
``-1`` on grain ``j``; forces in g).  A piston's contacts carry its load: ``sum N_k =
load``.  Cones: ``|T| <= mu N`` (exact linear constraints in 2D), ``T >= 0`` or ``T <= 0``
where a contact's friction sense is given, and ``|K| <= R N`` with rolling resistance ``R``
(so the couple is at most ``R r* N``, the rolling-resistance law of DEM codes with their
coefficient ``R``).

Unknown order (documented, fixed): ``N_0 .. N_{C-1}, T_0 .. T_{C-1}``, then with rolling
``K_0 .. K_{C-1}``.  Equality rows: the x balances of grains ``0 .. G-1``, their y balances,
their moments (with ``torque``), then one row per piston.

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

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy.sparse import coo_matrix, csr_matrix

from mumodel.numeric import _kernels as kern
from mumodel.numeric.errors import (
    DataError,
    InadmissibleError,
    ParameterError,
    given,
    real_array,
    shown,
)
from mumodel.numeric.frozen import FrozenArrays
from mumodel.numeric.limits import (
    ENVELOPE_LOAD_MAX,
    ENVELOPE_LOAD_RATIO_MIN,
    NETWORK_MASS_RATIO_MAX,
    RANGES,
    check_flag,
)
from mumodel.numeric.network.packing import Network

__all__ = ["NetworkSystem", "idle_piston", "network_system", "require_resolvable"]

Array = NDArray[np.float64]


@dataclass(frozen=True)
class NetworkSystem(FrozenArrays):
    """``a_eq x = b_eq``, ``a_ub x <= b_ub``, ``lower <= x <= upper`` over ``x = (N, T)``
    (``(N, T, K)`` with rolling)."""

    network: Network
    torque: bool
    a_eq: csr_matrix
    b_eq: Array
    a_ub: csr_matrix
    b_ub: Array
    lower: Array
    upper: Array
    rolling: Array | None = None
    """Every contact's rolling resistance ``R``; None: no couples."""

    def __repr__(self) -> str:  # the matrices are as large as the packing
        return (
            f"NetworkSystem({self.network!r}, torque={self.torque}, unknowns={self.size}, "
            f"balances={self.a_eq.shape[0]}, rolling={self.rolling is not None})"
        )

    @property
    def size(self) -> int:
        """Number of unknowns (two per contact, three with rolling)."""
        return int(self.a_eq.shape[1])

    def rank(self) -> int:
        """Rank of the equalities (dense SVD: for reports of small and medium packings)."""
        return int(np.linalg.matrix_rank(self.a_eq.toarray())) if self.a_eq.shape[0] else 0


def _levers(net: Network) -> Array:
    """Every contact's couple lever ``r*``: the reduced radius, ``r_i`` at a boundary.

    Written ``r_i (r_j / (r_i + r_j))``: the product ``r_i r_j`` underflows at radii of
    1e-160 and lost digits there."""
    i, j = net.pair[:, 0], net.pair[:, 1]
    ri, rj = net.radius[i], net.radius[np.maximum(j, 0)]
    return np.asarray(np.where(j >= 0, ri * (rj / (ri + rj)), ri), dtype=np.float64)


def _balances(net: Network, torque: bool, rolling: bool) -> tuple[csr_matrix, Array]:
    C, G = net.contacts, net.grains
    n = net.normals()
    i, j = net.pair[:, 0], net.pair[:, 1]
    k = np.arange(C)
    g = j >= 0
    lever = _levers(net)
    column = {"N": k, "T": C + k, "K": 2 * C + k}
    offset = {"x": 0, "y": G, "moment": 2 * G}
    rows: list[NDArray[np.intp]] = []
    cols: list[NDArray[np.intp]] = []
    vals: list[Array] = []
    # grain i at n, s = +1; grain j at -n, s = -1 (the generated coefficients of one contact)
    sides = (
        (i, k, n, lever / net.radius[i], 1.0),
        (j[g], k[g], -n[g], lever[g] / net.radius[j[g]], -1.0),
    )
    for grain, ks, nk, rho, sign in sides:
        coeffs = kern.contact_coefficients(nk[:, 0], nk[:, 1], rho, sign)
        for balance, row in coeffs.items():
            if balance == "moment" and not torque:
                continue
            for unknown, value in row.items():
                if unknown == "K" and not rolling:
                    continue
                rows.append(offset[balance] + grain)
                cols.append(column[unknown][ks])
                vals.append(np.broadcast_to(np.asarray(value, dtype=np.float64), ks.shape))
    nrows = 3 * G if torque else 2 * G
    pistons = [b for b, bd in enumerate(net.boundaries) if bd.load is not None]
    b_eq = np.zeros(nrows + len(pistons))
    b_eq[G : 2 * G] = net.mass
    for r, b in enumerate(pistons):
        ks = net.boundary_contacts(b)
        rows.append(np.full(ks.size, nrows + r))
        cols.append(ks)
        vals.append(np.ones(ks.size))
        b_eq[nrows + r] = float(net.boundaries[b].load or 0.0)
    shape = (nrows + len(pistons), (3 if rolling else 2) * C)
    a = coo_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))), shape)
    return a.tocsr(), b_eq


def _cones(net: Network, rolling: Array | None) -> tuple[csr_matrix, Array, Array, Array]:
    """``|T| <= mu N`` (and ``|K| <= R N``) as rows (the side a sense fixes becomes a bound
    instead)."""
    C = net.contacts
    k = np.arange(C)
    up = net.sense >= 0  # T - mu N <= 0 needed unless T <= 0 is imposed
    dn = net.sense <= 0  # -T - mu N <= 0 needed unless T >= 0 is imposed
    ku, kd = k[up], k[dn]
    r_up = np.arange(ku.size)
    r_dn = ku.size + np.arange(kd.size)
    rows = [r_up, r_up, r_dn, r_dn]
    cols = [C + ku, ku, C + kd, kd]
    vals = [np.ones(ku.size), -net.mu[ku], -np.ones(kd.size), -net.mu[kd]]
    nrows = ku.size + kd.size
    lower = np.r_[np.zeros(C), np.where(net.sense > 0, 0.0, -np.inf)]
    upper = np.r_[np.full(C, np.inf), np.where(net.sense < 0, 0.0, np.inf)]
    if rolling is not None:
        for sign in (1.0, -1.0):  # sign K - R N <= 0
            rows += [nrows + k, nrows + k]
            cols += [2 * C + k, k]
            vals += [np.full(C, sign), -rolling]
            nrows += C
        lower = np.r_[lower, np.full(C, -np.inf)]
        upper = np.r_[upper, np.full(C, np.inf)]
    a = coo_matrix(
        (np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))), (nrows, lower.size)
    ).tocsr()
    return a, np.zeros(a.shape[0]), lower, upper


def require_resolvable(net: Network) -> None:
    """Refuse a packing whose loads the programmes over its balances do not resolve.

    Building the balances (:func:`network_system`) and their rank need no such check; the
    envelope and the sampler call this before they solve.

    Raises
    ------
    DataError
        Grain masses spanning more than :data:`~mumodel.numeric.limits.NETWORK_MASS_RATIO_MAX`,
        a total load beyond :data:`~mumodel.numeric.limits.ENVELOPE_LOAD_MAX` g, or grains
        lighter than :data:`~mumodel.numeric.limits.ENVELOPE_LOAD_RATIO_MIN` of the pistons'
        loads.
    """
    light, heavy = (int(np.argmin(net.mass)), int(np.argmax(net.mass))) if net.grains else (0, 0)
    if net.grains and net.mass[heavy] > NETWORK_MASS_RATIO_MAX * net.mass[light]:
        raise DataError(
            f"the grains' masses must lie within a factor {NETWORK_MASS_RATIO_MAX:g} of each "
            f"other (grain {int(net.ids[light])} has {shown(net.mass[light])} g, grain "
            f"{int(net.ids[heavy])} {shown(net.mass[heavy])} g): the programmes do not resolve "
            "a light grain beside heavy ones"
        )
    net.check_load(ENVELOPE_LOAD_MAX)
    weight = float(net.mass.sum())
    pistons = net.load() - weight
    if weight < ENVELOPE_LOAD_RATIO_MIN * pistons:
        raise DataError(
            f"the grains' weight ({weight:.3g} g) must be at least {ENVELOPE_LOAD_RATIO_MIN:g} "
            f"of the pistons' loads ({pistons:.3g} g): the programmes do not resolve a lighter "
            "packing under them"
        )


def network_system(
    net: Network, torque: bool = False, rolling: float | Sequence[float] | Array | None = None
) -> NetworkSystem:
    """The balances (with the moment balance when ``torque``) and cones of ``net``.

    ``rolling``: the rolling resistance ``R`` of every contact (one value, or one per
    contact), which needs the moment balance; None: no couples.

    Raises
    ------
    ParameterError
        ``rolling`` without ``torque``, or outside ``[0, COEFF_MAX]``; a network without
        grains (nothing to balance).
    InadmissibleError
        A network without contacts (its grains cannot be held).
    """
    check_flag("torque", torque)
    if not isinstance(net, Network):
        raise ParameterError(f"net must be a Network (got {given(net)})")
    if net.grains == 0:
        raise ParameterError("net has no grains: nothing to balance")
    if net.contacts == 0:  # no force can hold a weight (and a programme needs unknowns)
        raise InadmissibleError(f"the packing has no contacts: grain {net.ids[0]} cannot be held")
    r: Array | None = None
    if rolling is not None:
        if not torque:
            raise ParameterError("rolling needs the moment balance (torque=True)")
        if not real_array(np.asarray(rolling)):  # True is not a rolling resistance
            raise ParameterError(
                f"rolling must be a number or one per contact (got {given(rolling)})"
            )
        r = np.broadcast_to(np.asarray(rolling, dtype=np.float64), (net.contacts,)).copy()
        for value in np.unique(r):
            RANGES["network"]["rolling"].check("rolling", float(value))
    a_eq, b_eq = _balances(net, torque, r is not None)
    a_ub, b_ub, lower, upper = _cones(net, r)
    return NetworkSystem(net, torque, a_eq, b_eq, a_ub, b_ub, lower, upper, r)


def idle_piston(net: Network) -> str | None:
    """Why no force configuration can hold ``net`` whatever its grains do: a piston that
    presses with a load but touches no grain (its contacts' normal forces must add up to the
    load), said in words; None when every loaded piston has a contact."""
    for b, bd in enumerate(net.boundaries):
        if bd.load and not net.boundary_contacts(b).size:
            name = net.boundary_name(b)
            return f"boundary {name} presses with a load of {bd.load:g} g but touches no grain"
    return None
