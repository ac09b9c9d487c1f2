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

from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from mumodel.numeric.errors import InadmissibleError, MuModelError
    from mumodel.numeric.janssen import kj_curve
    from mumodel.numeric.packing import Packing
    from mumodel.numeric.result import ForceProfile
    from mumodel.numeric.solvers import solve


def __getattr__(name: str) -> Any:
    """The package's names, imported on first use: ``import mumodel.numeric`` (which every
    submodule import, the command line's included, runs first) stays light, so a stop while
    the command starts is handled by :mod:`mumodel.numeric.launch`."""
    if name in ("InadmissibleError", "MuModelError"):
        from mumodel.numeric import errors

        return getattr(errors, name)
    if name == "kj_curve":
        from mumodel.numeric import janssen

        return janssen.kj_curve
    if name == "Packing":
        from mumodel.numeric import packing

        return packing.Packing
    if name == "ForceProfile":
        from mumodel.numeric import result

        return result.ForceProfile
    if name == "solve":
        from mumodel.numeric import solvers

        return solvers.solve
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__() -> list[str]:
    """The lazy names too, for ``dir()`` and a notebook's tab completion."""
    return sorted({*globals(), *__all__})
