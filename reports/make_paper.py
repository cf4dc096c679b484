"""Regenerate reports/paper.md: every result figure of §4 (10–18) from scenes/, beside the
paper's statements about it, with our measured evidence and a verdict.

Run from the repository root: ``python reports/make_paper.py`` (a few minutes on one core).
Panels that overlay several runs (11b, 12b, 14b, 16) and the sweeps of figures 13 and 18(a)
vary one or two keys of their scene file and go through ``solve``'s batch axis.
"""

import math
import pathlib
import platform
import sys
import time

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "reports"))

import paper_claims as claims  # noqa: E402
from regolith_ref import Scene, equipotential, solve  # noqa: E402
from regolith_ref.body import Body  # noqa: E402
from regolith_ref.plots import deposit_figure, overlay_figure, sweep_figure  # noqa: E402
from regolith_ref.zones import zones  # noqa: E402

FIGURES = ROOT / "reports" / "figures" / "paper"
PI = math.pi
OMEGA_SH = Body(0.4).omega_sh

FIG11B_DELTAS = (2.0, 4.0, 6.0, 8.0, 10.0, 12.0, 15.0)
FIG12B_OMEGAS = (0.8, 0.9, 0.99, 1.02, 1.04, 1.05, 1.07, 1.08)
FIG13_DELTAS = (10.0, 20.0, 30.0)
FIG13_OMEGAS = (0.8, 0.85, 0.9, 0.95, 1.0, 1.03, 1.06, 1.09, 1.12, 1.15)
FIG14B_DELTAS = (4.0, 6.0, 8.0, 10.0)
FIG16_DELTAS = (5.0, 10.0, 20.0, 30.0)
FIG18A_NU0 = (PI / 4, PI / 2, 3 * PI / 4, PI)
FIG18A_OMEGAS = (0.8, 0.85, 0.9, 0.95, 1.0, 1.03, 1.06, 1.09)


def scene(name):
    return Scene.from_toml(ROOT / "scenes" / f"{name}.toml")


def friction(base, delta):
    return base.replace(delta_deg=delta, phi_deg=delta)


def dune_at(base, nu0):
    return base.replace(initial=type(base.initial)(**{**base.initial.__dict__, "nu0": nu0}))


class Timer:
    def __init__(self):
        self.walls = {}

    def solve(self, key, scenes):
        start = time.perf_counter()
        out = solve(scenes)
        self.walls[key] = time.perf_counter() - start
        print(f"{key}: {self.walls[key]:.1f} s", flush=True)
        return out


def main():
    FIGURES.mkdir(parents=True, exist_ok=True)
    timer = Timer()
    sections = []

    # Figure 10: near-frictionless layers against the equal-area equipotential (4.4).
    verdicts = []
    for name in ("fig10_omega034", "fig10_omega076"):
        s = scene(name)
        r = timer.solve(name, s)
        e = equipotential(s)
        l1 = float(np.sum(np.abs(r.H[-1] - e.H)) / np.sum(e.H))
        overlay_figure([r], [f"final, t = {r.t[-1]:g}"], FIGURES / f"{name}.png",
                       f"figure 10: ω = {s.omega:g}, δ = {s.delta_deg:g}° (dashed: equipotential)")
        _overlay_equipotential(FIGURES / f"{name}.png", r, e, s)
        verdicts.append(claims.Verdict("10", f"ω = {s.omega:g}: the final deposit matches the equal-area equipotential",
                                       f"L1 difference {l1:.2%}; still moving: {r.summary['moving_fraction']:.1e} of the mass",
                                       l1 < 0.05))
    sections.append(("Figure 10", ["fig10_omega034.png", "fig10_omega076.png"], verdicts,
                     "δ = φ = 0.1°, uniform H = 1, N = 1024, t_end = 300. Pass mark: L1 < 5 %. The layers still "
                     "slosh at t_end (reports/solver.md); the scheme is not well balanced for the equipotential."))

    # Figure 11.
    s11a = scene("fig11a")
    r11a = timer.solve("fig11a", s11a)
    deposit_figure(r11a, FIGURES / "fig11a.png")
    base = scene("fig11b")
    by_delta = dict(zip(FIG11B_DELTAS, timer.solve("fig11b", [friction(base, d) for d in FIG11B_DELTAS])))
    overlay_figure(list(by_delta.values()), [f"δ = {d:g}°" for d in by_delta], FIGURES / "fig11b.png",
                   "figure 11(b): final deposits, ω = 0.34")
    sections.append(("Figure 11", ["fig11a.png", "fig11b.png"], claims.fig11a(r11a) + claims.fig11b(by_delta),
                     f"(b) overlays δ = φ ∈ {{{', '.join(f'{d:g}' for d in FIG11B_DELTAS)}}}°; the paper's δ = 0° curve is left out "
                     "(it never comes to rest, and costs more than the rest of the panel)."))

    # Figure 12.
    r12a = timer.solve("fig12a", scene("fig12a"))
    deposit_figure(r12a, FIGURES / "fig12a.png")
    base = scene("fig12b")
    by_omega = dict(zip(FIG12B_OMEGAS, timer.solve("fig12b", [base.replace(omega=w) for w in FIG12B_OMEGAS])))
    overlay_figure(list(by_omega.values()), [f"ω = {w:g}" for w in by_omega], FIGURES / "fig12b.png",
                   "figure 12(b): final deposits near ν = π, δ = 30°", window=(PI - 1.0, PI + 1.0))
    sections.append(("Figure 12", ["fig12a.png", "fig12b.png"], claims.fig12a(r12a) + claims.fig12b(by_omega, OMEGA_SH),
                     f"(b) overlays ω ∈ {{{', '.join(f'{w:g}' for w in FIG12B_OMEGAS)}}}; ω_sh = {OMEGA_SH:.4f}."))

    # Figure 13: the sweep ω × δ of a uniform layer, N = 512.
    base = scene("fig13a")
    points = [(d, w) for d in FIG13_DELTAS for w in FIG13_OMEGAS]
    results = timer.solve("fig13 sweep", [friction(base, d).replace(omega=w) for d, w in points])
    table = {}
    for point, r in zip(points, results):
        crest = claims.major_axis_dune(r)
        table[point] = (r.summary["shed_fraction"], None if crest is None else crest.height)
    marks = [(OMEGA_SH, "ω_sh")]
    sweep_figure(FIGURES / "fig13a.png", FIG13_OMEGAS,
                 {f"δ = {d:g}°": [100 * table[d, w][0] for w in FIG13_OMEGAS] for d in FIG13_DELTAS},
                 "ω", "mass shed (%)", "figure 13(a): uniform layer H = 1, N = 512", marks)
    sweep_figure(FIGURES / "fig13b.png", FIG13_OMEGAS,
                 {f"δ = {d:g}°": [table[d, w][1] or np.nan for w in FIG13_OMEGAS] for d in FIG13_DELTAS},
                 "ω", "H_max of the dune at ν = π", "figure 13(b): no point where no dune", marks)
    sections.append(("Figure 13", ["fig13a.png", "fig13b.png"], claims.fig13(table, OMEGA_SH),
                     f"Sweep of scenes/fig13a.toml: δ = φ ∈ {{{', '.join(f'{d:g}' for d in FIG13_DELTAS)}}}° × "
                     f"ω ∈ {{{', '.join(f'{w:g}' for w in FIG13_OMEGAS)}}}, N = 512, one batch. H_max is the crest "
                     "within 0.5 rad of ν = π (none if it does not top the initial layer)."))

    # Figure 14: a dune breaking at the major axis, pre-critical; zones overlaid.
    s14a = scene("fig14a")
    r14a = timer.solve("fig14a", s14a)
    deposit_figure(r14a, FIGURES / "fig14a.png", zones=zones(s14a.mu_e, s14a.omega, s14a.delta_deg))
    base = scene("fig14b")
    by_delta = dict(zip(FIG14B_DELTAS, timer.solve("fig14b", [friction(base, d) for d in FIG14B_DELTAS])))
    overlay_figure(list(by_delta.values()), [f"δ = {d:g}°" for d in by_delta], FIGURES / "fig14b.png",
                   "figure 14(b): final deposits after a dune at ν = π breaks, ω = 0.34")
    sections.append(("Figure 14", ["fig14a.png", "fig14b.png"], claims.fig14a(r14a) + claims.fig14b(by_delta),
                     "Shading (a): A = acceleration zone |b₂| > f₂ = |b₁| tan δ, D = deceleration zone "
                     "(grey, lighter where f₂ − |b₂| is larger), from `regolith_ref.zones`."))

    # Figure 15.
    r15a = timer.solve("fig15a", scene("fig15a"))
    deposit_figure(r15a, FIGURES / "fig15a.png")
    r15b = timer.solve("fig15b", scene("fig15b"))
    deposit_figure(r15b, FIGURES / "fig15b.png")
    sections.append(("Figure 15", ["fig15a.png", "fig15b.png"], claims.fig15a(r15a) + claims.fig15b(r15b), ""))

    # Figure 16: dunes at π/4 and 3π/4, ω = 1.0.
    base = scene("fig16")
    cases = [(n, d) for n in (PI / 4, 3 * PI / 4) for d in FIG16_DELTAS]
    by_case = dict(zip(cases, timer.solve("fig16", [friction(dune_at(base, n), d) for n, d in cases])))
    overlay_figure(list(by_case.values()), [f"{'π/4' if n < PI / 2 else '3π/4'}, δ = {d:g}°" for n, d in cases],
                   FIGURES / "fig16.png", "figure 16: dunes at π/4 (solid) and 3π/4 (dashed), ω = 1.0",
                   styles=["-" if n < PI / 2 else "--" for n, _ in cases])
    sections.append(("Figure 16", ["fig16.png"], claims.fig16(by_case),
                     f"δ = φ ∈ {{{', '.join(f'{d:g}' for d in FIG16_DELTAS)}}}°."))

    # Figure 17: a 3π/4 dune pre- and post-critical; zones overlaid.
    verdicts = []
    for name, check in (("fig17a", claims.fig17a), ("fig17b", claims.fig17b)):
        s = scene(name)
        r = timer.solve(name, s)
        deposit_figure(r, FIGURES / f"{name}.png", zones=zones(s.mu_e, s.omega, s.delta_deg))
        verdicts += check(r)
    sections.append(("Figure 17", ["fig17a.png", "fig17b.png"], verdicts, ""))

    # Figure 18(a): the sweep ν0 × ω, δ = 20°, N = 512; 18(b).
    base = scene("fig18a")
    points = [(n, w) for n in FIG18A_NU0 for w in FIG18A_OMEGAS]
    results = timer.solve("fig18a sweep", [dune_at(base, n).replace(omega=w) for n, w in points])
    table = {p: r.summary["shed_fraction"] for p, r in zip(points, results)}
    minor = {w: claims.retained(r, PI / 2) for (n, w), r in zip(points, results) if n == PI / 2}
    names = {PI / 4: "π/4", PI / 2: "π/2", 3 * PI / 4: "3π/4", PI: "π"}
    sweep_figure(FIGURES / "fig18a.png", FIG18A_OMEGAS,
                 {f"ν0 = {names[n]}": [100 * table[n, w] for w in FIG18A_OMEGAS] for n in FIG18A_NU0},
                 "ω", "mass shed (%)", "figure 18(a): dunes at ν0, δ = 20°, N = 512", marks)
    r18b = timer.solve("fig18b", scene("fig18b"))
    deposit_figure(r18b, FIGURES / "fig18b.png")
    sections.append(("Figure 18", ["fig18a.png", "fig18b.png"], claims.fig18a(table, OMEGA_SH, minor) + claims.fig18b(r18b),
                     f"(a) sweeps scenes/fig18a.toml: ν0 ∈ {{π/4, π/2, 3π/4, π}} × ω ∈ "
                     f"{{{', '.join(f'{w:g}' for w in FIG18A_OMEGAS)}}}, one batch. The shed fraction counts the "
                     "base layer (H = 0.05 everywhere) as well as the dune."))

    _write(sections, timer)


def _overlay_equipotential(path, result, e, s):
    from regolith_ref import plots
    fig, ax = plots.plt.subplots(figsize=(8, 4.2))
    plots.profile_axes(ax, result.nu, [(f"t = {result.t[-1]:g}", result.H[-1])], s.omega)
    ax.plot(result.nu, e.H, "--", color="C1", label="equal-area equipotential (4.4)")
    ax.legend(fontsize=7, loc="upper left")
    ax.set_title(f"figure 10: ω = {s.omega:g}, δ = φ = {s.delta_deg:g}°, N = {s.cells}")
    plots._save(fig, path)


def _write(sections, timer):
    all_verdicts = [v for _, _, vs, _ in sections for v in vs]
    held = sum(v.holds for v in all_verdicts)
    lines = [
        "_Generated by `python reports/make_paper.py` — do not edit by hand._",
        "",
        "# The paper's §4 reproduced: figures 10–18",
        "",
        f"Machine: {platform.machine()}, {platform.python_implementation()} {platform.python_version()}; "
        f"total solver wall time {sum(timer.walls.values()):.0f} s, single-threaded NumPy.",
        "",
        "Every panel has a scene in `scenes/` (μ_E = 0.4, ε = 0.004, δ = φ). Dune panels (14–18) start from",
        "the same Gaussian in H — amplitude 3, width 0.15 rad, on a base layer 0.05 — since the paper gives",
        "no height or width. Panels run at N = 1024 to rest (or t_end = 100); the sweeps at N = 512.",
        f"A *dune* is a crest with prominence ≥ {claims.DUNE_PROMINENCE:g} × the profile's tallest crest",
        "(`regolith_ref.deposits`); prograde is +ν (ω > 0). The checks live in `reports/paper_claims.py`;",
        "`tests/test_paper.py` runs them on CI-sized scenes.",
        "",
        f"**{held} of {len(all_verdicts)} claims reproduced.**",
        "",
        "| figure | the paper says | we measure | verdict |",
        "|---|---|---|---|",
    ]
    for v in all_verdicts:
        lines.append(f"| {v.figure} | {v.claim} | {v.evidence} | {'reproduced' if v.holds else '**differs**'} |")
    lines.append("")
    for title, figures, verdicts, note in sections:
        lines += [f"## {title}", ""]
        if note:
            lines += [note, ""]
        for f in figures:
            lines += [f"![{f}](figures/paper/{f})", ""]
    lines += ["## Solver wall times", "", "| run | wall (s) |", "|---|---|"]
    lines += [f"| {k} | {w:.1f} |" for k, w in timer.walls.items()]
    lines += mixture_section()
    (ROOT / "reports" / "paper.md").write_text("\n".join(lines) + "\n")


def mixture_section():
    """§5 (figures 19–20) is generated by reports/make_mixture.py; paper.md carries it as its own section."""
    path = ROOT / "reports" / "mixture.md"
    if not path.exists():
        return ["", "## §5: binary mixtures (figures 19–20)", "", "Run `python reports/make_mixture.py`.", ""]
    body = [line for line in path.read_text().splitlines() if not line.startswith("_Generated by")]
    body = [("#" + line if line.startswith("#") else line) for line in body]
    return ["", "## §5: binary mixtures (figures 19–20), from `reports/make_mixture.py`", "", *body, ""]


if __name__ == "__main__":
    main()
