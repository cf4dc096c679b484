# %% [markdown]
# # The depth-averaged tangential balance (2.39) (§2.5)
#
# From the printed tangential balance (2.34) and the closures (2.33), (2.37), (2.38) we derive
# (2.39), the balance every later chapter starts from, beside the mass balance (2.30).

# %%
import sympy as sp

from derivation.geometry import nu
from derivation.gravity import omega

t_, depth = sp.symbols("t depth", real=True)
eps, k, tan_delta, sigma = sp.symbols("epsilon k tan_delta sigma", real=True)  # σ = sgn(ū₂)
G = sp.Function("G")(nu)  # any metric g(ν); β = ½ dg/dν
B = G.diff(nu) / 2
hf = sp.Function("h")(nu, t_)
uf = sp.Function("u")(nu, t_)
psif = sp.Function("psi")(nu, t_)
b2f = sp.Function("b2")(nu)

# %% [markdown]
# ## Closures in the tangential balance
# P₁₁(μ) = −ψ(h − μ) (2.33a) gives P₁₁(0) = −ψh and P̄₁₁ = −ψh/2; P̄₂₂ = kP̄₁₁ (2.38);
# ū₁ is the depth average of u₁ = −(1/√g) ∂(√g ū₂)/∂ν μ (2.36), i.e. (2.37).

# %%
P11_base = (-psif * (hf - depth)).subs(depth, 0)
P11_bar = sp.integrate(-psif * (hf - depth), (depth, 0, hf)) / hf
assert sp.simplify(P11_bar + psif * hf / 2) == 0
P22_bar = k * P11_bar
u1_bar = sp.integrate(-(sp.sqrt(G) * uf).diff(nu) / sp.sqrt(G) * depth, (depth, 0, hf)) / hf
assert sp.simplify(u1_bar + (sp.sqrt(G) * uf).diff(nu) / sp.sqrt(G) * hf / 2) == 0  # (2.37)

# (2.34) as printed, LHS − RHS.
R234 = (sp.sqrt(G) * (uf * hf).diff(t_) + (G * uf**2 * hf).diff(nu) / G - B / G * uf**2 * hf
        - (-sigma * P11_base * tan_delta + sp.sqrt(G) * b2f * hf
           - eps * ((G * P22_bar * hf).diff(nu) / G - B / G * (P22_bar + P11_bar) * hf
                    + 2 * sp.sqrt(G) * omega * u1_bar * hf)))
# (2.39) as printed, LHS − RHS.
R239 = ((sp.sqrt(G) * uf * hf).diff(t_)
        + (G * (uf**2 * hf - eps * k * psif * hf**2 / 2)).diff(nu) / G
        - eps * omega * hf**2 * (sp.sqrt(G) * uf).diff(nu)
        - (B / G * uf**2 * hf + sigma * psif * hf * tan_delta + sp.sqrt(G) * b2f * hf
           - eps * B / G * (k + 1) * psif * hf**2 / 2))
assert sp.expand(R234 - R239) == 0, "(2.34) with (2.33), (2.37), (2.38) is (2.39)"

# Mass (2.30), LHS.
R230 = (G * hf).diff(t_) + (sp.sqrt(G) * hf * uf).diff(nu)


# %% [markdown]
# ## The basal pressure (2.33b)
# The normal balance closes the pressure at the base: ψ = αū₂²/g + √g(b₁ + 2ωū₂), at a cell's
# geometry (g, α, b₁) and velocity ū₂.

# %%
GG, ALPHA, B1, Uu = sp.symbols("g alpha b1 u", real=True)
psi_primitive = ALPHA * Uu**2 / GG + sp.sqrt(GG) * (B1 + 2 * omega * Uu)  # (2.33b)
# (2.31) integrated from the free surface (P₁₁(h) = 0, (2.27b) at leading order), g, α, b₁ held
# fixed across the thin layer as §2.5 does: P₁₁(μ) = −ψ(h − μ), (2.33a), with this ψ.
_level = sp.Symbol("level", real=True)
rhs_231 = ALPHA * Uu**2 / GG + sp.sqrt(GG) * (B1 + 2 * omega * Uu)  # (2.31), right side, at ū₂
P11_normal = -sp.integrate(rhs_231, (_level, depth, hf))
assert sp.expand(P11_normal + psi_primitive * (hf - depth)) == 0, "(2.31) gives (2.33a) with ψ of (2.33b)"

# %% [markdown]
# ## What this chapter exports

# %%
EXPORTS = [
    ("basal_pressure", psi_primitive, (Uu, GG, ALPHA, B1, omega),
     "Basal normal pressure factor ψ = αū²/g + √g(b₁ + 2ωū), (2.33b), from cell geometry."),
]
# The paper's equation and printed form beside each export (reports/derivation.md, derivation.document).
PAPER = [
    ("basal_pressure", "(2.33b), from the normal balance (2.31)", psi_primitive),
]
