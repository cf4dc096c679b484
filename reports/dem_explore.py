"""The exploration behind reports/dem.md's calibration of case (a) (issue 23): one [dem] table at a
time, scored or measured, each result appended to reports/data/dem/calibration/explored.json, which
`python -m reports.make_dem` prints as the table of everything tried.

    python -m reports.dem_explore score LABEL PANEL A T_END '{"mu_gg": 0.09, ...}'   # figure 22(PANEL) at a (m)
    python -m reports.dem_explore heap|tilt PHI '{"mu_gg": 0.09, ...}' [SEEDS]       # one calibration point
    python -m reports.dem_explore heights A '{"mu_gg": 0.577, ...}'                  # 22(c): how high grains rise

``score`` runs the DE and the continuum to the same t and keeps L1(DE, theory), L1 at t = 0, the
crests (make_dem.crests), t_settle(1 %) and the shed fractions; ``heights`` runs 22(c) with nothing
shed below 200 m and keeps each grain's greatest and final height above the surface.
"""

import json
import math
import sys

import numpy as np

from reports import make_dem as M

EXPLORED = M.CALIBRATION_DIR / "explored.json"
SCENES = {"a": "table1_omega032", "b": "table1_omega075", "c": "table1_omega100"}


def score(label, panel, a, t_end, table):
    """Figure 22(panel) at a with the [dem] keys ``table`` against the continuum at the same t."""
    from regolith_ref.dem import mapping
    from regolith_ref.dem.run import run

    scene = M.calibrated_scene(SCENES[panel], a, table, t_end=t_end)
    result = run(scene)
    arrays, s = result.arrays(), result.summary
    H_c, sc, _, _ = M.continuum(scene, float(arrays["t"][-1]))
    lengths = mapping.bin_lengths(scene.mu_e, a, M.BINS)
    axis = "major" if abs(math.cos(float(sc["nu_H_max"]))) > abs(math.sin(float(sc["nu_H_max"]))) else "minor"
    l1, l1_0 = (mapping.l1_distance(H, H_c, lengths) for H in (arrays["H"][-1], arrays["H"][0]))
    crests = M.crests(arrays["H"][-1], H_c, axis)
    return {"kind": "score", "label": label, "panel": panel, "a": a, "dem": table, "l1": l1, "l1_initial": l1_0, "ratio": l1 / l1_0,
            "crests_pi": [(d / math.pi, t / math.pi) for d, t in crests],
            "worst_crest_pi": max(abs(d - t) for d, t in crests) / math.pi,
            "ts_de": s["t_settle_1e-2"], "ts_c": sc["t_settle_1e-2"], "shed": s["shed_fraction"],
            "shed_P": s["shed_fraction_prograde"], "shed_R": s["shed_fraction_retrograde"],
            "shed_c": (sc["mass_shed_prograde"] + sc["mass_shed_retrograde"]) / sc["mass_initial"],
            "H_max": s["H_max"], "wall_s": s["wall_s"], "gsps": s["grain_steps_per_s"], "t": float(arrays["t"][-1]),
            "stop": s["stop_reason"], "moving": s["moving_fraction"], "grains": s["grains_initial"]}


def calibration_point(kind, phi, table, seeds=3):
    from regolith_ref.dem.calibrate import measure
    from regolith_ref.dem.params import DemParams

    return {"kind": kind, "table": table, **measure(kind, DemParams.from_table(table), seeds, phi)}


def heights(a, table):
    """22(c) at a with nothing shed below 200 m: each grain's greatest and final height above the surface."""
    from regolith_ref.dem import run as dem_run
    from regolith_ref.dem import simulation

    seen, greatest, final = {}, {}, {}
    state, height = simulation.Simulation.state, dem_run.mapping.height

    def traced_state(self):
        out = state(self)
        seen["ids"] = out[0]
        return out

    def traced_height(xy, mu_e, a_):
        h = height(xy, mu_e, a_)
        for i, x in zip(seen["ids"].tolist(), h.tolist()):
            greatest[i], final[i] = max(greatest.get(i, 0.0), x), x
        return h

    simulation.Simulation.state, dem_run.mapping.height = traced_state, traced_height
    try:
        scene = M.calibrated_scene(SCENES["c"], a, {**table, "shed_height_m": 200.0}, t_end=10.0)
        summary = dem_run.run(scene).summary
    finally:
        simulation.Simulation.state, dem_run.mapping.height = state, height
    top, last = np.array([greatest[i] for i in sorted(greatest)]), np.array([final[i] for i in sorted(greatest)])
    return {"kind": "heights", "a": a, "table": table, "grains": len(top),
            "rose_above": {h: float(np.mean(top > h)) for h in (6, 8, 10, 12, 15, 20, 25)},
            "back_below_6m": {h: float(np.mean((top > h) & (last < 6))) for h in (6, 8, 10, 12, 15, 20, 25)},
            "final_max_m": float(last.max()), "final_p99_m": float(np.percentile(last, 99)), "H_max": summary["H_max"]}


def append(row):
    rows = json.loads(EXPLORED.read_text()) if EXPLORED.exists() else []
    EXPLORED.write_text(json.dumps(rows + [row], indent=1) + "\n")
    print(json.dumps(row))


def main(argv):
    if argv[0] == "score":
        append(score(argv[1], argv[2], float(argv[3]), float(argv[4]), json.loads(argv[5])))
    elif argv[0] in ("heap", "tilt"):
        append(calibration_point(argv[0], float(argv[1]), json.loads(argv[2]), int(argv[3]) if len(argv) > 3 else 3))
    elif argv[0] == "heights":
        append(heights(float(argv[1]), json.loads(argv[2])))
    else:
        raise SystemExit(__doc__)


if __name__ == "__main__":
    main(sys.argv[1:])
