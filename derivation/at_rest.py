# %% [markdown]
# # The layer at rest: the equipotential deposit (4.4), the static deposit and the yield criterion (3.6)
#
# (2.39) at rest is linear in the depth: we derive the equipotential deposit (4.4) and its closed
# form, a form of it without cancellation for near-circular bodies, the static deposit with the
# earth-pressure factor k, and the yield criterion (3.6) with the deposit at the Coulomb limit.

# %%
import sympy as sp

from derivation.algebra import vanishes
from derivation.closure import B, G, R239, b2f, eps, hf, k, psif, tan_delta, uf
from derivation.conservation import Hh
from derivation.geometry import alpha, beta, metric_g, mu, mu_e, nu
from derivation.gravity import A1, A2, b1_printed, b2_printed, b2_solver, omega, omega_th_sq, omega_th_sq_def

# %% [markdown]
# ## Equipotential deposit (4.4) and its closed form
# ū₂ = 0, δ = 0, ∂/∂t = 0 and k = 1 (a fluid) in (2.39), with ψ = √g b₁:

# %%
hs = sp.Function("h_eq")(nu)
b1f = sp.Function("b1")(nu)
static = R239.subs({uf: 0, tan_delta: 0, k: 1}).subs(psif, sp.sqrt(G) * b1f).subs(hf, hs).doit()
slope = sp.solve(static, hs.diff(nu))[0]
slope_printed = -(b2f / (eps * b1f) + B * hs / (2 * G) + hs / (2 * b1f) * b1f.diff(nu))  # (4.4)
assert sp.simplify(slope - slope_printed) == 0, "(4.4)"

# %% [markdown]
# (4.4) is linear in h: h' + c(ν) h = −b₂/(εb₁) with c = β/(2g) + b₁'/(2b₁). Because b = −∇Φ,
# c = A'(ν)/(2(A(ν) − ω²)), A(ν) = A₁cos²ν + A₂sin²ν, and the general solution is
#
#   h_eq(ν) = C / √(α(A(ν) − ω²)) + (ω_th² − ω²)/(εα(A₂ − A₁)),
#
# C fixed by the mass. We check both parts on the real metric and gravity.

# %%
C_eq = sp.Symbol("C", real=True)
A2_minus_A1 = sp.Symbol("A2_minus_A1", positive=True)
A_nu = A1 * sp.cos(nu) ** 2 + A2 * sp.sin(nu) ** 2
homogeneous = 1 / sp.sqrt(alpha * (A_nu - omega**2))
particular = (omega_th_sq - omega**2) / (eps * alpha * A2_minus_A1)
h_eq = C_eq * homogeneous + particular
W_eq, P_eq = sp.symbols("W P", real=True)
C_of_h = sp.solve(sp.Symbol("h", real=True) - (C_eq * W_eq + P_eq), C_eq)[0]
coefficient = (beta / (2 * metric_g) + b1_printed.diff(nu) / (2 * b1_printed))
log_derivative = sp.cancel(homogeneous.diff(nu) / homogeneous)
assert vanishes((log_derivative + coefficient).subs(mu_e, mu), mu, nu)
forcing = (coefficient * particular + b2_printed / (eps * b1_printed)).subs(
    {omega_th_sq: omega_th_sq_def, A2_minus_A1: A2 - A1})
assert vanishes(forcing.subs(mu_e, mu), mu, nu)

# %% [markdown]
# ### A form without cancellation, for near-circular bodies
# Near a circle (μ_E ≳ 20) the layer's depth h ~ e^{−μ_E} is far below P ~ 1/ε, so C W ≈ −P and
# C W + P loses all its digits (at μ_E = 30, H = √g h comes out 5 % low; from μ_E = 35 it is 0).
# Take the depth on the major axis, h₀ = h_eq(0), as the constant instead of C. With
# a = A₁ − ω² and D = A₂ − A₁ (A₂ − A₁ itself from its cancellation-free form, ``Body``):
#
#   R(ν) = W(ν)/W(0) = (1 + D sin²ν/a)^{−1/2},
#   h_eq = h₀ R + P(1 − R),   P(1 − R) = (ω_th² − ω²) sin²ν / (εα (a + D sin²ν)(1 + R)),
#
# since 1 − R = (1 − R²)/(1 + R) and 1 − R² = D sin²ν/(a + D sin²ν): the D of P cancels
# symbolically. Both parts are sums, products and quotients of positive terms (below ω_sh, a > 0),
# so each is accurate to a few ε for every μ_E; only h₀R + P(1 − R) near a dry edge (h → 0)
# cancels, as any form must there.

# %%
h0_eq = sp.Symbol("h0", real=True)
_a_axis = A1 - omega**2
axis_ratio = 1 / sp.sqrt(1 + A2_minus_A1 * sp.sin(nu) ** 2 / _a_axis)
axis_offset = (omega_th_sq - omega**2) * sp.sin(nu) ** 2 / (
    eps * alpha * (_a_axis + A2_minus_A1 * sp.sin(nu) ** 2) * (1 + axis_ratio))
_a_pos = sp.Symbol("a", positive=True)  # A₁ − ω² > 0 below ω_sh = √A₁, where the deposit exists
_below_sh = {A1: omega**2 + _a_pos, A2: omega**2 + _a_pos + A2_minus_A1}
_C_of_h0 = C_of_h.subs({sp.Symbol("h", real=True): h0_eq, W_eq: homogeneous.subs(nu, 0), P_eq: particular})
assert sp.simplify((axis_ratio - homogeneous / homogeneous.subs(nu, 0)).subs(_below_sh)) == 0, "R = W/W(0)"
assert sp.simplify((axis_offset - particular * (1 - axis_ratio)).subs(_below_sh)) == 0, "P(1 - R), cancelled"
# the same deposit: h₀R + P(1 − R) = C W + P with C the one through h₀ at ν = 0
assert sp.simplify((h0_eq * axis_ratio + axis_offset - h_eq.subs(C_eq, _C_of_h0)).subs(_below_sh)) == 0

# %% [markdown]
# ## The static balance for general φ: (2.39) at rest with the earth-pressure factor k
# With ū₂ = 0, δ = 0, ∂/∂t = 0 but k kept, (2.39) with ψ = √g b₁ is again linear in h:
#
#   h' + c_k h = −b₂/(εk b₁),   c_k = (2k − 1)/(4k) · g'/g + b₁'/(2b₁),
#
# and k = 1 is (4.4). Its homogeneous solution is W_k = g^{−(2k−1)/(4k)} (−b₁)^{−1/2} (b₁ < 0 where
# the layer rests), so h = W_k (C + ∫₀^ν F_k) with F_k = −b₂/(εk b₁ W_k). A layer at rest has
# ∂ū₂/∂ν = 0, so the solver's k there is k_act (2.38): the static deposit of a scene with φ > δ is
# this one with k = k_act, not the fluid's (4.4).

# %%
static_k = R239.subs({uf: 0, tan_delta: 0}).subs(psif, sp.sqrt(G) * b1f).subs(hf, hs).doit()
slope_k = sp.solve(static_k, hs.diff(nu))[0]
assert sp.simplify(slope_k.subs(k, 1) - slope_printed) == 0, "k = 1 is (4.4)"
c_k = (2 * k - 1) / (4 * k) * G.diff(nu) / G + b1f.diff(nu) / (2 * b1f)
assert sp.simplify(slope_k - (-b2f / (eps * k * b1f) - c_k * hs)) == 0
W_k = G ** (-(2 * k - 1) / (4 * k)) * (-b1f) ** sp.Rational(-1, 2)
F_k = -b2f / (eps * k * b1f * W_k)
assert sp.simplify(sp.powsimp(sp.expand(W_k.diff(nu) / W_k + c_k))) == 0, "W_k solves the homogeneous balance"
on_body = {G: metric_g, b1f: b1_printed, b2f: b2_solver}
static_homogeneous = W_k.subs(on_body)
static_forcing = F_k.subs(on_body)
W_static, I_static = sp.symbols("W_k I_k", real=True)  # W_k(ν) and ∫₀^ν F_k
static_depth_parts = W_static * (C_eq + I_static)
# (W_k(C + I_k))' = −c_k W_k(C + I_k) + W_k F_k, so with the homogeneous identity above this is the proof:
assert sp.simplify(W_k * F_k + b2f / (eps * k * b1f)) == 0, "W_k(C + ∫F_k) solves the balance"

# %% [markdown]
# ## The yield criterion (3.6) at rest, and the deposit at the Coulomb limit
# (3.6) is (2.39) at rest: its left side is the driving force that friction must hold. Divided by
# ψh (ψ = √g b₁ < 0 at rest, h > 0) it is the drive per unit of the Coulomb bound's |ψ|h,
#
#   D = b₂/b₁ + εk(h′ + c_k h),   regolith at ν rests only if |D| ≤ tan δ,
#
# with the same c_k as the static balance, so D = b₂/b₁ + εk W_k (h/W_k)′. D = 0 is the static
# deposit above; the deposit at the Coulomb limit, D = s tan δ (s = +1 where the layer is held
# against sliding towards −ν, so h′ > 0 at b₂ = 0, and s = −1 on the other flank), is again linear:
# h = W_k (C + ∫ F_lim) with F_lim = (s tan δ − b₂/b₁)/(εk W_k).

# %%
h36, dh36, s_lim = sp.symbols("h dh s", real=True)
CURV, PRES = sp.symbols("c_curv c_pres", real=True)  # the curvature and pressure switches, 1 or 0
psi_rest = sp.sqrt(G) * b1f
lhs_36 = sp.sqrt(G) * b2f * hs + eps / (2 * G) * (k * (G * psi_rest * hs**2).diff(nu)
                                                 - CURV * PRES * B * (k + 1) * psi_rest * hs**2)  # (3.6), left side
assert sp.simplify(lhs_36.subs({CURV: 1, PRES: 1}) + static_k) == 0, "(3.6) is (2.39) at rest"
psi_36 = sp.Function("psi")(nu)
printed_36_lhs = sp.sqrt(G) * b2f * hs + eps / (2 * G) * (sp.Derivative(G * psi_36 * hs**2, nu) * k
                                                        - B * (k + 1) * psi_36 * hs**2)  # (3.6), k^± = k
printed_36 = sp.Abs(printed_36_lhs) < sp.Abs(psi_36 * hs) * tan_delta  # (3.6)
assert sp.expand((printed_36_lhs.subs(psi_36, psi_rest).doit() - lhs_36.subs({CURV: 1, PRES: 1}))) == 0, "(3.6)"
drive_form = b2f / b1f + eps * k * (hs.diff(nu) + c_k * hs)
assert sp.simplify(lhs_36.subs({CURV: 1, PRES: 1}) / (psi_rest * hs) - drive_form) == 0
assert sp.simplify(sp.powsimp(sp.expand(drive_form - (b2f / b1f + eps * k * W_k * (hs / W_k).diff(nu))))) == 0
F_lim = (s_lim * tan_delta - b2f / b1f) / (eps * k * W_k)
Y_lim = sp.Function("Y")(nu)  # C + ∫ F_lim
limit_check = drive_form.subs(hs, W_k * Y_lim).doit().subs(Y_lim.diff(nu), F_lim)
assert sp.simplify(sp.powsimp(sp.expand(limit_check - s_lim * tan_delta))) == 0, "W_k(C + ∫F_lim) is at the Coulomb limit"
# The solver's switches change the algebra: curvature or pressure off drops the β pressure source,
# pressure off also k. Written without 1/k, so that k = 0 (pressure off) leaves D = b₂/b₁.
drive_switched = b2f / b1f + eps * (k * hs.diff(nu) + hs * (k * G.diff(nu) / G * sp.Rational(3, 4)
                                                           + k * b1f.diff(nu) / (2 * b1f)
                                                           - CURV * PRES * (k + 1) * G.diff(nu) / (4 * G)))
assert sp.simplify(lhs_36 / (psi_rest * hs) - drive_switched) == 0
yield_drive = drive_switched.subs(hs.diff(nu), dh36).subs(hs, h36).subs(on_body).doit()
coulomb_limit_forcing = F_lim.subs(on_body)


# %% [markdown]
# ## What this chapter exports

# %%
EXPORTS = [
    ("equipotential_depth", h_eq, (nu, mu_e, omega, eps, C_eq, A1, A2, A2_minus_A1, omega_th_sq),
     "Closed-form solution of the equipotential equation (4.4); C fixes the mass."),
    ("equipotential_homogeneous", homogeneous, (nu, mu_e, omega, A1, A2),
     "W(ν) = 1/√(α(A(ν) − ω²)): h_eq = C W + P, (4.4)."),
    ("equipotential_particular", particular, (mu_e, omega, eps, A2_minus_A1, omega_th_sq),
     "P = (ω_th² − ω²)/(εα(A₂ − A₁)), constant along the body: h_eq = C W + P, (4.4)."),
    ("equipotential_depth_parts", C_eq * W_eq + P_eq, (C_eq, W_eq, P_eq), "h_eq = C W + P from its parts, (4.4)."),
    ("static_homogeneous", static_homogeneous, (nu, mu_e, omega, k, A1, A2),
     "W_k = g^{−(2k−1)/(4k)} (−b₁)^{−1/2}: the static deposit with earth-pressure factor k is W_k (C + ∫₀^ν F_k), (2.39)."),
    ("static_forcing", static_forcing, (nu, mu_e, omega, eps, k, A1, A2, omega_th_sq),
     "F_k = −b₂/(εk b₁ W_k), the integrand of the static deposit's particular part, (2.39)."),
    ("static_depth_parts", static_depth_parts, (C_eq, W_static, I_static),
     "The static deposit h = W_k (C + I_k) from its parts, I_k = ∫₀^ν F_k, (2.39)."),
    ("yield_drive", yield_drive, (h36, dh36, nu, mu_e, omega, eps, k, CURV, PRES, A1, A2, omega_th_sq),
     "The drive of (3.6) at rest per unit of the Coulomb bound's |ψ|h: b₂/b₁ + εk(h′ + c_k h) at depth h, "
     "slope h′ = dh (with the solver's curvature and pressure switches); regolith rests only where "
     "|drive| ≤ tan δ."),
    ("coulomb_limit_forcing", coulomb_limit_forcing, (nu, mu_e, omega, eps, k, tan_delta, s_lim, A1, A2, omega_th_sq),
     "F_lim = (s tan δ − b₂/b₁)/(εk W_k): the deposit at the Coulomb limit of (3.6) is W_k (C + ∫ F_lim), "
     "s = +1 where it is held against sliding towards −ν, −1 towards +ν."),
    ("equipotential_axis_parts", (axis_ratio, axis_offset), (nu, mu_e, omega, eps, A1, A2_minus_A1, omega_th_sq),
     "(R, Q) with h_eq = h₀R + Q, h₀ the depth at ν = 0: R = W/W(0), Q = P(1 − R) without cancellation, (4.4)."),
    ("equipotential_constant", C_of_h, (Hh, W_eq, P_eq),
     "The C of the equipotential through depth h at a point with parts (W, P), (4.4) solved for C."),
]
# The paper's equation and printed form beside each export (reports/derivation.md, derivation.document).
_closed_form = "(4.4), solved in closed form here: the paper solves it numerically and prints no solution"
PAPER = [
    ("equipotential_depth", _closed_form, sp.Eq(hs.diff(nu), slope_printed)),
    ("equipotential_homogeneous", "(4.4), a part of its closed-form solution (not printed)", None),
    ("equipotential_particular", "(4.4), a part of its closed-form solution (not printed)", None),
    ("equipotential_depth_parts", "(4.4), its closed-form solution from its parts (not printed)", None),
    ("static_homogeneous", "— ((2.39) at rest with k ≠ 1: the paper prints no static deposit)", None),
    ("static_forcing", "— ((2.39) at rest with k ≠ 1: the paper prints no static deposit)", None),
    ("static_depth_parts", "— ((2.39) at rest with k ≠ 1: the paper prints no static deposit)", None),
    ("yield_drive", "(3.6), its left side per unit of the bound's |ψ|h", printed_36),
    ("coulomb_limit_forcing", "— ((3.6) at equality: the paper prints no deposit at the Coulomb limit)", None),
    ("equipotential_axis_parts", "(4.4), its closed-form solution without cancellation (not printed)", None),
    ("equipotential_constant", "(4.4), the constant of its closed-form solution (not printed)", None),
]
