# %% [markdown]
# # Binary mixtures: the small-grain flux (5.6) and the species' speeds (§5)
#
# Inverse grading (5.5) and the linear velocity profile give the small grains' flux (5.6); in the
# solver's variables it is a factor on the bulk's mass flux, and the 3 × 3 Jacobian is block
# triangular, so one local speed bounds both species.

# %%
import sympy as sp

from derivation.closure import depth, eps
from derivation.conservation import GG, Q1, Q2, u_of_q
from derivation.gravity import omega
from derivation.variables import F1s, F2s, M, flux_mass_m

# %% [markdown]
# ## Mixture flux (5.6)
# Inverse grading (5.5) puts the small grains in μ ≤ hΦ̄, the velocity profile is
# u₂ = ū₂(η + 2(1 − η)μ/h), so h·\overline{u₂Φ} = ∫₀^{hΦ̄} u₂ dμ. With q₃ = ghΦ̄:

# %%
eta, Q3, hh, ub, Phi = sp.symbols("eta q3 h_ ubar Phi", positive=True)
transport = sp.integrate(ub * (eta + 2 * (1 - eta) * depth / hh), (depth, 0, hh * Phi))
mixture_flux = sp.sqrt(GG) * transport  # the ν-flux of (5.4)
printed_56 = Q3 * (Q2 - eps * omega * Q1**2) / (GG * Q1) * (eta + Q3 / Q1 * (1 - eta))  # (5.6)
on_state = {ub: u_of_q, hh: Q1 / GG, Phi: Q3 / Q1}
assert sp.simplify(mixture_flux.subs(on_state) - printed_56) == 0, "(5.6)"


# %% [markdown]
# ## The mixture in the solver's variables (§5)
# The solver carries Φ̄ = q₃/q₁ at faces and has the mass flux F₁ = m/g there, so (5.6) is
# F₃ = F₁ Φ̄(1 − (1 − η)(1 − Φ̄)): written so that Φ̄ = 1 or η = 1 gives the factor 1 exactly
# (a layer of small grains, or plug flow, moves with the bulk to the last bit). The big grains
# (μ > hΦ̄) carry the rest, F₁(1 − Φ̄)(1 + (1 − η)Φ̄): their mean speed is the bulk speed times
# 1 + (1 − η)Φ̄ ≥ 1, the small grains' η + (1 − η)Φ̄ ≤ 1. Because F₁, F₂ do not depend on q₃ the
# 3 × 3 Jacobian is block triangular: its third eigenvalue ∂F₃/∂q₃ is the bulk speed times
# η + 2(1 − η)Φ̄, never above the big grains' factor. So a local speed that bounds both species'
# speeds bounds every eigenvalue, and the KT flux with it keeps 0 ≤ q₃ ≤ q₁.

# %%
F1_face = sp.Symbol("F1", real=True)
small_flux_m = flux_mass_m * Phi * (1 - (1 - eta) * (1 - Phi))
on_mixture = {Phi: Q3 / Q1, M: Q2 - eps * omega * Q1**2}
assert sp.simplify(small_flux_m.subs(on_mixture) - printed_56) == 0, "(5.6) in (q₁, m, Φ̄)"
big_transport = sp.integrate(ub * (eta + 2 * (1 - eta) * depth / hh), (depth, hh * Phi, hh))
big_speed_factor = 1 + (1 - eta) * Phi
small_speed_factor = eta + (1 - eta) * Phi
assert sp.simplify(big_transport - ub * hh * (1 - Phi) * big_speed_factor) == 0
assert sp.simplify(transport - ub * hh * Phi * small_speed_factor) == 0
assert sp.simplify(transport + big_transport - ub * hh) == 0, "the species' fluxes add up to the bulk's"
J3 = sp.Matrix([F1s, F2s, printed_56]).jacobian([Q1, Q2, Q3])
assert J3[0, 2] == 0 and J3[1, 2] == 0, "block triangular: the bulk does not feel q₃"
lambda_3 = sp.cancel(J3[2, 2] / (F1s / Q1)).subs(Q3, Phi * Q1)  # over the bulk speed F₁/q₁
assert sp.simplify(lambda_3 - (eta + 2 * (1 - eta) * Phi)) == 0
assert sp.expand(big_speed_factor - lambda_3 - (1 - eta) * (1 - Phi)) == 0  # ≥ 0 on [0, 1]²


# %% [markdown]
# ## What this chapter exports
# (The solver's face kernels of this chapter, ``small_flux`` and ``big_speed_factor``, are exported by
# derivation/kernels.py.)

# %%
EXPORTS = [
    ("mixture_flux", printed_56, (Q1, Q2, Q3, GG, eps, omega, eta), "Small-grain flux of (5.6)."),
]
# The paper's equation and printed form beside each export (reports/derivation.md, derivation.document):
# the printed (5.6) is asserted above to be the depth average of (5.4) under (5.5) and the linear profile.
PAPER = [
    ("mixture_flux", "(5.6), derived from (5.4)–(5.5)", printed_56),
]
