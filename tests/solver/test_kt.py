"""The KT building blocks (regolith_ref/kt.py): the limiter's fast path and the stacked faces."""

import numpy as np
from hypothesis import given, strategies as st
from hypothesis.extra.numpy import arrays

from regolith_ref import kt

_values = arrays(np.float64, (3, 17), elements=st.floats(-1e6, 1e6, allow_nan=False, allow_subnormal=False))


@given(_values, _values)
def test_minmod_of_two_is_generalised_minmod_at_theta_one_bit_for_bit(a, b):
    """minmod(a, b) = minmod(a, (a + b)/2, b) (KT 2000, (2.10), θ = 1): the rounded mean lies between a and b."""
    assert np.array_equal(kt._minmod2(a, b), kt._minmod3(a, 0.5 * (a + b), b))


@given(_values, st.sampled_from([("minmod", 1.0), ("minmod", 1.5), ("mc", 2.0), ("none", 1.0)]))
def test_stacked_faces_are_each_variables_own(w, numerics):
    """Reconstructing (q₁, m) stacked gives each one's faces exactly as reconstructing it alone."""
    limiter, theta = numerics
    q1, m = np.abs(w), w[::-1].copy()
    both = kt.faces(np.stack((q1, m)), limiter, theta)
    for i, x in enumerate((q1, m)):
        half = 0.5 * kt.slopes(x, limiter, theta)
        assert np.array_equal(both[i], np.stack((x + half, kt.ahead(x - half))))
        assert np.array_equal(kt.faces(x, limiter, theta), both[i])


@given(arrays(np.float64, (2, 19), elements=st.floats(0.0, 1e6, allow_nan=False, allow_subnormal=False)),
       st.sampled_from([("minmod", 1.0), ("minmod", 1.5), ("minmod", 2.0), ("mc", 2.0)]))
def test_limited_faces_of_a_nonnegative_layer_are_nonnegative(q1, numerics):
    """KT 2000, §3: a slope limited to ≤ 2 × each one-sided difference keeps q₁ ± ½Δ ≥ 0, in
    floating point too (kt.tendencies clips q₁'s faces only for the unlimited reconstruction)."""
    assert np.all(kt.faces(q1, *numerics) >= 0.0)


def test_earth_pressure_reads_thestretching_of_the_moving_layer_only():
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
