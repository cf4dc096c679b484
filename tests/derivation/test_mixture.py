"""The mixture flux (5.6)."""

import sympy as sp

from derivation import mixture


def test_mixture_flux_5_6():
    """Inverse grading with u₂ = ū₂(η + 2(1−η)μ/h) gives the printed (5.6)."""
    assert sp.simplify(mixture.mixture_flux.subs(mixture.on_state) - mixture.printed_56) == 0
    # η = 1 (plug flow): Φ̄ is carried with the bulk velocity.
    plug = mixture.printed_56.subs(mixture.eta, 1)
    assert sp.simplify(plug - mixture.Q3 / mixture.Q1 * (mixture.Q2 - mixture.eps * mixture.omega * mixture.Q1**2) / mixture.GG) == 0
