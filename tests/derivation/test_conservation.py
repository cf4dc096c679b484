"""The conservation form (4.1)–(4.3) and its flux Jacobian, in conserved and primitive variables."""

import sympy as sp

from derivation import conservation


def test_mass_conservation_form_4_2_is_2_30():
    """∂q₁/∂t + ∂/∂ν[(q₂ − εωq₁²)/g] is exactly (2.30)."""
    assert sp.expand(conservation.R42 - conservation.R230) == 0


def test_momentum_conservation_form_4_3_is_g_times_2_39_plus_mass():
    """(4.3) = g·(2.39) + 2εωq₁·(2.30): equivalent exactly, not only to O(ε)."""
    assert sp.expand(sp.cancel(conservation.R43 - conservation.G * conservation.R239 - 2 * conservation.eps * conservation.omega * conservation.q1f * conservation.R230)) == 0


def test_conservation_form_is_not_equivalent_without_the_coriolis_correction():
    """Guard against a vacuous check: dropping the 2εωq₁·(2.30) term leaves a residual."""
    assert sp.expand(sp.cancel(conservation.R43 - conservation.G * conservation.R239)) != 0


def test_frozen_jacobian_eigenvalues_and_hyperbolicity():
    """gλ = q₂/q₁ − (3/2)εωq₁ ± ½√(ε²ω²q₁² − 4εkψq₁): real and distinct when ψ < 0."""
    lam, V, Q1 = conservation.lam, conservation.V, conservation.Q1
    for sgn in (1, -1):
        root = (V - sp.Rational(3, 2) * conservation.eps * conservation.omega * Q1
                + sgn * sp.sqrt(conservation.eps**2 * conservation.omega**2 * Q1**2 - 4 * conservation.eps * conservation.k * conservation.PSI * Q1) / 2) / conservation.GG
        assert sp.simplify(conservation.charpoly.subs(lam, root)) == 0
    disc = conservation.disc_frozen
    positive = {conservation.Q1: sp.Rational(3, 2), conservation.eps: sp.Rational(1, 250), conservation.k: 2, conservation.omega: 0}
    assert disc.subs({**positive, conservation.PSI: -sp.Rational(1, 10)}) > 0
    assert disc.subs({**positive, conservation.PSI: sp.Rational(1, 10)}) < 0


def test_full_jacobian_reduces_to_frozen_without_pressure():
    """With k = 0 the ψ(q) dependence drops out of the Jacobian."""
    J_full_k0 = conservation.J_full.subs(conservation.k, 0)
    J_frozen_k0 = conservation.J_frozen.subs(conservation.k, 0)
    assert sp.simplify(J_full_k0 - J_frozen_k0) == sp.zeros(2, 2)


def test_full_jacobian_eigenvalues_in_primitive_variables():
    """Half-trace and discriminant of ∂F/∂q equal the compact (h, ū₂) forms the solver uses."""
    assert sp.simplify(conservation.half_trace.subs(conservation.to_primitive) - conservation.half_trace_primitive) == 0
    assert sp.simplify(conservation.discriminant.subs(conservation.to_primitive)
                       - conservation.disc_primitive.subs(conservation.PSI, conservation.psi_primitive)) == 0
    # ψ < 0 makes the discriminant positive for any h > 0, ū₂, ω.
    sample = {conservation.Hh: sp.Rational(1, 2), conservation.Uu: -3, conservation.GG: sp.Rational(1, 5), conservation.ALPHA: sp.Rational(2, 5),
              conservation.eps: sp.Rational(1, 250), conservation.omega: sp.Rational(7, 10), conservation.k: 2, conservation.PSI: -sp.Rational(1, 100)}
    assert conservation.disc_primitive.subs(sample) > 0
