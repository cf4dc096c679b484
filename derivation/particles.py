# %% [markdown]
# # The discrete-element cross-check (§6): a grain in the co-rotating frame
#
# A grain of mass m at r = (x, y) in the body's equatorial plane, moving with v in the frame
# that turns with the body at Ω = Ω k̂, feels the body's surface gravity (2.4), the centrifugal
# force −mΩ×(Ω×r) and the Coriolis force −2mΩ×v (2.2), (2.3). Per unit mass and in metres and
# seconds this is a field linear in r and v; its coefficients are what LAMMPS is given. Grains
# are then mapped back to the continuum by the elliptic coordinates (μ, ν) of their positions,
# the inverse of (2.10), and their velocity along the surface, ĝ₂·v.

# %%
import sympy as sp

from derivation.algebra import vanishes
from derivation.geometry import a, mu, nu
from derivation.gravity import A1, A2, b1, b2, omega
from derivation.units import G, G_sym, a_m, b, e_sym, eccentricity, mu_e, omega_of_rate, rho_e

x, y, vx, vy = sp.symbols("x y vx vy", real=True)
Omega = sp.Symbol("Omega", real=True)
rate = sp.Matrix([0, 0, Omega])
r3 = sp.Matrix([x, y, 0])
v3 = sp.Matrix([vx, vy, 0])

# %% [markdown]
# ## The acceleration (2.2)–(2.4) and its coefficients
# b₀ = −(3πe/2a)ρ_E G A·r (2.4), A = diag(A₁, A₂) (2.5); with Ω = ω√(b/a) (2.26) the field is
# a = (k_x x + 2Ω v_y, k_y y − 2Ω v_x), k_x = (b/a)(ω² − A₁), k_y = (b/a)(ω² − A₂).

# %%
gravity_body = -(3 * sp.pi * eccentricity / (2 * a_m)) * rho_e * G * sp.diag(A1, A2, 0) * r3  # (2.4)
acceleration = gravity_body - rate.cross(rate.cross(r3)) - 2 * rate.cross(v3)  # (2.2), (2.3)
rate_of_omega = sp.solve(sp.Eq(omega_of_rate, omega), Omega)[0]  # (2.26) inverted
k_x = sp.simplify(acceleration[0].subs(Omega, rate_of_omega).diff(x))
k_y = sp.simplify(acceleration[1].subs(Omega, rate_of_omega).diff(y))
two_Omega = 2 * rate_of_omega
field = sp.Matrix([k_x * x + two_Omega * vy, k_y * y - two_Omega * vx])
assert sp.simplify(acceleration[:2, 0].subs(Omega, rate_of_omega) - field) == sp.zeros(2, 1)
assert acceleration[2] == 0, "the motion stays in the equatorial plane"
assert sp.simplify(k_x - b / a_m * (omega**2 - A1)) == 0 and sp.simplify(k_y - b / a_m * (omega**2 - A2)) == 0

# %% [markdown]
# On the body (r = a(cosh μ_E cos ν, sinh μ_E sin ν), v = 0) the field's normal and tangential
# components are b times the model's b₁ (3.2) and b₂ (3.7): the grains feel the solver's gravity.

# %%
on_surface = {x: a_m * sp.cosh(mu_e) * sp.cos(nu), y: a_m * sp.sinh(mu_e) * sp.sin(nu), vx: 0, vy: 0}
sqrt_g_e = sp.sqrt(sp.sinh(mu_e) ** 2 + sp.sin(nu) ** 2)
normal = sp.Matrix([sp.sinh(mu_e) * sp.cos(nu), sp.cosh(mu_e) * sp.sin(nu)]) / sqrt_g_e
tangent = sp.Matrix([-sp.cosh(mu_e) * sp.sin(nu), sp.sinh(mu_e) * sp.cos(nu)]) / sqrt_g_e
field_on_surface = field.subs(on_surface)
for component, model in ((normal, b1), (tangent, b2)):
    assert vanishes(sp.simplify((component.dot(field_on_surface) - b * model) / b).subs(mu_e, mu), mu, nu)

# %% [markdown]
# ## Elliptic coordinates of a point (2.10) inverted, lengths in units of a
# With r₁, r₂ the distances to the foci (±1, 0): cosh μ = (r₁ + r₂)/2, and ν follows from
# cos ν = x/cosh μ, sin ν = y/sinh μ as atan2(y cosh μ, x sinh μ) ∈ (−π, π].

# %%
r_1 = sp.sqrt((x + 1) ** 2 + y**2)
r_2 = sp.sqrt((x - 1) ** 2 + y**2)
at_point = {x: sp.cosh(mu) * sp.cos(nu), y: sp.sinh(mu) * sp.sin(nu)}
assert vanishes(((x + 1) ** 2 + y**2).subs(at_point) - (sp.cosh(mu) + sp.cos(nu)) ** 2, mu, nu), "r₁ = cosh μ + cos ν"
assert vanishes(((x - 1) ** 2 + y**2).subs(at_point) - (sp.cosh(mu) - sp.cos(nu)) ** 2, mu, nu), "r₂ = cosh μ − cos ν"
# so (r₁ + r₂)/2 = cosh μ and √(cosh²μ − 1) = sinh μ (μ ≥ 0): written with C, S for these two,
# every expression below is checked at C = cosh μ, S = sinh μ and exported with C, S of (x, y).
C, S = sp.symbols("C S", positive=True)
of_point = {C: (r_1 + r_2) / 2, S: sp.sqrt(((r_1 + r_2) / 2) ** 2 - 1)}
of_coordinates = {C: sp.cosh(mu), S: sp.sinh(mu)}
mu_of_point = sp.acosh((r_1 + r_2) / 2)
nu_generic = sp.atan2(y * C, x * S)  # atan2(sinh μ cosh μ sin ν, sinh μ cosh μ cos ν) = ν

# %% [markdown]
# ## Velocity along the surface: u₂ = ĝ₂·v at the grain's (μ, ν) (2.11b), its sign the side
# (towards +ν, prograde where ω > 0, as the solver's ledger counts it).

# %%
tangent_at = sp.Matrix([-sp.cosh(mu) * sp.sin(nu), sp.sinh(mu) * sp.cos(nu)]) / sp.sqrt(sp.sinh(mu) ** 2 + sp.sin(nu) ** 2)
u2_generic = (-C * (y / S) * vx + S * (x / C) * vy) / sp.sqrt(S**2 + (y / S) ** 2)  # cos ν = x/C, sin ν = y/S
assert vanishes(u2_generic.subs(of_coordinates).subs(at_point) - tangent_at.dot(sp.Matrix([vx, vy])), mu, nu)
nu_of_point = nu_generic.subs(of_point)
tangential_velocity = u2_generic.subs(of_point)

# %% [markdown]
# ## The body's surface (2.10) and its outward unit normal ĝ₁ (2.11a), lengths in units of a
# The DE body is lined by grains whose centres lie a radius inside the surface along ĝ₁.

# %%
surface_point = (sp.cosh(mu_e) * sp.cos(nu), sp.sinh(mu_e) * sp.sin(nu))  # (2.10) at μ = μ_E, a = 1
surface_normal = (normal[0], normal[1])
assert vanishes((surface_normal[0] ** 2 + surface_normal[1] ** 2 - 1).subs(mu_e, mu), mu, nu)
assert vanishes((sp.Matrix(surface_point).diff(nu).dot(sp.Matrix(surface_normal))).subs(mu_e, mu), mu, nu)

EXPORTS = [
    ("surface_point", surface_point, (nu, mu_e), "The body's surface point (x, y) at ν in units of a, (2.10)."),
    ("surface_normal", surface_normal, (nu, mu_e), "Outward unit normal ĝ₁ = g₁/√g on the body at ν, (2.11a)."),
    ("field_coefficients", (k_x, k_y, two_Omega), (omega, A1, A2, mu_e, rho_e, a_m),
     "Co-rotating field a = (k_x x + 2Ω v_y, k_y y − 2Ω v_x) per unit mass, (2.2)–(2.4), (2.26): "
     "returns (k_x, k_y) in s⁻² and 2Ω in rad s⁻¹."),
    ("elliptic_mu", mu_of_point, (x, y), "Elliptic μ of the point (x, y) in units of a, (2.10) inverted."),
    ("elliptic_nu", nu_of_point, (x, y), "Elliptic ν ∈ (−π, π] of the point (x, y) in units of a, (2.10) inverted."),
    ("tangential_velocity", tangential_velocity, (x, y, vx, vy),
     "u₂ = ĝ₂·v at the elliptic coordinates of (x, y) (units of a), (2.11b); > 0 towards +ν."),
]

# The paper's printed forms: the position (2.10a,b), the basis (2.11a,b) and the effective gravity
# (2.6) with the Coriolis term of (2.2), per unit mass; unit vectors are g_i/√g (2.12).
position_printed = sp.Tuple(a * sp.cosh(mu) * sp.cos(nu), a * sp.sinh(mu) * sp.sin(nu))  # (2.10a,b)
g1_printed = sp.Tuple(a * sp.sinh(mu) * sp.cos(nu), a * sp.cosh(mu) * sp.sin(nu))  # (2.11a)
g2_printed = sp.Tuple(-a * sp.cosh(mu) * sp.sin(nu), a * sp.sinh(mu) * sp.cos(nu))  # (2.11b)
on_unit_body = {a: 1, mu: mu_e}
assert position_printed.subs(on_unit_body) == sp.Tuple(*surface_point), "(2.10a,b)"
assert all(vanishes((p / sqrt_g_e - n).subs(mu_e, mu), mu, nu)
           for p, n in zip(g1_printed.subs(on_unit_body), surface_normal)), "(2.11a): ĝ₁"
assert all(vanishes(p / sp.sqrt(sp.sinh(mu) ** 2 + sp.sin(nu) ** 2) - t, mu, nu)
           for p, t in zip(g2_printed.subs(a, 1), tangent_at)), "(2.11b): ĝ₂, the direction of u₂"
stiffness_printed = sp.Tuple(*(-3 * sp.pi * e_sym / (2 * a_m) * rho_e * G_sym * A + Omega**2
                               for A in (A1, A2)), 2 * Omega)  # (2.6) along ê₁, ê₂; (2.2): −2Ω×v
_on_rate = {e_sym: eccentricity, G_sym: G, Omega: rate_of_omega}
assert all(sp.simplify(p.subs(_on_rate) - c) == 0 for p, c in zip(stiffness_printed, (k_x, k_y, two_Omega)))

# The paper's equation and printed form beside each export (reports/derivation.md, derivation.document).
PAPER = [
    ("surface_point", "(2.10a,b) at μ = μ_E, a = 1", position_printed),
    ("surface_normal", "(2.11a), over √g (2.12), at μ = μ_E, a = 1", g1_printed),
    ("field_coefficients", "(2.6) and the Coriolis term of (2.2), Ω = ω√(b/a) (2.26)", stiffness_printed),
    ("elliptic_mu", "— ((2.10) inverted: the paper needs no inverse)", None),
    ("elliptic_nu", "— ((2.10) inverted: the paper needs no inverse)", None),
    ("tangential_velocity", "(2.11b), u₂ = ĝ₂·v with ĝ₂ = g₂/√g", g2_printed),
]
