"""Fitting the mu-model to measured apparent-mass curves (``mumodel fit``).

* :mod:`~mumodel.numeric.fit.data`: the CSV format and its validation;
* :mod:`~mumodel.numeric.fit.model`: the homogeneous and profile models, their admissible
  box and the interpolation between contacts;
* :mod:`~mumodel.numeric.fit.sensitivity`: the forward-mode sensitivity recursion (the
  Jacobian, from the generated derivative kernels);
* :mod:`~mumodel.numeric.fit.statistics`: covariance, standard errors, identifiability;
* :mod:`~mumodel.numeric.fit.janssen`: the classical two-parameter Janssen fit;
* :mod:`~mumodel.numeric.fit.estimate`: the fit itself.
"""

from __future__ import annotations

from mumodel.numeric.fit.data import MeasuredCurve, read_curve
from mumodel.numeric.fit.estimate import FitResult, fit_curve
from mumodel.numeric.fit.model import MODELS, FitSetup, make_model

__all__ = [
    "MODELS",
    "FitResult",
    "FitSetup",
    "MeasuredCurve",
    "fit_curve",
    "make_model",
    "read_curve",
]
