"""Metric, Christoffel symbols and α, β of §2.3, re-proved from r(μ, ν)."""

import pytest
import sympy as sp

from derivation import geometry as G
from derivation.algebra import vanishes


def test_vanishes_rejects_false_identities():
    """The exact zero test must not accept a wrong identity (else every test below is vacuous)."""
    assert not vanishes(G.metric[0, 0] - G.g_printed - G.a, G.mu, G.nu)
    assert not vanishes(sp.sin(G.nu) ** 2 + sp.cos(G.nu) ** 2 - sp.cosh(G.mu) ** 2, G.mu, G.nu)
    assert vanishes(sp.cosh(G.mu) ** 2 - sp.sinh(G.mu) ** 2 - 1, G.mu, G.nu)


def test_metric_is_conformal_and_matches_2_12():
    """g_11 = g_22 = a²(sinh²μ + sin²ν), g_12 = 0 (2.12)."""
    assert vanishes(G.metric[0, 1], G.mu, G.nu)
    assert vanishes(G.metric[1, 0], G.mu, G.nu)
    for i in range(2):
        assert vanishes(G.metric[i, i] - G.a**2 * (sp.sinh(G.mu) ** 2 + sp.sin(G.nu) ** 2), G.mu, G.nu)


@pytest.mark.parametrize("key", sorted(G.christoffel_printed))
def test_christoffel_symbols_match_2_13(key):
    """Γ^k_ij = ∂g_i/∂x^j · g^k equals the printed (2.13) with α, β of (2.14)."""
    assert vanishes(G.christoffel[key] - G.christoffel_printed[key], G.mu, G.nu)


def test_christoffel_symbols_are_symmetric():
    """Γ^k_ij = Γ^k_ji for the coordinate basis."""
    for k in range(2):
        assert vanishes(G.christoffel[(k, 0, 1)] - G.christoffel[(k, 1, 0)], G.mu, G.nu)


def test_alpha_beta_are_derivatives_of_the_scale_factor():
    """∂√g/∂μ = α/√g and ∂√g/∂ν = β/√g, (2.14) — the identity behind (2.15)."""
    root = sp.sqrt(G.g)
    assert vanishes(root.diff(G.mu) - G.alpha_printed / root, G.mu, G.nu)
    assert vanishes(root.diff(G.nu) - G.beta_printed / root, G.mu, G.nu)
    assert sp.simplify(G.metric_g.diff(G.nu) - 2 * G.beta) == 0
