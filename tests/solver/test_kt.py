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
