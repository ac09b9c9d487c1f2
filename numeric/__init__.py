"""Numeric side of mumodel: validated packings, four solvers, ensembles, k_J and figures.

The numeric code depends on the symbolic derivation only through the generated kernels in
:mod:`mumodel.numeric._kernels`; importing it does not import SymPy.

>>> from mumodel.numeric import Packing, solve
>>> res = solve(Packing.homogeneous(grains=50, mu=0.65, sigma=0.25))
>>> round(float(res.P[0, -1]), 2)
80.41
"""

from __future__ import annotations

__all__ = [
    "ForceProfile",
    "InadmissibleError",
    "MuModelError",
    "Packing",
    "kj_curve",
    "solve",
]

from mumodel.numeric.errors import InadmissibleError, MuModelError
from mumodel.numeric.janssen import kj_curve
from mumodel.numeric.packing import Packing
from mumodel.numeric.result import ForceProfile
from mumodel.numeric.solvers import solve
