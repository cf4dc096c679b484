"""Regenerate reports/regimes.md and reports/figures/regimes/*.png (paper §3, figures 4-8).

Run from the repository root:

    python -m reports.make_regimes

The numbers, curves and verdicts come from ``verification.regimes`` (computed from the public API
of ``regolith_ref.Body`` and checked there; tests/test_regimes.py); this script only draws them
and writes the prose. No model formula is typed here.
"""

import math
import os
import sys
import time

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from regolith_ref import Body  # noqa: E402
from reports import backend as backends  # noqa: E402
from verification import regimes  # noqa: E402
from verification.regimes import GAMMAS, MU_E, nan_if_none  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
FIG_DIR = os.path.join(HERE, "figures", "regimes")
FIG_REL = "figures/regimes"
MD_PATH = os.path.join(HERE, "regimes.md")

FIGSIZE = (6.4, 4.2)
DPI = 120
OMEGA_EQ_LABEL = r"$\omega\,\gamma^{1/4}$ (equal-area units)"
OMEGA_LABEL = r"$\omega$ (paper's units)"
DELTA_COLORS = {5: "tab:blue", 10: "tab:orange", 20: "tab:green", 30: "tab:red",
                35: "tab:purple", 40: "tab:brown"}

plt.rcParams.update({
    "font.size": 10,
    "axes.titlesize": 10,
    "legend.fontsize": 8,
    "svg.hashsalt": "regimes",
})


# --- helpers -----------------------------------------------------------------------------
def save(fig, name):
    path = os.path.join(FIG_DIR, name)
    fig.tight_layout()
    # No Software/date chunks: the PNG bytes depend only on the drawing.
    fig.savefig(path, dpi=DPI, metadata={"Software": None})
    plt.close(fig)
    return f"{FIG_REL}/{name}"


def f3(x):
    return "—" if x is None or math.isnan(x) else f"{x:.3f}"


def clean(x):
    """Round-off zeros print as 0.000, not -0.000."""
    return 0.0 if abs(x) < 5e-10 else x


def yes(flag):
    return "yes" if flag else "no"


def landscape():
    """The γ grid's bodies and thresholds, computed once per run (not at import)."""
    global LAND, FACTOR, W_SH, W_SH_MINOR, W_TH
    LAND = regimes.landscape()
    FACTOR, W_SH, W_SH_MINOR, W_TH = LAND.factor, LAND.w_sh, LAND.w_sh_minor, LAND.w_th


# --- the μ_E = 0.4 table -------------------------------------------------------------------
def table_section():
    found = regimes.table(Body(MU_E))
    lines = ["| quantity | ours | paper | agrees to the paper's printed digits |",
             "|---|---|---|---|"]
    for name, ours, paper, digits, paper_txt, agrees in found.values["rows"]:
        ok_txt = "(not printed)" if agrees is None else yes(agrees)
        lines.append(f"| {name} | {ours:.4f} | {paper_txt} | {ok_txt} |")
    all_ok = found.holds
    text = ("## The body μ_E = 0.4 against the paper's printed values\n\n"
            + "\n".join(lines) + "\n\n"
            + ("All printed values are reproduced to the digits the paper gives."
               if all_ok else "**Some printed values are not reproduced** (see the table).")
            + "\n")
    return text, all_ok


# --- figure 4(a) ---------------------------------------------------------------------------
def fig4a():
    b = Body(MU_E)
    found = regimes.fig4a(b)
    v = found.values
    w, b1_major, b1_minor, mid = v["w"], v["b1_major"], v["b1_minor"], v["mid"]
    z_major, z_minor, neg_below, pos_above, frac_shed_mid = (v[k] for k in ("z_major", "z_minor", "neg_below",
                                                                             "pos_above", "frac_shed_mid"))

    fig, ax = plt.subplots(figsize=FIGSIZE)
    ax.axvspan(0, b.omega_sh, color="tab:green", alpha=0.08)
    ax.axvspan(b.omega_sh, b.omega_sh_minor, color="tab:orange", alpha=0.10)
    ax.axvspan(b.omega_sh_minor, 2.6, color="tab:red", alpha=0.08)
    ax.plot(w, b1_major, color="tab:blue", label=r"major axis, $\nu=0,\pi$")
    ax.plot(w, b1_minor, color="tab:orange", label=r"minor axis, $\nu=\pi/2,3\pi/2$")
    ax.axhline(0, color="k", lw=0.6)
    ax.axvline(b.omega_sh, color="k", ls="--", lw=0.8)
    ax.axvline(b.omega_sh_minor, color="k", ls=":", lw=0.8)
    ytop = max(b1_major.max(), b1_minor.max())
    ybot = min(b1_major.min(), b1_minor.min())
    ax.set_ylim(ybot - 0.1 * (ytop - ybot), ytop + 0.15 * (ytop - ybot))
    yl = ax.get_ylim()
    ax.text(b.omega_sh, yl[0] + 0.04 * (yl[1] - yl[0]), rf" $\omega_{{sh}}={b.omega_sh:.2f}$",
            fontsize=9)
    ax.text(b.omega_sh_minor, yl[0] + 0.04 * (yl[1] - yl[0]),
            rf" $\sqrt{{A_2}}={b.omega_sh_minor:.2f}$", fontsize=9)
    for x, label in ((0.5 * b.omega_sh, "I"), (mid, "II"), (0.5 * (b.omega_sh_minor + 2.6), "III")):
        ax.text(x, yl[1] - 0.08 * (yl[1] - yl[0]), label, ha="center", fontsize=12, weight="bold")
    ax.set_xlim(0, 2.6)
    ax.set_xlabel(OMEGA_LABEL)
    ax.set_ylabel(r"normal effective gravity $b_1$")
    ax.set_title(rf"Fig. 4(a): $b_1$ at the axis ends, $\mu_E={MU_E}$ ($\gamma={b.gamma:.3f}$)")
    ax.legend(loc="center left")
    png = save(fig, "fig4a_b1_axes.png")
    ok = found.holds
    text = f"""## Figure 4(a): normal gravity at the axis ends

![fig 4a]({png})

**Paper.** For μ_E = 0.4, b₁ at the ends of the major axis (ν = 0, π) vanishes first, at
ω_sh = 1.06 (region I: b₁ < 0 everywhere, no shedding of stationary regolith); in region II
grains shed from zones around the major-axis ends; at ω = √A₂ ≈ 2.21 b₁ vanishes at the minor
axis too and in region III the whole surface sheds.

**Ours.** The zero of b₁(ν=0; ω) found by bisection on the API's b₁ is ω = {z_major:.6f}
(Body.omega_sh = {b.omega_sh:.6f}); the zero of b₁(ν=π/2; ω) is ω = {z_minor:.6f}
(Body.omega_sh_minor = √A₂ = {b.omega_sh_minor:.6f}). At ω = 0.999 ω_sh, b₁ < 0 at every
sampled ν: {yes(neg_below)}. Midway in region II (ω = {mid:.3f}) b₁ > 0 on
{100 * frac_shed_mid:.1f} % of the surface (the zones around ν = 0, π). At ω = 1.001 √A₂,
b₁ > 0 at every sampled ν: {yes(pos_above)}.

**Verdict: {"reproduced" if ok else "differs"}.**
"""
    return text, found.verdict


# --- figure 4(b) ---------------------------------------------------------------------------
def fig4b():
    y_sh = W_SH * FACTOR
    y_minor = W_SH_MINOR * FACTOR
    ytop = 3.0
    found = regimes.fig4b(LAND)
    probe_gap, gap_decreasing, ordered = (found.values[k] for k in ("probe_gap", "gap_decreasing", "ordered"))

    fig, ax = plt.subplots(figsize=FIGSIZE)
    ax.fill_between(GAMMAS, 0, y_sh, color="tab:green", alpha=0.10)
    ax.fill_between(GAMMAS, y_sh, np.minimum(y_minor, ytop), color="tab:orange", alpha=0.15)
    ax.fill_between(GAMMAS, np.minimum(y_minor, ytop), ytop, color="tab:red", alpha=0.10)
    ax.plot(GAMMAS, y_sh, color="tab:blue", label=r"$\omega_{sh}=\sqrt{A_1}$ (major axis sheds)")
    ax.plot(GAMMAS, y_minor, color="tab:orange",
            label=r"$\omega_{sh}^{minor}=\sqrt{A_2}$ (minor axis sheds)")
    b = Body(MU_E)
    ax.axvline(b.gamma, color="grey", lw=0.6, ls=":")
    ax.text(b.gamma, 0.05, rf" $\mu_E={MU_E}$", color="grey", fontsize=8)
    ax.text(0.55, 0.45, "I", fontsize=13, weight="bold", ha="center")
    i = np.searchsorted(GAMMAS, 0.12)
    ax.text(0.12, 0.5 * (y_sh[i] + min(y_minor[i], ytop)), "II", fontsize=13, weight="bold",
            ha="center")
    ax.text(0.75, 0.5 * (ytop + y_minor[np.searchsorted(GAMMAS, 0.75)]), "III", fontsize=13,
            weight="bold", ha="center")
    ax.set_xlim(0, 1)
    ax.set_ylim(0, ytop)
    ax.set_xlabel(r"axes ratio $\gamma=a_2/a_1$")
    ax.set_ylabel(OMEGA_EQ_LABEL)
    ax.set_title("Fig. 4(b): shedding landscape of stationary regolith, constant area")
    ax.legend(loc="lower right")
    png = save(fig, "fig4b_shedding_landscape.png")

    ok = found.holds
    rows = "\n".join(f"| {g:g} | {r:.2e} | {y:.4f} |" for g, r, y in probe_gap)
    text = f"""## Figure 4(b): shedding landscape (γ, ω), constant area

![fig 4b]({png})

**Paper.** Regions I–III of figure 4(a) in the (γ, ω) plane with the ellipse's area held
fixed; as γ → 1 the rates at which the ends of the minor and major axes begin to shed merge
to one value (the circle).

**Ours.** The vertical axis is ω · γ^{{1/4}} (Body.equal_area_rate_factor), i.e. ω in units of
the rotation rate of the circle of equal area, so that curves for different γ compare bodies
of equal area. √A₂ > √A₁ on the whole grid γ ∈ [{GAMMAS[0]:g}, {GAMMAS[-1]:g}]: {yes(ordered)};
the relative gap (√A₂ − √A₁)/√A₁ falls monotonically with γ on the grid: {yes(gap_decreasing)}.
At sample γ, up to and beyond the plotted grid's end γ = 0.98:

| γ | (√A₂ − √A₁)/√A₁ | ω_sh γ^{{1/4}} |
|---|---|---|
{rows}

**Verdict: {"reproduced" if ok else "differs"}** (the two curves merge as γ → 1).
"""
    return text, found.verdict


# --- figure 5(a) ---------------------------------------------------------------------------
def fig5a():
    b = Body(MU_E)
    found = regimes.fig5a(b)
    w, crossings, signs_ok = found.values["w"], found.values["crossings"], found.values["signs_ok"]
    labels = [r"$\pi/12$", r"$\pi/6$", r"$\pi/4$", r"$\pi/3$", r"$5\pi/12$"]
    fig, ax = plt.subplots(figsize=FIGSIZE)
    for vals, label, color in zip(found.values["curves"], labels, ["tab:blue", "tab:orange", "tab:green", "tab:red",
                                                                   "tab:purple"]):
        ax.plot(w, vals, color=color, label=rf"$\nu=${label}")
    ax.axhline(0, color="k", lw=0.6)
    ax.axvline(b.omega_th, color="k", ls="--", lw=0.8)
    ax.text(b.omega_th, ax.get_ylim()[0] * 0.9,
            rf" $\omega_{{th}}={b.omega_th:.3f}={b.omega_th / b.omega_sh:.2f}\,\omega_{{sh}}$",
            fontsize=9)
    ax.set_xlim(0, b.omega_sh)
    ax.set_xlabel(OMEGA_LABEL + r", $0\leq\omega\leq\omega_{sh}$")
    ax.set_ylabel(r"tangential effective gravity $b_2$")
    ax.set_title(rf"Fig. 5(a): $b_2$ in the first quadrant, $\mu_E={MU_E}$")
    ax.legend(loc="upper right")
    png = save(fig, "fig5a_b2_vs_omega.png")

    spread, worst, ok = found.values["spread"], found.values["worst"], found.holds
    cross_txt = ", ".join(f"{c:.9f}" for c in crossings)
    text = f"""## Figure 5(a): tangential gravity against ω

![fig 5a]({png})

**Paper.** b₂ against ω at several ν in the first quadrant for μ_E = 0.4: every curve crosses
zero at the same ω = ω_th, and ω_th = 0.66 ω_sh (≈ 0.70).

**Ours.** Zeros of b₂(ν; ω) by bisection for ν = π/12, π/6, π/4, π/3, 5π/12: {cross_txt}
(spread {spread:.1e}; largest distance from Body.omega_th = {b.omega_th:.9f} is {worst:.1e}).
ω_th/ω_sh = {b.omega_th / b.omega_sh:.4f}. On the sampled ω, b₂ > 0 (towards the minor axis)
below ω_th and b₂ < 0 above it at all five ν: {yes(signs_ok)}.

**Verdict: {"reproduced" if ok else "differs"}.**
"""
    return text, found.verdict


# --- figure 5(b) ---------------------------------------------------------------------------
def fig5b():
    y_th = W_TH * FACTOR
    y_sh = W_SH * FACTOR
    found = regimes.fig5b(LAND)
    ratio, ok_order, agree, checks = (found.values[k] for k in ("ratio", "ok_order", "agree", "checks"))
    ytop = 1.5
    fig, ax = plt.subplots(figsize=FIGSIZE)
    ax.fill_between(GAMMAS, 0, y_th, color="tab:blue", alpha=0.10)
    ax.fill_between(GAMMAS, y_th, y_sh, color="tab:orange", alpha=0.12)
    ax.fill_between(GAMMAS, y_sh, ytop, color="tab:red", alpha=0.08)
    ax.plot(GAMMAS, y_th, color="k", label=r"$\omega_{th}$ ($b_2\equiv0$)")
    ax.plot(GAMMAS, y_sh, color="tab:blue", label=r"$\omega_{sh}$")
    ax.text(0.6, 0.25, "I: grains migrate to the minor axis", ha="center", fontsize=9)
    i = np.searchsorted(GAMMAS, 0.7)
    ax.text(0.7, 0.5 * (y_th[i] + y_sh[i]), "I: to the major axis", ha="center", va="center",
            fontsize=9)
    ax.text(0.5, 0.5 * (ytop + y_sh[np.searchsorted(GAMMAS, 0.5)]), "II: shedding",
            ha="center", va="center", fontsize=9)
    ax.set_xlim(0, 1)
    ax.set_ylim(0, ytop)
    ax.set_xlabel(r"axes ratio $\gamma=a_2/a_1$")
    ax.set_ylabel(OMEGA_EQ_LABEL)
    ax.set_title(r"Fig. 5(b): migration landscape on a smooth body ($\delta=0$), constant area")
    ax.legend(loc="lower right")
    png = save(fig, "fig5b_migration_landscape.png")

    ok = found.holds
    text = f"""## Figure 5(b): migration landscape (δ = 0), constant area

![fig 5b]({png})

**Paper.** On a smooth body the region I of figure 4(b) splits along the threshold curve
ω = ω_th, below which grains go to the minor axis and above which (up to ω_sh) they go to the
major axis; regolith can stay static only on the curve itself. ω_th is lower than ω_sh.

**Ours.** Axes as in 4(b) (ω γ^{{1/4}}, equal-area units). ω_th < ω_sh on the whole γ grid:
{yes(ok_order)}; ω_th/ω_sh ranges from {ratio.min():.3f} (γ = {GAMMAS[ratio.argmin()]:.3f}) to
{ratio.max():.3f} (γ = {GAMMAS[ratio.argmax()]:.3f}). Body.regime(ω, 0) on sampled points just
below ω_th, between the curves and just above ω_sh returns pre-critical / post-critical /
shedding in {agree} of {checks} cases.

**Verdict: {"reproduced" if ok else "differs"}.**
"""
    return text, found.verdict


# --- figure 6 ------------------------------------------------------------------------------
def fig6():
    found = regimes.fig6(LAND, Body(MU_E))
    v = found.values
    deltas, data = v["deltas"], v["data"]
    fig, ax = plt.subplots(figsize=FIGSIZE)
    for d in deltas:
        wm, wp, ncm, ncp = data[d]
        c = DELTA_COLORS[d]
        ax.plot(GAMMAS, ncp, color=c, ls="-", label=rf"$\delta={d}^\circ$")
        real = np.where(wm > 0, ncm, np.nan)
        formal = np.where(wm > 0, np.nan, ncm)
        ax.plot(GAMMAS, real, color=c, ls="--")
        ax.plot(GAMMAS, formal, color=c, ls=":", lw=0.9)
        j = np.searchsorted(GAMMAS, 0.9)
        ax.text(GAMMAS[j], ncp[j], rf"{d}$^\circ$", color=c, fontsize=8, va="bottom")
    ax.plot([], [], color="k", ls="-", label=r"$\nu_c^+$ (solid)")
    ax.plot([], [], color="k", ls="--", label=r"$\nu_c^-$ (dashed, $\omega^->0$)")
    ax.plot([], [], color="k", ls=":", lw=0.9, label=r"$\nu_c^-$ where $\omega^-$ clamps to 0")
    ax.set_xlim(0, 1)
    ax.set_ylim(0, math.pi / 2)
    ax.set_yticks([0, math.pi / 8, math.pi / 4, 3 * math.pi / 8, math.pi / 2])
    ax.set_yticklabels(["0 (major)", r"$\pi/8$", r"$\pi/4$", r"$3\pi/8$", r"$\pi/2$ (minor)"])
    ax.set_xlabel(r"axes ratio $\gamma=a_2/a_1$")
    ax.set_ylabel(r"critical angle $\nu_c$ (rad)")
    ax.set_title(r"Fig. 6: critical angles $\nu_c^\pm$ against $\gamma$")
    ax.legend(loc="upper left", ncol=2)
    png = save(fig, "fig6_critical_angles.png")

    plus_pairs, plus_ok, minus_pairs, minus_ok, none_from = (v[k] for k in ("plus_pairs", "plus_ok", "minus_pairs",
                                                                            "minus_ok", "none_from"))
    (_, b0), *bands = v["bands"]
    rows = [f"| 0° | {b0.nu_c_plus:.3f} | {b0.nu_c_minus:.3f} | {b0.omega_minus:.3f} |"]
    for d, s in bands:
        rows.append(f"| {d}° | {s.nu_c_plus:.3f} | {f3(nan_if_none(s.nu_c_minus))} | "
                    f"{s.omega_minus:.3f} |")
    none_txt = "; ".join(
        f"δ = {d}°: γ ≥ {none_from[d]:.3f}" if none_from[d] is not None else f"δ = {d}°: never"
        for d in deltas)
    ok = found.holds
    text = f"""## Figure 6: critical angles ν_c± against γ

![fig 6]({png})

**Paper.** ν_c⁺ (solid) and ν_c⁻ (dashed) against γ for several δ: where the regolith first
yields when ω crosses ω⁺ / ω⁻. As δ grows, ν_c⁻ shifts towards the minor axis (π/2) and ν_c⁺
towards the major axis (0).

**Ours.** From Body.static_band(δ) on the γ grid. Going from each δ to the next larger one
(5→10→20→30°), ν_c⁺ decreases at {plus_ok} of {plus_pairs} (δ, γ) grid points and ν_c⁻
increases at {minus_ok} of {minus_pairs} points where both are defined. ν_c⁻ is undefined
(the API returns None: no point can yield below ω_th since sinh μ_E cosh μ_E tan δ ≥ ½) for
{none_txt}. Where ω⁻ = 0 (the max{{0, ·}} in (3.9) clamps it) ν_c⁻ is still returned but
names no physical yield point, so it is drawn dotted. At μ_E = 0.4:

| δ | ν_c⁺ | ν_c⁻ | ω⁻ |
|---|---|---|---|
{chr(10).join(rows)}

**Verdict: {"reproduced" if ok else "differs"}** (both trends with δ hold on the grid).
"""
    return text, found.verdict


# --- figure 7(a) ---------------------------------------------------------------------------
def fig7a():
    ytop = 1.5
    b = Body(MU_E)
    found = regimes.fig7a(LAND, b, ytop)
    v = found.values
    wm, wp, gs, ys, grid, counts = (v[k] for k in ("wm", "wp", "gs", "ys", "codes", "counts"))
    fig, ax = plt.subplots(figsize=FIGSIZE)
    # Background from Body.regime on a grid in (γ, ω γ^{1/4}).
    from matplotlib.colors import ListedColormap
    cmap = ListedColormap(["#cfe2f3", "#d9ead3", "#fce5cd", "#f4cccc"])
    ax.pcolormesh(gs, ys, grid, cmap=cmap, vmin=-0.5, vmax=3.5, shading="nearest",
                  rasterized=True)
    ax.plot(GAMMAS, wm * FACTOR, color="red", ls="--", label=r"$\omega^-$")
    ax.plot(GAMMAS, wp * FACTOR, color="red", ls="-", label=r"$\omega^+$")
    ax.plot(GAMMAS, W_TH * FACTOR, color="k", label=r"$\omega_{th}$")
    ax.plot(GAMMAS, W_SH * FACTOR, color="tab:blue", label=r"$\omega_{sh}$")
    ax.text(0.06, 0.08, "A", fontsize=13, weight="bold")
    ax.text(0.6, 0.35, "B (static)", fontsize=11, weight="bold", ha="center")
    k = np.searchsorted(GAMMAS, 0.25)
    ax.text(0.25, 0.5 * (wp[k] + W_SH[k]) * FACTOR[k], "C", fontsize=12, weight="bold",
            ha="center", va="center")
    ax.text(0.5, 1.35, "II (shedding)", fontsize=11, weight="bold", ha="center")
    ax.axvline(b.gamma, color="grey", lw=0.6, ls=":")
    ax.text(b.gamma, 0.02, rf" $\mu_E={MU_E}$", color="grey", fontsize=8)
    ax.set_xlim(0, 1)
    ax.set_ylim(0, ytop)
    ax.set_xlabel(r"axes ratio $\gamma=a_2/a_1$")
    ax.set_ylabel(OMEGA_EQ_LABEL)
    ax.set_title(r"Fig. 7(a): zones A (pre-critical), B, C and region II, $\delta=20^\circ$")
    ax.legend(loc="lower right")
    png = save(fig, "fig7a_zones_delta20.png")

    gamma_a_edge, order, s = v["gamma_a_edge"], v["order"], v["band"]
    total = sum(counts.values())
    ok = found.holds
    text = f"""## Figure 7(a): zones A, B, C and region II, δ = 20°

![fig 7a]({png})

**Paper.** With δ = 20° region I splits into zone A (pre-critical, below ω⁻, grains migrate to
the minor axis), zone B (critical, ω⁻ ≤ ω ≤ ω⁺: static regolith although b₂ ≠ 0) and zone C
(post-critical, ω⁺ < ω < ω_sh: migration to the major axis); the red ω⁻ (dashed) and ω⁺
(solid) curves sit around ω_th (black); region II lies above ω_sh.

**Ours.** Curves from Body.static_band(20°), ω_th, ω_sh, all times γ^{{1/4}} (equal-area units);
the background colour is Body.regime(ω, 20°) itself on a 121 × 121 grid (A {counts['pre-critical']},
B {counts['critical']}, C {counts['post-critical']}, II {counts['shedding']} of {total} cells).
ω⁻ ≤ ω_th ≤ ω⁺ ≤ ω_sh on the whole γ grid: {yes(order)}. Zone A exists (ω⁻ > 0) only for the
flatter bodies, γ < {f3(nan_if_none(gamma_a_edge))}; for rounder bodies at δ = 20° the lower
boundary is already 0 and zone B reaches down to ω = 0. For μ_E = 0.4 (γ = {b.gamma:.3f}):
ω⁻ = {s.omega_minus:.3f}, ω⁺ = {s.omega_plus:.3f} (paper's units), so that body at δ = 20° has
no zone A (its zone A needs δ < {v["delta_star_body"]:.2f}°, see 7(b)). The paper's caption
names the body μ_E = 0.4 although the panel is drawn over γ; ours shows all of zones A, B, C
and II, with zone A confined to the flat bodies γ ≲ {f3(nan_if_none(gamma_a_edge))}.

**Verdict: {"reproduced" if ok else "differs"}** (zones A, B, C, II and the ordering of the
curves).
"""
    return text, found.verdict


# --- figure 7(b) and the friction at which zone A disappears (δ*, regimes.delta_star) ------
def fig7b():
    b04 = Body(MU_E)
    found = regimes.fig7b(LAND, b04)
    v = found.values
    deltas, data = v["deltas"], v["data"]
    fig, ax = plt.subplots(figsize=FIGSIZE)
    for d in deltas:
        wm, wp, _, _ = data[d]
        c = DELTA_COLORS[d]
        ax.plot(GAMMAS, wp * FACTOR, color=c, ls="-", label=rf"$\delta={d}^\circ$")
        ax.plot(GAMMAS, np.where(wm > 0, wm * FACTOR, np.nan), color=c, ls="--")
    ax.plot(GAMMAS, W_TH * FACTOR, color="k", lw=1.0, label=r"$\omega_{th}$")
    ax.plot(GAMMAS, W_SH * FACTOR, color="grey", lw=1.0, ls="-.", label=r"$\omega_{sh}$")
    ax.plot([], [], color="k", ls="-", label=r"$\omega^+$ (solid)")
    ax.plot([], [], color="k", ls="--", label=r"$\omega^-$ (dashed, where $>0$)")
    ax.set_xlim(0, 1)
    ax.set_ylim(0, 1.75)
    ax.set_xlabel(r"axes ratio $\gamma=a_2/a_1$")
    ax.set_ylabel(OMEGA_EQ_LABEL)
    ax.set_title(r"Fig. 7(b): bounds $\omega^\pm$ of zone B for several $\delta$, constant area")
    ax.legend(loc="upper left", ncol=3)
    png = save(fig, "fig7b_band_vs_delta.png")

    pairs, widen, extent, width20, width_up = (v[k] for k in ("pairs", "widen", "extent", "width20", "width_up"))
    g_log, d_log, dmax, g_at_max, monotone, g35, probes, d_034 = (
        v[k] for k in ("g_log", "d_log", "dmax", "g_at_max", "monotone", "g35", "probes", "d_034"))

    fig, ax = plt.subplots(figsize=FIGSIZE)
    ax.semilogx(g_log, d_log, color="tab:red", label=r"$\delta^*(\gamma)$: smallest $\delta$ with $\omega^-=0$")
    ax.axhline(35.0, color="k", ls="--", lw=0.8, label=r"paper: $\delta\gtrsim35^\circ$")
    ax.axvline(g35, color="grey", ls=":", lw=0.8)
    ax.text(g35, 5, rf" $\gamma={g35:.4f}$", color="grey", fontsize=8)
    ax.axvline(Body(MU_E).gamma, color="tab:blue", ls=":", lw=0.8)
    ax.text(Body(MU_E).gamma, 45, rf" $\mu_E={MU_E}$", color="tab:blue", fontsize=8)
    ax.set_xlabel(r"axes ratio $\gamma=a_2/a_1$ (log scale)")
    ax.set_ylabel(r"$\delta^*$ (degrees)")
    ax.set_ylim(0, 65)
    ax.set_title(r"Zone A vanishes for $\delta\geq\delta^*(\gamma)$ (from static_band)")
    ax.legend(loc="lower left")
    png2 = save(fig, "fig7c_delta_star.png")

    ext_txt = "; ".join(f"δ = {d}°: " + (f"γ ≤ {g:.3f}" if g is not None else "nowhere on the grid")
                        for d, g in extent)
    probe_rows = "\n".join(f"| {g:g} | {d:.2f}° |" for g, d in probes)
    ok_widen, ok_35, verdict = v["ok_widen"], v["ok_35"], found.verdict
    text = f"""## Figure 7(b): bounds of zone B for several δ

![fig 7b]({png})

**Paper.** ω⁻ (dashed) and ω⁺ (solid) against γ for several δ: zone B widens with δ; the
lower boundary of zone B vanishes for δ ≳ 35°, so that with enough basal friction grains never
migrate to the minor axis however slowly the body spins; the static range also widens as
γ → 1.

**Ours.** From Body.static_band(δ), δ = 5, 10, 20, 30, 35, 40°, times γ^{{1/4}} (equal-area
units). Going from each δ to the next, the band width ω⁺ − ω⁻ grows at {widen} of {pairs}
(δ, γ) points. At δ = 20° the equal-area band width grows monotonically with γ on the grid:
{yes(width_up)} (from {width20[0]:.3f} at γ = {GAMMAS[0]:g} to {width20[-1]:.3f} at
γ = {GAMMAS[-1]:g}). The lower boundary ω⁻ > 0 (zone A exists) on the plotted grid for
{ext_txt}.

![fig 7c]({png2})

**When does the lower boundary vanish?** For each γ the smallest δ* with ω⁻ = 0 is found by
bisection on δ with Body.static_band (ω⁻ falls with δ). Its maximum over γ ∈ [0.04, 1) (160
points up to γ = 0.999) is **δ* = {dmax:.2f}°**, at γ = {g_at_max:.3f}, the flattest body of
that range; δ* falls monotonically as γ grows: {yes(monotone)}. δ* = 35° at γ = {g35:.4f}.
Flatter bodies need more friction:

| γ | δ* |
|---|---|
{probe_rows}

So the paper's "the lower boundary of zone B vanishes for δ ≳ 35°" holds for the bodies with
γ ≳ {g35:.3f}, which includes μ_E = 0.4 (γ = {b04.gamma:.3f}, δ* = {v["delta_star_body"]:.2f}°), the
only body §4 simulates; for flatter bodies, γ → 0, the
friction needed keeps growing down to the flattest body the API accepts (≈ {probes[3][1]:.0f}° at
γ = 0.01, ≈ {probes[0][1]:.0f}° at γ = 10⁻⁶). On our figure 7(b), whose grid starts at
γ = {GAMMAS[0]:g}, the δ = 35° dashed curve therefore still shows a short lower boundary at
the left edge.

A cross-check against §4.3.1, which reports no significant regolith motion at ω = 0.34
(figure 11, μ_E = 0.4) for friction angles above 10°: ω⁻ falls to 0.34 at δ = {d_034:.2f}°,
so above that angle ω = 0.34 lies in zone B (static) rather than zone A.

**Verdict: {verdict}.** Zone B widens with δ at every sampled γ: {yes(ok_widen)}; the 35° bound
holds over γ ∈ [0.04, 1): {yes(ok_35)}; it holds for the flattest body (γ = 1e-6) too:
{yes(probes[0][1] <= 35.5)}.
"""
    return text, verdict


# --- figure 8 ------------------------------------------------------------------------------
def fig8():
    found = regimes.fig8(Body(MU_E))
    v = found.values
    nus, stats, ends = v["nus"], v["stats"], v["ends"]
    colors = ["tab:blue", "tab:orange", "tab:green", "tab:red", "tab:purple"]
    fig, ax = plt.subplots(figsize=FIGSIZE)
    for w, (um, up), c in zip(regimes.FIG8_OMEGAS, v["curves"], colors):
        ax.plot(nus, up, color=c, label=rf"$\omega={w:g}$")
        ax.plot(nus, um, color=c)
        ax.text(math.pi / 2, um[180], rf" {w:g}", color=c, fontsize=8, va="top")
    ax.axhline(0, color="k", lw=0.6)
    ax.annotate("", xy=(0.12, 3.4), xytext=(0.12, 2.6),
                arrowprops=dict(arrowstyle="->", color="red", lw=1.5))
    ax.text(0.18, 2.9, r"$\boldsymbol{\omega}\times\mathbf{r}$ (prograde, $u>0$)", color="red",
            fontsize=8)
    ax.set_ylim(-7.0, 3.8)
    ax.set_xlim(0, math.pi)
    ax.set_xticks([0, math.pi / 4, math.pi / 2, 3 * math.pi / 4, math.pi])
    ax.set_xticklabels(["0", r"$\pi/4$", r"$\pi/2$", r"$3\pi/4$", r"$\pi$"])
    ax.set_xlabel(r"surface angle $\nu$ (rad); major axis at $0,\pi$, minor at $\pi/2$")
    ax.set_ylabel(r"lift-off velocity $u_l^\pm$ (non-dimensional)")
    ax.set_title(rf"Fig. 8: lift-off velocities, $\mu_E={MU_E}$, $0\leq\omega\leq1<\omega_{{sh}}$")
    ax.legend(loc="upper right", ncol=3)
    png = save(fig, "fig8_lift_off.png")

    nan_total, pos, sym0, grows = (v[k] for k in ("nan_total", "pos", "sym0", "grows"))
    rows = "\n".join(
        f"| {w:g} | {up0:.3f} | {um0:.3f} | {upm:.3f} | {umm:.3f} | {clean(dmin):.3f} | "
        f"{clean(dmax):.3f} |"
        for w, dmin, dmax, _, up0, um0, upm, umm in stats)
    ok = found.holds
    text = f"""## Figure 8: lift-off velocities along the surface

![fig 8]({png})

**Paper.** u_l⁺ (positive, prograde) and u_l⁻ (negative, retrograde) along ν ∈ [0, π] for
μ_E = 0.4 and 0 ≤ ω ≤ ω_sh = 1.06: |u_l⁻| > |u_l⁺| at a given ω, and the difference grows with ω
(the Coriolis force presses retrograde flow onto the surface and lifts prograde flow off it).

**Ours.** From Body.lift_off on 361 points; no NaN (every point keeps contact when at rest,
ω < ω_sh): {yes(nan_total == 0)}. |u_l⁻| − |u_l⁺| over ν:

| ω | u_l⁺(0) | u_l⁻(0) | u_l⁺(π/2) | u_l⁻(π/2) | min over ν of \\|u_l⁻\\|−\\|u_l⁺\\| | max over ν |
|---|---|---|---|---|---|---|
{rows}

At ω = 0 the two are mirror images (|u_l⁻| = |u_l⁺|): {yes(sym0)}; for every ω > 0,
|u_l⁻| > |u_l⁺| at every ν: {yes(pos)}; the largest gap grows with ω: {yes(grows)}. The smallest
|u_l⁺| and |u_l⁻| along the surface lie at the major-axis ends (ν = 0, π) for every ω: {yes(ends)}.

**Verdict: {"reproduced" if ok else "differs"}.**
"""
    return text, found.verdict


def main():
    t0 = time.perf_counter()
    started = backends.started()
    os.makedirs(FIG_DIR, exist_ok=True)
    landscape()
    sections = []
    verdicts = []
    table, table_ok = table_section()
    for name, fn in (("4(a)", fig4a), ("4(b)", fig4b), ("5(a)", fig5a), ("5(b)", fig5b),
                     ("6", fig6), ("7(a)", fig7a), ("7(b)", fig7b), ("8", fig8)):
        text, verdict = fn()
        sections.append(text)
        verdicts.append((name, verdict))
        print(f"figure {name}: {verdict}")
    summary = "\n".join(f"| {n} | {v} |" for n, v in verdicts)
    header = f"""_Generated by `python -m reports.make_regimes` (run from the repository root) — do not edit by hand; rerun the script instead._
{backends.regenerated(started)}

# Regimes of §3: figures 4–8 regenerated from `regolith_ref.Body`

Every curve and every number below comes from the public API of
`regolith_ref.Body` (b1, b2, lift_off, static_band, regime and the threshold properties); the
script only samples, bisects and plots.

**Units.** Figures 4(a), 5(a) and 8 use the paper's non-dimensional ω for the body
μ_E = {MU_E}. The landscapes 4(b), 5(b), 7(a) and 7(b) keep the ellipse's area fixed while γ
varies, so their vertical axis is ω · γ^{{1/4}} (`Body.equal_area_rate_factor`), the rotation
rate in units of the rate scale of the circle with the same area. γ grids run over
[{GAMMAS[0]:g}, {GAMMAS[-1]:g}] ({GAMMAS.size} points), away from the degenerate ends.

| figure | verdict |
|---|---|
{summary}

"""
    md = header + table + "\n" + "\n".join(sections)
    with open(MD_PATH, "w", encoding="utf-8") as fh:
        fh.write(md)
    print(f"wrote {os.path.relpath(MD_PATH)} and {len(os.listdir(FIG_DIR))} PNGs in "
          f"{os.path.relpath(FIG_DIR)}; table {'ok' if table_ok else 'MISMATCH'}; "
          f"{time.perf_counter() - t0:.1f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
