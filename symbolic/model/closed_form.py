"""The closed form of the contact forces (paper eq. (4)) and its proof.

.. math::

    P_{i,i+1} = \\frac{g}{\\vartheta_{i,i+1}} \\sum_{k=0}^{i}
        \\frac{m_k T_{k+1,i}}{\\eta_{k,k+1} + \\sigma_k}
        + P_0 T_{0,i} \\frac{\\vartheta_{-1,0}}{\\vartheta_{i,i+1}},\\qquad
    T_{i_1,i_2} = \\prod_{n=i_1}^{i_2} \\frac{\\eta_{n-1,n} - \\sigma_n}{\\eta_{n,n+1} + \\sigma_n}

The proof has two independent parts: agreement with the unrolled recursion for 1 to 6 grains
with distinct symbols for every contact (:func:`unrolled_agreement`), and the induction step
for general ``i`` (:func:`induction_residual`), which uses only the two rules "peel the last
term of a finite sum" and "peel the last factor of a finite product".
"""

from __future__ import annotations

import sympy as sp

from mumodel.symbolic.model.finite_sums import normal_form, opaque, shifted_down, written_out
from mumodel.symbolic.model.recursion import Q, eta, recursion_eta_form, transfer, vartheta
from mumodel.symbolic.symbols import P0, g, i, k, m, n, sigma

__all__ = [
    "T",
    "closed_P",
    "closed_Q",
    "induction_residual",
    "unrolled_agreement",
]


def T(lo: sp.Expr, hi: sp.Expr) -> sp.Product:
    """The paper's product ``T_{lo,hi}`` (empty, i.e. 1, when ``hi < lo``)."""
    return sp.Product(transfer(n), (n, lo, hi))


def closed_Q(idx: sp.Expr = i) -> sp.Expr:
    """``Q_i = vartheta_{i,i+1} P_{i,i+1}`` from eq. (4) (``Q_{-1} = vartheta_{-1,0} P_0``)."""
    s = sp.Sum(m[k] * T(k + 1, idx) / (eta[k] + sigma[k]), (k, 0, idx))
    return g * s + P0 * vartheta[-1] * T(0, idx)


def closed_P(idx: sp.Expr = i) -> sp.Expr:
    """The paper's eq. (4) for ``P_{i,i+1}``, with unevaluated sum and products."""
    s = sp.Sum(m[k] * T(k + 1, idx) / (eta[k] + sigma[k]), (k, 0, idx))
    return g / vartheta[idx] * s + P0 * T(0, idx) * vartheta[-1] / vartheta[idx]


def induction_residual() -> sp.Expr:
    """``Q_i - (m_i g/(eta_i+sigma_i) + t_i Q_{i-1})`` with ``Q`` from eq. (4), over a common
    denominator: 0.

    Valid for ``i >= 0``: the last term of the sum over ``k`` is peeled off (its product
    ``T_{i+1,i}`` is empty) and in the remaining terms (``k <= i-1``) the last factor ``t_i``
    of ``T_{k+1,i}`` and of ``T_{0,i}`` is peeled off (:func:`~.finite_sums.shifted_down`);
    with the factors free of ``k`` outside the sum (:func:`~.finite_sums.normal_form`) the
    sums and products are those of ``Q_{i-1}`` and count as independent variables.
    """
    peeled = shifted_down(closed_Q(i), i)
    if peeled is None:  # pragma: no cover - the limits of eq. (4) are peeled
        raise ValueError("the closed form's limits cannot be peeled")
    residual = peeled - recursion_eta_form(i).subs(Q[i - 1], closed_Q(i - 1))
    flat, back = opaque(normal_form(residual))
    return back(sp.cancel(flat))


def unrolled_agreement(grains: int) -> sp.Expr:
    """Difference between eq. (4) and the unrolled recursion for ``grains`` grains (is 0).

    Every contact has its own symbols ``eta_{n,n+1}``, ``sigma_n``, ``m_n``; the recursion
    ``Q_i = m_i g/(eta_i+sigma_i) + t_i Q_{i-1}`` is unrolled from ``Q_{-1} = vartheta_{-1,0}
    P_0`` and compared with the evaluated sums and products of eq. (4) for the last contact.
    The difference is returned over its common denominator (a product of the
    ``eta + sigma``) with the numerator expanded: 0 exactly when the two agree as rational
    functions (``cancel`` would find the same, at twice the cost).
    """
    q = vartheta[-1] * P0
    for j in range(grains):
        q = recursion_eta_form(sp.Integer(j)).subs(Q[j - 1], q)
    closed = written_out(closed_Q(sp.Integer(grains - 1)))
    num, den = sp.fraction(sp.together(q - closed))
    return sp.expand(num) / den
