"""Initiation by the yield criterion (3.6): a frictional dam at rest must break, and its front must
follow the exact one of Mangeney, Heinrich & Roche (2000) in the flat-bed limit of the model.

Flat-bed limit: μ_E = 10 (a near-circle, g constant to 1e-8 over the body), ω = 0, Coriolis and
curvature off. There (4.2)–(4.3) in x = √g ν and H = √g h are the shallow-water equations with
gravity εk g_n, g_n = |b₁|, and Coulomb friction g_n tan δ: a dam of depth H₀ breaks with front
x_f = 2c₀t + ½mt², c₀ = √(εk g_n H₀), m = −g_n tan δ, until it stops at t* = 2c₀/|m|.
Before the yield was decided face by face this dam never broke: its edge cell saw only b₂."""

import math

import numpy as np

from regolith_ref import Body, Scene, solve
from regolith_ref._generated import geometry, statics

MU_E, EPSILON, H0, HALF_WIDTH, DELTA = 10.0, 0.05, 1.0, 0.6, 0.002
G_N = -Body(MU_E).b1(math.pi / 2, 0.0)
K = statics.earth_pressure_active(math.radians(DELTA), math.radians(DELTA))
C0 = math.sqrt(EPSILON * K * G_N * H0)
M = -G_N * math.tan(math.radians(DELTA))
T_STOP = 2 * C0 / abs(M)
SQRT_G = math.sqrt(geometry.metric_g(math.pi / 2, MU_E))
EDGE = math.pi / 2 + HALF_WIDTH


def dam_break(cells, times):
    nu = (np.arange(cells) + 0.5) * 2 * math.pi / cells
    H = np.where(np.abs(nu - math.pi / 2) < HALF_WIDTH, H0, 0.0)
    scene = Scene.from_dict({"body": {"mu_e": MU_E}, "rotation": {"omega": 0.0},
                             "regolith": {"delta_deg": DELTA, "phi_deg": DELTA, "epsilon": EPSILON},
                             "physics": {"coriolis": False, "curvature": False},
                             "initial": {"kind": "uniform", "H": H0},  # replaced by the dam
                             "numerics": {"cells": cells, "t_end": 3 * T_STOP}, "output": {"times": list(times)}})
    return solve(scene, initial_state=(H / geometry.sqrt_g(nu, MU_E), np.zeros(cells)))


def front_travel(r, t):
    """How far (rad) beyond the dam's edge the last cell with H > 1e-4 H₀ reaches, at time t."""
    i = int(np.nonzero(r.t == t)[0][0])
    wet = np.nonzero((r.H[i] > 1e-4 * H0) & (r.nu > math.pi / 2))[0]
    return r.nu[wet.max()] + math.pi / r.nu.size - EDGE


def exact_travel(t):
    t = min(t, T_STOP)
    return (2 * C0 * t + 0.5 * M * t * t) / SQRT_G


def test_the_flat_bed_limit_is_a_flat_bed():
    """The exact solution's premises: b₂ negligible against friction, the run-out within the domain."""
    nu = np.linspace(0, 2 * math.pi, 97)
    assert np.max(np.abs(Body(MU_E).b2(nu, 0.0))) < 1e-3 * G_N * math.tan(math.radians(DELTA))
    assert 0.1 < exact_travel(T_STOP) < HALF_WIDTH


def test_a_frictional_dam_at_rest_breaks_and_stops():
    r = dam_break(1024, [0.5 * T_STOP])
    s = r.summary
    assert s["steps"] > 0 and front_travel(r, 0.5 * T_STOP) > 0.5 * exact_travel(0.5 * T_STOP)
    assert s["stopped"] and s["admissible"] and 0.7 * T_STOP < s["t_final"]
    assert abs(s["mass_final"] - s["mass_initial"]) <= 1e-14 * s["mass_initial"]


def test_the_dam_break_front_converges_to_mangeneys():
    """Front against 2c₀t + ½mt² at t*/2 and at t*. A dry front converges slowly under minmod:
    measured travel ratios 0.76, 0.79, 0.82 (t*/2) and 0.62, 0.71, 0.77 (t*) for N = 512, 1024,
    2048; the rest time approaches t* (0.81, 0.87, 0.92 t*)."""
    errors, rest = [], []
    for cells in (512, 1024, 2048):
        r = dam_break(cells, [0.5 * T_STOP, T_STOP])
        errors.append([1 - front_travel(r, t) / exact_travel(t) for t in (0.5 * T_STOP, T_STOP)])
        rest.append(r.summary["t_final"] / T_STOP)
    errors = np.array(errors)
    assert np.all(errors > 0.0) and np.all(errors[1:] < errors[:-1]), errors
    assert np.all(errors[-1] < 0.25), errors
    assert rest[0] < rest[1] < rest[2] < 1.0, rest
