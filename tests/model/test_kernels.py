"""Generated numeric kernels: current, argument order as documented, equal to SymPy.

The comparison is SymPy ``expr.subs(...)`` evaluated at 30 digits against the generated
NumPy function at seeded random points (PyDy style).
"""

from __future__ import annotations

import inspect
import random
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import sympy as sp

from mumodel.numeric import _kernels as kern
from mumodel.symbolic.codegen import kernel_specs, render_module

KERNEL_FILE = Path(__file__).resolve().parents[2] / "numeric" / "_kernels.py"
NAMES = tuple(kern.ARGS)  # the generated module's kernels, in its order
# one worker derives the kernels for all of this module's tests (about 2.5 s of SymPy), and
# none derives them while collecting
pytestmark = pytest.mark.xdist_group("kernels")


@pytest.fixture(scope="module")
def specs() -> dict[str, Any]:
    """The kernels as SymPy derives them, by name, in the order they are written."""
    return {spec.name: spec for spec in kernel_specs()}


def test_generated_module_is_current(specs: dict[str, Any]) -> None:
    """Fails when the derivation changed but ``numeric/_kernels.py`` was not regenerated."""
    assert tuple(specs) == NAMES
    assert KERNEL_FILE.read_text(encoding="utf-8") == render_module()


@pytest.mark.parametrize("name", NAMES)
def test_argument_order_is_the_documented_tuple(name: str, specs: dict[str, Any]) -> None:
    spec = specs[name]
    fn = getattr(kern, spec.name)
    assert tuple(inspect.signature(fn).parameters) == tuple(a.name for a in spec.args)
    assert kern.ARGS[spec.name] == tuple(a.name for a in spec.args)


def _point(spec, rng: random.Random) -> dict[str, float]:  # type: ignore[no-untyped-def]
    """An admissible point: 0 < mu < tan(alpha), 0 < mu_w, sigma < eta."""
    alpha = rng.uniform(0.5, 1.2)
    values = {
        "alpha": alpha,
        "alpha_prev": rng.uniform(0.5, 1.2),
        "mu": rng.uniform(0.0, 0.9) * np.tan(alpha),
        "mu_prev": rng.uniform(0.0, 0.4),
        "mu_w": rng.uniform(0.01, 0.4),
        "sigma": rng.uniform(0.0, 0.4),
        "eta": rng.uniform(1.0, 5.0),
        "eta_prev": rng.uniform(1.0, 5.0),
        "m": rng.uniform(1.0, 20.0),
        "g": rng.uniform(0.5, 10.0),
        "d": rng.uniform(0.5, 3.0),
        "P": rng.uniform(0.0, 100.0),
        "P_prev": rng.uniform(0.0, 100.0),
        "N": rng.uniform(0.0, 100.0),
        "b": rng.uniform(-0.3, 0.3),
        "c": rng.uniform(0.0, 2.0),
        "i": float(rng.randrange(0, 60)),
        "vartheta": rng.uniform(0.01, 1.0),
        "vartheta_prev": rng.uniform(0.01, 1.0),
        "theta": rng.uniform(0.5, 1.5),
        "theta_prev": rng.uniform(0.5, 1.5),
    }
    return {a.name: values[a.name] for a in spec.args}


@pytest.mark.parametrize("name", NAMES)
def test_kernel_equals_sympy_at_random_points(name: str, specs: dict[str, Any]) -> None:
    spec = specs[name]
    rng = random.Random(20261214)
    fn = getattr(kern, spec.name)
    for _ in range(8):
        point = _point(spec, rng)
        exact = sp.N(spec.expr.subs({a: point[a.name] for a in spec.args}), 30)
        got = fn(*[point[a.name] for a in spec.args])
        assert float(got) == pytest.approx(float(exact), rel=1e-12, abs=1e-300)


def test_kernels_broadcast_over_arrays() -> None:
    mu = np.linspace(0.1, 0.6, 7)[:, None]
    alpha = np.linspace(0.8, 1.2, 5)[None, :]
    assert kern.eta(mu, alpha).shape == (7, 5)


@pytest.mark.parametrize("mu_w", [1e-17, 1e-12, 1e-6, 0.25, 4.0])
def test_kj_kernels_accurate_for_small_wall_friction(mu_w: float) -> None:
    """Against eq. (kj) and the depth-based k_J in their printed log form at 50 digits
    (the kernels use 2 atanh(mu_w/eta), which keeps every digit as mu_w -> 0)."""
    import mpmath

    with mpmath.workdps(50):
        a = mpmath.pi / 4
        mu = mpmath.mpf("0.65")
        w = mpmath.mpf(mu_w)
        eta = (1 + mu * mpmath.tan(a)) / (mpmath.tan(a) - mu)
        vt = mpmath.sin(a) - mu * mpmath.cos(a)
        zeta = (1 + mpmath.sin(a)) / mpmath.cos(a)
        x = eta / w
        kj_paper = vt * zeta / 2 * (x + 1) * mpmath.log((x + 1) / (x - 1))
        kj_depth = zeta * mpmath.log((eta + w) / (eta - w)) / (2 * w)
    a_f = np.pi / 4
    assert float(kern.kJ_paper(0.65, mu_w, a_f)) == pytest.approx(float(kj_paper), rel=1e-12)
    assert float(kern.kJ_depth(0.65, mu_w, a_f)) == pytest.approx(float(kj_depth), rel=1e-12)
