"""The paper's statements about figures 11–18 (verification/paper_claims.py) on CI-sized scenes.

Each scene of scenes/ runs at N = 256 (the report uses 1024 and 512, sweeps 512 and 256), and
the cheap ones at 512 too. A claim we reproduce is asserted to hold; a claim we do not reproduce
is pinned to the behaviour we measure, with the reason in reports/paper.md. Verdicts can depend
on N: the report's two-resolution table is the reference. tests/test_paper_claims.py tests the
checker itself on profiles whose verdict is known.
"""

import math
import pathlib

import pytest

ROOT = pathlib.Path(__file__).resolve().parent.parent

from regolith_ref import Body, Scene, solve
from verification import paper_claims as claims

PI = math.pi
OMEGA_SH = Body(0.4).omega_sh
CELLS = 256


def scene(name, cells=CELLS, **changes):
    return Scene.from_toml(ROOT / "scenes" / f"{name}.toml").replace(cells=cells, **changes)


def friction(s, delta):
    return s.replace(delta_deg=delta, phi_deg=delta)


def initial(s, **changes):
    return s.replace(initial=type(s.initial)(**{**s.initial.__dict__, **changes}))


def dune_at(s, nu0):
    return initial(s, nu0=nu0)


# Claims that we do not reproduce at N = 256, with why (reports/paper.md has the verdicts at N = 512 and 1024).
DIFFERS = {
    claims.INFERENCE_11A:
        "the faster prograde front overshoots π/2: the final mass centroid lies +0.02 rad past π/2 (N = 256 … 1024)",
    "at ω = 0.99 the dune sits at ν > π":
        "the crest shift is a few cells: at N = 256 it lands on the other side of π",
    "at ω = 1.04 the dune shifts back to the major axis":
        "measured against the 0.99 shift, which N = 256 does not resolve",
}


def check(verdicts):
    """Each verdict is as we measured it: holds, unless listed in DIFFERS."""
    for v in verdicts:
        assert v.holds == (v.claim not in DIFFERS), v


def holds(verdicts):
    return {v.claim: v.holds for v in verdicts}


@pytest.mark.parametrize("cells", [CELLS, 2 * CELLS])
def test_fig11a_minor_axis_dune_higher_fronts_on_the_prograde_side(cells):
    check(claims.fig11a(solve(scene("fig11a", cells, t_end=40.0))))


@pytest.mark.parametrize("cells", [CELLS, 2 * CELLS])
def test_fig12a_one_dune_at_each_end_of_the_major_axis(cells):
    """The undisturbed plateaus at H = 1 about the minor axis are not dunes (issue 10)."""
    check(claims.fig12a(solve(scene("fig12a", cells, t_end=40.0))))


def test_fig11b_friction_sequence():
    deltas = (2.0, 4.0, 8.0, 12.0, 15.0)
    by_delta = dict(zip(deltas, solve([friction(scene("fig11b", t_end=60.0), d) for d in deltas])))
    check(claims.fig11b(by_delta))


def test_fig12b_dune_shift_and_no_dune_beyond_omega_sh():
    omegas = (0.8, 0.9, 0.99, 1.02, 1.04, 1.05, 1.055, 1.058, 1.07, 1.08)  # 1.05 < ω < ω_sh: the dune shrinks
    by_omega = dict(zip(omegas, solve([scene("fig12b", t_end=40.0).replace(omega=w) for w in omegas])))
    check(claims.fig12b(by_omega, OMEGA_SH))


def test_fig13_shed_fraction_grows_with_omega_and_falls_with_delta():
    deltas, omegas = (10.0, 30.0), (0.9, 1.03, 1.09)
    points = [(d, w) for d in deltas for w in omegas]
    results = solve([friction(scene("fig13a", t_end=40.0), d).replace(omega=w) for d, w in points])
    table = {p: (r.summary["shed_fraction"], getattr(claims.major_axis_dune(r), "height", None))
             for p, r in zip(points, results)}
    got = holds(claims.fig13(table, OMEGA_SH))
    assert got["the shed fraction grows with ω (every δ)"]
    assert got["shedding falls as δ rises"]
    assert got["not all mass is shed even for ω > ω_sh"]
    assert got["no dune survives at the major axis for ω > ω_sh"]


def test_fig14a_three_dunes_in_the_deceleration_zones():
    check(claims.fig14a(solve(scene("fig14a", t_end=60.0))))


def test_fig15a_dune_grows_then_is_depleted():
    widths = (0.15, 0.2)
    times = tuple(round(0.4 * k, 1) for k in range(1, 26))
    runs = solve([initial(scene("fig15a", t_end=30.0), width=w).replace(output_times=(0.0, *times)) for w in widths])
    check(claims.fig15a(runs[0], dict(zip(widths, runs))))


def test_fig15b_secondary_dunes_only_on_the_retrograde_side():
    """The raw deposit has a crest at ν = π too, but the base layer alone leaves it (issue 10)."""
    s = scene("fig15b", t_end=20.0)
    run, without = solve([s, initial(s, amplitude=0.0)])
    main, retro, pro = claims.secondary_dunes(run, PI / 2)
    assert pro and claims.nearest(claims.secondary_dunes(without, PI / 2)[0:1], PI) is not None
    check(claims.fig15b(run, without))


def test_fig16_quarter_and_three_quarter_dunes_differ():
    deltas = (10.0, 30.0)
    cases = [(n, d) for n in (PI / 4, 3 * PI / 4) for d in deltas]
    out = solve([friction(dune_at(scene("fig16"), n), d) for n, d in cases]
                + [friction(initial(scene("fig16"), amplitude=0.0), d) for d in deltas])
    check(claims.fig16(dict(zip(cases, out)), dict(zip(deltas, out[len(cases):]))))


def test_fig17_translation_pre_critical_two_dunes_post_critical():
    for name, checker in (("fig17a", claims.fig17a), ("fig17b", claims.fig17b)):
        check(checker(solve(scene(name, t_end=30.0))))


def test_fig18a_three_quarter_dune_sheds_most():
    nus, omegas = (PI / 4, PI / 2, 3 * PI / 4, PI), (1.0,)
    points = [(n, w) for n in nus for w in omegas]
    results = solve([dune_at(scene("fig18a", t_end=30.0), n).replace(omega=w) for n, w in points])
    table = {p: r.summary["shed_fraction"] for p, r in zip(points, results)}
    minor = {w: claims.retained(r, PI / 2) for (n, w), r in zip(points, results) if n == PI / 2}
    check(claims.fig18a(table, OMEGA_SH, minor))


def test_fig18b_overshoot_and_prograde_shedding():
    check(claims.fig18b(solve(scene("fig18b", t_end=10.0))))
