"""Regenerate reports/convergence.md: the manufactured-solution convergence study (issue 4).

Run from the repository root: ``python -m reports.make_convergence [--backend numpy|numba]`` (the
compiled backend by default where Numba is installed: the same errors bit for bit; the header says
how long it took). The exact fields and their residual sources are generated code (derivation/mms.py); the
reduced CI versions of every study are in tests/solver/test_convergence.py.
"""

import argparse
import math
import pathlib
import platform
import time

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parent.parent

from regolith_ref import Scene, solve  # noqa: E402
from regolith_ref.conformance.manufactured import errors, exact, orders, residual_source  # noqa: E402
from reports import backend as backends  # noqa: E402

FIGURES = ROOT / "reports" / "figures" / "convergence"
CELLS = (32, 64, 128, 256, 512, 1024)
T_END = 1.0
BASE = dict(mu_e=0.4, omega=0.34, delta_deg=4.0, epsilon=0.004, t_end=T_END, cfl=0.3)
LIMITERS = (("none", 1.0), ("minmod", 1.0), ("mc", 2.0))
INTEGRATORS = ("ssp-rk2", "ssp-rk3")
KEYS = ("h_L1", "h_Linf", "u_L1", "u_Linf")
SWITCHES = ("coriolis", "curvature", "pressure")


def spatial_study(base):
    study = {}
    for limiter, theta in LIMITERS:
        for integrator in INTEGRATORS:
            rows = [errors(Scene(cells=n, limiter=limiter, theta=theta, integrator=integrator, **base)) for n in CELLS]
            study[limiter, integrator] = rows
    return study


def switch_study(base):
    """Each switch off, with the source of the model without that term and, as the control, with
    the full model's source: the first converges, the second keeps the removed term's O(1) error."""
    study = {}
    for term in SWITCHES:
        scenes = [Scene(cells=n, limiter="none", **{**base, term: False}) for n in CELLS[:-1]]
        study[term] = ([errors(s, without=term) for s in scenes], [errors(s) for s in scenes])
    return study


def final_state(scene):
    x = (np.arange(scene.cells) + 0.5) * 2 * math.pi / scene.cells
    r = solve(scene, source=residual_source(scene), initial_state=exact(scene, x, 0.0))
    return r.h[-1], r.summary["steps"]


CFLS = (0.5, 0.4, 0.3, 0.2, 0.1, 0.05, 0.025)
REFERENCE_CFL = 0.0025


def timestep_study(base):
    """At fixed N: the error against the exact fields (spatial error dominates: flat in the CFL)
    and the difference to a run with CFL 0.0025 (the temporal error alone: the integrator's order)."""
    study = {}
    for integrator in INTEGRATORS:
        for n in (64, 256):
            scene = Scene(cells=n, limiter="none", integrator=integrator, **base)
            h_ref, _ = final_state(scene.replace(cfl=REFERENCE_CFL))
            x = (np.arange(n) + 0.5) * 2 * math.pi / n
            h_exact = exact(scene, x, T_END)[0]
            dnu = 2 * math.pi / n
            rows = []
            for cfl in CFLS:
                h, steps = final_state(scene.replace(cfl=cfl))
                rows.append((cfl, steps, dnu * np.abs(h - h_exact).sum(), dnu * np.abs(h - h_ref).sum()))
            study[integrator, n] = rows
    return study


def _fmt_orders(rows, key):
    return ["—"] + [f"{o[key]:.2f}" for o in orders(rows)]


def spatial_table(study):
    lines = []
    for (limiter, integrator), rows in study.items():
        name = {"none": "unlimited (central slopes)", "minmod": "minmod θ = 1", "mc": "MC (θ = 2)"}[limiter]
        lines += [f"**{name}, {integrator}**", "",
                  "| N | steps | L1(h) | order | L∞(h) | order | L1(ū₂) | order | L∞(ū₂) | order |",
                  "|---|---|---|---|---|---|---|---|---|---|"]
        ords = {key: _fmt_orders(rows, key) for key in KEYS}
        for i, (n, row) in enumerate(zip(CELLS, rows)):
            cells = " | ".join(f"{row[key]:.3e} | {ords[key][i]}" for key in KEYS)
            lines.append(f"| {n} | {row['steps']} | {cells} |")
        lines.append("")
    return lines


def spatial_figure(study):
    fig, axes = plt.subplots(2, 3, figsize=(13, 7.5), sharex=True, sharey="row")
    n = np.array(CELLS, float)
    for row, field in enumerate(("h", "u")):
        for col, (limiter, _) in enumerate(LIMITERS):
            ax = axes[row, col]
            for integrator, style in (("ssp-rk2", "-"), ("ssp-rk3", ":")):
                rows = study[limiter, integrator]
                for norm, marker in (("L1", "o"), ("Linf", "s")):
                    ax.loglog(n, [r[f"{field}_{norm}"] for r in rows], style, marker=marker, ms=3,
                              label=f"{norm.replace('inf', '∞')}, {integrator}")
            scale = study[limiter, "ssp-rk2"][0][f"{field}_L1"]
            ax.loglog(n, scale * (n / n[0]) ** -2.0, "k--", lw=0.8, label="N⁻²")
            ax.loglog(n, scale * (n / n[0]) ** -1.0, "k-.", lw=0.8, label="N⁻¹")
            ax.set_title(f"{'depth h' if field == 'h' else 'velocity ū₂'}, limiter {limiter}")
            ax.grid(True, which="both", lw=0.3)
            if row == 1:
                ax.set_xlabel("N")
    for ax in axes[:, 0]:
        ax.set_ylabel(f"error at t = {T_END:g}")
    axes[0, 0].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(FIGURES / "spatial.png", dpi=120)
    plt.close(fig)


def timestep_figure(study):
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
    for (integrator, n), rows in study.items():
        cfl = np.array([r[0] for r in rows])
        style = "-" if integrator == "ssp-rk2" else ":"
        axes[0].loglog(cfl, [r[2] for r in rows], style, marker="o", ms=3, label=f"{integrator}, N = {n}")
        axes[1].loglog(cfl, [r[3] for r in rows], style, marker="o", ms=3, label=f"{integrator}, N = {n}")
    c = np.array(CFLS)
    axes[1].loglog(c, 1e-5 * c**2 / c[0] ** 2, "k--", lw=0.8, label="CFL²")
    axes[1].loglog(c, 1e-6 * c**3 / c[0] ** 3, "k-.", lw=0.8, label="CFL³")
    axes[0].set_title("L1(h) against the exact fields")
    axes[1].set_title(f"L1(h) against the same N at CFL {REFERENCE_CFL}")
    for ax in axes:
        ax.set_xlabel("CFL")
        ax.set_xticks(CFLS, [f"{x:g}" for x in CFLS])
        ax.minorticks_off()
        ax.grid(True, which="both", lw=0.3)
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(FIGURES / "timestep.png", dpi=130)
    plt.close(fig)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    backends.add_argument(parser)
    args = parser.parse_args(argv)
    FIGURES.mkdir(parents=True, exist_ok=True)
    started = backends.started()
    backends.warm(args.backend)
    base = {**BASE, "backend": args.backend}
    start = time.perf_counter()
    spatial = spatial_study(base)
    switches = switch_study(base)
    steps = timestep_study(base)
    wall = time.perf_counter() - start
    spatial_figure(spatial)
    timestep_figure(steps)
    lines = [
        "_Generated by `python -m reports.make_convergence` — do not edit by hand._",
        "",
        "",
        "# Convergence: manufactured solutions",
        "",
        f"Machine: {platform.machine()}, {platform.python_implementation()} {platform.python_version()}; "
        f"the whole study took {wall:.0f} s.",
        "",
        "Exact fields H = √g h = 1 + 0.3 sin(ν − t/2), ū₂ = 0.1 + 0.05 cos(ν + t/3) (one sign: smooth",
        "friction; ψ < 0 everywhere, asserted), with the residual of (4.2)–(4.3) added as a source. The",
        "residuals are generated code (derivation/mms.py → regolith_ref/_generated/mms.py), checked",
        "against 50-digit mpmath (tests/test_generated_oracle.py) and, term by term, against the solver's",
        "own kernels differentiated by complex step (tests/derivation/test_mms.py). Scene: μ_E = 0.4,",
        f"ω = 0.34, δ = φ = 4°, ε = 0.004, every term on, CFL 0.3, t = {T_END:g}. Errors are at cell",
        "centres against point values, L1 = Δν Σ|e|, L∞ = max|e|; order = log₂(e_N / e_2N).",
        "",
        "## Spatial convergence",
        "",
        "![spatial convergence](figures/convergence/spatial.png)",
        "",
    ]
    lines += spatial_table(spatial)
    def mean_order(rows, key):  # over N = 64 … 1024
        return math.log2(rows[1][key] / rows[-1][key]) / (len(rows) - 2)

    fin = {lim: orders(spatial[lim, "ssp-rk2"])[-1] for lim, _ in LIMITERS}
    avg = {lim: {key: mean_order(spatial[lim, "ssp-rk2"], key) for key in KEYS} for lim, _ in LIMITERS}
    ratio = [m["h_L1"] / u["h_L1"] for m, u in zip(spatial["minmod", "ssp-rk2"], spatial["none", "ssp-rk2"])][1:]
    lines += [
        "**Reading.** Unlimited, the scheme is second order in every norm (finest pair, L1: "
        f"{fin['none']['h_L1']:.2f} for h, {fin['none']['u_L1']:.2f} for ū₂). The two integrators give the",
        "same errors to three digits: at CFL 0.3 the temporal error is far below the spatial one (see",
        "the Δt study). The limiters clip the smooth extrema, where the reconstruction falls back to",
        "first order over a few cells, so L∞ is near first order and L1 lies between one and two:",
        f"minmod θ = 1 has L1 orders {fin['minmod']['h_L1']:.2f} (h) and {fin['minmod']['u_L1']:.2f} (ū₂) at the finest pair,",
        f"{avg['minmod']['h_L1']:.2f} and {avg['minmod']['u_L1']:.2f} on average over N = 64 … 1024, and is not yet",
        f"in its asymptotic range by N = 1024; its L1(h) error is {min(ratio):.1f}–{max(ratio):.1f}× the unlimited one. MC (θ = 2) is less",
        "dissipative but irregular: it switches between the central and the doubled one-sided slopes",
        "near the extrema, so its pairwise orders scatter (L∞ even grows from N = 128 to 256), while",
        f"its mean L1 orders over N = 64 … 1024 are {avg['mc']['h_L1']:.2f} (h) and {avg['mc']['u_L1']:.2f} (ū₂).",
        "",
        "## Physics switches, term by term",
        "",
        "Each switch off in the scene, run with the residual of the model without that term (left) and,",
        "as a control, with the residual of the full model (right). A correct removal converges at",
        "second order; the control keeps the removed term as an O(1) error that does not converge.",
        "Unlimited, SSP-RK2.",
        "",
        "| switch off | N | L1(h) | order | L1(ū₂) | order | control L1(h) | control L1(ū₂) |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for term, (good, control) in switches.items():
        oh, ou = _fmt_orders(good, "h_L1"), _fmt_orders(good, "u_L1")
        for i, (n, g, c) in enumerate(zip(CELLS, good, control)):
            lines.append(f"| {term if i == 0 else ''} | {n} | {g['h_L1']:.3e} | {oh[i]} | {g['u_L1']:.3e} | {ou[i]} | "
                         f"{c['h_L1']:.3e} | {c['u_L1']:.3e} |")
    lines += [
        "",
        "Friction and tangential gravity have no scene switch: friction off is δ = 0, and the generated",
        "`source_without_friction` equals `source` at tan δ = 0 (tested); `source_without_gravity`",
        "differs from `source` by exactly √g b₂ q₁ (checked in the notebook and by complex step).",
        "",
        "## Time step",
        "",
        "![time step study](figures/convergence/timestep.png)",
        "",
        "`vs exact`: the error against the exact fields; it does not improve as Δt is refined, because",
        "at these N the spatial error dominates. `vs small Δt`: the difference to the same N run at",
        f"CFL {REFERENCE_CFL}, i.e. the temporal error of the integrator alone, with its observed order.",
        "",
    ]
    for (integrator, n), rows in steps.items():
        lines += [f"**{integrator}, N = {n}**", "", "| CFL | steps | L1(h) vs exact | L1(h) vs small Δt | order |",
                  "|---|---|---|---|---|"]
        for i, (cfl, nsteps, e_exact, e_time) in enumerate(rows):
            order = "—" if i == 0 else f"{math.log(rows[i - 1][3] / e_time) / math.log(rows[i - 1][0] / cfl):.2f}"
            lines.append(f"| {cfl:g} | {nsteps} | {e_exact:.4e} | {e_time:.3e} | {order} |")
        lines.append("")
    lines += [
        "**Reading.** The temporal error is second order for SSP-RK2 and third order for SSP-RK3, and",
        "at every CFL ≤ 0.5 it is at least 60× below the spatial error, so the CFL number buys",
        "speed, not accuracy, on smooth flow: the largest stable CFL is the efficient choice.",
        "",
    ]
    lines[1] = backends.regenerated(started, args.backend)
    (ROOT / "reports" / "convergence.md").write_text("\n".join(lines))


if __name__ == "__main__":
    main()
