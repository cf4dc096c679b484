"""Effective gravity (2.6), its projections (3.2), (3.7), thresholds and the shape tensor (2.5)."""

import mpmath
import pytest
import sympy as sp
from hypothesis import given, strategies as st

from derivation import gravity as Gr
from derivation.algebra import vanishes
from derivation.geometry import mu, mu_e, nu, sqrt_g


def test_b1_matches_3_2():
    """ĝ₁·b equals the printed normal gravity (3.2)."""
    assert vanishes((Gr.b1 - Gr.b1_printed).subs(mu_e, mu), mu, nu)


def test_b2_matches_3_7():
    """ĝ₂·b equals the printed tangential gravity (3.7)."""
    assert vanishes((Gr.b2 - Gr.b2_printed).subs(mu_e, mu), mu, nu)


def test_b_is_minus_gradient_of_the_effective_potential():
    """b₂ = −(1/√g) ∂Φ/∂ν, Φ = ½[(A₁−ω²)x² + (A₂−ω²)y²]."""
    assert vanishes((Gr.b2 + Gr.potential.diff(nu) / sqrt_g).subs(mu_e, mu), mu, nu)


def test_threshold_rate_is_where_b2_vanishes_everywhere():
    """b₂ ≡ 0 ⇔ ω² = A₁cosh²μ_E − A₂sinh²μ_E, (3.8); the solver form of b₂ agrees."""
    assert sp.simplify(Gr.b2_printed.subs(Gr.omega**2, Gr.omega_th_sq_def)) == 0
    assert sp.simplify(Gr.b2_solver.subs(Gr.omega_th_sq, Gr.omega_th_sq_def) - Gr.b2_printed) == 0


def test_shedding_rates_are_where_b1_vanishes_on_the_axes():
    """b₁(ν=0) = 0 at ω² = A₁ (3.3); b₁(ν=π/2) = 0 at ω² = A₂."""
    assert sp.simplify(Gr.b1_printed.subs({nu: 0, Gr.omega: sp.sqrt(Gr.A1)})) == 0
    assert sp.simplify(Gr.b1_printed.subs({nu: sp.pi / 2, Gr.omega: sp.sqrt(Gr.A2)})) == 0


def _rel(p, q):
    return abs(p - q) / abs(q)


@given(st.floats(min_value=0.02, max_value=6.0))
def test_closed_forms_match_quadrature_of_the_defining_integrals(mu_value):
    """A₁, A₂ (R_D forms), A₂ − A₁ and ω_th² (both forms) against 50-digit quadrature."""
    with mpmath.workdps(50):
        mu_text = repr(mu_value)
        pairs = [(Gr.A1_expr, "A1"), (Gr.A2_expr, "A2"), (Gr.A1_printed, "A1"), (Gr.A2_printed, "A2"),
                 (Gr.A2_minus_A1_near_circle, "A2_minus_A1"), (Gr.A2_minus_A1_near_flat, "A2_minus_A1"),
                 (Gr.omega_th_sq_near_circle, "omega_th_sq"), (Gr.omega_th_sq_near_flat, "omega_th_sq")]
        for expr, which in pairs:
            assert _rel(Gr.mp_eval(expr, mu_text), Gr.mp_shape_integral(mu_text, which)) < mpmath.mpf("1e-35")


def test_shape_tensor_limits():
    """A circle has A₁ = A₂ = π/2 and ω_th² = π/8; both differences are positive for γ < 1."""
    with mpmath.workdps(50):
        big = "30"
        assert _rel(Gr.mp_eval(Gr.A1_expr, big), mpmath.pi / 2) < 1e-20
        assert _rel(Gr.mp_eval(Gr.A2_expr, big), mpmath.pi / 2) < 1e-20
        assert _rel(Gr.mp_eval(Gr.omega_th_sq_near_circle, big), mpmath.pi / 8) < 1e-20
        for mu_text in ("0.001", "0.4", "2"):
            assert Gr.mp_eval(Gr.A2_minus_A1_near_flat, mu_text) > 0


def test_equal_area_factor():
    """Ω in units of the equal-area circle's rate is ω γ^{1/4}."""
    assert sp.simplify(Gr.equal_area_factor - sp.tanh(mu_e) ** sp.Rational(1, 4)) == 0


@pytest.mark.parametrize("name,value", [("e", 0.93), ("gamma", 0.38)])
def test_paper_shape_numbers(name, value):
    """μ_E = 0.4: e ≈ 0.93, γ ≈ 0.38 (figure 4 caption)."""
    expr = {"e": Gr.eccentricity, "gamma": Gr.gamma}[name]
    assert round(float(Gr.mp_eval(expr, "0.4")), 2) == value
