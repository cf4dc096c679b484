"""Where the grains of table 1 start (§6.1): the body's surface lined by fixed grains, and a
uniform layer of flowing grains on it. Positions in metres, in the body's principal axes."""

from dataclasses import dataclass

import numpy as np

from regolith_ref._generated import geometry, particles

# The surface is resolved on this many ν for arc lengths (the lining's spacing is ~1e-3 of the
# surface: 4e5 points put a grain within ~1e-9 of the surface's length of where it belongs).
_FINE = 400_000
# Flowing grains start this fraction of a diameter apart, along a row and between rows: no contact at t = 0.
_GAP = 1e-3


@dataclass(frozen=True)
class System:
    """The grains at t = 0: ``wall`` (K, 2) centres of the lining, ``flow`` (M, 2) of the layer
    with diameters ``diameters`` (M,)."""

    wall: np.ndarray
    flow: np.ndarray
    diameters: np.ndarray
    wall_diameter: float


def _curve(mu_e, a, offset):
    """The body's surface moved ``offset`` metres along its normal, on the fine ν grid, closed."""
    nu = np.linspace(0.0, 2 * np.pi, _FINE + 1)
    x, y = particles.surface_point(nu, mu_e)
    n_x, n_y = particles.surface_normal(nu, mu_e)
    return np.column_stack([a * x + offset * n_x, a * y + offset * n_y])


def _equally_spaced(curve, spacing, stagger=0.0):
    """Points along a closed curve at equal arc length, at least ``spacing`` apart."""
    steps = np.hypot(*np.diff(curve, axis=0).T)
    s = np.concatenate([[0.0], np.cumsum(steps)])
    count = int(np.floor(s[-1] / spacing))
    at = (np.arange(count) + stagger) * (s[-1] / count)
    return np.column_stack([np.interp(at, s, curve[:, 0]), np.interp(at, s, curve[:, 1])])


def build(mu_e, a, depth, params):
    """The lining (centres one wall radius inside the surface, ``params.wall_spacing_m`` apart:
    their envelope is the surface itself while the radius is below the least radius of curvature
    a sinh²μ_E / cosh μ_E) and the layer: rows of grains on curves parallel to the surface, a
    diameter apart, filling ``depth`` (round(depth/d) rows), alternate rows staggered; diameters
    drawn uniformly within ±``size_spread``/2 of d (seeded), the pitch that of the largest."""
    d, R = params.grain_diameter_m, params.wall_diameter_m / 2
    wall = _equally_spaced(_curve(mu_e, a, -R), params.wall_spacing_m)
    rows = max(1, int(round(depth / d)))
    pitch = d * (1 + params.size_spread / 2) * (1 + _GAP)
    flow = np.concatenate([_equally_spaced(_curve(mu_e, a, (k + 0.5) * pitch), pitch, stagger=0.5 * (k % 2))
                           for k in range(rows)])
    spread = np.random.default_rng(params.seed).uniform(-0.5, 0.5, len(flow)) * params.size_spread
    return System(wall=wall, flow=flow, diameters=d * (1 + spread), wall_diameter=params.wall_diameter_m)


def least_curvature_radius(mu_e, a):
    """The surface's least radius of curvature, at the ends of the major axis: a₂²/a₁, (2.9c,d)."""
    x, y = particles.surface_point(0.0, mu_e), particles.surface_point(np.pi / 2, mu_e)
    return a * float(y[1]) ** 2 / float(x[0])


def surface_length(mu_e, a):
    """The surface's length ∫ a√g dν (2.12)."""
    nu = np.linspace(0.0, 2 * np.pi, _FINE + 1)
    return float(a * np.trapezoid(geometry.sqrt_g(nu, mu_e), nu))
