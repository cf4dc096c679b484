"""The controller (regolith_ref/run/controller.py): when a scene is at rest; and its output times are
observations, not part of the trajectory: steps are never cut to land on them, and a snapshot
inside a step is the linear interpolation in time of the two states that bracket it (second order,
like the scheme; h ≥ 0, the mass and the shed ledger exact)."""

import numpy as np
import pytest

from regolith_ref import Scene, solve
from regolith_ref.numerics.kt import Tendencies
from regolith_ref.run.solver import runner

FIG11A = Scene.from_toml("scenes/fig11a.toml").replace(cells=128, output_times=())


def _same_trajectory(a, b):
    assert a.summary["steps"] == b.summary["steps"]
    assert a.summary["t_final"] == b.summary["t_final"]
    assert a.summary["t_rest"] == b.summary["t_rest"]
    for name in ("q1", "q2", "h", "u"):
        assert np.array_equal(getattr(a, name)[-1], getattr(b, name)[-1]), name
    for name, values in a.history.items():
        assert np.array_equal(values, b.history[name]), name
    for name, values in a.shed.items():
        assert np.array_equal(values, b.shed[name]), name


@pytest.mark.parametrize("scene", [
    FIG11A,  # to rest (t ≈ 47 at this N)
    Scene.from_toml("scenes/fig12a.toml").replace(cells=128, t_end=4.0, output_times=()),  # shedding
    Scene.from_toml("scenes/fig19.toml").replace(cells=128, t_end=2.0, output_times=()),  # a mixture
], ids=["fig11a-to-rest", "fig12a-shedding", "fig19-mixture"])
def test_two_runs_differing_only_in_output_times_have_identical_trajectories(scene):
    bare = solve(scene)
    dense = solve(scene.replace(output_times=tuple(np.linspace(0.0, scene.t_end, 41)[1:-1])))
    odd = solve(scene.replace(output_times=(1e-9, 0.123456789, scene.t_end * 0.5)))
    assert len(bare.t) == 2 and len(dense.t) == 41 and len(odd.t) == 5
    _same_trajectory(bare, dense)
    _same_trajectory(bare, odd)


def test_a_batch_of_scenes_with_different_output_times_is_each_scene_run_alone():
    scenes = [FIG11A.replace(t_end=3.0, output_times=(1.0,)), FIG11A.replace(t_end=3.0, output_times=(0.5, 2.5))]
    batch = solve(scenes)
    for scene, result in zip(scenes, batch):
        alone = solve(scene)
        assert np.array_equal(result.q1, alone.q1) and np.array_equal(result.t, alone.t)


def test_a_snapshot_inside_a_step_conserves_mass_and_keeps_depth_non_negative():
    r = solve(FIG11A.replace(t_end=6.0, output_times=tuple(np.linspace(0.1, 5.9, 30))))
    mass = r.q1.sum(axis=-1)
    assert np.all(r.h >= 0.0)
    assert np.max(np.abs(mass / mass[0] - 1.0)) < 1e-14
    assert np.all(np.isfinite(r.q2)) and np.all(np.isfinite(r.u))


def test_an_interpolated_snapshot_converges_to_the_state_a_run_ending_there_lands_on():
    """At t = 3 the layer still moves (over 90 % of q₁ has changed): the snapshot is not a copy of
    either bracketing state, and its distance to a run whose last step lands on t = 3 falls faster
    than the scheme's second order (measured: 3.3e-4, 1.8e-5, 2.2e-8 at N = 128, 256, 512)."""
    distances = []
    for cells in (128, 256, 512):
        scene = FIG11A.replace(cells=cells, t_end=6.0)
        through = solve(scene.replace(output_times=(3.0,)))
        landing = solve(scene.replace(t_end=3.0))
        assert through.t[1] == 3.0 and landing.t[-1] == 3.0
        assert np.abs(landing.q1[-1] - landing.q1[0]).sum() > 0.9 * landing.q1[0].sum()  # it moves
        distances.append(np.abs(through.q1[1] - landing.q1[-1]).sum() / landing.q1[-1].sum())
    assert 0.0 < distances[0] < 1e-3
    assert distances[1] < distances[0] / 4.0 and distances[2] < distances[1] / 4.0


def test_the_ledger_closes_at_every_interpolated_snapshot_of_a_shedding_run():
    """Cells shed at the end of a step, t₁: a snapshot inside the step holds them still, and the
    ledger up to its time does not, so mass on the body + mass shed by then = the initial mass."""
    scene = Scene.from_toml("scenes/fig12a.toml").replace(cells=128, t_end=4.0, output_times=())
    r = solve(scene.replace(output_times=tuple(np.linspace(0.05, 3.95, 40))))
    on_body = r.q1.sum(axis=-1) * (2.0 * np.pi / scene.cells)
    shed = np.array([r.shed["shed_mass"][r.shed["shed_t"] <= t].sum() for t in r.t])
    assert shed[-1] > 0.05 * r.summary["mass_initial"]  # it sheds (5.4 % by t = 4), through many snapshots
    assert len(np.unique(shed)) > 10
    assert np.max(np.abs(on_body + shed - r.summary["mass_initial"])) < 1e-13 * r.summary["mass_initial"]



def _at_rest(drive_over_friction):
    """``Controller.at_rest`` on a resting layer (m = 0, no mass flux) whose middle cell is driven
    at ``drive_over_friction`` × its friction bound, every other cell undriven."""
    control = runner([Scene(mu_e=0.4, omega=0.34, delta_deg=10.0, cells=32, t_end=1.0)])
    q1 = control.state.q1
    friction = 0.01 * q1
    R = np.zeros_like(q1)
    R[0, 8] = drive_over_friction * friction[0, 8]
    zero = np.zeros_like(q1)
    tend = Tendencies(L1=zero, R=R, friction=friction, speed=np.ones((1, 1)), u=zero, psi=-np.ones_like(q1))
    return bool(control.at_rest(tend)[0])


def test_a_resting_layer_is_at_rest_exactly_while_friction_holds_every_cell():
    """(2.8): a resting cell stays at rest while its drive |R| does not exceed the friction bound f
    (equality included); a drive of 1.01 f sets it moving, so the run is not at rest."""
    assert _at_rest(0.0) and _at_rest(0.5) and _at_rest(1.0)
    assert not _at_rest(1.01) and not _at_rest(-1.01)


@pytest.mark.parametrize("backend", ["numpy", "numba"])
def test_each_scene_of_a_batch_keeps_its_own_history_one_entry_per_step(backend):
    """The history (the moving fraction after every step, kept in blocks per interval of steps):
    in a batch whose scenes end at different times each scene has t = 0 and one entry per step it
    took, in increasing t, ending at its t_final — nothing after it stopped — and the same arrays
    as the scene run alone (a batch's columns are not mixed up)."""
    pytest.importorskip(backend)
    scenes = [FIG11A.replace(t_end=t_end, output_times=(0.7,), backend=backend) for t_end in (1.0, 3.0, 2.0)]
    for scene, result in zip(scenes, solve(scenes)):
        t, moving = result.history["history_t"], result.history["history_moving_fraction"]
        assert len(t) == len(moving) == result.summary["steps"] + 1
        assert t[0] == 0.0 and t[-1] == result.summary["t_final"] == scene.t_end and np.all(np.diff(t) > 0.0)
        alone = solve(scene).history
        assert np.array_equal(t, alone["history_t"]) and np.array_equal(moving, alone["history_moving_fraction"])
