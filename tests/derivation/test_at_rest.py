"""The equipotential deposit (4.4) and its closed form."""

import sympy as sp

from derivation import at_rest
from derivation.algebra import vanishes
from derivation.geometry import mu, mu_e, nu


def test_equipotential_equation_4_4():
    """(2.39) at rest with δ = 0, k = 1, ψ = √g b₁ gives the printed slope (4.4)."""
    assert sp.simplify(at_rest.slope - at_rest.slope_printed) == 0


def test_equipotential_closed_form_solves_4_4():
    """h_eq = C/√(α(A(ν) − ω²)) + (ω_th² − ω²)/(εα(A₂ − A₁)) solves (4.4) for every C."""
    assert vanishes((at_rest.log_derivative + at_rest.coefficient).subs(mu_e, mu), mu, nu)
    assert vanishes(at_rest.forcing.subs(mu_e, mu), mu, nu)
