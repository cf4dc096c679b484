"""The paper's statements about its figures 10–18 (§4), each as a check on our results.

Every function takes results (``regolith_ref.Result``, or a dict of them keyed by the swept
value) and returns ``Verdict``s: the claim as the paper words it, our measured evidence, and
whether it holds. ``reports/make_paper.py`` prints them; ``tests/test_paper.py`` runs the same
checks on CI-sized scenes. Prograde is +ν (ω > 0): the flow from ν = 0 towards π/2 and from π
towards 3π/2 is prograde, the flow from π towards π/2 retrograde.

A *dune* is a crest with prominence ≥ ``DUNE_PROMINENCE`` times the tallest crest of the
profile (``regolith_ref.deposits``): the base layer's ripples and jagged flanks are not dunes.
"""

from dataclasses import dataclass
import math

import numpy as np

from regolith_ref._generated import balance
from regolith_ref.body import Body
from regolith_ref.deposits import arc_distance, arc_mass, dunes, nearest
from regolith_ref.initial import vertical_extent
from regolith_ref.zones import zones

PI = math.pi
DUNE_PROMINENCE = 0.2
MOTION = 0.01  # "no significant motion": less than 1 % of the mass displaced


@dataclass(frozen=True)
class Verdict:
    figure: str
    claim: str
    evidence: str
    holds: bool


def profile_dunes(nu, H):
    return dunes(nu, H, DUNE_PROMINENCE * float(np.max(H)))


def initial_H(result):
    """H(ν) of the scene's initial layer (a result need not keep a t = 0 snapshot)."""
    return vertical_extent(result.scene, result.nu)


def initial_q1(result):
    return balance.mass_from_vertical_extent(initial_H(result), Body(result.scene.mu_e).sqrt_g(result.nu))


def displaced_fraction(result):
    """½ Σ|q₁(t_end) − q₁(0)| / Σ q₁(0): the share of the mass that moved (or left)."""
    q0, q = initial_q1(result), result.q1[-1]
    return float(0.5 * np.abs(q - q0).sum() / q0.sum())


def fig11a(result):
    nu, H = result.nu, result.H
    crest = nearest(profile_dunes(nu, H[-1]), PI / 2)
    k = int(np.argmin(np.abs(result.t - 4.0)))
    pro = float(H[k][(nu > 0) & (nu < PI / 2)].max())
    retro = float(H[k][(nu > PI / 2) & (nu < PI)].max())
    m_pro = arc_mass(nu, result.q1[-1], 0.0, PI / 2)
    m_retro = arc_mass(nu, result.q1[-1], PI / 2, PI)
    return [
        Verdict("11(a)", "a uniform layer gathers into a dune at the minor axis",
                f"final crest at ν = {crest.nu:.3f} (π/2 = {PI / 2:.3f}), H = {crest.height:.2f}",
                abs(arc_distance(crest.nu, PI / 2)) < 0.05),
        Verdict("11(a)", "wavefronts on the prograde side (0 < ν < π/2) are higher than on the retrograde side",
                f"t = {result.t[k]:g}: front H = {pro:.2f} prograde vs {retro:.2f} retrograde", pro > retro),
        Verdict("11(a)", "so the prograde side of the final dune holds more mass",
                f"final mass {m_pro:.4f} on (0, π/2) vs {m_retro:.4f} on (π/2, π)", m_pro > m_retro),
    ]


def fig11b(by_delta):
    """``by_delta``: final deposits at ω = 0.34 keyed by δ = φ (degrees)."""
    quiet = {d: displaced_fraction(r) for d, r in by_delta.items() if d > 10}
    two = by_delta[8.0]
    crests = [d for d in profile_dunes(two.nu, two.H[-1]) if 0 < d.nu < PI and d.height > initial_H(two).max()]
    hmax = {d: float(r.H[-1].max()) for d, r in by_delta.items()}
    low = [d for d in (0.0, 2.0) if d in hmax]
    return [
        Verdict("11(b)", "no significant regolith motion for δ > 10°",
                ", ".join(f"δ = {d:g}°: {f:.2%} displaced" for d, f in quiet.items()),
                all(f < MOTION for f in quiet.values())),
        Verdict("11(b)", "higher friction stops the wavefronts earlier: two dunes per quadrant pair (δ = 8°)",
                f"δ = 8°: {len(crests)} dunes above the initial layer on (0, π) at ν = " + ", ".join(f"{d.nu:.2f}" for d in crests),
                len(crests) == 2),
        Verdict("11(b)", "the δ = 4° deposit piles higher than δ = 2° or 0°",
                ", ".join(f"H_max(δ = {d:g}°) = {hmax[d]:.2f}" for d in sorted(hmax) if d <= 4),
                all(hmax[4.0] > hmax[d] for d in low)),
    ]


def fig12a(result):
    s = result.summary
    crests = profile_dunes(result.nu, result.H[-1])
    at_pi = nearest(crests, PI)
    at_0 = nearest(crests, 0.0)
    return [
        Verdict("12(a)", "one dune at each end of the major axis",
                f"crests nearest π and 0 at ν = {at_pi.nu:.3f}, {at_0.nu:.3f}; {len(crests)} dunes in all",
                len(crests) == 2 and abs(arc_distance(at_pi.nu, PI)) < 0.2 and abs(arc_distance(at_0.nu, 0)) < 0.2),
        Verdict("12(a)", "shedding happens more on the prograde side",
                f"shed {s['mass_shed_prograde'] / s['mass_initial']:.2%} prograde, "
                f"{s['mass_shed_retrograde'] / s['mass_initial']:.2%} retrograde",
                s["mass_shed_prograde"] > s["mass_shed_retrograde"]),
    ]


def major_axis_dune(result, window=0.5):
    """The tallest dune within ``window`` of ν = π that tops the initial layer, or None."""
    near = [d for d in profile_dunes(result.nu, result.H[-1])
            if abs(arc_distance(d.nu, PI)) <= window and d.height > initial_H(result).max()]
    return max(near, key=lambda d: d.height, default=None)


def fig12b(by_omega, omega_sh):
    """``by_omega``: final deposits at δ = 30° keyed by ω."""
    crest = {w: major_axis_dune(r) for w, r in by_omega.items()}
    below = sorted(w for w in crest if w < omega_sh)
    heights = [crest[w].height if crest[w] else 0.0 for w in below]
    top = int(np.argmax(heights))
    shift = {w: arc_distance(PI, crest[w].nu) for w in (0.99, 1.04) if crest.get(w)}
    above = {w: crest[w] for w in crest if w > omega_sh}
    return [
        Verdict("12(b)", "the major-axis dune first grows with ω, then shrinks once shedding sets in",
                ", ".join(f"ω = {w:g}: {h:.2f}" for w, h in zip(below, heights)),
                0 < top < len(below) - 1),
        Verdict("12(b)", "at ω = 0.99 the dune sits at ν > π",
                f"crest − π = {shift.get(0.99, float('nan')):+.3f}", shift.get(0.99, -1.0) > 0),
        Verdict("12(b)", "at ω = 1.04 the dune shifts back to the major axis",
                f"crest − π = {shift.get(1.04, float('nan')):+.3f} (vs {shift.get(0.99, float('nan')):+.3f} at 0.99)",
                1.04 in shift and 0.99 in shift and abs(shift[1.04]) < abs(shift[0.99])),
        Verdict("12(b)", f"no dune at the major axis for ω > ω_sh = {omega_sh:.3f}",
                ", ".join(f"ω = {w:g}: {'none' if c is None else f'H = {c.height:.2f}'}" for w, c in above.items()),
                bool(above) and all(c is None for c in above.values())),
    ]


def fig13(table, omega_sh):
    """``table[(δ, ω)] = (shed_fraction, H_max of the major-axis dune or None)``."""
    deltas = sorted({d for d, _ in table})
    omegas = sorted({w for _, w in table})
    shed = {d: [table[d, w][0] for w in omegas] for d in deltas}
    grows = all(np.all(np.diff(shed[d]) >= -1e-12) for d in deltas)
    falls = [w for k, w in enumerate(omegas) if any(shed[a][k] < shed[b][k] - 1e-12 for a, b in zip(deltas, deltas[1:]))]
    top = max(shed[d][-1] for d in deltas)
    low_w = [w for w in omegas if 0.8 < w <= 0.95]
    def hm(d, w):
        return table[d, w][1] or 0.0
    low_friction_taller = [w for w in low_w if hm(deltas[0], w) > hm(deltas[-1], w)]
    high_w = [w for w in omegas if 1.0 <= w < omega_sh]
    high_friction_taller = [w for w in high_w if hm(deltas[-1], w) > hm(deltas[0], w)]
    beyond = [(d, w) for d, w in table if w > omega_sh and table[d, w][1] is not None]
    return [
        Verdict("13(a)", "the shed fraction grows with ω (every δ)",
                "; ".join(f"δ = {d:g}°: " + ", ".join(f"{x:.2f}" for x in shed[d]) for d in deltas), grows),
        Verdict("13(a)", "shedding falls as δ rises",
                "ω where a higher δ sheds more: " + (", ".join(f"{w:g}" for w in falls) or "none"), not falls),
        Verdict("13(a)", "not all mass is shed even for ω > ω_sh",
                f"largest shed fraction {top:.2%} at ω = {omegas[-1]:g}", top < 1.0),
        Verdict("13(b)", "for 0.8 < ω ≲ 1.0 the least friction builds the tallest dune",
                f"H_max(δ = {deltas[0]:g}°) > H_max(δ = {deltas[-1]:g}°) at ω = "
                + (", ".join(f"{w:g}" for w in low_friction_taller) or "none") + f" of {', '.join(f'{w:g}' for w in low_w)}",
                len(low_friction_taller) == len(low_w)),
        Verdict("13(b)", "for ω ≳ 1.0 higher friction builds taller dunes",
                f"H_max(δ = {deltas[-1]:g}°) > H_max(δ = {deltas[0]:g}°) at ω = "
                + (", ".join(f"{w:g}" for w in high_friction_taller) or "none") + f" of {', '.join(f'{w:g}' for w in high_w)}",
                len(high_friction_taller) == len(high_w)),
        Verdict("13(b)", "no dune survives at the major axis for ω > ω_sh",
                "dunes at " + (", ".join(f"(δ = {d:g}°, ω = {w:g})" for d, w in beyond) or "no point"), not beyond),
    ]


def secondary_dunes(result, centre):
    """Dunes other than the one nearest ``centre``, split (retrograde side ν < centre, prograde ν > centre)."""
    crests = profile_dunes(result.nu, result.H[-1])
    main = nearest(crests, centre)
    others = [d for d in crests if d is not main]
    retro = [d for d in others if arc_distance(centre, d.nu) < 0]
    pro = [d for d in others if arc_distance(centre, d.nu) > 0]
    return main, retro, pro


def fig14a(result):
    main, retro, pro = secondary_dunes(result, PI)
    z = zones(result.scene.mu_e, result.scene.omega, result.scene.delta_deg)
    second = retro + pro

    def in_decel(nu):
        return any((nu - a) % (2 * PI) < (b - a) for a, b in z.deceleration)
    return [
        Verdict("14(a)", "a dune breaking at the major axis leaves three dunes: the original and one each side",
                f"{1 + len(second)} dunes at ν = " + ", ".join(f"{d.nu:.2f} (H {d.height:.2f})" for d in sorted([main] + second, key=lambda d: d.nu)),
                len(retro) == 1 and len(pro) == 1 and abs(arc_distance(main.nu, PI)) < 0.05),
        Verdict("14(a)", "the secondary dunes form in the deceleration zones",
                ", ".join(f"ν = {d.nu:.2f}: {'D' if in_decel(d.nu) else 'A'}" for d in second),
                bool(second) and all(in_decel(d.nu) for d in second)),
    ]


def fig14b(by_delta):
    rows, travel, height, side = [], {}, {}, []
    for d, r in sorted(by_delta.items()):
        main, retro, pro = secondary_dunes(r, PI)
        if not (retro and pro):
            rows.append(f"δ = {d:g}°: {len(retro)} retrograde, {len(pro)} prograde secondary dunes")
            continue
        r_d, p_d = max(retro, key=lambda x: x.height), max(pro, key=lambda x: x.height)
        dr, dp = -arc_distance(PI, r_d.nu), arc_distance(PI, p_d.nu)
        travel[d], height[d] = (dr + dp) / 2, (r_d.height + p_d.height) / 2
        side.append(dr < dp and r_d.height < p_d.height)
        rows.append(f"δ = {d:g}°: retrograde {dr:.2f} rad/H {r_d.height:.2f}, prograde {dp:.2f} rad/H {p_d.height:.2f}")
    ds = sorted(travel)
    return [
        Verdict("14(b)", "higher friction: smaller secondary dunes, closer to the primary",
                "; ".join(f"δ = {d:g}°: travel {travel[d]:.2f}, H {height[d]:.2f}" for d in ds),
                len(ds) >= 2 and all(travel[a] > travel[b] and height[a] > height[b] for a, b in zip(ds, ds[1:]))),
        Verdict("14(b)", "the retrograde secondary dune is smaller and travels less than the prograde one",
                "; ".join(rows), bool(side) and all(side)),
    ]


def fig15a(result):
    k = {t: int(np.argmin(np.abs(result.t - t))) for t in (0.4, 1.6, 4.0)}
    h = {t: float(result.H[j][np.abs(result.nu - PI) < 0.5].max()) for t, j in k.items()}
    s = result.summary
    return [
        Verdict("15(a)", "the dune at the major axis grows from t = 0.4 to 1.6", f"H_max {h[0.4]:.2f} → {h[1.6]:.2f}",
                h[1.6] > h[0.4]),
        Verdict("15(a)", "shedding then depletes it: smaller at t = 4.0 than at 1.6",
                f"H_max {h[1.6]:.2f} → {h[4.0]:.2f} (final {result.H[-1].max():.2f}, shed {s['shed_fraction']:.2%})",
                h[4.0] < h[1.6]),
    ]


def fig15b(result):
    """Secondary dunes after a minor-axis dune breaks: towards ν = 0 (retrograde) or π (prograde)."""
    main, retro, pro = secondary_dunes(result, PI / 2)
    m_retro = arc_mass(result.nu, result.q1[-1], -PI / 2, PI / 2 - 0.5)
    m_pro = arc_mass(result.nu, result.q1[-1], PI / 2 + 0.5, 3 * PI / 2)
    s = result.summary
    return [
        Verdict("15(b)", "secondary dunes form only on the retrograde side",
                f"retrograde: {', '.join(f'ν = {d.nu:.2f} H {d.height:.2f}' for d in retro) or 'none'}; prograde: "
                f"{', '.join(f'ν = {d.nu:.2f} H {d.height:.2f}' for d in pro) or 'none'}; mass {m_retro:.4f} "
                f"towards ν = 0 vs {m_pro:.4f} towards π; shed {s['mass_shed_prograde'] / s['mass_initial']:.2%} prograde",
                bool(retro) and not pro),
    ]


def fig16(by_case):
    """``by_case[(ν0, δ)]``: final deposits at ω = 1.0 of dunes starting at ν0 = π/4, 3π/4."""
    rows, dune_quarter, dune_three, sheds_more = [], [], [], []
    for (nu0, d), r in sorted(by_case.items()):
        target = 0.0 if nu0 < PI / 2 else PI
        near = [d for d in profile_dunes(r.nu, r.H[-1]) if abs(arc_distance(d.nu, target)) < 0.3]
        crest = max(near, key=lambda d: d.height, default=None)
        here = crest is not None
        (dune_quarter if nu0 < PI / 2 else dune_three).append(here)
        rows.append(f"ν0 = {nu0 / PI:.2f}π, δ = {d:g}°: major-axis dune {'yes' if here else 'no'}, "
                    f"shed {r.summary['shed_fraction']:.2%}")
    for d in sorted({d for _, d in by_case}):
        a, b = by_case[(PI / 4, d)], by_case[(3 * PI / 4, d)]
        sheds_more.append(b.summary["shed_fraction"] > a.summary["shed_fraction"])
    return [
        Verdict("16", "a dune forms at the major axis only from the ν0 = π/4 dune", "; ".join(rows),
                all(dune_quarter) and not any(dune_three)),
        Verdict("16", "the 3π/4 dune (prograde flow) sheds more than the π/4 dune (retrograde flow)",
                f"{sum(sheds_more)} of {len(sheds_more)} friction angles", all(sheds_more)),
    ]


def fig17a(result):
    crests = profile_dunes(result.nu, result.H[-1])
    start = result.scene.initial.nu0
    main = max(crests, key=lambda d: d.height)
    moved = arc_distance(start, main.nu)
    big = [d for d in crests if d.height > 0.5 * main.height]
    return [
        Verdict("17(a)", "at ω = 0.34 the 3π/4 dune translates towards π/2 without breaking",
                f"crest {start:.3f} → {main.nu:.3f} ({moved:+.3f} rad), H {initial_H(result).max():.2f} → {main.height:.2f}; "
                f"{len(big)} dune(s) over half its height",
                moved < -0.2 and len(big) == 1),
    ]


def fig17b(result):
    crests = profile_dunes(result.nu, result.H[-1])
    start = result.scene.initial.nu0
    near = nearest(crests, start)
    at_pi = nearest(crests, PI)
    big = [d for d in crests if d.height > 0.3 * max(c.height for c in crests)]
    return [
        Verdict("17(b)", "at ω = 0.8: two dunes, one near the original place, one at the ν = π end",
                f"{len(big)} dunes at ν = " + ", ".join(f"{d.nu:.2f} (H {d.height:.2f})" for d in big),
                len(big) == 2 and abs(arc_distance(near.nu, start)) < 0.2 and abs(arc_distance(at_pi.nu, PI)) < 0.3),
    ]


def retained(result, nu0, half_width=0.5):
    """Share of the mass on (ν0 ± half_width) still there at the end: 1 for a dune that holds."""
    start = arc_mass(result.nu, initial_q1(result), nu0 - half_width, nu0 + half_width)
    return arc_mass(result.nu, result.q1[-1], nu0 - half_width, nu0 + half_width) / start


def fig18a(table, omega_sh, minor_retained):
    """``table[(ν0, ω)] = shed fraction`` for dunes at several ν0, δ = 20° (the base layer
    counts too); ``minor_retained[ω]``: ``retained`` for the ν0 = π/2 dune."""
    nus = sorted({n for n, _ in table})
    omegas = sorted({w for _, w in table})
    below = [w for w in omegas if w < omega_sh - 0.02]
    three = 3 * PI / 4
    most = [w for w in below if all(table[three, w] >= table[n, w] for n in nus) and table[three, w] > 0]
    moving = [w for w in below if table[three, w] > 0]
    quarter = [w for w in below if table[PI / 4, w] < table[three, w]]
    minor = {w: f for w, f in minor_retained.items() if w < omega_sh}
    return [
        Verdict("18(a)", "a dune at 3π/4 sheds the most (below ω_sh)",
                f"3π/4 sheds most at ω = {', '.join(f'{w:g}' for w in most) or 'none'} of those where it sheds "
                f"({', '.join(f'{w:g}' for w in moving)})", bool(moving) and most == moving),
        Verdict("18(a)", "a dune at π/4 sheds much less than one at 3π/4",
                ", ".join(f"ω = {w:g}: {table[PI / 4, w]:.2%} vs {table[three, w]:.2%}" for w in moving),
                bool(moving) and all(w in quarter for w in moving)),
        Verdict("18(a)", "the minor-axis dune (ν0 = π/2) does not break at δ = 20°",
                "mass kept within ±0.5 rad of π/2: " + ", ".join(f"ω = {w:g}: {f:.2%}" for w, f in minor.items()),
                bool(minor) and min(minor.values()) > 1 - MOTION),
    ]


def fig18b(result):
    nu, H = result.nu, result.H
    overshoot = max(float(H[k][(nu > 3 * PI / 2) & (nu < 2 * PI - 0.05)].max()) for k in range(len(result.t)))
    s = result.summary
    return [
        Verdict("18(b)", "grains flow to ν = 0, overshoot it (to ν < 0) and shed on the prograde return flow",
                f"max H on (3π/2, 2π − 0.05) over the snapshots {overshoot:.2f} (base {initial_H(result).min():.2f}); shed "
                f"{s['mass_shed_prograde'] / s['mass_initial']:.2%} prograde, "
                f"{s['mass_shed_retrograde'] / s['mass_initial']:.2%} retrograde",
                overshoot > 2 * initial_H(result).min() and s["mass_shed_prograde"] > s["mass_shed_retrograde"]),
    ]
