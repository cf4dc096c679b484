"""Regenerate reports/performance.md: the speed/accuracy trade of every numerical knob.

    python -m reports.make_performance [--quick] [--from-data]

1. Work-precision on the manufactured solution (every term on, regolith_ref/conformance/manufactured.py): L1 error of
   h at t = 1 against CPU time, for cells × limiter (minmod θ = 1, 1.5, MC, none) × integrator
   (SSP-RK2, SSP-RK3) × CFL (0.2, 0.4).
2. Work-precision on figure 10 (δ = φ = 0.1°, ω = 0.34, uniform H = 1, t = 100): L1 distance of
   H to the equal-area equipotential (4.4), for cells × limiter × integrator at CFL 0.4 — an
   error with a friction floor (reports/convergence.md and solver.md discuss it).
3. The presets (``numerics.preset``) with their measured error and time.
4. µs per cell-step (benchmarks/bench_solver.py, reports/data/benchmark.json) and the
   shallow-water comparison with PyClaw (benchmarks/pyclaw_stoker.py, reports/pyclaw_stoker.md).
CPU times are ``time.process_time`` on this machine; on a shared machine they still carry noise
of tens of per cent, so read the diagrams for orders of magnitude and Pareto shape.
"""

import argparse
import json
import pathlib
import platform
import sys
import time

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parent.parent
from regolith_ref import Scene, solve  # noqa: E402
from regolith_ref.analysis.equipotential import equipotential
from regolith_ref.model.presets import PRESETS  # noqa: E402
from regolith_ref.conformance.manufactured import exact, residual_source  # noqa: E402

FIG = ROOT / "reports" / "figures" / "performance"
# MC reconstructs ū₂ ("velocity"): with m it collapses Δt at dry fronts (figure 10, N = 64, t = 5:
# 378 481 steps against 70), see the report.
LIMITERS = (("minmod", 1.0), ("minmod", 1.5), ("mc", 2.0), ("none", 1.0))
VARIABLES = {"mc": "velocity"}
INTEGRATORS = ("ssp-rk2", "ssp-rk3")


def _label(limiter, theta):
    return f"minmod θ={theta:g}" if limiter == "minmod" else f"{limiter} ({VARIABLES.get(limiter, 'm')})"


def mms_case(cells, limiter, theta, integrator, cfl, t_end=1.0):
    scene = Scene(omega=0.34, delta_deg=4.0, cells=cells, t_end=t_end, limiter=limiter, theta=theta,
                  integrator=integrator, cfl=cfl, variables=VARIABLES.get(limiter, "momentum"))
    x = (np.arange(cells) + 0.5) * 2 * np.pi / cells
    source, start = residual_source(scene), exact(scene, x, 0.0)
    cpu = time.process_time()
    r = solve(scene, source=source, initial_state=start)
    cpu = time.process_time() - cpu
    h = exact(scene, x, t_end)[0]
    return {"error": float(np.mean(np.abs(r.h[-1] - h)) / np.mean(h)), "cpu_s": cpu, "steps": r.summary["steps"]}


def fig10_case(cells, limiter, theta, integrator, cfl, t_end=100.0):
    scene = Scene(omega=0.34, delta_deg=0.1, cells=cells, t_end=t_end, limiter=limiter, theta=theta,
                  integrator=integrator, cfl=cfl, variables=VARIABLES.get(limiter, "momentum"))
    cpu = time.process_time()
    r = solve(scene)
    cpu = time.process_time() - cpu
    e = equipotential(scene)
    return {"error": float(np.sum(np.abs(r.H[-1] - e.H)) / np.sum(e.H)), "cpu_s": cpu, "steps": r.summary["steps"]}


def sweep(case, sizes, cfls, limiters=LIMITERS):
    rows = []
    for limiter, theta in limiters:
        for integrator in INTEGRATORS:
            for cfl in cfls:
                for cells in sizes:
                    row = case(cells, limiter, theta, integrator, cfl)
                    row.update(cells=cells, limiter=limiter, theta=theta, integrator=integrator, cfl=cfl)
                    rows.append(row)
                    print(f"  {case.__name__} N={cells} {_label(limiter, theta)} {integrator} cfl={cfl}: "
                          f"{row['error']:.3e} in {row['cpu_s']:.2f} s", file=sys.stderr)
    return rows


def pareto(rows):
    """The rows no other row beats in both error and time."""
    return [r for r in rows if not any(o["error"] < r["error"] and o["cpu_s"] < r["cpu_s"] for o in rows)]


def diagram(rows, path, title):
    fig, ax = plt.subplots(figsize=(7.5, 5))
    for limiter, theta in LIMITERS:
        for integrator, marker in zip(INTEGRATORS, "os"):
            for cfl, fill in zip(sorted({r["cfl"] for r in rows}), ("none", "full")):
                sel = [r for r in rows if (r["limiter"], r["theta"], r["integrator"], r["cfl"]) ==
                       (limiter, theta, integrator, cfl)]
                if not sel:
                    continue
                line, = ax.loglog([r["cpu_s"] for r in sel], [r["error"] for r in sel], marker=marker,
                                  fillstyle=fill, lw=0.8, label=f"{_label(limiter, theta)}, {integrator}, cfl {cfl}")
    front = sorted(pareto(rows), key=lambda r: r["cpu_s"])
    ax.loglog([r["cpu_s"] for r in front], [r["error"] for r in front], "k--", lw=1.5, label="Pareto front")
    ax.set_xlabel("CPU time (s)")
    ax.set_ylabel("relative L1 error")
    ax.set_title(title)
    ax.legend(fontsize=6, ncol=2)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def table(rows):
    lines = ["| N | limiter | integrator | CFL | error | CPU (s) | steps | Pareto |", "|---|---|---|---|---|---|---|---|"]
    front = pareto(rows)
    for r in sorted(rows, key=lambda r: (r["cells"], r["limiter"], r["theta"], r["integrator"], r["cfl"])):
        lines.append(f"| {r['cells']} | {_label(r['limiter'], r['theta'])} | {r['integrator']} | {r['cfl']} | "
                     f"{r['error']:.3e} | {r['cpu_s']:.2f} | {r['steps']} | {'✓' if r in front else ''} |")
    return "\n".join(lines)


def preset_rows(quick):
    rows = []
    for name, knobs in PRESETS.items():
        for cells in ((64, 128) if quick else (128, 256, 512)):
            row = mms_case(cells, knobs["limiter"], knobs["theta"], knobs["integrator"], knobs["cfl"])
            f10 = fig10_case(cells, knobs["limiter"], knobs["theta"], knobs["integrator"], knobs["cfl"],
                             t_end=20.0 if quick else 100.0)
            rows.append({"preset": name, "cells": cells, **knobs, "mms_error": row["error"], "mms_cpu_s": row["cpu_s"],
                         "fig10_error": f10["error"], "fig10_cpu_s": f10["cpu_s"]})
    return rows


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="small sizes (a smoke run of the script)")
    parser.add_argument("--from-data", action="store_true",
                        help="the work-precision sections from reports/data/work_precision.json (their last full run) "
                             "instead of rerunning them: for a new benchmark's tables alone")
    args = parser.parse_args(argv)
    started = time.perf_counter()
    FIG.mkdir(parents=True, exist_ok=True)
    if args.from_data:
        stored = json.loads((ROOT / "reports" / "data" / "work_precision.json").read_text())
        mms, f10, presets = stored["mms"], stored["fig10"], stored["presets"]
    else:
        mms = sweep(mms_case, (32, 64) if args.quick else (64, 128, 256, 512), (0.2, 0.4))
        # Unlimited reconstruction is left out of figure 10: at its dry fronts it oscillates (measured at
        # N = 128: L1 error 1.06 against 0.02 for minmod, in 51 s against 2 s).
        f10 = sweep(lambda *a: fig10_case(*a, t_end=20.0 if args.quick else 100.0),
                    (64,) if args.quick else (128, 256, 512), (0.4,), limiters=[lt for lt in LIMITERS if lt[0] != "none"])
        diagram(mms, FIG / "work_precision_mms.png", "Manufactured solution, t = 1 (every term on)")
        diagram(f10, FIG / "work_precision_fig10.png", "Figure 10, ω = 0.34, δ = 0.1°, t = 100: H vs (4.4)")
        presets = preset_rows(args.quick)
    bench = json.loads((ROOT / "reports" / "data" / "benchmark.json").read_text()) \
        if (ROOT / "reports" / "data" / "benchmark.json").exists() else None
    pyclaw = (ROOT / "reports" / "pyclaw_stoker.md").read_text() if (ROOT / "reports" / "pyclaw_stoker.md").exists() else ""
    out = [
        "_Generated by `python -m reports.make_performance` (and `python -m benchmarks.bench_solver`, "
        "`python -m benchmarks.bench_backends`, `python -m benchmarks.pyclaw_stoker`) — do not edit by hand._", "",
        "# Performance: what each knob costs and buys", "",
        f"Machine: {platform.machine()}, {__import__('os').cpu_count()} cores, CPython {platform.python_version()}, "
        f"NumPy {np.__version__}; single-threaded NumPy, CPU time.", "",
        "## Presets", "",
        "`[numerics] preset = \"draft\" | \"standard\" | \"reference\"` sets the limiter, θ, integrator and CFL "
        "(any of them given explicitly wins); `cells` stays the scene's choice. Chosen from the Pareto fronts below.", "",
        "| preset | limiter | θ | integrator | CFL | N | MMS error | MMS CPU (s) | fig. 10 error | fig. 10 CPU (s) |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in presets:
        out.append(f"| {r['preset']} | {r['limiter']} | {r['theta']:g} | {r['integrator']} | {r['cfl']} | {r['cells']} | "
                   f"{r['mms_error']:.3e} | {r['mms_cpu_s']:.2f} | {r['fig10_error']:.3e} | {r['fig10_cpu_s']:.2f} |")
    out += ["", "## Work-precision: manufactured solution", "",
            "![MMS work-precision](figures/performance/work_precision_mms.png)", "", table(mms), "",
            "## Work-precision: figure 10 against the equipotential", "",
            "The figure-10 error has a floor set by the friction angle (δ = 0.1° holds any deposit whose "
            "free-surface slope is within the Coulomb threshold), so past some N it stops falling whatever the knobs. "
            "Unlimited reconstruction is not shown: at the dry fronts it oscillates (N = 128: L1 error 1.06 against "
            "0.02 for minmod, 25× the time). MC runs reconstruct ū₂ (with m it collapses Δt at the fronts).", "",
            "![fig10 work-precision](figures/performance/work_precision_fig10.png)", "", table(f10), ""]
    if bench:
        m = bench["machine"]
        out += ["## µs per cell-step", "", f"`python -m benchmarks.bench_solver` on {m['machine']}, {m['cpus']} cores, "
                f"Python {m['python']}, NumPy {m['numpy']}.", "",
                "| N | batch | steps | µs/cell-step (CPU) | µs/cell-step (wall) |", "|---|---|---|---|---|"]
        out += [f"| {r['cells']} | {r['batch']} | {r['steps']} | {r['us_per_cell_step_cpu']:.3f} | "
                f"{r['us_per_cell_step_wall']:.3f} |" for r in bench["rows"]]
        rest = bench["fig11a_to_rest"]
        out += ["", f"Figure 11(a) at N = {rest['cells']} to rest (t = {rest['t_final']:.2f}, stopped = {rest['stopped']}, "
                f"{rest['steps']} steps): {rest['cpu_s']:.2f} s CPU, {rest['wall_s']:.2f} s wall.", "",
                "Targets from issue 4: ≤ 0.5 µs per cell-step for one scene at N = 1024, ≤ 0.25 µs for a batch "
                "of 64, figure 11(a) at N = 1024 to rest in ≤ 15 s.", "", _verdict(bench), "",
                "Where the time goes (line profiles of the N = 1024 cases): at one scene, NumPy's cost per call "
                "(≈ 0.5–0.8 µs for an operation on 10³ elements) over ≈ 180 calls per stage; in a batch, the "
                "elements those calls touch (≈ 0.5 ns per element-operation, ≈ 200 element-operations per cell "
                "and stage). What was done about each: the geometry of every kernel (1/g, α/g², √g b₁, …) is "
                "evaluated once per scene (`kernels.face_coefficients`, `cell_coefficients`); the face and cell "
                "kernels are straight-line programs (derivation/codegen/program.py) that multiply the smallest arrays "
                "first and drop each temporary after its last use, so a block's working set stays in cache; "
                "q₁ and m are reconstructed as one stacked array; the limiter's θ = 1 path is the two-argument "
                "minmod; ψ for shedding comes from the next step's tendencies; a large batch advances block by "
                "block (`BLOCK_CELLS`), every stage of a block at once. Tried and not kept: threads over blocks "
                "(slower on this machine: the two cores' loops contend), per-scene constants as full rows, a "
                "ghost-cell reconstruction.", ""]
    backends = json.loads((ROOT / "reports" / "data" / "backends.json").read_text()) \
        if (ROOT / "reports" / "data" / "backends.json").exists() else None
    if backends:
        out += backends_section(backends)
    if pyclaw:
        out += ["## The shallow-water core against PyClaw", "", pyclaw.split("\n", 1)[1] if pyclaw.startswith("#") else pyclaw]
    source = "the work-precision sections from reports/data/work_precision.json, its last full run" \
        if args.from_data else "every section rerun"
    out.insert(1, f"_Regenerated in {time.perf_counter() - started:.0f} s ({source}; the benchmarks' own time not "
               "included)._")
    path = ROOT / "reports" / "performance.md"
    tmp = path.with_suffix(".tmp")
    tmp.write_text("\n".join(out) + "\n")
    tmp.replace(path)
    (ROOT / "reports" / "data").mkdir(exist_ok=True)
    if not args.from_data:
        (ROOT / "reports" / "data" / "work_precision.json").write_text(
            json.dumps({"mms": mms, "fig10": f10, "presets": presets}, indent=1) + "\n")


def sweep_paragraph(sw):
    """The figure-13(a) sweep's wall time per backend (benchmarks/bench_backends.py, ``sweep``)."""
    head = ("The figure-13(a) sweep (`regolith sweep sweeps/fig13a.toml --workers 2`, 18 points, N = 256, "
            "t_end = 100, with `numerics.backend` set in its base), wall time with start-up")
    if "numba_runs" not in sw:  # a run before the bench timed CPU and the cold cache
        return [f"{head}: NumPy {sw['numpy']:.1f} s, Numba {sw['numba']:.1f} s (target < 10 s: "
                f"{'met' if sw['numba'] < 10 else 'not met'} here, with the warm cache).", ""]
    runs = ", ".join(f"{r['wall_s']:.1f} s (load {r['load_average']:.1f})" for r in sw["numba_runs"])
    cold = sw["numba_cold"]
    load = f"; load average {sw['load_average']:.1f} before, {sw['load_average_after']:.1f} after" \
        if "load_average" in sw else ""
    return [f"{head}, the least of {len(sw['numba_runs'])} Numba runs interleaved with one NumPy run{load}: "
            f"NumPy {sw['numpy']:.1f} s wall ({sw['numpy_cpu']:.1f} s CPU, the command and its workers), Numba "
            f"{sw['numba']:.1f} s wall ({sw['numba_cpu']:.1f} s CPU; its runs {runs}) with the warm cache: target "
            f"< 10 s {'met' if sw['numba'] < 10 else 'not met'}; with an empty cache {cold['wall_s']:.1f} s wall "
            f"({cold['cpu_s']:.1f} s CPU). The local pool forks its workers after the parent has loaded the "
            "backend (its compiled functions read from the cache, or compiled once into it), so they start "
            "at once with the compiled code; the compiled backend's points go one per chunk, which balances the "
            "two workers (`regolith_ref.sweep`).", ""]


def backends_section(doc):
    """The NumPy and Numba backends side by side (benchmarks/bench_backends.py, reports/data/backends.json)."""
    m, n = doc["machine"], doc["cells"]
    rows = {(r["backend"], r["batch"]): r for r in doc["rows"]}
    out = ["## The compiled backend beside the NumPy reference", "",
           f"`python -m benchmarks.bench_backends` on {m['machine']}, {m['cpus']} cores, Python {m['python']}, "
           f"NumPy {m['numpy']}, Numba {m['numba']}; load average {m['load_average']:.1f} before and "
           f"{m['load_average_after']:.1f} after (the machine was shared: every time is the least CPU time of "
           f"{doc['repeats']} runs, the backends interleaved in one process, and still carries the neighbours' cache "
           "traffic). Both backends give the same results bit for bit (tests/backends/), so the steps are the same too. "
           "The compiled backend runs every step between two observations in compiled code "
           "(`backends.numba_interval`): Python sees a run once per output time, rest or halt.", "",
           f"| backend | batch | steps | µs/cell-step, N = {n} (CPU, least) | the most of the repeats |",
           "|---|---|---|---|---|"]
    out += [f"| {r['backend']} | {r['batch']} | {r['steps']} | {r['us_per_cell_step']:.3f} | "
            f"{r['us_per_cell_step_most']:.3f} |" if "us_per_cell_step_most" in r else
            f"| {r['backend']} | {r['batch']} | {r['steps']} | {r['us_per_cell_step']:.3f} | — |" for r in doc["rows"]]
    if "rows_load" in doc:
        lo = doc["rows_load"]
        out += ["", f"(This table rerun apart, `--only rows`, {lo['repeats']} repeats: load average "
                f"{lo['load_average']:.1f} before, {lo['load_average_after']:.1f} after.)"]
        for earlier in doc.get("rows_earlier", []):
            was = {(r["backend"], r["batch"]): r["us_per_cell_step"] for r in earlier["rows"]}
            out += ["", f"The table it replaced ({earlier['repeats']} repeats, load average "
                    f"{earlier.get('load_average', float('nan')):.1f}): Numba {was[('numba', 1)]:.3f} for one scene, "
                    f"{was[('numba', 64)]:.3f} for a batch of 64 (NumPy {was[('numpy', 1)]:.3f}, {was[('numpy', 64)]:.3f})."]
    spread = [r for r in doc["rows"] if "us_per_cell_step_most" in r]
    if spread:
        apart = [r["us_per_cell_step_most"] / r["us_per_cell_step"] for r in spread]
        out += ["", f"This host runs at two speeds {min(apart):.1f}–{max(apart):.1f}× apart, switching every few "
                "seconds to minutes, both "
                "backends alike (here, the least and the most of the repeats: "
                + "; ".join(f"{r['backend']}, batch {r['batch']}: {r['us_per_cell_step']:.3f}–"
                            f"{r['us_per_cell_step_most']:.3f}" for r in spread)
                + "; no collection of Python's garbage collector falls inside a run): the backends' ratio holds, "
                "and the least of the repeats is the fast speed where a repeat fell in it."]
    one, batch = rows[("numba", 1)]["us_per_cell_step"], rows[("numba", 64)]["us_per_cell_step"]
    ratio = rows[("numpy", 1)]["us_per_cell_step"] / one
    rest = doc["to_rest"]
    rest_ratio = rest["numpy_cpu_s"] / rest["numba_cpu_s"]

    def verdict(ok, value, target):
        return "met" if ok else f"not met, {value / target:.1f}× the target"

    out += ["", "Targets (issue 20), measured: one scene at N = 1024 ≤ 0.05 µs per cell-step and ≥ 10× NumPy: "
            f"{one:.3f} µs ({verdict(one <= 0.05, one, 0.05)}), {ratio:.1f}× NumPy "
            f"({'met' if ratio >= 10 else 'not met'}); a batch of 64 ≤ 0.04 µs: {batch:.3f} "
            f"({verdict(batch <= 0.04, batch, 0.04)}); figure 11(a) at N = {rest['cells']} to rest, the whole run "
            f"(t_final = {rest['t_final']:.2f}, {rest['steps']} steps, the same summary on both: {rest['same']}), ≥ 8× "
            f"NumPy: NumPy {rest['numpy_cpu_s']:.2f} s, Numba {rest['numba_cpu_s']:.2f} s, {rest_ratio:.1f}× "
            f"({'met' if rest_ratio >= 8 else 'not met'}).", ""]
    if "roofline" in doc:
        r = doc["roofline"]
        rate = r["flops"] / (one * 1e-6) / 1e9
        peak, slow = r["attainable_gflops"]["mul_add"], r["attainable_gflops"]["div_sqrt"]
        floor = r["divisions_and_roots"] / (slow / 3 * 2 * 1e9) * 1e6  # the div_sqrt loop: 2 slow operations in 3 flops
        out += [f"The roofline. A cell-step is {r['flops']} floating-point operations, counted in the generated "
                f"kernels' syntax trees (per operator call: `cell_velocity` {r['kernels']['cell_velocity']}, "
                f"`cell_terms` {r['kernels']['cell_terms']}, `face_state` {r['kernels']['face_state']} at each of a "
                f"face's two sides, `momentum_tendency` {r['kernels']['momentum_tendency']}; two calls a step) and "
                f"in the scheme's loops as written (benchmarks/bench_backends.py, ``flops_per_cell_step``); "
                f"{r['divisions_and_roots']} of them are divisions or square roots. This CPU attains "
                f"{peak:.1f} GFLOP/s on one core on packed independent adds and multiplies and {slow:.1f} GFLOP/s on "
                f"a loop of a division and a square root per element, compiled alike (no fast-math, no FMA). One "
                f"scene at N = {n} runs at {rate:.1f} GFLOP/s: {100 * rate / peak:.0f} % of the add/multiply "
                f"roof; its divisions and roots alone need {floor:.3f} µs per cell-step at the measured rate, "
                f"{100 * floor / one:.0f} % of the step"
                + (": the operator is bound by the divider" if floor / one > 0.8 else
                   ": the rest is the other arithmetic, the passes' loads and stores and the fixed cost of each call")
                + ". Bit-for-bit equality with NumPy keeps every division and root (no x/Δν as x·(1/Δν), no "
                "reciprocal square roots).", ""]
    if "breakdown" in doc:
        b = doc["breakdown"]
        at_rest = ("" if "operator_ns_per_cell_batch_64_at_rest" not in b else
                   f" at t = {b['flowing_at']:g}, most of the layer moving ({b['operator_ns_per_cell_batch_64_at_rest']:.0f} "
                   f"and {b['operator_ns_per_cell_batch_1_at_rest']:.0f} ns on the layer as it starts, every cell at "
                   "rest and every face through the resting-face rule)")
        out += [f"The compiled operator alone costs {b['operator_ns_per_cell_batch_64']:.0f} ns per cell in a batch "
                f"of 64 and {b['operator_ns_per_cell_batch_1']:.0f} ns for one scene (CPU, through the stepper's "
                f"Python entry){at_rest}; a step evaluates it twice. Its layout: a workspace passed in (no "
                "allocation per call), the kernels as generated loops over a row with the switch choice outside the loop "
                "(`<kernel>_loop`, which the compiler packs into SIMD lanes: `face_state` runs at the divider's "
                "throughput), the periodic ends peeled, the central fluxes branch-free, the resting-face rules a "
                "fix-up pass, the speed maximum a pass of its own in eight running maxima that pipeline (a "
                "sequential NaN-propagating maximum is a chain of dependent compares: 1.5 ns per cell against 0.3). "
                "The loop between observations goes row by row across a step's end: a row's commit, shedding, "
                "moving fraction and rest test run just before its next step's size and stages, so that its "
                "arrays stay in cache between the two operator calls of a step (the controller's order of rest, "
                "full buffers and hand-back is decided after the loop); in a batch this took a cell-step from "
                "0.042 to 0.037 µs (A/B in two checkouts, least of repeats). A batch's scenes then still streamed "
                "their own rows from the shared cache (L3) at every step: 13 rows of grid coefficients each and the "
                "stage tendencies (5 rows), ~5–8 ns per cell-step more than one scene. The grid's rows are now "
                "pooled, each distinct row once (`numba_kt.grid_pool`: a batch differing in ω shares 10 of its 13), "
                "and the stage tendencies are one set of rows every scene reuses; the batch's compiled interval "
                "went from 30–35 to 25–29 ns per cell-step, within 1–2 ns of one scene's (A/B, alternating "
                "processes, the same host phase). What is left per call is about 1.2 µs of fixed cost (the "
                "operator at N = 64, 256 and 1024: 32, 15 and 11.5 ns per cell), most of it the reference counts "
                "of the ~70 row views a call makes.",
                ""]
    s = doc["startup"]
    out += [f"Start-up, from `import regolith_ref` to the end of a tiny run (N = 64, t = 0.05) in a fresh "
            f"process: NumPy {s['numpy']:.2f} s; Numba with an empty cache (cold: compiling the loop between "
            f"observations, the operator, the stage and the kernels a scene with every term on needs) "
            f"{s['numba_cold']:.1f} s; Numba reading that cache (warm) {s['numba_warm']:.2f} s"
            + (f" (rerun apart from the tables above: load average {s['load_average']:.1f} before, "
               f"{s['load_average_after']:.1f} after)." if "load_average" in s else "."), ""]
    if doc.get("sweep"):
        out += sweep_paragraph(doc["sweep"])
    base = {r["backend"]: r["us_per_cell_step"] for r in doc["switches"] if r["case"] == "all on"}
    rerun = doc.get("switches_load")
    out += ["Each physics switch, N = 1024, a batch of 16 (µs per cell-step, and the saving against every term on; "
            "every case and backend interleaved in each round of repeats, so the savings compare the same phases of "
            "the host" + (f"; rerun apart, `--only switches`, {rerun['repeats']} repeats, load average "
                          f"{rerun['load_average']:.1f} before, {rerun['load_average_after']:.1f} after" if rerun else "")
            + "). Both backends run kernels specialised to the terms switched off (derivation/codegen/specialise.py: "
            "those terms' coefficients folded to zero and their operations dropped; NumPy picks them per batch, "
            "``Grid.switched_off``, Numba per row). Shedding off changes no kernel (it skips the ψ ≥ 0 check of "
            "each step). A switch also changes the flow, and so Δt and the steps, which the per-cell-step figure "
            "divides out.", "",
            "| case | steps | NumPy µs | NumPy saving | Numba µs | Numba saving |", "|---|---|---|---|---|---|"]
    cases = {}
    for r in doc["switches"]:
        cases.setdefault(r["case"], {})[r["backend"]] = r
    for case, by in cases.items():
        a, b = by["numpy"]["us_per_cell_step"], by["numba"]["us_per_cell_step"]
        out.append(f"| {case} | {by['numpy']['steps']} | {a:.3f} | {100 * (1 - a / base['numpy']):+.0f} % | {b:.3f} | "
                   f"{100 * (1 - b / base['numba']):+.0f} % |")
    return out + [""]


def _verdict(bench):
    """Each issue-4 target against the benchmark's numbers (CPU time, the least of its repeats)."""
    rows = {(r["cells"], r["batch"]): r["us_per_cell_step_cpu"] for r in bench["rows"]}
    rest = bench["fig11a_to_rest"]
    checks = [("one scene, N = 1024", rows.get((1024, 1)), 0.5, "µs"), ("batch of 64, N = 1024", rows.get((1024, 64)), 0.25, "µs"),
              (f"figure 11(a), N = {rest['cells']}, to rest", rest["cpu_s"] if rest["stopped"] else None, 15.0, "s")]
    return "Measured against them: " + "; ".join(
        f"{name} {value:.3g} {unit} ({'met' if value <= target else 'not met'})" if value is not None
        else f"{name}: not measured" for name, value, target, unit in checks) + "."


if __name__ == "__main__":
    main()
