"""The NumPy and Numba backends side by side, in one run: µs per cell-step, figure 11(a) to rest,
each physics switch's saving, the fraction of the compute roofline, compile and cache time, and
the figure-13(a) sweep.

    python -m benchmarks.bench_backends [--quick] [--out reports/data/backends.json]

A cell-step is one cell advanced by one full SSP-RK2 step (both stages). Each timed case is the
figure-11(a) scene (ω = 0.34, δ = φ = 4°, uniform H = 1) from its start for about 270 steps at
N = 1024, batch members differing slightly in ω; CPU time (``time.process_time``), the least of
``--repeats`` runs, the backends interleaved (each repeat runs NumPy then Numba, so both see the
same neighbours; on a machine shared with other work, wall time measures the neighbours too,
and even CPU time carries their cache traffic: the least is the closest to the solver's own).
The roofline: the floating-point operations of one cell-step counted in the generated kernels'
syntax trees (``flops_per_cell_step``), against the rate this CPU attains on a loop of independent
adds and multiplies and on one of divisions and square roots, compiled alike (``attainable``).
Compile time: a fresh process with an empty Numba cache (cold: every kernel the run needs is
compiled) against a second one reading that cache (warm), each timed from the import of
``regolith_ref`` to the end of a tiny run; the NumPy backend's same run beside them. The sweep:
``regolith sweep sweeps/fig13a.toml --workers 2``, wall and CPU time, Numba the least of the
repeats interleaved with one NumPy run, and Numba once more with an empty cache. ``--only startup
sweep`` reruns those parts alone into the last run's file, each with its own load. Nothing is
asserted; reports/make_performance.py puts the tables in reports/performance.md.
"""

import argparse
import json
import math
import os
import pathlib
import platform
import subprocess
import sys
import tempfile
import time

import numpy as np

from regolith_ref import Scene, solve

ROOT = pathlib.Path(__file__).resolve().parent.parent
BACKENDS = ("numpy", "numba")
# Each physics switch off alone, all of them off, and a body at rest (ω = 0: the Coriolis terms
# vanish though the switch is on, and the kernels specialise the same way).
SWITCHES = {"all on": {}, "coriolis off": dict(coriolis=False), "curvature off": dict(curvature=False),
            "pressure off": dict(pressure=False), "shedding off": dict(shedding=False),
            "all off": dict(coriolis=False, curvature=False, pressure=False, shedding=False),
            "omega = 0": dict(omega=0.0)}
TINY = "from regolith_ref import Scene, solve; solve(Scene(cells=64, t_end=0.05, backend={backend!r}))"


def _scenes(backend, cells, batch, t_end, **changes):
    base = Scene.from_toml(ROOT / "scenes" / "fig11a.toml").replace(output_times=(), backend=backend, **changes)
    return [base.replace(cells=cells, t_end=t_end, omega=base.omega + 1e-4 * i if base.omega else 0.0)
            for i in range(batch)]


def cell_step(cells, batch, repeats, t_end=2.0, **changes):
    """Per backend: µs per cell-step (CPU, the least of ``repeats`` runs, the backends interleaved;
    and the most, since this host's speed changes by half again for seconds at a time) and the
    steps of the first scene."""
    return cell_steps(cells, batch, repeats, {"": changes}, t_end)[""]


def cell_steps(cells, batch, repeats, cases, t_end=2.0):
    """``cell_step`` of each of ``cases`` (name → scene changes), every case and backend
    interleaved in each round of repeats, so that all of them sample the host's same phases and
    their ratios are not the phases'."""
    scenes = {(name, backend): _scenes(backend, cells, batch, t_end, **changes)
              for name, changes in cases.items() for backend in BACKENDS}
    for batch_scenes in scenes.values():
        solve(batch_scenes[0].replace(t_end=t_end / 20))  # imports, caches, compiled kernels
    best, worst, steps = {k: np.inf for k in scenes}, {k: 0.0 for k in scenes}, {}
    for _ in range(repeats):
        for key, batch_scenes in scenes.items():
            cpu = time.process_time()
            results = solve(batch_scenes)
            cpu = time.process_time() - cpu
            best[key], worst[key] = min(best[key], cpu), max(worst[key], cpu)
            steps[key] = (sum(r.summary["steps"] for r in results), int(results[0].summary["steps"]))
    return {name: {backend: {"us_per_cell_step": 1e6 * best[name, backend] / (cells * steps[name, backend][0]),
                             "steps": steps[name, backend][1],
                             "us_per_cell_step_most": 1e6 * worst[name, backend] / (cells * steps[name, backend][0])}
                   for backend in BACKENDS} for name in cases}


def to_rest(cells, repeats):
    """Figure 11(a) (its scene file, at ``cells``) run to rest, whole (its output times, the
    results built): CPU seconds per backend, the least of ``repeats``, interleaved."""
    scene = Scene.from_toml(ROOT / "scenes" / "fig11a.toml").replace(cells=cells)
    best, summary = {b: np.inf for b in BACKENDS}, {}
    solve(scene.replace(backend="numba", t_end=0.1, output_times=()))
    for _ in range(repeats):
        for backend in BACKENDS:
            cpu = time.process_time()
            result = solve(scene.replace(backend=backend))
            best[backend] = min(best[backend], time.process_time() - cpu)
            summary[backend] = result.summary
    return {"cells": cells, "steps": summary["numba"]["steps"], "t_final": summary["numba"]["t_final"],
            "stopped": summary["numba"]["stopped"], "same": summary["numba"] == summary["numpy"],
            **{f"{b}_cpu_s": best[b] for b in BACKENDS}}


def flops_per_cell_step(integrator_stages=2):
    """Floating-point operations of one cell-step in the generated kernels (``kernels_numba``,
    all terms on): per operator call, ``cell_velocity`` and ``cell_terms`` once per cell,
    ``face_state`` at both sides of each face (one face per cell), ``momentum_tendency`` once; an
    SSP-RK2 step calls the operator twice (its later stage, and the state after the step). Each
    +, −, ×, ÷ and √ counts one (max, min, |x| and negation none); the scheme's own arithmetic
    outside the kernels (slopes, faces, central fluxes, flux differences, the stages) is counted
    from numba_kt's loops as written, per cell."""
    import ast
    import inspect

    from regolith_ref._generated import kernels_numba

    def count(function):
        tree = ast.parse(inspect.getsource(function.py_func))
        arithmetic = sum(isinstance(n, ast.BinOp) for n in ast.walk(tree))
        slow = sum(isinstance(n, ast.BinOp) and isinstance(n.op, ast.Div) for n in ast.walk(tree)) + \
            sum(isinstance(n, ast.Call) and ast.unparse(n.func) == "math.sqrt" for n in ast.walk(tree))
        roots = sum(isinstance(n, ast.Call) and ast.unparse(n.func) == "math.sqrt" for n in ast.walk(tree))
        return arithmetic + roots, slow

    kernels = {name: count(getattr(kernels_numba, name)) for name in
               ("cell_velocity", "cell_terms", "face_state", "momentum_tendency")}
    per_call = [kernels["cell_velocity"], kernels["cell_terms"], kernels["face_state"], kernels["face_state"],
                kernels["momentum_tendency"]]
    # numba_kt per cell and call, as written: two slopes (minmod2: 2 differences each), two
    # reconstructions (2 halvings, 2 sums each), the central fluxes H₁, H₂ (6 each), the flux
    # differences (L₁: 2, L₂: 3); per step the two stages (the first 6, the second 6 + its two
    # combinations, 8) and the history (2 sums).
    scheme_per_call = 2 * 2 + 2 * 4 + 2 * 6 + 5
    scheme_per_step = 6 + 14 + 2
    flops = integrator_stages * (sum(f for f, _ in per_call) + scheme_per_call) + scheme_per_step
    slow = integrator_stages * (sum(s for _, s in per_call) + 3)
    return {"flops": flops, "divisions_and_roots": slow, "kernels": {k: v[0] for k, v in kernels.items()}}


def attainable(repeats):
    """GFLOP/s this CPU attains, one core, compiled as the backend is (Numba, no fast-math): a loop of
    eight independent multiply-add chains over an array in cache (packed, the best case), and a
    loop of a division and a square root per element (the operator's slow operations)."""
    import numba

    @numba.njit(error_model="numpy")
    def mul_add(x, out):
        for j in range(x.shape[0]):
            a = x[j]
            out[j] = ((a * 1.0000001 + 0.5) * 0.9999999 + 0.25) * 1.0000002 + 0.125
        return out

    @numba.njit(error_model="numpy")
    def div_sqrt(x, out):
        for j in range(x.shape[0]):
            out[j] = math.sqrt(x[j]) / (x[j] + 1.0)
        return out

    x, out = np.random.default_rng(0).uniform(1.0, 2.0, 2048), np.empty(2048)
    rates = {}
    for name, function, flops in (("mul_add", mul_add, 8), ("div_sqrt", div_sqrt, 3)):
        function(x, out)
        best = np.inf
        for _ in range(repeats):
            cpu = time.process_time()
            for _ in range(20000):
                function(x, out)
            best = min(best, time.process_time() - cpu)
        rates[name] = flops * x.shape[0] * 20000 / best / 1e9
    return rates


def breakdown(cells, repeats, flowing_at=1.0):
    """Where a compiled step's time goes, at N = ``cells``: the operator's CPU time per cell in a
    batch of 64 (the work), and per call for one scene (the work plus a call's fixed cost), on
    the layer as it starts (every cell at rest: every face through the resting-face rule) and at
    t = ``flowing_at`` (most of it moving, as in most of the cell-step runs' steps)."""
    from regolith_ref.run.solver import runner

    base = Scene.from_toml(ROOT / "scenes" / "fig11a.toml").replace(cells=cells, output_times=(), backend="numba")
    out = {}
    for batch in (64, 1):
        for when, t_end in (("_at_rest", None), ("", flowing_at)):
            controller = runner([base.replace(omega=base.omega + 1e-4 * i, **({"t_end": t_end} if t_end else {}))
                                 for i in range(batch)])
            if t_end:
                controller.run()
            stepper, state = controller.stepper, controller.state
            calls = max(10, 20000 // batch)
            best = np.inf
            for _ in range(repeats):
                cpu = time.process_time()
                for _ in range(calls):
                    stepper.tendencies(state)
                best = min(best, (time.process_time() - cpu) / calls)
            out[f"operator_us_per_call_batch_{batch}{when}"] = 1e6 * best
            out[f"operator_ns_per_cell_batch_{batch}{when}"] = 1e9 * best / (batch * cells)
    out["flowing_at"] = flowing_at
    return out


def startup(backend, cache):
    """Seconds from a fresh interpreter's import of regolith_ref to the end of a tiny run (the
    interpreter's own start-up excluded), with the Numba cache in ``cache``."""
    code = f"import time; t = time.perf_counter(); {TINY.format(backend=backend)}; print(time.perf_counter() - t)"
    env = dict(os.environ, NUMBA_CACHE_DIR=str(cache), PYTHONPATH=str(ROOT))
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True, cwd=ROOT)
    return float(out.stdout.strip().splitlines()[-1])


def sweep_wall(backend, workers=2, cache=None):
    """Wall and CPU seconds (the command and its workers) of ``regolith sweep sweeps/fig13a.toml
    --workers 2`` with the backend set in its base; ``cache``: the Numba cache folder (default its own)."""
    import resource

    text = (ROOT / "sweeps" / "fig13a.toml").read_text().replace("[base.numerics]\n", f'[base.numerics]\nbackend = "{backend}"\n')
    env = dict(os.environ, PYTHONPATH=str(ROOT), **({"NUMBA_CACHE_DIR": str(cache)} if cache else {}))
    with tempfile.TemporaryDirectory() as folder:
        path = pathlib.Path(folder) / "fig13a.toml"
        path.write_text(text)
        before, wall = resource.getrusage(resource.RUSAGE_CHILDREN), time.perf_counter()
        subprocess.run([sys.executable, "-m", "regolith_ref.cli", "sweep", str(path), "--out", str(pathlib.Path(folder) / "out"),
                        "--workers", str(workers), "--quiet"], env=env, check=True, capture_output=True, cwd=ROOT)
        wall, after = time.perf_counter() - wall, resource.getrusage(resource.RUSAGE_CHILDREN)
        return wall, (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def sweep(repeats):
    """The figure-13(a) sweep: Numba the least of ``repeats`` runs (warm cache) interleaved with one
    NumPy run (which takes minutes), and one Numba run with an empty cache (cold: the parent compiles,
    the forked workers inherit), each with its wall and CPU seconds and the load before it."""
    out = {"numba_runs": [], "numpy_runs": []}
    for i in range(repeats):
        for backend in (("numba", "numpy") if i == 0 else ("numba",)):
            load = os.getloadavg()[0]
            wall, cpu = sweep_wall(backend)
            out[f"{backend}_runs"].append({"wall_s": wall, "cpu_s": cpu, "load_average": load})
            print(backend, out[f"{backend}_runs"][-1], file=sys.stderr, flush=True)
    with tempfile.TemporaryDirectory() as cache:
        load = os.getloadavg()[0]
        wall, cpu = sweep_wall("numba", cache=cache)
        out["numba_cold"] = {"wall_s": wall, "cpu_s": cpu, "load_average": load}
    for backend in BACKENDS:
        out[backend] = min(r["wall_s"] for r in out[f"{backend}_runs"])
        out[f"{backend}_cpu"] = min(r["cpu_s"] for r in out[f"{backend}_runs"])
    return out


PARTS = ("rows", "switches", "startup", "sweep")


def switches(cells, repeats):
    """The µs per cell-step of each physics switch (``SWITCHES``), a batch of 16, every case and
    backend interleaved (``cell_steps``)."""
    measured = cell_steps(cells, 16, repeats, SWITCHES)
    out = [{"backend": backend, "case": name, "batch": 16, **measured[name][backend]}
           for name in SWITCHES for backend in BACKENDS]
    for row in out:
        print(row, file=sys.stderr, flush=True)
    return out


def rows(cells, repeats, quick=False):
    """The µs per cell-step of one scene and of a batch of 64, each backend (``cell_step``)."""
    out = []
    for batch in (1, 64):
        measured = cell_step(cells, batch, 1 if batch > 1 and quick else repeats)
        for backend in BACKENDS:
            out.append({"backend": backend, "batch": batch, **measured[backend]})
            print(out[-1], file=sys.stderr, flush=True)
    return out


def _update(out, parts, repeats):
    """Rerun ``parts`` of the last full run in ``out``, each with the load average before and after it."""
    doc = json.loads(out.read_text())
    for part in parts:
        load = os.getloadavg()[0]
        if part == "rows":  # the table it replaces is kept: a target met in one run may be missed in the next
            earlier = doc.get("rows_load", {"load_average": doc["machine"]["load_average"], "repeats": doc["repeats"]})
            doc.setdefault("rows_earlier", []).append({"rows": doc["rows"], **earlier})
            doc["rows"] = rows(doc["cells"], repeats)
            doc["rows_load"] = {"load_average": load, "load_average_after": os.getloadavg()[0], "repeats": repeats}
            continue
        if part == "switches":
            doc["switches"] = switches(doc["cells"], repeats)
            doc["switches_load"] = {"load_average": load, "load_average_after": os.getloadavg()[0], "repeats": repeats}
            continue
        if part == "startup":
            with tempfile.TemporaryDirectory() as cache:
                doc["startup"] = {"numpy": startup("numpy", cache), "numba_cold": startup("numba", cache),
                                  "numba_warm": startup("numba", cache)}
        else:
            doc["sweep"] = sweep(repeats)
        doc[part]["load_average"], doc[part]["load_average_after"] = load, os.getloadavg()[0]
        print(part, doc[part], file=sys.stderr, flush=True)
    _write(doc, out)


def _write(doc, out):
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = out.with_suffix(".tmp")
    tmp.write_text(json.dumps(doc, indent=1) + "\n")
    tmp.replace(out)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="N = 256, one repeat, no sweep (a smoke run)")
    parser.add_argument("--repeats", type=int, default=3, help="runs of each case; the least CPU time is reported")
    parser.add_argument("--out", type=pathlib.Path, default=ROOT / "reports" / "data" / "backends.json")
    parser.add_argument("--only", choices=PARTS, nargs="+",
                        help="run only these parts, keeping the others from --out's last run (each part records its load)")
    args = parser.parse_args(argv)
    if args.only:
        return _update(args.out, args.only, args.repeats)
    cells, repeats = (256, 1) if args.quick else (1024, args.repeats)
    doc = {"machine": {"machine": platform.machine(), "cpus": os.cpu_count(), "python": platform.python_version(),
                       "numpy": np.__version__, "numba": __import__("numba").__version__,
                       "load_average": os.getloadavg()[0]},
           "cells": cells, "repeats": repeats, "rows": [], "switches": [], "startup": {}, "sweep": {}}
    doc["rows"] = rows(cells, repeats, args.quick)
    doc["switches"] = switches(cells, repeats)
    doc["to_rest"] = to_rest(cells, 1 if args.quick else 2)
    print(doc["to_rest"], file=sys.stderr, flush=True)
    doc["roofline"] = {**flops_per_cell_step(), "attainable_gflops": attainable(repeats)}
    print(doc["roofline"], file=sys.stderr, flush=True)
    doc["breakdown"] = breakdown(cells, repeats)
    print(doc["breakdown"], file=sys.stderr, flush=True)
    with tempfile.TemporaryDirectory() as cache:
        doc["startup"] = {"numpy": startup("numpy", cache), "numba_cold": startup("numba", cache),
                          "numba_warm": startup("numba", cache)}
    print(doc["startup"], file=sys.stderr, flush=True)
    if not args.quick:
        doc["sweep"] = sweep(repeats)
        print(doc["sweep"], file=sys.stderr, flush=True)
    doc["machine"]["load_average_after"] = os.getloadavg()[0]
    _write(doc, args.out)


if __name__ == "__main__":
    main()
