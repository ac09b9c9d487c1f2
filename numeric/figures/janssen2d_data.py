"""Data of the ``janssen2d`` figure: does the floor load of a poured 2D packing saturate?

For boxes of each width of :class:`Janssen2dSpec` (in mean diameters ``d``), packings of
increasing numbers of grains are poured by the rigid-body engine
(:func:`mumodel.numeric.network.pour.pour`: 2D disks, Coulomb friction at every contact, no
rolling resistance), one pour per fill level, all with the same seed, so that the levels are
independent packings.  Against the filled mass (the grains' weight, g) the figure shows, for
every packing:

* the envelope ``[min, max]`` of the floor load (the apparent mass) over every admissible force
  configuration with the moment balance of every grain and Coulomb's cones
  (:func:`~mumodel.numeric.network.envelope.network_envelope`); a maximum that is unbounded or
  beyond the cap is said so, never plotted as a value;
* the engine's own floor load (its normal forces on the floor contacts);
* the mean and 5-95 % band of the floor load under the force network ensemble
  (:mod:`mumodel.numeric.network.ensemble`), run to a modest ESS (:attr:`Janssen2dSpec.ess`)
  for packings up to :attr:`Janssen2dSpec.fne_max_grains` grains; the caption states the
  diagnostics reached.

Each curve of each width is fitted with the classical Janssen law ``p(z) = p_inf (1 -
exp(-z/lambda))`` (:func:`mumodel.numeric.fit.janssen.fit_janssen`, the Janssen fit of ``mumodel
fit``), and :func:`saturation_verdict` says whether it saturates within the data (and
whether the points show a bend at all: a straight line may fit them as well).

Examples
--------
>>> spec = Janssen2dSpec(widths=(4.0,), layers=4, levels=4, fne_max_grains=8)
>>> spec.fill_levels(4.0)
(4, 8, 12, 16)
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from mumodel.numeric.errors import InadmissibleError, InternalError, ParameterError, check_int
from mumodel.numeric.figures.data import FigureData, FigureOptions
from mumodel.numeric.fit.janssen import JanssenFit, fit_janssen
from mumodel.numeric.limits import RANGES, check_seed
from mumodel.numeric.network.ensemble import NetworkRun, network_polytope, sample_network
from mumodel.numeric.network.envelope import boundary_load, floor_boundary, network_envelope
from mumodel.numeric.network.pour import Pour, PourSpec, pour
from mumodel.numeric.network.statics import network_system
from mumodel.numeric.sampling.diagnostics import LEVELS, RHAT_MAX
from mumodel.numeric.sampling.run import RunSpec

__all__ = [
    "CURVES",
    "SATURATION_SPAN",
    "SMALL",
    "Janssen2dSpec",
    "janssen2d_figure",
    "janssen2d_small_figure",
    "saturation_verdict",
]

Array = NDArray[np.float64]

CURVES = ("envelope_min", "envelope_max", "engine", "fne_mean")
"""The curves fitted with Janssen's law, in the order of the CSV's columns."""

SATURATION_SPAN = 3.0
"""A fitted curve saturates within the data when the largest filled mass is at least this many
decay lengths: there the fitted law is within ``exp(-3)`` (5 %) of ``p_inf``."""

MIN_POINTS = 3
"""Fewest points of a curve that a two-parameter fit is tried on (one degree of freedom)."""


@dataclass(frozen=True)
class Janssen2dSpec:
    """The instance the figure computes.

    The default, widths 4 to 20 mean diameters filled up to 60 grains per diameter of width
    (up to 1200 grains), is deep enough for the narrow boxes to saturate (about a minute on
    one core, most of it in the pours and the ensemble).

    Attributes
    ----------
    widths : tuple of float
        Inner widths of the boxes, in mean diameters (the pour's range, ``RANGES["pack"]``).
    layers : int
        The largest fill, in grains per mean diameter of width: ``layers * width`` grains.
    levels : int
        Fill levels per width, evenly spaced up to the largest (at least 3, so that each curve
        can be fitted).
    fne_max_grains : int
        The force network ensemble is sampled for packings of at most this many grains (its
        rounding and chains grow quickly with the packing); larger packings have no FNE point.
    ess : int
        Bulk and tail ESS the ensemble's chains run to (a modest target; the caption states
        what was reached).
    chains : int
    seed : int
        Seed of every pour (the same for all fill levels) and of the ensemble's chains.
    """

    widths: tuple[float, ...] = (4.0, 8.0, 12.0, 16.0, 20.0)
    layers: int = 60
    levels: int = 6
    fne_max_grains: int = 100
    ess: int = 100
    chains: int = 4
    seed: int = 1

    def __post_init__(self) -> None:
        pack = RANGES["pack"]
        if not self.widths:
            raise ParameterError("widths must list at least one width")
        for w in self.widths:
            pack["width"].check("width", w)
        put = object.__setattr__  # frozen: the checked values are stored as plain ints
        put(self, "levels", check_int("levels", self.levels, MIN_POINTS))
        put(self, "layers", check_int("layers", self.layers, 1))
        most = self.layers * min(self.widths)
        if self.levels > most:
            raise ParameterError(
                f"levels must be at most layers * width = {most:g} (got {self.levels}): each "
                "level needs more grains than the one below"
            )
        for w in self.widths:
            pack["grains"].check("grains", self.fill_levels(w)[-1])
            pack["grains"].check("grains", self.fill_levels(w)[0])
        put(self, "fne_max_grains", check_int("fne_max_grains", self.fne_max_grains, 0))
        put(self, "seed", check_seed("seed", self.seed))
        RunSpec(chains=self.chains, ess=self.ess, seed=self.seed)  # checks chains and ess

    def fill_levels(self, width: float) -> tuple[int, ...]:
        """Grains of each fill level of ``width``: ``layers * width * k / levels``, k = 1 to
        ``levels``."""
        top = self.layers * width
        return tuple(max(1, round(top * k / self.levels)) for k in range(1, self.levels + 1))

    def as_dict(self) -> dict[str, Any]:
        """JSON-friendly."""
        return {
            "widths": list(self.widths),
            "layers": self.layers,
            "levels": self.levels,
            "fill_levels": {f"{w:g}": list(self.fill_levels(w)) for w in self.widths},
            "fne_max_grains": self.fne_max_grains,
            "ess": self.ess,
            "chains": self.chains,
            "seed": self.seed,
        }


SMALL = Janssen2dSpec(widths=(4.0,), layers=40, levels=5, fne_max_grains=40)
"""The small instance of the ``janssen2d-small`` figure, which ``reproduce`` draws: one box 4 d
wide filled with 32 to 160 grains (about 4 s), the ensemble only for the smallest fill.  It
shows the figure's workings; its five minima scatter, and a straight line fits them as well as
Janssen's law (the default :class:`Janssen2dSpec`, six levels to 240 grains at this width,
shows the minimum saturating)."""


@dataclass(frozen=True)
class _Level:
    """One poured packing and what the figure reads from it."""

    width: float
    grains: int
    poured: Pour
    filled_mass: float
    height: float
    env_min: float | None
    env_max: float | None
    status_max: str
    engine: float
    fne: NetworkRun | None
    fne_note: str
    fne_stats: tuple[float, float, float] | None


def _level(spec: Janssen2dSpec, width: float, grains: int) -> _Level:
    p = pour(PourSpec(grains=grains, width=width, seed=spec.seed))
    if not p.settled:
        raise InternalError(
            f"internal error: the pour of {grains} grains in a box {width:g} d wide did not "
            "settle within "
            f"{p.steps} steps"
        )
    net = p.network
    floor = floor_boundary(net)
    sys_ = network_system(net, torque=True)
    try:
        env = network_envelope(sys_, [boundary_load(net, floor)])
    except InadmissibleError:
        # the engine's contacts hold its forces only to its residuals (module docstring of
        # pour): exact balances and cones may admit no configuration at all
        lower, upper, status = math.nan, math.nan, "infeasible"
    else:
        lower, upper, status = float(env.lower[0]), float(env.upper[0]), env.status_max[0]
    on_floor = net.boundary_contacts(floor)
    engine = float(p.normal[on_floor].sum())
    run: NetworkRun | None = None
    note = "sampled"
    stats = None
    if grains > spec.fne_max_grains:
        note = f"not sampled (more than {spec.fne_max_grains} grains)"
    elif status in ("unbounded", "infeasible"):
        note = f"not sampled ({status})"
    else:
        npol = network_polytope(sys_)
        run = sample_network(npol, RunSpec(chains=spec.chains, ess=spec.ess, seed=spec.seed))
        load = run.draws[..., on_floor].sum(axis=-1).ravel()
        stats = (
            float(load.mean()),
            float(np.quantile(load, LEVELS[0])),
            float(np.quantile(load, LEVELS[-1])),
        )
    top = float(np.max(net.xy[:, 1] + net.radius))
    return _Level(
        width, grains, p, float(net.mass.sum()), top, None if status == "infeasible" else lower,
        upper if status == "optimal" else None, status, engine, run, note, stats,
    )  # fmt: skip


def saturation_verdict(fit: JanssenFit | None, z: Array, y: Array) -> str:
    """``saturates``, ``saturation beyond the data``, ``not told from a straight line`` or
    ``fit rejected``, for the fit ``fit`` of the points ``(z, y)`` (NaN: no point).

    Rejected: no fit (too few points), a parameter at a bound of the fit's box, an
    identifiability warning, or an undefined standard error.  Not told from a straight line:
    a line ``a + b z``, with as many parameters, fits the points as well (a sum of squared
    residuals no larger than the Janssen law's), so they show no bend.  Beyond the data: the
    largest filled mass is less than :data:`SATURATION_SPAN` decay lengths, the decay length
    taken one standard error above its estimate (a loosely determined one does not pass).

    Examples
    --------
    >>> z = np.array([10.0, 20.0, 40.0, 80.0])
    >>> noise = np.array([0.0, 0.1, -0.1, 0.0])
    >>> y = 30 * (1 - np.exp(-z / 15)) + noise
    >>> saturation_verdict(fit_janssen(z, y, None), z, y)
    'saturates'
    >>> y = 90 * (1 - np.exp(-z / 60)) + noise
    >>> saturation_verdict(fit_janssen(z, y, None), z, y)
    'saturation beyond the data'
    >>> y = 0.9 * z + noise  # a straight line
    >>> saturation_verdict(fit_janssen(z, y, None), z, y)
    'fit rejected'
    >>> y = np.array([19.0, 29.5, 25.1, 22.0, 38.4])  # scattered: no bend
    >>> z = np.array([25.0, 50.0, 75.0, 100.0, 125.0])
    >>> saturation_verdict(fit_janssen(z, y, None), z, y)
    'not told from a straight line'
    """
    if fit is None or _rejection(fit) is not None:
        return "fit rejected"
    ok = np.isfinite(y)
    zs, ys = np.asarray(z, dtype=np.float64)[ok], np.asarray(y, dtype=np.float64)[ok]
    line = np.polynomial.Polynomial.fit(zs, ys, 1)  # least squares, as the Janssen fit
    if float(np.sum((ys - line(zs)) ** 2)) <= float(np.sum((ys - fit.at(zs)) ** 2)):
        return "not told from a straight line"
    stderr = fit.stats.stderr[1]
    if stderr is None:  # (refused by _rejection already)
        return "fit rejected"
    if float(zs.max()) < SATURATION_SPAN * (fit.decay_length + stderr):
        return "saturation beyond the data"
    return "saturates"


def _fit(z: Array, y: Array) -> JanssenFit | None:
    ok = np.isfinite(y)
    return fit_janssen(z[ok], y[ok], None) if np.count_nonzero(ok) >= MIN_POINTS else None


def _rejection(fit: JanssenFit | None) -> str | None:
    """Why :func:`saturation_verdict` rejects ``fit`` (None: it does not)."""
    if fit is None:
        return f"fewer than {MIN_POINTS} points"
    if fit.at_bound:
        return f"{', '.join(fit.at_bound)} at a bound"
    if fit.stats.warnings:
        return "parameters not identifiable from these points"
    if None in fit.stats.stderr:
        return "standard errors undefined"
    return None


def _fit_record(fit: JanssenFit | None, z: Array, y: Array, per_height: float) -> dict[str, Any]:
    ok = np.isfinite(y)
    z_max = float(z[ok].max()) if ok.any() else 0.0
    rec: dict[str, Any] = {"points": int(np.count_nonzero(ok)), "z_max": z_max}
    rec["verdict"] = saturation_verdict(fit, z, y)
    rec["rejected_because"] = _rejection(fit)
    if fit is None:
        return rec
    se = fit.stats.stderr
    rec.update(
        p_inf=fit.p_inf,
        p_inf_stderr=se[0],
        decay_length=fit.decay_length,
        decay_length_stderr=se[1],
        decay_depth=fit.decay_length / per_height,
        chi2=fit.stats.chi2,
        at_bound=list(fit.at_bound),
        warnings=list(fit.stats.warnings),
    )
    return rec


def _number(x: float) -> str:
    """A number as the caption prints it (three significant digits)."""
    return f"{x:.3g}"


def _fit_text(name: str, rec: dict[str, Any]) -> str:
    if rec["verdict"] != "fit rejected" and "p_inf" not in rec:
        return f"{name}: {rec['verdict']}"
    if rec["verdict"] == "fit rejected":
        return f"{name}: fit rejected ({rec['rejected_because']})"
    return (
        f"{name}: p_inf = {_number(rec['p_inf'])} g, lambda = {_number(rec['decay_length'])} g "
        f"({_number(rec['decay_depth'])} d deep), {rec['verdict']}"
    )


_LABELS = {
    "envelope_min": "minimum",
    "envelope_max": "maximum",
    "engine": "engine",
    "fne_mean": "FNE mean",
}


def janssen2d_small_figure(options: FigureOptions) -> FigureData:
    """The ``janssen2d-small`` figure's data: :data:`SMALL` poured, bounded, sampled and
    fitted."""
    return janssen2d_figure(options, SMALL, name="janssen2d-small")


def janssen2d_figure(
    options: FigureOptions, spec: Janssen2dSpec | None = None, name: str = "janssen2d"
) -> FigureData:
    """The ``janssen2d`` figure's data: ``spec`` (default :class:`Janssen2dSpec`) poured,
    bounded, sampled and fitted (``name``: the figure's, for its files)."""
    spec = spec or Janssen2dSpec()
    levels = {w: [_level(spec, w, n) for n in spec.fill_levels(w)] for w in spec.widths}
    columns = [
        "width", "grains", "contacts", "contacts_per_grain", "filled_mass", "height",
        "envelope_min", "envelope_max", "status_max", "engine", "fne_mean", "fne_q05", "fne_q95",
        "fne",
    ]  # fmt: skip
    rows: list[list[Any]] = []
    series: dict[str, Any] = {"widths": {}}
    fits: dict[str, dict[str, Any]] = {}
    diag: list[dict[str, Any]] = []
    for w, lv in levels.items():
        z = np.array([x.filled_mass for x in lv])
        curves = {
            "envelope_min": np.array([math.nan if x.env_min is None else x.env_min for x in lv]),
            "envelope_max": np.array([math.nan if x.env_max is None else x.env_max for x in lv]),
            "engine": np.array([x.engine for x in lv]),
            "fne_mean": np.array([math.nan if x.fne_stats is None else x.fne_stats[0] for x in lv]),
        }
        band = np.array([(math.nan,) * 2 if x.fne_stats is None else x.fne_stats[1:] for x in lv])
        # mass per unit height of the largest fill: a decay length in g as a depth in d
        per_height = lv[-1].filled_mass / lv[-1].height
        fitted = {k: _fit(z, y) for k, y in curves.items()}
        beyond = [x.status_max for x in lv if x.status_max in ("unbounded", "at_least")]
        if beyond:
            fitted["envelope_max"] = None  # a maximum beyond the cap or unbounded is no value
        fits[f"{w:g}"] = {k: _fit_record(fitted[k], z, curves[k], per_height) for k in CURVES} | {
            "mass_per_height": per_height
        }
        if beyond:
            fits[f"{w:g}"]["envelope_max"]["verdict"] = (
                "does not saturate (maximum unbounded)"
                if "unbounded" in beyond
                else "not fitted (maximum beyond the cap)"
            )
        drawn = {k: f for k, f in fitted.items() if fits[f"{w:g}"][k]["verdict"] != "fit rejected"}
        series["widths"][w] = {
            "filled_mass": z, "curves": curves, "fne_band": band, "fits": drawn,
            "status_max": [x.status_max for x in lv],
        }  # fmt: skip
        for x in lv:
            fne = x.fne_stats
            rows.append([
                w, x.grains, x.poured.network.contacts, _per_grain(x), x.filled_mass, x.height,
                x.env_min, x.env_max, x.status_max, x.engine,
                *(fne if fne is not None else (None,) * 3), x.fne_note,
            ])  # fmt: skip
            if x.fne is not None:
                diag.append(_diagnostics(x))
    params = {
        "spec": spec.as_dict(),
        "pour": _pour_conditions(spec),
        "statics": "rigid 2D disks, Coulomb cones |T| <= mu N at every contact, force and "
        "moment balance of every grain (network_envelope, torque=True)",
        "fne": {
            "measure": "flat on the admissible (N, T) with the moment balance",
            "quantiles": [LEVELS[0], LEVELS[-1]],
            "ess_target": spec.ess,
            "diagnostics": diag,
        },
        "saturation_rule": f"fit not rejected and the largest filled mass at least "
        f"{SATURATION_SPAN:g} decay lengths",
        "fits": fits,
        "options": options.as_dict(),
    }
    caption = _caption(spec, levels, fits, diag)
    return FigureData(
        name,
        "Floor load of poured 2D packings against filled mass, with Janssen fits",
        columns,
        rows,
        params,
        caption,
        [],
        series,
    )


def _per_grain(x: _Level) -> float:
    """Mean contacts per grain (a grain contact counts for both grains)."""
    net = x.poured.network
    return float((2 * np.count_nonzero(net.pair[:, 1] >= 0) + np.count_nonzero(net.pair[:, 1] < 0))
                 / net.grains)  # fmt: skip


def _pour_conditions(spec: Janssen2dSpec) -> dict[str, Any]:
    p = PourSpec(grains=1, width=spec.widths[0], seed=spec.seed)
    return {
        "engine": "pymunk (Chipmunk2D), rigid disks, no rolling resistance",
        "mu": p.mu,
        "polydispersity": p.polydispersity,
        "seed": spec.seed,
        "scheme": "one pour per fill level, all with the same seed",
    }


def _diagnostics(x: _Level) -> dict[str, Any]:
    run = x.fne
    assert run is not None
    s = run.summary
    varying = s.rhat.size > 0
    return {
        "width": x.width,
        "grains": x.grains,
        "dimension": run.polytope.chart.dimension,
        "draws_per_chain": int(run.draws.shape[1]),
        "rhat_max": float(s.rhat.max()) if varying else None,
        "ess_bulk_min": float(s.ess_bulk.min()) if varying else None,
        "ess_tail_min": float(s.ess_tail.min()) if varying else None,
        "target_met": run.target_met,
    }


def _caption(
    spec: Janssen2dSpec,
    levels: dict[float, list[_Level]],
    fits: dict[str, dict[str, Any]],
    diag: list[dict[str, Any]],
) -> str:
    pc = _pour_conditions(spec)
    widths = ", ".join(f"{w:g}" for w in spec.widths)
    parts = [
        f"Floor load (apparent mass) of 2D packings of disks poured by a rigid-body engine "
        f"(pymunk; friction mu = {pc['mu']:g} at every contact, radii "
        f"{pc['polydispersity']:g} polydisperse, no rolling resistance) into boxes {widths} "
        f"mean diameters d wide, against the filled mass; {spec.levels} fill levels per width "
        f"up to {spec.layers} grains per d of width, one pour per level with seed {spec.seed}. "
        "Grey band: the minimum and maximum over every admissible force configuration (force "
        "and moment balance of every grain, Coulomb cones); black: the engine's floor load; "
        f"blue: the mean and, as error bars, the {LEVELS[0]:.0%}-{LEVELS[-1]:.0%} range of the "
        f"force network ensemble ("
        + (f"packings up to {spec.fne_max_grains} grains" if diag else "no packing sampled")
        + "); dashed: the Janssen fits "
        "p = p_inf (1 - exp(-z/lambda)) that are not rejected, z the filled mass; dotted: the "
        "weight of the grains."
    ]
    z = [_per_grain(x) for lv in levels.values() for x in lv]
    parts.append(
        f"Contacts per grain: {min(z):.2f} to {max(z):.2f} (the paper's zigzag has three)."
    )
    every = [x for lv in levels.values() for x in lv]
    odd = [
        f"{x.status_max.replace('_', ' ')} at {x.grains} grains (width {x.width:g} d)"
        for x in every
        if x.status_max in ("unbounded", "at_least")
    ]
    if odd:
        parts.append(
            "The maximum is not a value where it is unbounded or beyond the cap of 1e6 times "
            "the load (at least: a checked lower bound): " + "; ".join(odd) + " (marked at the "
            "top, not plotted as a value)."
        )
    else:
        parts.append("Every maximum is finite.")
    bad = [
        f"{x.grains} grains (width {x.width:g} d)" for x in every if x.status_max == "infeasible"
    ]
    if bad:
        parts.append(
            "No admissible configuration holds the engine's contacts exactly (its forces balance "
            "only to its residuals) at " + "; ".join(bad) + ": no envelope there."
        )
    if diag:
        varying = [d for d in diag if d["rhat_max"] is not None]
        runs = (
            f"{len(diag)} ensemble run{'s' if len(diag) > 1 else ''} of {spec.chains} chains "
            f"to ESS {spec.ess}"
        )
        if varying:
            met = all(d["target_met"] for d in diag)
            parts.append(
                f"{runs}: R-hat at most {max(d['rhat_max'] for d in varying):.3f}, bulk ESS at "
                f"least {min(d['ess_bulk_min'] for d in varying):.0f}, tail ESS at least "
                f"{min(d['ess_tail_min'] for d in varying):.0f} ("
                + ("target met" if met else "target NOT met")
                + f"; R-hat limit {RHAT_MAX:g}), for the floor load and the force distribution."
            )
        else:
            parts.append(f"{runs}: the floor load is pinned in every one.")
    for w, rec in fits.items():
        texts = [_fit_text(_LABELS[k], rec[k]) for k in CURVES]
        parts.append(f"Janssen fits at width {w} d: " + "; ".join(texts) + ".")
    sat_min = [w for w, rec in fits.items() if rec["envelope_min"]["verdict"] == "saturates"]
    parts.append(
        "The minimum admissible floor load saturates within the data at width "
        + ", ".join(f"{w} d" for w in sat_min)
        + "."
        if sat_min
        else "The minimum admissible floor load is not shown to saturate within the data at "
        "any width."
    )
    return " ".join(parts)
