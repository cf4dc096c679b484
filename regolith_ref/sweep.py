"""Parameter sweeps: a grid of scenes run on an executor, one table of summaries.

The sweep file (TOML)::

    base = "../scenes/fig12a.toml"       # a scene file, relative to the sweep file, or an
                                         # inline scene: [base.body], [base.rotation], ...
    plot = ["shed_fraction", "H_max"]    # optional: keys of result.PLOTTABLE_KEYS to plot
    [sweep]                              # scene keys TABLE.KEY, each a non-empty list
    "rotation.omega" = [0.9, 1.0, 1.1]
    "regolith.delta_deg" = [10.0, 20.0]

The points are the product of the lists in file order (the last key varies fastest); each
point is the base scene with its values set, validated by ``Scene.from_dict`` before anything
runs. Keys joined by ``=`` share one list, e.g. ``"regolith.delta_deg=regolith.phi_deg"`` for
δ = φ (the paper's usual setting; a base without ``regolith.phi_deg`` also keeps φ = δ).

The output folder ``DIR``:

- ``grid.json``: every point's id, swept values and resolved scene: what makes two sweeps
  the same;
- ``points/<id>.json``: one per finished point, written atomically as it finishes: the values
  and the summary, or the error that stopped it (a failing point does not stop the others);
- ``sweep.csv``, ``sweep.json``: one row per point, in grid order: ``point``, the swept
  values, the summary keys (``SUMMARY_KEYS`` first, then the others ``solve`` returns), ``error``;
- ``sweep.nc``: the same table as a NetCDF4 grid, a dimension per swept key
  (``regolith_ref.sweep_dataset``);
- ``<key>.png``: each plotted key against the first swept key, a curve per combination of
  the others.

Re-running into a folder that holds the same sweep resumes it: points already finished are
skipped, failed ones are retried. A folder that holds a different sweep is refused
(``SweepError``) unless ``force``: then every point runs afresh in a hidden sibling folder that
replaces ``DIR`` when the sweep ends (or is interrupted: the finished points are kept, to be
resumed). ``regolith_ref.output`` sets which folders are refused even with ``force`` (the
current folder, the home folder, a folder of someone else's files, ...).

Points sharing ``cells`` and numerics go through ``solve``'s batch axis in chunks of at most
``BATCH`` scenes, and of at most half a worker's share of the group, so that even a small group
spreads over the workers, a slow chunk is balanced by the others and an interrupt loses little. Chunks go to any ``concurrent.futures.Executor``: a local
process pool, or a Dask cluster through ``distributed.Client.get_executor()``.
"""

from concurrent.futures import as_completed
from dataclasses import asdict, dataclass, field, replace
import csv
import io
import itertools
import json
import math
import os
import pathlib
import signal

from regolith_ref import backends, output
from regolith_ref.result import PLOTTABLE_KEYS, SUMMARY_KEYS, atomic_write
from regolith_ref.scene import Scene, SceneError, read_toml
from regolith_ref.solver import solve

# A batch advances until its slowest scene ends, so a larger chunk can keep finished scenes
# waiting; eight amortises the per-step Python overhead at modest N without much of that.
BATCH = 8
_FILE_KEYS = ("base", "sweep", "plot")


class SweepError(ValueError):
    """A bad sweep file or output folder: the message names the key and the allowed range."""


@dataclass(frozen=True)
class Point:
    """One grid point: its id (its place in grid order), swept values and validated scene."""

    id: str
    values: dict
    scene: Scene


@dataclass(frozen=True)
class Sweep:
    """The validated grid: swept keys, points in grid order, summary keys to plot, and the
    files it was read from (which an output folder must not hold)."""

    keys: tuple
    points: tuple
    plot: tuple
    sources: tuple = field(default=(), compare=False)
    values: tuple = field(default=(), compare=False)  # each swept key's list, in order: the grid's axes

    @classmethod
    def from_toml(cls, path):
        path = pathlib.Path(path)
        mapping = _read_toml(path, "sweep file")
        sweep = cls.from_dict(mapping, path.parent)
        return replace(sweep, sources=(path, *sweep.sources))

    @classmethod
    def from_dict(cls, mapping, root):
        """The sweep of a mapping; ``root`` is the folder a ``base`` path is relative to."""
        unknown = set(mapping) - set(_FILE_KEYS)
        if unknown:
            raise SweepError(f"unknown key {sorted(unknown)[0]!r}: allowed keys are {', '.join(_FILE_KEYS)}")
        base = _base(mapping.get("base"), pathlib.Path(root))
        sources = (pathlib.Path(root) / mapping["base"],) if isinstance(mapping.get("base"), str) else ()
        axes = _axes(mapping.get("sweep"))
        plot = mapping.get("plot", [])
        if not isinstance(plot, list) or not all(isinstance(k, str) for k in plot):
            raise SweepError(f"plot must be a list of summary keys from {', '.join(PLOTTABLE_KEYS)} (got {plot!r})")
        for key in plot:
            if key not in PLOTTABLE_KEYS:
                raise SweepError(f"plot key {key!r} is not a summary key: allowed are {', '.join(PLOTTABLE_KEYS)}")
        keys = tuple(axes)
        combos = list(itertools.product(*axes.values()))
        width = max(4, len(str(len(combos) - 1)))
        points = tuple(Point(f"{i:0{width}d}", dict(zip(keys, combo)), _point_scene(base, keys, combo))
                       for i, combo in enumerate(combos))
        return cls(keys=keys, points=points, plot=tuple(plot), sources=sources, values=tuple(map(tuple, axes.values())))

    def grid(self):
        """What ``grid.json`` holds (JSON types: a folder holds the same sweep iff it is equal)."""
        doc = {"keys": list(self.keys),
               "points": [{"point": p.id, "values": p.values, "scene": asdict(p.scene)} for p in self.points]}
        return json.loads(json.dumps(doc, allow_nan=False))


def _read_toml(path, what):
    return read_toml(path, what, SweepError)


def _base(base, root):
    if isinstance(base, str):
        base = _read_toml(root / base, "base scene")
    elif not isinstance(base, dict):
        raise SweepError("base must be a scene file path (relative to the sweep file) or an inline [base] scene")
    try:
        Scene.from_dict(base)
    except SceneError as error:
        raise SweepError(f"base scene: {error}") from None
    return base


def _axes(sweep):
    """The swept keys and their values; ``[sweep]`` may hold ``"table.key" = [...]`` or
    ``[sweep.table]`` subtables (TOML's unquoted dotted keys)."""
    if not isinstance(sweep, dict) or not sweep:
        raise SweepError('[sweep] is required: scene keys TABLE.KEY with lists of values, e.g. "rotation.omega" = [0.3, 0.5]')
    axes = {}
    for name, entry in sweep.items():
        leaves = {f"{name}.{k}": v for k, v in entry.items()} if isinstance(entry, dict) else {name: entry}
        for key, values in leaves.items():
            if any(part.count(".") != 1 for part in key.split("=")):
                raise SweepError(f"sweep key {key!r} must be a scene key TABLE.KEY, e.g. \"rotation.omega\", "
                                 f"or keys that share the values, e.g. \"regolith.delta_deg=regolith.phi_deg\"")
            if key in axes:
                raise SweepError(f"sweep key {key!r} is given twice")
            if not isinstance(values, list) or not values:
                raise SweepError(f"sweep key {key!r} must be a non-empty list of values (got {values!r})")
            axes[key] = values
    return axes


def _point_scene(base, keys, combo):
    mapping = {table: dict(entries) if isinstance(entries, dict) else entries for table, entries in base.items()}
    for key, value in zip(keys, combo):
        for part in key.split("="):
            table, name = part.split(".")
            entries = mapping.setdefault(table, {})
            if not isinstance(entries, dict):
                raise SweepError(f"base [{table}] must be a table")
            entries[name] = value
    try:
        scene = Scene.from_dict(mapping)
        backends.require(scene.backend)  # an optional backend not installed: refused before anything runs
        return scene
    except SceneError as error:
        where = ", ".join(f"{k} = {v!r}" for k, v in zip(keys, combo))
        raise SweepError(f"{error} (sweep point {where})") from None


def check_folder(sweep, out, force=False):
    """``(folder, replace)``: the resolved ``out`` and whether the sweep replaces what it holds;
    ``SweepError`` unless ``out`` is absent, empty, holds this sweep (to resume), or ``force``
    is set and it is a folder this program wrote (``output.check``)."""
    try:
        folder, held = output.check(out, "sweep", force=force, inputs=sweep.sources)
    except output.OutputError as error:
        raise SweepError(str(error)) from None
    if held and not force:
        try:
            grid = json.loads((folder / "grid.json").read_text())
        except (OSError, ValueError):
            raise SweepError(f"--out {str(out)!r} exists and holds no sweep; pass --force to replace it") from None
        if grid != sweep.grid():
            raise SweepError(f"--out {str(out)!r} holds a different sweep; pass --force to replace it")
    return folder, held and force


@dataclass(frozen=True)
class Outcome:
    rows: list
    ran: int
    failed: int


def run_sweep(sweep, out, executor, workers=1, force=False, progress=None, argv=()):
    """Run the points of ``sweep`` not yet finished in ``out`` on ``executor``; write the tables
    and plots. ``workers`` (how many chunks the executor runs at once) sets the chunk size;
    ``progress(fraction)`` is called as points finish; ``argv`` is recorded in the folder's marker."""
    folder, replace = check_folder(sweep, out, force)
    try:
        staging = output.Staging(folder, "sweep", argv) if replace else output.in_place(folder, "sweep", argv)
    except output.OutputError as error:
        raise SweepError(str(error)) from None
    if not replace:
        return _run_into(sweep, folder, executor, workers, progress)
    try:
        outcome = _run_into(sweep, staging.path, executor, workers, progress)
    except Exception:
        staging.discard()
        raise
    except BaseException:  # interrupted: the points finished so far replace the old sweep, to resume
        staging.commit()
        raise
    staging.commit()
    return outcome


def _run_into(sweep, out, executor, workers, progress):
    (out / "points").mkdir(exist_ok=True)
    _write_json(out / "grid.json", sweep.grid())
    pending = [p for p in sweep.points if not _finished(out, p)]
    done = len(sweep.points) - len(pending)
    if progress is not None:
        progress(done / len(sweep.points))
    futures = {executor.submit(solve_chunk, [p.scene for p in chunk]): chunk for chunk in _chunks(pending, workers)}
    try:
        for future in as_completed(futures):
            chunk = futures[future]
            _record(out, chunk, future)
            del futures[future]
            done += len(chunk)
            if progress is not None:
                progress(done / len(sweep.points))
    except BaseException:
        for future in futures:
            future.cancel()
        for future, chunk in futures.items():  # chunks that finished while the loop was interrupted
            if future.done() and not future.cancelled():
                _record(out, chunk, future)
        raise
    rows = [_row(p, json.loads((out / "points" / f"{p.id}.json").read_text())) for p in sweep.points]
    _write_tables(sweep, out, rows)
    return Outcome(rows=rows, ran=len(pending), failed=sum(row["error"] is not None for row in rows))


def _record(out, chunk, future):
    """Write each point of a finished chunk to ``points/<id>.json``."""
    try:
        outcomes = future.result()
    except Exception as error:  # the executor lost the chunk (a worker died, ...)
        outcomes = [_failure(error)] * len(chunk)
    for point, outcome in zip(chunk, outcomes):
        _write_json(out / "points" / f"{point.id}.json", {"point": point.id, "values": point.values, **outcome})


def _finished(out, point):
    """Whether ``out`` records this point as finished without error."""
    try:
        record = json.loads((out / "points" / f"{point.id}.json").read_text())
    except (OSError, ValueError):
        return False
    return record.get("error") is None and record.get("values") == json.loads(json.dumps(point.values))


def _chunks(points, workers):
    groups = {}
    for p in points:
        groups.setdefault(p.scene.batch_key, []).append(p)
    for group in groups.values():
        size = max(1, min(BATCH, math.ceil(len(group) / (2 * max(1, workers)))))
        for start in range(0, len(group), size):
            yield group[start:start + size]


def solve_chunk(scenes):
    """``{"summary", "error"}`` of each scene, solved as one batch; when the batch fails, each
    scene is solved alone so that only the failing ones are recorded as failed."""
    try:
        results = solve(list(scenes))
    except Exception as error:
        if len(scenes) == 1:
            return [_failure(error)]
        return [outcome for scene in scenes for outcome in solve_chunk([scene])]
    return [_outcome(r.summary) for r in results]


def _outcome(summary):
    try:
        json.dumps(summary, allow_nan=False)
    except ValueError:
        bad = sorted(k for k, v in summary.items() if isinstance(v, float) and not math.isfinite(v))
        return {"summary": None, "error": f"non-finite summary: {', '.join(bad)}"}
    return {"summary": summary, "error": None}


def _failure(error):
    return {"summary": None, "error": f"{type(error).__name__}: {error}"}


def _write_json(path, doc):
    atomic_write(path, lambda tmp: pathlib.Path(tmp).write_text(json.dumps(doc, indent=1, allow_nan=False) + "\n"))


def _row(point, record):
    return {"point": point.id, **point.values, **(record["summary"] or {}), "error": record["error"]}


def _columns(sweep, rows):
    extra = []
    for row in rows:
        extra += [k for k in row if k not in extra]
    fixed = ["point", *sweep.keys, *SUMMARY_KEYS]
    return fixed + [k for k in extra if k not in fixed and k != "error"] + ["error"]


def _cell(value):
    if value is None:
        return ""
    return value if isinstance(value, str) else json.dumps(value)


def _write_tables(sweep, out, rows):
    columns = _columns(sweep, rows)
    text = io.StringIO()
    writer = csv.writer(text, lineterminator="\n")
    writer.writerow(columns)
    writer.writerows([_cell(row.get(c)) for c in columns] for row in rows)
    atomic_write(out / "sweep.csv", lambda tmp: pathlib.Path(tmp).write_text(text.getvalue()))
    _write_json(out / "sweep.json", {"columns": columns, "rows": [{c: row.get(c) for c in columns} for row in rows]})
    from regolith_ref.sweep_dataset import write_sweep_dataset

    atomic_write(out / "sweep.nc", lambda tmp: write_sweep_dataset(sweep, rows, columns, tmp))
    if sweep.plot:
        from regolith_ref.sweep_plot import sweep_figure

        for key in sweep.plot:
            atomic_write(out / f"{key}.png", lambda tmp, key=key: sweep_figure(sweep, rows, key, tmp))


def executor(workers=None, scheduler=None):
    """Where a sweep's chunks run: a local process pool of ``workers`` (default: the CPU count), or
    the Dask cluster at ``scheduler``, through the same ``concurrent.futures`` interface. Returns
    (executor, workers, close, stop): ``close()`` when the sweep is done, ``stop()`` after an
    interrupt (it does not wait for running chunks)."""
    if scheduler is None:
        workers = int(workers or os.cpu_count() or 1)
        pool = _process_pool(workers)
        return pool, workers, pool.shutdown, lambda: _stop_pool(pool)
    client = _dask_client(scheduler)
    return client.get_executor(), max(1, sum(client.nthreads().values())), client.close, client.close


def _process_pool(workers):
    import concurrent.futures
    import multiprocessing

    # spawn: a forked child would inherit the parent's threads and locks (a Dask client's, say)
    return concurrent.futures.ProcessPoolExecutor(workers, mp_context=multiprocessing.get_context("spawn"),
                                                  initializer=_worker_ignores_ctrl_c)


def _worker_ignores_ctrl_c():
    """Ctrl-C reaches the whole process group: only the parent handles it (and stops the workers),
    so that no worker prints a traceback."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)


def _stop_pool(executor):
    """Shut the pool down without waiting for running chunks: terminate its workers (after an
    interrupt they would otherwise run on, or be orphaned, with the resource tracker)."""
    processes = list((executor._processes or {}).values())  # no public way before Python 3.14
    executor.shutdown(wait=False, cancel_futures=True)
    for process in processes:
        process.terminate()
    for process in processes:
        process.join()


def _dask_client(address):
    try:
        import distributed
    except ImportError:
        raise SweepError("--scheduler needs dask.distributed: pip install 'regolith_ref[dask]'") from None
    try:
        return distributed.Client(address)
    except (OSError, TimeoutError, ValueError) as error:
        raise SweepError(f"--scheduler {address!r}: cannot connect ({error})") from None
