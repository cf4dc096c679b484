# %% [markdown]
# # Effective gravity on the rotating ellipse (§2.2, §3.1, §3.2)
#
# b = (−A + ω² 1)·r (2.6), non-dimensional with the scale b = 3πeρ_E G/2 (2.22) and a = 1;
# A = diag(A₁, A₂) is the gravitational shape tensor (2.5). We derive b₁ = ĝ₁·b (3.2),
# b₂ = ĝ₂·b (3.7), the thresholds ω_sh (3.3), ω_sh^minor, ω_th (3.8), and forms of A₁, A₂,
# A₂ − A₁ and ω_th² that stay accurate from near-flat (μ_E → 0) to near-circular (μ_E → ∞) bodies.

# %%
import mpmath
import sympy as sp

from derivation.algebra import vanishes
from derivation.geometry import mu, mu_e, nu, sqrt_g
from derivation.special import MPMATH_FUNCTIONS, carlson_rd, ellipk_m1

A1, A2 = sp.symbols("A1 A2", positive=True)
omega = sp.Symbol("omega", real=True)
x = sp.cosh(mu_e) * sp.cos(nu)
y = sp.sinh(mu_e) * sp.sin(nu)

# %% [markdown]
# ## Effective gravity and its projections (2.6), (3.2), (3.7)
# The unit normal and tangent are ĝ_i = g_i/√g (2.11), evaluated on μ = μ_E.

# %%
b_vec = sp.Matrix([(omega**2 - A1) * x, (omega**2 - A2) * y])  # (2.6)
normal = sp.Matrix([sp.sinh(mu_e) * sp.cos(nu), sp.cosh(mu_e) * sp.sin(nu)]) / sqrt_g
tangent = sp.Matrix([-sp.cosh(mu_e) * sp.sin(nu), sp.sinh(mu_e) * sp.cos(nu)]) / sqrt_g
b1 = b_vec.dot(normal)
b2 = b_vec.dot(tangent)

b1_printed = (sp.sinh(mu_e) * sp.cosh(mu_e)
              * (omega**2 - (A1 * sp.cos(nu) ** 2 + A2 * sp.sin(nu) ** 2)) / sqrt_g)  # (3.2)
b2_printed = (sp.sin(nu) * sp.cos(nu)
              * (-omega**2 + (A1 * sp.cosh(mu_e) ** 2 - A2 * sp.sinh(mu_e) ** 2)) / sqrt_g)  # (3.7)
assert vanishes((b1 - b1_printed).subs(mu_e, mu), mu, nu), "(3.2)"
assert vanishes((b2 - b2_printed).subs(mu_e, mu), mu, nu), "(3.7)"

# %% [markdown]
# b is a gradient: b = −∇Φ with the effective potential Φ = ½[(A₁−ω²)x² + (A₂−ω²)y²], so the
# tangential gravity is b₂ = −(1/√g) ∂Φ/∂ν. The equipotential closed form in `at_rest` uses this.

# %%
potential = ((A1 - omega**2) * x**2 + (A2 - omega**2) * y**2) / 2
assert vanishes((b2 + potential.diff(nu) / sqrt_g).subs(mu_e, mu), mu, nu)

# %% [markdown]
# ## Thresholds
# b₁ ∝ ω² − (A₁cos²ν + A₂sin²ν): stationary regolith first sheds where the bracket is smallest,
# at the major axis (ν = 0) since A₁ ≤ A₂ (shown below), hence ω_sh = √A₁ (3.3) and, last, at
# the minor axis, ω_sh^minor = √A₂. b₂ vanishes for all ν at one ω², the threshold (3.8).

# %%
b1_bracket = omega**2 - (A1 * sp.cos(nu) ** 2 + A2 * sp.sin(nu) ** 2)
assert sp.solve(b1_bracket.subs(nu, 0), omega**2) == [A1]
assert sp.solve(b1_bracket.subs(nu, sp.pi / 2), omega**2) == [A2]
omega_th_sq_def = sp.solve(sp.cancel(b2_printed * sqrt_g / (sp.sin(nu) * sp.cos(nu))), omega**2)[0]
assert sp.simplify(omega_th_sq_def - (A1 * sp.cosh(mu_e) ** 2 - A2 * sp.sinh(mu_e) ** 2)) == 0  # (3.8)

# %% [markdown]
# ## The shape tensor (2.5)
# The paper takes the field of a homogeneous ellipsoid (Chandrasekhar's index symbols) in the
# limit a₃ → 0. With ρ_E = (4/3)ρa₃ the areal density and e/a = 1/a₁, the non-dimensional
# components are
#
#   A_i = 2 a₁² a₂ ∫₀^∞ dt / ((a_i² + t²) √((a₁² + t²)(a₂² + t²))),   a₁ = cosh μ_E, a₂ = sinh μ_E.
#
# The substitution t² = s turns the integrals into Carlson's R_D (no cancellation anywhere):
# A₁ = (2γ/3) R_D(0, γ², 1), A₂ = (2γ/3) R_D(0, 1, γ²), γ = tanh μ_E.

# %%
t, s = sp.symbols("t s", positive=True)
a1, a2 = sp.symbols("a1 a2", positive=True)


def shape_integrand(ai):
    return 1 / ((ai**2 + t**2) * sp.sqrt((a1**2 + t**2) * (a2**2 + t**2)))


def rd_integrand(xx, yy, zz):
    return sp.Rational(3, 2) / ((s + zz) ** sp.Rational(3, 2) * sp.sqrt((s + xx) * (s + yy)))


# dt = ds / (2√s): the t-integrand becomes (1/3) × the R_D integrand with x = 0.
for ai, (xx, yy, zz) in ((a1, (0, a2**2, a1**2)), (a2, (0, a1**2, a2**2))):
    transformed = shape_integrand(ai).subs(t, sp.sqrt(s)) / (2 * sp.sqrt(s))
    assert sp.simplify(transformed - rd_integrand(xx, yy, zz) / 3) == 0

gamma = sp.tanh(mu_e)
gamma_sq = gamma**2
m_param = 1 / sp.cosh(mu_e) ** 2  # m = 1 − γ² = e², computed without cancellation
eccentricity = 1 / sp.cosh(mu_e)  # (2.9a)
# R_D is homogeneous of degree −3/2, so 2a₁²a₂·R_D(0, a₂², a₁²)/3 = (2γ/3)R_D(0, γ², 1).
A1_expr = 2 * gamma / 3 * carlson_rd(0, gamma_sq, 1)
A2_expr = 2 * gamma / 3 * carlson_rd(0, 1, gamma_sq)

# %% [markdown]
# For A₂ − A₁ and ω_th² = A₁a₁² − A₂a₂² the difference of the integrands has an exact factor
# a₁² − a₂² = 1, so both are single integrals of the Carlson type R_{−a}(b; 0, a₂², a₁²), i.e.
# Gauss hypergeometric functions of m = 1 − γ² (Carlson 1977, R_{−a}(b₁, b₂; x, y) =
# y^{−a} ₂F₁(a, b₁; b₁+b₂; 1 − x/y)):
#
#   A₂ − A₁ = 2a₁²a₂ ∫ dt / ((a₁²+t²)(a₂²+t²))^{3/2}     = (3π/8) γ m ₂F₁(5/2, 3/2; 3; m),
#   ω_th²   = 2a₁²a₂ ∫ t² dt / ((a₁²+t²)(a₂²+t²))^{3/2} = (πγ/8) ₂F₁(3/2, 3/2; 3; m).
#
# These are accurate for m ≤ ½ (near-circular bodies, where A₁ ≈ A₂ and the differences cancel).
# For m > ½ (flatter bodies) the hypergeometric argument m = 1 − γ² loses the digits of γ², so
# there we use the difference of the R_D forms and the Legendre form of (2.5) with K(1 − γ²)
# evaluated from γ² directly; neither cancels badly for m > ½.

# %%
A2_minus_A1_near_circle = 3 * sp.pi / 8 * gamma * m_param * sp.hyper((sp.Rational(5, 2), sp.Rational(3, 2)), (3,), m_param)
omega_th_sq_near_circle = sp.pi * gamma / 8 * sp.hyper((sp.Rational(3, 2), sp.Rational(3, 2)), (3,), m_param)
A2_minus_A1_near_flat = A2_expr - A1_expr
K_near_flat = ellipk_m1(gamma_sq)
E_near_flat = sp.elliptic_e(1 - gamma_sq)
A1_printed = 2 * gamma * (K_near_flat - E_near_flat) / (1 - gamma_sq)  # (2.5b)
A2_printed = 2 * gamma * (E_near_flat / gamma_sq - K_near_flat) / (1 - gamma_sq)  # (2.5c)
# ω_th² = A₁cosh² − A₂sinh² with (2.5b,c); cosh²μ_E = 1/m, sinh²μ_E = γ²/m.
omega_th_sq_near_flat = sp.expand(
    (A1_printed * sp.cosh(mu_e) ** 2 - A2_printed * sp.sinh(mu_e) ** 2)
).subs({sp.cosh(mu_e) ** 2: 1 / m_param, sp.sinh(mu_e) ** 2: gamma_sq / m_param})
omega_th_sq_near_flat = sp.simplify(omega_th_sq_near_flat)

# %% [markdown]
# ### Checks at 50 digits
# Each closed form against direct quadrature of its defining integral, and (2.5b,c) as printed.

# %%
_MP = {**MPMATH_FUNCTIONS, "tanh": mpmath.tanh, "cosh": mpmath.cosh, "sinh": mpmath.sinh}


def mp_eval(expr, mu_value):
    """Evaluate a gravity expression of μ_E at 50 digits."""
    f = sp.lambdify(mu_e, expr, modules=[_MP, "mpmath"])
    with mpmath.workdps(50):
        return f(mpmath.mpf(mu_value))


def mp_shape_integral(mu_value, which):
    """Quadrature of the defining integrals of A₁, A₂, A₂ − A₁ and ω_th².

    With t = a₁τ the integrals depend on the shape only through γ (and m = 1 − γ² = sech²μ_E for
    A₂ − A₁), so the quadrature is well scaled from near-flat to near-circular bodies.
    """
    with mpmath.workdps(60):
        mu_mp = mpmath.mpf(mu_value)
        gam, m = mpmath.tanh(mu_mp), mpmath.sech(mu_mp) ** 2
        root = lambda tt: mpmath.sqrt((1 + tt**2) * (gam**2 + tt**2))  # noqa: E731
        integrand, factor = {
            "A1": (lambda tt: 1 / ((1 + tt**2) * root(tt)), 2 * gam),
            "A2": (lambda tt: 1 / ((gam**2 + tt**2) * root(tt)), 2 * gam),
            "A2_minus_A1": (lambda tt: 1 / root(tt) ** 3, 2 * gam * m),
            "omega_th_sq": (lambda tt: tt**2 / root(tt) ** 3, 2 * gam),
        }[which]
        points = sorted({mpmath.mpf(0), gam, mpmath.mpf(1)}) + [mpmath.inf]
        return factor * mpmath.quad(integrand, points)


def _close(p, q, digits=40):
    with mpmath.workdps(50):
        return abs(p - q) <= mpmath.mpf(10) ** (-digits) * abs(q)


for mu_value in ("0.05", "0.4", "1.3", "3"):
    assert _close(mp_eval(A1_expr, mu_value), mp_shape_integral(mu_value, "A1"))
    assert _close(mp_eval(A2_expr, mu_value), mp_shape_integral(mu_value, "A2"))
    assert _close(mp_eval(A1_printed, mu_value), mp_shape_integral(mu_value, "A1")), "(2.5b)"
    assert _close(mp_eval(A2_printed, mu_value), mp_shape_integral(mu_value, "A2")), "(2.5c)"
    for name, forms in (("A2_minus_A1", (A2_minus_A1_near_circle, A2_minus_A1_near_flat)),
                        ("omega_th_sq", (omega_th_sq_near_circle, omega_th_sq_near_flat))):
        for form in forms:
            assert _close(mp_eval(form, mu_value), mp_shape_integral(mu_value, name)), name

# %% [markdown]
# A₂ − A₁ > 0 for every shape: its hypergeometric form has positive coefficients, so the
# major axis is where b₁ first vanishes, ω_sh = √A₁ ≤ √A₂ = ω_sh^minor (3.3). At μ_E = 0.4
# the paper prints e ≈ 0.93, γ ≈ 0.38, ω_sh = 1.06, √A₂ ≈ 2.21, ω_th ≈ 0.66 ω_sh ≈ 0.70.

# %%
_p04 = {k: mp_eval(v, "0.4") for k, v in
        dict(e=eccentricity, gamma=gamma, A1=A1_expr, A2=A2_expr, th=omega_th_sq_near_circle).items()}
assert round(float(_p04["e"]), 2) == 0.93 and round(float(_p04["gamma"]), 2) == 0.38
assert round(float(mpmath.sqrt(_p04["A1"])), 2) == 1.06 and round(float(mpmath.sqrt(_p04["A2"])), 2) == 2.21
assert round(float(mpmath.sqrt(_p04["th"])), 2) == 0.70
assert round(float(mpmath.sqrt(_p04["th"] / _p04["A1"])), 2) == 0.66

# %% [markdown]
# ## What the solver evaluates
# b₂ is written with ω_th² as an input, so its accuracy near ω = ω_th and near-circular bodies
# is that of ω_th², not of the cancelling difference A₁cosh² − A₂sinh².

# %%
omega_th_sq = sp.Symbol("omega_th_sq", positive=True)
b2_solver = sp.sin(nu) * sp.cos(nu) * (omega_th_sq - omega**2) / sqrt_g
assert sp.simplify(b2_solver.subs(omega_th_sq, omega_th_sq_def) - b2_printed) == 0
b1_solver = b1_printed

# %% [markdown]
# ## Comparing bodies of one area (figures 4b, 5b, 7)
# The paper's landscapes keep the area πa₁a₂ = πR² fixed while γ varies. The scale of ω (2.26)
# is Ω²a/b = Ω²·2a₁/(3πρ_E G), since e/a = 1/a₁; with a₁ = R/√γ the rate measured in units of
# the equal-area circle's √(3πρ_E G/(2R)) is ω·γ^{1/4}.

# %%
R_area, rho_G, Omega = sp.symbols("R rho_G Omega", positive=True)
a1_of_gamma = R_area / sp.sqrt(gamma)
omega_paper = Omega / sp.sqrt(3 * sp.pi * rho_G / (2 * a1_of_gamma))  # (2.22), (2.26) with e/a = 1/a₁
omega_area = Omega / sp.sqrt(3 * sp.pi * rho_G / (2 * R_area))
equal_area_factor = sp.simplify(omega_area / omega_paper)
assert sp.simplify(equal_area_factor - gamma ** sp.Rational(1, 4)) == 0

EXPORTS = [
    ("equal_area_rate_factor", equal_area_factor, (mu_e,),
     "ω in units of the equal-area circle's rate is ω·γ^{1/4} (figures 4b, 5b, 7)."),
    ("eccentricity", eccentricity, (mu_e,), "Eccentricity e = sech μ_E, (2.9a)."),
    ("axes_ratio", gamma, (mu_e,), "Axes ratio γ = a₂/a₁ = tanh μ_E, (2.9b)."),
    ("shape_A1", A1_expr, (mu_e,), "Gravitational shape tensor A₁ = (2γ/3) R_D(0, γ², 1), (2.5b)."),
    ("shape_A2", A2_expr, (mu_e,), "Gravitational shape tensor A₂ = (2γ/3) R_D(0, 1, γ²), (2.5c)."),
    ("shape_A2_minus_A1_near_circle", A2_minus_A1_near_circle, (mu_e,),
     "A₂ − A₁ = (3π/8) γ m ₂F₁(5/2, 3/2; 3; m), m = sech²μ_E; accurate for m ≤ ½."),
    ("shape_A2_minus_A1_near_flat", A2_minus_A1_near_flat, (mu_e,),
     "A₂ − A₁ from the R_D forms of (2.5); accurate for m > ½."),
    ("omega_th_sq_near_circle", omega_th_sq_near_circle, (mu_e,),
     "Threshold rate squared ω_th² = (πγ/8) ₂F₁(3/2, 3/2; 3; m), (3.8); accurate for m ≤ ½."),
    ("omega_th_sq_near_flat", omega_th_sq_near_flat, (mu_e,),
     "Threshold rate squared ω_th² = A₁cosh²μ_E − A₂sinh²μ_E with (2.5b,c), (3.8); for m > ½."),
    ("gravity_b1", b1_solver, (nu, mu_e, omega, A1, A2), "Normal effective gravity b₁, (3.2)."),
    ("gravity_b2", b2_solver, (nu, mu_e, omega, omega_th_sq), "Tangential effective gravity b₂, (3.7)."),
]
# The paper's printed (2.9a,b) and (3.8) (as ω_th², with A₁, A₂ of (2.5b,c) read as errata.md says).
eccentricity_printed = sp.sech(mu_e)  # (2.9a)
gamma_printed = sp.tanh(mu_e)  # (2.9b)
omega_th_sq_printed = A1 * sp.cosh(mu_e) ** 2 - A2 * sp.sinh(mu_e) ** 2  # (3.8), squared
assert sp.simplify(eccentricity - eccentricity_printed.rewrite(sp.cosh)) == 0 and gamma == gamma_printed
assert sp.simplify(omega_th_sq_def - omega_th_sq_printed) == 0, "(3.8)"
for mu_value in ("0.05", "0.4", "1.3", "3"):
    _th = mp_eval(omega_th_sq_printed.subs({A1: A1_printed, A2: A2_printed}), mu_value)
    assert all(_close(mp_eval(form, mu_value), _th) for form in (omega_th_sq_near_circle, omega_th_sq_near_flat))

# The paper's equation and printed form beside each export (reports/derivation.md, derivation.document).
_difference = "(2.5b,c), A₂ − A₁ without their cancellation (the paper prints no difference)"
PAPER = [
    ("equal_area_rate_factor", "— (the normalisation of figures 4b, 5b, 7: no equation)", None),
    ("eccentricity", "(2.9a)", eccentricity_printed),
    ("axes_ratio", "(2.9b)", gamma_printed),
    ("shape_A2_minus_A1_near_circle", _difference, None),
    ("shape_A2_minus_A1_near_flat", _difference, None),
    ("omega_th_sq_near_circle", "(3.8), squared, with (2.5b,c)", omega_th_sq_printed),
    ("omega_th_sq_near_flat", "(3.8), squared, with (2.5b,c)", omega_th_sq_printed),
    ("shape_A1", "(2.5b)", A1_printed),
    ("shape_A2", "(2.5c)", A2_printed),
    ("gravity_b1", "(3.2)", b1_printed),
    ("gravity_b2", "(3.7)", b2_printed),
]
