"""The controller of a run: output times, rest, the work budget, progress and the results.

Each scene of a batch has its own Δt, output times and stopping. Steps are never cut to land on
an output time (only on t_end): a snapshot between two steps is the linear interpolation in time
of the states that bracket it, so the trajectory, its step count and its time to rest do not
depend on which output times were asked for. Linear interpolation keeps h ≥ 0 and the mass exact
and is second order, like the scheme. A scene stops early when every cell rests (m = 0) and every
cell's driving force is within its friction bound: the state is then a fixed point of the scheme,
so nothing changes afterwards and the remaining snapshots are that state. A run is refused before it starts when its first CFL step against t_end is beyond
``numerics.max_steps``, and halted cleanly if it reaches the budget anyway or its step collapses.
"""

import warnings

import numpy as np

from regolith_ref._generated import scheme
from regolith_ref.model.grid import grid_rows
from regolith_ref.numerics.shedding import Ledger
from regolith_ref.run import budget, summary

# Consecutive steps too small for numerics.max_steps before the step-collapse guard stops a run:
# short stiff moments (a redone step, the last step cut to t_end) last a few steps.
COLLAPSE_STEPS = 200
# How the warning of a halted scene begins (``Controller.halted_because``), for callers that record
# the halt otherwise (a sweep's stop_reason column) to filter it by.
HALTED = r"scene \d+: stopped after"


class Controller:
    """Runs a ``Stepper`` on a ``State`` from t = 0 to each scene's t_end or rest."""

    def __init__(self, scenes, stepper, state, progress=None):
        self.scenes, self.stepper, self.state, self.progress = scenes, stepper, state, progress
        self.grid = stepper.grid
        B = len(scenes)
        self.times = [s.times for s in scenes]
        self.t_end = np.array([s.t_end for s in scenes], float)
        self.next_out = np.zeros(B, int)
        self.snapshots = [[] for _ in scenes]
        self.ledgers = [Ledger() if s.mixture is None else Ledger(small=[]) for s in scenes]
        self.active = np.ones(B, bool)
        self.stopped = np.zeros(B, bool)
        self.t_final = np.zeros(B)
        self.steps = np.zeros(B, int)
        self.max_steps = np.array([s.max_steps for s in scenes])
        self.halted = np.zeros(B, bool)  # stopped by numerics.max_steps before t_end
        self.collapsed = np.zeros(B, bool)  # halted by the step-collapse guard (a failure: the CLI exits 1)
        self.over_budget = np.zeros(B, int)  # consecutive steps whose size projects past max_steps
        self.rejected = np.zeros(B, int)
        # Blocks (t, moving mass fraction, active) of the steps taken, t and the fraction a row per
        # step (k × B), active per scene (B): ``settling`` reads each scene's column
        self.history = []

    def run(self):
        """Every scene to its end: the list of ``Result``s."""
        state = self.state
        tend = self.stepper.shed(state, self.active, self.ledgers)
        self._record(tend)
        self._stop(self.active & self.at_rest(tend))
        self._refuse_beyond_budget(tend)
        self._remember()
        while self.active.any():
            self._stop(self.active & self.at_rest(tend))
            if not self.active.any():
                break
            tend, before = self._between_observations(tend)
            if before is None:  # stopped between two steps: at rest, or its buffers full
                continue
            after = self._before_shedding()
            tend = self.stepper.shed(state, self.active, self.ledgers)
            self._record(tend, before, after)
            self._halt(self.active & ((self.steps >= self.max_steps) | self._collapsed(state.t - before[0])))
            self._remember()
            if self.progress is not None:
                self.progress(float(np.min(np.where(self.active, state.t / self.t_end, 1.0))))
        return [self._result(b) for b in range(len(self.scenes))]

    def _between_observations(self, tend):
        """The steps until something is observed: a backend that runs them itself (the compiled
        one, ``Stepper.between_observations``) takes every step after which nothing is (no output
        time, t_end, work budget or rest reached), and here they are entered as this loop enters
        them (history, ledger, progress); then the step it stopped in, or this one step, taken
        here. Returns (the tendencies, the start (t, q₁, m, q₃) of the step just taken) or
        (the tendencies, None) when it stopped between steps."""
        state = self.state
        interval = self.stepper.between_observations(state, tend, self.active, self._plan(), (self.steps, self.rejected,
                                                                                            self.over_budget))
        if interval is not None:
            tend = interval.tend
            if interval.taken:
                self._enter(interval, tend)
            if not interval.handed_back:
                return tend, interval.before
        before = (state.t.copy(), state.q1, state.m, state.q3)  # the stepper returns new arrays
        self._advance(tend)
        return tend, before

    def _plan(self):
        """(t_end, the next output time, max_steps, the collapse guard's length) per scene."""
        next_time = np.array([times[k] if k < len(times) else np.inf for times, k in zip(self.times, self.next_out)])
        return self.t_end, next_time, self.max_steps, COLLAPSE_STEPS

    def _enter(self, interval, tend):
        """The whole steps a backend took between observations, as this loop records them."""
        active = self.active.copy()
        self.history.append((interval.history_t, interval.history_moving, active))
        for b, (t, nu, mass, u, small) in zip(interval.shed_rows, interval.shed):
            ledger = self.ledgers[b]
            ledger.t.append(float(t))
            ledger.nu.append(float(nu))
            ledger.mass.append(float(mass))
            ledger.u.append(float(u))
            if ledger.small is not None:
                ledger.small.append(float(small))
        self._ended_at_rest(tend)
        if self.progress is not None:
            self.progress(float(np.min(np.where(self.active, self.state.t / self.t_end, 1.0))))

    def at_rest(self, tend):
        """Every cell at rest and held by friction: a fixed point of the scheme."""
        state = self.state
        still = np.all(state.m == 0.0, axis=-1)
        if not still.any():  # the usual answer while anything moves, at one operation
            return still
        return still & np.all(scheme.held(tend.L1, tend.R, tend.friction, state.q1, state.q1_tol), axis=-1)

    def _advance(self, tend):
        """One step of the active scenes, landing exactly on t_end when it reaches it."""
        state, active = self.state, self.active
        target = self.t_end
        tau = self.stepper.step_size(state, tend, target, active)
        q1, m, q3, tau, rejected = self.stepper.step(state, tend, tau, active)
        self.rejected += rejected
        if active.all():
            state.q1, state.m, state.q3 = q1, m, q3
        else:
            live = active[:, None]
            state.q1 = np.where(live, q1, state.q1)
            state.m = np.where(live, m, state.m)
            if q3 is not None:
                state.q3 = np.where(live, q3, state.q3)
        state.t = np.where(active, scheme.advanced_time(state.t, tau, target), state.t)
        self.steps += active

    def _remember(self):
        """Keep (t, moving mass fraction): when a run settles is a threshold on it (``settling``)."""
        self.history.append((self.state.t[None].copy(), self.state.moving_fraction()[None], self.active.copy()))

    @property
    def moving_now(self):
        """Each scene's moving mass fraction after the last step (``State.moving_fraction``)."""
        return self.history[-1][1][-1]

    def _snapshot(self, b, time):
        self.snapshots[b].append((time, *self.state.row(b)))

    def _before_shedding(self):
        """Copies of (q₁, m, q₃) as the step left them, before shedding empties cells in place, when
        an output time falls inside the step just taken (else None): nothing is shed before t₁."""
        t = self.state.t
        inside = [b for b in np.nonzero(self.active)[0]
                  if self.next_out[b] < len(self.times[b]) and self.times[b][self.next_out[b]] < t[b]]
        if not inside:
            return None
        state = self.state
        return state.q1.copy(), state.m.copy(), None if state.q3 is None else state.q3.copy()

    def _interpolated(self, b, time, before, after):
        """Scene b at an output time inside its last step, t₀ < t < t₁: (1 − w)·state(t₀) +
        w·state(t₁⁻), w = (t − t₀)/(t₁ − t₀), with state(t₁⁻) the step's result before the cells that
        lost contact at t₁ were shed (the ledger holds them at t₁ > t). Both terms are ≥ 0 where q₁
        is, so the snapshot's h is too, and its mass plus the ledger up to t is the initial mass."""
        t0, t1 = before[0][b], self.state.t[b]
        if time == t1:
            return self._snapshot(b, time)
        w = (time - t0) / (t1 - t0)
        self.snapshots[b].append((time, *(None if x is None else (1.0 - w) * x[b] + w * y[b]
                                          for x, y in zip(before[1:], after))))

    def _record(self, tend, before=None, after=None):
        """Store the snapshots whose time has been reached (inside the last step, from ``before``,
        the (t, q₁, m, q₃) it started from, and ``after``, its result before shedding); finish scenes
        that reached t_end (``tend``: the tendencies at the current state)."""
        t = self.state.t
        for b in np.nonzero(self.active)[0]:
            times = self.times[b]
            while self.next_out[b] < len(times) and t[b] >= times[self.next_out[b]]:
                if before is None:
                    self._snapshot(b, times[self.next_out[b]])
                else:
                    self._interpolated(b, times[self.next_out[b]], before, after)
                self.next_out[b] += 1
            if self.next_out[b] == len(times):
                self.active[b] = False
                self.t_final[b] = t[b]
        self._ended_at_rest(tend)

    def _ended_at_rest(self, tend):
        """Scenes that reached t_end (or were halted) at the current time: say whether they are at
        rest there too."""
        ended = ~self.active & ~self.stopped & (self.t_final == self.state.t)
        if ended.any():
            self.stopped |= ended & self.at_rest(tend)

    def _stop(self, mask):
        """Scenes at rest: the remaining snapshots are the (fixed-point) current state."""
        for b in np.nonzero(mask)[0]:
            self.active[b] = False
            self.stopped[b] = True
            self.t_final[b] = self.state.t[b]
            for time in self.times[b][self.next_out[b]:]:
                self._snapshot(b, time)
            self.next_out[b] = len(self.times[b])

    def _refuse_beyond_budget(self, tend):
        """The work a run will take, estimated before its first step from the CFL step of the
        state it starts from (``budget``: also a given ``initial_state``): past
        ``numerics.max_steps`` or ``numerics.max_cell_steps`` it is refused rather than left to
        run for hours (μ_E = 1e-3: Δt ≈ 6e-8)."""
        tau = budget.taus(self.stepper, tend)
        for b in np.nonzero(self.active & np.isfinite(tend.speed[:, 0]))[0]:
            budget.refuse_beyond(self.scenes[b], budget.work(self.scenes[b], tau[b], self.state.t[b]), f"scene {b}")

    def _collapsed(self, tau):
        """The step-collapse guard: a step size that, held to t_end, would take the run past
        ``numerics.max_steps``, for COLLAPSE_STEPS steps in a row. A stiff moment passes in a few
        steps; a collapse (a near-empty cell's spurious speed) does not, and is stopped when it
        starts instead of after max_steps tiny steps."""
        over = self.active & scheme.runs_over(self.steps, self.t_end - self.state.t, tau, self.max_steps)
        self.over_budget = np.where(over, self.over_budget + 1, 0)
        return self.over_budget >= COLLAPSE_STEPS

    def _halt(self, mask):
        """Scenes that reached ``numerics.max_steps`` before t_end stop cleanly: the current state
        becomes their last snapshot (at the time reached), with stop_reason = "max_steps"."""
        t = self.state.t
        for b in np.nonzero(mask)[0]:
            self.active[b] = False
            self.halted[b] = True
            self.collapsed[b] = self.steps[b] < self.max_steps[b]
            self.t_final[b] = t[b]
            if not self.snapshots[b] or self.snapshots[b][-1][0] < t[b]:
                self._snapshot(b, float(t[b]))
            warnings.warn(self.halted_because(b), RuntimeWarning, stacklevel=4)

    def halted_because(self, b):
        """One line: why and where scene b was halted (``numerics.max_steps`` or the collapse guard)."""
        why = f"after numerics.max_steps = {self.max_steps[b]} steps" if not self.collapsed[b] else \
            (f"after {self.steps[b]} steps: its step size collapsed (the last {COLLAPSE_STEPS} would each take it "
             f"past numerics.max_steps = {self.max_steps[b]} before t_end)")
        return (f"scene {b}: stopped {why} at t = {self.t_final[b]:.6g} < t_end = {self.scenes[b].t_end:g} "
                "(stop_reason = \"max_steps\")")

    def _result(self, b):
        state = self.state
        return summary.result(
            self.scenes[b], grid_rows(self.grid, slice(b, b + 1)), self.snapshots[b], self.ledgers[b], self._history(b),
            run=summary.RunRecord(t_final=float(self.t_final[b]), stopped=bool(self.stopped[b]),
                                  halted=bool(self.halted[b]), steps=int(self.steps[b]),
                                  rejected=int(self.rejected[b])),
            final=(state.q1[b], state.m[b]), q1_tol=float(state.q1_tol[b, 0]),
            mass_initial=float(state.mass_initial[b]),
            mixture_initial=(float(state.small_initial[b]), float(state.big_initial[b]))
            if self.scenes[b].mixture is not None else None)

    def _history(self, b):
        """Scene b's (t, moving mass fraction) after every step it took (and at t = 0)."""
        blocks = [(t[:, b], moving[:, b]) for t, moving, active in self.history if active[b]]
        t, moving = (np.concatenate(x) for x in zip(*blocks)) if blocks else (np.empty(0), np.empty(0))
        if not t.size or t[-1] != self.t_final[b]:
            t, moving = np.append(t, self.t_final[b]), np.append(moving, self.moving_now[b])
        return t, moving
