"""The scene contract: the TOML tables and keys, defaults, and one-line errors naming the key."""

import math
import pathlib

import pytest

from regolith_ref import Initial, Scene, SceneError

SCENES = sorted((pathlib.Path(__file__).parent.parent / "scenes").glob("*.toml"))
BASE = {"body": {"mu_e": 0.4}, "rotation": {"omega": 0.34},
        "regolith": {"delta_deg": 4.0, "epsilon": 0.004},
        "initial": {"kind": "uniform", "H": 1.0}, "numerics": {"cells": 1024, "t_end": 200.0}}


def _with(table, key, value):
    mapping = {t: dict(v) for t, v in BASE.items()}
    mapping.setdefault(table, {})[key] = value
    return mapping


def test_contract_example_and_defaults():
    scene = Scene.from_dict(BASE)
    assert scene.phi_deg == 4.0 and scene.cfl == 0.4 and scene.coriolis and scene.shedding
    assert scene.times == (0.0, 200.0)  # t = 0 is always a snapshot (issue 15)
    dune = Scene.from_dict({**BASE, "initial": {"kind": "dune", "nu0": 3.14159, "amplitude": 3.0,
                                                  "width": 0.15, "base": 0.05},
                            "physics": {"pressure": False}, "output": {"times": [0.0, 5.0, 10.0]}})
    assert dune.initial == Initial("dune", 1.0, 3.14159, 3.0, 0.15, 0.05) and not dune.pressure
    assert dune.times == (0.0, 5.0, 10.0, 200.0)


@pytest.mark.parametrize("path", SCENES, ids=lambda p: p.name)
def test_shipped_scenes_load(path):
    scene = Scene.from_toml(path)
    assert scene.mu_e == 0.4 and scene.epsilon == 0.004 and scene.delta_deg == scene.phi_deg


@pytest.mark.parametrize("table,key,value,message", [
    ("body", "mu_e", 0.0, "body.mu_e must be in [1e-06, 50]"),
    ("body", "mu_e", "0.4", "body.mu_e must be a finite number"),
    ("rotation", "omega", math.inf, "rotation.omega must be a finite number"),
    ("regolith", "delta_deg", 90.0, "regolith.delta_deg must be in [0, 90)"),
    ("regolith", "phi_deg", 3.0, "regolith.phi_deg must be in [4, 90)"),
    ("regolith", "epsilon", 0.0, "regolith.epsilon must be in (0, 0.1]"),
    ("regolith", "epsilon", 0.2, "regolith.epsilon must be in (0, 0.1]"),
    ("numerics", "cells", 4, "numerics.cells must be an integer in [32, 1048576]"),
    ("numerics", "cells", 16, "numerics.cells must be an integer in [32, 1048576] (got 16): on fewer cells a wet/dry front"),
    ("numerics", "cells", 64.0, "numerics.cells must be an integer"),
    ("numerics", "t_end", -1.0, "numerics.t_end must be in (0, 1e+07]"),
    ("numerics", "cfl", 0.8, "numerics.cfl must be in (0, 0.5]"),
    ("numerics", "limiter", "superbee", "numerics.limiter must be one of minmod, mc, none"),
    ("numerics", "integrator", "euler", "numerics.integrator must be one of ssp-rk2, ssp-rk3"),
    ("numerics", "bogus", 1, "unknown key numerics.bogus"),
    ("physics", "coriolis", "yes", "physics.coriolis must be true or false"),
    ("output", "times", [5.0, 1.0], "output.times must be strictly increasing"),
    ("output", "times", [300.0], "output.times must be in [0, 200]"),
    ("rotation", "omega", 1e200, "rotation.omega must be in [-1e+06, 1e+06]"),
    ("initial", "H", -1.0, "initial.H must be in [1e-12, 1e+06]"),
    ("initial", "H", 1e300, "initial.H must be in [1e-12, 1e+06]"),
    ("initial", "H", 1e-300, "initial.H must be in [1e-12, 1e+06]"),
    ("initial", "kind", "cone", "initial.kind must be \"uniform\" or \"dune\""),
    ("initial", "width", 0.1, "initial.width does not apply to kind = 'uniform'"),
])
def test_bad_scene_names_the_key_and_range(table, key, value, message):
    with pytest.raises(SceneError) as error:
        Scene.from_dict(_with(table, key, value))
    assert message in str(error.value) and "\n" not in str(error.value)


def test_unknown_and_missing_tables():
    with pytest.raises(SceneError, match="unknown table 'segregation'"):
        Scene.from_dict({**BASE, "segregation": {}})
    with pytest.raises(SceneError, match=r"table \[numerics\] is required"):
        Scene.from_dict({k: v for k, v in BASE.items() if k != "numerics"})


def test_unreadable_toml(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text("[body\nmu_e = ")
    with pytest.raises(SceneError, match="not valid TOML"):
        Scene.from_toml(bad)
    with pytest.raises(SceneError, match="cannot be read"):
        Scene.from_toml(tmp_path / "missing.toml")
