"""Any 2D packing: the balance of a disk with contacts at arbitrary points, and the zigzag as its
special case (a section of the derivation document).

>>> [s.key for s in build_network()]
['network-contact', 'network-zigzag']
"""

from __future__ import annotations

import sympy as sp

from mumodel.symbolic.derivation.checks import Check, VerificationError, verify_equal
from mumodel.symbolic.derivation.section import Section
from mumodel.symbolic.derivation.steps import Step
from mumodel.symbolic.model.disk import contact_force, contact_torque, zigzag_case
from mumodel.symbolic.model.statics import balance_of_grain
from mumodel.symbolic.symbols import F, N, P, W, alpha, g, i, m

__all__ = ["SECTION", "build_network"]

TITLE = "Any two-dimensional packing"
LABEL = "sec:network"
INTRO = (
    "The zigzag is one contact network. In a packing of disks between fixed straight "
    "boundaries, a contact of a disk sits at the unit normal $\\mathbf n$ from its centre, at "
    "the distance of its radius $r$; it presses with a normal force $N\\ge0$ along "
    "$-\\mathbf n$ and a tangential force $T$ along $\\mathbf t=(-n_y,n_x)$, within Coulomb's "
    "cone $|T|\\le\\mu N$ (two linear inequalities in two dimensions). By Newton's third law "
    "the other body feels the opposite force at the opposite normal, whose tangent is "
    "$-\\mathbf t$: one $(N,T)$ per contact serves both bodies. A disk's three balances are "
    "the sums over its contacts with its weight; \\texttt{mumodel network} assembles them for "
    "every grain of a packing as one sparse system."
)

phi = sp.Symbol("phi", real=True)  # the normal's angle (theta is the paper's contact function)
Nc, Tc = sp.symbols("N T", real=True)
fx, fy = sp.symbols("f_x f_y", real=True)
tau_r = sp.Symbol(r"\tau/r", real=True)


def _contact() -> Step:
    n = sp.Matrix([sp.cos(phi), sp.sin(phi)])
    f = contact_force(n, Nc, Tc)
    torque = sp.simplify(contact_torque(n, Nc, Tc))
    if torque != Tc:
        raise VerificationError(f"network-contact: the torque over the radius is {torque}")
    check = Check("identity", "SymPy's cross product of the contact point and the force")
    # the printed components against the force written out here, -n N + t T with
    # t = (-n_y, n_x), not read back from contact_force
    written = -n * Nc + sp.Matrix([-n[1], n[0]]) * Tc
    components = tuple(verify_equal(f[k], written[k]) for k in range(2))
    return Step(
        "network-contact",
        "The force and torque of one contact",
        "With $\\mathbf n=(\\cos\\phi,\\sin\\phi)$: the force on the disk and its torque "
        "about the centre over the radius; the normal force passes through the centre.",
        tau_r,
        torque,
        check,
        extra=((fx, f[0]), (fy, f[1])),
        extra_checks=tuple(
            Check(c.method, f"{c.detail}, against $-\\mathbf nN+\\mathbf tT$ written out")
            for c in components
        ),
    )


def _zigzag() -> Step:
    diffs = zigzag_case(i)
    if any(d != 0 for d in diffs):
        raise VerificationError(f"network-zigzag: the special case leaves {diffs}")
    lo, up = alpha[i], alpha[i - 1]
    contacts = [
        (sp.Matrix([-1, 0]), N[i], -W[i]),
        (sp.Matrix([sp.sin(lo), -sp.cos(lo)]), P[i], F[i]),
        (sp.Matrix([sp.sin(up), sp.cos(up)]), P[i - 1], -F[i - 1]),
    ]
    zig = balance_of_grain(i)
    # the left sides as the sums over the three contacts, term by term (not expanded)
    forces = [contact_force(n, nn, tt) for n, nn, tt in contacts]
    general = (
        sp.Add(*(f[0] for f in forces), evaluate=False),
        sp.Add(*(f[1] for f in forces), -m[i] * g, evaluate=False),
        sp.Add(*(contact_torque(n, nn, tt) for n, nn, tt in contacts), evaluate=False),
    )
    check = Check("identity", "simplify(disk balance - zigzag balance) = 0, for each of the three")
    return Step(
        "network-zigzag",
        "The zigzag is the special case of three contacts",
        "In grain $i$'s frame of the full static problem its wall contact is at $\\mathbf "
        "n=(-1,0)$ with $T=-W_i$, its lower contact at $(\\sin\\alpha_{i,i+1},-\\cos"
        "\\alpha_{i,i+1})$ with $(N,T)=(P_{i,i+1},F_{i,i+1})$, its upper one at $(\\sin"
        "\\alpha_{i-1,i},\\cos\\alpha_{i-1,i})$ with $(P_{i-1,i},-F_{i-1,i})$: the disk's "
        "horizontal, vertical and moment balances are the column's, term by term.",
        general[0],
        zig[0],
        check,
        extra=((general[1], zig[1]), (general[2], zig[2])),
        extra_checks=(check, check),
    )


def build_network() -> list[Step]:
    """The section's steps, each checked before it is returned."""
    return [_contact(), _zigzag()]


SECTION = Section("network", TITLE, LABEL, INTRO, (build_network,))
