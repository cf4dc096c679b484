"""The paper's statements about its §3 figures 4–8 (regimes of the body), each computed and judged.

Every number comes from the public API of ``regolith_ref.Body`` (b1, b2, lift_off, static_band,
regime and the threshold properties); this module samples it, bisects its outputs and judges the
claims. Each figure's function returns a ``Finding``: the numbers and curves the report quotes or
draws (``values``) and the verdict as data. ``reports/make_regimes.py`` draws and writes them;
tests/test_regimes.py runs the checks on bodies whose answer is known (the real one, and bodies
with a deliberately wrong b₂, lift-off or band).

The landscapes keep the ellipse's area fixed while γ varies: their rates are ω·γ^{1/4}
(``Body.equal_area_rate_factor``), in units of the rate scale of the circle of equal area.
"""

from dataclasses import dataclass
import math

import numpy as np

from regolith_ref import Body

MU_E = 0.4
GAMMAS = np.linspace(0.02, 0.98, 241)  # γ grid for the landscapes, endpoints avoided
REGIME_CODES = {"pre-critical": 0, "critical": 1, "post-critical": 2, "shedding": 3}


@dataclass(frozen=True)
class Finding:
    """One figure judged: the numbers and curves of the report (``values``), whether the paper's
    statement holds, and the verdict as the report prints it."""

    figure: str
    values: dict
    holds: bool
    verdict: str


def _finding(figure, values, holds, verdict=None):
    return Finding(figure, values, bool(holds), verdict or ("reproduced" if holds else "differs (see section)"))


def bisect(pred, lo, hi, iters=60):
    """Smallest x in [lo, hi] with pred(x) true, assuming pred is false..true monotone."""
    for _ in range(iters):
        mid = 0.5 * (lo + hi)
        if pred(mid):
            hi = mid
        else:
            lo = mid
    return hi


def root(f, lo, hi, iters=80):
    """A sign change of f in [lo, hi] by bisection."""
    flo = f(lo)
    for _ in range(iters):
        mid = 0.5 * (lo + hi)
        fm = f(mid)
        if (fm > 0) == (flo > 0):
            lo, flo = mid, fm
        else:
            hi = mid
    return 0.5 * (lo + hi)


def nan_if_none(x):
    return math.nan if x is None else x


@dataclass(frozen=True)
class Landscape:
    """The bodies of a γ grid and their thresholds: ω_sh, √A₂, ω_th and the equal-area factor."""

    gammas: np.ndarray
    bodies: list
    factor: np.ndarray
    w_sh: np.ndarray
    w_sh_minor: np.ndarray
    w_th: np.ndarray


def landscape(gammas=GAMMAS, body_of=Body.from_axes_ratio):
    bodies = [body_of(float(g)) for g in gammas]
    return Landscape(gammas, bodies, np.array([b.equal_area_rate_factor for b in bodies]),
                     np.array([b.omega_sh for b in bodies]), np.array([b.omega_sh_minor for b in bodies]),
                     np.array([b.omega_th for b in bodies]))


def band_arrays(land, delta):
    """(ω⁻, ω⁺, ν_c⁻ (NaN where None), ν_c⁺) of ``Body.static_band(δ)`` over the landscape."""
    bands = [b.static_band(float(delta)) for b in land.bodies]
    return (np.array([s.omega_minus for s in bands]), np.array([s.omega_plus for s in bands]),
            np.array([nan_if_none(s.nu_c_minus) for s in bands]),
            np.array([s.nu_c_plus for s in bands]))


def agrees_to_printed_digits(ours, paper, digits):
    """Our value rounded to the paper's printed digits is the paper's."""
    return abs(round(ours, digits) - round(paper, digits)) < 0.5 * 10 ** -digits


def table(body):
    """The body μ_E = 0.4 against the paper's printed values: rows (name, ours, paper, digits,
    paper's text, agrees or None where not printed)."""
    rows = [
        ("e", body.e, 0.93, 2, "0.93"),
        ("γ", body.gamma, 0.38, 2, "0.38"),
        ("A₁", body.A1, None, None, "—"),
        ("A₂", body.A2, None, None, "—"),
        ("ω_sh = √A₁", body.omega_sh, 1.06, 2, "1.06"),
        ("√A₂ (ω_sh^minor)", body.omega_sh_minor, 2.21, 2, "≈ 2.21"),
        ("ω_th", body.omega_th, 0.66 * 1.06, 2, "≈ 0.70 (= 0.66 × 1.06, implied)"),
        ("ω_th / ω_sh", body.omega_th / body.omega_sh, 0.66, 2, "0.66"),
        ("γ^{1/4} (equal-area factor)", body.equal_area_rate_factor, None, None, "—"),
    ]
    judged = [(*row, None if row[2] is None else agrees_to_printed_digits(row[1], row[2], row[3])) for row in rows]
    return _finding("table", {"rows": judged}, all(r[5] is not False for r in judged))


def fig4a(body):
    """b₁ at the axis ends: zero at ω_sh (major) and √A₂ (minor), regions I–III."""
    w = np.linspace(0.0, 2.6, 521)
    nus = np.linspace(0.0, 2 * math.pi, 721)
    mid = 0.5 * (body.omega_sh + body.omega_sh_minor)
    v = dict(
        w=w, b1_major=np.array([float(body.b1(0.0, x)) for x in w]),
        b1_minor=np.array([float(body.b1(math.pi / 2, x)) for x in w]),
        z_major=root(lambda x: float(body.b1(0.0, x)), 0.0, 2.6),
        z_minor=root(lambda x: float(body.b1(math.pi / 2, x)), 0.0, 2.6),
        # b₁ < 0 everywhere below ω_sh: sample ν for ω just below ω_sh
        neg_below=bool(np.all(body.b1(nus, 0.999 * body.omega_sh) < 0)),
        # between ω_sh and √A2: positive near the major axis, negative at the minor axis
        mid=mid, frac_shed_mid=float(np.mean(body.b1(nus, mid) > 0)),
        pos_above=bool(np.all(body.b1(nus, 1.001 * body.omega_sh_minor) > 0)))
    ok = (abs(v["z_major"] - body.omega_sh) < 1e-9 and abs(v["z_minor"] - body.omega_sh_minor) < 1e-9
          and round(body.omega_sh, 2) == 1.06 and round(body.omega_sh_minor, 2) == 2.21
          and v["neg_below"] and v["pos_above"] and 0 < v["frac_shed_mid"] < 1)
    return _finding("4(a)", v, ok)


def fig4b(land, body_of=Body.from_axes_ratio):
    """The shedding landscape: √A₂ > √A₁, their relative gap falls with γ and vanishes as γ → 1."""
    gap = (land.w_sh_minor - land.w_sh) / land.w_sh
    probe_gap = []
    for g in [0.1, 0.5, 0.9, 0.98, 0.999, 0.999999]:
        b = body_of(g)
        probe_gap.append((g, (b.omega_sh_minor - b.omega_sh) / b.omega_sh, b.omega_sh * b.equal_area_rate_factor))
    v = dict(probe_gap=probe_gap, gap_decreasing=bool(np.all(np.diff(gap) < 0)),
             ordered=bool(np.all(land.w_sh_minor > land.w_sh)))
    return _finding("4(b)", v, v["gap_decreasing"] and v["ordered"] and probe_gap[-1][1] < 1e-4)


FIG5A_NU = (math.pi / 12, math.pi / 6, math.pi / 4, math.pi / 3, 5 * math.pi / 12)


def fig5a(body):
    """b₂ against ω at five ν of the first quadrant: every curve crosses 0 at ω_th = 0.66 ω_sh,
    b₂ > 0 below it and < 0 above it."""
    w = np.linspace(0.0, body.omega_sh, 301)
    curves, crossings, signs_ok = [], [], True
    for nu in FIG5A_NU:
        vals = np.array([float(body.b2(nu, x)) for x in w])
        curves.append(vals)
        crossings.append(root(lambda x, nu=nu: float(body.b2(nu, x)), 0.0, body.omega_sh))
        below = w < body.omega_th - 1e-6
        above = w > body.omega_th + 1e-6
        signs_ok = signs_ok and bool(np.all(vals[below] > 0)) and bool(np.all(vals[above] < 0))
    worst = max(abs(c - body.omega_th) for c in crossings)
    v = dict(w=w, curves=curves, crossings=crossings, signs_ok=signs_ok, worst=worst,
             spread=max(crossings) - min(crossings))
    ok = signs_ok and worst < 1e-9 and round(body.omega_th / body.omega_sh, 2) == 0.66 and round(body.omega_th, 2) == 0.70
    return _finding("5(a)", v, ok)


def fig5b(land):
    """The migration landscape at δ = 0: ω_th < ω_sh, and ``Body.regime`` agrees with the curves."""
    ratio = land.w_th / land.w_sh
    checks = agree = 0
    for b, wth, wsh in zip(land.bodies[::8], land.w_th[::8], land.w_sh[::8]):
        for w, want in ((0.9 * wth, "pre-critical"), (0.5 * (wth + wsh), "post-critical"), (1.05 * wsh, "shedding")):
            checks += 1
            agree += b.regime(float(w), 0.0) == want
    v = dict(ratio=ratio, ok_order=bool(np.all(ratio < 1)), checks=checks, agree=agree)
    return _finding("5(b)", v, v["ok_order"] and agree == checks)


FIG6_DELTAS = (5, 10, 20, 30)


def fig6(land, body):
    """Critical angles: as δ grows ν_c⁺ falls (towards the major axis) and ν_c⁻ rises."""
    deltas = list(FIG6_DELTAS)
    data = {d: band_arrays(land, d) for d in deltas}
    plus_pairs = plus_ok = minus_pairs = minus_ok = 0
    for d0, d1 in zip(deltas[:-1], deltas[1:]):
        p0, p1 = data[d0][3], data[d1][3]
        plus_pairs += p0.size
        plus_ok += int(np.sum(p1 < p0))
        m0, m1 = data[d0][2], data[d1][2]
        both = ~np.isnan(m0) & ~np.isnan(m1)
        minus_pairs += int(both.sum())
        minus_ok += int(np.sum(m1[both] > m0[both]))
    none_from = {}
    for d in deltas:
        nan = np.isnan(data[d][2])
        none_from[d] = land.gammas[nan.argmax()] if nan.any() else None
    bands = [(0, body.static_band(0.0))] + [(d, body.static_band(float(d))) for d in deltas]
    v = dict(deltas=deltas, data=data, plus_pairs=plus_pairs, plus_ok=plus_ok, minus_pairs=minus_pairs,
             minus_ok=minus_ok, none_from=none_from, bands=bands)
    return _finding("6", v, plus_ok == plus_pairs and minus_ok == minus_pairs)


def delta_star(gamma, body_of=Body.from_axes_ratio):
    """Smallest δ (deg) at which ω⁻ = 0 for this γ (bisection on δ; ω⁻ falls with δ)."""
    b = body_of(gamma)
    if b.static_band(0.0).omega_minus == 0.0:
        return 0.0
    return bisect(lambda d: b.static_band(d).omega_minus == 0.0, 0.0, 89.9, iters=50)


def regime_map(delta, top, cells=121, body_of=Body.from_axes_ratio):
    """``Body.regime(ω, δ)`` coded by ``REGIME_CODES`` on a cells × cells grid of (γ, ω γ^{1/4})
    ∈ [0.02, 0.98] × [0, top]: (γ's, rates, codes (rate, γ), counts per regime)."""
    gs = np.linspace(0.02, 0.98, cells)
    ys = np.linspace(0.0, top, cells)
    codes = np.empty((ys.size, gs.size))
    counts = dict.fromkeys(REGIME_CODES, 0)
    for j, g in enumerate(gs):
        body = body_of(float(g))
        f = body.equal_area_rate_factor
        for i, y in enumerate(ys):
            r = body.regime(float(y / f), delta)
            codes[i, j] = REGIME_CODES[r]
            counts[r] += 1
    return gs, ys, codes, counts


def fig7a(land, body, top=1.5, body_of=Body.from_axes_ratio):
    """Zones A, B, C and region II at δ = 20°: all present, ω⁻ ≤ ω_th ≤ ω⁺ ≤ ω_sh."""
    delta = 20.0
    wm, wp, _, _ = band_arrays(land, delta)
    gs, ys, codes, counts = regime_map(delta, top, body_of=body_of)
    has_a = wm > 0
    gamma_a_edge = None
    if has_a.any() and not has_a.all():
        gamma_a_edge = bisect(lambda g: body_of(g).static_band(delta).omega_minus == 0,
                              float(land.gammas[has_a][-1]), float(land.gammas[~has_a][0]))
    order = bool(np.all((wm <= land.w_th) & (land.w_th <= wp) & (wp <= land.w_sh)))
    v = dict(wm=wm, wp=wp, gs=gs, ys=ys, codes=codes, counts=counts, gamma_a_edge=gamma_a_edge, order=order,
             band=body.static_band(delta), delta_star_body=delta_star(body.gamma, body_of))
    return _finding("7(a)", v, order and all(counts[k] > 0 for k in REGIME_CODES))


FIG7B_DELTAS = (5, 10, 20, 30, 35, 40)
DELTA_STAR_PROBES = (1e-6, 1e-4, 1e-3, 0.01, 0.02, 0.03, 0.035, 0.04, 0.1, 0.38, 0.7)


def fig7b(land, body, body_of=Body.from_axes_ratio):
    """Zone B widens with δ; its lower boundary vanishes for δ ≳ 35° (δ*(γ) ≤ 35.5° over
    γ ∈ [0.04, 1)); at δ = 20° the equal-area band widens with γ."""
    deltas = list(FIG7B_DELTAS)
    data = {d: band_arrays(land, d) for d in deltas}
    pairs = widen = 0
    for d0, d1 in zip(deltas[:-1], deltas[1:]):
        w0 = data[d0][1] - data[d0][0]
        w1 = data[d1][1] - data[d1][0]
        pairs += w0.size
        widen += int(np.sum(w1 > w0))
    extent = [(d, land.gammas[data[d][0] > 0][-1] if np.any(data[d][0] > 0) else None) for d in deltas]
    wm20, wp20, _, _ = data[20]
    width20 = (wp20 - wm20) * land.factor

    def star(g):
        return delta_star(g, body_of)

    g_log = np.geomspace(1e-6, 0.98, 121)
    d_log = np.array([star(float(g)) for g in g_log])
    g_lin = np.linspace(0.04, 0.999, 160)
    d_lin = np.array([star(float(g)) for g in g_lin])
    dmax = float(d_lin.max())
    probes = [(g, star(g)) for g in DELTA_STAR_PROBES]
    g35 = bisect(lambda g: star(g) <= 35.0, 1e-4, 0.5, iters=40)
    # §4.3.1: at ω = 0.34 (figure 11) no significant pre-critical motion for δ > 10°.
    d_034 = bisect(lambda d: body.static_band(d).omega_minus <= 0.34, 0.0, 89.9, iters=50)
    ok_widen, ok_35 = widen == pairs, dmax <= 35.0 + 0.5
    v = dict(deltas=deltas, data=data, pairs=pairs, widen=widen, extent=extent, width20=width20,
             width_up=bool(np.all(np.diff(width20) > 0)), g_log=g_log, d_log=d_log, dmax=dmax,
             g_at_max=float(g_lin[d_lin.argmax()]),
             monotone=bool(np.all(np.diff(d_log) < 0)) and bool(np.all(np.diff(d_lin) < 0)), g35=g35, probes=probes,
             d_034=d_034, ok_widen=ok_widen, ok_35=ok_35, delta_star_body=star(body.gamma))
    holds = ok_widen and ok_35
    verdict = (f"reproduced for γ ≳ {g35:.3f} (max δ* over [0.04, 1) = {dmax:.1f}°); "
               f"flatter bodies need more friction (δ* = {probes[0][1]:.0f}° at γ = 1e-6)") if holds \
        else "differs (see section)"
    return _finding("7(b)", v, holds, verdict)


FIG8_OMEGAS = (0.0, 0.25, 0.5, 0.75, 1.0)


def fig8(body):
    """Lift-off velocities: |u_l⁻| > |u_l⁺| for ω > 0, mirror images at ω = 0, the gap growing
    with ω, no NaN below ω_sh, the smallest magnitudes at the major-axis ends."""
    nus = np.linspace(0.0, math.pi, 361)
    curves, stats, ends = [], [], True
    for w in FIG8_OMEGAS:
        um, up = body.lift_off(nus, w)
        curves.append((um, up))
        diff = np.abs(um) - np.abs(up)
        ends = ends and np.argmin(np.abs(up)) in (0, nus.size - 1) and np.argmin(np.abs(um)) in (0, nus.size - 1)
        stats.append((w, float(np.nanmin(diff)), float(np.nanmax(diff)), int(np.isnan(um).sum() + np.isnan(up).sum()),
                      float(up[0]), float(um[0]), float(up[180]), float(um[180])))
    gaps = [s[2] for s in stats]
    v = dict(nus=nus, curves=curves, stats=stats, ends=ends, nan_total=sum(s[3] for s in stats),
             pos=all(s[1] > 0 for s in stats if s[0] > 0),
             sym0=abs(stats[0][1]) < 1e-9 and abs(stats[0][2]) < 1e-9,
             grows=all(g1 > g0 for g0, g1 in zip(gaps[:-1], gaps[1:])))
    return _finding("8", v, v["pos"] and v["sym0"] and v["grows"] and v["nan_total"] == 0)
