"""Where the computations stay finite, and the size caps that keep memory bounded.

Every numeric parameter has a range, and :data:`RANGES` is the one table of them: the command
line builds its option types and its ``--help`` from it, the library's API (``FitSetup``,
``MeasuredCurve``, ``StaticProblem``) checks the same intervals with
:class:`~mumodel.numeric.errors.ParameterError` naming the parameter, and README, "Ranges and
caps" states them.  Ranges are checked before any work.  They come from two sources:

* **Finite arithmetic.** Every force a command reports (P, N = vartheta P + ..., the vertical
  load theta P, the friction mu P, the moment residual) must stay below :data:`FORCE_MAX`.
  Eq. (3) is linear in the overweight and the masses,
  ``P_i = P_0 G_i + sum_k s_k G_i/G_k`` with the gains ``g_k`` and sources ``s_k`` of the
  recursion and ``G_i = prod_{k<=i} g_k``, so :func:`check_force_range` bounds the largest
  force from the gains in logarithms (no overflow is possible while it does so) and names the
  option whose share is too large: ``--overweight``, ``--mass`` or, when the chain itself
  amplifies beyond the double range, ``--grains``.  Friction coefficients are capped at
  :data:`COEFF_MAX`, so that products of two coefficients with a force stay finite.
* **Memory.** Sizes are capped so that the peak resident memory stays below about 1 GiB
  (checked under ``resource.setrlimit`` in the tests): :data:`SOLVE_GRAINS_MAX` grains for
  ``solve`` (measured peak 0.37 GiB with the recursion, 0.6 GiB with the linear system, for
  the packing, the forces and the streamed output), :data:`KJ_POINTS_MAX` (mu, mu_w) pairs
  for ``kj`` (0.18 GiB).

Examples
--------
>>> from mumodel.numeric.packing import Packing
>>> check_force_range(Packing.homogeneous(grains=50, mu=0.65, sigma=0.25, P0=80.8))
>>> check_force_range(  # doctest: +ELLIPSIS
...     Packing.homogeneous(grains=50, mu=0.65, sigma=0.25, P0=1e300)
... )
Traceback (most recent call last):
...
mumodel.numeric.errors.ParameterError: P0 must lie in [0, 1.11e+299] for these ...
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import fields
from typing import Any

import numpy as np
from numpy.typing import NDArray

from mumodel.numeric import _kernels as kern
from mumodel.numeric.errors import ParameterError, check_int, given, limit_text, shown
from mumodel.numeric.interval import Interval
from mumodel.numeric.packing import ALPHA, COEFF_MAX, FORCE_MAX, Packing
from mumodel.numeric.packing import COEFFICIENT as _COEFF
from mumodel.numeric.packing import MASS as _MASS
from mumodel.numeric.packing import OVERWEIGHT as _OVERWEIGHT
from mumodel.numeric.solvers.iterative import recursion_coefficients
from mumodel.numeric.torque import torque_forces

__all__ = [
    "CHAIN_LOG_MAX",
    "COEFF_MAX",
    "DATA_MASS_MAX",
    "DATA_MAX_BYTES",
    "DATA_MAX_ROWS",
    "ENSEMBLE_CONFIGS_MAX",
    "ENSEMBLE_GRAINS_MAX",
    "ENVELOPE_COEFF_MAX",
    "ENVELOPE_GRAINS_MAX",
    "ENVELOPE_LOAD_MAX",
    "ENVELOPE_LOAD_RATIO_MIN",
    "ENVELOPE_ROLLING_GRAINS_MAX",
    "FIT_GRAINS_MAX",
    "FIT_PLOT_POINTS",
    "FORCE_MAX",
    "KJ_POINTS_MAX",
    "KJ_RATIO_MIN",
    "NETWORK_DUMP_MAX_BYTES",
    "NETWORK_MASS_RATIO_MAX",
    "NETWORK_MAX_BYTES",
    "NETWORK_SAMPLE_UNKNOWNS_MAX",
    "PACK_GRAINS_MAX",
    "PACK_LOAD_MAX",
    "PACK_LOAD_MIN",
    "PACK_MU_MAX",
    "PACK_STEPS_MAX",
    "PACK_WIDTH_MAX",
    "PAPER_MAX_BYTES",
    "PARAMETERS",
    "RANGES",
    "SOLVE_GRAINS_MAX",
    "ChainRangeError",
    "Interval",
    "check_envelope_load",
    "check_force_range",
    "check_kj_range",
    "check_static_problem",
    "check_torque_range",
]

Array = NDArray[np.float64]

SEED_MAX = 2**128 - 1
"""Largest seed (NumPy's ``SeedSequence`` takes any integer; 128 bits is its entropy pool)."""


def check_seed(name: str, value: object) -> int:
    """``value`` as a seed: an integer from 0 to :data:`SEED_MAX` (not a bool, a float or a
    string), else a :class:`ParameterError` naming ``name``.

    Examples
    --------
    >>> check_seed("seed", 7)
    7
    >>> check_seed("seed", 1.5)
    Traceback (most recent call last):
    ...
    mumodel.numeric.errors.ParameterError: seed must be an integer from 0 to 2**128 - 1 (got 1.5)
    """
    return check_int(name, value, 0, SEED_MAX, "2**128 - 1")


def check_flag(name: str, value: object) -> bool:
    """``value`` as a switch: True or False (a string such as ``"no"`` is not one).

    Examples
    --------
    >>> check_flag("torque", "no")
    Traceback (most recent call last):
    ...
    mumodel.numeric.errors.ParameterError: torque must be True or False (got 'no')
    """
    if not isinstance(value, (bool, np.bool_)):
        raise ParameterError(f"{name} must be True or False (got {given(value)})")
    return bool(value)


CAP_FACTOR = 1e6
"""Cap of every contact force, in units of the load (the column's overweight + weight, a
packing's weight + piston loads): beyond a million times the load HiGHS no longer resolves the
balances in double precision.  A maximum that needs a force at the cap is reported as
``at_least`` (finite, at least the value shown); only a self-stress ray makes it
``unbounded``."""


SOLVE_GRAINS_MAX = 2_000_000
"""Most grains of ``mumodel solve`` (peak memory 0.6 GiB at the cap, linear method)."""

KJ_POINTS_MAX = 2_000_000
"""Most (mu, mu_w) pairs of ``mumodel kj`` (peak memory 0.18 GiB at the cap)."""

PAPER_MAX_BYTES = 1 << 20
"""Largest ``--paper`` file (1 MiB; the paper is about 30 KiB): read in one pass, never more."""

CHAIN_LOG_MAX = 345.0
"""Largest log of the chain's gain product (about 1e150): beyond it ``--grains`` is named."""

ENVELOPE_GRAINS_MAX = 2000
"""Largest column of ``mumodel envelope`` (2N linear programmes of about 4N variables each);
measured with ``--torque``: about 20 s of one core per sweep of 2000 programmes."""

ENVELOPE_ROLLING_GRAINS_MAX = 1000
"""Largest column with rolling resistance (6N variables, and each programme needs more
pivots): about 19 s of one core per sweep at 1000 grains, 136 s at 2000."""

ENVELOPE_LOAD_RATIO_MIN = 1e-12
"""Smallest weight of the grains, as a fraction of the overweight, the envelope accepts: HiGHS
fails to resolve columns whose grains weigh 1e-22 of the overweight (80.8 g on grains of
1e-20 g; measured), and the programmes keep forces to 1e-9 of the column's load."""

NETWORK_MASS_RATIO_MAX = 1e6
"""Largest ratio of the heaviest grain's mass to the lightest's in a packing the network
commands take: HiGHS failed to resolve the contact envelopes of 30 poured grains whose masses
span 1e8 (a programme ended ``unknown``, another 1.4e-8 off its balances; measured with
seeds 1 to 4); 1e6 was resolved for every seed (disks whose radii differ by a factor 30
have masses 900 apart)."""

ENVELOPE_COEFF_MAX = 100.0
"""Largest friction bound and rolling resistance of ``mumodel envelope``.  The linear
programmes hold products of two bounds with a force; beyond 10^2 each, HiGHS in double
precision stops meeting the balance tolerance (measured: mu_max = sigma_max = 10^3 fails at
200 grains, 10^4 alone at 50), and physical friction coefficients are below 10."""

ENVELOPE_LOAD_MAX = 1e294
"""Largest load of an envelope's column, overweight plus the grains' masses (g): the linear
programmes are solved in units of the load and bound every force by 10^6 times it, so forces
stay below :data:`FORCE_MAX`."""

WORKERS_MAX = 8
"""Most worker processes a command takes (``--workers``)."""

NETWORK_LENGTH_MAX = 1e100
"""Largest absolute coordinate or radius of a 2D packing's grains and boundaries (any length
unit): squared distances stay far inside the double range (they overflow from about 1.3e154)."""

NETWORK_MASS_MIN = 1e-300
"""Lightest grain of a 2D packing (g): lighter masses are subnormal or nearly so, too few
digits for the programmes (an optimum broke a constraint by 40 % at masses of 1e-320 g)."""

NETWORK_SAMPLE_UNKNOWNS_MAX = 1500
"""Largest network (unknowns of its balances) whose force network ensemble ``network sample``
draws: setting the polytope up (its null space, implicit equalities and rounding) holds
dense matrices of the inequalities, measured before the first step at 996 unknowns (300
poured grains with the moment balance) 50 s and 0.43 GB, at 1980 unknowns 271 s and
1.2 GB, at 3308 more than 600 s and 2.6 GB."""

NETWORK_RANK_UNKNOWNS_MAX = 6000
"""Largest network (unknowns, two per contact) whose rank ``mumodel network info`` computes:
a dense SVD, about 10 s and 0.3 GiB at the cap; beyond, the rank is not reported."""

PACK_GRAINS_MAX = 10_000
"""Most grains ``mumodel pack`` pours.  Time grows faster than the grains (each step costs
about N, and deeper piles need more steps): measured as whole processes on a shared core,
1000 grains in 5 s, 2000 grains (width 45) in 20 s and 80 MiB, 10 000 grains in a shallow
box (width 250) in 330 s; 5000 grains in a narrower box had not settled after 170 s (a pile
that does not settle within the step cap is reported and nothing is written)."""

PACK_WIDTH_MAX = 1000.0
"""Widest box of ``mumodel pack``, in mean diameters."""

PACK_MU_MAX = 10.0
"""Largest friction coefficient of ``mumodel pack`` (physical ones are below 2)."""

PACK_LOAD_MAX = 250.0
"""Heaviest piston of ``mumodel pack``, g, about 300 mean grain masses: the engine's impulse
solver settles a piston of 300 g on 40 grains (residual forces 4e-5 of its load) and does not
settle one of 1000 g (measured)."""

PACK_LOAD_MIN = 1e-2
"""Lightest piston of ``mumodel pack``, g (about 1/80 of a mean grain): the engine divides by
the piston's mass, and a subnormal one (5e-324 g) made its position NaN."""

PACK_STEPS_MAX = 10**7
"""Largest step cap of ``mumodel pack``."""

SAMPLE_GRAINS_MAX = 200
"""Longest column ``mumodel sample`` takes: the chart's dense null space and rounding grow as
N^2 to N^3, and the steps the chains need as N^2 (measured: 45 s at 50 grains to ESS 400)."""

SAMPLE_DRAWS_BYTES_MAX = 256 * 2**20
"""Most bytes of recorded draws ``mumodel sample`` keeps (chains x draws x coordinates
doubles): with the diagnostics' copies of the contact forces a run stays within 1 GiB.  A
``--samples`` beyond it is refused; ``--ess`` mode stops there and says so."""

SAMPLE_DRAWS_MAX = 1_000_000
"""Recorded draws per chain, and the largest ESS target (memory: chains x draws x unknowns
doubles)."""

FIT_GRAINS_MAX = 10**5
"""Largest column ``mumodel fit`` builds (filled mass / grain mass).  Time: every step of the
optimiser solves the column and its sensitivities (measured: about 0.3 s per step at 10^5
grains on a shared core, a few hundred steps over the start values)."""

FIT_PLOT_POINTS = 5000
"""Most data points ``mumodel fit --plot`` draws in each panel (evenly spaced, the legend says
how many of how many): a million markers at 3.4 inches took 1 GiB to draw, 0.47 GiB this way."""

DATA_MASS_MAX = 1e30
"""Largest mass (g) ``mumodel fit`` takes: grain mass, overweight, and every filled mass,
apparent mass and uncertainty of the data; the smallest uncertainty is its inverse.  Weighted
residuals then stay below 10^60 and their squares, summed over :data:`DATA_MAX_ROWS` rows,
below 10^126: chi-square, the Jacobian's normal equations and the covariance are finite."""

DATA_MASS_MIN = 1 / DATA_MASS_MAX
"""Smallest grain mass (g) ``mumodel fit`` takes, and the smallest nonzero filled or apparent
mass of its data: the squares of masses near 1e-300 g underflow (the covariance divided by
zero)."""

ENSEMBLE_GRAINS_MAX = 100_000
"""Grains of ``mumodel ensemble``: the per-depth output (every format) is built in memory,
about 1 KiB per depth, so this keeps the whole run well under 1 GiB."""

ENSEMBLE_CONFIGS_MAX = 10**9
"""Configurations of ``mumodel ensemble`` (a bound on the run time; memory does not grow)."""

DATA_MAX_BYTES = 64 * 2**20
"""Largest data file of ``mumodel fit`` (64 MiB), counted in the bytes actually read, so
pipes and devices are capped like files."""

NETWORK_MAX_BYTES = 32 * 2**20
"""Largest file of a packing in the plain format (32 MiB, counted in bytes read, so a pipe
or a device is capped like a file): a ``grains.csv`` of about a million disks (``network
info`` on a lattice of 1.1 million took 39 s and 1.5 GB, measured).  At 130 MiB the rows
alone took 2.7 GB; a file of any size used to be read whole."""

NETWORK_DUMP_MAX_BYTES = 256 * 2**20
"""Largest LAMMPS dump or PeGS2 file (256 MiB, counted in bytes read): such files hold many
snapshots or frames of which one is read, so their cap is larger than a plain file's; the
text and its lines are held at once, about 1 GB at the cap."""

DATA_MAX_ROWS = 10**6
"""Most data rows of ``mumodel fit``: memory (the model's Jacobian holds a few doubles per row
and parameter) and time stay linear and bounded."""


_ALPHA_PROGRAMMES = Interval(1e-6, 90.0, hi_open=True, unit="degrees")
"""Contact angles of the envelope's programmes and of the fit's optimiser: within a millionth of
a degree of 0 the balances are singular in double precision (HiGHS's optimum broke a
cone by 66 % at 3e-278 degrees; the fit divided by zero at 5e-324; 1e-9 degrees still ran)."""
_ALPHA_SAMPLING = Interval(1e-3, 90.0 - 1e-3, unit="degrees")
"""Contact angles the force network ensemble is sampled at: below about 1e-4 degrees the
admissible set is so elongated that PolyRound's rounding does not converge (measured with 2
to 50 grains; 1e-3 degrees rounds); at 89.99999 degrees the draws broke the balances by
3e-9, beyond their tolerance, and 89.9999 sampled (1 to 50 grains, with and without the
moment balance)."""
_ENVELOPE_COEFF = Interval(0.0, ENVELOPE_COEFF_MAX)
_WORKERS = Interval(1, WORKERS_MAX, integer=True)

RANGES: dict[str, dict[str, Interval]] = {
    "solve": {
        "grains": Interval(1, SOLVE_GRAINS_MAX, integer=True),
        "mass": _MASS,
        "alpha": ALPHA,
        "mu": _COEFF,
        "mu-b": Interval(-COEFF_MAX, COEFF_MAX),
        "mu-c": Interval(-1e6, 1e6),
        "sigma": _COEFF,
        "overweight": _OVERWEIGHT,
        "top-mu": _COEFF,
        "top-alpha": ALPHA,
        "mu-max": _COEFF,
    },
    "envelope": {
        "grains": Interval(1, ENVELOPE_GRAINS_MAX, integer=True),
        "mass": _MASS,
        "alpha": _ALPHA_PROGRAMMES,
        "mu-max": _ENVELOPE_COEFF,
        "sigma-max": _ENVELOPE_COEFF,
        "overweight": _OVERWEIGHT,
        "top-mu-max": _ENVELOPE_COEFF,
        "rolling": _ENVELOPE_COEFF,
    },
    "fit": {
        "mass": Interval(DATA_MASS_MIN, DATA_MASS_MAX, unit="g"),
        "alpha": _ALPHA_PROGRAMMES,
        "overweight": Interval(0.0, DATA_MASS_MAX, unit="g"),
        "top-mu": _COEFF,
        "top-alpha": _ALPHA_PROGRAMMES,
        "sigma": _COEFF,
    },
    "data": {
        "filled_mass": Interval(0.0, DATA_MASS_MAX, unit="g"),
        "apparent_mass": Interval(0.0, DATA_MASS_MAX, unit="g"),
        "uncertainty": Interval(1.0 / DATA_MASS_MAX, DATA_MASS_MAX, unit="g"),
    },
    "kj": {"alpha": ALPHA},
    "ensemble": {
        "configs": Interval(1, ENSEMBLE_CONFIGS_MAX, integer=True),
        "grains": Interval(1, ENSEMBLE_GRAINS_MAX, integer=True),
        "alpha": ALPHA,
        "mass": _MASS,
        "bins": Interval(2, 10**6, integer=True),
        "chunk": Interval(1, 10**9, integer=True),
        "quantiles": Interval(0.0, 1.0),
    },
    "check-formula": {"timeout": Interval(1.0, 3600.0)},
}
RANGES["network"] = {
    "mu": _ENVELOPE_COEFF,
    "density": Interval(0.0, FORCE_MAX, lo_open=True, unit="g per unit area"),
    "gap": Interval(0.0, 1.0, unit="mean radii"),
    "rolling": _ENVELOPE_COEFF,
}
RANGES["pack"] = {
    "grains": Interval(1, PACK_GRAINS_MAX, integer=True),
    "width": Interval(2.0, PACK_WIDTH_MAX, unit="mean diameters"),
    "polydispersity": Interval(0.0, 0.5),
    "mu": Interval(0.0, PACK_MU_MAX),
    "load": Interval(PACK_LOAD_MIN, PACK_LOAD_MAX, unit="g"),
    "max-steps": Interval(1, PACK_STEPS_MAX, integer=True),
}
RANGES["sample"] = {
    **RANGES["envelope"],
    "alpha": _ALPHA_SAMPLING,
    "grains": Interval(1, SAMPLE_GRAINS_MAX, integer=True),
    "force-cap": Interval(0.0, FORCE_MAX, lo_open=True, unit="g"),
    "chains": Interval(2, 64, integer=True),
    "samples": Interval(4, SAMPLE_DRAWS_MAX, integer=True),
    "ess": Interval(1, SAMPLE_DRAWS_MAX, integer=True),
    "max-steps": Interval(1, 10**9, integer=True),
    "workers": _WORKERS,
}
RANGES["figures"] = {"workers": _WORKERS}
"""Command (``data``: the columns of ``mumodel fit``'s file) -> option -> its range."""


PARAMETERS = {k: k for k in ("grains", "mass", "mu", "mu_w", "sigma", "b", "c", "force_cap")}
PARAMETERS["overweight"] = "P0"
"""The name of each parameter the checks below report, as the library spells it (the command
line passes its options instead)."""


def check_torque_range(p: Packing, names: Mapping[str, str] = PARAMETERS) -> None:
    """Refuse loads whose torque-consistent forces would exceed :data:`FORCE_MAX`.

    Those forces are linear in the masses and the overweight together (every balance is), so
    the column is solved in units of its largest load and the peak scaled back: no overflow
    on the way.  The message names ``names["mass"]`` and ``names["overweight"]``.  It costs a
    torque solve: the command line calls it only when the solve itself went beyond the range.

    Examples
    --------
    >>> check_torque_range(Packing.homogeneous(grains=50, mu=0.65, sigma=0.25, P0=80.8))
    >>> check_torque_range(  # doctest: +ELLIPSIS
    ...     Packing.homogeneous(grains=3, mu=0.65, sigma=0.25, mass=1e300)
    ... )
    Traceback (most recent call last):
    ...
    mumodel.numeric.errors.ParameterError: mass and P0 must be lowered: ... above 1e+300 g
    """
    load = max(float(np.max(p.m)), float(np.max(p.P0)))  # > 0: every mass is
    res = torque_forces(p.scaled(load))
    # np.max, not max(): a NaN anywhere must fail the check, not be passed over
    peak = float(np.max([np.max(np.abs(v)) for v in (res.P, res.F, res.N, res.W)])) * load
    if not peak <= FORCE_MAX:
        reach = f"reach {peak:.3g} g" if math.isfinite(peak) else "go beyond the floats"
        raise ParameterError(
            f"{names['mass']} and {names['overweight']} must be lowered: the torque-consistent "
            f"forces would {reach}, above {FORCE_MAX:g} g"
        )


def check_envelope_load(
    grains: int, mass: float, p0: float, names: Mapping[str, str] = PARAMETERS
) -> None:
    """Refuse a column whose load ``p0 + grains * mass`` exceeds :data:`ENVELOPE_LOAD_MAX`, or
    whose grains weigh less than :data:`ENVELOPE_LOAD_RATIO_MIN` of the overweight.

    The message names the overweight when it alone is too large, else the grain mass
    (``names["overweight"]``, ``names["mass"]``) with its bound for this column.

    Examples
    --------
    >>> names = {"mass": "--mass", "overweight": "--overweight"}
    >>> check_envelope_load(1000, 1e299, 0.0, names)  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    mumodel.numeric.errors.ParameterError: --mass must be at most 1e+291 g for 1000 grains ...
    """
    if p0 + grains * mass <= ENVELOPE_LOAD_MAX:
        if p0 > 0 and grains * mass < ENVELOPE_LOAD_RATIO_MIN * p0:
            least = limit_text(ENVELOPE_LOAD_RATIO_MIN * p0 / grains, up=True, digits=3)
            raise ParameterError(
                f"{names['mass']} must be at least {least} g for "
                f"{grains} grains with {names['overweight']} {p0:g} (got {shown(mass)}): the "
                f"grains' weight must be at least {ENVELOPE_LOAD_RATIO_MIN:g} of the overweight"
            )
        return
    rule = f"{names['overweight']} + the grains' masses must be at most {ENVELOPE_LOAD_MAX:g} g"
    if p0 > ENVELOPE_LOAD_MAX / 2:
        raise ParameterError(f"{names['overweight']} is {p0:g} g: {rule}")
    bound = limit_text((ENVELOPE_LOAD_MAX - p0) / grains, up=False, digits=3)
    raise ParameterError(
        f"{names['mass']} must be at most {bound} g for {grains} grains with "
        f"{names['overweight']} {p0:g} (got {shown(mass)}): {rule}"
    )


def check_static_problem(problem: Any, cones: Sequence[str]) -> None:
    """Refuse a :class:`~mumodel.numeric.envelope.StaticProblem` outside the envelope's ranges.

    The same intervals as ``mumodel envelope`` (:data:`RANGES`), per grain for the arrays
    (``alpha`` in radians, checked in degrees), with the name of the problem's property in the
    message (``mu_max`` for ``column.mu``, ``P0`` for ``column.P0``, ...).
    """
    table = RANGES["envelope"]
    if not isinstance(problem.column, Packing):
        raise ParameterError(
            f"column must be a Packing (or use StaticProblem.build; got "
            f"{type(problem.column).__name__})"
        )
    configs = {np.shape(getattr(problem.column, f.name))[:1] for f in fields(problem.column)}
    if configs != {(1,)}:
        raise ParameterError("column must hold one configuration (arrays of shape (1, N))")
    if problem.cones not in cones:
        raise ParameterError(f"cones must be one of {', '.join(cones)} (got {problem.cones!r})")
    arrays = {
        "alpha": (table["alpha"], np.degrees),
        "mass": (table["mass"], None),
        "mu_max": (table["mu-max"], None),
        "sigma_max": (table["sigma-max"], None),
    }
    size = None
    for name, (interval, convert) in arrays.items():
        values = np.asarray(getattr(problem, name), dtype=np.float64)
        if values.ndim != 1:
            raise ParameterError(f"{name} must be one-dimensional, one value per grain")
        if size is None:
            size = values.size
            table["grains"].check("grains (the length of alpha)", size)
        elif values.size != size:
            raise ParameterError(f"{name} has {values.size} values; alpha has {size}")
        shown = convert(values) if convert is not None else values
        k = interval.first_outside(shown)
        if k is not None:
            unit = " degrees" if convert is not None else ""
            interval.check(name, float(shown[k]), f"{unit} at grain {k}")
    table["alpha"].check("top_alpha", math.degrees(float(problem.top_alpha)), " degrees")
    table["top-mu-max"].check("top_mu_max", problem.top_mu_max)
    table["overweight"].check("P0", problem.P0)
    check_flag("torque", problem.torque)
    if problem.rolling is not None:
        table["rolling"].check("rolling", problem.rolling)
        if not problem.torque:
            raise ParameterError("rolling needs the moment balance (torque=True)")
    mass = np.asarray(problem.mass, dtype=np.float64)
    check_envelope_load(mass.size, float(np.mean(mass)), float(problem.P0))


class ChainRangeError(ParameterError):
    """The chain itself amplifies beyond the double range within :attr:`grains` grains."""

    def __init__(self, message: str, grains: int) -> None:
        super().__init__(message)
        self.grains = grains


def _log_abs(x: Array, floor: float = 1e-300) -> Array:
    return np.log(np.maximum(np.abs(x), floor))


def check_force_range(p: Packing, names: Mapping[str, str] = PARAMETERS) -> None:
    """Refuse parameters whose largest force would exceed :data:`FORCE_MAX` (module docstring).

    The messages name ``names[key]`` for ``grains``, ``mass``, ``overweight``, ``mu`` and
    ``sigma``: the parameters by default, the options on the command line.  Works on the
    recursion's gains and sources in logarithms, before any solve.  Only the first
    configuration is checked when all share their parameters; otherwise every row.
    """
    source, gain = recursion_coefficients(p)
    bad = ~(np.isfinite(source) & np.isfinite(gain))
    if np.any(bad):
        k, i = (int(v) for v in np.argwhere(bad)[0])
        raise ParameterError(
            f"the vertical balance of grain {i} is singular (theta + sigma vartheta = 0 at "
            f"contact ({i},{i + 1}), configuration {k}): change {names['sigma']} or {names['mu']}"
        )
    # scale of every reported force relative to P: N, theta P, mu P, sigma N, moments
    coeff = max(float(np.max(p.mu)), float(np.max(p.top_mu)), 1.0)
    scale = 4.0 * coeff * (1.0 + float(np.max(p.sigma)))
    budget = math.log(FORCE_MAX / scale)
    with np.errstate(over="ignore", under="ignore"):
        cg = np.cumsum(_log_abs(gain), axis=1)
        ls = _log_abs(source, 1e-320)
        lm = cg + np.logaddexp.accumulate(ls - cg, axis=1)
    chain = float(np.max(cg))
    mass_part = float(np.max(lm))
    p0 = float(np.max(p.P0))
    over_part = math.log(p0) + chain if p0 > 0 else -math.inf
    if np.logaddexp(mass_part, over_part) <= budget:
        return
    half = budget - math.log(2.0)
    if chain > CHAIN_LOG_MAX:
        row = np.max(cg, axis=0)
        n_ok = int(np.argmax(row > CHAIN_LOG_MAX))
        raise ChainRangeError(
            f"{names['grains']} must be <= {max(n_ok, 1)} for these friction and angle values "
            f"(got {p.shape[1]}): the chain multiplies forces by more than e^{CHAIN_LOG_MAX:g}",
            max(n_ok, 1),
        )
    if over_part > half:
        bound = limit_text(math.exp(half - chain), up=False, digits=3)
        raise ParameterError(
            f"{names['overweight']} must lie in [0, {bound}] for these parameters (got "
            f"{p0:g}): every force must stay below {FORCE_MAX:g} g"
        )
    m = float(np.max(p.m))
    bound = limit_text(m * math.exp(half - mass_part), up=False, digits=3)
    raise ParameterError(
        f"{names['mass']} must lie in (0, {bound}] for these parameters (got {shown(m)}): "
        f"every force must stay below {FORCE_MAX:g} g"
    )


KJ_RATIO_MIN = 1e-306
"""Smallest ``mu_w cos(alpha) / max(eta, 1)`` of ``kj``: ``mu_w / eta`` and the kernels'
products ``mu_w cos(alpha)`` stay normal doubles (above 2.2e-308), so k_J keeps its digits.
It binds only near 90 degrees (beyond about 89.999 degrees); elsewhere the bound of the
lengths is larger."""


def check_kj_range(
    mu: Array, mu_w: Array, alpha: float, names: Mapping[str, str] = PARAMETERS
) -> None:
    """Refuse (mu, mu_w) where k_J or a Janssen length leaves the double range; the messages
    name ``names["mu"]`` and ``names["mu_w"]``.

    Needs ``0 <= mu < tan(alpha)`` with ``vartheta = sin(alpha) - mu cos(alpha) > 0`` after
    rounding, and ``mu_w >= max(eta/zeta, 1/(vartheta zeta))/(2 FORCE_MAX)``, so that both
    lengths ``d/(2 mu_w k_J)`` stay below ``FORCE_MAX d``: ``k_J,depth >= zeta/eta`` and
    ``k_J,paper >= vartheta zeta``, because ``atanh(x) >= x``; and ``mu_w >=``
    :data:`KJ_RATIO_MIN` ``max(eta, 1) / cos(alpha)`` (so that ``mu_w / eta`` and ``mu_w
    cos(alpha)`` are normal doubles): near 90 degrees ``zeta`` is so large that the
    first bound falls among the subnormal numbers, where k_J loses its digits (at
    89.99999999999 degrees the bound 4.4e-314 gave an infinite k_J).
    """
    with np.errstate(over="ignore", divide="ignore", invalid="ignore"):  # refused just below
        vt = np.asarray(kern.vartheta(mu, alpha))
        eta = np.asarray(kern.eta(mu, alpha))
    ok = (vt > 0) & np.isfinite(eta) & (eta > 0)
    if not np.all(ok):
        bad = float(mu[~ok][0])
        raise ParameterError(
            f"{names['mu']} = {bad!r} is tan(alpha) = {math.tan(alpha)!r} to rounding: vartheta = "
            "sin(alpha) - mu cos(alpha) must be > 0"
        )
    zeta = float(kern.zeta(alpha))
    lengths = np.maximum(eta / zeta, 1.0 / (vt * zeta)) / (2 * FORCE_MAX)
    digits = KJ_RATIO_MIN * np.maximum(eta, 1.0) / math.cos(alpha)  # mu_w/eta, mu_w cos(a)
    low = np.maximum(lengths, digits)
    for j in range(mu.size):
        small = mu_w < low[j]
        if np.any(small):
            why = (
                f"the Janssen lengths d/(2 mu_w k_J) must stay below {FORCE_MAX:g} d"
                if lengths[j] >= digits[j]
                else f"{names['mu_w']} cos(alpha)/max(eta, 1) must be at least "
                f"{KJ_RATIO_MIN:g}, or k_J loses its digits to subnormal numbers"
            )
            raise ParameterError(
                f"{names['mu_w']} must be >= {limit_text(low[j], up=True, digits=3)} at mu = "
                f"{mu[j]:g} (got {float(mu_w[small][0]):g}): {why}"
            )
