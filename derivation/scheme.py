# %% [markdown]
# # The scheme, written once: the pointwise rules of the KT solver (§4)
#
# The model's formulas come from the other notebooks (``kernels`` composes them into the face and
# cell kernels). What the solver does *with* them — limit a slope, reconstruct a face, take the
# central flux, close a face beside a resting cell, clamp by friction, combine the SSP stages,
# size a step, shed a cell, decide rest — is the scheme, and it is written here once, as pointwise
# rules: each function maps the values at one cell or one face (a neighbour's value is an
# argument of its own, ``_l``/``_r`` for the cells left and right of a face) to its results.
#
# ``python -m derivation.build`` emits both backends from these functions
# (derivation/codegen/scheme_emitter.py):
#
# - ``regolith_ref/_generated/scheme.py``, the NumPy form, called with whole arrays by
#   ``regolith_ref/numerics`` (the neighbours are the shifted arrays, ``stencils.ahead``/``behind``);
# - ``regolith_ref/_generated/scheme_numba.py``, each rule a compiled scalar function, called one
#   cell or face at a time by ``regolith_ref/backends`` (the neighbours are j ± 1).
#
# The rules are written in a small dialect that means the same on arrays and on scalars, so the two
# forms evaluate the same operations in the same order and give the same bits:
# ``numpy.where`` (on scalars a conditional expression), ``numpy.maximum``/``minimum`` (the second
# argument where both are equal, as NumPy has it, NaN propagated), ``numpy.abs``, ``numpy.clip``,
# ``numpy.isfinite``, arithmetic, and
# ``&``, ``|``, ``^``, ``~`` on booleans only (on scalars ``and``, ``or``, ``!=``, ``not``). A
# division whose denominator may vanish where its result is not taken divides by a guarded
# denominator, so that the array form raises no warning and the scalar form computes the same.
# A Python ``if`` may test only a scheme constant (θ, the stage weight), never a state value.
# The rules call the generated kernels named in ``KERNELS``.

# %%
import numpy

from regolith_ref._generated.kernels import big_speed_factor, small_flux  # the rules' kernels, for these checks

KERNELS = ("big_speed_factor", "small_flux")

# %% [markdown]
# ## Constants of the scheme
# ``STRETCHING_TOL``: the slowest stretching or compression that counts as flow, as a fraction of
# the layer's fastest speed per radian. A near-static part of a moving layer drifts by b₂ or rounding
# with |∂ū₂/∂ν| ~1e-5 of it, and k_pass picked on that drift puts ninefold pressure jumps (φ = 30°)
# into a layer that should be level, which then run away (the frictionless dam break,
# tests/solver/test_kt.py). ``LEVEL``: the constant C of a discrete equipotential is constant only to
# round-off; a difference within this fraction of C (64 ulp) is noise, and would leave a 1e-17
# residual that sets the whole layer moving (δ = 0 has no friction). ``EXCESS_MAX``: the largest
# face-mean excess (q₁⁺ + q₁⁻)/(2q₁) a well-balanced cell may have: the step answers to it, so it
# bounds how much a shoreline cell can shorten Δt; beyond it the cell falls back.
# ``COLLAPSE``: a step at or below this fraction of max(t, 1) is round-off of the time it starts
# from; a broken step is not redone at such a size (the run has blown up).

# %%
STRETCHING_TOL = 1e-2
LEVEL = 64 * 2.0**-52
EXCESS_MAX = 16.0
COLLAPSE = 1e-12


# %% [markdown]
# ## Reconstruction: limited slopes and face values (Kurganov & Tadmor 2000, (2.10))
# Δν × the slope of a cell from its backward and forward differences: the generalised minmod(θ)
# limiter, the monotonised-central limiter (van Leer 1977) as its θ = 2, or central (unlimited).
# minmod(a, (a + b)/2, b) is minmod(a, b) bit for bit (the rounded mean lies between a and b), so
# θ = 1 takes the two-argument form.

# %%
def minmod2(a, b):
    """minmod(a, b): the smaller in magnitude if both share a sign, else 0 (min/max form)."""
    return numpy.maximum(numpy.minimum(a, b), 0.0) + numpy.minimum(numpy.maximum(a, b), 0.0)


def minmod3(a, b, c):
    """minmod(a, b, c): the smallest in magnitude if all share a sign, else 0 (min/max form)."""
    return numpy.maximum(numpy.minimum(numpy.minimum(a, b), c), 0.0) + numpy.minimum(
        numpy.maximum(numpy.maximum(a, b), c), 0.0)


def limited_slope(back, fore, theta, central):
    """Δν × the limited slope of a cell from q_j − q_{j−1} and q_{j+1} − q_j: central where
    ``central``, else minmod(θ back, (back + fore)/2, θ fore) (KT 2000, (2.10))."""
    if central:
        return 0.5 * (back + fore)
    if theta == 1.0:
        return minmod2(back, fore)
    return minmod3(theta * back, 0.5 * (back + fore), theta * fore)


def face_values(w, slope):
    """w at the cell's right face (the left state of face j + ½) and at its left face (the right
    state of face j − ½), from its limited slope."""
    half = 0.5 * slope
    return w + half, w - half


def central_flux(f_l, f_r, w_l, w_r, a):
    """The KT (2000, (4.4)) face flux ½[F(q⁻) + F(q⁺)] − ½ a (w⁺ − w⁻) of any system."""
    return 0.5 * (f_l + f_r) - 0.5 * a * (w_r - w_l)


def flux_difference(H_in, H_out, dnu):
    """(H at j − ½ − H at j + ½)/Δν: the flux part of a cell's tendency, (4.2)–(4.3)."""
    return (H_in - H_out) / dnu


def momentum_balance(H_in, H_out, dnu, S):
    """The momentum tendency of (4.3) but friction: the flux difference plus the cell's source."""
    return flux_difference(H_in, H_out, dnu) + S


# %% [markdown]
# ## The earth-pressure factor from the flow's stretching (2.38)
# k_act where the flow stretches (∂ū₂/∂ν ≥ 0), k_pass where it is compressed. Only differences
# between two moving cells (m ≠ 0) count: a dry or resting neighbour has ū₂ = 0 but is not part of
# the flow. A difference below ``drift`` (``STRETCHING_TOL`` Δν max|ū₂| of the scene) is drift, not
# flow, and counts as 0. A cell sums the one-sided differences it has with moving neighbours; a face
# between two moving cells takes their difference, a face beside a non-moving cell the moving side's.

# %%
def drift(dnu, u_max):
    """Δν ∂ū₂/∂ν below which a difference is drift, not flow."""
    return STRETCHING_TOL * dnu * u_max


def moving_difference(u_l, u_r, moving_l, moving_r, tolerance):
    """Δν ∂ū₂/∂ν across a face between two moving cells (0 below the ``drift`` ``tolerance``), 0 beside a
    non-moving cell."""
    fore = u_r - u_l
    fore = numpy.where(numpy.abs(fore) <= tolerance, 0.0, fore)
    return numpy.where(moving_l & moving_r, fore, 0.0)


def cell_stretching(right, left):
    """Δν ∂ū₂/∂ν of a cell: the sum of its faces' ``moving_difference``."""
    return right + left


def face_stretching(difference, moving_l, moving_r, cell_l, cell_r):
    """Δν ∂ū₂/∂ν at a face: the difference between two moving cells, else the moving side's own."""
    return numpy.where(moving_l & moving_r, difference, numpy.where(moving_l, cell_l, cell_r))


def earth_pressure(du, k_active, k_passive):
    """k_act where the flow stretches (∂ū₂/∂ν ≥ 0), k_pass where it is compressed (2.38)."""
    return numpy.where(du >= 0.0, k_active, k_passive)


# %% [markdown]
# ## Rest, face by face: the yield criterion (3.6) across a face
# The driving force on the control volume from centre j to centre j + 1 is the centre-pressure
# difference of (4.3) over Δν plus the cells' mean source, its friction bound their mean bound. A dry
# cell (q₁ < q₁,tol) carries no momentum and feels no force, so it counts as empty (``wet_part``):
# beside it a face weighs the wet side alone. A face beside a resting cell that friction holds is
# closed: no mass crosses it and each cell feels its own side's pressure, so an admissible deposit
# stays exactly at rest. A face that friction does not hold carries the full central flux, whose
# diffusion starts the flow. A moving cell that flows into a resting one enters it upwind; a dry cell
# beside a moving one is a wet/dry front and keeps the full central flux; between two dry cells the
# face is closed.

# %%
def wet_part(x, dry):
    """x of a wet cell, 0 of a dry one."""
    return numpy.where(dry, 0.0, x)


def pressure_drive(p_l, p_r, dnu):
    """The centre-pressure difference across a face, (p̂ⱼ − p̂ⱼ₊₁)/Δν, of the cells' wet parts."""
    return (p_l - p_r) / dnu


def face_drive(pressure, S_l, S_r):
    """The driving force on the control volume between two centres: its ``pressure_drive`` plus
    the cells' mean source, ½(Sⱼ + Sⱼ₊₁), of their wet parts."""
    return pressure + 0.5 * (S_l + S_r)


def face_bound(f_l, f_r):
    """The friction bound of the control volume between two centres: ½(fⱼ + fⱼ₊₁)."""
    return 0.5 * (f_l + f_r)


def holds(drive, bound):
    """Friction holds the face's control volume: |drive| ≤ bound (3.6)."""
    return numpy.abs(drive) <= bound


def face_rule(rest_l, rest_r, dry_l, dry_r, f1_l, f1_r, holding):
    """(closed, into the left cell, into the right cell) of a face: closed beside a resting cell
    where ``holding`` (friction or balance holds it) or between two dry cells; upwind from a moving
    cell into a resting one; neither at a wet/dry front or between two moving cells."""
    front = (dry_l & ~rest_r) | (~rest_l & dry_r)
    upwind = (rest_l ^ rest_r) & ~front
    into_l = upwind & rest_l & (f1_r < 0.0)
    into_r = upwind & rest_r & (f1_l > 0.0)
    closed = (rest_l | rest_r) & ~(into_l | into_r | front) & (holding | (dry_l & dry_r))
    return closed, into_l, into_r


def resting_flux(closed, into_l, into_r, f_l, f_r, H):
    """A mass flux (H₁, H₃) with the face's rule: 0 if closed, a side's own flux if upwind."""
    return numpy.where(closed, 0.0, numpy.where(into_l, f_r, numpy.where(into_r, f_l, H)))


def resting_momentum_flux(closed, into_l, into_r, f2_l, f2_r, H2, p_l, p_r):
    """(H₂ out of the left cell, H₂ into the right cell) with the face's rule: each side's own
    pressure if closed, a side's own flux if upwind."""
    H2 = numpy.where(into_l, f2_r, numpy.where(into_r, f2_l, H2))
    return numpy.where(closed, p_l, H2), numpy.where(closed, p_r, H2)


# %% [markdown]
# ## The well-balanced option (4.4): faces through the equipotential constant C
# A difference of C at round-off level is no slope. A wet cell keeps its equilibrium faces (clipped
# at h = 0) while their mean exceeds q₁ by at most ``EXCESS_MAX``, and the step then answers to
# the excess × its speed; otherwise it falls back to q₁'s own reconstruction. A face between two
# cells reconstructed through the same C, or between such a cell and a dry one, is balanced whatever
# friction holds. A balanced cell's source is replaced by its own equilibrium's face pressures.

# %%
def level(dC, C):
    """A difference of C at round-off level (``LEVEL``)."""
    return numpy.abs(dC) <= LEVEL * numpy.abs(C)


def level_slope(dC, C):
    """The limited slope of C, 0 at round-off level."""
    return numpy.where(level(dC, C), 0.0, dC)


def balanced_faces(q1, plus, minus, d1, q1_tol):
    """(q₁ at the cell's right face, at its left face, whether the cell is balanced, the factor on
    its speed) from its equilibrium face masses and q₁'s own limited slope d1."""
    plus, minus = numpy.maximum(plus, 0.0), numpy.maximum(minus, 0.0)
    wet = q1 > q1_tol
    excess = numpy.where(wet, (plus + minus) / numpy.where(wet, 2.0 * q1, 1.0), 1.0)
    use = wet & (excess <= EXCESS_MAX)
    return (numpy.where(use, plus, q1 + 0.5 * d1), numpy.where(use, minus, q1 - 0.5 * d1), use,
            numpy.where(use, numpy.maximum(excess, 1.0), 1.0))


def level_face(C_l, C_r, use_l, use_r, dry_l, dry_r):
    """A face the equipotential balances: between two balanced cells of the same C, or at a
    shoreline, between a balanced cell and a dry one."""
    return (use_l & use_r & level(C_r - C_l, C_l)) | (use_l & dry_r) | (dry_l & use_r)


def excess_speed(excess, a_l, a_r):
    """The speed a balanced cell answers to: its excess × the faster of its faces."""
    return excess * numpy.maximum(a_r, a_l)


def balanced_source(S, S_rest, p_plus, p_minus, dnu, use):
    """S − S(m = 0, k = 1) + [p(C, ν_{j+½}) − p(C, ν_{j−½})]/Δν in a balanced cell, S elsewhere."""
    return numpy.where(use, (S - S_rest) + (p_plus - p_minus) / dnu, S)


# %% [markdown]
# ## Binary mixtures (§5): the small grains through the same faces
# Φ̄ is reconstructed, not q₃: its slope clipped to min(Φ̄, 1 − Φ̄) and shared between the two
# faces in proportion to the other face's mass, so Φ̄^± ∈ [0, 1] and q₃'s faces average to the
# cell's q₃ whenever q₁'s do. Where both species are present the local speed bounds the big
# grains' |v|(1 + (1 − η)Φ̄) (derivation/mixture.py); a species alone moves with the bulk.

# %%
def small_fraction(q1, q3):
    """Φ̄ = q₃/q₁ (5.4); 0 in empty cells."""
    full = q1 > 0.0
    return numpy.where(full, q3 / numpy.where(full, q1, 1.0), 0.0)


def face_fractions(phi, d_phi, q1_minus, q1_plus):
    """(Φ̄⁻, Φ̄⁺) at the cell's left and right face from Φ̄, its limited slope and the cell's own
    face masses q₁^∓: in [0, 1], q₃ conserved by the reconstruction (the clip only absorbs
    rounding)."""
    bound = numpy.minimum(phi, 1.0 - phi)
    d = numpy.clip(d_phi, -bound, bound)
    total = q1_minus + q1_plus
    empty = total <= 0.0
    share = numpy.where(empty, 0.0, 1.0 / numpy.where(empty, 1.0, total))
    w_minus = numpy.where(empty, 0.5, q1_minus * share)
    w_plus = numpy.where(empty, 0.5, q1_plus * share)
    return numpy.clip(phi - d * w_plus, 0.0, 1.0), numpy.clip(phi + d * w_minus, 0.0, 1.0)


def species(phi_f, q1_f, f1, v_f, eta):
    """At a face side: q₃ = q₁Φ̄, the small-grain flux F₃ of (5.6), and the big grains' speed
    where both species are present (0 where one is alone)."""
    both = (phi_f > 0.0) & (phi_f < 1.0)
    return (q1_f * phi_f, small_flux(phi_f, f1, eta),
            numpy.where(both, numpy.abs(v_f) * big_speed_factor(phi_f, eta), 0.0))


# %% [markdown]
# ## A stage: Euler sub-step, friction clamp (2.7)–(2.8), Shu–Osher combination
# Within a sub-step of length τ the friction impulse is at most τf: it reduces |m| and never
# reverses it, and a resting cell whose driving impulse does not exceed τf stays exactly at rest.
# A cell friction stops is exactly 0, and the combination q⁽ⁱ⁾ = a q⁽⁰⁾ + (1 − a)(Euler step) keeps
# it 0 rather than average it with its moving past. A dry cell (q₁ < q₁,tol) carries no momentum.

# %%
def clamp(m_star, impulse):
    """m after friction: m* − sgn(m*)τf where friction loses, exactly 0 where it holds."""
    return m_star - numpy.clip(m_star, -impulse, impulse)


def euler_mass(q1, L1, tau):
    """q₁ + τ L₁."""
    return q1 + tau * L1


def euler_momentum(m, R, friction, tau):
    """m + τR, clamped by the friction impulse τf."""
    return clamp(m + tau * R, tau * friction)


def stage_mass(a, q1_0, q1_euler):
    """The stage's q₁: a q₁⁽⁰⁾ + (1 − a) q₁ᴱ (the Euler step itself where a = 0)."""
    if a == 0.0:
        return q1_euler
    return a * q1_0 + (1.0 - a) * q1_euler


def stage_momentum(a, m_0, m_euler, q1, q1_tol):
    """The stage's m: 0 where friction stopped the cell or the cell is dry, else a m⁽⁰⁾ + (1 − a) mᴱ."""
    if a != 0.0:
        m_euler = numpy.where(m_euler == 0.0, 0.0, a * m_0 + (1.0 - a) * m_euler)
    return numpy.where(q1 < q1_tol, 0.0, m_euler)


def stage_small(a, q3_0, q3, L3, tau):
    """The stage's q₃: a q₃⁽⁰⁾ + (1 − a)(q₃ + τ L₃)."""
    return a * q3_0 + (1.0 - a) * (q3 + tau * L3)


# %% [markdown]
# ## Step size, shedding, rest
# Δt = cfl Δν/a from the local speeds, cut to land on the scene's end, which a step then reaches
# exactly; where a later stage breaks the positivity bound τa ≤ Δν/2, the step is redone with the
# τ that stage's speed allows, unless that speed is not finite or τ has collapsed. A cell whose basal pressure
# would be negative (ψ ≥ 0) with mass in it sheds (§3.1, §3.3). A scene is at rest where every cell
# is (m = 0) and held: L₁ = 0 and the driving |R| within the friction bound, or dry.

# %%
def step_size(cfl, dnu, speed, remaining):
    """τ = cfl Δν/a (∞ where nothing moves), at most ``remaining``."""
    moves = speed > 0.0
    return numpy.minimum(numpy.where(moves, cfl * dnu / numpy.where(moves, speed, 1.0), numpy.inf), remaining)


def finite(x):
    """x is neither ±∞ nor NaN: a speed a step may be sized by (else the run has blown up)."""
    return numpy.isfinite(x)


def stage_kept(tau, stage_speed, bound):
    """A step stands where every later stage keeps τa within the positivity bound (a NaN speed
    breaks it)."""
    return tau * stage_speed <= bound


def redo_size(cfl, dnu, stage_speed):
    """A broken step is redone with τ = cfl Δν/a of the stage that broke the bound."""
    return cfl * dnu / stage_speed


def step_lost(stage_speed, tau, t):
    """A broken step cannot be redone: the speed that broke it is not finite, or τ has collapsed to
    the round-off of t (τ ≤ COLLAPSE max(t, 1)): a blow-up, not a stiff moment."""
    return ~(finite(stage_speed) & (tau > COLLAPSE * numpy.maximum(t, 1.0)))


def runs_over(steps, remaining, tau, max_steps):
    """Held to the scene's end at this step size, the run would take more than ``max_steps``
    steps (τ = 0: it would never end); the step-collapse guard counts such steps in a row."""
    moves = tau > 0.0
    return steps + numpy.where(moves, remaining / numpy.where(moves, tau, 1.0), numpy.inf) > max_steps


def advanced_time(t, tau, t_end):
    """t + τ, landing exactly on t_end when the step reaches it."""
    return numpy.where(tau >= t_end - t, t_end, t + tau)


def moving_mass(q1, m):
    """q₁ of a moving cell (m ≠ 0), 0 of a resting one: summed, the mass that moves."""
    return numpy.where(m != 0.0, q1, 0.0)


def drained(q1):
    """A stage left the cell with negative mass: only a source can (the scheme keeps q₁ ≥ 0 under
    its CFL bound), and such a step is refused, not clamped."""
    return q1 < 0.0


def lifts_off(psi, q1):
    """A cell sheds: ψ ≥ 0 with q₁ > 0."""
    return (psi >= 0.0) & (q1 > 0.0)


def held(L1, R, friction, q1, q1_tol):
    """A resting cell stays at rest: L₁ = 0, and |R| ≤ f or the cell is dry."""
    return (L1 == 0.0) & ((numpy.abs(R) <= friction) | (q1 < q1_tol))


# %% [markdown]
# ## Checks
# The rules on arrays agree with their definitions at sample values.

# %%
_x = numpy.array([-2.0, -0.5, 0.0, 0.5, 2.0])
assert numpy.array_equal(minmod2(_x, _x[::-1]), numpy.array([0.0, 0.0, 0.0, 0.0, 0.0]))
assert numpy.array_equal(minmod2(_x, 2 * _x), _x)
assert numpy.array_equal(minmod3(2.0 * _x, 0.5 * (_x + 3 * _x), 2.0 * 3 * _x), 2.0 * _x)
assert all(limited_slope(a, b, 1.0, False) == minmod3(a, 0.5 * (a + b), b) for a in _x for b in _x)
assert numpy.array_equal(central_flux(_x, _x, _x, _x, 3.0), _x)  # consistency: H(q, q) = F(q)
assert numpy.array_equal(clamp(_x, 1.0), numpy.array([-1.0, 0.0, 0.0, 0.0, 1.0]))  # never reversed
assert numpy.array_equal(numpy.sign(clamp(_x, 0.25)), numpy.sign(_x))
_closed, _into_l, _into_r = face_rule(numpy.array([True, True, False]), numpy.array([True, False, False]),
                                      numpy.array([False] * 3), numpy.array([False] * 3),
                                      numpy.array([1.0, 1.0, 1.0]), numpy.array([-1.0, -1.0, -1.0]),
                                      numpy.array([True, False, True]))
assert _closed.tolist() == [True, False, False] and _into_l.tolist() == [False, True, False]
assert not _into_r.any()
# a step stands within the bound and not beyond it, nor on a NaN speed; it is lost on a non-finite
# speed or a τ at the round-off of max(t, 1); the collapse guard counts a step held to t_end past max_steps
assert stage_kept(0.5, 1.0, 0.5) and not stage_kept(0.5, 1.0 + 1e-15, 0.5) and not stage_kept(1.0, numpy.nan, 1.0)
assert step_lost(numpy.inf, 1.0, 0.0) and step_lost(numpy.nan, 1.0, 0.0) and not step_lost(1e300, 1.0, 0.0)
assert step_lost(1.0, 1e-12, 0.5) and not step_lost(1.0, 2e-12, 0.5)
assert step_lost(1.0, 1e-9, 1e3) and not step_lost(1.0, 2e-9, 1e3)
assert runs_over(6, 1.0, 0.2, 10) and not runs_over(5, 1.0, 0.2, 10) and runs_over(0, 1.0, 0.0, 10)
