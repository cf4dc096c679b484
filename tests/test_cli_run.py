"""`regolith run` and `regolith equipotential`: outputs, summary keys, refusal to overwrite,
bad scenes (exit 2, one line, nothing written)."""

import json

import numpy as np
import pytest

from regolith_ref.cli import main
from regolith_ref.result import SUMMARY_KEYS

SCENE = """
[body]
mu_e = 0.4
[rotation]
omega = 0.34
[regolith]
delta_deg = 10.0
epsilon = 0.004
[initial]
kind = "uniform"
H = 1.0
[numerics]
cells = 64
t_end = 5.0
[output]
times = [0.0, 1.0]
"""


@pytest.fixture
def scene_file(tmp_path):
    path = tmp_path / "scene.toml"
    path.write_text(SCENE)
    return path


def test_run_writes_result_summary_and_plot(scene_file, tmp_path, capsys):
    out = tmp_path / "out"
    assert main(["run", str(scene_file), "--out", str(out), "--json"]) == 0
    summary = json.loads(capsys.readouterr().out)
    assert set(SUMMARY_KEYS) <= set(summary)
    assert sorted(p.name for p in out.iterdir()) == [".regolith-output", "deposit.png", "result.npz", "summary.json"]
    assert json.loads((out / "summary.json").read_text()) == summary
    with np.load(out / "result.npz") as data:
        assert {"nu", "t", "H", "h", "u"} <= set(data.files)
        assert data["H"].shape == (3, 64) and data["t"].tolist() == [0.0, 1.0, 5.0]
    assert abs(summary["mass_final"] + summary["mass_shed"] - summary["mass_initial"]) <= 1e-12


def test_existing_output_needs_force_and_is_then_replaced(scene_file, tmp_path, capsys):
    out = tmp_path / "out"
    assert main(["run", str(scene_file), "--out", str(out)]) == 0
    before = (out / "summary.json").stat().st_mtime_ns
    assert main(["run", str(scene_file), "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "--force" in err[0] and (out / "summary.json").stat().st_mtime_ns == before
    assert main(["run", str(scene_file), "--out", str(out), "--force"]) == 0
    assert (out / "summary.json").stat().st_mtime_ns != before
    assert [p.name for p in tmp_path.iterdir() if p.name.startswith(".")] == []  # no staging folder left


@pytest.mark.parametrize("edit,flag", [("mu_e = 0.4", "body.mu_e"), ("cells = 64", "numerics.cells"),
                                       ("delta_deg = 10.0", "regolith.delta_deg")])
def test_bad_scene_exits_2_and_writes_nothing(tmp_path, capsys, edit, flag):
    path = tmp_path / "bad.toml"
    path.write_text(SCENE.replace(edit, edit.split("=")[0] + "= -3"))
    out = tmp_path / "out"
    assert main(["run", str(path), "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and flag in err[0] and not out.exists()


def test_equipotential_command(scene_file, tmp_path):
    out = tmp_path / "eq"
    assert main(["equipotential", str(scene_file), "--out", str(out)]) == 0
    with np.load(out / "equipotential.npz") as data:
        assert data["H"].shape == (64,) and np.all(data["H"] >= 0) and np.any(data["H"] == 0)


def test_equipotential_refuses_above_the_shedding_rate(scene_file, tmp_path, capsys):
    scene_file.write_text(SCENE.replace("omega = 0.34", "omega = 1.2"))
    assert main(["equipotential", str(scene_file), "--out", str(tmp_path / "eq")]) == 2
    assert "omega_sh" in capsys.readouterr().err
