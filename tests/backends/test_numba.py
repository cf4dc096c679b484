"""The compiled backend (numerics.backend = "numba", regolith_ref/backends): the NumPy reference's
results bit for bit (final q₁, q₂, Φ̄, snapshot times, shed ledger, every summary key, the history) on every
scene of scenes/ and every numerics and physics option, alone and in batches; its refusals."""

import glob
import json
import math
import pathlib
import warnings

import numpy as np
import pytest

from regolith_ref import Scene, solve
from regolith_ref.cli import main
from regolith_ref.run.solver import runner

numba = pytest.importorskip("numba")

ROOT = pathlib.Path(__file__).resolve().parent.parent.parent
SCENES = sorted(glob.glob(str(ROOT / "scenes" / "*.toml")))
FIG11A = Scene.from_toml(ROOT / "scenes" / "fig11a.toml").replace(cells=128, t_end=2.0, output_times=(0.25,))


def _small(path, cells=128, t_end=2.0):
    scene = Scene.from_toml(path)
    t_end = min(scene.t_end, t_end)
    return scene.replace(cells=cells, t_end=t_end, output_times=tuple(t for t in scene.output_times if t <= t_end))


def _run(scenes, backend, **kw):
    batch = [s.replace(backend=backend) for s in scenes] if isinstance(scenes, list) else scenes.replace(backend=backend)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        results = solve(batch, **kw)
    return results if isinstance(results, list) else [results]


def _assert_same(scenes, **kw):
    """Both backends' results: every array and every summary value equal (bit for bit; −0 = 0)."""
    for a, b in zip(_run(scenes, "numpy", **kw), _run(scenes, "numba", **kw)):
        for name in ("t", "q1", "q2", "h", "u", "H"):
            assert np.array_equal(getattr(a, name), getattr(b, name)), name
        assert (a.phi is None) == (b.phi is None) and (a.phi is None or np.array_equal(a.phi, b.phi))
        assert a.shed.keys() == b.shed.keys() and all(np.array_equal(a.shed[k], b.shed[k]) for k in a.shed)
        assert json.dumps(a.summary, sort_keys=True) == json.dumps(b.summary, sort_keys=True)
        assert a.history.keys() == b.history.keys() and all(np.array_equal(a.history[k], b.history[k]) for k in a.history)
    return a


@pytest.mark.parametrize("path", SCENES, ids=[pathlib.Path(p).stem for p in SCENES])
def test_every_scene_gives_the_numpy_results_bit_for_bit(path):
    _assert_same(_small(path))


@pytest.mark.parametrize("numerics", [dict(limiter="mc"), dict(limiter="none", t_end=0.5), dict(theta=1.5),
                                      dict(integrator="ssp-rk3"), dict(variables="velocity"),
                                      dict(variables="equilibrium", t_end=0.5), dict(phi_deg=20.0),
                                      dict(coriolis=False), dict(curvature=False), dict(pressure=False),
                                      dict(shedding=False, omega=1.2), dict(omega=0.0),
                                      dict(coriolis=False, curvature=False, pressure=False, shedding=False)],
                         ids=lambda d: ",".join(f"{k}={v}" for k, v in d.items()))
def test_every_option_gives_the_numpy_results_bit_for_bit(numerics):
    _assert_same(FIG11A.replace(**numerics))


def test_a_shedding_scene_keeps_the_same_ledger():
    """Post-critical (figure 12(a)): mass shed on both backends, the same cells at the same times."""
    result = _assert_same(_small(ROOT / "scenes" / "fig12a.toml", t_end=3.0))
    assert result.summary["mass_shed"] > 0.0


def test_a_batch_mixing_physics_switches_and_mixtures_gives_the_numpy_results():
    """Rows of one batch take different specialised kernels (and a mixture beside mono-disperse
    rows): each row as NumPy computes it."""
    mixture = _small(ROOT / "scenes" / "fig19.toml")
    scenes = [FIG11A, FIG11A.replace(coriolis=False), FIG11A.replace(pressure=False, omega=1.2),
              FIG11A.replace(curvature=False, phi_deg=10.0), mixture.replace(cells=128)]
    _assert_same(scenes)


def test_manufactured_sources_give_the_numpy_results():
    """A source callback (s₁, s₂) of the manufactured solution (SSP-RK2 and RK3, whose stages
    evaluate it at other times), and (s₁, s₂, s₃) with a mixture."""
    from regolith_ref.conformance.manufactured import exact, residual_source

    scene = Scene(mu_e=0.4, omega=0.34, delta_deg=4.0, epsilon=0.004, t_end=0.3, cfl=0.3, cells=64, limiter="none")
    x = (np.arange(64) + 0.5) * 2 * math.pi / 64
    _assert_same(scene, source=residual_source(scene), initial_state=exact(scene, x, 0.0))
    rk3 = scene.replace(integrator="ssp-rk3", output_times=(0.1, 0.2))  # stage times ≠ 1, observations inside
    _assert_same(rk3, source=residual_source(rk3), initial_state=exact(rk3, x, 0.0))
    mix = scene.replace(mixture=_small(ROOT / "scenes" / "fig19.toml").mixture)
    _assert_same(mix, source=lambda nu, t: (0.0 * nu, 0.0 * nu, 1e-3 * np.cos(nu) ** 2),
                 initial_state=(*exact(scene, x, 0.0), 0.5 + 0.0 * x))


def test_the_backend_is_the_compiled_one():
    """The twin of the equality tests: the numba scene really runs the compiled stepper."""
    from regolith_ref.backends.numba_stepper import NumbaStepper
    from regolith_ref.numerics.stepper import Stepper

    assert type(runner([FIG11A]).stepper) is Stepper
    assert type(runner([FIG11A.replace(backend="numba")]).stepper) is NumbaStepper


def test_the_specialised_kernels_are_the_ones_the_switches_allow():
    """Each row takes the operator specialised to what its grid switches off (ω = 0 like Coriolis off)."""
    stepper = runner([FIG11A.replace(backend="numba"), FIG11A.replace(backend="numba", coriolis=False),
                      FIG11A.replace(backend="numba", omega=0.0, pressure=False)]).stepper
    assert {tuple(rows): off for off, _, rows in stepper.groups} == {(0,): (), (1,): ("coriolis",),
                                                                    (2,): ("coriolis", "pressure")}


def test_a_switched_kernel_is_the_one_specialised_to_its_variant():
    from regolith_ref._generated import kernels_numba as kn

    rng = np.random.default_rng(3)
    for name in kn.SPECIALISED:
        switched = getattr(kn, f"{name}_switched")
        arity = switched.py_func.__code__.co_argcount - 1
        for _ in range(20):
            args = tuple(rng.uniform(0.1, 2.0, arity))
            for variant, off in enumerate(kn.COMBINATIONS):
                assert switched(variant, *args) == kn.SPECIALISED[name][off](*args), (name, off)


def test_a_kernel_loop_is_its_kernel_at_every_element_and_variant():
    """``<kernel>_loop`` (derivation/codegen/numba_emitter.py): the specialised kernel of its
    variant at each element of a row, its row constants (ε, ω, q₁,tol, tan δ) one value for all."""
    from derivation.codegen.numba_emitter import ROW_CONSTANTS
    from regolith_ref._generated import kernels_numba as kn

    rng = np.random.default_rng(5)
    for name in kn.SPECIALISED:
        loop = getattr(kn, f"{name}_loop")
        arguments = loop.py_func.__code__.co_varnames[1:kn.SPECIALISED[name][()].py_func.__code__.co_argcount + 1]
        inputs = [float(rng.uniform(0.1, 2.0)) if a in ROW_CONSTANTS else rng.uniform(0.1, 2.0, 16) for a in arguments]
        outputs = loop.py_func.__code__.co_argcount - 1 - len(arguments)
        for variant, off in enumerate(kn.COMBINATIONS):
            out = [np.full(16, np.nan) for _ in range(outputs)]
            loop(variant, *inputs, *out)
            for j in range(16):
                want = kn.SPECIALISED[name][off](*(x if np.isscalar(x) else x[j] for x in inputs))
                got = tuple(o[j] for o in out)
                assert got == (want if isinstance(want, tuple) else (want,)), (name, off, j)


def test_a_bad_backend_names_the_key():
    from regolith_ref.model.scene import SceneError

    with pytest.raises(SceneError, match=r"numerics.backend must be one of numpy, numba"):
        FIG11A.replace(backend="fortran")


def test_run_backend_flag_overrides_the_scene_and_a_bad_one_exits_2(tmp_path, capsys):
    scene = tmp_path / "s.toml"
    scene.write_text((ROOT / "scenes" / "fig11a.toml").read_text().replace("cells = 1024", "cells = 64")
                     .replace("t_end = 200.0", "t_end = 0.5").replace("times = [0.0, 2.0, 4.0, 8.0, 16.0]", "times = []"))
    assert main(["run", str(scene), "--out", str(tmp_path / "a"), "--backend", "numba"]) == 0
    assert main(["run", str(scene), "--out", str(tmp_path / "b")]) == 0
    a, b = np.load(tmp_path / "a" / "result.npz"), np.load(tmp_path / "b" / "result.npz")
    assert a.files == b.files
    # The stored scene says which backend ran it; every array is the same bit for bit.
    assert all(np.array_equal(a[k], b[k]) for k in a.files if k != "scene")
    assert json.loads(str(a["scene"]))["backend"] == "numba" and json.loads(str(b["scene"]))["backend"] == "numpy"
    capsys.readouterr()
    assert main(["run", str(scene), "--out", str(tmp_path / "c"), "--backend", "cuda"]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "--backend must be one of numpy, numba" in err
    assert not (tmp_path / "c").exists()


def test_a_missing_numba_exits_2_naming_the_extra(tmp_path, capsys, monkeypatch):
    from regolith_ref import backends

    monkeypatch.setattr(backends.importlib.util, "find_spec", lambda name: None)
    scene = tmp_path / "s.toml"
    scene.write_text((ROOT / "scenes" / "fig11a.toml").read_text().replace("cells = 1024", "cells = 64\nbackend = \"numba\""))
    assert main(["run", str(scene), "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and 'numerics.backend = \'numba\' needs the optional dependency numba: pip install ".[fast]"' in err
    assert not (tmp_path / "out").exists()


def test_a_sweep_of_a_missing_backend_exits_2_before_running(tmp_path, capsys, monkeypatch):
    from regolith_ref import backends

    monkeypatch.setattr(backends.importlib.util, "find_spec", lambda name: None)
    sweep = tmp_path / "s.toml"
    sweep.write_text((ROOT / "sweeps" / "fig13a.toml").read_text().replace("[base.numerics]\n", '[base.numerics]\nbackend = "numba"\n'))
    assert main(["sweep", str(sweep), "--out", str(tmp_path / "out"), "--workers", "1"]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and 'pip install ".[fast]"' in err
    assert not (tmp_path / "out").exists()


def test_the_frictionless_dam_break_with_phi_above_delta_is_the_numpy_result_bit_for_bit():
    """k from the flow with its drift tolerance (kt.stretching, STRETCHING_TOL): the case that needs
    it (tests/solver/test_kt.py), where the layer's interior drifts and the front stretches."""
    from regolith_ref._generated import geometry
    from regolith_ref.model.grid import cell_centres

    cells, mu_e = 256, 10.0
    nu = cell_centres(cells)
    H = np.where(np.abs(nu - math.pi / 2) < 0.6, 1.0, 0.0)
    scene = Scene.from_dict({"body": {"mu_e": mu_e}, "rotation": {"omega": 0.0},
                             "regolith": {"delta_deg": 0.0, "phi_deg": 30.0, "epsilon": 0.05},
                             "physics": {"coriolis": False, "curvature": False},
                             "initial": {"kind": "uniform", "H": 1.0},
                             "numerics": {"cells": cells, "t_end": 0.5}, "output": {"times": [0.25]}})
    result = _assert_same(scene, initial_state=(H / geometry.sqrt_g(nu, mu_e), np.zeros(cells)))
    assert result.summary["moving_fraction"] > 0.5


@pytest.mark.parametrize("n", [1, 7, 8, 9, 64, 1027])
def test_the_pipelined_largest_speed_is_the_running_maximum_bit_for_bit(n):
    """``numba_kt._largest`` (eight running maxima) against its definition, the running
    ``_maximum`` from −∞ in order: the same bits on speeds with NaNs, on ties of +0 and −0 (where
    the order shows in the sign) and on lengths that are not a multiple of eight."""
    from regolith_ref._generated.kernels_numba import _maximum
    from regolith_ref.backends.numba_kt import _largest

    rng = np.random.default_rng(n)
    cases = [rng.random(n), np.where(rng.random(n) < 0.5, 0.0, -0.0), np.zeros(n), -np.zeros(n)]
    with_nan = rng.random(n)
    with_nan[rng.integers(n)] = np.nan
    cases.append(with_nan)
    if n >= 16:  # the last zero in another running maximum than an earlier zero of the other sign
        tie = -np.ones(n)
        tie[7], tie[14] = -0.0, 0.0
        cases.append(tie)
    for a in cases:
        running = -np.inf
        for x in a:
            running = _maximum(running, x)
        got = _largest(a)
        assert (np.isnan(got) and np.isnan(running)) or (got == running and np.signbit(got) == np.signbit(running))
        assert np.isnan(got) or got == np.max(a)


def test_the_grid_pool_gives_back_every_row_of_every_scene_and_shares_the_equal_ones():
    """``numba_kt.grid_pool``: ``pool[index[k, b]]`` is scene b's row ``GRID_ROWS[k]`` bit for bit
    (also the well-balanced option's rows); a batch differing in ω alone shares the body's
    geometry (one row of √g terms for all) but not b₁, b₂; scenes on different bodies share none of
    their √g rows."""
    from regolith_ref.backends.numba_kt import EQUILIBRIUM_ROWS, GRID_ROWS, grid_pool
    from regolith_ref.model.grid import build_grid

    scenes = [FIG11A.replace(omega=FIG11A.omega + 1e-3 * i) for i in range(4)] + [FIG11A.replace(mu_e=0.5)]
    for batch, names in ((scenes, GRID_ROWS), ([s.replace(variables="equilibrium") for s in scenes],
                                              GRID_ROWS + EQUILIBRIUM_ROWS)):
        grid = build_grid(batch)
        pool, index = grid_pool(grid, len(batch))
        assert index.shape == (len(names), len(batch))
        for k, name in enumerate(names):
            rows = np.broadcast_to(getattr(grid, name), (len(batch), grid.cells))
            for b in range(len(batch)):
                assert pool[index[k, b]].tobytes() == np.ascontiguousarray(rows[b], float).tobytes(), (name, b)
        shared = {name: len(set(index[k, :4])) for k, name in enumerate(names)}
        assert shared["inv_sqrt_g"] == shared["g_face"] == 1 and shared["sqrt_g_b1"] == shared["sqrt_g_b2"] == 4
        assert index[names.index("inv_sqrt_g"), 4] != index[names.index("inv_sqrt_g"), 0]


def test_a_source_runs_inside_the_compiled_interval_and_its_steps_are_not_taken_in_python(monkeypatch):
    """A source callback no longer sends the steps back to Python: the loop between observations
    calls it (``numba_interval.source_row``, once per scene and operator evaluation), and the
    stepper's Python operator runs only for the steps the controller takes itself (a handful per
    observation), not for each of the run's steps."""
    from regolith_ref.backends import numba_interval
    from regolith_ref.backends.numba_stepper import NumbaStepper

    calls = {"source_row": 0, "operator": 0}
    source_row, operator = numba_interval.source_row, NumbaStepper.operator

    def counted_row(*args):
        calls["source_row"] += 1
        return source_row(*args)

    def counted_operator(self, *args):
        calls["operator"] += 1
        return operator(self, *args)

    monkeypatch.setattr(numba_interval, "source_row", counted_row)
    monkeypatch.setattr(NumbaStepper, "operator", counted_operator)
    scene = FIG11A.replace(backend="numba", output_times=(2.0,), t_end=6.0)
    result = solve(scene, source=lambda nu, t: (1e-3 * np.cos(nu) ** 2, 0.0 * nu))
    steps = result.summary["steps"]
    assert steps > 50 and calls["source_row"] >= 2 * (steps - 4) and calls["operator"] <= 12


def test_a_source_draining_a_cell_is_refused_by_the_compiled_loop_with_the_numpy_message():
    """The loop hands the drained step back: the controller takes it and refuses it, as NumPy does."""
    def drain(nu, t):
        return np.where(np.abs(nu - np.pi) < 0.5, -50.0, 0.0), 0 * nu

    messages = []
    for backend in ("numpy", "numba"):
        with pytest.raises(ValueError, match=r"source: in scene 0 .* drains more mass than the cell") as refused:
            solve(FIG11A.replace(backend=backend, t_end=1.0), source=drain)
        messages.append(str(refused.value))
    assert messages[0] == messages[1]


def test_two_threads_solving_with_their_own_sources_each_get_their_own():
    """The loop reaches a source through its thread's running stepper: two sourced solves in two
    threads at once each give the result of their own source (the NumPy backend's, bit for bit)."""
    import threading

    scenes = [FIG11A.replace(t_end=1.0, backend=b) for b in ("numpy", "numba")]
    sources = [lambda nu, t: (1e-3 * np.cos(nu) ** 2, 0.0 * nu), lambda nu, t: (2e-3 * np.sin(nu) ** 2, 0.0 * nu)]
    expected = [solve(scenes[0], source=s).q1 for s in sources]
    got = [None, None]

    def run(k):
        got[k] = solve(scenes[1], source=sources[k]).q1

    threads = [threading.Thread(target=run, args=(k,)) for k in range(2)]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join()
    assert not np.array_equal(expected[0], expected[1])
    assert all(np.array_equal(g, e) for g, e in zip(got, expected))


def test_a_source_that_changes_its_number_of_terms_is_refused_from_the_loop():
    """The loop's buffer holds as many terms as the source gave before; a call returning another
    count is refused with one line (a mixture scene may return (s1, s2) or (s1, s2, s3), not both)."""
    mix = FIG11A.replace(mixture=_small(ROOT / "scenes" / "fig19.toml").mixture, backend="numba", t_end=1.0)

    def flip(nu, t):
        return (0.0 * nu, 0.0 * nu) if t == 0.0 else (0.0 * nu, 0.0 * nu, 0.0 * nu)

    with pytest.raises(ValueError, match=r"source\(nu, t\) must return as many terms at every call \(2 before, 3 at t = "):
        solve(mix, source=flip)
    assert solve(mix, source=lambda nu, t: (0.0 * nu, 0.0 * nu, 0.0 * nu)).summary["steps"] > 0  # the twin
