"""The depth-averaged tangential balance: (2.34) with the closures (2.33), (2.37), (2.38) is (2.39)."""

import sympy as sp

from derivation import closure
from derivation.geometry import nu


def test_tangential_balance_2_39_follows_from_2_34():
    """(2.34) with P₁₁(0) = −ψh, P̄₁₁ = −ψh/2, P̄₂₂ = kP̄₁₁, ū₁ of (2.37) is (2.39)."""
    assert sp.expand(closure.R234 - closure.R239) == 0


def test_depth_average_of_the_normal_velocity_2_37():
    """ū₁ = −(1/√g) ∂(√g ū₂)/∂ν h/2."""
    G = closure.G
    assert sp.simplify(closure.u1_bar + (sp.sqrt(G) * closure.uf).diff(nu) / sp.sqrt(G) * closure.hf / 2) == 0
