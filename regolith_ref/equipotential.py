"""The equal-area equipotential deposit (4.4): the rest state of a frictionless fluid layer; and
for general φ the static deposit of (2.39) with the earth-pressure factor k (k = 1 is (4.4)).

The closed form of (4.4) (derivation/balance.py) is h(ν) = C/√(α(A(ν) − ω²)) + (ω_th² − ω²)/(εα(A₂ − A₁));
with factor k it is h = W_k(ν)(C + ∫₀^ν F_k), the integral by 8-point Gauss–Legendre on each cell
(F_k is analytic). The layer is dry where h < 0, and C is fixed so the deposit holds the scene's
initial mass Σ g h Δν.
"""

from dataclasses import dataclass
import math

import numpy as np
from scipy.optimize import brentq

from regolith_ref._generated import balance, geometry
from regolith_ref.body import Body
from regolith_ref.initial import vertical_extent


@dataclass(frozen=True)
class Equipotential:
    nu: np.ndarray
    h: np.ndarray
    H: np.ndarray
    C: float
    mass: float


def equipotential(scene, mass=None, k=None):
    """The equipotential deposit of ``scene``'s body, ω and ε holding ``mass`` (default: the
    scene's initial mass) on the scene's grid: of (4.4), or with ``k`` the static deposit with
    earth-pressure factor k (a layer at rest has k = k_act, ``Body``/statics.earth_pressure_active)."""
    body = Body(scene.mu_e)
    if abs(scene.omega) >= body.omega_sh:
        raise ValueError(f"rotation.omega must satisfy |omega| < omega_sh = {body.omega_sh:.6g}: "
                         "above it no equipotential keeps the layer on the body")
    dnu = 2 * math.pi / scene.cells
    nu = (np.arange(scene.cells) + 0.5) * dnu
    g, sqrt_g = geometry.metric_g(nu, scene.mu_e), geometry.sqrt_g(nu, scene.mu_e)
    if mass is None:
        mass = float(np.sum(balance.mass_from_vertical_extent(vertical_extent(scene, nu), sqrt_g)) * dnu)

    if k is None:
        def depth(C):
            h = balance.equipotential_depth(nu, scene.mu_e, scene.omega, scene.epsilon, C, body.A1, body.A2,
                                            body.A2_minus_A1, body.omega_th_sq)
            return np.maximum(h, 0.0)
    else:
        if not k > 0.0:
            raise ValueError(f"k must be > 0 (got {k!r})")
        W = balance.static_homogeneous(nu, scene.mu_e, scene.omega, k, body.A1, body.A2)
        integral = _integral_from_zero(lambda x: balance.static_forcing(x, scene.mu_e, scene.omega, scene.epsilon, k,
                                                                        body.A1, body.A2, body.omega_th_sq), nu)

        def depth(C):
            return np.maximum(balance.static_depth_parts(C, W, integral), 0.0)

    def excess(C):
        return float(np.sum(balance.mass_from_depth(depth(C), g)) * dnu) - mass

    lo, hi = -1.0, 1.0
    while excess(lo) > 0:
        lo *= 2.0
    while excess(hi) < 0:
        hi *= 2.0
    C = brentq(excess, lo, hi, xtol=1e-15, rtol=4 * np.finfo(float).eps, maxiter=200)
    h = depth(C)
    return Equipotential(nu=nu, h=h, H=balance.vertical_extent(balance.mass_from_depth(h, g), sqrt_g), C=C, mass=mass)


def _integral_from_zero(f, nu):
    """∫₀^{ν_j} f at each ν_j (increasing): 8-point Gauss–Legendre on each [ν_{j−1}, ν_j], summed."""
    x, w = np.polynomial.legendre.leggauss(8)
    lo = np.concatenate(([0.0], nu[:-1]))
    half = 0.5 * (nu - lo)
    points = (lo + half)[:, None] + half[:, None] * x[None, :]
    return np.cumsum(half * (f(points) @ w))
