"""The backend the report scripts run on, and the header line that says how long a report took.

The compiled backend where Numba is installed: its results are the NumPy reference's bit for bit
(tests/backends/), so no number of a report but its timings depends on the choice; ``--backend
numpy`` runs the reference itself.
"""

import time

from regolith_ref import backends

DEFAULT = "numba" if backends.available("numba") else "numpy"


def add_argument(parser):
    """``--backend numpy|numba`` (default: ``DEFAULT``)."""
    parser.add_argument("--backend", choices=("numpy", "numba"), default=DEFAULT,
                        help=f"numerics.backend of every run (default here: {DEFAULT}; the results are the same bit for bit)")


def warm(backend):
    """Load the backend (the compiled one's functions from Numba's cache) before anything is timed."""
    from regolith_ref import Scene, solve

    solve(Scene(cells=64, t_end=0.05, backend=backend))


def started():
    """What ``regenerated`` measures from: (wall, CPU) clocks now."""
    return time.perf_counter(), time.process_time()


def regenerated(since, backend=None):
    """The header line: the report's regeneration time since ``since`` (``started()``), wall and CPU
    (on a shared machine the wall time also counts the neighbours), and the backend it ran on
    (None: a report that runs no scene)."""
    wall, cpu = time.perf_counter() - since[0], time.process_time() - since[1]
    on = "" if backend is None else ", on the NumPy reference" if backend == "numpy" else (
        f", on the {backend} backend (the NumPy reference's results bit for bit, tests/backends/)")
    return f"_Regenerated in {wall:.0f} s wall, {cpu:.0f} s CPU (one process){on}._"
