# %% [markdown]
# # Depth-averaged balances and their conservation form (§2.5, §4, §5)
#
# From the printed tangential balance (2.34) and the closures (2.33), (2.37), (2.38) we derive
# (2.39); then show that the conservation form (4.1)–(4.3) is (2.30) and (2.39) rewritten,
# derive the flux Jacobian and its eigenvalues, the equipotential deposit (4.4) and its closed
# form, and the mixture flux (5.6).

# %%
import sympy as sp

from derivation.algebra import vanishes
from derivation.program import Program
from derivation.geometry import alpha, beta, metric_g, mu, mu_e, nu, sqrt_g
from derivation.gravity import A1, A2, b1_printed, b2_printed, b2_solver, omega, omega_th_sq, omega_th_sq_def
from derivation.special import nonzero_or_one, sign_nonzero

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
# ## Conservation form (4.1)–(4.3)
# q₁ = gh, q₂ = gh(εgωh + √g ū₂) (4.1). The mass flux is √g h ū₂ = (q₂ − εωq₁²)/g. The claim is
# exact, not only to O(ε): (4.2) is (2.30), and (4.3) = g·(2.39) + 2εωq₁·(2.30), so any smooth
# solution of one system solves the other (sgn(q₂ − εωq₁²) = sgn ū₂ where h > 0).

# %%
Q1, Q2, PSI, GG, BB = sp.symbols("q1 q2 psi g beta_", real=True)


def flux_and_source(q1, q2, g, beta_, psi, sgn):
    F1 = (q2 - eps * omega * q1**2) / g  # (4.2)
    F2 = (q2**2 / q1 - eps * omega * q2 * q1 - eps * k * psi * q1**2 / 2) / g  # (4.3)
    S_friction = sgn * q1 * psi * tan_delta
    S_curvature = beta_ / g**2 * (q2**2 - eps**2 * omega**2 * q1**4) / q1
    S_pressure = -beta_ / g**2 * eps * (k + 1) * psi * q1**2 / 2
    return F1, F2, S_friction, S_curvature, S_pressure


q1f = G * hf
q2f = G * hf * (eps * G * omega * hf + sp.sqrt(G) * uf)  # (4.1b)
F1f, F2f, Sff, Scf, Spf = flux_and_source(q1f, q2f, G, B, psif, sigma)
R42 = q1f.diff(t_) + F1f.diff(nu)
R43 = q2f.diff(t_) + F2f.diff(nu) - (Sff + sp.sqrt(G) * b2f * q1f + Scf + Spf)
assert sp.expand(R42 - R230) == 0, "(4.2) is (2.30)"
assert sp.expand(sp.cancel(R43 - G * R239 - 2 * eps * omega * q1f * R230)) == 0, "(4.3)"

# %% [markdown]
# ## Flux Jacobian and eigenvalues
# With ψ frozen (the paper's argument) the characteristic polynomial of ∂F/∂q gives
# gλ = V − (3/2)εωq₁ ± ½√(ε²ω²q₁² − 4εkψq₁), V = q₂/q₁: real and distinct when ψ < 0, so the
# system is strictly hyperbolic wherever the basal pressure is positive. ψ < 0 is sufficient,
# not necessary: the exact condition is εω²q₁ > 4kψ (reports/errata.md).
# The solver's local speeds use the full Jacobian, in which ψ depends on q through
# ū₂ = (q₂ − εωq₁²)/(√g q₁).

# %%
F1, F2, *_ = flux_and_source(Q1, Q2, GG, BB, PSI, sigma)
J_frozen = sp.Matrix([F1, F2]).jacobian([Q1, Q2])
lam = sp.Symbol("lambda")
charpoly = sp.expand((J_frozen - lam * sp.eye(2)).det() * GG**2)
V = Q2 / Q1
for sgn in (1, -1):
    root = (V - sp.Rational(3, 2) * eps * omega * Q1
            + sgn * sp.sqrt(eps**2 * omega**2 * Q1**2 - 4 * eps * k * PSI * Q1) / 2) / GG
    assert sp.simplify(charpoly.subs(lam, root)) == 0
disc_frozen = sp.expand((J_frozen.trace() ** 2 - 4 * J_frozen.det()) * GG**2)
assert sp.expand(disc_frozen - (eps**2 * omega**2 * Q1**2 - 4 * eps * k * PSI * Q1)) == 0

ALPHA, B1 = sp.symbols("alpha b1", real=True)
u_of_q = (Q2 - eps * omega * Q1**2) / (sp.sqrt(GG) * Q1)
psi_of_q = ALPHA * u_of_q**2 / GG + sp.sqrt(GG) * (B1 + 2 * omega * u_of_q)  # (2.33b)
F1q, F2q, *_ = flux_and_source(Q1, Q2, GG, BB, psi_of_q, sigma)
J_full = sp.Matrix([F1q, F2q]).jacobian([Q1, Q2])
half_trace = sp.cancel(J_full.trace() / 2)
discriminant = sp.cancel(half_trace**2 - J_full.det())
# Setting the O(ε) pressure terms to zero recovers the frozen-ψ polynomial: a consistency check.
assert sp.simplify((J_full.det() - J_frozen.det()).subs(PSI, psi_of_q).subs(k, 0)) == 0

# %% [markdown]
# In the primitive variables (h, ū₂) the full eigenvalues are compact, and far better conditioned
# than the q-polynomials:  λ± = ū₂/√g − εhc/2 ± ½√(εh(εhc² − 4kψ/g)),  c = ω(k+1) + αkū₂/g^{3/2}.
# Strictly hyperbolic when εhc² > 4kψ/g, so again whenever ψ < 0.

# %%
Hh, Uu = sp.symbols("h u", real=True)
to_primitive = {Q1: GG * Hh, Q2: GG * Hh * (eps * GG * omega * Hh + sp.sqrt(GG) * Uu)}
psi_primitive = ALPHA * Uu**2 / GG + sp.sqrt(GG) * (B1 + 2 * omega * Uu)
c_speed = omega * (k + 1) + ALPHA * k * Uu / GG ** sp.Rational(3, 2)
half_trace_primitive = Uu / sp.sqrt(GG) - eps * Hh * c_speed / 2
disc_primitive = eps * Hh * (eps * Hh * c_speed**2 - 4 * k * PSI / GG) / 4
assert sp.simplify(half_trace.subs(to_primitive) - half_trace_primitive) == 0
assert sp.simplify(discriminant.subs(to_primitive) - disc_primitive.subs(PSI, psi_primitive)) == 0

# %% [markdown]
# Evaluated as half-trace ± √disc, the root of smaller magnitude loses digits when εhc is large;
# we take the larger one, q = T/2 + sgn(T/2)√disc, and the other from the determinant, det/q
# (det = T²/4 − disc has no O(c²) term). Where q = 0 both roots vanish, and so does det.

# %%
det_primitive = (Uu**2 - eps * Hh * c_speed * Uu * sp.sqrt(GG) + eps * Hh * k * PSI) / GG
assert sp.expand(half_trace_primitive**2 - disc_primitive - det_primitive) == 0
root_large = half_trace_primitive + sign_nonzero(half_trace_primitive) * sp.sqrt(disc_primitive)
root_small = det_primitive / nonzero_or_one(root_large)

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
# ## The solver's variables: q₁ and the relative momentum m = q₂ − εωq₁²
# q₂ is not conserved (the system has sources), so nothing is lost by advancing m = g^{3/2} h ū₂
# instead: its semi-discrete equation is dm/dt = dq₂/dt − 2εωq₁ dq₁/dt, and rest is m = 0 exactly,
# with no cancellation of q₂ against εωq₁². In m and ū₂ = m/(√g q₁) the flux and curvature source
# have no 1/q₁ left; q₂ − εωq₁² never has to be formed.

# %%
M, U, Q1dot, Q2dot, TOL = sp.symbols("m u L1 L2 q1_tol", real=True)
SQRT = sp.Symbol("sqrt_g", positive=True)
F1s, F2s, Sf, Sc, Sp = flux_and_source(Q1, Q2, GG, BB, PSI, sigma)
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
# ## What the solver evaluates
# Fluxes and sources take the per-cell geometry (g, √g, α, β, b₁, b₂) as inputs, computed once per
# scene; σ is the sign of the mass flux.

# %%
SQRTG = SQRT
B2 = sp.Symbol("b2", real=True)
speeds = (sp.Min(root_large, root_small), sp.Max(root_large, root_small))
EXPORTS = [
    ("velocity_from_state", u_of_q, (Q1, Q2, GG, eps, omega),
     "Depth-averaged velocity ū₂ = (q₂ − εωq₁²)/(√g q₁), from (4.1)."),
    ("flux_mass", F1s, (Q1, Q2, GG, eps, omega), "Mass flux (q₂ − εωq₁²)/g, (4.2)."),
    ("flux_momentum", F2s, (Q1, Q2, GG, PSI, eps, omega, k), "Momentum flux of (4.3)."),
    ("source_friction", Sf, (Q1, PSI, tan_delta, sigma), "Coulomb basal friction σ q₁ ψ tan δ, (4.3)."),
    ("source_gravity", SQRTG * B2 * Q1, (Q1, SQRTG, B2), "Tangential gravity √g b₂ q₁, (4.3)."),
    ("source_curvature", Sc, (Q1, Q2, GG, BB, eps, omega),
     "Curvature source β(q₂² − ε²ω²q₁⁴)/(g²q₁), (4.3)."),
    ("source_pressure", Sp, (Q1, GG, BB, PSI, eps, k), "Pressure source −εβ(k+1)ψq₁²/(2g²), (4.3)."),
    ("wave_speeds", speeds, (Hh, Uu, GG, ALPHA, PSI, eps, omega, k),
     "Eigenvalues (λ⁻, λ⁺) of the full flux Jacobian ∂F/∂q of (4.2)–(4.3) (ψ = ψ(q)), at (h, ū₂)."),
    ("wave_speed_bound", sp.Abs(half_trace_primitive) + sp.sqrt(sp.Abs(disc_primitive)),
     (Hh, Uu, GG, ALPHA, PSI, eps, omega, k),
     "|T/2| + √|disc| ≥ max|λ±|, finite also where ψ > 0 makes the speeds complex (KT local speed)."),
    ("basal_pressure", psi_primitive, (Uu, GG, ALPHA, B1, omega),
     "Basal normal pressure factor ψ = αū²/g + √g(b₁ + 2ωū), (2.33b), from cell geometry."),
    ("hyperbolicity_discriminant", disc_frozen / GG**2, (Q1, GG, PSI, eps, omega, k),
     "Discriminant of the frozen-ψ Jacobian; > 0 ⇔ strictly hyperbolic (ψ < 0 suffices)."),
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
    ("mixture_flux", printed_56, (Q1, Q2, Q3, GG, eps, omega, eta), "Small-grain flux of (5.6)."),
    ("small_flux", small_flux_m.subs(M, GG * F1_face), (Phi, F1_face, eta),
     "Small-grain flux (5.6) from the face's mass flux F₁ = m/g and Φ̄: F₁Φ̄(1 − (1 − η)(1 − Φ̄))."),
    ("big_speed_factor", big_speed_factor, (Phi, eta),
     "Mean speed of the big grains over the bulk's, 1 + (1 − η)Φ̄ (inverse grading (5.5)): bounds every speed of §5."),
    ("flux_mass_m", flux_mass_m, (M, GG), "Mass flux of (4.2) in the relative momentum, m/g."),
    ("flux_transport_m", flux_transport_m, (U, M, Q1, SQRT, eps, omega),
     "Transport part of the momentum flux of (4.3), ū₂(m + εωq₁²)/√g."),
    ("flux_pressure_m", flux_pressure_m, (Q1, GG, PSI, eps, k), "Pressure part of the momentum flux of (4.3)."),
    ("source_curvature_m", curvature_m, (U, M, Q1, SQRT, BB, eps, omega),
     "Curvature source of (4.3) in m: βū₂(m + 2εωq₁²)/g^{3/2}."),
    ("q2_from_momentum", q2_of_m, (M, Q1, eps, omega), "q₂ = m + εωq₁², (4.1b)."),
    ("velocity_from_momentum", velocity_desingularised, (Q1, M, SQRT, TOL),
     "ū₂ = m/(√g q₁), desingularised for q₁ < q₁,tol (Kurganov & Petrova 2007)."),
    ("momentum_from_velocity", SQRT * Q1 * U, (Q1, U, SQRT), "m = √g q₁ ū₂ = g^{3/2} h ū₂, (4.1)."),
    ("mass_from_vertical_extent", SQRT * Hh, (Hh, SQRT), "q₁ = gh = √g H with H = √g h, (4.1a), (2.20)."),
    ("mass_from_depth", GG * Hh, (Hh, GG), "q₁ = gh, (4.1a)."),
    ("depth_from_mass", Q1 / GG, (Q1, GG), "h = q₁/g, (4.1a)."),
    ("vertical_extent", Q1 / SQRT, (Q1, SQRT), "H = √g h = q₁/√g, (2.20)."),
]
