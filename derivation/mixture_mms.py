# %% [markdown]
# # A manufactured solution with a binary mixture (§5)
#
# Smooth periodic exact fields H = √g h > 0, ū₂ > 0 (one sign, so friction is smooth) and a
# small-grain fraction Φ̄ strictly inside (0, 1); SymPy computes the residuals (s₁, s₂, s₃)
# they leave in (4.2), (4.3) and (5.6), built from the derivation's own flux and source
# (``conservation.flux_and_source``) and the printed mixture flux (``mixture.printed_56``), never
# typed in. Every bulk term is on; the solver's physics switches are covered by the bulk
# manufactured solutions (derivation/mms.py), and q₃ does not feed back into the bulk.
# Like the bulk ones, the model takes one earth-pressure coefficient k (φ = δ: k_act = k_pass).

# %%
import sympy as sp

from derivation.closure import eps, k, t_, tan_delta
from derivation.conservation import GG, Q1, Q2, flux_and_source
from derivation.geometry import alpha, beta, metric_g, mu_e, nu, sqrt_g
from derivation.gravity import A1, A2, b1_solver, b2_solver, omega, omega_th_sq
from derivation.mixture import Q3, eta, printed_56

t = t_

# %% [markdown]
# ## The exact fields
# 0.7 ≤ H ≤ 1.3, 0.05 ≤ ū₂ ≤ 0.15 and 0.3 ≤ Φ̄ ≤ 0.7, each with its own phase speed, so none of
# them simply advects with another and the segregation flux (η < 1) is exercised.

# %%
H_exact = 1 + sp.Rational(3, 10) * sp.sin(nu - t / 2)
u_exact = sp.Rational(1, 10) + sp.Rational(1, 20) * sp.cos(nu + t / 3)
phi_exact = sp.Rational(1, 2) + sp.Rational(1, 5) * sp.sin(2 * nu + t / 4)
h_exact = H_exact / sqrt_g  # (2.20)
assert sp.minimum(phi_exact.subs(t, 0), nu, sp.Interval(0, 2 * sp.pi)) == sp.Rational(3, 10)
assert sp.maximum(phi_exact.subs(t, 0), nu, sp.Interval(0, 2 * sp.pi)) == sp.Rational(7, 10)

# %% [markdown]
# ## Residuals
# The state in the paper's variables, q₁ = gh, q₂ = gh(εgωh + √g ū₂) (4.1), q₃ = ghΦ̄ (5.4);
# ψ from (2.33b) with σ = sgn ū₂ = +1.

# %%
q1 = metric_g * h_exact
q2 = sqrt_g * q1 * u_exact + eps * omega * q1**2
q3 = q1 * phi_exact
psi = alpha * u_exact**2 / metric_g + sqrt_g * (b1_solver + 2 * omega * u_exact)
F1, F2, S_friction, S_curvature, S_pressure = flux_and_source(q1, q2, metric_g, beta, psi, 1)
F3 = printed_56.subs({Q1: q1, Q2: q2, Q3: q3, GG: metric_g}, simultaneous=True)
S2 = S_friction + S_curvature + S_pressure + sqrt_g * b2_solver * q1
s1 = sp.diff(q1, t) + sp.diff(F1, nu)  # (4.2)
s2 = sp.diff(q2, t) + sp.diff(F2, nu) - S2  # (4.3)
s3 = sp.diff(q3, t) + sp.diff(F3, nu)  # (5.6)

# %% [markdown]
# With η = 1 (plug flow) the small grains move with the bulk: F₃ = Φ̄F₁, and where Φ̄ is
# uniform the q₃ residual is Φ̄ times the mass residual.

# %%
assert sp.simplify((F3 - phi_exact * F1).subs(eta, 1)) == 0
c = sp.Symbol("c", positive=True)
F3_uniform = printed_56.subs({Q1: q1, Q2: q2, Q3: c * q1, GG: metric_g, eta: 1}, simultaneous=True)
assert sp.simplify(sp.diff(c * q1, t) + sp.diff(F3_uniform, nu) - c * s1) == 0

# %% [markdown]
# ## What the tests and reports evaluate (``verification/_generated/mixture_mms.py``)

# %%
SOURCE_ARGS = (nu, t, mu_e, omega, eps, tan_delta, k, A1, A2, omega_th_sq, eta)
assert {s1, s2, s3}.__len__() == 3 and all(set(map(str, e.free_symbols)) <= set(map(str, SOURCE_ARGS)) for e in (s1, s2, s3))
EXPORTS = [
    ("exact_depth", h_exact, (nu, t, mu_e), "Manufactured depth h = H/√g, H = 1 + 0.3 sin(ν − t/2), (2.20)."),
    ("exact_velocity", u_exact, (nu, t), "Manufactured ū₂ = 0.1 + 0.05 cos(ν + t/3) > 0."),
    ("exact_small_fraction", phi_exact, (nu, t), "Manufactured Φ̄ = 0.5 + 0.2 sin(2ν + t/4) in [0.3, 0.7]."),
    ("source", (s1, s2, s3), SOURCE_ARGS,
     "(s₁, s₂, s₃) added to (4.2), (4.3) and (5.6), every term on; needs φ = δ (one k)."),
]
# The paper's equation beside each export (reports/derivation.md, derivation.document): the fields
# are manufactured, not the paper's; the sources are what they leave in its (4.2), (4.3), (5.6).
_manufactured = "— (a manufactured field, not in the paper)"
PAPER = [
    ("exact_depth", "(2.20), h = H/√g of the manufactured H", None),
    ("exact_velocity", _manufactured, None),
    ("exact_small_fraction", _manufactured, None),
    ("source", "(4.2), (4.3), (5.6), their residual at the manufactured fields", None),
]
