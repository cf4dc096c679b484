"""Basal pressure (2.33), lift-off (3.11), earth pressure (2.38), static band (3.6)–(3.10)."""

import math

import sympy as sp

from derivation import statics as S
from derivation.geometry import mu_e, nu


def test_normal_pressure_is_linear_in_depth_2_33():
    """Integrating (2.31) from the free surface gives P₁₁(μ) = −ψ(h − μ)."""
    assert sp.simplify(S.P11 + S.psi * (S.h - S.depth)) == 0


def test_printed_lift_off_velocities_are_the_roots_of_psi():
    """Both signs of (3.11) make ψ vanish."""
    assert all(S._is_root(p) for p in S.printed)


def test_cancellation_free_lift_off_pair_equals_printed_roots():
    """q/α and g^{3/2}b₁/q are the two roots of (3.11) for ω of either sign."""
    for w in (sp.Rational(7, 10), sp.Rational(-13, 10)):
        values = {S.omega: w, nu: sp.Rational(1, 3), mu_e: sp.Rational(2, 5), S.b1: sp.Rational(-9, 10)}
        got = sorted(float(e.subs(values)) for e in (S.lift_root_far, S.lift_root_near))
        printed = sorted(float(p.subs(S.root_D, sp.sqrt(S.disc)).subs(values)) for p in S.printed)
        assert got == sorted(printed) or all(math.isclose(a, b, rel_tol=1e-14) for a, b in zip(got, printed))


def test_earth_pressure_coefficients():
    """k_act (stable form) equals Savage–Hutter's printed root; Rankine at δ = 0; k = 1 for φ = δ = 0."""
    assert sp.simplify(sp.radsimp(S.k_active.subs(S.one_minus_x, 1 - S.xk) - S.k_active_printed)) == 0
    assert sp.simplify(sp.expand_trig(S.one_minus_x - (1 - S.xk))) == 0
    assert S.k_active.subs({S.phi: 0, S.delta: 0}) == 1 and S.k_passive.subs({S.phi: 0, S.delta: 0}) == 1
    # δ = φ: the two coincide at 2 sec²φ − 1.
    same = {S.delta: S.phi}
    assert sp.simplify(S.k_active.subs(same) - (2 / sp.cos(S.phi) ** 2 - 1)) == 0
    assert sp.simplify(S.k_passive.subs(same) - (2 / sp.cos(S.phi) ** 2 - 1)) == 0


def test_static_bounds_are_where_yield_criterion_is_critical():
    """On ω² = f^± the leading-order criterion |b₂| = −b₁ tan δ holds with equality."""
    for bound, sign in ((S.f_plus, -1), (S.f_minus, 1)):
        residual = (sign * S.b2_th - S.friction) * S.sqrt_g
        assert sp.simplify(sp.expand(residual.subs(S.omega**2, bound) * (S.d0 - sign * S.sc))) == 0


def test_critical_angle_conditions_are_the_stationary_points():
    """dF^±/dθ ∝ w₀ cos θ ± 2d₀ sin θ + 1; (3.10) read as sin 2ν_c solves it."""
    for name, F, sign in (("plus", S.F_plus, 1), ("minus", S.F_minus, -1)):
        numer = sp.fraction(sp.together(F.diff(S.theta)))[0]
        assert sp.expand(sp.trigsimp(sp.expand(numer - sign * 2 * S.D0 * S.stationary[name]))) == 0
        sin_c = -(sign * 2 * S.D0 + S.w0 * S.root_disc) / (4 * S.D0**2 + S.w0**2)
        cos_c = -(1 + sign * 2 * S.D0 * sin_c) / S.w0
        assert sp.simplify(sp.expand(sin_c**2 + cos_c**2 - 1)) == 0
        # and the pair satisfies the stationarity condition
        cond = S.stationary[name].subs({sp.cos(S.theta): cos_c, sp.sin(S.theta): sin_c})
        assert sp.simplify(cond) == 0


def test_earth_pressure_coefficients_have_savage_and_hutters_values():
    """Savage & Hutter (1989): φ = 30°, δ = 20° gives k_act = 0.63166, k_pass = 2.70168."""
    from regolith_ref._generated import statics

    assert round(float(statics.earth_pressure_active(math.radians(30), math.radians(20))), 5) == 0.63166
    assert round(float(statics.earth_pressure_passive(math.radians(30), math.radians(20))), 5) == 2.70168
