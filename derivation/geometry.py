# %% [markdown]
# # Geometry of the elliptic coordinate system (§2.3)
#
# The chain is r(μ, ν) → covariant basis g_i = ∂r/∂x^i (2.11) → metric g_ij = g_i·g_j (2.12)
# → Christoffel symbols Γ^k_ij = ∂g_i/∂x^j · g^k (2.13) with α, β (2.14).
# Nothing here is typed from the paper except the printed forms it is checked against.

# %%
import sympy as sp

from derivation.algebra import vanishes

mu, nu = sp.symbols("mu nu", real=True)
a = sp.Symbol("a", positive=True)
X = (mu, nu)

r = sp.Matrix([a * sp.cosh(mu) * sp.cos(nu), a * sp.sinh(mu) * sp.sin(nu)])  # (2.10)

# %% [markdown]
# ## Covariant basis (2.11) and metric (2.12)

# %%
basis = [r.diff(x) for x in X]
metric = sp.Matrix(2, 2, lambda i, j: basis[i].dot(basis[j]))

g_printed = a**2 * (sp.sinh(mu) ** 2 + sp.sin(nu) ** 2)  # (2.12)
assert vanishes(metric[0, 1], mu, nu), "g_12 = 0 (orthogonal basis)"
assert vanishes(metric[0, 0] - g_printed, mu, nu), "g_11 = g, (2.12)"
assert vanishes(metric[1, 1] - g_printed, mu, nu), "g_22 = g, (2.12)"
g = g_printed

# %% [markdown]
# ## Christoffel symbols (2.13)–(2.14)
# With g^k = g_k / g the contravariant basis of an orthogonal conformal metric.

# %%
dual = [b / g for b in basis]
christoffel = {
    (k, i, j): basis[i].diff(X[j]).dot(dual[k]) for k in range(2) for i in range(2) for j in range(2)
}

alpha_printed = a**2 * sp.cosh(mu) * sp.sinh(mu)  # (2.14a)
beta_printed = a**2 * sp.cos(nu) * sp.sin(nu)  # (2.14b)
christoffel_printed = {  # (2.13), indices (k, i, j) of Γ^k_ij, 0 ↔ μ and 1 ↔ ν
    (0, 0, 0): alpha_printed / g, (0, 0, 1): beta_printed / g, (0, 1, 0): beta_printed / g,
    (0, 1, 1): -alpha_printed / g,
    (1, 0, 0): -beta_printed / g, (1, 0, 1): alpha_printed / g, (1, 1, 0): alpha_printed / g,
    (1, 1, 1): beta_printed / g,
}
for key, printed in christoffel_printed.items():
    assert vanishes(christoffel[key] - printed, mu, nu), f"Γ{key}, (2.13)"

# α and β are the logarithmic derivatives of √g used throughout §2.
assert vanishes(sp.sqrt(g).diff(mu) - alpha_printed / sp.sqrt(g), mu, nu)
assert vanishes(sp.sqrt(g).diff(nu) - beta_printed / sp.sqrt(g), mu, nu)

# %% [markdown]
# ## Non-dimensional surface quantities (2.21c): a = 1, evaluated on the body μ = μ_E

# %%
mu_e = sp.Symbol("mu_e", positive=True)
on_body = {a: 1, mu: mu_e}
metric_g = g.subs(on_body)
sqrt_g = sp.sqrt(metric_g)
alpha = alpha_printed.subs(on_body)
beta = beta_printed.subs(on_body)
assert sp.simplify(metric_g.diff(nu) - 2 * beta) == 0, "∂g/∂ν = 2β"

EXPORTS = [
    ("metric_g", metric_g, (nu, mu_e), "Metric coefficient g = sinh²μ_E + sin²ν on the body, (2.12)."),
    ("sqrt_g", sqrt_g, (nu, mu_e), "Scale factor √g on the body, (2.12); H = √g h (2.20)."),
    ("alpha", alpha, (mu_e,), "Curvature coefficient α = sinh μ_E cosh μ_E, (2.14a)."),
    ("beta", beta, (nu,), "Metric coefficient β = sin ν cos ν = ½ ∂g/∂ν, (2.14b)."),
]
# The paper's equation and printed form beside each export (reports/derivation.md, derivation.document).
PAPER = [
    ("metric_g", "(2.12)", g_printed),
    ("sqrt_g", "(2.12), (2.20)", sp.sqrt(g_printed)),
    ("alpha", "(2.14a)", alpha_printed),
    ("beta", "(2.14b)", beta_printed),
]
