"""The granular stepper: one step of a batch's ``State`` — the KT operator (``kt``) in blocks of
rows, the SSP stages (``timestepping``) with the friction clamp and the dry tolerance in each
(the scheme's ``euler_momentum``, ``stage_mass``, ``stage_momentum``: derivation/scheme.py), step rejection, Δt from the local speeds, and shedding (``shedding``).

Each stage's Euler sub-step is followed by the friction clamp; a cell stopped in a stage is at
rest after it (the combination does not average it with its moving past). A step whose later
stages' speeds break τa ≤ Δν/2 is redone with a smaller τ. Rows never mix, so a large batch goes
through in blocks of rows, each block all its stages at once (the operator's temporaries stay in
cache), and a batched scene equals the same scene run alone, bit for bit.
"""

from typing import NamedTuple

import numpy as np

from regolith_ref._generated import scheme
from regolith_ref.model.grid import grid_rows
from regolith_ref.numerics.kt import Tendencies, tendencies
from regolith_ref.numerics.shedding import shed
from regolith_ref.numerics.timestepping import SSP, ssp_stages, ssp_step, stage_time

# Cells per operator call in a large batch (benchmarks/bench_solver.py: a (2, B, N) face array of
# this size still fits the cache of the machine in reports/performance.md).
BLOCK_CELLS = 8192


class Interval(NamedTuple):
    """What a backend that runs the steps between observations itself hands the controller
    (``between_observations``): the tendencies at the state, how many whole steps it took (their
    history (t, moving fraction) rows, and the cells they shed: scene and (t, ν, mass, ū₂, small)
    per cell, in the ledger's order), and where it stopped: after one more step's update, before its
    shedding (``before`` = that step's (t, q₁, m, q₃) start), between steps (``before`` None), or
    ``handed_back``, the next step left to the controller."""

    tend: object
    taken: int
    before: tuple | None
    handed_back: bool
    history_t: np.ndarray
    history_moving: np.ndarray
    shed_rows: np.ndarray
    shed: np.ndarray


class Stepper:
    """Advances a ``State`` of scenes sharing their grid and numerics (``Scene.batch_key``)."""

    def __init__(self, scenes, grid, source=None):
        self.scenes = scenes
        self.grid = grid
        self.source = source
        self.numerics = (scenes[0].limiter, scenes[0].theta, scenes[0].variables)
        self.weights = SSP[scenes[0].integrator]
        self.cfl = np.array([s.cfl for s in scenes])
        B, rows = len(scenes), max(1, BLOCK_CELLS // grid.cells)
        self.blocks = [(slice(i, i + rows), grid_rows(grid, slice(i, i + rows))) for i in range(0, B, rows)] \
            if B > rows else [(slice(None), grid)]

    def tendencies(self, state):
        """The KT tendencies of every scene at ``state``."""
        q1, m, q3, t = state.q1, state.m, state.q3, state.t
        if len(self.blocks) == 1:
            return self.operator(state, slice(None), self.grid, q1, m, q3, t)
        parts = [self.operator(state, rows, grid, q1[rows], m[rows], None if q3 is None else q3[rows], t[rows])
                 for rows, grid in self.blocks]
        return Tendencies(*(None if values[0] is None else np.concatenate(values) for values in zip(*parts)))

    def operator(self, state, rows, grid, q1, m, q3, t):
        """The KT tendencies of the scenes ``rows`` (with their ``grid``) at (q₁, m, q₃) and times t."""
        source = None
        if self.source is not None:
            parts = zip(*(self._source_terms(grid.nu, float(tb), rows) for tb in t))
            source = tuple(np.asarray(x, float).reshape(q1.shape) for x in parts)
        return tendencies(q1, m, grid, self.numerics, state.q1_tol[rows], source, q3,
                          None if state.eta is None else state.eta[rows])

    def between_observations(self, state, tend, active, plan, counters):
        """The NumPy backend takes every step in the controller's loop (None); a compiled backend
        runs them up to the next observation (``Interval``)."""
        return None

    def _source_terms(self, nu, t, rows):
        """``source(nu, t)``: (s₁, s₂), or (s₁, s₂, s₃) when the scenes of ``rows`` are mixtures."""
        terms = self.source(nu, t)
        mixtures = all(s.mixture is not None for s in self.scenes[rows])
        allowed = (2, 3) if mixtures else (2,)
        if not isinstance(terms, (tuple, list)) or len(terms) not in allowed:
            got = f"{len(terms)} items" if isinstance(terms, (tuple, list)) else f"a {type(terms).__name__}"
            shape = "(s1, s2) or (s1, s2, s3)" if mixtures else "(s1, s2)"
            extra = " (s3, the small grains' source, needs every scene to be a [mixture] scene)" \
                if not mixtures and isinstance(terms, (tuple, list)) and len(terms) == 3 else ""
            raise ValueError(f"source(nu, t) must return a tuple {shape} (got {got}){extra}")
        return terms

    def step_size(self, state, tend, target, active):
        """Δt = cfl·Δν/a from the local speeds, cut to land on each scene's ``target`` time (its t_end)."""
        speed = tend.speed[:, 0]
        self._refuse_lost(state, active & ~scheme.finite(speed), speed)
        return scheme.step_size(self.cfl, self.grid.dnu, speed, target - state.t)

    def step(self, state, tend, tau, active):
        """One SSP step of the ``active`` scenes from ``state`` (with its tendencies ``tend``), redone
        with a smaller τ where a stage breaks the positivity bound. Returns (q₁, m, q₃, τ, the
        rejections per scene); the caller accepts the step."""
        rejected = np.zeros(len(tau), int)

        def reject(broken, stage_speed, tau):
            nonlocal rejected
            rejected = rejected + broken
            self._refuse_lost(state, broken & scheme.step_lost(stage_speed, tau, state.t), stage_speed)

        (q1, m, q3), tau = ssp_step(lambda tau: self._stages(state, tend, tau), tau, self.cfl, self.grid.dnu,
                                    within=active, on_reject=reject)
        return q1, m, q3, tau, rejected

    def _stages(self, state, tend, tau):
        """Every stage of one step: ((q₁, m, q₃), the largest local speed of the later stages)."""
        if len(self.blocks) == 1:
            return self._block_stages(state, slice(None), self.grid, tend, tau)
        q1, m = np.empty_like(state.q1), np.empty_like(state.m)
        q3 = None if state.q3 is None else np.empty_like(state.q3)
        stage_speed = np.empty_like(tau)
        for rows, grid in self.blocks:
            part = Tendencies(*(None if value is None else value[rows] for value in tend))
            (q1[rows], m[rows], q3_rows), stage_speed[rows] = self._block_stages(state, rows, grid, part, tau[rows])
            if q3 is not None:
                q3[rows] = q3_rows
        return (q1, m, q3), stage_speed

    def _block_stages(self, state, rows, grid, tend, tau):
        start = (state.q1[rows], state.m[rows], None if state.q3 is None else state.q3[rows])
        t, tau_col, dry = state.t[rows], tau[:, None], state.q1_tol[rows]

        def operator(stage_state, i):
            tend_i = self.operator(state, rows, grid, *stage_state, t + tau * stage_time(self.weights, i))
            return tend_i, tend_i.speed[:, 0]

        def stage(a, start, current, tend, _):
            (q1_0, m_0, q3_0), (q1, m, q3) = start, current
            q1 = scheme.stage_mass(a, q1_0, scheme.euler_mass(q1, tend.L1, tau_col))
            if self.source is not None:
                self._refuse_drained(state, rows, q1, tau)
            # Dry cells (q₁ < q₁,tol) carry no momentum: numerical fluxes cannot hand a near-empty
            # cell a velocity, and a film thinner than the tolerance does not creep.
            m = scheme.stage_momentum(a, m_0, scheme.euler_momentum(m, tend.R, tend.friction, tau_col), q1, dry)
            if q3 is not None:
                q3 = scheme.stage_small(a, q3_0, q3, tend.L3, tau_col)
            return q1, m, q3

        return ssp_stages(self.weights, start, tend, tau, operator, stage)

    def shed(self, state, active, ledgers):
        """Shed the cells of the active scenes that lost contact (ψ ≥ 0, ``shedding``); return the
        tendencies of the state after it (those whose ψ decided it, if nothing was shed)."""
        tend = self.tendencies(state)
        if not (tend.psi >= 0.0).any():  # the usual answer, at two operations
            return tend
        lost = self.grid.shedding & active[:, None] & scheme.lifts_off(tend.psi, state.q1)
        if not lost.any():
            return tend
        shed(state.q1, state.m, lost, tend.u, ledgers, state.t, self.grid.nu, self.grid.dnu, state.q3)
        return self.tendencies(state)

    def _refuse_lost(self, state, lost, speed):
        """A blow-up, not a stiff moment (a non-finite speed, or Δt at round-off): say so rather than
        retry forever or let a NaN into the result."""
        if lost.any():
            b = int(np.nonzero(lost)[0][0])
            raise FloatingPointError(f"scene {b}: the step size collapsed at t = {state.t[b]:.6g} (local speed "
                                     f"{speed[b]:.3g}); the state is leaving the model's range")

    def _refuse_drained(self, state, rows, q1, tau):
        """h ≥ 0 always: the scheme keeps q₁ ≥ 0 under its CFL bound, but a ``source`` can drain
        more than a cell holds. Refuse that step rather than clamp mass away unaccounted."""
        drained = scheme.drained(q1)
        if drained.any():
            r, j = (int(i[0]) for i in np.nonzero(drained))
            b = np.arange(len(self.scenes))[rows][r]
            raise ValueError(f"source: in scene {b} at t = {state.t[b]:.6g} (step {tau[r]:.3g}) the source drains "
                             f"more mass than the cell at nu = {self.grid.nu[j]:.6g} holds (q1 would be "
                             f"{q1[r, j]:.3g} < 0); a drain s1 must vanish where h does, e.g. s1 = -rate * q1")
