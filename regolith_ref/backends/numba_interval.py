"""The controller's loop between two observations, compiled: every step of a batch that nothing
outside the scheme looks at runs here, and Python sees the run once per output time, rest, halt
or blow-up instead of once per step.

A step here is ``Controller.run``'s loop body as the NumPy backend takes it, in the same order and
with the same operations: Δt from the local speeds (``Stepper.step_size``), the SSP stages with
their rejection and redo (``Stepper.step``, ``timestepping.ssp_step``), the scenes' times and step
counts (``Controller._advance``), the step-collapse guard (``Controller._collapsed``), shedding
into a ledger buffer (``Stepper.shed``) and the history of the moving mass fraction
(``Controller._remember``, ``State.moving_fraction``, with NumPy's pairwise summation). Rows
never mix, so a row's redo is its own and the rows that are not running are not computed (their
state and tendencies do not change, so they are what NumPy would compute for them again).

``between_observations`` returns where the controller's own code must take over:

- ``BETWEEN``: after a whole step (or none), when an active scene is at rest (``Controller._stop``
  snapshots it) or a buffer is full;
- ``ADVANCED``: after one more step's update of (q₁, m, q₃, t) and before its shedding, when that
  step reaches an output time or the work budget (the controller interpolates its snapshots,
  sheds, halts); the step's start is in the ``prev`` buffers;
- ``HANDED_BACK``: nothing of this step done, when it would refuse (a non-finite speed, a step
  size at round-off, a source draining a cell): the controller takes the step itself, and
  refuses with its own message.

A ``source`` callback is Python: the loop calls it (``source_row``, in object mode) where the
NumPy stepper does, once per scene at each operator evaluation, at the same times.
"""

import threading

import numba
import numpy as np

from regolith_ref._generated.kernels_numba import _maximum, compiled
from regolith_ref._generated.scheme_numba import (advanced_time, drained, finite, held, lifts_off, moving_mass,
                                                  redo_size, runs_over, stage_kept, step_lost, step_size)
from regolith_ref.backends.numba_kt import row_stage, row_tendencies, tendencies

BETWEEN, ADVANCED, HANDED_BACK = 0, 1, 2
PW_BLOCKSIZE = 128  # numpy's pairwise summation: blocks of at most this many, eight accumulators
# Per thread, the steppers whose loop is running, innermost last (``NumbaStepper.between_observations``
# pushes itself around the call): ``source_row``, called from the loop in object mode, reaches the
# source of the one that called it.
_RUNNING = threading.local()


def running():
    """This thread's running steppers (a list, innermost last)."""
    return _RUNNING.__dict__.setdefault("steppers", [])


def source_row(b, t, out):
    """Python, called from the compiled loop: the running stepper's ``source(nu, t)`` of scene b
    (``Stepper._source_terms``, its checks) into ``out[:, b]``, each term as ``Stepper.operator``
    makes it (``numpy.asarray(x, float)`` to the row's shape)."""
    stepper = running()[-1]
    terms = stepper._source_terms(stepper.grid.nu, t, slice(b, b + 1))
    if len(terms) != out.shape[0]:
        raise ValueError(f"source(nu, t) must return as many terms at every call ({out.shape[0]} before, "
                         f"{len(terms)} at t = {t:.6g})")
    for k, x in enumerate(terms):
        out[k, b] = np.asarray(x, float).reshape(out.shape[2])


@compiled
def _sourced(b, t, source):
    """The source terms of scene b at time t into ``source`` (k, B, N), where there is a source."""
    if source.shape[1] > 0:
        with numba.objmode():
            source_row(b, t, source)


@compiled
def _block_sum(a, start, n):
    """numpy's pairwise summation of a block of n ≤ 128: eight partial sums, then the rest in order."""
    if n < 8:
        res = 0.0
        for i in range(n):
            res += a[start + i]
        return res
    r0, r1, r2, r3 = a[start], a[start + 1], a[start + 2], a[start + 3]
    r4, r5, r6, r7 = a[start + 4], a[start + 5], a[start + 6], a[start + 7]
    i = 8
    while i < n - (n % 8):
        r0 += a[start + i]
        r1 += a[start + i + 1]
        r2 += a[start + i + 2]
        r3 += a[start + i + 3]
        r4 += a[start + i + 4]
        r5 += a[start + i + 5]
        r6 += a[start + i + 6]
        r7 += a[start + i + 7]
        i += 8
    res = ((r0 + r1) + (r2 + r3)) + ((r4 + r5) + (r6 + r7))
    while i < n:
        res += a[start + i]
        i += 1
    return res


@compiled
def pairwise_sum(a):
    """``numpy.sum`` of a contiguous float64 row as NumPy adds it: the pairwise summation of
    numpy/_core/src/umath/loops_utils.h.src (blocks of ≤ 128, halves cut at a multiple of 8, left
    plus right), added to the identity 0. Its recursion kept on a stack (a cached Numba function
    cannot call itself)."""
    starts, sizes = np.empty(128, np.int64), np.empty(128, np.int64)  # size −1: add the last two values
    values = np.empty(64)
    starts[0], sizes[0] = 0, a.shape[0]
    top, count = 1, 0
    while top > 0:
        top -= 1
        start, n = starts[top], sizes[top]
        if n < 0:
            count -= 1
            values[count - 1] = values[count - 1] + values[count]
        elif n <= PW_BLOCKSIZE:
            values[count] = _block_sum(a, start, n)
            count += 1
        else:
            n2 = n // 2
            n2 -= n2 % 8
            starts[top], sizes[top] = 0, -1
            starts[top + 1], sizes[top + 1] = start + n2, n - n2
            starts[top + 2], sizes[top + 2] = start, n2
            top += 3
    return 0.0 + values[0]


@compiled
def moving_fraction(q1, m, scratch):
    """``State.moving_fraction`` of one row: the mass of the moving cells (m ≠ 0) over the mass."""
    for j in range(q1.shape[0]):
        scratch[j] = moving_mass(q1[j], m[j])
    return pairwise_sum(scratch) / _maximum(pairwise_sum(q1), 1e-300)


@compiled
def at_rest(q1, m, L1, R, friction, q1_tol):
    """``Controller.at_rest`` of one row: every cell at rest (m = 0) and ``held``."""
    for j in range(q1.shape[0]):
        if m[j] != 0.0:
            return False
    for j in range(q1.shape[0]):
        if not held(L1[j], R[j], friction[j], q1[j], q1_tol):
            return False
    return True


@compiled
def _stages(b, t, tau, weights, stage_times, variant, q1, m, q3, source, grid, numerics, q1_tol, tend, work,
            stage_speed, scratch):
    """``Stepper._stages`` of the scene ``b``: every SSP stage into ``work`` = (q₁, m, q₃, the
    stage tendencies), the stage tendencies one set of rows (6, N) that every scene reuses (only
    the stages of one scene need them at a time), a stage's source at t + τ × its
    ``stage_times``; the largest later-stage speed into ``stage_speed``. Returns whether a
    source drained a cell (q₁ < 0 after a stage: ``Stepper._refuse_drained`` refuses the step)."""
    w_q1, w_m, w_q3, w_tend = work
    mixture = q3.shape[0] > 0
    species = 5 if mixture else 0
    stage_speed[b] = 0.0
    for i in range(weights.shape[0]):
        if i == 0:
            L1, R, friction, L3 = tend[0, b], tend[1, b], tend[2, b], tend[species, b]
            c_q1, c_m, c_q3 = q1, m, q3
        else:
            L1, R, friction, L3 = w_tend[0], w_tend[1], w_tend[2], w_tend[species]
            _sourced(b, t[b] + tau[b] * stage_times[i], source)
            speed = row_tendencies(variant, b, w_q1, w_m, w_q3, source, grid, numerics, L1, R, friction, w_tend[3],
                                   w_tend[4], L3, scratch)
            stage_speed[b] = _maximum(stage_speed[b], speed)
            c_q1, c_m, c_q3 = w_q1, w_m, w_q3
        row_stage(weights[i], b, q1, m, q3, c_q1, c_m, c_q3, L1, R, friction, L3, tau, q1_tol, w_q1, w_m, w_q3)
        if source.shape[1] > 0:
            for j in range(q1.shape[1]):
                if drained(w_q1[b, j]):
                    return True
    return False


@compiled
def between_observations(weights, variant_of, grid, numerics, plan, state, counters, tend, speed, work,
                         prev, shedding, nu, ledger, history, source, scratch):
    """Steps of the active scenes until the controller must look (the module's codes); returns
    (code, whole steps taken). ``plan`` = (cfl, t_end, the next output time, max_steps, the
    collapse guard's length, the positivity bound (τa ≤ it), each stage's time offset in units of
    τ (``timestepping.stage_time``)); ``state`` = (q₁, m, q₃, t, active)
    and ``counters`` = (steps, rejected, over_budget) are the controller's, updated in place;
    ``tend``, ``speed``: the tendencies at the state, kept current; ``work``: the stages'
    (``_stages``); ``prev`` = (q₁, m, q₃, t) at the start of an ``ADVANCED`` step; ``ledger`` =
    (row, (t, ν, mass, ū₂, small)), count) and ``history`` = (t, moving fraction, count, the
    current moving fractions) buffers; ``source``: the buffer (k, B, N) of a ``source`` callback's
    terms (``source_row``; zero rows without one); ``scratch``: the operator's workspace
    (``numba_kt.workspace``)."""
    cfl, t_end, next_time, max_steps, collapse_steps, limit, stage_times = plan
    q1, m, q3, t, active = state
    steps, rejected, over_budget = counters
    prev_q1, prev_m, prev_q3, prev_t = prev
    ledger_row, ledger_values, ledger_count = ledger
    history_t, history_moving, history_count, moving = history
    q1_tol, dnu = grid[3], numerics[0]
    B, n = q1.shape
    mixture = q3.shape[0] > 0
    rows = np.nonzero(active)[0]
    tau, stage_speed, t_new = np.empty(B), np.empty(B), np.empty(B)
    redo, over = np.zeros(B, np.int64), np.zeros(B, np.bool_)
    single = np.arange(B).reshape(B, 1)  # each row as the one row of an operator call
    row = np.empty(n)
    w_q1, w_m, w_q3 = work[0], work[1], work[2]
    taken = 0
    pending = False  # a step taken whose commit, shedding and history are still to do
    while True:
        # Row by row, so that a row's arrays stay in cache from the end of one step to the stages
        # of the next: the last step's commit (Controller._advance), shedding (Stepper.shed) and
        # moving fraction (Controller._remember), whether the row is at rest; then, unless a row is
        # at rest or a step is lost, this step's size (Stepper.step_size) and stages, redone with
        # τ = cfl Δν/a where a later stage breaks τa ≤ Δν/2 (Stepper.step). What the controller's
        # order does first (rest, full buffers, then a step handed back) decides after the loop.
        resting, lost = False, False
        for b in rows:
            if pending:
                _commit(b, state, (w_q1, w_m, w_q3), t_new, counters, redo)
                _shed(b, single[b], variant_of[b], q1, m, q3, source, grid, numerics, tend, speed, scratch, shedding[b],
                      t[b], nu, ledger_row, ledger_values, ledger_count)
                moving[b] = moving_fraction(q1[b], m[b], row)
                resting = resting or at_rest(q1[b], m[b], tend[0, b], tend[1, b], tend[2, b], q1_tol[b])
            if resting or lost:
                continue
            if not finite(speed[b]):
                lost = True
                continue
            tau[b] = step_size(cfl[b], dnu, speed[b], t_end[b] - t[b])
            redo[b] = 0
            while True:
                if _stages(b, t, tau, weights, stage_times, variant_of[b], q1, m, q3, source, grid, numerics, q1_tol,
                           tend, work, stage_speed, scratch):
                    lost = True  # drained: the controller takes the step and refuses it
                    break
                if stage_kept(tau[b], stage_speed[b], limit):
                    break
                if step_lost(stage_speed[b], tau[b], t[b]):
                    lost = True
                    break
                redo[b] += 1
                tau[b] = redo_size(cfl[b], dnu, stage_speed[b])
        if pending:
            k = history_count[0]
            history_t[k] = t
            history_moving[k] = moving
            history_count[0] = k + 1
            taken += 1
        if resting or history_count[0] == history_t.shape[0] \
                or ledger_count[0] + rows.shape[0] * n > ledger_row.shape[0]:
            return BETWEEN, taken
        if lost:
            return HANDED_BACK, taken
        # Controller._advance; then whether Controller._record or _halt will act on this step
        observed = False
        for b in rows:
            t_new[b] = advanced_time(t[b], tau[b], t_end[b])
            over[b] = runs_over(steps[b] + 1, t_end[b] - t_new[b], t_new[b] - t[b], max_steps[b])
            observed |= t_new[b] >= next_time[b] or steps[b] + 1 >= max_steps[b] \
                or (over[b] and over_budget[b] + 1 >= collapse_steps)
        if observed:
            prev_t[:] = t
            for b in rows:
                prev_q1[b], prev_m[b] = q1[b], m[b]
                if mixture:
                    prev_q3[b] = q3[b]
                _commit(b, state, (w_q1, w_m, w_q3), t_new, counters, redo)
            return ADVANCED, taken
        for b in range(B):
            over_budget[b] = over_budget[b] + 1 if active[b] and over[b] else 0
        pending = True


@compiled
def _commit(b, state, new, t_new, counters, redo):
    """Row ``b`` takes its step (``Controller._advance``): the new (q₁, m, q₃) and t, one more
    step, its redos counted as rejections."""
    q1, m, q3, t, _ = state
    steps, rejected, _ = counters
    q1[b], m[b] = new[0][b], new[1][b]
    if q3.shape[0] > 0:
        q3[b] = new[2][b]
    t[b] = t_new[b]
    steps[b] += 1
    rejected[b] += redo[b]


@compiled
def _shed(b, row, variant, q1, m, q3, source, grid, numerics, tend, speed, scratch, shedding, t, nu, ledger_row,
          ledger_values, ledger_count):
    """``Stepper.shed`` of row ``b`` after a step: its tendencies; where it sheds (the cells that
    lost contact, ψ ≥ 0 with q₁ > 0, into the ledger), its tendencies again after."""
    _sourced(b, t, source)
    tendencies(variant, row, q1, m, q3, source, grid, numerics, tend, speed, scratch)
    if not shedding:
        return
    dnu, n = numerics[0], q1.shape[1]
    mixture = q3.shape[0] > 0
    lost = False
    for j in range(n):
        if lifts_off(tend[4, b, j], q1[b, j]):
            k = ledger_count[0]
            ledger_row[k] = b
            ledger_values[k, 0], ledger_values[k, 1] = t, nu[j]
            ledger_values[k, 2], ledger_values[k, 3] = q1[b, j] * dnu, tend[3, b, j]
            ledger_values[k, 4] = q3[b, j] * dnu if mixture else 0.0
            ledger_count[0] = k + 1
            q1[b, j], m[b, j] = 0.0, 0.0
            if mixture:
                q3[b, j] = 0.0
            lost = True
    if lost:
        _sourced(b, t, source)
        tendencies(variant, row, q1, m, q3, source, grid, numerics, tend, speed, scratch)
