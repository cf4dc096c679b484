"""Regenerate reports/equipotential.md: figure 10 as a convergence study, the lake at rest, ω_th.

    python -m reports.make_equipotential [--quick] [--backend numpy|numba]

(the compiled backend by default where Numba is installed: the same results bit for bit; the
header says how long it took)

1. Figure 10 (δ = φ = 0.1°, uniform H = 1, ω = 0.34 and 0.76): L1 distance of H at t_end to the
   equal-area equipotential (4.4) against N, its observed order, the moving fraction left at t_end
   and the settling times (moving fraction below 1 % and 0.1 % for good).
2. The friction floor: the same distance against δ → 0 at fixed N; and for φ > δ the distance
   to (4.4) and to the static balance with the earth-pressure factor k_act, k_pass.
3. Lake at rest: start at the equipotential deposit with δ = 0 and measure the spurious velocity
   and drift after a long run, against N, for both reconstructed variables (m and ū₂).
4. A uniform layer on a smooth body (δ = 0) spun at exactly ω_th, where b₂ ≡ 0: with the O(ε)
   pressure off it must stay at rest; with it on the O(ε) pressure gradient of a uniform layer is
   a real force.
"""

import argparse
import math
import pathlib
import sys
import time

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parent.parent
from regolith_ref import Body, Scene, solve  # noqa: E402
from reports import backend as backends  # noqa: E402
from regolith_ref.analysis.equipotential import equipotential
from regolith_ref._generated import statics  # noqa: E402
from regolith_ref.analysis.settling import settling_time  # noqa: E402


def l1(H, ref):
    return float(np.sum(np.abs(H - ref)) / np.sum(ref))


def settled(r, level):
    """The first time after which the moving mass fraction (mass in cells with m ≠ 0) stays at
    most ``level``, from the fraction the solver keeps after every step
    (``regolith_ref.analysis.settling.settling_time``); None if it does not by t_end."""
    return settling_time(r.history["history_t"], r.history["history_moving_fraction"], level)


def fig10_rows(sizes, t_end, backend):
    rows = []
    for omega in (0.34, 0.76):
        for cells in sizes:
            scene = Scene(omega=omega, delta_deg=0.1, cells=cells, t_end=t_end,
                          output_times=tuple(np.arange(1.0, t_end, 1.0)))
            cpu = time.process_time()
            r = solve(scene.replace(backend=backend))
            rows.append((omega, cells, l1(r.H[-1], equipotential(scene).H), r.summary["moving_fraction"],
                         settled(r, 1e-2), settled(r, 1e-3), r.summary["stopped"], time.process_time() - cpu))
            print("fig10", rows[-1], file=sys.stderr)
    return rows


def _time(t):
    return "> t_end" if t is None else f"{t:g}"


def _rates(rows):
    """Observed order log₂(e_N/e_2N) of each row against the row before it at the same ω."""
    rates = []
    for i, row in enumerate(rows):
        before = rows[i - 1] if i and rows[i - 1][0] == row[0] else None
        rates.append("" if before is None else f"{np.log2(before[2] / row[2]):.2f}")
    return rates


def delta_rows(cells, t_end, backend):
    rows = []
    for delta in (1.0, 0.3, 0.1, 0.03, 0.01):
        scene = Scene(omega=0.34, delta_deg=delta, cells=cells, t_end=t_end)
        r = solve(scene.replace(backend=backend))
        rows.append((delta, l1(r.H[-1], equipotential(scene).H), r.summary["moving_fraction"]))
        print("delta", rows[-1], file=sys.stderr)
    return rows


def phi_rows(cells, t_end, backend):
    """Figure 10 with the internal friction φ above δ = 0.1°: the deposit at t_end against (4.4) and
    against the static balance with k_act and with k_pass."""
    rows = []
    for phi in (0.1, 10.0, 30.0):
        for omega in (0.34, 0.76):
            scene = Scene(omega=omega, delta_deg=0.1, phi_deg=phi, cells=cells, t_end=t_end)
            k_act = statics.earth_pressure_active(math.radians(phi), math.radians(0.1))
            k_pass = statics.earth_pressure_passive(math.radians(phi), math.radians(0.1))
            r = solve(scene.replace(backend=backend))
            rows.append((phi, omega, k_act, k_pass, r.summary["moving_fraction"],
                         *(l1(r.H[-1], equipotential(scene, k=k).H) for k in (None, k_act, k_pass))))
            print("phi", rows[-1], file=sys.stderr)
    return rows


def lake_rows(sizes, t_end, backend):
    rows = []
    for variables in ("momentum", "velocity", "equilibrium"):
        for cells in sizes:
            scene = Scene(omega=0.34, delta_deg=0.0, cells=cells, t_end=t_end, variables=variables,
                          output_times=(1.0,))
            eq = equipotential(scene)
            r = solve(scene.replace(backend=backend), initial_state=(eq.h, np.zeros(cells)))
            at_1 = int(np.flatnonzero(r.t == 1.0)[0])  # snapshot 0 is the initial state (t = 0)
            rows.append((variables, cells, float(np.max(np.abs(r.u[at_1]))), float(np.max(np.abs(r.u[-1]))),
                         l1(r.H[-1], eq.H)))
            print("lake", rows[-1], file=sys.stderr)
    return rows


def omega_th_rows(cells, t_end, backend):
    body = Body(0.4)
    rows = []
    for pressure in (False, True):
        scene = Scene(omega=body.omega_th, delta_deg=0.0, cells=cells, t_end=t_end, pressure=pressure)
        r = solve(scene.replace(backend=backend))
        rows.append((pressure, float(np.max(np.abs(r.u[-1]))), float(np.max(np.abs(r.H[-1] - 1.0))),
                     r.summary["t_final"]))
    return rows


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true")
    backends.add_argument(parser)
    args = parser.parse_args(argv)
    started = backends.started()
    backends.warm(args.backend)
    backend = args.backend
    sizes = (128, 256) if args.quick else (256, 512, 1024, 2048, 4096)
    t_end = 50.0 if args.quick else 200.0
    f10 = fig10_rows(sizes, t_end, backend)
    dl = delta_rows(128 if args.quick else 512, t_end, backend)
    ph = phi_rows(128 if args.quick else 512, t_end, backend)
    lake = lake_rows((64, 128) if args.quick else (128, 256, 512, 1024), 20.0 if args.quick else 100.0, backend)
    th = omega_th_rows(256, 20.0, backend)
    out = ["_Generated by `python -m reports.make_equipotential` — do not edit by hand._", "", "",
           "# The equipotential (4.4), the lake at rest and ω_th", "",
           f"## Figure 10 against N (δ = φ = 0.1°, t_end = {t_end:g})", "",
           "| ω | N | L1(H − H_eq)/ΣH_eq | order | moving fraction at t_end | moving < 1 % from t = | "
           "moving < 0.1 % from t = | at rest | CPU (s) |", "|---|---|---|---|---|---|---|---|---|"]
    out += [f"| {o} | {n} | {e:.3e} | {rate} | {mf:.2e} | {_time(t2)} | {_time(t3)} | {st} | {c:.1f} |"
            for (o, n, e, mf, t2, t3, st, c), rate in zip(f10, _rates(f10))]
    out += ["", "With δ = 0.1° any deposit whose free-surface slope is within the Coulomb threshold is static, "
            "so the distance cannot fall below a floor of order tan δ / (the equipotential's slope) whatever N "
            "(the observed order is erratic and near 0 once N ≳ 10³: the deposit is one of the static band's, "
            "chosen by the path there — even the output times, which cut steps, move it); the next table "
            "separates the friction limit. Time to rest: no run "
            "stops outright (a small fraction of the mass keeps moving at t_end, falling with N: films at the "
            "shorelines and the slow sloshing a 0.1° friction leaves), so the table gives the settling time "
            "instead — the first time after which the moving mass fraction stays at most 1 % and at most "
            "0.1 % (`regolith_ref.analysis.settling.settling_time` on the fraction the solver records after every step; "
            "earlier versions of this report read it off the output times, every 1 time unit).", "",
            f"## Figure 10 (ω = 0.34) against δ → 0 at N = {128 if args.quick else 512}", "",
            "| δ (°) | L1(H − H_eq)/ΣH_eq | moving fraction |", "|---|---|---|"]
    out += [f"| {d:g} | {e:.3e} | {mf:.2e} |" for d, e, mf in dl]
    out += ["", f"## Figure 10 with φ > δ: the static balance with the earth-pressure factor (N = "
            f"{128 if args.quick else 512}, δ = 0.1°)", "",
            "For φ ≠ δ the rest state is not (4.4) but the static balance (2.39) with its factor k "
            "(derivation/at_rest.py: h = W_k(C + ∫F_k), k = 1 being (4.4); `equipotential(scene, k=…)`); a "
            "layer at rest has ∂ū₂/∂ν = 0 and so k = k_act in the solver.", "",
            "| φ (°) | ω | k_act | k_pass | moving fraction at t_end | L1 to (4.4) | L1 to k_act | L1 to k_pass "
            "| nearest |", "|---|---|---|---|---|---|---|---|---|"]
    out += [f"| {p:g} | {o} | {ka:.3f} | {kp:.3f} | {mf:.2e} | {e1:.3e} | {ea:.3e} | {ep:.3e} | "
            f"{'—' if ka == kp else ('(4.4)', 'k_act', 'k_pass')[int(np.argmin((e1, ea, ep)))]} |"
            for p, o, ka, kp, mf, e1, ea, ep in ph]
    out += ["", "With φ = δ the three references coincide (k_act = k_pass ≈ 1). With φ > δ the layer does not come "
            "to rest by t_end: as it stretches and compresses the earth-pressure factor switches between k_act "
            "and k_pass (2.38), and with a basal friction of 0.1° little damps that sloshing, so the deposit at "
            "t_end is a moving layer's (the nearest reference is in the last column). The k_act static balance "
            "is what a layer that has stopped must satisfy (to within the friction band); these runs do not get "
            "there.", ""]
    out += ["", "## Lake at rest (start at the equipotential, δ = 0, ω = 0.34)", "",
            "| reconstructed | N | max|ū₂| at t = 1 | max|ū₂| at t_end | L1 drift of H |", "|---|---|---|---|---|"]
    out += [f"| {v} | {n} | {u1:.2e} | {u2:.2e} | {d:.2e} |" for v, n, u1, u2, d in lake]
    out += ["", "**The plain scheme is not well balanced for the equipotential.** With m or ū₂ reconstructed "
            "the truncation error of the pressure gradient against gravity drives a spurious velocity that "
            "falls only slowly with N (max|ū₂| at t_end) while the L1 drift of H falls at close to second "
            "order; neither vanishes. `numerics.variables = \"equilibrium\"` (regolith_ref/numerics/balanced.py) "
            "reconstructs the depth through the constant C of (4.4)'s closed form and writes the source at rest "
            "as a difference of the cell's own equilibrium pressures: the deposit is then a discrete steady "
            "state, exactly (the rows with 0: the run stops at t = 0, `tests/solver/test_balanced.py`). "
            "It costs steps in moving flows (a thin front cell shortens Δt; see its docstring), so it is an "
            "option, not the default.", "",
            "## A uniform layer at ω = ω_th on a smooth body (δ = 0, N = 256, t = 20)", "",
            "| O(ε) pressure | max|ū₂| | max|H − 1| | t_final (0: at rest from the start) |", "|---|---|---|---|"]
    out += [f"| {'on' if p else 'off'} | {u:.2e} | {d:.2e} | {tf:.4g} |" for p, u, d, tf in th]
    out += ["", "b₂ ∝ ω_th² − ω² is zero at ω_th; no double squares exactly to ω_th², so the grid takes b₂ = 0 "
            "when ω² is within rounding of ω_th² (regolith_ref/model/grid.py). With the O(ε) pressure off (the "
            "leading-order model) the layer is then exactly at rest: the run stops at t = 0 "
            "(tests/solver/test_balanced.py). With the pressure on, a uniform H is not an equilibrium at O(ε) "
            "(ψ = √g b₁ varies along the body), so the layer moves at O(ε) — the paper's statement is leading order.", ""]
    out[1] = backends.regenerated(started, backend)
    path = ROOT / "reports" / "equipotential.md"
    tmp = path.with_suffix(".tmp")
    tmp.write_text("\n".join(out) + "\n")
    tmp.replace(path)


if __name__ == "__main__":
    main()
