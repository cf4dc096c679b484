"""The plain shallow-water system: speeds, Riemann invariants, the centred fan, Rankine–Hugoniot
and Stoker's middle-state equation, as exact symbolic identities."""

import sympy as sp

from derivation import shallow_water as S


def test_jacobian_eigenvalues_are_u_plus_minus_sqrt_gh():
    """det(∂F/∂q − λI) = 0 at λ = u ∓ √(gh), m = hu; and nowhere else (trace 2u, det u² − gh)."""
    roots = sp.solve(S.charpoly.subs(S.on_velocity), S.lam)
    assert {sp.simplify(r) for r in roots} == {sp.simplify(s) for s in S.speeds}


def test_primitive_flux_is_the_conserved_flux():
    """F(h, hu) = (hu, hu² + gh²/2) is (m, m²/h + gh²/2) at m = hu."""
    assert sp.simplify(sp.Matrix(S.flux_primitive).subs(S.h, S.hp) - S.flux_conserved.subs(S.on_velocity)) == sp.zeros(2, 1)


def test_riemann_invariants_are_constant_across_their_waves():
    """∇w⁺·r⁻ = 0 and ∇w⁻·r⁺ = 0, w± = u ± 2√(gh)."""
    assert sp.simplify((S.gradient(S.w_plus) * S.r_minus)[0]) == 0
    assert sp.simplify((S.gradient(S.w_minus) * S.r_plus)[0]) == 0
    assert sp.simplify((S.gradient(S.w_plus) * S.r_plus)[0]) != 0  # not vacuous


def test_centred_fan_solves_the_equations():
    """h = (2√(gh_l) − x/t)²/(9g), u = 2(√(gh_l) + x/t)/3 satisfy both PDEs for t > 0."""
    h, u, x, t, g = S.h_xt, S.u_xt, S.x, S.tp, S.g
    assert sp.simplify(h.diff(t) + (h * u).diff(x)) == 0
    assert sp.simplify((h * u).diff(t) + (h * u**2 + g * h**2 / 2).diff(x)) == 0


def test_dry_front_is_where_the_fan_depth_vanishes():
    assert sp.simplify(S.rarefaction_depth.subs(S.xi, S.dry_front_speed)) == 0
    assert sp.simplify(S.dry_front_speed - 2 * sp.sqrt(S.g * S.h_l)) == 0


def test_shock_state_satisfies_rankine_hugoniot():
    """s[h] = [hu], s[hu] = [hu² + gh²/2] with still water ahead, for every h_m > h_r."""
    on_shock = {S.s: S.shock_speed, S.u_m: S.shock_velocity}
    stronger = {S.h_m: S.h_r + S.strength}
    assert sp.simplify(S.jump_mass.subs(on_shock).subs(stronger)) == 0
    assert sp.simplify(S.jump_momentum.subs(on_shock).subs(stronger)) == 0


def test_stoker_residual_is_fan_invariant_minus_shock_velocity():
    """φ(h_m) = 2(√(gh_l) − √(gh_m)) − (h_m − h_r)√(g(h_m + h_r)/(2h_m h_r))."""
    g, hl, hr, hm = S.g, S.h_l, S.h_r, S.h_m
    printed = 2 * (sp.sqrt(g * hl) - sp.sqrt(g * hm)) - (hm - hr) * sp.sqrt(g * (hm + hr) / (2 * hm * hr))
    assert sp.simplify(S.stoker_residual - printed) == 0
