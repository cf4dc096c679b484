"""The heap test's angle of repose (regolith_ref.dem.heap, §6.1)."""

import math

import numpy as np
import pytest

from regolith_ref.dem.heap import repose_angle


@pytest.mark.parametrize("angle,half_width", [(10.0, 60.0), (20.0, 30.0), (30.0, 30.0)])
def test_the_angle_of_a_triangular_pile_of_grains_is_its_slope(angle, half_width):
    """Grains filling a triangle of known slope (rows 0.87 d apart, 1 m grains) measure that slope to
    ±1° where the pile has ~10 rows or more (a 6-row pile at 10° reads 7.2°: its staircase is coarse;
    the heaps of reports/dem.md have ~500 grains, like the 15° pile of 277 grains that reads 14.4°)."""
    slope = math.tan(math.radians(angle))
    height = half_width * slope
    xy = []
    for k, y in enumerate(np.arange(0.5, height, 0.87)):
        half = (height - y) / slope
        xy += [(x, y) for x in np.arange(-half, half + 1e-9, 1.0) + 0.5 * (k % 2)]
    xy = np.array(xy)
    assert repose_angle(xy, np.full(len(xy), 0.5)) == pytest.approx(angle, abs=1.0)


def test_a_flat_layer_has_no_angle():
    xy = np.array([(x, 0.5) for x in np.arange(-20, 20, 1.0)])
    assert repose_angle(xy, np.full(len(xy), 0.5)) < 1.0
