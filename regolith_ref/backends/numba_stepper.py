"""The compiled backend's stepper: ``stepper.Stepper`` with its operator and stages in Numba
(``numba_kt``), on the same ``State``.

Between two observations every step runs compiled (``numba_interval``: Δt, the step's rejection
and redo, shedding and its ledger, the history; a source callback called from there); the steps
the controller takes itself (the one reaching an observation, one handed back) go through the
base class, with the operator and the stage update compiled. The kernels of a scene are the generated ones
specialised to its physics switches (``kernels_numba.SPECIALISED``), row by row, so that a batch
mixing switches still runs each row's own: Coriolis off or ω = 0, curvature off, pressure off each
drop their terms' operations.
"""

import numba
import numpy as np

from regolith_ref._generated import kernels_numba
from regolith_ref.model.grid import grid_rows, switched_off
from regolith_ref.backends import numba_interval, numba_kt
from regolith_ref.numerics.kt import Tendencies
from regolith_ref.numerics.stepper import Interval, Stepper
from regolith_ref.numerics.timestepping import positivity_bound, ssp_stages, stage_time

EMPTY, EMPTY3 = np.empty((0, 0)), np.empty((0, 0, 0))
# Steps of history one compiled interval holds before it hands them over (and starts another).
HISTORY_STEPS = 4096
# Room in the shed ledger buffer for this many steps in which every running cell sheds.
LEDGER_STEPS = 4


class NumbaStepper(Stepper):
    """Advances a ``State`` like ``Stepper``, its operator and stages compiled."""

    def __init__(self, scenes, grid, source=None):
        super().__init__(scenes, grid, source)
        B, N = len(scenes), grid.cells

        self.pool, self.pool_index = numba_kt.grid_pool(grid, B)
        self.constants = np.ascontiguousarray(np.hstack([grid.epsilon, grid.omega_coriolis, grid.tan_delta,
                                                         grid.k_active, grid.k_passive]))
        limiter, theta, variables = self.numerics
        self.flags = (numba_kt.LIMITERS[limiter], float(theta), variables == "velocity", bool(grid.k_varies))
        self.groups = self._specialised_groups()
        self.variant_of = np.zeros(B, np.int64)
        for _, variant, group in self.groups:
            self.variant_of[group] = variant
        self.weights_array = np.array(self.weights, float)
        self.stage_times = np.array([stage_time(self.weights, i) for i in range(len(self.weights))])
        self.shedding = np.ascontiguousarray(grid.shedding[:, 0])
        self.entry_points = {}
        self.all_rows = np.arange(B, dtype=np.int64)
        self.operator_work = numba_kt.workspace(N)

    def _call(self, key, dispatcher, *args):
        """``dispatcher(*args)``, after the first call through the compiled entry point of these
        arguments' types: a stepper's calls keep their types, and resolving them again (the
        kernels passed as arguments most of all) costs more than a small grid's whole operator."""
        entry = self.entry_points.get(key)
        if entry is None:
            dispatcher(*args)
            self.entry_points[key] = dispatcher.overloads[tuple(numba.typeof(a) for a in args)].entry_point
            return
        entry(*args)

    def _specialised_groups(self):
        """The scenes grouped by the switches their grid turns off, with the kernels for each."""
        grid, B = self.grid, len(self.scenes)
        groups = {}
        for b in range(B):  # the NumPy backend's rule (grid.switched_off), row by row
            groups.setdefault(switched_off(grid_rows(grid, slice(b, b + 1))), []).append(b)
        return [(off, kernels_numba.COMBINATIONS.index(off), np.array(rows, np.int64)) for off, rows in sorted(groups.items())]

    def tendencies(self, state):
        return self.operator(state, slice(None), self.grid, state.q1, state.m, state.q3, state.t)

    def operator(self, state, rows, grid, q1, m, q3, t):
        source = EMPTY3
        if self.source is not None:
            parts = zip(*(self._source_terms(grid.nu, float(tb), rows) for tb in t))
            source = np.ascontiguousarray(np.stack([np.asarray(x, float).reshape(q1.shape) for x in parts]))
            self._source_terms_count = source.shape[0]
        mixture = q3 is not None
        out = np.empty((6 if mixture else 5,) + q1.shape)
        speed = np.empty(q1.shape[0])
        eta, q1_tol = self._per_scene(state)
        q1, m, q3 = np.ascontiguousarray(q1), np.ascontiguousarray(m), np.ascontiguousarray(q3) if mixture else EMPTY
        grid_arrays = (self.pool, self.pool_index, self.constants, q1_tol, eta)
        numerics = (float(grid.dnu), *self.flags)
        for off, variant, group in self.groups:
            self._call(("tendencies", off), numba_kt.tendencies, variant, group, q1, m, q3, source, grid_arrays, numerics,
                       out, speed, self.operator_work)
        return Tendencies(L1=out[0], R=out[1], friction=out[2], speed=speed[:, None], u=out[3], psi=out[4],
                          L3=out[5] if mixture else None)

    def _per_scene(self, state):
        """(η, q₁,tol) of the state's scenes as rows, made once per state (t = 0 fixes them)."""
        if getattr(self, "_per_scene_of", None) is not state:
            eta = np.zeros(len(state.t)) if state.eta is None else np.ascontiguousarray(state.eta[:, 0])
            self._per_scene_of, self._per_scene_rows = state, (eta, np.ascontiguousarray(state.q1_tol[:, 0]))
        return self._per_scene_rows

    def _stages(self, state, tend, tau):
        start = (state.q1, state.m, state.q3)
        t, dry = state.t, self._per_scene(state)[1]

        def operator(stage_state, i):
            tend_i = self.operator(state, slice(None), self.grid, *stage_state, t + tau * stage_time(self.weights, i))
            return tend_i, tend_i.speed[:, 0]

        def stage(a, start, current, tend, _):
            (q1_0, m_0, q3_0), (q1, m, q3) = start, current
            mixture = q3 is not None
            out_q1, out_m = np.empty_like(q1), np.empty_like(m)
            out_q3 = np.empty_like(q3) if mixture else EMPTY
            self._call("stage", numba_kt.stage, a, self.all_rows, q1_0, m_0, q3_0 if mixture else EMPTY, q1, m, q3 if mixture else EMPTY, tend.L1,
                           tend.R, tend.friction, tend.L3 if mixture else EMPTY, tau, dry, out_q1, out_m, out_q3)
            if self.source is not None:
                self._refuse_drained(state, slice(None), out_q1, tau)
            return out_q1, out_m, out_q3 if mixture else None

        return ssp_stages(self.weights, start, tend, tau, operator, stage)

    def between_observations(self, state, tend, active, plan, counters):
        """The steps up to the next observation, compiled (``numba_interval``): an ``Interval``.
        ``plan`` = (t_end, the next output time, max_steps, the collapse guard's length) and
        ``counters`` = (steps, rejected, over_budget) per scene, the latter updated in place. A
        ``source`` callback is called from the loop (``numba_interval.source_row``) into a buffer
        of as many terms as its last call here returned."""
        B, N = state.q1.shape
        mixture = state.q3 is not None
        for name in ("q1", "m", "q3", "t"):  # the compiled loop updates the state's own arrays
            x = getattr(state, name)
            if x is not None and not (x.flags.c_contiguous and x.flags.writeable and x.dtype == np.float64):
                setattr(state, name, np.array(x, float, order="C"))
        work = self._workspace(B, N, mixture)
        if tend.L1 is not work["tend"][0]:
            for i, x in enumerate((tend.L1, tend.R, tend.friction, tend.u, tend.psi) + ((tend.L3,) if mixture else ())):
                work["tend"][i] = x
            work["speed"][:] = tend.speed[:, 0]
        eta, q1_tol = self._per_scene(state)
        grid_arrays = (self.pool, self.pool_index, self.constants, q1_tol, eta)
        numerics = (float(self.grid.dnu), *self.flags)
        t_end, next_time, max_steps, collapse_steps = plan
        moving = state.moving_fraction()
        counts = np.zeros(2, np.int64)
        q3 = state.q3 if mixture else EMPTY
        source = EMPTY3 if self.source is None else np.zeros((self._source_terms_count, B, N))
        numba_interval.running().append(self)
        try:
            code, taken = numba_interval.between_observations(
                self.weights_array, self.variant_of, grid_arrays, numerics,
                (self.cfl, t_end, next_time, max_steps, collapse_steps, positivity_bound(self.grid.dnu), self.stage_times),
                (state.q1, state.m, q3, state.t, active), counters, work["tend"], work["speed"],
                (work["q1"], work["m"], work["q3"], work["stage_tend"]),
                (work["prev_q1"], work["prev_m"], work["prev_q3"], work["prev_t"]), self.shedding, self.grid.nu,
                (work["ledger_row"], work["ledger_values"], counts[0:1]),
                (work["history_t"], work["history_moving"], counts[1:2], moving), source, self.operator_work)
        finally:
            numba_interval.running().pop()
        out = work["tend"]
        tend = Tendencies(L1=out[0], R=out[1], friction=out[2], speed=work["speed"][:, None], u=out[3], psi=out[4],
                          L3=out[5] if mixture else None)
        before = None
        if code == numba_interval.ADVANCED:
            before = (work["prev_t"].copy(), work["prev_q1"].copy(), work["prev_m"].copy(),
                      work["prev_q3"].copy() if mixture else None)
        entries, steps = counts
        return Interval(tend=tend, taken=int(taken), before=before, handed_back=code == numba_interval.HANDED_BACK,
                        history_t=work["history_t"][:steps].copy(), history_moving=work["history_moving"][:steps].copy(),
                        shed_rows=work["ledger_row"][:entries].copy(), shed=work["ledger_values"][:entries].copy())

    def _workspace(self, B, N, mixture):
        """The compiled loop's buffers, made once per stepper."""
        if getattr(self, "_work", None) is None:
            species = 6 if mixture else 5
            shape_q3 = (B, N) if mixture else (0, 0)
            ledger = LEDGER_STEPS * B * N
            self._work = dict(tend=np.zeros((species, B, N)), speed=np.zeros(B), q1=np.zeros((B, N)),
                              m=np.zeros((B, N)), q3=np.zeros(shape_q3), stage_tend=np.zeros((species, N)),
                              prev_q1=np.zeros((B, N)), prev_m=np.zeros((B, N)),
                              prev_q3=np.zeros(shape_q3), prev_t=np.zeros(B), ledger_row=np.zeros(ledger, np.int64),
                              ledger_values=np.zeros((ledger, 5)), history_t=np.zeros((HISTORY_STEPS, B)),
                              history_moving=np.zeros((HISTORY_STEPS, B)))
        return self._work
