"""A manufactured solution of (4.2)–(4.3) with every term on: the residual is derived here by
SymPy from the derivation's own flux and source (derivation/balance.py), not typed in."""

import math

import numpy as np
import sympy as sp

from derivation import balance as Bl
from derivation.geometry import alpha, beta, metric_g, mu_e, nu, sqrt_g
from derivation.gravity import A1, A2, b1_printed, omega, omega_th_sq
from regolith_ref import Body

t = sp.Symbol("t", real=True)
H_EXACT = 1 + sp.Rational(3, 10) * sp.sin(nu - t / 2)  # H = √g h > 0
U_EXACT = sp.Rational(1, 10) + sp.Rational(1, 20) * sp.cos(nu + t / 3)  # one sign: smooth friction


def residual_source(scene):
    """(s₁, s₂)(ν, t) that make (H_EXACT, U_EXACT) solve the scene's (4.2)–(4.3)."""
    body = Body(scene.mu_e)
    phi, delta = math.radians(scene.phi_deg), math.radians(scene.delta_deg)
    from regolith_ref._generated import statics

    k_act = float(statics.earth_pressure_active(phi, delta))
    k_pass = float(statics.earth_pressure_passive(phi, delta))
    h = H_EXACT / sqrt_g
    q1 = metric_g * h
    m = metric_g * sqrt_g * h * U_EXACT
    q2 = m + Bl.eps * omega * q1**2
    psi = alpha * U_EXACT**2 / metric_g + sqrt_g * (b1_printed + 2 * omega * U_EXACT)
    k = sp.Piecewise((k_act, sp.diff(U_EXACT, nu) >= 0), (k_pass, True))
    F1, F2, Sf, Sc, Sp = Bl.flux_and_source(q1, q2, metric_g, beta, psi, 1)
    S_gravity = (sp.sin(nu) * sp.cos(nu) * (omega_th_sq - omega**2) / sqrt_g) * sqrt_g * q1
    r1 = sp.diff(q1, t) + sp.diff(F1, nu)
    r2 = sp.diff(q2, t) + sp.diff(F2, nu) - (Sf + Sc + Sp + S_gravity)
    values = {mu_e: scene.mu_e, omega: scene.omega, Bl.eps: scene.epsilon, Bl.tan_delta: math.tan(delta),
              Bl.k: k, A1: body.A1, A2: body.A2, omega_th_sq: body.omega_th_sq}
    f1 = sp.lambdify((nu, t), r1.subs(values), "numpy")
    f2 = sp.lambdify((nu, t), r2.subs(values), "numpy")
    return lambda x, time: (f1(x, time) + 0 * x, f2(x, time) + 0 * x)


def exact(scene, x, time):
    """(h, ū₂) of the manufactured solution at cell centres — point values; the O(Δν²) gap to
    cell averages does not change the observed order."""
    h = sp.lambdify((nu, t), (H_EXACT / sqrt_g).subs(mu_e, scene.mu_e), "numpy")
    u = sp.lambdify((nu, t), U_EXACT, "numpy")
    return h(x, time) + 0 * x, u(x, time) + 0 * x
