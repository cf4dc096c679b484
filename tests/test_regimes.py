"""The §3 regime checks (verification/regimes.py) on bodies whose answer is known: the real body
(the paper's statements hold) and bodies with one property deliberately wrong (they must not)."""

import math

import numpy as np
import pytest

from regolith_ref import Body
from verification import regimes


class Altered:
    """A body with some attributes or methods replaced, the rest the real body's."""

    def __init__(self, body, **replaced):
        self._body, self._replaced = body, replaced

    def __getattr__(self, name):
        return self._replaced[name] if name in self._replaced else getattr(self._body, name)


SMALL = np.linspace(0.1, 0.9, 9)


def test_bisection_and_root_find_known_values():
    assert regimes.bisect(lambda x: x >= 0.3, 0.0, 1.0) == pytest.approx(0.3, abs=1e-15)
    assert regimes.root(lambda x: x * x - 2.0, 0.0, 2.0) == pytest.approx(math.sqrt(2.0), abs=1e-15)


def test_printed_digits():
    assert regimes.agrees_to_printed_digits(1.0649, 1.06, 2)
    assert not regimes.agrees_to_printed_digits(1.0651, 1.06, 2)


def test_the_table_reproduces_the_printed_values_and_fails_on_a_wrong_omega_sh():
    body = Body(regimes.MU_E)
    assert regimes.table(body).holds
    wrong = regimes.table(Altered(body, omega_sh=1.10))
    assert not wrong.holds and [r[5] for r in wrong.values["rows"] if r[0].startswith("ω_sh")] == [False]


def test_figure_4a_zeros_of_b1_are_the_shedding_rates():
    body = Body(regimes.MU_E)
    found = regimes.fig4a(body)
    assert found.holds and found.verdict == "reproduced"
    assert found.values["z_major"] == pytest.approx(body.omega_sh, abs=1e-12)
    assert found.values["z_minor"] == pytest.approx(body.omega_sh_minor, abs=1e-12)
    shifted = Altered(body, b1=lambda nu, omega: body.b1(nu, omega) + 0.01)
    assert not regimes.fig4a(shifted).holds


def test_figure_4b_the_two_shedding_rates_merge_as_gamma_goes_to_one():
    assert regimes.fig4b(regimes.landscape(SMALL)).holds

    def constant_gap(g):
        b = Body.from_axes_ratio(g)
        return Altered(b, omega_sh_minor=1.5 * b.omega_sh)

    assert not regimes.fig4b(regimes.landscape(SMALL, constant_gap), constant_gap).holds


def test_figure_5a_b2_vanishes_at_omega_th_at_every_nu():
    body = Body(regimes.MU_E)
    found = regimes.fig5a(body)
    assert found.holds and np.allclose(found.values["crossings"], body.omega_th, rtol=0, atol=1e-9)
    assert not regimes.fig5a(Altered(body, b2=lambda nu, omega: body.b2(nu, omega) + 1e-3)).holds


def test_figure_5b_regime_agrees_with_the_threshold_curves():
    found = regimes.fig5b(regimes.landscape(SMALL))
    assert found.holds and found.values["agree"] == found.values["checks"] == 6

    def always_critical(g):
        return Altered(Body.from_axes_ratio(g), regime=lambda omega, delta: "critical")

    assert not regimes.fig5b(regimes.landscape(SMALL, always_critical)).holds


def test_figure_6_critical_angles_move_apart_with_delta():
    found = regimes.fig6(regimes.landscape(SMALL), Body(regimes.MU_E))
    assert found.holds and found.values["plus_ok"] == found.values["plus_pairs"] == 3 * SMALL.size


def test_delta_star_is_where_the_lower_bound_first_vanishes():
    gamma = Body(regimes.MU_E).gamma
    star = regimes.delta_star(gamma)
    band = Body.from_axes_ratio(gamma).static_band
    assert band(star).omega_minus == 0.0 and band(star - 1e-6).omega_minus > 0.0 and 0.0 < star < 35.0


def test_figures_7a_and_7b_on_the_papers_grid():
    land, body = regimes.landscape(), Body(regimes.MU_E)
    zones = regimes.fig7a(land, body)
    assert zones.holds and all(n > 0 for n in zones.values["counts"].values())
    band = regimes.fig7b(land, body)
    assert band.holds and band.verdict.startswith("reproduced for γ ≳ 0.037")
    assert band.values["dmax"] <= 35.5 < band.values["probes"][0][1]


def test_figure_7b_fails_where_the_band_does_not_widen_with_delta():
    def fixed_band(g):
        b = Body.from_axes_ratio(g)
        return Altered(b, static_band=lambda delta: b.static_band(20.0))

    found = regimes.fig7b(regimes.landscape(SMALL, fixed_band), Body(regimes.MU_E), fixed_band)
    assert not found.holds and found.values["widen"] == 0 and found.verdict == "differs (see section)"


def test_figure_8_retrograde_lift_off_is_faster_and_a_mirror_is_not():
    body = Body(regimes.MU_E)
    assert regimes.fig8(body).holds

    def mirrored(nu, omega):
        _, up = body.lift_off(nu, omega)
        return -up, up

    assert not regimes.fig8(Altered(body, lift_off=mirrored)).holds
