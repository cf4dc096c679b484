"""The equal-area equipotential deposit: it holds the scene's mass and solves (4.4) where wet."""

import numpy as np
import pytest

from regolith_ref import Body, Scene, equipotential
from regolith_ref._generated import geometry


@pytest.mark.parametrize("omega", [0.0, 0.34, -0.76, 1.0])
def test_equipotential_holds_the_mass_and_solves_4_4(omega):
    scene = Scene(omega=omega, delta_deg=0.1, cells=4096)
    e = equipotential(scene)
    dnu = 2 * np.pi / scene.cells
    g = geometry.metric_g(e.nu, scene.mu_e)
    assert np.sum(g * e.h) * dnu == pytest.approx(e.mass, rel=1e-12)
    body = Body(scene.mu_e)
    wet = e.h > 0
    inner = wet & np.roll(wet, 1) & np.roll(wet, -1)
    slope = (np.roll(e.h, -1) - np.roll(e.h, 1)) / (2 * dnu)  # centred difference, O(Δν²)
    b1, b2 = body.b1(e.nu, omega), body.b2(e.nu, omega)
    db1 = (body.b1(e.nu + 1e-6, omega) - body.b1(e.nu - 1e-6, omega)) / 2e-6
    beta = geometry.beta(e.nu)
    rhs = -(b2 / (scene.epsilon * b1) + beta * e.h / (2 * g) + e.h / (2 * b1) * db1)  # (4.4) as printed
    assert np.max(np.abs(slope - rhs)[inner]) <= 1e-3 * np.max(np.abs(rhs[inner])) + 1e-6


@pytest.mark.parametrize("mu_e,omega", [(0.4, 0.34), (0.2467, 0.76), (2.0, 0.0)])
def test_static_balance_with_k_one_is_the_closed_form_of_4_4(mu_e, omega):
    """W_k(C + ∫₀^ν F_k) at k = 1, by quadrature, is the closed-form equipotential (4.4), to round-off."""
    scene = Scene(mu_e=mu_e, omega=omega, delta_deg=0.1, cells=256)
    closed, static = equipotential(scene), equipotential(scene, k=1.0)
    assert np.max(np.abs(static.h - closed.h)) <= 1e-12 * np.max(closed.h)
    assert static.mass == closed.mass


def test_static_balance_refuses_a_nonpositive_k():
    with pytest.raises(ValueError, match="k must be > 0"):
        equipotential(Scene(omega=0.34, cells=64), k=0.0)
