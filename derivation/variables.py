# %% [markdown]
# # The solver's variables: q₁ and the relative momentum m = q₂ − εωq₁² (§4)
#
# The solver advances (q₁, m) instead of (q₁, q₂): the fluxes and sources of (4.2)–(4.3) in m, the
# chain rule for dm/dt, and the velocity desingularised where q₁ → 0.

# %%
import sympy as sp

from derivation.closure import eps, k, t_
from derivation.conservation import (BB, F1s, F2s, GG, Hh, PSI, Q1, Q2, Sc, Uu, curvature_printed, flux_mass_printed,
                                     flux_momentum_printed, q1f, q2_printed, q2f)
from derivation.gravity import omega

# %% [markdown]
# ## The solver's variables: q₁ and the relative momentum m = q₂ − εωq₁²
# q₂ is not conserved (the system has sources), so nothing is lost by advancing m = g^{3/2} h ū₂
# instead: its semi-discrete equation is dm/dt = dq₂/dt − 2εωq₁ dq₁/dt, and rest is m = 0 exactly,
# with no cancellation of q₂ against εωq₁². In m and ū₂ = m/(√g q₁) the flux and curvature source
# have no 1/q₁ left; q₂ − εωq₁² never has to be formed.

# %%
M, U, Q1dot, Q2dot, TOL = sp.symbols("m u L1 L2 q1_tol", real=True)
SQRT = sp.Symbol("sqrt_g", positive=True)
q2_of_m = M + eps * omega * Q1**2
u_of_m = M / (SQRT * Q1)
flux_mass_m = M / GG
flux_transport_m = U * q2_of_m / SQRT  # (q₂² /q₁ − εωq₂q₁)/g with ū₂ = m/(√g q₁), √g² = g
flux_pressure_m = -eps * k * PSI * Q1**2 / (2 * GG)
curvature_m = BB * U * (M + 2 * eps * omega * Q1**2) / SQRT**3
on_sqrt = {GG: SQRT**2}
assert sp.simplify((F1s - flux_mass_m).subs(Q2, q2_of_m)) == 0
assert sp.simplify((F2s - flux_transport_m - flux_pressure_m).subs(Q2, q2_of_m).subs(U, u_of_m).subs(on_sqrt)) == 0
assert sp.simplify((Sc - curvature_m).subs(Q2, q2_of_m).subs(U, u_of_m).subs(on_sqrt)) == 0
momentum_tendency = Q2dot - 2 * eps * omega * Q1 * Q1dot  # d(q₂ − εωq₁²)/dt
assert sp.simplify(sp.diff(q2f - eps * omega * q1f**2, t_)
                   - momentum_tendency.subs({Q2dot: q2f.diff(t_), Q1dot: q1f.diff(t_), Q1: q1f})) == 0

# %% [markdown]
# Where q₁ → 0 the velocity m/(√g q₁) is desingularised as in Kurganov & Petrova (2007, (2.17)):
# ū₂ = √2 q₁ m / (√g √(q₁⁴ + max(q₁⁴, q₁,tol⁴))), equal to m/(√g q₁) once q₁ ≥ q₁,tol.

# %%
velocity_desingularised = sp.sqrt(2) * Q1 * M / (SQRT * sp.sqrt(Q1**4 + sp.Max(Q1**4, TOL**4)))
assert sp.simplify(velocity_desingularised.subs(TOL, 0).subs(sp.Max(Q1**4, 0), Q1**4) - u_of_m) == 0


# %% [markdown]
# ## What this chapter exports
# (The pressure part of the flux and m from ū₂ are evaluated in the solver's inner loop: derivation/kernels.py
# exports them.)

# %%
EXPORTS = [
    ("flux_mass_m", flux_mass_m, (M, GG), "Mass flux of (4.2) in the relative momentum, m/g."),
    ("flux_transport_m", flux_transport_m, (U, M, Q1, SQRT, eps, omega),
     "Transport part of the momentum flux of (4.3), ū₂(m + εωq₁²)/√g."),
    ("source_curvature_m", curvature_m, (U, M, Q1, SQRT, BB, eps, omega),
     "Curvature source of (4.3) in m: βū₂(m + 2εωq₁²)/g^{3/2}."),
    ("q2_from_momentum", q2_of_m, (M, Q1, eps, omega), "q₂ = m + εωq₁², (4.1b)."),
    ("velocity_from_momentum", velocity_desingularised, (Q1, M, SQRT, TOL),
     "ū₂ = m/(√g q₁), desingularised for q₁ < q₁,tol (Kurganov & Petrova 2007)."),
]

# The paper's printed forms are in (q₁, q₂): with q₂ = m + εωq₁² and ū₂ = m/(√g q₁) they are the
# exports (derivation.conservation asserts the printed forms equal its own).
_on_m = {Q2: q2_of_m}
_on_u = {U: u_of_m, GG: SQRT**2}
assert sp.simplify(flux_mass_m - flux_mass_printed.subs(_on_m)) == 0, "(4.2) in m"
transport_printed = flux_momentum_printed.subs(k, 0)  # (4.3): the flux but its pressure part
assert sp.simplify((flux_transport_m - transport_printed.subs(_on_m)).subs(_on_u)) == 0, "(4.3) in m"
assert sp.simplify((curvature_m - curvature_printed.subs(_on_m)).subs(_on_u)) == 0, "(4.3) in m"
_on_state_m = {Hh: Q1 / SQRT**2, Uu: u_of_m, GG: SQRT**2}
assert sp.simplify(q2_printed.rhs.subs(_on_state_m) - q2_of_m) == 0, "(4.1b): q₂ = m + εωq₁²"

# The paper's equation and printed form beside each export (reports/derivation.md, derivation.document).
PAPER = [
    ("flux_mass_m", "(4.2), with q₂ = m + εωq₁²", flux_mass_printed),
    ("flux_transport_m", "(4.3), with q₂ = m + εωq₁²", transport_printed),
    ("source_curvature_m", "(4.3), with q₂ = m + εωq₁²", curvature_printed),
    ("q2_from_momentum", "(4.1b), with ū₂ = m/(√g q₁)", q2_printed),
    ("velocity_from_momentum", "— (the solver's desingularisation, Kurganov & Petrova 2007; the paper has none)",
     None),
]
