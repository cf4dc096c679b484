"""The KT operator (regolith_ref/kt.py): its choice of the earth-pressure factor."""

import numpy as np


def test_earth_pressure_reads_the_stretching_of_the_moving_layer_only():
    """(2.38): k from ∂ū₂/∂ν of the flow. A front cell beside a dry or resting one (ū₂ = 0) is not
    compressed by it, and a resting cell, whatever its neighbours do, has ∂ū₂/∂ν = 0 (k_act)."""
    from regolith_ref.kt import stretching

    u = np.array([[0.0, 1.0, 2.0, 3.0, 0.0, 0.0]])  # a spreading front: cells 1–3 move, 4–5 rest
    moving = u != 0.0
    cell, face = stretching(u, moving)
    assert np.all(cell[0, 1:4] > 0.0) and np.all(cell[0, [0, 4, 5]] == 0.0)
    assert face[0, 3] > 0.0  # the front face takes the moving side's own stretching, not 0 − 3
    assert face[0, 0] > 0.0  # likewise behind the layer
    assert face[0, 4] == 0.0  # between two resting cells


def test_a_layer_at_rest_has_the_active_earth_pressure():
    """φ = 30° > δ = 2°: the static deposit with k = k_act (equipotential(scene, k)) is exactly at rest,
    and its twin with k = k_pass is not — so the solver gives a resting layer k_act (2.38)."""
    import math

    from regolith_ref import Scene, solve
    from regolith_ref._generated import statics
    from regolith_ref.equipotential import equipotential

    scene = Scene(mu_e=0.4, omega=0.34, delta_deg=2.0, phi_deg=30.0, cells=128, t_end=5.0)
    k_act, k_pass = (f(math.radians(30.0), math.radians(2.0))
                     for f in (statics.earth_pressure_active, statics.earth_pressure_passive))
    held = solve(scene, initial_state=(equipotential(scene, k=k_act).h, np.zeros(128))).summary
    assert held["stopped"] and held["t_final"] == 0.0 and held["admissible"]
    moved = solve(scene, initial_state=(equipotential(scene, k=k_pass).h, np.zeros(128))).summary
    assert moved["steps"] > 0 and moved["t_final"] > 0.0
