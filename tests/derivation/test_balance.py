"""The depth-averaged system: (2.34) → (2.39), the conservation form (4.1)–(4.3), its
Jacobian, the equipotential (4.4) with its closed form, and the mixture flux (5.6)."""

import sympy as sp

from derivation import balance as Bl
from derivation.algebra import vanishes
from derivation.geometry import mu, mu_e, nu


def test_tangential_balance_2_39_follows_from_2_34():
    """(2.34) with P₁₁(0) = −ψh, P̄₁₁ = −ψh/2, P̄₂₂ = kP̄₁₁, ū₁ of (2.37) is (2.39)."""
    assert sp.expand(Bl.R234 - Bl.R239) == 0


def test_depth_average_of_the_normal_velocity_2_37():
    """ū₁ = −(1/√g) ∂(√g ū₂)/∂ν h/2."""
    G = Bl.G
    assert sp.simplify(Bl.u1_bar + (sp.sqrt(G) * Bl.uf).diff(nu) / sp.sqrt(G) * Bl.hf / 2) == 0


def test_mass_conservation_form_4_2_is_2_30():
    """∂q₁/∂t + ∂/∂ν[(q₂ − εωq₁²)/g] is exactly (2.30)."""
    assert sp.expand(Bl.R42 - Bl.R230) == 0


def test_momentum_conservation_form_4_3_is_g_times_2_39_plus_mass():
    """(4.3) = g·(2.39) + 2εωq₁·(2.30): equivalent exactly, not only to O(ε)."""
    assert sp.expand(sp.cancel(Bl.R43 - Bl.G * Bl.R239 - 2 * Bl.eps * Bl.omega * Bl.q1f * Bl.R230)) == 0


def test_conservation_form_is_not_equivalent_without_the_coriolis_correction():
    """Guard against a vacuous check: dropping the 2εωq₁·(2.30) term leaves a residual."""
    assert sp.expand(sp.cancel(Bl.R43 - Bl.G * Bl.R239)) != 0


def test_frozen_jacobian_eigenvalues_and_hyperbolicity():
    """gλ = q₂/q₁ − (3/2)εωq₁ ± ½√(ε²ω²q₁² − 4εkψq₁): real and distinct when ψ < 0."""
    lam, V, Q1 = Bl.lam, Bl.V, Bl.Q1
    for sgn in (1, -1):
        root = (V - sp.Rational(3, 2) * Bl.eps * Bl.omega * Q1
                + sgn * sp.sqrt(Bl.eps**2 * Bl.omega**2 * Q1**2 - 4 * Bl.eps * Bl.k * Bl.PSI * Q1) / 2) / Bl.GG
        assert sp.simplify(Bl.charpoly.subs(lam, root)) == 0
    disc = Bl.disc_frozen
    positive = {Bl.Q1: sp.Rational(3, 2), Bl.eps: sp.Rational(1, 250), Bl.k: 2, Bl.omega: 0}
    assert disc.subs({**positive, Bl.PSI: -sp.Rational(1, 10)}) > 0
    assert disc.subs({**positive, Bl.PSI: sp.Rational(1, 10)}) < 0


def test_full_jacobian_reduces_to_frozen_without_pressure():
    """With k = 0 the ψ(q) dependence drops out of the Jacobian."""
    J_full_k0 = Bl.J_full.subs(Bl.k, 0)
    J_frozen_k0 = Bl.J_frozen.subs(Bl.k, 0)
    assert sp.simplify(J_full_k0 - J_frozen_k0) == sp.zeros(2, 2)


def test_full_jacobian_eigenvalues_in_primitive_variables():
    """Half-trace and discriminant of ∂F/∂q equal the compact (h, ū₂) forms the solver uses."""
    assert sp.simplify(Bl.half_trace.subs(Bl.to_primitive) - Bl.half_trace_primitive) == 0
    assert sp.simplify(Bl.discriminant.subs(Bl.to_primitive)
                       - Bl.disc_primitive.subs(Bl.PSI, Bl.psi_primitive)) == 0
    # ψ < 0 makes the discriminant positive for any h > 0, ū₂, ω.
    sample = {Bl.Hh: sp.Rational(1, 2), Bl.Uu: -3, Bl.GG: sp.Rational(1, 5), Bl.ALPHA: sp.Rational(2, 5),
              Bl.eps: sp.Rational(1, 250), Bl.omega: sp.Rational(7, 10), Bl.k: 2, Bl.PSI: -sp.Rational(1, 100)}
    assert Bl.disc_primitive.subs(sample) > 0


def test_equipotential_equation_4_4():
    """(2.39) at rest with δ = 0, k = 1, ψ = √g b₁ gives the printed slope (4.4)."""
    assert sp.simplify(Bl.slope - Bl.slope_printed) == 0


def test_equipotential_closed_form_solves_4_4():
    """h_eq = C/√(α(A(ν) − ω²)) + (ω_th² − ω²)/(εα(A₂ − A₁)) solves (4.4) for every C."""
    assert vanishes((Bl.log_derivative + Bl.coefficient).subs(mu_e, mu), mu, nu)
    assert vanishes(Bl.forcing.subs(mu_e, mu), mu, nu)


def test_mixture_flux_5_6():
    """Inverse grading with u₂ = ū₂(η + 2(1−η)μ/h) gives the printed (5.6)."""
    assert sp.simplify(Bl.mixture_flux.subs(Bl.on_state) - Bl.printed_56) == 0
    # η = 1 (plug flow): Φ̄ is carried with the bulk velocity.
    plug = Bl.printed_56.subs(Bl.eta, 1)
    assert sp.simplify(plug - Bl.Q3 / Bl.Q1 * (Bl.Q2 - Bl.eps * Bl.omega * Bl.Q1**2) / Bl.GG) == 0
