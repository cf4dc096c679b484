"""The equal-area equipotential deposit (4.4): the rest state of a frictionless fluid layer; and
for general φ the static deposit of (2.39) with the earth-pressure factor k (k = 1 is (4.4)).

The closed form of (4.4) (derivation/balance.py) is h(ν) = C/√(α(A(ν) − ω²)) + (ω_th² − ω²)/(εα(A₂ − A₁)),
evaluated as h₀R(ν) + Q(ν) with the depth h₀ at ν = 0 in place of C (the same deposit without
the cancellation of C W + P near a circle);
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
        return _equipotential_from_axis(scene, body, nu, g, sqrt_g, dnu, mass)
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


def _equipotential_from_axis(scene, body, nu, g, sqrt_g, dnu, mass):
    """(4.4) as h = h₀R + Q with h₀ the depth at ν = 0 (derivation/balance.py): no cancellation for
    any μ_E (C W + P loses every digit near a circle, where h ~ e^{−μ_E} ≪ P ~ 1/ε). The mass is
    piecewise linear and increasing in h₀, so a bracket follows from the parts."""
    R, Q = balance.equipotential_axis_parts(nu, scene.mu_e, scene.omega, scene.epsilon, body.A1, body.A2_minus_A1,
                                            body.omega_th_sq)

    def depth(h0):
        return np.maximum(balance.equipotential_depth_parts(h0, R, Q), 0.0)

    def excess(h0):
        return float(np.sum(balance.mass_from_depth(depth(h0), g)) * dnu) - mass

    lo = float(np.min(-Q / R))  # dry everywhere at or below it
    # max(h, 0) ≥ h, so the mass at h₀ is at least Σ g (h₀R + Q)Δν: it reaches the target by hi
    hi = max(lo, (mass / dnu - float(np.sum(balance.mass_from_depth(Q, g)))) / float(np.sum(
        balance.mass_from_depth(R, g))))
    hi += 1e-12 * abs(hi) + 1e-300
    h0 = brentq(excess, lo, hi, xtol=1e-300, rtol=4 * np.finfo(float).eps, maxiter=200)
    h = depth(h0)
    W0 = balance.equipotential_homogeneous(0.0, scene.mu_e, scene.omega, body.A1, body.A2)
    P = balance.equipotential_particular(scene.mu_e, scene.omega, scene.epsilon, body.A2_minus_A1, body.omega_th_sq)
    C = float(balance.equipotential_constant(h0, W0, P))
    return Equipotential(nu=nu, h=h, H=balance.vertical_extent(balance.mass_from_depth(h, g), sqrt_g), C=C, mass=mass)


def _integral_from_zero(f, nu):
    """∫₀^{ν_j} f at each ν_j (increasing): 8-point Gauss–Legendre on each [ν_{j−1}, ν_j], summed."""
    x, w = np.polynomial.legendre.leggauss(8)
    lo = np.concatenate(([0.0], nu[:-1]))
    half = 0.5 * (nu - lo)
    points = (lo + half)[:, None] + half[:, None] * x[None, :]
    return np.cumsum(half * (f(points) @ w))
