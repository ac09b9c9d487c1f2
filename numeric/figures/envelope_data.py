"""Data of the envelope figure: what the full static problem admits for Fig. 4's column.

Envelopes (minimum and maximum of every contact force over all admissible configurations,
:mod:`mumodel.numeric.envelope`) for Fig. 4's packing with the bounds of
:data:`mumodel.numeric.paper.ENVELOPE`, against filled mass, with the paper's mu-model
curves of Fig. 4 inside:

* paper cones, no moment balance (exactly what the mu-model can predict at all);
* paper cones with the moment balance (rigid grains without rolling resistance), whose
  minimum is the derivation's column bound ``B_i`` from contact (2,3) down;
* Coulomb cones with the moment balance;
* paper cones with the moment balance and two rolling resistances.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from mumodel.numeric.envelope import Envelope, StaticProblem, envelope, finite_or_none
from mumodel.numeric.experiments import fig4_curves, saturation
from mumodel.numeric.figures.data import FigureData, FigureOptions
from mumodel.numeric.limits import CAP_FACTOR
from mumodel.numeric.paper import ENVELOPE, FIG4
from mumodel.numeric.rolling import r_star, saturation_threshold

__all__ = ["ENVELOPE_CASES", "column_bound", "envelope_figure"]

ENVELOPE_CASES: tuple[tuple[str, str, bool, float | None], ...] = (
    ("paper", "paper", False, None),
    ("paper_torque", "paper", True, None),
    ("coulomb_torque", "coulomb", True, None),
    (f"rolling_{ENVELOPE.rolling[0]:g}", "paper", True, ENVELOPE.rolling[0]),
    (f"rolling_{ENVELOPE.rolling[1]:g}", "paper", True, ENVELOPE.rolling[1]),
)
"""``(name, cones, torque, rolling)`` of the envelopes the figure shows."""


def _problem(cones: str, torque: bool, rolling: float | None) -> StaticProblem:
    return StaticProblem.fig4(cones=cones, torque=torque, rolling=rolling)


def column_bound(filled_mass: np.ndarray, P0: float, alpha_deg: float, mu_max: float) -> Any:
    """``B_i = (M_i g + P0 cos a)/(cos a + mu_max (1 + sin a))`` (paper cones, derivation).

    Examples
    --------
    >>> round(float(column_bound(np.array([500.0]), 80.8, 45.0, 0.65)[0]), 3)
    306.669
    """
    a = math.radians(alpha_deg)
    return (filled_mass + P0 * math.cos(a)) / (math.cos(a) + mu_max * (1 + math.sin(a)))


def envelope_figure(options: FigureOptions) -> FigureData:
    """The envelope figure's data (five envelope programmes of 50 grains)."""
    envs: dict[str, Envelope] = {
        name: envelope(_problem(cones, torque, rolling))
        for name, cones, torque, rolling in ENVELOPE_CASES
    }
    # the two curves of Fig. 4 with the overweight (the envelope is for that overweight)
    curves = fig4_curves(FIG4, "printed", "normal")[1:]
    fm = curves[0].filled_mass
    bound = column_bound(fm, FIG4.overweight, FIG4.alpha_deg, ENVELOPE.mu_max)
    columns = ["i", "filled_mass"]
    for name in envs:
        columns += [f"{name}_min", f"{name}_max"]
    columns += ["column_bound", "mu_model_overweight", "mu_model_profile"]
    rows = []
    for i in range(FIG4.grains):
        row: list[Any] = [i, float(fm[i])]
        for env in envs.values():
            row += [finite_or_none(env.lower[i]), finite_or_none(env.upper[i])]
        row += [float(bound[i])] + [float(c.apparent[i]) for c in curves]
        rows.append(row)
    inside = all(
        bool(np.all(c.apparent >= envs["paper"].lower - 1e-9 * (1 + np.abs(c.apparent))))
        and bool(np.all(c.apparent <= envs["paper"].upper + 1e-9 * (1 + np.abs(c.apparent))))
        for c in curves
    )
    pt, tc = envs["paper_torque"], envs["coulomb_torque"]
    r1, r2 = (envs[f"rolling_{r:g}"] for r in ENVELOPE.rolling)
    sat = saturation(FIG4)
    r_st = r_star(mu=FIG4.mu0, sigma=FIG4.sigma, alpha_deg=FIG4.alpha_deg)
    threshold = saturation_threshold(
        sat, mass=FIG4.mass, alpha_deg=FIG4.alpha_deg, mu_max=ENVELOPE.mu_max,
        sigma_max=ENVELOPE.sigma_max,
    )  # fmt: skip
    # the contacts from which the rigid minimum is the column bound (the top's own
    # constraints hold it above B_i before)
    on_bound = np.isclose(pt.lower, bound, rtol=1e-9, atol=0.0)
    start = next(i for i in range(FIG4.grains + 1) if on_bound[i:].all())
    beyond = tc.status_max.count("at_least")
    unb = tc.status_max.count("unbounded")
    caption = (
        f"Envelopes of the contact force P_{{i,i+1}} over every admissible force configuration "
        f"of Fig. 4's column ({FIG4.grains} grains of {FIG4.mass:g} g, alpha = pi/4, "
        f"overweight {FIG4.overweight:g} g), friction bounded by mu_max = {ENVELOPE.mu_max:g} "
        f"(contacts) and sigma_max = {ENVELOPE.sigma_max:g} (walls), against filled mass. "
        "Grey band: the paper's friction senses (0 <= F <= mu_max P, 0 <= W <= sigma_max N) "
        "without moment balance, exactly the set of mu-model solutions over all profiles in "
        f"the bounds (bottom contact {envs['paper'].lower[-1]:.2f} to "
        f"{envs['paper'].upper[-1]:.2f} g); the paper's two Fig. 4 curves with overweight "
        f"(green; mu = {FIG4.mu0:g} and the printed profile) lie inside "
        f"({'checked' if inside else 'NOT all inside'}). Red band: the same senses with the "
        "moment balance of rigid grains without rolling resistance: its minimum is the "
        f"derivation's column bound B_i from contact ({start},{start + 1}) down (dashed; above "
        f"it at the {start} contacts before; {bound[-1]:.2f} g at the bottom, attained by "
        f"the linear programme there: {pt.lower[-1]:.2f} g) and grows linearly with filled "
        f"mass: no saturation within this model (point contacts of circular grains, one wall "
        f"contact and two neighbours per grain, no friction from front and back plates), "
        f"while the mu-model saturates at {sat:.2f} g. Dark red: the minimum with full "
        f"Coulomb cones and the moment balance ({tc.lower[-1]:.2f} g at the bottom; its "
        f"maximum is finite at every contact, no self-stress ray, but beyond the cap of "
        f"{CAP_FACTOR:g} "
        f"times the load at {beyond} of {FIG4.grains} contacts"
        f"{f', unbounded at {unb}' if unb else ''}). Blue: "
        f"minimum with the paper's senses, the moment balance and rolling resistance R = "
        f"{ENVELOPE.rolling[0]:g} ({r1.lower[-1]:.2f} g at the bottom) and R = "
        f"{ENVELOPE.rolling[1]:g} ({r2.lower[-1]:.2f} g): any R > 0 levels the minimum off "
        f"in deep columns; a column flat at the mu-model's saturation is admissible from R = "
        f"{threshold:.4f} (R* = sigma vartheta/(1 + vartheta) = {r_st:.4f} balances the torque "
        "of the mu-model's own saturated state)."
    )
    params = {
        "grains": FIG4.grains,
        "mass": FIG4.mass,
        "alpha_deg": FIG4.alpha_deg,
        "overweight": FIG4.overweight,
        "mu_max": {"value": ENVELOPE.mu_max, "source": "largest mu of Fig. 4's printed profile"},
        "sigma_max": {"value": ENVELOPE.sigma_max, "source": "sigma_i of Fig. 4"},
        "rolling": list(ENVELOPE.rolling),
        "cases": [
            {"name": n, "cones": c, "torque": t, "rolling": r} for n, c, t, r in ENVELOPE_CASES
        ],
        "status_max": {n: list(e.status_max) for n, e in envs.items()},
        "mu_model_inside_paper_envelope": inside,
        "saturation": sat,
        "rolling_R_star": r_st,
        "rolling_threshold_flat_column": threshold,
        "options": options.as_dict(),
    }
    return FigureData(
        "envelope",
        "Admissible contact forces: the full static problem",
        columns,
        rows,
        params,
        caption,
        [],
        {"envelopes": envs, "curves": curves, "bound": bound, "filled_mass": fm},
    )
