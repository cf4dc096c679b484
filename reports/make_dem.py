"""reports/dem.md: the discrete-element cross-check of §6 (table 1, figures 21–22) on LAMMPS.

    python -m reports.make_dem [--reuse] [--full-wall-s S] [--only small|full|variants|calibrated|ranks]

Runs figure 22's three cases with `regolith_ref.dem.run` on bodies of a = 100 m and 250 m (a 4 m
layer of 1 m grains: ~1.8k and ~4.5k grains) to t = 10, the full table-1 size (a = 1000 m, ~18k
grains) for case (c) for at most --full-wall-s seconds of wall time, the same physical scenes
through the continuum solver (N = 1024, to the DE's end time), and the heap test of §6.1. The
calibrated runs take the [dem] tables of CALIBRATED, chosen from the calibration curves that
`regolith dem --calibrate heap|tilt` wrote in reports/data/dem/calibration/ (CALIBRATION lists the
commands); RANKS times a short run on 1 and 2 MPI ranks. Each run is kept in reports/data/dem/
(--reuse reads them back instead of rerunning).
"""

import argparse
import json
import math
import pathlib
import platform
import time

import numpy as np

from regolith_ref import Scene, solve
from regolith_ref._generated import units as scales
from regolith_ref.model.body import Body
from regolith_ref.dem import figures, mapping
from regolith_ref.dem.heap import pour
from regolith_ref.dem.params import DemParams
from regolith_ref.dem.run import run as run_dem
from regolith_ref.analysis.settling import settling_time
from regolith_ref.model.scene import read_toml
from reports import backend as backends

ROOT = pathlib.Path(__file__).resolve().parent.parent
DATA = ROOT / "reports" / "data" / "dem"
FIGURES = ROOT / "reports" / "figures" / "dem"
# Figure 22: (panel, scene, ω, δ = φ, μ_gg); μ_gg = tan 4° at low friction, 0.577 (≈ 25° heap, §6.1) at 25°.
CASES = [("a", "table1_omega032", 0.32, 4.0, 0.0699), ("b", "table1_omega075", 0.75, 4.0, 0.0699),
         ("c", "table1_omega100", 1.0, 25.0, 0.577)]
SMALL = (100.0, 250.0)
T_END = 10.0
BINS = 64
HEAP_MU = (0.0699, 0.2, 0.35, 0.5, 0.577, 0.8)
# Case (a) at a = 100 m with one thing changed: a smoother lining (bumps of 1.4° instead of 6.5°),
# monodisperse grains (the jam that the size spread removes).
VARIANTS = [("smooth", "a smoother lining: 20 m grains 0.5 m apart", {"wall_spacing_m": 0.5}),
            ("mono", "monodisperse grains (dem.size_spread = 0)", {"size_spread": 0.0})]
HEAP_GRAINS = 800
CALIBRATION_DIR = DATA / "calibration"
# The scenes of the calibration commands that set [dem] keys beyond the grid's (written by calibration_scenes):
# table 1's (a) scene with grain sizes spread over 0.6–1.4 m (dem.size_spread = 0.8).
SPREAD = 0.8
CALIBRATION_SCENES = {"table1_omega032_spread08": ("table1_omega032", {"size_spread": SPREAD})}
# The calibration curves (`regolith dem --calibrate`, 3 seeds a point), each a folder of CALIBRATION_DIR.
CALIBRATION = {
    "heap_low": "scenes/table1_omega032.toml --calibrate heap --mu-gg 0.04,0.05,0.06,0.07,0.08 --rolling-mu 0",
    "heap_high": "scenes/table1_omega100.toml --calibrate heap --mu-gg 0.577 --rolling-mu 0,0.1,0.15,0.2,0.25,0.3",
    "tilt_low": "scenes/table1_omega032.toml --calibrate tilt --mu-gg 0.05,0.06,0.07 --mu-gw 0.04,0.06,0.08,0.1,0.15 "
                "--rolling-mu 0",
    "tilt_high": "scenes/table1_omega100.toml --calibrate tilt --mu-gg 0.577 --mu-gw 0.4,0.425,0.45,0.5 "
                 "--rolling-mu 0.25,0.3",
    "heap_spread": "reports/data/dem/scenes/table1_omega032_spread08.toml --calibrate heap "
                   "--mu-gg 0.05,0.08,0.09,0.1,0.12 --rolling-mu 0",
    "tilt_spread": "reports/data/dem/scenes/table1_omega032_spread08.toml --calibrate tilt --mu-gg 0.09,0.1 "
                   "--mu-gw 0,0.02,0.03,0.05 --rolling-mu 0",
}
# Per case, the [dem] keys that put the heap angle within 1° of φ and the tilt angle within 1° of δ
# (the curves above; the report prints the measured pair). (a) and (b): δ = φ = 4°; (c): 25°.
# (a): sizes spread over 0.6–1.4 m (the ±10 % layer is partly crystalline and its friction locks the converging
# streams; reports/data/dem/calibration/explored.json), the least μ_gg that heaps at 4° − 1° and a small μ_gw.
CALIBRATED = {"a": {"mu_gg": 0.09, "mu_gw": 0.03, "size_spread": SPREAD},
              "c": {"mu_gg": 0.577, "mu_gw": 0.425, "rolling_mu": 0.3}}
CALIBRATED["b"] = CALIBRATED["a"]
PHI = {"a": 4.0, "b": 4.0, "c": 25.0}
# Other [dem] tables that also calibrate a case within 1°, run at a = 100 m: what else was tried.
CALIBRATED_ALSO = [("a", "seed1", {"mu_gg": 0.09, "mu_gw": 0.03, "size_spread": SPREAD, "seed": 1}),
                   ("a", "sizes10", {"mu_gg": 0.05, "mu_gw": 0.05}),
                   ("a", "closest", {"mu_gg": 0.06, "mu_gw": 0.1}),
                   ("a", "rolling", {"mu_gg": 0.03, "mu_gw": 0.05, "rolling_mu": 0.06})]
# The same at table 1's full size (a = 1000 m): another draw of (a)'s calibrated sizes, imported
# (``--import-full a DIR --also seed1``) from the scene full_scenes() writes for it.
CALIBRATED_ALSO_FULL = [("a", "seed1", {**CALIBRATED["a"], "seed": 1})]
# How the report names the rows of CALIBRATED_ALSO (their tags name the files).
ALSO_LABELS = {"seed1": "seed 1", "sizes10": "sizes ±10 %"}
CALIBRATED_T_END = 15.0
# The MPI timing: case (a) calibrated at a = 100 m to t = 1, on 1 and 2 ranks, interleaved, least of 2.
RANKS, RANKS_T_END, RANKS_REPEATS = (1, 2), 1.0, 2


def scene_mapping(name, a, mu_gg, t_end, wall_limit=None, **dem):
    """The TOML tables of table 1's scene ``name`` on a body of linear eccentricity ``a`` (same ω, depth 4 m)."""
    mapping_ = read_toml(ROOT / "scenes" / f"{name}.toml", "scene file", ValueError)
    omega = Scene.from_dict(mapping_).omega
    mapping_["body"]["linear_eccentricity_m"] = a
    mapping_["rotation"]["period_s"] = float(scales.period_of_omega(omega, 0.4, 2.6e6, a))
    mapping_["numerics"]["t_end"] = t_end
    mapping_["dem"] = {"mu_gg": mu_gg, "bins": BINS, **({"wall_limit_s": wall_limit} if wall_limit else {}), **dem}
    return mapping_


def toml_text(mapping_):
    """A scene's tables as TOML (numbers, strings and booleans only, as the scenes hold)."""
    lines = []
    for table, entries in mapping_.items():
        lines.append(f"[{table}]")
        lines += [f"{k} = {json.dumps(v) if not isinstance(v, float) else repr(v)}" for k, v in entries.items()]
    return "\n".join(lines) + "\n"


def calibrated_scene(name, a, table, t_end=None):
    """Table 1's scene ``name`` on a body of ``a`` with the [dem] keys ``table`` (μ_gg among them)."""
    rest = {k: v for k, v in table.items() if k != "mu_gg"}
    return scene_for(name, a, table["mu_gg"], CALIBRATED_T_END if t_end is None else t_end, **rest)


def scene_for(name, a, mu_gg, t_end, wall_limit=None, **dem):
    """Table 1's scene ``name`` on a body of linear eccentricity ``a`` (same ω, depth 4 m)."""
    mapping_ = read_toml(ROOT / "scenes" / f"{name}.toml", "scene file", ValueError)
    omega = Scene.from_dict(mapping_).omega
    mapping_["body"]["linear_eccentricity_m"] = a
    mapping_["rotation"]["period_s"] = float(scales.period_of_omega(omega, 0.4, 2.6e6, a))
    mapping_["numerics"]["t_end"] = t_end
    mapping_["dem"] = {"mu_gg": mu_gg, "bins": BINS, **({"wall_limit_s": wall_limit} if wall_limit else {}), **dem}
    scene = Scene.from_dict(mapping_)
    assert scene.omega == omega, (scene.omega, omega)
    return scene


def de_run(tag, scene, reuse):
    path = DATA / f"{tag}.npz"
    if reuse and path.exists():
        saved = np.load(path)
        return {k: saved[k] for k in saved.files}, json.loads((DATA / f"{tag}.json").read_text())
    result = run_dem(scene)
    arrays = result.arrays()
    np.savez(path, **arrays)
    (DATA / f"{tag}.json").write_text(json.dumps(result.summary, indent=1) + "\n")
    return arrays, result.summary


def continuum(scene, t_end):
    start = time.perf_counter()
    result = solve(scene.replace(t_end=t_end, output_times=()))
    wall = time.perf_counter() - start
    H = mapping.coarsen(result.H[-1], BINS, scene.mu_e)
    return H, result.summary, wall, (result.history["history_t"], result.history["history_moving_fraction"])


SETTLED = (0.05, 0.02, 0.01)  # moving fractions by which a deposit counts as settled (t_settle is 1e-2's)


def _crest_ends(axis):
    """The bins' centres ν and, for each end of the crest axis, ν − that end wrapped to (−π, π]."""
    nu = 0.5 * (mapping.bin_edges(BINS)[:-1] + mapping.bin_edges(BINS)[1:])
    ends = (np.pi / 2, 3 * np.pi / 2) if axis == "minor" else (0.0, np.pi)
    return nu, [(end, np.mod(nu - end + np.pi, 2 * np.pi) - np.pi) for end in ends]


def crest_centroids(H, lengths, axis):
    """ν of the deposit's mass centre within π/4 of each end of the crest axis (radians): where the
    mass gathers, whatever the shape of its top."""
    _, ends = _crest_ends(axis)
    out = []
    for end, offset in ends:
        near = np.abs(offset) < np.pi / 4
        weight = np.asarray(H)[near] * lengths[near]
        out.append(float(end + np.sum(offset[near] * weight) / np.sum(weight)) if np.sum(weight) > 0 else None)
    return out


def heap_curve(reuse):
    path = DATA / "heap.json"
    if reuse and path.exists():
        return json.loads(path.read_text())
    rows = []
    for mu in HEAP_MU:
        heap = pour(mu, grains=HEAP_GRAINS)
        rows.append({"mu_gg": mu, "angle_deg": heap.angle_deg, "grains_on_plate": len(heap.xy), "wall_s": heap.wall_s,
                     "grain_steps": heap.grain_steps})
        np.savez(DATA / f"heap_{mu:g}.npz", xy=heap.xy, radii=heap.radii)
        print(f"heap μ_gg = {mu}: {heap.angle_deg:.1f}°", flush=True)
    path.write_text(json.dumps(rows, indent=1) + "\n")
    return rows


def calibration_scenes():
    """The scene files of CALIBRATION_SCENES: a scene of scenes/ with [dem] keys added."""
    folder = DATA / "scenes"
    folder.mkdir(exist_ok=True)
    for name, (base, dem) in CALIBRATION_SCENES.items():
        text = (ROOT / "scenes" / f"{base}.toml").read_text()
        (folder / f"{name}.toml").write_text(f"# scenes/{base}.toml with [dem] keys for the calibration commands "
                                             "(reports/make_dem.py writes this file).\n" + text
                                             + toml_text({"dem": dem}))


def calibration_curves(reuse):
    """The curves of CALIBRATION, each written by `regolith dem --calibrate` (run here unless kept)."""
    import shlex
    import subprocess
    import sys

    calibration_scenes()
    curves = {}
    for name, command in CALIBRATION.items():
        folder = CALIBRATION_DIR / name
        if not (reuse and (folder / "calibration.json").exists()):
            subprocess.run([sys.executable, "-m", "regolith_ref.cli", "dem", *shlex.split(command), "--out", str(folder),
                            "--force", "--quiet"], check=True, cwd=ROOT)
        curves[name] = json.loads((folder / "calibration.json").read_text())
    return curves


def verified(tag, table, phi, reuse):
    """The heap and tilt angles of the [dem] keys ``table`` (3 seeds each), measured again."""
    from regolith_ref.dem.calibrate import measure
    from regolith_ref.dem.params import DemParams

    path = CALIBRATION_DIR / f"verified_{tag}.json"
    if reuse and path.exists():
        return json.loads(path.read_text())
    params = DemParams.from_table(table)
    out = {"phi_deg": phi, "dem": table}
    for kind in ("heap", "tilt"):
        out[kind] = _on_a_curve(kind, params, phi) or measure(kind, params, 3, phi)
    path.write_text(json.dumps(out, indent=1) + "\n")
    return out


def _on_a_curve(kind, params, phi):
    """The row of a kept calibration curve measured at these parameters (same seeds: the same run), or None."""
    from dataclasses import replace

    from regolith_ref.dem.params import DemParams

    mu_gg, mu_gw = params.friction(phi)
    _, _, roll, roll_gw = params.rolling()
    grid = dict(mu_gg=None, mu_gw=None, rolling_mu=0.0, rolling_mu_gw=None)
    for name in CALIBRATION:
        path = CALIBRATION_DIR / name / "calibration.json"
        if not name.startswith(kind) or not path.exists():
            continue
        curve = json.loads(path.read_text())
        if replace(DemParams.from_table(curve["dem"]), **grid) != replace(params, **grid):
            continue  # the curve's scene has other [dem] keys (sizes, seed, lining): another material
        for row in curve["rows"]:
            same_lining = kind == "heap" or (row["mu_gw"], row["rolling_mu_gw"]) == (mu_gw, roll_gw)
            if (row["mu_gg"], row["rolling_mu"]) == (mu_gg, roll) and same_lining:
                return row
    return None


def ranks_timing(reuse):
    """Grain-steps per second of case (a) calibrated at a = 100 m on each of RANKS, interleaved, least wall of RANKS_REPEATS."""
    import os
    import tempfile

    from regolith_ref.dem.ranks import launch

    path = DATA / "ranks.json"
    if reuse and path.exists():
        return json.loads(path.read_text())
    panel, name = "a", CASES[0][1]
    table = CALIBRATED[panel]
    mapping_ = scene_mapping(name, 100.0, table["mu_gg"], RANKS_T_END, **{k: v for k, v in table.items() if k != "mu_gg"})
    best = {}
    with tempfile.TemporaryDirectory() as work:
        scene_path = pathlib.Path(work) / "scene.toml"
        scene_path.write_text(toml_text(mapping_))
        scene = Scene.from_dict(mapping_)
        for _ in range(RANKS_REPEATS):
            for ranks in RANKS:
                s = launch(scene_path, scene, ranks).summary
                if ranks not in best or s["wall_s"] < best[ranks]["wall_s"]:
                    best[ranks] = {"ranks": ranks, "wall_s": s["wall_s"], "grain_steps_per_s": s["grain_steps_per_s"],
                                   "grains": s["grains_initial"], "steps": s["steps"], "H_max": s["H_max"],
                                   "grains_final": s["grains_final"]}
    out = {"rows": [best[r] for r in RANKS], "load": os.getloadavg(), "cpus": os.cpu_count()}
    path.write_text(json.dumps(out, indent=1) + "\n")
    return out


def compare(tag, panel, scene, reuse):
    arrays, s = de_run(tag, scene, reuse)
    H_c, sc, wall_c, history_c = continuum(scene, float(arrays["t"][-1]))
    lengths = mapping.bin_lengths(scene.mu_e, scene.units.linear_eccentricity_m, BINS)
    axis = "major" if abs(math.cos(float(sc["nu_H_max"]))) > abs(math.sin(float(sc["nu_H_max"]))) else "minor"
    if sc["H_max"] - min(H_c) < 1e-6:  # a layer held at rest: no crest, judge against the minor axis
        axis = "minor"
    row = {"tag": tag, "panel": panel, "a": scene.units.linear_eccentricity_m, "epsilon": scene.epsilon,
           "omega": scene.omega, "delta": scene.delta_deg, "de": s, "continuum": sc, "wall_continuum": wall_c,
           "continuum_cell_steps_per_s": scene.cells * sc["steps"] / wall_c if sc["steps"] else None,
           "l1": mapping.l1_distance(arrays["H"][-1], H_c, lengths),
           "l1_initial": mapping.l1_distance(arrays["H"][0], H_c, lengths),
           "asym_de": mapping.asymmetry(arrays["H"][-1], lengths, axis),
           "asym_c": mapping.asymmetry(H_c, lengths, axis), "axis": axis,
           "shed_c_pro": sc["mass_shed_prograde"] / sc["mass_initial"],
           "shed_c_retro": sc["mass_shed_retrograde"] / sc["mass_initial"],
           "centroids": [crest_centroids(H, lengths, axis) for H in (arrays["H"][-1], H_c)],
           "H_max_bins": [float(np.max(arrays["H"][-1])), float(np.max(H_c))],
           "settled": [[settling_time(*history, f) for f in SETTLED]
                       for history in ((arrays["history_t"], arrays["history_moving_fraction"]), history_c)]}
    if s["stop_reason"] == "wall_limit":  # where the theory comes to rest, past the DE's end
        row["continuum_to_t_end"] = solve(scene.replace(t_end=T_END, output_times=())).summary
    return row, arrays, H_c


def crests(H_de, H_c, axis):
    """ν of the largest H near each end of the crest axis, DE and theory (radians)."""
    nu, ends = _crest_ends(axis)
    out = []
    for _, offset in ends:
        near = np.abs(offset) < np.pi / 2
        out.append((float(nu[near][np.argmax(H_de[near])]), float(nu[near][np.argmax(H_c[near])])))
    return out


def figure(panel, rows, arrays, H_cs, path, label=""):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7.5, 3.4))
    nu = 0.5 * (mapping.bin_edges(BINS)[:-1] + mapping.bin_edges(BINS)[1:])
    for k, (row, arr, H_c) in enumerate(zip(rows, arrays, H_cs)):
        color = f"C{k}"
        ax.plot(nu / np.pi, H_c, "-", color=color, label=f"theory, a = {row['a']:g} m (ε = {row['epsilon']:.3g})")
        ax.plot(nu / np.pi, arr["H"][-1], ":", color=color, marker=".",
                label=f"DE, {row['de']['grains_initial']} grains, t = {row['de']['t_final']:.3g}")
    ax.set_xlabel("ν/π")
    ax.set_ylabel("H / H₀")
    ax.set_xlim(0, 2)
    row = rows[0]
    ax.set_title(f"figure 22({panel}){' ' + label if label else ''}: ω = {row['omega']:g}, δ = φ = {row['delta']:g}°")
    ax.legend(frameon=False, fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def heap_figure(rows, path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(5, 3.4))
    ax.plot([r["mu_gg"] for r in rows], [r["angle_deg"] for r in rows], "o-", label="this heap test (2-d, discs)")
    ax.plot([0.5, 0.577], [20, 25], "s", color="k", label="paper §6.1 (≈)")
    mus = np.linspace(0, 0.8, 50)
    ax.plot(mus, np.degrees(np.arctan(mus)), "--", color="grey", label="φ = atan μ_gg")
    ax.set_xlabel("μ_gg")
    ax.set_ylabel("angle of repose (°)")
    ax.legend(frameon=False, fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--reuse", action="store_true", help="read back the runs kept in reports/data/dem/")
    parser.add_argument("--full-wall-s", type=float, default=600.0, help="wall-time cap of the full-size run")
    parser.add_argument("--only", choices=("small", "full", "variants", "calibrated", "ranks"), help="run only these DE runs (keep them; no report)")
    parser.add_argument("--import-full", nargs=2, metavar=("PANEL", "DIR"),
                        help="keep the finished full-size calibrated run of figure 22(PANEL) that `regolith dem "
                             "reports/data/dem/scenes/fig22PANEL_full_calibrated.toml --out DIR` wrote (no report)")
    parser.add_argument("--also", choices=sorted({tag for _, tag, _ in CALIBRATED_ALSO_FULL}),
                        help="with --import-full: the run is of that other calibrated table "
                             "(fig22PANEL_full_calibrated_ALSO.toml)")
    args = parser.parse_args(argv)
    started = backends.started()
    DATA.mkdir(parents=True, exist_ok=True)
    FIGURES.mkdir(parents=True, exist_ok=True)
    CALIBRATION_DIR.mkdir(parents=True, exist_ok=True)
    if args.import_full:
        print(import_full(*args.import_full, also=args.also))
        return
    if args.only == "calibrated":
        cases = {panel: (name, mu_gg) for panel, name, omega, delta, mu_gg in CASES}
        for panel, a in (("a", 100.0), ("c", 100.0), ("a", 250.0), ("c", 250.0)):
            name, mu_gg = cases[panel]
            verified(panel, CALIBRATED[panel], PHI[panel], reuse=True)
            de_run(f"fig22{panel}_a{a:g}_calibrated",
                   calibrated_scene(name, a, CALIBRATED[panel]), reuse=True)
            print(f"fig22{panel}_a{a:g}_calibrated done", flush=True)
        for panel, tag, table in CALIBRATED_ALSO:
            verified(f"{panel}_{tag}", table, PHI[panel], reuse=True)
            de_run(f"fig22{panel}_a100_calibrated_{tag}", calibrated_scene(cases[panel][0], 100.0, table), reuse=True)
            print(f"fig22{panel}_a100_calibrated_{tag} done", flush=True)
        return
    if args.only == "ranks":
        print(ranks_timing(reuse=False))
        return
    if args.only == "variants":
        for tag, _, dem in VARIANTS:
            de_run(f"fig22a_a100_{tag}", scene_for(CASES[0][1], 100.0, CASES[0][4], T_END, **dem), reuse=True)
        return
    if args.only:
        for panel, name, omega, delta, mu_gg in CASES:
            sizes = [(a, None) for a in SMALL] if args.only == "small" else \
                ([(1000.0, args.full_wall_s)] if panel == "c" else [])
            for a, limit in sizes:
                de_run(f"fig22{panel}_a{a:g}", scene_for(name, a, mu_gg, T_END, limit), reuse=True)
                print(f"fig22{panel}_a{a:g} done", flush=True)
        return
    heap = heap_curve(args.reuse)
    heap_figure(heap, FIGURES / "heap.png")
    rows = []
    for panel, name, omega, delta, mu_gg in CASES:
        panel_rows, panel_arrays, panel_H = [], [], []
        sizes = [(a, T_END, None) for a in SMALL] + ([(1000.0, T_END, args.full_wall_s)] if panel == "c" else [])
        for a, t_end, limit in sizes:
            tag = f"fig22{panel}_a{a:g}"
            row, arrays, H_c = compare(tag, panel, scene_for(name, a, mu_gg, t_end, limit), args.reuse)
            print(f"{tag}: L1 {row['l1']:.3f}, DE shed {row['de']['shed_fraction']:.3f}, "
                  f"continuum shed {row['continuum']['shed_fraction']:.3f}", flush=True)
            panel_rows.append(row)
            panel_arrays.append(arrays)
            panel_H.append(H_c)
            rows.append(row)
        figure(panel, panel_rows, panel_arrays, panel_H, FIGURES / f"fig22{panel}.png")
    variants = []
    for tag, what, dem in VARIANTS:
        row, _, _ = compare(f"fig22a_a100_{tag}", "a", scene_for(CASES[0][1], 100.0, CASES[0][4], T_END, **dem),
                            args.reuse)
        variants.append((what, row))
    curves = calibration_curves(args.reuse)
    for name in CALIBRATION:  # drawn again from the curve (the folder's own calibration.png is the same figure)
        figures.calibration_figure(curves[name]["kind"], curves[name]["rows"], FIGURES / f"calibration_{name}.png")
    checks = {panel: verified(panel, CALIBRATED[panel], PHI[panel], args.reuse) for panel in ("a", "c")}
    checks.update({f"{panel}_{tag}": verified(f"{panel}_{tag}", table, PHI[panel], args.reuse)
                   for panel, tag, table in CALIBRATED_ALSO})
    calibrated = []
    for panel, name, omega, delta, mu_gg in CASES:
        panel_rows, panel_arrays, panel_H = [], [], []
        for a in SMALL + FULL:
            tag = f"fig22{panel}_a{a:g}_calibrated"
            if (panel == "b" or a in FULL) and not (DATA / f"{tag}.npz").exists():
                continue  # 22(b) stays as it is (the static band); a full-size run is kept only when imported
            scene = calibrated_scene(name, a, CALIBRATED[panel], FULL_T_END if a in FULL else None)
            row, arrays, H_c = compare(tag, panel, scene, args.reuse or a in FULL)
            row["crests"] = crests(arrays["H"][-1], H_c, row["axis"])
            print(f"{tag}: L1 {row['l1']:.3f} (t = 0: {row['l1_initial']:.3f}), DE shed {row['de']['shed_fraction']:.3f}, "
                  f"continuum shed {row['continuum']['shed_fraction']:.3f}", flush=True)
            panel_rows.append(row)
            panel_arrays.append(arrays)
            panel_H.append(H_c)
            calibrated.append(row)
        if panel_rows:
            figure(panel, panel_rows, panel_arrays, panel_H, FIGURES / f"fig22{panel}_calibrated.png", "calibrated")
    also = []
    cases = {panel: name for panel, name, *_ in CASES}
    for panel, tag, table in CALIBRATED_ALSO:
        row, arrays, H_c = compare(f"fig22{panel}_a100_calibrated_{tag}", panel,
                                   calibrated_scene(cases[panel], 100.0, table), args.reuse)
        row["crests"] = crests(arrays["H"][-1], H_c, row["axis"])
        row["also"] = ALSO_LABELS.get(tag, tag)
        also.append(row)
    for panel, tag, table in CALIBRATED_ALSO_FULL:
        kept = f"fig22{panel}_a{FULL[0]:g}_calibrated_{tag}"
        if not (DATA / f"{kept}.npz").exists():
            continue
        row, arrays, H_c = compare(kept, panel, calibrated_scene(cases[panel], FULL[0], table, FULL_T_END), True)
        row["crests"] = crests(arrays["H"][-1], H_c, row["axis"])
        row["also"] = ALSO_LABELS.get(tag, tag)
        also.append(row)
    timing = ranks_timing(args.reuse)
    (DATA / "summary.json").write_text(json.dumps(rows + [r for _, r in variants] + calibrated, indent=1,
                                                  default=float) + "\n")
    write_report(rows, heap, variants, curves, checks, calibrated + also, timing, started, args.reuse)


def _pct(x):
    return "—" if x is None else f"{100 * x:.1f} %"


def _t(x):
    return "not by the end" if x is None else f"{x:.3g}"


def write_report(rows, heap, variants, curves, checks, calibrated, timing, started, reuse):
    body = Body(0.4)
    t_unit = float(scales.time_scale(0.4, 2.6e6, 1000.0))
    lines = [
        "_Generated by `python -m reports.make_dem` — do not edit by hand._",
        backends.regenerated(started, "numpy")[:-2] + (
            "; the DE runs read back from reports/data/dem/ (`--reuse`), the continuum's rerun; each run's own "
            "wall time is in its row)._" if reuse else "; the DE runs included)._"),
        "",
        "# The discrete-element cross-check of §6 on LAMMPS",
        "",
        f"Machine: {platform.machine()}, Python {platform.python_version()}, LAMMPS {_lammps_version()} (the PyPI "
        "wheel, unmodified: input commands and the Python interface only), one core, `nice`d, on a shared 2-core host.",
        "",
        "## The system (`regolith dem`, `regolith_ref/dem/`)",
        "",
        "Table 1's parameters unless stated: grains of 1 m and 1500 kg m⁻³ (spheres' mass, moving in the equatorial "
        "plane: LAMMPS `dimension 2`, `fix enforce2d`), a uniform layer 4 m deep (4 rows), the surface lined by fixed "
        "20 m grains 2.27 m apart (table 1: 2171 on a = 1000 m; here 2142), Hookean contacts with history "
        "(`pair_style granular`: k_n = 10⁴, k_t = 7000 N m⁻¹, normal damping from e_gg = 0.3, tangential damping 0.4 "
        "of it as table 1's 18.04/45.1, friction μ_gg for every contact), Δt = 0.09 s; in the co-rotating frame the "
        "body's surface gravity (2.4), the centrifugal and the Coriolis force −2mΩ×v through `fix addforce` with "
        "atom-style variables whose coefficients are generated (`derivation/particles.py`). A grain higher than 25 m "
        "above the surface is shed (counted with the sign of u₂ = ĝ₂·v: prograde towards +ν) and removed.",
        "",
        "Departures from the paper, and why:",
        "",
        "- **Grain sizes spread ±10 %** (0.9–1.1 m, `dem.size_spread = 0.2`). With monodisperse discs the closed ring "
        "of grains around the body crystallises and jams: at a = 100 m, ω = 0.32, δ = 4° the layer does not move "
        "by t = 3 (the moving fraction falls to 0 by t ≈ 0.9), even at μ_gg = 0, while the continuum has drained "
        "the major axis to H = 0.6 by t = 1. With the spread it flows (H = 0.5 at the major axis by t = 2). "
        f"The calibrated rows of (a) and (b) spread them further, over 0.6–1.4 m (`dem.size_spread = {SPREAD:g}`): "
        "at ±10 % the layer is still partly crystalline and, with any friction that heaps at 4°, locks (see the "
        "calibration).",
        "- **2-d discs**, not the paper's 3-d spheres in a flattened slab (the paper does not say how many grains "
        "across): 4 rows of 1 m grains are ~17.9k grains at a = 1000 m against table 1's 24 248.",
        "- The damping is the one that gives e_gg = 0.3 for these masses (LAMMPS `damping coeff_restitution`), "
        "≈ 1.4 × 10³ N s m⁻¹ grain–grain; table 1's 45.1 N s m⁻¹ does not give e_gg = 0.3 for 785 kg grains at "
        "k_n = 10⁴ N m⁻¹ (it would be e ≈ 0.96), so the printed dashpots are not used.",
        "- The Coriolis force is velocity dependent: LAMMPS's velocity Verlet evaluates it at the half-step "
        "velocity, a first-order scheme for that term (tests/dem/test_simulation.py measures the error halving "
        "with Δt). At table 1's 2ΩΔt ≤ 1.6 × 10⁻⁴ this is far below the grain-scale noise.",
        "",
        "## Mapping to the continuum",
        "",
        "Each grain's (μ, ν) inverts (2.10) (generated, `elliptic_mu`, `elliptic_nu`); grains are counted in "
        f"{BINS} equal bins of ν and H*(ν) = (n_bin/n₀)·L/ℓ_bin, L the surface's length and ℓ_bin the bin's arc "
        "length: the initial layer is H* = 1 and ∫H* ds is the continuum's ∫H ds for the same mass, whatever the "
        "packing's compaction. The solver's H (N = 1024) is averaged onto the same bins, weighted by arc length. "
        "**Sampling limit**: a bin must be at least a grain wide where ν is most compressed (ν = 0, √g = sinh μ_E), "
        "Δν ≥ d/(a sinh μ_E): at most 2πa sinh μ_E/d bins (258 at a = 100 m, 645 at 250 m, 2580 at 1000 m); a bin "
        "of n grains carries a counting noise ~1/√n in H* (n ≈ 4ℓ_bin/d: at a = 100 m and 64 bins, 12 to 70 "
        "grains, 12–30 %; at 1000 m, 120 to 700, 4–9 %).",
        "",
        "## The smaller systems",
        "",
        "The full size needs 12 775 steps of 0.09 s per unit of t (√(a/b) = "
        f"{t_unit:.1f} s) for ~17.9k grains: ~2 min of one core per unit of t, against t ≈ 30 for the continuum to "
        "come to rest. The documented smaller systems keep table 1's grains, depth, density, contacts and Δt on "
        "a body of a = 100 m and a = 250 m (ε = H₀/a = 0.04 and 0.016 instead of 0.004; √(a/b) = 364 s and "
        "575 s): the continuum is solved for the same physical scene, so each compares with its own ε. What "
        "grows with the grain count (a): the layer is thinner relative to the body (ε), a bin holds more grains "
        "(less noise), the lining's bumps and the grain are smaller against the body.",
        "",
        "## Figure 22: DE against the continuum",
        "",
        "Final deposits at the DE's end time (solid: theory at the same t; dotted: DE). The theory's regimes: "
        f"ω = 0.32, δ = 4° is {body.regime(0.32, 4.0)}; ω = 0.75, δ = 4° is {body.regime(0.75, 4.0)} "
        f"(inside the static band ω± = {body.static_band(4.0).omega_minus:.3f}, {body.static_band(4.0).omega_plus:.3f}: "
        "the continuum holds the uniform layer at rest from t = 0, unlike the paper's figure 22(b), which shows "
        f"it flowing; reports/errata.md); ω = 1.0, δ = 25° is {body.regime(1.0, 25.0)}.",
        "",
        "![22a](figures/dem/fig22a.png)",
        "",
        "![22b](figures/dem/fig22b.png)",
        "",
        "![22c](figures/dem/fig22c.png)",
        "",
        "| case | a (m) | ε | grains | t reached | L1(DE, theory) | L1 at t = 0 | shed DE: P / R | shed theory: P / R "
        "| mass P / R, DE | mass P / R, theory | crest offset DE / theory (rad) | t_settle(1 %) DE / theory "
        "| DE wall (s) | grains×steps/s | theory wall (s) | cells×steps/s |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    lines += [_table_row(r, f"22({r['panel']})") for r in rows]
    lines += [_table_row(r, f"22({r['panel']}) calibrated" + (f" ({r['also']})" if "also" in r else ""))
              for r in calibrated]
    lines += [
        "",
        *_full_size(rows),
        "**With the grain count** (a = 100 m → 250 m → 1000 m, ~1.8k → ~4.5k → ~18k grains): "
        + "; ".join(f"22({panel}): L1 " + " → ".join(f"{r['l1']:.3f}" for r in rows if r["panel"] == panel)
                    + ", H_max " + " → ".join(f"{r['de']['H_max']:.2f}" for r in rows if r["panel"] == panel)
                    + ", shed " + " → ".join(_pct(r['de']['shed_fraction']) for r in rows if r["panel"] == panel)
                    for panel in ("a", "b", "c")) + ".",
        "",
        f"**Cost**: for the same case the DE took {_cost_ratio(rows)} times the continuum solver's wall time "
        "(N = 1024 to the same t).",
        "",
        "L1 is Σ|H_DE − H_theory| ℓ / Σ H_theory ℓ over the bins; \"L1 at t = 0\" is the initial uniform layer's "
        "distance from the final theory deposit, the scale against which the DE's agreement is judged. Mass P / R: "
        "fractions of ∫H ds on the prograde (ν_k, ν_k + π/2) and retrograde (ν_k − π/2, ν_k) sides of the crest axis "
        "ends ν_k (the minor axis where the theory gathers there, else the major); the crest offset is "
        "ν(H_max near ν_k) − ν_k (positive: shifted prograde). Shed: fractions of the initial grains (DE) or mass "
        "(theory). Performance: DE grains × steps per second of wall time (LAMMPS, one core) beside the solver's "
        "cells × steps per second (NumPy, one core) for the same case.",
        "",
        "### What the DE's deposit answers to (case (a), a = 100 m)",
        "",
        "| variant | L1(DE, theory) | H_max (ν/π) DE | mass P / R, DE | t_settle(1 %) DE |",
        "|---|---|---|---|---|",
        *[f"| {what} | {r['l1']:.3f} | {r['de']['H_max']:.2f} ({r['de']['nu_H_max'] / math.pi:.2f}) | "
          f"{r['asym_de'][0]:.3f} / {r['asym_de'][1]:.3f} | {_t(r['de']['t_settle_1e-2'])} |"
          for what, r in [("as above (lining 2.27 m apart, sizes ±10 %)", rows[0])] + variants],
        "",
        "## The heap test (§6.1)",
        "",
        f"{HEAP_GRAINS} grains (table 1's, sizes ±10 %) poured three at a time over the centre of a plate of fixed "
        "1 m grains under a uniform g = 0.01 m s⁻², run to rest; the angle is fitted to the heap's upper surface "
        "between 20 % and 80 % of its height on both flanks (`regolith_ref/dem/heap.py`).",
        "",
        "![heap](figures/dem/heap.png)",
        "",
        "| μ_gg | angle of repose | atan μ_gg | grains left on the plate | wall (s) |",
        "|---|---|---|---|---|",
    ]
    for h in heap:
        lines.append(f"| {h['mu_gg']:g} | {h['angle_deg']:.1f}° | {math.degrees(math.atan(h['mu_gg'])):.1f}° | "
                     f"{h['grains_on_plate']} | {h['wall_s']:.0f} |")
    lines += [
        "",
        "The paper reports ≈ 20° at μ_gg = 0.5 and ≈ 25° at 0.577 (3-d spheres in a cylinder) and no distinct heap "
        "at 0.05–0.15. Frictional discs in 2-d without rolling resistance roll freely, so their heaps are "
        "flatter; the curve above is what this system's μ_gg means as a bulk friction angle.",
        "",
        *_calibration_section(rows, curves, checks, calibrated),
        *_ranks_section(timing),
        *_not_done(calibrated),
    ]
    (ROOT / "reports" / "dem.md").write_text("\n".join(lines))


def _curve_rows(curve):
    kind = curve["kind"]
    out = []
    for r in curve["rows"]:
        angle = "did not flow" if r["angle_deg"] is None else f"{r['angle_deg']:.2f}° ± {r['angle_spread_deg']:.2f}°"
        lining = "—" if kind == "heap" else f"{r['mu_gw']:g}"
        out.append(f"| {kind} | {r['mu_gg']:g} | {lining} | {r['rolling_mu']:g} | {angle} | "
                   f"{', '.join('—' if a is None else f'{a:.2f}' for a in r['angles_deg'])} | {r['wall_s']:.0f} |")
    return out


def _calibration_section(rows, curves, checks, calibrated):
    lines = [
        "## Calibration (§6.1): the heap and the tilt test, `regolith dem --calibrate`",
        "",
        "§6.1 chooses the inter-grain friction so that the simulated material's macroscopic friction matches the "
        "theory's. Two tests, each a `regolith dem --calibrate` mode writing its curve (calibration.json, .csv, "
        ".png) to a result folder: the **heap test** above (angle of repose: the DE's φ; the plate's grains take "
        "the grain–grain friction and rolling, so it measures the material alone) and the **tilt test** "
        "(`regolith_ref/dem/tilt.py`): the run's own layer (4 rows of the same grains, sizes ±10 %) on a periodic "
        "strip of the same lining (20 m grains 2.27 m apart, a whole number of spacings, ≥ 40 m), settled "
        "under g = 0.01 m s⁻² normal to it, then tilted by 0.25° every 2000 steps (180 s) until its grains move "
        "on average more than half a diameter down the slope within one stage: the first such angle is the DE's "
        "basal friction angle (to match δ). A layer fails where it is weakest, so the tilt angle is the lesser of "
        "the basal and the internal one (at μ_gg = 0 it is 0.5° whatever the lining's friction). "
        "tests/dem/test_tilt.py holds it to Coulomb's tan θ = μ_gw for a locked layer on a smooth lining. "
        "Each point is 3 seeds (sizes and pour); ± is their standard deviation.",
        "",
        "Grain–grain and grain–lining friction are separate `pair_coeff`s (`dem.mu_gg`, `dem.mu_gw`) and rolling "
        "resistance is `rolling sds` (`dem.rolling_mu`, `dem.rolling_mu_gw`, spring `dem.rolling_kr_N_m` = k_t, "
        "dashpot half the critical one).",
        "",
        *[f"- `regolith dem {command} --out reports/data/dem/calibration/{name}`" for name, command in CALIBRATION.items()],
        "",
        *[f"![{name}](figures/dem/calibration_{name}.png)" for name in CALIBRATION],
        "",
        "| test | μ_gg | μ_gw | rolling | angle (mean ± sd) | each seed (°) | wall (s) |",
        "|---|---|---|---|---|---|---|",
    ]
    for name in CALIBRATION:
        lines += _curve_rows(curves[name])
    lines += [
        "",
        "**The calibrated parameters** (measured again, 3 seeds each):",
        "",
        "| case | δ = φ | [dem] | heap angle (target φ ± 1°) | tilt angle (target δ ± 1°) |",
        "|---|---|---|---|---|",
    ]
    for key, check in checks.items():
        table = ", ".join(f"{k} = {v:g}" for k, v in check["dem"].items())
        heap, tilt_ = check["heap"]["angle_deg"], check["tilt"]["angle_deg"]
        ok = lambda x: "—" if x is None else ("within" if abs(x - check["phi_deg"]) <= 1.0 else "missed")  # noqa: E731
        case = {"a": "22(a) (and (b))", "c": "22(c)"}.get(key, f"22({key[0]}), also ({ALSO_LABELS.get(key[2:], key[2:])})")
        lines.append(f"| {case} | {check['phi_deg']:g}° | {table} | "
                     f"{heap:.2f}° ± {check['heap']['angle_spread_deg']:.2f}° ({ok(heap)}) | "
                     f"{'did not flow' if tilt_ is None else format(tilt_, '.2f') + '°'} ± "
                     f"{check['tilt']['angle_spread_deg'] or 0:.2f}° ({ok(tilt_)}) |")
    lines += [
        "",
        "### Figure 22 calibrated",
        "",
        f"The rows `22(·) calibrated` of the figure-22 table above: the same scenes with the calibrated [dem] tables, "
        f"run to t = {CALIBRATED_T_END:g} (past the continuum's rest where it rests by then). A small-system bias "
        "to keep in mind (issue 23's diagnosis, not rerun here): the force field is right (LAMMPS's force on the bottom row at t = 0 matches b₂/b₁ to "
        "0.011, median 4 %), but at a = 100 m the 4 m layer is 26 % of the least radius of curvature a₂²/a₁ "
        "(2.6 % at 1000 m), so the upper rows feel 0.87, 0.80, 0.72 of the bottom row's tangential drive: a "
        "bias of the small bodies that the thin-layer theory does not have.",
        "",
        *[f"![22{panel} calibrated](figures/dem/fig22{panel}_calibrated.png)" for panel in ("a", "b", "c")
          if (FIGURES / f"fig22{panel}_calibrated.png").exists()],
        "",
        "| row | target | measured | met |",
        "|---|---|---|---|",
    ]
    judged = [r for r in calibrated if _targets(r)]  # 22(b) has none: it stays as it is (the static band)
    missed = [r for r in judged if not all(met for _, _, met in _targets(r))]
    for r in calibrated:
        for target, value, met in _targets(r):
            which = f" ({r['also']})" if "also" in r else ""
            lines.append(f"| 22({r['panel']}) calibrated{which}, a = {r['a']:g} m | {target} | {value} | "
                         f"{'yes' if met else '**no**'} |")
    lines += [
        "",
        "**What the calibration shows, and what was tried.** "
        + (f"{len(missed)} of the {len(judged)} calibrated rows of (a) and (c) miss at least one target (the table above says "
           "by how much). " if missed else "Every calibrated row meets its targets. ")
        + "Case (a), δ = φ = 4°: with table 1's grains spread ±10 % (the previous calibration, row `sizes ±10 %`: "
        "μ_gg = μ_gw = 0.05) the heap angle is flat at about 4° for μ_gg = 0.04–0.06 and every table within 1° of "
        "both tests arrests the converging streams before they reach the minor axis ("
        + "; ".join(f"a = {r['a']:g} m{' (' + r['also'] + ')' if 'also' in r else ''}: L1 {r['l1']:.3f} against "
                    f"{r['l1_initial']:.3f} at t = 0" for r in calibrated
                    if r["panel"] == "a" and r.get("also") not in (None, ALSO_LABELS["seed1"]))
        + "; uncalibrated, μ_gg = tan 4°: " + ", ".join(f"{r['l1']:.3f}" for r in rows if r["panel"] == "a")
        + "). The exploration below (a = 100 m, t = 10) finds what locks them: neither friction alone (μ_gg = 0 "
        "or μ_gw = 0 gathers, L1 0.08–0.12) and not the dashpots (e_gg = 0.9, LAMMPS `limit_damping`: L1 "
        "0.53–0.56), but the two together in a layer that starts as a staggered lattice of near-equal discs: "
        "its partly crystalline 4 rows carry the along-layer thrust of the converging streams, and its ~4° heap "
        "is that geometry's too (frictionless discs of ±10 % heap at 1.1°). Spreading the sizes over 0.6–1.4 m "
        f"(`dem.size_spread = {SPREAD:g}`, mean diameter still table 1's 1 m; grains placed at the largest one's "
        "pitch, so the layer starts loose and 21 % fewer: 1454 at a = 100 m) makes the packing amorphous: the "
        "same μ_gg = μ_gw = 0.05 gathers to L1 0.33 but heaps at 1.4°; the heap needs μ_gg ≈ 0.09–0.12 there, "
        "and the basal friction is then kept small (μ_gw = 0.03: the tilt angle 3.25°, with the lining's bumps), "
        "since μ_gw = 0.07 locks again (L1 0.50–0.51). That table is the calibration of (a); a second seed of it "
        "(row `seed 1`) shows how much of the remaining miss is one draw's noise. With it: "
        + "; ".join(_a_verdict(r) for r in calibrated if r["panel"] == "a" and r.get("also") in (None, ALSO_LABELS["seed1"]))
        + ". The crests are the argmax of a flat-topped DE deposit (at a = 100 m H* 1.4–1.8 over 0.3π–0.7π, at "
        "250 m 2.2–2.4 over 0.33π–0.6π, where the theory peaks at 2.04 and 2.99) in bins of 0.031π holding 12–70 "
        "grains (a = 100 m): the DE splits its mass between the two sides of the crest axis like the theory (mass "
        "P / R within 0.01 of it) but heaps it with a flatter top, and where on the top the largest bin falls is "
        "the draw's" + _full_crests(calibrated) + ". 22(b), which has no targets (the continuum holds it at rest: the "
        "static band), moves in "
        "this less locked material: L1 " + ", ".join(f"{r['l1']:.3f} (a = {r['a']:g} m, {r['l1_initial']:.3f} at t = 0)"
                                                  for r in calibrated if r["panel"] == "b") + ".",
        "",
        *_deposit_section(calibrated),
        *_explored_section(),
        "Case (c), δ = φ = 25°: 2-d discs need rolling resistance for a 25° heap (without it the heap stops near 16°); "
        "with the calibrated rolling resistance the DE's shed fraction is "
        + ", ".join(f"{_pct(r['de']['shed_fraction'])} at a = {r['a']:g} m (theory {_pct(r['shed_c_pro'] + r['shed_c_retro'])}"
                    + (f", both to t = {r['de']['t_final']:.3g}, before the continuum settles"
                       if r["a"] in FULL and r["continuum"]["t_settle_1e-2"] is None else "") + ")"
                    for r in calibrated if r["panel"] == "c" and "also" not in r)
        + ".",
        "",
        *_shedding_section(),
    ]
    return lines + [""]


def _full_crests(calibrated):
    """At table 1's full size, where each draw's tallest bin and its crests' mass centres fall."""
    rows = [r for r in calibrated if r["panel"] == "a" and r["a"] in FULL and r.get("also") in (None, ALSO_LABELS["seed1"])]
    if len(rows) < 2:
        return ""
    tallest = {tuple(round(d / math.pi, 3) for d, _ in r["crests"]) for r in rows}
    offsets = [max(abs(d - t) for d, t in zip(*r["centroids"])) / math.pi for r in rows]
    theory = ", ".join(f"{t / math.pi:.3f}π" for _, t in rows[0]["crests"])
    same = len(tallest) == 1
    return (f"; at a = {FULL[0]:g} m {'it is not' if same else 'too'}: the {len(rows)} draws put their tallest bins at "
            + " and ".join(", ".join(f"{x:.3f}π" for x in bins) for bins in sorted(tallest))
            + f" against the theory's {theory} ({'the same on every draw' if same else 'moving with the draw'}), "
            f"while their crests' mass centres lie within "
            f"{max(offsets):.3f}π of the theory's: the DE's top is flatter and its highest "
            "point sits elsewhere on it, the deposit is where the theory's is")


def _a_verdict(r):
    """A calibrated (a) row's verdicts in words: each target met, or missed by how much."""
    which = f" ({r['also']})" if "also" in r else ""
    parts = []
    for target, value, met in _targets(r):
        parts.append(f"{target.split(' ')[0]} {'met' if met else 'missed'} ({value})")
    return f"a = {r['a']:g} m{which}: " + ", ".join(parts)


def _explored():
    path = CALIBRATION_DIR / "explored.json"
    return json.loads(path.read_text()) if path.exists() else []


def _material(table, kind):
    """The DemParams that decide a ``kind`` (heap: the lining's keys play no part) test's angle."""
    from dataclasses import replace

    from regolith_ref.dem.params import DemParams

    p = DemParams.from_table({k: v for k, v in table.items() if k not in ("shed_height_m", "bins", "t_end")})
    p = replace(p, mu_gw=p.friction(0.0)[1], rolling_mu_gw=p.rolling()[3])
    if kind == "heap":
        p = replace(p, mu_gw=None, rolling_mu_gw=None, wall_spacing_m=DemParams.wall_spacing_m,
                    wall_diameter_m=DemParams.wall_diameter_m)
    return p


def _angle(table, kind, explored):
    """The heap or tilt angle measured for this [dem] table (explored points, then the curves), as text."""
    want = _material(table, kind)
    found = [r for r in explored if r["kind"] == kind and _material(r["table"], kind) == want]
    for name in CALIBRATION:
        path = CALIBRATION_DIR / name / "calibration.json"
        if name.startswith(kind) and path.exists():
            curve = json.loads(path.read_text())
            for row in curve["rows"]:
                point = {**curve["dem"], "mu_gg": row["mu_gg"], "mu_gw": row["mu_gw"], "rolling_mu": row["rolling_mu"],
                         "rolling_mu_gw": row["rolling_mu_gw"]}
                if _material(point, kind) == want:
                    found.append(row)
    if not found:
        return "—"
    row = found[-1]
    return "did not flow" if row["angle_deg"] is None else f"{row['angle_deg']:.2f}° ({len(row['angles_deg'])})"


def _deposit_section(calibrated):
    """Beside the targets: where each calibrated (a) deposit gathers (its crests' mass centres) and
    how tall, and when it stops at three thresholds of the moving fraction (t_settle is the 1 %
    one), DE against the theory."""
    rows = [r for r in calibrated if r["panel"] == "a" and r.get("also") in (None, ALSO_LABELS["seed1"])]
    if not rows:
        return []

    def pi(x):
        return "—" if x is None else f"{x / math.pi:.3f}π"

    def times(ts):
        return " / ".join(_t(x) for x in ts)

    lines = ["**Where the deposit gathers and when it stops**, beside the targets (the calibrated (a) rows): the "
             "crests' mass centres (ν weighted by H within π/4 of each end of the crest axis, in the same 64 bins), "
             "the tallest bin (both in those bins), and the time after which at most "
             + " / ".join(f"{100 * f:g} %" for f in SETTLED) + " of the grains (the mass) move.", "",
             "| row | crest centres, DE | theory | largest offset | H_max DE / theory | settled by, DE | theory |",
             "|---|---|---|---|---|---|---|"]
    offsets, early = [], []
    for r in rows:
        (de, th), (set_de, set_c) = r["centroids"], r["settled"]
        worst = max(abs(d - t) for d, t in zip(de, th))
        offsets.append(worst)
        early.append((set_de[0], set_c[0]))
        which = f" ({r['also']})" if "also" in r else ""
        lines.append(f"| a = {r['a']:g} m{which} | {', '.join(pi(x) for x in de)} | {', '.join(pi(x) for x in th)} | "
                     f"{pi(worst)} | {r['H_max_bins'][0]:.2f} / {r['H_max_bins'][1]:.2f} | {times(set_de)} | "
                     f"{times(set_c)} |")
    ratios = [d / c - 1 for d, c in early if d is not None and c]
    big = max(rows, key=lambda r: r["a"])
    (_, de_2, de_1), (_, c_2, c_1) = big["settled"]
    creep = "" if None in (de_2, de_1, c_2, c_1) else (
        f" (a = {big['a']:g} m: from 2 % to 1 % takes the continuum {c_1 - c_2:.2f}, the grains {de_1 - de_2:.2f})")
    lines += ["", f"The DE gathers its mass where the theory does (the crests' centres within {max(offsets) / math.pi:.3f}π "
              "at every size, against the 0.05π of the target): the crest target's misses are the tallest bin of a "
              "flatter top, not a displaced deposit. By the 5 % threshold the DE stops within "
              f"{100 * max(abs(x) for x in ratios):.0f} % of the theory at every size; the 1 % threshold (t_settle) also "
              "measures how long the theory's last percent of the mass creeps, which grows with the body" + creep + ".",
              ""]
    return lines


def _explored_section():
    """The table of every [dem] table tried for case (a) at a = 100 m (reports/dem_explore.py)."""
    explored = _explored()
    scored = [r for r in explored if r["kind"] == "score" and r["panel"] == "a"]
    if not scored:
        return []
    lines = ["**Everything tried for case (a)** at a = 100 m to t = 10 (`python -m reports.dem_explore`, kept in "
             "reports/data/dem/calibration/explored.json; [dem] keys beyond table 1's defaults; heap and tilt angles "
             "with their seed count in brackets, — where not measured; targets: L1 ≤ 0.3 × L1 at t = 0, crests "
             "within 0.05π of the theory's 0.453π and 1.453π, t_settle within 25 % of the theory's 5.14):", "",
             "| label | [dem] | heap | tilt | L1 (× L1 at t = 0) | crests DE (π) | worst (π) | t_settle DE / theory |",
             "|---|---|---|---|---|---|---|---|"]
    for r in scored:
        table = ", ".join(f"{k} = {str(v).lower() if isinstance(v, bool) else format(v, 'g')}" for k, v in r["dem"].items())
        crest = ", ".join(f"{d:.3f}" for d, _ in r["crests_pi"])
        lines.append(f"| {r['label']} | {table} | {_angle(r['dem'], 'heap', explored)} | {_angle(r['dem'], 'tilt', explored)} | "
                     f"{r['l1']:.3f} ({r['ratio']:.2f}) | {crest} | {r['worst_crest_pi']:.3f} | "
                     f"{_t(r['ts_de'])} / {_t(r['ts_c'])} |")
    others = [r for r in explored if r["kind"] in ("heap", "tilt") and not any(
        _material(s["dem"], r["kind"]) == _material(r["table"], r["kind"]) for s in scored)]
    if others:
        lines += ["", "Calibration points measured beside them: " + "; ".join(
            f"{r['kind']} at " + ", ".join(f"{k} = {v:g}" for k, v in r["table"].items()) + f": {_angle(r['table'], r['kind'], [r])}"
            for r in others) + "."]
    return lines + [""]


def _shedding_section():
    """Why 22(c) calibrated sheds nothing at a = 100 m: the shed height swept and the grains' greatest heights."""
    explored = _explored()
    swept = [r for r in explored if r["kind"] == "score" and r["panel"] == "c" and "shed_height_m" in r["dem"]]
    others = [r for r in explored if r["kind"] == "score" and r["panel"] == "c" and "shed_height_m" not in r["dem"]]
    heights = [r for r in explored if r["kind"] == "heights"]
    if not (swept and heights):
        return []
    h = heights[-1]
    rise = ", ".join(f"{k} m: {100 * v:.1f} %" for k, v in h["rose_above"].items())
    back = ", ".join(f"{k} m: {100 * v:.1f} %" for k, v in h["back_below_6m"].items())
    sweep = "; ".join(f"{r['dem']['shed_height_m']:g} m: {_pct(r['shed'])} (P {_pct(r['shed_P'])}), L1 {r['l1']:.3f}, "
                      f"H_max {r['H_max']:.2f}" for r in swept)
    return [
        f"**Why 22(c) calibrated sheds nothing at a = 100 m.** Not the force field (issue 23: the bottom row's force "
        "matches b₂/b₁ to 0.011) and not a lost count: a grain is shed when its centre is more than "
        "`dem.shed_height_m` = 25 m above the surface, and at a = 100 m none gets there. Run with nothing shed "
        f"below 200 m (`python -m reports.dem_explore heights 100 …`, t = 10), the share of the {h['grains']} grains "
        f"that ever rose above each height is {rise}; of those, back below 6 m (inside the deposit) by t = 10: {back}. "
        f"At t = 10 the highest grain is {h['final_max_m']:.1f} m up (99th percentile {h['final_p99_m']:.1f} m): "
        f"about as many grains as the theory sheds ({100 * h['rose_above']['6']:.1f} % against {_pct(swept[0]['shed_c'])}) "
        "rise above the 4 m layer, but they stay up there, in the deposit heaped at the ends of the major axis "
        f"(H_max {h['H_max']:.1f}), rather than leave. Lowering the shed height counts them instead (same run to t = 10, "
        f"theory {_pct(swept[0]['shed_c'])}): {sweep}; inside a deposit that tall, a lower height counts grains "
        "resting on the heap, so it is no fix. The lift-off itself is weaker on the small body: the theory sheds "
        "where the basal pressure ψ ≥ 0 (§3.1), a thin-layer condition on the surface, while at a = 100 m the "
        "4 m layer is 26 % of the least radius of curvature and its upper rows feel 0.72–0.87 of the bottom row's "
        "drive, and the rolling resistance that a 25° heap of discs needs is what holds them (issue 23: 19 % shed "
        "without rolling, 0.3 % at rolling 0.2, here 0 % at 0.3). At a = 250 m, "
        "ε = 0.016, the same table sheds like the theory (the row above): a small-body bias, not a bug."
        + ("" if not others else " Other tables tried at a = 100 m (t = 10): " + "; ".join(
            ", ".join(f"{k} = {v:g}" for k, v in r["dem"].items()) + f": shed {_pct(r['shed'])} (P {_pct(r['shed_P'])}), "
            f"L1 {r['l1']:.3f} against {r['l1_initial']:.3f} at t = 0, heap {_angle(r['dem'], 'heap', explored)}"
            for r in others) + " (sizes spread as case (a)'s: no more shedding, so not the packing)."),
        "",
    ]


def _ranks_section(timing):
    rows = timing["rows"]
    base = rows[0]["grain_steps_per_s"]
    return [
        "## MPI: `regolith dem --ranks N`",
        "",
        "LAMMPS runs on N ranks through the mpich wheel's `mpiexec` (`regolith_ref/dem/ranks.py`): every rank runs "
        "the same driver, each LAMMPS owning the grains in its subdomain (atoms created with explicit ids), the "
        "driver gathering them all (`gather_atoms_concat`, ordered by id) so that every rank takes the same "
        "shedding and stopping decisions (the wall limit is LAMMPS's `timer timeout`, the same on every rank); "
        "rank 0 writes the result. tests/dem/test_ranks.py: 1 and 2 ranks give the same grain counts, shed ledger "
        "and H*(ν) (to 1e-12) on a small shedding case.",
        "",
        f"Case (a) calibrated at a = 100 m ({rows[0]['grains']} grains) to t = {RANKS_T_END:g} ({rows[0]['steps']} "
        f"steps), interleaved, least wall of {RANKS_REPEATS}, on this shared host ({timing['cpus']} cores, load "
        f"{timing['load'][0]:.1f} at the end: the numbers are what a loaded 2-core machine gives, not LAMMPS's scaling):",
        "",
        "| ranks | wall (s) | grains×steps/s | speed-up |",
        "|---|---|---|---|",
        *[f"| {r['ranks']} | {r['wall_s']:.1f} | {r['grain_steps_per_s']:.3g} | {r['grain_steps_per_s'] / base:.2f} |"
          for r in rows],
        "",
    ]


FULL_T_END, FULL_MAX_STEPS = 30.0, 400_000
FULL = (1000.0,)


def import_full(panel, directory, also=None):
    """Keep the full-size calibrated run of 22(``panel``) in ``directory`` (its result.npz and
    summary.json, as ``de_run`` keeps a run) after checking that it ran this script's scene (to its
    t_end or an earlier one: the report compares both at the DE's last time) and its grains;
    ``also``: of that other table of ``CALIBRATED_ALSO_FULL``."""
    if panel not in ("a", "c"):
        raise SystemExit(f"--import-full: PANEL must be a or c (got {panel!r})")
    directory = pathlib.Path(directory)
    suffix = f"_{also}" if also else ""
    expected = next((path for path in full_scenes() if path.stem == f"fig22{panel}_full_calibrated{suffix}"), None)
    if expected is None:
        raise SystemExit(f"--import-full: no full-size scene of 22({panel}) with --also {also}")
    summary = json.loads((directory / "summary.json").read_text())
    argv = json.loads((directory / ".regolith-output").read_text())["argv"]
    if argv[1:2] != ["--resume"]:  # a resumed run's marker names its checkpoint, which is gone
        ran = Scene.from_toml(argv[1])
        if ran.replace(t_end=FULL_T_END) != Scene.from_toml(expected):
            raise SystemExit(f"--import-full: {directory} ran {argv[1]}, not {expected.relative_to(ROOT)} "
                             "(to its t_end or an earlier one)")
    grains = _full_grains(DemParams.from_table(dict(Scene.from_toml(expected).dem)))
    if summary["grains_initial"] != grains:
        raise SystemExit(f"--import-full: {directory} is not a run of {expected.relative_to(ROOT)} "
                         f"({summary['grains_initial']} grains, not {grains})")
    tag = f"fig22{panel}_a{FULL[0]:g}_calibrated{suffix}"
    for source, target in (("result.npz", f"{tag}.npz"), ("summary.json", f"{tag}.json")):
        (DATA / target).write_bytes((directory / source).read_bytes())
    return f"kept {tag}: t_final {summary['t_final']:.3g}, {summary['steps']} steps, {summary['wall_s']:.0f} s"


def full_scenes():
    """The full-size calibrated scenes of 22(a) and 22(c), as TOML files in reports/data/dem/scenes/."""
    folder = DATA / "scenes"
    folder.mkdir(exist_ok=True)
    paths = []
    names = {panel: name for panel, name, *_ in CASES}
    tables = [(panel, "", CALIBRATED[panel], "the calibrated [dem] keys") for panel in ("a", "c")]
    tables += [(panel, f"_{tag}", table, f"the calibrated [dem] keys, {ALSO_LABELS.get(tag, tag)}")
               for panel, tag, table in CALIBRATED_ALSO_FULL]
    for panel, suffix, table, what in tables:
        mapping_ = scene_mapping(names[panel], 1000.0, table["mu_gg"], FULL_T_END,
                                 **{k: v for k, v in table.items() if k != "mu_gg"})
        mapping_["numerics"]["max_steps"] = FULL_MAX_STEPS
        Scene.from_dict(mapping_)
        path = folder / f"fig22{panel}_full_calibrated{suffix}.toml"
        path.write_text(f"# Figure 22({panel}) at table 1's full size with {what} "
                        "(reports/make_dem.py writes this file).\n" + toml_text(mapping_))
        paths.append(path)
    return paths


def _full_grains(params):
    """The flowing grains of table 1's full size (a = 1000 m) with the [dem] keys ``params``."""
    from regolith_ref.dem import system

    return len(system.build(0.4, 1000.0, 4.0, params).flow)


def _not_done(calibrated):
    panels = [p for p in ("a", "c") if not any(r["panel"] == p and r["a"] in FULL for r in calibrated)]
    if not panels:
        return []
    estimates = []
    steps = math.ceil(FULL_T_END * float(scales.time_scale(0.4, 2.6e6, 1000.0)) / 0.09)
    for panel in panels:
        rates = [r["de"]["grain_steps_per_s"] for r in calibrated if r["panel"] == panel and "also" not in r
                 and r["a"] == max(SMALL)]
        if rates:
            grains = _full_grains(DemParams.from_table(CALIBRATED[panel]))
            estimates.append(f"22({panel}): {grains} grains × {steps} steps = {grains * steps:.3g} grain-steps, "
                             f"{grains * steps / rates[0] / 3600:.1f} h at the {rates[0]:.3g} grain-steps/s measured on "
                             f"this host (one core, shared) in the a = {max(SMALL):g} m calibrated run")
    paths = [path for path in full_scenes() if path.stem in [f"fig22{p}_full_calibrated" for p in panels]]
    return [
        "## Not done here: the full size, calibrated, of " + " and ".join(f"22({p})" for p in panels),
        "",
        f"Table 1's full size (a = 1000 m) calibrated, to rest (t = {FULL_T_END:g}), of "
        + " and ".join(f"22({p})" for p in panels) + " was not run "
        "(a shared 2-core host, one DE job at a time): " + "; ".join(estimates) + ". The commands (a checkpoint "
        "every unit of t; after an interruption the second line of each goes on from the last one; then "
        "`python -m reports.make_dem --import-full PANEL runs/...` keeps the run for this report):",
        "",
        "```",
        *[line for path in paths for line in (
            f"regolith dem {path.relative_to(ROOT)} --out runs/{path.stem}   # add --ranks N on a cluster",
            f"regolith dem --resume runs/{path.stem}")],
        "```",
        "",
        "(the scene files are written by this script: table 1's scene, the calibrated [dem] keys, t_end = "
        f"{FULL_T_END:g}, numerics.max_steps = {FULL_MAX_STEPS}).",
        "",
    ]


def _table_row(r, label):
    de, c = r["de"], r["continuum"]
    static = c["steps"] == 0  # the theory holds the layer at rest: no crest, no cost
    reached = f"{de['t_final']:.3g}" + (" (wall limit)" if de["stop_reason"] == "wall_limit" else "")
    return (f"| {label} | {r['a']:g} | {r['epsilon']:.3g} | {de['grains_initial']} | {reached} | "
            f"{r['l1']:.3f} | {r['l1_initial']:.3f} | {_pct(de['shed_fraction_prograde'])} / "
            f"{_pct(de['shed_fraction_retrograde'])} | {_pct(r['shed_c_pro'])} / {_pct(r['shed_c_retro'])} | "
            f"{r['asym_de'][0]:.3f} / {r['asym_de'][1]:.3f} | {r['asym_c'][0]:.3f} / {r['asym_c'][1]:.3f} | "
            f"{r['asym_de'][2]:+.3f} / {'—' if static else format(r['asym_c'][2], '+.3f')} | "
            f"{_t(de['t_settle_1e-2'])} / {'at rest from t = 0' if static else _t(c['t_settle_1e-2'])} | "
            f"{de['wall_s']:.0f} | {de['grain_steps_per_s']:.3g} | {r['wall_continuum']:.2f} | "
            f"{'— (no step)' if static else format(r['continuum_cell_steps_per_s'], '.3g')} |")


def _targets(r):
    """The issue's targets for a calibrated row, each with its measured value and verdict."""
    de, c = r["de"], r["continuum"]
    out = []
    if r["panel"] == "a":
        limit = 0.3 * r["l1_initial"]
        out.append(("L1 ≤ 0.3 × L1 at t = 0", f"{r['l1']:.3f} vs ≤ {limit:.3f}", r["l1"] <= limit))
        worst = max(abs(d - t) for d, t in r["crests"]) / math.pi
        out.append(("crests within 0.05π", "DE " + ", ".join(f"{d / math.pi:.3f}π" for d, _ in r["crests"])
                    + " / theory " + ", ".join(f"{t / math.pi:.3f}π" for _, t in r["crests"])
                    + f" (worst {worst:.3f}π)", worst <= 0.05))
        ts_de, ts_c = de["t_settle_1e-2"], c["t_settle_1e-2"]
        if ts_de is None or ts_c is None:
            out.append(("t_settle within 25 %", f"DE {_t(ts_de)} / theory {_t(ts_c)}", False))
        else:
            out.append(("t_settle within 25 %", f"DE {ts_de:.3g} / theory {ts_c:.3g} ({100 * (ts_de / ts_c - 1):+.0f} %)",
                        abs(ts_de / ts_c - 1) <= 0.25))
    elif r["panel"] == "c":
        shed_c = r["shed_c_pro"] + r["shed_c_retro"]
        ratio = de["shed_fraction"] / shed_c if shed_c > 0 else math.inf
        out.append(("shed within ±50 % of the theory's", f"{_pct(de['shed_fraction'])} vs {_pct(shed_c)} "
                    f"({100 * (ratio - 1):+.0f} %)", 0.5 <= ratio <= 1.5))
        out.append(("prograde side dominant", f"P {_pct(de['shed_fraction_prograde'])} / R "
                    f"{_pct(de['shed_fraction_retrograde'])}", de["shed_fraction_prograde"] > de["shed_fraction_retrograde"]))
        out.append(("L1 below L1 at t = 0", f"{r['l1']:.3f} vs {r['l1_initial']:.3f}", r["l1"] < r["l1_initial"]))
    return out


def _cost_ratio(rows):
    ratios = [r["de"]["wall_s"] / r["wall_continuum"] for r in rows if r["continuum"]["steps"]]
    return f"{min(ratios):.0f} to {max(ratios):.0f}"


def _full_size(rows):
    """What the full table-1 run reached, in words."""
    full = [r for r in rows if r["a"] == 1000.0]
    if not full:
        return []
    r = full[0]
    de, c = r["de"], r["continuum"]
    why = "its wall-time cap" if de["stop_reason"] == "wall_limit" else "t_end"
    whole = r.get("continuum_to_t_end", c)
    settle = whole["t_settle_1e-2"]
    reached = ("still flowing: both deposits are compared at that same t, neither at rest"
               if de["moving_fraction"] > 1e-2 else "with at most 1 % of the grains still moving")
    return ["", f"**The full table-1 size** (case 22(c), a = 1000 m, {de['grains_initial']} flowing grains, "
            f"{de['wall_grains']} lining grains) ran {de['steps']} steps in {de['wall_s']:.0f} s of wall time to "
            f"t = {de['t_final']:.3g} ({de['t_final_s']:.0f} s), stopped by {why}, {reached} (moving fraction "
            f"{de['moving_fraction']:.2f}); the continuum to t = {T_END:g} "
            + ("does not settle to 1 % either" if settle is None else f"settles to 1 % at t = {settle:.3g}")
            + f" and sheds {_pct(whole['shed_fraction'])}. The DE's shed by its end: {_pct(de['shed_fraction'])} of the grains "
            f"(prograde {_pct(de['shed_fraction_prograde'])}).", ""]


def _lammps_version():
    from regolith_ref.dem.runtime import new_lammps

    lmp = new_lammps()
    try:
        return lmp.version()
    finally:
        lmp.close()


if __name__ == "__main__":
    main()
