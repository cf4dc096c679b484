"""Body analysis (§3) against independent references: 50-digit quadrature of the defining
integrals, the paper's printed numbers, brute-force yield checks and symmetries."""

import math

import mpmath
import numpy as np
import pytest
from hypothesis import given, strategies as st

from derivation.gravity import mp_shape_integral
from regolith_ref import REGIMES, Body

MU_EXTREMES = [1e-6, 1e-3, 0.05, 0.4, 0.881, 0.882, 3.0, 10.0, 20.0, 50.0]


def _rel(value, exact):
    return abs(mpmath.mpf(value) - exact) / abs(exact)


def test_paper_numbers_for_mu_e_0_4():
    """e ≈ 0.93, γ ≈ 0.38, ω_sh = 1.06, √A₂ ≈ 2.21, ω_th ≈ 0.66 ω_sh ≈ 0.70 (§3, figures 4–5)."""
    body = Body(0.4)
    assert round(body.e, 2) == 0.93 and round(body.gamma, 2) == 0.38
    assert round(body.omega_sh, 2) == 1.06 and round(body.omega_sh_minor, 2) == 2.21
    assert round(body.omega_th / body.omega_sh, 2) == 0.66 and round(body.omega_th, 2) == 0.70


@pytest.mark.parametrize("mu_e", MU_EXTREMES)
def test_shape_tensor_against_quadrature_across_the_shape_range(mu_e):
    """A₁, A₂, A₂ − A₁, ω_th² to 1e-12 from near-flat (μ_E = 1e-6) to near-circle (μ_E = 50)."""
    body = Body(mu_e)
    with mpmath.workdps(50):
        text = repr(mu_e)
        for value, which in ((body.A1, "A1"), (body.A2, "A2"), (body.A2_minus_A1, "A2_minus_A1"),
                             (body.omega_th_sq, "omega_th_sq")):
            assert math.isfinite(value)
            assert _rel(value, mp_shape_integral(text, which)) <= 1e-12, which


@given(st.floats(min_value=math.log(1e-6), max_value=math.log(50.0)))
def test_shape_tensor_against_quadrature_hypothesis(log_mu):
    """Same oracle on log-uniformly drawn shapes, both sides of the form switch included."""
    mu_e = min(max(math.exp(log_mu), 1e-6), 50.0)
    body = Body(mu_e)
    with mpmath.workdps(50):
        for value, which in ((body.A2_minus_A1, "A2_minus_A1"), (body.omega_th_sq, "omega_th_sq")):
            assert _rel(value, mp_shape_integral(repr(mu_e), which)) <= 1e-12


def test_near_circle_limits():
    """γ → 1: A₁, A₂ → π/2, ω_th² → π/8, and A₂ − A₁ > 0 resolved although 1 − γ² underflows."""
    body = Body(20.0)
    assert 1.0 - body.gamma**2 == 0.0  # the naive (2.5) would divide by zero here
    assert body.A1 == pytest.approx(math.pi / 2, rel=1e-15)
    assert body.A2 == pytest.approx(math.pi / 2, rel=1e-15)
    assert body.omega_th_sq == pytest.approx(math.pi / 8, rel=1e-15)
    assert 0.0 < body.A2_minus_A1 < 1e-15


@pytest.mark.parametrize("mu_e", MU_EXTREMES)
def test_thresholds_are_ordered(mu_e):
    """ω_th < ω_sh ≤ ω_sh^minor: grains switch direction before they shed (§3.2)."""
    body = Body(mu_e)
    assert 0.0 < body.omega_th < body.omega_sh <= body.omega_sh_minor


@pytest.mark.parametrize("mu_e", MU_EXTREMES)
def test_fields_are_finite_everywhere(mu_e):
    """No NaN or inf in b₁, b₂, ψ, lift-off (below ω_sh) or the band, at any shape."""
    body = Body(mu_e)
    nu = np.linspace(0.0, 2 * np.pi, 721)
    for omega in (0.0, 0.3 * body.omega_sh, -0.9 * body.omega_sh, 2.5):
        for field in (body.b1(nu, omega), body.b2(nu, omega), body.psi(nu, omega, 0.4)):
            assert np.all(np.isfinite(field))
    for omega in (0.0, 0.5 * body.omega_sh, -0.99 * body.omega_sh):
        u_minus, u_plus = body.lift_off(nu, omega)
        assert np.all(np.isfinite(u_minus)) and np.all(np.isfinite(u_plus))
    for delta in (0.0, 1e-9, 0.01, 4.0, 45.0, 89.9):
        band = body.static_band(delta)
        assert math.isfinite(band.omega_minus) and math.isfinite(band.omega_plus)
        assert 0.0 <= band.omega_minus <= body.omega_th <= band.omega_plus <= body.omega_sh


def _violates(body, omega, delta, nu):
    """max over ν of |b₂| + b₁ tan δ: > 0 where the leading-order criterion (3.6) fails."""
    return np.max(np.abs(body.b2(nu, omega)) + body.b1(nu, omega) * math.tan(math.radians(delta)))


@pytest.mark.parametrize("mu_e", [0.05, 0.4, 1.3, 3.0])
@pytest.mark.parametrize("delta", [0.5, 4.0, 10.0, 30.0])
def test_static_band_is_the_edge_of_the_yield_criterion(mu_e, delta):
    """Just inside ω⁻ ≤ ω ≤ ω⁺ no ν yields by (3.6); just outside some ν does (brute force)."""
    body, nu = Body(mu_e), np.linspace(0.0, np.pi / 2, 400001)
    band = body.static_band(delta)
    assert _violates(body, band.omega_plus * (1 - 1e-7), delta, nu) < 0
    assert _violates(body, band.omega_plus * (1 + 1e-7), delta, nu) > 0
    if band.omega_minus > 0:
        assert _violates(body, band.omega_minus * (1 + 1e-7), delta, nu) < 0
        assert _violates(body, band.omega_minus * (1 - 1e-7), delta, nu) > 0
    else:
        assert _violates(body, 0.0, delta, nu) < 0


@pytest.mark.parametrize("delta", [1.0, 10.0, 30.0])
def test_critical_angle_is_where_yield_starts(delta):
    """Just above ω⁺ the only failing points sit at ν_c⁺ (and its mirror images), (3.10)."""
    body, nu = Body(0.4), np.linspace(0.0, np.pi / 2, 200001)
    band = body.static_band(delta)
    omega = band.omega_plus * (1 + 1e-6)
    excess = np.abs(body.b2(nu, omega)) + body.b1(nu, omega) * math.tan(math.radians(delta))
    assert abs(nu[np.argmax(excess)] - band.nu_c_plus) < 1e-3


def test_band_shrinks_continuously_to_the_threshold_as_delta_vanishes():
    """δ → 0: ω± → ω_th and ν_c± → the smooth-body limit, with no jump at δ = 0."""
    body = Body(0.4)
    smooth, tiny = body.static_band(0.0), body.static_band(1e-7)
    assert smooth.omega_minus == smooth.omega_plus == body.omega_th
    assert tiny.omega_minus == pytest.approx(body.omega_th, rel=1e-6)
    assert tiny.omega_plus == pytest.approx(body.omega_th, rel=1e-6)
    assert tiny.nu_c_plus == pytest.approx(smooth.nu_c_plus, abs=1e-6)
    assert tiny.nu_c_minus == pytest.approx(smooth.nu_c_minus, abs=1e-6)


def test_zone_b_lower_bound_vanishes_above_35_degrees():
    """Figure 7(b): ω⁻ = 0 for δ ≳ 35°. Holds for γ ≥ 0.04 (flatter bodies need more, see
    reports/regimes.md), and 35° is sharp there: at γ = 0.04 the lower bound survives 30°."""
    for gamma in np.linspace(0.04, 0.98, 48):
        assert Body.from_axes_ratio(float(gamma)).static_band(35.0).omega_minus == 0.0
    assert Body.from_axes_ratio(0.04).static_band(30.0).omega_minus > 0.0
    assert Body.from_axes_ratio(0.01).static_band(35.0).omega_minus > 0.0


@pytest.mark.parametrize("omega,delta,regime", [
    (0.34, 4.0, "pre-critical"),  # figure 11
    (0.34, 12.0, "critical"),  # "no significant motion for δ > 10° at ω = 0.34" (§4.3.1)
    (0.76, 0.1, "post-critical"),  # figure 10
    (0.99, 30.0, "post-critical"),  # figure 12(a)
    (1.05, 30.0, "post-critical"),  # figure 15(a), just below ω_sh
    (1.08, 30.0, "shedding"),  # figure 18(b)
    (2.5, 0.0, "shedding"),  # above ω_sh^minor
])
def test_regimes_of_the_paper_scenes(omega, delta, regime):
    body = Body(0.4)
    assert body.regime(omega, delta) == regime
    assert body.regime(-omega, delta) == regime


def test_smooth_body_is_critical_only_at_the_threshold():
    """δ = 0: static only at exactly ω_th (§3.2)."""
    body = Body(0.4)
    assert body.regime(body.omega_th, 0.0) == "critical"
    assert body.regime(math.nextafter(body.omega_th, 0.0), 0.0) == "pre-critical"
    assert body.regime(math.nextafter(body.omega_th, 2.0), 0.0) == "post-critical"
    assert set(REGIMES) == {"pre-critical", "critical", "post-critical", "shedding"}


@given(st.floats(min_value=0.0, max_value=2 * math.pi), st.floats(min_value=-1.0, max_value=1.0))
def test_reversing_the_spin_mirrors_the_fields(nu, omega):
    """b₁, b₂ depend on ω²; ψ(u; ω) = ψ(−u; −ω), so u_l^±(−ω) = −u_l^∓(ω)."""
    body = Body(0.4)
    assert body.b1(nu, omega) == body.b1(nu, -omega)
    assert body.b2(nu, omega) == body.b2(nu, -omega)
    u_minus, u_plus = body.lift_off(nu, omega)
    r_minus, r_plus = body.lift_off(nu, -omega)
    assert r_minus == pytest.approx(-u_plus, rel=1e-13) and r_plus == pytest.approx(-u_minus, rel=1e-13)


@given(st.floats(min_value=0.0, max_value=2 * math.pi),
       st.one_of(st.just(0.0), st.floats(min_value=1e-3, max_value=1.05)))
def test_lift_off_velocities_zero_the_basal_pressure(nu, omega):
    """ψ(u_l^±) = 0, u_l⁻ < 0 < u_l⁺ and |u_l⁻| ≥ |u_l⁺| below ω_sh (§3.3, figure 8)."""
    body = Body(0.4)
    u_minus, u_plus = body.lift_off(nu, omega)
    scale = abs(float(body.psi(nu, omega)))
    for u in (u_minus, u_plus):
        assert abs(float(body.psi(nu, omega, u))) <= 1e-12 * max(scale, 1.0) * (1 + u * u)
    assert u_minus < 0.0 < u_plus
    if omega == 0.0:  # no Coriolis force: symmetric roots
        assert abs(u_minus) == pytest.approx(abs(u_plus), rel=1e-15)
    else:
        assert abs(u_minus) > abs(u_plus)


@pytest.mark.parametrize("bad", [0.0, -1.0, float("nan"), float("inf"), 1e-7, 51.0, "0.4", True])
def test_bad_shape_is_refused_with_the_allowed_range(bad):
    with pytest.raises(ValueError, match=r"mu_e must be a finite number in \[1e-06, 50\]"):
        Body(bad)


@pytest.mark.parametrize("bad", [-0.1, 90.0, float("nan"), "4"])
def test_bad_friction_is_refused(bad):
    with pytest.raises(ValueError, match=r"delta_deg must be a number in \[0, 90\)"):
        Body(0.4).static_band(bad)


def test_from_axes_ratio():
    body = Body.from_axes_ratio(0.3799489622552249)
    assert body.mu_e == pytest.approx(0.4, rel=1e-15) and body.gamma == pytest.approx(0.3799489622552249)
    for bad in (0.0, 1.0, -0.5, float("nan")):
        with pytest.raises(ValueError, match="gamma"):
            Body.from_axes_ratio(bad)


@pytest.mark.parametrize("delta", [1.0, 4.0, 20.0])
def test_printed_3_10_is_the_sine_of_twice_the_critical_angle(delta):
    """Errata (3.10): the printed right-hand side equals sin 2ν_c^±, not ν_c^±."""
    body = Body(0.4)
    band = body.static_band(delta)
    d0 = body.alpha * math.tan(math.radians(delta))
    w0 = (2 * body.omega_th_sq - (body.A1 + body.A2)) / (body.A2 - body.A1)
    for sign, nu_c in ((1, band.nu_c_plus), (-1, band.nu_c_minus)):
        printed = -(sign * 2 * d0 + w0 * math.sqrt(4 * d0**2 + w0**2 - 1)) / (4 * d0**2 + w0**2)
        assert printed == pytest.approx(math.sin(2 * nu_c), abs=1e-12)
        assert printed != pytest.approx(nu_c, abs=1e-3)


def test_printed_3_9_as_typeset_does_not_give_the_band():
    """Errata (3.9): with ω_sh² in the numerator and ω_th² in the denominator the printed bound
    misses the band; without them it is exactly the band found by brute force above."""
    body, delta = Body(0.4), 4.0
    band = body.static_band(delta)
    d0 = body.alpha * math.tan(math.radians(delta))
    nu_c = band.nu_c_plus
    sc, a_nu = math.sin(nu_c) * math.cos(nu_c), body.A1 * math.cos(nu_c) ** 2 + body.A2 * math.sin(nu_c) ** 2
    as_printed = (body.omega_sh**2 * a_nu * d0 + body.omega_th_sq * sc) / (d0 + body.omega_th_sq * sc)
    corrected = (d0 * a_nu + body.omega_th_sq * sc) / (d0 + sc)
    assert math.sqrt(corrected) == pytest.approx(band.omega_plus, rel=1e-12)
    assert abs(math.sqrt(as_printed) - band.omega_plus) > 0.1
