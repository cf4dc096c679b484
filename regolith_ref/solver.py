"""Advance scenes to t_end or to rest: ``solve(scene)`` or ``solve([scene, ...])``.

A batch is one array with a leading scene axis; each scene has its own Δt, output times and
stopping, and its rows never mix with the others', so a batched result equals the same scene
run alone. One step (for every active scene):

1. Δt = cfl·Δν/a from the local speeds, cut to land exactly on the next output time;
2. SSP Runge–Kutta stages (``timestepping``) of the KT operator (``kt``), each stage's Euler
   sub-step followed by the friction clamp (``friction``); a cell stopped in a stage is at rest
   after it. A step whose later stages' speeds break τa ≤ Δν/2 is rejected and redone;
3. cells thinner than the dry tolerance lose their momentum; cells with ψ ≥ 0 shed (``shedding``).

A binary mixture (§5) also carries the small-grain mass q₃ (``mixture``), advanced by the same
stages; batches without one carry nothing extra.

A scene stops early when every cell rests (m = 0) and every cell's driving force is within its
friction bound: the state is then a fixed point of the scheme, so nothing changes afterwards.
"""

import math
import warnings

import numpy as np

from regolith_ref import grid as grid_module, mixture, settling
from regolith_ref._generated import balance
from regolith_ref.admissibility import admissibility
from regolith_ref.friction import clamp
from regolith_ref.grid import build_grid, grid_rows
from regolith_ref.initial import initial_state as make_initial_state
from regolith_ref.kt import Tendencies, tendencies
from regolith_ref.result import Result
from regolith_ref.scene import Scene, SceneError
from regolith_ref.shedding import Ledger, shed
from regolith_ref.timestepping import POSITIVITY_CFL, SSP

# Cells per operator call in a large batch (benchmarks/bench_solver.py: a (2, B, N) face array of
# this size still fits the cache of the machine in reports/performance.md).
BLOCK_CELLS = 8192
# Consecutive steps too small for numerics.max_steps before the step-collapse guard stops a run:
# short stiff moments (a redone step, an output time) last a few steps.
COLLAPSE_STEPS = 200


def solve(scene, source=None, initial_state=None, progress=None):
    """Run one scene (→ Result) or a list of scenes sharing ``cells`` (→ list of Results).

    ``source(nu, t) -> (s1, s2)`` adds arrays to the right-hand sides of the q₁ and q₂
    equations (``(s1, s2, s3)`` also to q₃'s of a mixture); ``initial_state = (h, u)``, or
    ``(h, u, phi)`` for a mixture, (or a list of them for a batch) replaces ``[initial]``;
    ``progress(fraction)`` is called as the run advances.
    """
    single = isinstance(scene, Scene)
    scenes = [scene] if single else _batch(scene)
    if not scenes:
        return []
    if len({s.batch_key for s in scenes}) != 1:
        raise ValueError("a batch must share numerics.cells, limiter, theta, integrator and variables")
    states = [_state(scene, initial_state, "initial_state")] if single else _batch_states(scenes, initial_state)
    if source is not None and not callable(source):
        raise TypeError(f"source must be a function (nu, t) -> (s1, s2) (got {type(source).__name__})")
    results = _Run(scenes, source, states, progress).run()
    return results[0] if single else results


def _batch(scenes):
    """The scenes of ``solve``'s first argument, when it is not one Scene: a list or tuple of Scenes."""
    if not isinstance(scenes, (list, tuple)) or not all(isinstance(s, Scene) for s in scenes):
        got = type(scenes).__name__ if not isinstance(scenes, (list, tuple)) else \
            f"a {type(scenes).__name__} holding a {next(type(s).__name__ for s in scenes if not isinstance(s, Scene))}"
        raise TypeError(f"solve takes a Scene or a list of Scenes (got {got}); read a scene file with "
                        "Scene.from_toml(path), a mapping of its tables with Scene.from_dict(mapping)")
    return list(scenes)


def _state(scene, state, name):
    """One scene's initial state: None, (h, u), or (h, u, phi) for a mixture scene."""
    if state is None:
        return None
    parts = 3 if scene.mixture is not None else 2
    shape = "(h, u) or (h, u, phi)" if parts == 3 else "(h, u)"
    if not isinstance(state, (tuple, list)) or len(state) not in (2, parts):
        got = f"a {type(state).__name__} of {len(state)} items" if isinstance(state, (tuple, list)) else \
            f"a {type(state).__name__}"
        extra = "" if parts == 3 or not isinstance(state, (tuple, list)) or len(state) != 3 else \
            " (a third item, phi, needs a [mixture] scene)"
        raise ValueError(f"{name} must be None or a tuple {shape} (got {got}){extra}")
    return tuple(state)


def _batch_states(scenes, states):
    """One initial state (or None) per scene of a batch."""
    if states is None:
        return [None] * len(scenes)
    if not isinstance(states, list) or len(states) != len(scenes):
        got = f"a list of {len(states)}" if isinstance(states, list) else f"a {type(states).__name__}"
        raise ValueError(f"initial_state of a batch of {len(scenes)} scenes must be a list of {len(scenes)} "
                         f"states, one (h, u) or None per scene (got {got})")
    return [_state(s, state, f"initial_state[{b}]") for b, (s, state) in enumerate(zip(scenes, states))]


class _Run:
    def __init__(self, scenes, source, states, progress=None):
        self.scenes = scenes
        self.progress = progress
        self.grid = build_grid(scenes)
        self.source = source
        limiter, theta, integrator = scenes[0].limiter, scenes[0].theta, scenes[0].integrator
        self.numerics = (limiter, theta, scenes[0].variables)
        self.weights = SSP[integrator]
        q1, m = zip(*(make_initial_state(s, self.grid, b, mixture.bulk_state(state))
                      for b, (s, state) in enumerate(zip(scenes, states))))
        self.q1, self.m = np.stack(q1), np.stack(m)
        self.mass_initial = self.q1.sum(axis=-1) * self.grid.dnu
        self.q3, self.eta = mixture.initial_small_mass(scenes, self.q1, states)
        if self.q3 is not None:
            self.small_initial = self.q3.sum(axis=-1) * self.grid.dnu
            self.big_initial = (self.q1 - self.q3).sum(axis=-1) * self.grid.dnu
        if not np.all(self.mass_initial > 0.0):
            raise ValueError("initial_state: the layer holds no mass (h = 0 in every cell)")
        self.q1_tol = grid_module.DRY_FRACTION * np.maximum(self.q1.mean(axis=-1, keepdims=True), 1e-300)
        B = len(scenes)
        self.t = np.zeros(B)
        self.cfl = np.array([s.cfl for s in scenes])
        self.times = [s.times for s in scenes]
        self.next_out = np.zeros(B, int)
        self.snapshots = [[] for _ in scenes]
        self.ledgers = [Ledger() if s.mixture is None else Ledger(small=[]) for s in scenes]
        self.active = np.ones(B, bool)
        self.stopped = np.zeros(B, bool)
        self.t_final = np.zeros(B)
        self.steps = np.zeros(B, int)
        self.max_steps = np.array([s.max_steps for s in scenes])
        self.halted = np.zeros(B, bool)  # stopped by numerics.max_steps before t_end
        self.over_budget = np.zeros(B, int)  # consecutive steps whose size projects past max_steps
        self.rejected = np.zeros(B, int)
        self.history = []  # (t, moving mass fraction) of every scene after every step: ``settling``
        rows = max(1, BLOCK_CELLS // self.grid.cells)
        self.blocks = [(slice(i, i + rows), grid_rows(self.grid, slice(i, i + rows))) for i in range(0, B, rows)] \
            if B > rows else [(slice(None), self.grid)]

    def _operator(self, rows, grid, q1, m, q3, t):
        """The KT tendencies of the scenes ``rows`` (with their ``grid``) at state (q₁, m, q₃) and times t."""
        source = None
        if self.source is not None:
            parts = zip(*(self._source_terms(grid.nu, float(tb), rows) for tb in t))
            source = tuple(np.asarray(x, float).reshape(q1.shape) for x in parts)
        return tendencies(q1, m, grid, self.numerics, self.q1_tol[rows], source, q3,
                          None if self.eta is None else self.eta[rows])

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

    def _tendencies(self, q1, m, t, q3=None):
        if len(self.blocks) == 1:
            return self._operator(slice(None), self.grid, q1, m, q3, t)
        parts = [self._operator(rows, grid, q1[rows], m[rows], None if q3 is None else q3[rows], t[rows])
                 for rows, grid in self.blocks]
        return Tendencies(*(None if values[0] is None else np.concatenate(values) for values in zip(*parts)))

    def run(self):
        tend = self._shed()
        self._record(tend)
        self._stop(self.active & self._at_rest(tend))
        self._refuse_beyond_budget(tend)
        self._remember()
        while self.active.any():
            self._stop(self.active & self._at_rest(tend))
            if not self.active.any():
                break
            t_before = self.t.copy()
            self._step(tend, self._step_size(tend))
            tend = self._shed()
            self._record(tend)
            self._halt(self.active & ((self.steps >= self.max_steps) | self._collapsed(self.t - t_before)))
            self._remember()
            if self.progress is not None:
                ends = np.array([s.t_end for s in self.scenes])
                self.progress(float(np.min(np.where(self.active, self.t / ends, 1.0))))
        return [self._result(b) for b in range(len(self.scenes))]

    def _at_rest(self, tend):
        """Every cell at rest and held by friction: a fixed point of the scheme."""
        still = np.all(self.m == 0.0, axis=-1)
        if not still.any():  # the usual answer while anything moves, at one operation
            return still
        held = (np.abs(tend.R) <= tend.friction) | (self.q1 < self.q1_tol)  # dry cells cannot move
        return still & np.all((tend.L1 == 0.0) & held, axis=-1)

    def _step_size(self, tend):
        speed = tend.speed[:, 0]
        self._refuse_lost(self.active & ~np.isfinite(speed), speed)
        with np.errstate(divide="ignore"):
            tau = np.where(speed > 0.0, self.cfl * self.grid.dnu / speed, np.inf)
        return np.minimum(tau, self._target() - self.t)

    def _step(self, tend, tau):
        """One SSP-RK step of every active scene, redone with a smaller τ where a stage breaks the CFL bound."""
        active = self.active
        while True:
            q1, m, q3, stage_speed = self._stages(tend, tau)
            limit = POSITIVITY_CFL * self.grid.dnu
            broken = active & ~(tau * stage_speed <= limit * (1 + 1e-12))  # a NaN speed breaks it too
            if not broken.any():
                break
            self.rejected += broken
            self._refuse_lost(broken & ~(np.isfinite(stage_speed) & (tau > 1e-12 * self.t.clip(1.0))), stage_speed)
            tau = np.where(broken, self.cfl * self.grid.dnu / stage_speed, tau)
        if active.all():
            self.q1, self.m, self.q3 = q1, m, q3
        else:
            live = active[:, None]
            self.q1 = np.where(live, q1, self.q1)
            self.m = np.where(live, m, self.m)
            if q3 is not None:
                self.q3 = np.where(live, q3, self.q3)
        reached = active & (tau >= self._target() - self.t)
        self.t = np.where(active, np.where(reached, self._target(), self.t + tau), self.t)
        self.steps += active

    def _refuse_lost(self, lost, speed):
        """A blow-up, not a stiff moment (a non-finite speed, or Δt at round-off): say so rather than
        retry forever or let a NaN into the result."""
        if lost.any():
            b = int(np.nonzero(lost)[0][0])
            raise FloatingPointError(f"scene {b}: the step size collapsed at t = {self.t[b]:.6g} (local speed "
                                     f"{speed[b]:.3g}); the state is leaving the model's range")

    def _refuse_drained(self, rows, q1, tau):
        """h ≥ 0 always: the scheme keeps q₁ ≥ 0 under its CFL bound, but a ``source`` can drain
        more than a cell holds. Refuse that step rather than clamp mass away unaccounted."""
        drained = q1 < 0.0
        if drained.any():
            r, j = (int(i[0]) for i in np.nonzero(drained))
            b = np.arange(len(self.scenes))[rows][r]
            raise ValueError(f"source: in scene {b} at t = {self.t[b]:.6g} (step {tau[r]:.3g}) the source drains "
                             f"more mass than the cell at nu = {self.grid.nu[j]:.6g} holds (q1 would be "
                             f"{q1[r, j]:.3g} < 0); a drain s1 must vanish where h does, e.g. s1 = -rate * q1")

    def _shed(self):
        """Shed the cells of the active scenes that lost contact (ψ ≥ 0, ``shedding``); return the
        tendencies of the state after it (those whose ψ decided it, if nothing was shed)."""
        tend = self._tendencies(self.q1, self.m, self.t, self.q3)
        lifting = tend.psi >= 0.0
        if not lifting.any():  # the usual answer, at two operations
            return tend
        lost = self.grid.shedding & self.active[:, None] & lifting & (self.q1 > 0.0)
        if not lost.any():
            return tend
        shed(self.q1, self.m, lost, tend.u, self.ledgers, self.t, self.grid.nu, self.grid.dnu, self.q3)
        return self._tendencies(self.q1, self.m, self.t, self.q3)

    def _remember(self):
        """Keep (t, moving mass fraction): when a run settles is a threshold on it (``settling``)."""
        moving = np.sum(np.where(self.m != 0.0, self.q1, 0.0), axis=-1)
        self.history.append((self.t.copy(), moving / np.maximum(np.sum(self.q1, axis=-1), 1e-300), self.active.copy()))

    def _target(self):
        return np.array([self.times[b][min(self.next_out[b], len(self.times[b]) - 1)]
                         for b in range(len(self.scenes))])

    def _stages(self, tend, tau):
        """Every stage of one step: (q₁, m, q₃, the largest local speed of the later stages).
        A large batch goes through in blocks of rows, each block all its stages at once: the
        operator's temporaries then stay in cache. Rows never mix, so this is the same bit for bit."""
        if len(self.blocks) == 1:
            return self._block_stages(slice(None), self.grid, tend, tau)
        q1, m = np.empty_like(self.q1), np.empty_like(self.m)
        q3 = None if self.q3 is None else np.empty_like(self.q3)
        stage_speed = np.empty_like(tau)
        for rows, grid in self.blocks:
            part = Tendencies(*(None if value is None else value[rows] for value in tend))
            q1[rows], m[rows], q3_rows, stage_speed[rows] = self._block_stages(rows, grid, part, tau[rows])
            if q3 is not None:
                q3[rows] = q3_rows
        return q1, m, q3, stage_speed

    def _block_stages(self, rows, grid, tend, tau):
        tau_col = tau[:, None]
        q1_0, m_0, q3_0 = self.q1[rows], self.m[rows], None if self.q3 is None else self.q3[rows]
        q1, m, q3 = q1_0, m_0, q3_0
        dry = self.q1_tol[rows]
        stage_speed = np.zeros(len(tau))
        for i, a in enumerate(self.weights):
            if i > 0:
                tend = self._operator(rows, grid, q1, m, q3, self.t[rows] + tau * _stage_time(self.weights, i))
                stage_speed = np.maximum(stage_speed, tend.speed[:, 0])
            q1_euler = q1 + tau_col * tend.L1
            m_euler = clamp(m + tau_col * tend.R, tau_col * tend.friction)
            q1 = q1_euler if a == 0.0 else a * q1_0 + (1.0 - a) * q1_euler
            if self.source is not None:
                self._refuse_drained(rows, q1, tau)
            # The cells friction stopped in this stage are 0 (``clamp``) and stay so; a first stage
            # (a = 0) is its Euler step.
            m = m_euler if a == 0.0 else np.where(m_euler == 0.0, 0.0, a * m_0 + (1.0 - a) * m_euler)
            # Dry cells (q₁ < q₁,tol) carry no momentum: numerical fluxes cannot hand a near-empty
            # cell a velocity, and a film thinner than the tolerance does not creep.
            m = np.where(q1 < dry, 0.0, m)
            if q3 is not None:
                q3 = a * q3_0 + (1.0 - a) * (q3 + tau_col * tend.L3)
        return q1, m, q3, stage_speed

    def _record(self, tend):
        """Store the snapshots whose time has been reached; finish scenes that reached t_end
        (``tend``: the tendencies at the current state)."""
        for b in np.nonzero(self.active)[0]:
            times = self.times[b]
            while self.next_out[b] < len(times) and self.t[b] >= times[self.next_out[b]]:
                self.snapshots[b].append((times[self.next_out[b]], self.q1[b].copy(), self.m[b].copy(), self._q3(b)))
                self.next_out[b] += 1
            if self.next_out[b] == len(times):
                self.active[b] = False
                self.t_final[b] = self.t[b]
        ended = ~self.active & ~self.stopped & (self.t_final == self.t)
        if ended.any():  # reached t_end: say whether it is at rest there too
            self.stopped |= ended & self._at_rest(tend)

    def _stop(self, mask):
        """Scenes at rest: the remaining snapshots are the (fixed-point) current state."""
        for b in np.nonzero(mask)[0]:
            self.active[b] = False
            self.stopped[b] = True
            self.t_final[b] = self.t[b]
            for time in self.times[b][self.next_out[b]:]:
                self.snapshots[b].append((time, self.q1[b].copy(), self.m[b].copy(), self._q3(b)))
            self.next_out[b] = len(self.times[b])

    def _refuse_beyond_budget(self, tend):
        """The work a run will take, estimated before it starts: the CFL step of the initial state
        against t_end (plus one step per output time). Past ``numerics.max_steps`` it is refused,
        rather than left to run for hours (μ_E = 1e-3: Δt ≈ 6e-8)."""
        speed = tend.speed[:, 0]
        with np.errstate(divide="ignore", invalid="ignore"):
            tau = np.where(speed > 0.0, self.cfl * self.grid.dnu / speed, np.inf)
        for b in np.nonzero(self.active & np.isfinite(speed))[0]:
            scene = self.scenes[b]
            estimate = (scene.t_end - self.t[b]) / tau[b] + len(self.times[b])
            if estimate > scene.max_steps:
                raise SceneError(f"numerics.max_steps = {scene.max_steps}: scene {b} would take about {estimate:.3g} "
                                 f"steps (its first CFL step is {tau[b]:.3g} against numerics.t_end = {scene.t_end:g}); "
                                 "shorten t_end, or raise numerics.max_steps to run it anyway")

    def _collapsed(self, tau):
        """The step-collapse guard: a step size that, held to t_end, would take the run past
        ``numerics.max_steps``, for COLLAPSE_STEPS steps in a row. A stiff moment passes in a few
        steps; a collapse (a near-empty cell's spurious speed) does not, and is stopped when it
        starts instead of after max_steps tiny steps."""
        ends = np.array([s.t_end for s in self.scenes])
        with np.errstate(divide="ignore", invalid="ignore"):
            projected = self.steps + np.where(tau > 0.0, (ends - self.t) / tau, np.inf)
        over = self.active & (projected > self.max_steps)
        self.over_budget = np.where(over, self.over_budget + 1, 0)
        return self.over_budget >= COLLAPSE_STEPS

    def _halt(self, mask):
        """Scenes that reached ``numerics.max_steps`` before t_end stop cleanly: the current state
        becomes their last snapshot (at the time reached), with stop_reason = "max_steps"."""
        for b in np.nonzero(mask)[0]:
            self.active[b] = False
            self.halted[b] = True
            self.t_final[b] = self.t[b]
            if not self.snapshots[b] or self.snapshots[b][-1][0] < self.t[b]:
                self.snapshots[b].append((float(self.t[b]), self.q1[b].copy(), self.m[b].copy(), self._q3(b)))
            why = f"after numerics.max_steps = {self.max_steps[b]} steps" if self.steps[b] >= self.max_steps[b] else \
                (f"after {self.steps[b]} steps: its step size collapsed (the last {COLLAPSE_STEPS} would each take it "
                 f"past numerics.max_steps = {self.max_steps[b]} before t_end)")
            warnings.warn(f"scene {b}: stopped {why} at t = {self.t[b]:.6g} < t_end = {self.scenes[b].t_end:g} "
                          "(stop_reason = \"max_steps\")", RuntimeWarning, stacklevel=4)

    def _q3(self, b):
        return None if self.q3 is None else self.q3[b].copy()

    def _result(self, b):
        grid, scene = self.grid, self.scenes[b]
        t = np.array([s[0] for s in self.snapshots[b]])
        q1 = np.stack([s[1] for s in self.snapshots[b]])
        m = np.stack([s[2] for s in self.snapshots[b]])
        g, sqrt_g = grid.g[b], grid.sqrt_g[b]
        eps, omega = grid.epsilon[b, 0], grid.omega[b, 0]
        u = balance.velocity_from_momentum(q1, m, sqrt_g, self.q1_tol[b, 0])
        h = balance.depth_from_mass(q1, g)
        H = balance.vertical_extent(q1, sqrt_g)
        ledger = self.ledgers[b]
        mass_final = float(q1[-1].sum() * grid.dnu)
        mass_initial = float(self.mass_initial[b])
        moving = float(q1[-1][m[-1] != 0.0].sum() * grid.dnu)
        j = int(np.argmax(H[-1]))
        summary = {
            "mass_initial": mass_initial, "mass_final": mass_final, "mass_shed": ledger.total(),
            "shed_fraction": ledger.total() / mass_initial if mass_initial > 0 else 0.0,
            "t_final": float(self.t_final[b]), "stopped": bool(self.stopped[b]),
            "moving_fraction": moving / mass_final if mass_final > 0 else 0.0,
            "steps": int(self.steps[b]), "H_max": float(H[-1, j]), "nu_H_max": float(grid.nu[j]),
            "mass_shed_prograde": ledger.total(+1), "mass_shed_retrograde": ledger.total(-1),
            "mass_shed_at_rest": ledger.total(0),  # ū₂ = 0 when it left; the three sum to mass_shed
            "rejected_steps": int(self.rejected[b]),
            "stop_reason": "max_steps" if self.halted[b] else
            "rest" if self.stopped[b] and self.t_final[b] < scene.t_end else "t_end",
            # A run that stops at rest before t_end copies its rest state into the snapshots it has
            # not reached: t_rest is when it came to rest (None otherwise), the snapshots at
            # t > t_rest are that state.
            "t_rest": float(self.t_final[b]) if self.stopped[b] and self.t_final[b] < scene.t_end else None,
            "rest_snapshots": int(np.sum(t > self.t_final[b])) if self.stopped[b] else 0,
            **_yield_summary(admissibility(scene, self.q1[b], self.m[b], float(self.q1_tol[b, 0]))),
        }
        history = self._history(b)
        summary |= settling.summary(*history)
        phi = None
        if scene.mixture is not None:
            q3 = np.stack([s[3] for s in self.snapshots[b]])
            phi = mixture.small_fraction(q1, q3)
            summary |= mixture.summary(q1[-1], q3[-1], float(self.small_initial[b]), float(self.big_initial[b]),
                                       ledger, grid.dnu)
        return Result(scene=scene, nu=grid.nu.copy(), t=t, h=h, u=u, H=H, q1=q1,
                      q2=balance.q2_from_momentum(m, q1, eps, omega), summary=summary, shed=ledger.arrays(), phi=phi,
                      history=dict(zip(("history_t", "history_moving_fraction"), history)))

    def _history(self, b):
        """Scene b's (t, moving mass fraction) after every step it took (and at t = 0)."""
        steps = [(t[b], moving[b]) for t, moving, active in self.history if active[b]]
        if not steps or steps[-1][0] != self.t_final[b]:
            steps.append((self.t_final[b], self.history[-1][1][b]))
        t, moving = (np.array(x) for x in zip(*steps))
        return t, moving


def _yield_summary(check):
    """The final state's yield check (``admissibility``): the largest ratios (None where a face
    is driven against no bound at all, δ = 0) and whether friction holds every resting face."""
    def finite(x):
        return x if np.isfinite(x) else None

    return {"yield_ratio_max": finite(check.max_face_ratio), "yield_ratio_profile_max": finite(check.max_profile_ratio),
            "admissible": bool(check.admissible)}


def _stage_time(weights, i):
    """Time offset, in units of τ, of the state that stage i differentiates (the output of
    stage i − 1): c = 1 after the first Euler step, then c ← (1 − a_j)(c + 1)."""
    c = 1.0
    for a in weights[1:i]:
        c = (1.0 - a) * (c + 1.0)
    return c
