# %% [markdown]
# # Physical units: the scales of §2.4
#
# The model is solved in the non-dimensional units of §2.4: lengths in the linear eccentricity a
# (the focal distance), accelerations in b = 3πeρ_E G/2 (2.22), times in √(a/b) (2.21a), rates
# ω = Ω√(a/b) (2.26), the thickness ratio ε = H₀/a. A physical body is a, its mass per unit area
# ρ_E (the ellipse is two-dimensional) and its shape μ_E (e = sech μ_E, (2.9a)); a physical
# regolith is its depth H₀. Everything a scene in metres and seconds needs comes from here.

# %%
import sympy as sp

from derivation.gravity import A1, A2, omega

# G, the Newtonian constant of gravitation, CODATA 2018: 6.674 30 × 10⁻¹¹ m³ kg⁻¹ s⁻² (exact digits).
G = sp.Rational(667430, 10**16)
mu_e = sp.Symbol("mu_e", positive=True)
a_m, rho_e, depth_m, period_s = sp.symbols("a_m rho_e depth_m period_s", positive=True)
Omega = sp.Symbol("Omega", real=True)
t_s, t_star = sp.symbols("t_s t_star", positive=True)
eccentricity = 1 / sp.cosh(mu_e)  # e = sech μ_E (2.9a), as 1/cosh: it prints without overflow

# %% [markdown]
# ## The gravity scale (2.22), the time scale (2.21a), the rate (2.26), the thickness ratio
# A rotation period T is a rate Ω = 2π/T (the sign of ω, the sense of rotation, is the scene's).

# %%
b = 3 * sp.pi * eccentricity * rho_e * G / 2  # (2.22), m s⁻²
time_scale = sp.sqrt(a_m / b)  # t = √(a/b) t*, (2.21a), s
velocity_scale = sp.sqrt(b * a_m)  # u₂ = √(ba) u₂*, (2.21a), m s⁻¹
omega_of_rate = Omega * sp.sqrt(a_m / b)  # (2.26)
rate_of_period = 2 * sp.pi / period_s
rate_of_omega = sp.solve(sp.Eq(omega_of_rate, omega), Omega)[0]
omega_of_period = omega_of_rate.subs(Omega, rate_of_period)
period_of_omega = sp.solve(sp.Eq(omega_of_period, omega), period_s)[0]
epsilon_of_depth = depth_m / a_m  # ε = H₀/a, §2.4

# %% [markdown]
# ## Checks
# The body turns through the same angle in either unit: Ω t = ω t*. The dimensional effective
# gravity (2.6) at r = a r* is b times the non-dimensional one (−A + ω²1)·r*, so the solver's
# b₁, b₂ are exactly these scales away from metres and seconds. The period inverts (2.26).

# %%
assert sp.simplify(Omega * (time_scale * t_star) - omega_of_rate * t_star) == 0
x_star, y_star = sp.symbols("x_star y_star", real=True)
A = sp.diag(A1, A2)
r_star = sp.Matrix([x_star, y_star])
b_dimensional = (-(3 * sp.pi * eccentricity / (2 * a_m)) * rho_e * G * A + Omega**2 * sp.eye(2)) * (a_m * r_star)
b_scaled = b * (-A + omega_of_rate**2 * sp.eye(2)) * r_star
assert sp.simplify(b_dimensional - b_scaled) == sp.zeros(2, 1), "(2.6) = b (2.6)*"
assert sp.simplify(omega_of_period.subs(period_s, period_of_omega) - omega) == 0
assert sp.simplify(velocity_scale * time_scale - a_m) == 0, "a length: u t = a"

EXPORTS = [
    ("gravity_scale", b, (mu_e, rho_e), "Gravity scale b = 3πeρ_E G/2 in m s⁻², (2.22), e = sech μ_E, "
     "ρ_E in kg m⁻², G = 6.674 30e-11 (CODATA 2018)."),
    ("time_scale", time_scale, (mu_e, rho_e, a_m), "Time scale √(a/b) in s, (2.21a): t = √(a/b) t*."),
    ("velocity_scale", velocity_scale, (mu_e, rho_e, a_m), "Velocity scale √(ba) in m s⁻¹, (2.21a)."),
    ("omega_of_rate", omega_of_rate, (Omega, mu_e, rho_e, a_m),
     "Non-dimensional rotation rate ω = Ω√(a/b) of Ω in rad s⁻¹, (2.26)."),
    ("rate_of_omega", rate_of_omega, (omega, mu_e, rho_e, a_m),
     "Spin rate Ω = ω√(b/a) in rad s⁻¹ of the non-dimensional rate ω, (2.26)."),
    ("omega_of_period", omega_of_period, (period_s, mu_e, rho_e, a_m),
     "Non-dimensional rotation rate ω = (2π/T)√(a/b) of a spin period T in s, (2.26)."),
    ("period_of_omega", period_of_omega, (omega, mu_e, rho_e, a_m),
     "Spin period T = 2π√(a/b)/ω in s of the non-dimensional rate ω > 0, (2.26)."),
    ("epsilon_of_depth", epsilon_of_depth, (depth_m, a_m), "Thickness ratio ε = H₀/a, §2.4."),
]

# The paper's printed forms, with e, G and b as the symbols it prints (e = sech μ_E, G CODATA 2018,
# b of (2.22) here).
e_sym, G_sym, b_sym, H0 = sp.symbols("e G b H_0", positive=True)
u2, u2_star = sp.symbols("u_2 u_2^*", real=True)
b_printed = 3 * sp.pi * e_sym * rho_e * G_sym / 2  # (2.22)
t_printed = sp.Eq(t_s, sp.sqrt(a_m / b_sym) * t_star)  # (2.21a)
u_printed = sp.Eq(u2, sp.sqrt(b_sym * a_m) * u2_star)  # (2.21a)
omega_printed = sp.Eq(omega, Omega * sp.sqrt(a_m / b_sym))  # (2.26)
epsilon_printed = sp.Eq(sp.Symbol("epsilon", positive=True), H0 / a_m)  # §2.4
on_printed = {e_sym: eccentricity, G_sym: G, b_sym: b}
assert b_printed.subs(on_printed) == b, "(2.22)"
assert t_printed.rhs.subs(on_printed) == time_scale * t_star and u_printed.rhs.subs(on_printed) == velocity_scale * u2_star
assert omega_printed.rhs.subs(on_printed) == omega_of_rate, "(2.26)"
assert sp.simplify(omega_printed.rhs.subs(on_printed).subs(Omega, rate_of_omega) - omega) == 0, "(2.26) inverted"
assert omega_printed.rhs.subs(on_printed).subs(Omega, 2 * sp.pi / period_s) == omega_of_period, "Ω = 2π/T"
assert sp.simplify(omega_printed.rhs.subs(on_printed).subs(Omega, 2 * sp.pi / period_of_omega) - omega) == 0
assert epsilon_printed.rhs.subs(H0, depth_m) == epsilon_of_depth, "ε = H₀/a"

# The paper's equation and printed form beside each export (reports/derivation.md, derivation.document).
PAPER = [
    ("gravity_scale", "(2.22), e = sech μ_E (2.9a)", b_printed),
    ("time_scale", "(2.21a)", t_printed),
    ("velocity_scale", "(2.21a)", u_printed),
    ("omega_of_rate", "(2.26)", omega_printed),
    ("rate_of_omega", "(2.26), solved for Ω", omega_printed),
    ("omega_of_period", "(2.26), Ω = 2π/T", omega_printed),
    ("period_of_omega", "(2.26), Ω = 2π/T, solved for T", omega_printed),
    ("epsilon_of_depth", "§2.4, H₀ the regolith's depth", epsilon_printed),
]
