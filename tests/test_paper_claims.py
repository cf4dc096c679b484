"""The claim checker (verification/paper_claims.py) read on profiles whose verdict is known.

No solver runs here: each result is built by hand (snapshots of H, q₁ from (4.1a)), so a
checker that misreads the paper — a flat plateau taken for a dune, the base layer's crest taken
for the dune's — fails on a case we can verify by eye.
"""

import math
import pathlib
from types import SimpleNamespace

import numpy as np
import pytest

ROOT = pathlib.Path(__file__).resolve().parent.parent

from regolith_ref import Body, Scene
from regolith_ref._generated import conservation
from verification import paper_claims as claims

PI = math.pi
N = 512
NU = (np.arange(N) + 0.5) * 2 * PI / N
OMEGA_SH = Body(0.4).omega_sh


def bump(nu0, height, width=0.1):
    d = np.abs(np.remainder(NU - nu0 + PI, 2 * PI) - PI)
    return height * np.exp(-d**2 / (2 * width**2))


def fake(name, snapshots, times=None, summary=None, **initial):
    """A Result-like object of scene ``name`` (``[initial]`` keys changed) with H snapshots."""
    s = Scene.from_toml(ROOT / "scenes" / f"{name}.toml").replace(cells=N)
    if initial:
        s = s.replace(initial=type(s.initial)(**{**s.initial.__dict__, **initial}))
    H = np.array(snapshots, float)
    sqrt_g = Body(s.mu_e).sqrt_g(NU)
    q1 = np.array([conservation.mass_from_vertical_extent(h, sqrt_g) for h in H])
    t = np.arange(len(H), dtype=float) if times is None else np.asarray(times, float)
    return SimpleNamespace(scene=s, nu=NU, t=t, H=H, q1=q1,
                           summary={"mass_initial": 1.0, "mass_shed": 0.0, "mass_shed_prograde": 0.0,
                                    "mass_shed_retrograde": 0.0, "shed_fraction": 0.0, **(summary or {})})


def plateaus_and_major_axis_dunes(height=3.0, shift=0.0):
    """Figure 12(a)'s shape: undisturbed H = 1 about ν = π/2, 3π/2, dunes at 0 and π, bare between."""
    H = bump(0.0 + shift, height) + bump(PI + shift, height)
    for centre in (PI / 2, 3 * PI / 2):
        H[np.abs(NU - centre) < 0.4] = 1.0
    return H


def by_claim(verdicts):
    return {v.claim: v for v in verdicts}


def test_a_flat_plateau_at_the_initial_height_is_not_a_dune():
    r = fake("fig12a", [np.ones(N), plateaus_and_major_axis_dunes()])
    assert len(claims.profile_dunes(NU, r.H[-1])) == 4  # prominence alone takes the plateaus for dunes
    assert [round(d.nu, 1) for d in claims.raised_dunes(r)] == [0.0, 3.1]
    # round-off above the initial height does not make a plateau a dune
    r = fake("fig12a", [np.ones(N), plateaus_and_major_axis_dunes() * (1 + 1e-12)])
    assert len(claims.raised_dunes(r)) == 2


def test_fig12a_one_dune_at_each_end_of_the_major_axis():
    one = "one dune at each end of the major axis"
    assert by_claim(claims.fig12a(fake("fig12a", [np.ones(N), plateaus_and_major_axis_dunes()])))[one].holds
    off = fake("fig12a", [np.ones(N), plateaus_and_major_axis_dunes(shift=0.4)])
    assert not by_claim(claims.fig12a(off))[one].holds


def major_axis_runs(heights):
    """Figure 12(b)'s deposits: a crest of the given height at ν = π (0: none) on the plateaus."""
    return {w: fake("fig12b", [np.ones(N), np.maximum(plateaus_and_major_axis_dunes(0.0), bump(PI, h))])
            for w, h in heights.items()}


def test_fig12b_the_decrease_is_seen_only_where_it_happens():
    grows = "the major-axis dune first grows with ω, then shrinks once shedding sets in"
    heights = {0.9: 0.0, 0.99: 3.5, 1.04: 7.0, 1.05: 6.5, 1.055: 3.0, 1.058: 0.0, 1.07: 0.0}
    assert by_claim(claims.fig12b(major_axis_runs(heights), OMEGA_SH))[grows].holds
    # Sampled only up to 1.05 where the dune still grows, the decrease is missed.
    rising = {0.9: 0.0, 0.99: 3.5, 1.04: 7.0, 1.05: 7.5, 1.07: 0.0}
    assert not by_claim(claims.fig12b(major_axis_runs(rising), OMEGA_SH))[grows].holds


def fig13_table(h10, h30):
    """``table[(δ, ω)]`` with no shedding and the given dune heights (None: no dune)."""
    return {**{(10.0, w): (0.0, h) for w, h in h10.items()}, **{(30.0, w): (0.0, h) for w, h in h30.items()}}


def test_fig13b_judged_inside_the_window_not_at_its_edges():
    taller = "for ω ≳ 1.0 higher friction builds taller dunes"
    omegas = (0.9, 1.0, 1.02, 1.04, 1.06)
    h10 = dict(zip(omegas, (6.0, 5.0, 3.0, 2.0, None)))
    h30 = dict(zip(omegas, (4.0, 4.5, 4.0, 3.0, None)))  # crossover between 1.0 and 1.02; none at 1.06
    v = by_claim(claims.fig13(fig13_table(h10, h30), OMEGA_SH))[taller]
    assert v.holds and "between 1 and 1.02" in v.evidence
    h30[1.04] = 1.0  # inside the window the low friction is taller again
    assert not by_claim(claims.fig13(fig13_table(h10, h30), OMEGA_SH))[taller].holds


def fig15b_runs(own_crest):
    """The base layer alone gathers at ν = 0 and π; the run adds the dune's own deposit: its
    main part at π/2 and a secondary crest at ``own_crest``."""
    base = np.full(N, 0.05)
    without_final = np.where(np.abs(np.remainder(NU + PI / 2, PI) - PI / 2) < 0.3, 1.0, 0.0)
    without = fake("fig15b", [base, without_final], amplitude=0.0)
    run = fake("fig15b", [base + bump(PI / 2, 3.0, 0.15), without_final + bump(PI / 2, 1.0) + bump(own_crest, 3.0)])
    return run, without


def test_fig15b_the_base_layer_crest_is_not_a_secondary_dune():
    run, without = fig15b_runs(own_crest=0.1)
    _, retro, pro = claims.secondary_dunes(run, PI / 2)
    assert pro  # read raw, the base layer's crest at ν = π is a prograde "dune"
    assert claims.fig15b(run, without)[0].holds


def test_fig15b_a_crest_of_its_own_on_the_prograde_side_fails():
    run, without = fig15b_runs(own_crest=PI - 0.1)
    v = claims.fig15b(run, without)[0]
    assert not v.holds and "prograde ν = 3.04" in v.evidence


def fig16_case(nu0, own):
    """A dune at ν0 on the base layer; at the end the base layer sits at ν = 0 and π by itself
    and the dune's own deposit is ``own`` (an H profile)."""
    base = np.full(N, 0.05)
    without_final = bump(0.0, 1.0) + bump(PI, 1.0)
    run = fake("fig16", [base + bump(nu0, 3.0, 0.15), without_final + own], nu0=nu0)
    return run, fake("fig16", [base, without_final], amplitude=0.0)


def test_fig16_only_the_dune_s_own_deposit_forms_a_major_axis_dune():
    only = "a dune forms at the major axis only from the ν0 = π/4 dune"
    quarter, without = fig16_case(PI / 4, bump(0.0, 2.0))  # broke and gathered at ν = 0
    three, _ = fig16_case(3 * PI / 4, bump(3 * PI / 4, 0.5))  # what remains stays where it was
    verdicts = by_claim(claims.fig16({(PI / 4, 10.0): quarter, (3 * PI / 4, 10.0): three}, {10.0: without}))
    assert verdicts[only].holds  # the base layer's crest at ν = π does not count for 3π/4
    three, _ = fig16_case(3 * PI / 4, bump(PI, 2.0))
    verdicts = by_claim(claims.fig16({(PI / 4, 10.0): quarter, (3 * PI / 4, 10.0): three}, {10.0: without}))
    assert not verdicts[only].holds


def test_own_share_is_the_share_of_the_dune_mass_left_there():
    dune = bump(PI / 4, 3.0, 0.15)
    run = fake("fig16", [0.05 + dune, 0.05 + 0.5 * dune], nu0=PI / 4)  # half of it left, in place
    without = fake("fig16", [np.full(N, 0.05), np.full(N, 0.05)], amplitude=0.0)
    assert claims.own_share(run, without, PI / 4 - 0.8, PI / 4 + 0.8) == pytest.approx(0.5, rel=1e-6)
    assert claims.own_share(run, without, PI, PI + 0.8) == pytest.approx(0.0, abs=1e-9)


def test_mass_centroid_finds_a_skewed_dune():
    q1 = bump(PI / 2 + 0.1, 2.0)
    assert claims.mass_centroid(NU, q1, 0.0, PI) == pytest.approx(PI / 2 + 0.1, abs=1e-6)


def test_fig15a_sequence_and_its_timing():
    times = (0.0, 0.4, 1.6, 4.0, 10.0)
    heights = (3.0, 4.0, 8.0, 6.0, 5.0)  # grows to t = 1.6, then is depleted
    r = fake("fig15a", [0.05 + bump(PI, h) for h in heights], times=times)
    late = fake("fig15a", [0.05 + bump(PI, h) for h in (3.0, 4.0, 6.0, 8.0, 5.0)], times=times)
    v = claims.fig15a(r, {0.15: r, 0.2: late})
    assert [x.holds for x in v] == [True, True, True]
    assert "width 0.2: peak H 8.03 at t = 4" in v[1].evidence
    assert [x.holds for x in claims.fig15a(late)] == [True, False, True]


def test_by_resolution_reproduced_only_if_both_hold():
    yes, no = claims.Verdict("x", "c", "e", True), claims.Verdict("x", "c", "e", False)
    assert claims.by_resolution({512: [yes], 1024: [yes]})[0].holds
    row = claims.by_resolution({512: [no], 1024: [yes]})[0]
    assert not row.holds and not row.agree
    with pytest.raises(ValueError):
        claims.by_resolution({512: [yes], 1024: [claims.Verdict("x", "other", "e", True)]})
