"""The paper's parameters, each with the place in the paper it comes from."""

from __future__ import annotations

from dataclasses import dataclass

__all__ = [
    "ENVELOPE",
    "FIG2",
    "FIG4",
    "FIG6",
    "EnvelopeParameters",
    "Fig2Parameters",
    "Fig4Parameters",
    "Fig6Parameters",
]


@dataclass(frozen=True)
class Fig4Parameters:
    """Sec. 2.2 and the caption of Fig. 4."""

    grains: int = 50  # "Vessel contains 50 grains"
    mass: float = 10.0  # "each one of mass 10 g"
    alpha_deg: float = 45.0  # "alpha_{i,i+1} = pi/4"
    sigma: float = 0.25  # "sigma_i = 0.25"
    mu0: float = 0.65  # "mu_{i,i+1} = 0.65"
    overweight: float = 80.8  # "P_0 = 80.8 g"
    b: float = -0.1  # "mu_{i,i+1} = 0.65 - 0.1 e^{-0.5 i}"
    c: float = 0.5


@dataclass(frozen=True)
class Fig2Parameters:
    """Sec. 2 text and the caption of Fig. 2."""

    grains: int = 50
    configs: int = 100  # "averaging was performed over the 100 configurations"
    mass: float = 10.0
    alpha_deg: float = 45.0
    mu_range: tuple[float, float] = (0.63, 0.73)
    sigma_range: tuple[float, float] = (0.25, 0.27)
    seed: int = 2007  # our choice: the paper gives no seed


@dataclass(frozen=True)
class Fig6Parameters:
    """Caption of Fig. 6 (b from -0.2 to 0 through 0.02; saturated pressure 80.32 g)."""

    b_start: float = -0.2
    b_stop: float = 0.0
    b_step: float = 0.02
    stated_saturation: float = 80.32  # caption of Fig. 6
    stated_overweight_fig7: float = 80.83  # caption of Fig. 7


@dataclass(frozen=True)
class EnvelopeParameters:
    """Bounds of the full static problem (``mumodel envelope`` and its figure).

    The paper states only that each mu lies in [0, mu_f] (Sec. 1, after its eq. 2); it gives no
    mu_f.  The defaults take the largest values of Fig. 4's printed profile: mu_max = 0.65
    (the bulk mu, which the profile 0.65 - 0.1 e^{-0.5 i} never exceeds) and sigma_max = 0.25.
    """

    mu_max: float = 0.65
    sigma_max: float = 0.25
    rolling: tuple[float, float] = (0.01, 0.05)  # our choice: well below and near the paper's R*
    tolerance: float = 1e-9  # relative balance residual accepted of every optimum


FIG4 = Fig4Parameters()
ENVELOPE = EnvelopeParameters()
FIG2 = Fig2Parameters()
FIG6 = Fig6Parameters()
