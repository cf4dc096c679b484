"""The report scripts' backend (reports/backend.py): the compiled one where Numba is installed, whose
results are the NumPy reference's bit for bit (tests/backends/), and the header line that states it
with the regeneration time."""

import argparse
import pathlib
import re

from regolith_ref import backends
from reports import backend


def test_the_reports_run_on_the_compiled_backend_where_it_is_installed():
    assert backend.DEFAULT == ("numba" if backends.available("numba") else "numpy")
    parser = argparse.ArgumentParser()
    backend.add_argument(parser)
    assert parser.parse_args([]).backend == backend.DEFAULT
    assert parser.parse_args(["--backend", "numpy"]).backend == "numpy"  # the reference on demand


def test_the_header_line_states_the_wall_and_cpu_time_and_the_backend(monkeypatch):
    clock = {"wall": 10.0, "cpu": 2.0}
    monkeypatch.setattr(backend.time, "perf_counter", lambda: clock["wall"])
    monkeypatch.setattr(backend.time, "process_time", lambda: clock["cpu"])
    since = backend.started()
    clock.update(wall=75.4, cpu=40.6)
    line = backend.regenerated(since, "numba")
    assert re.fullmatch(r"_Regenerated in 65 s wall, 39 s CPU \(one process\), on the numba backend \(.*\)\._", line), line
    assert backend.regenerated(since, "numpy") == "_Regenerated in 65 s wall, 39 s CPU (one process), on the NumPy reference._"
    assert backend.regenerated(since) == "_Regenerated in 65 s wall, 39 s CPU (one process)._"  # no scene run


# Reports without the line, and why: errata.md is written by hand; mutation.md gives its suite time in its
# score line and each mutant's in its table (a full run is hours, its outcomes kept and resumed);
# derivation.md is printed by the build; pyclaw_stoker.md is a section of performance.md's benchmark run.
WITHOUT = {"mutation.md", "derivation.md", "pyclaw_stoker.md", "errata.md"}


def test_every_generated_report_says_how_long_it_took_to_regenerate():
    """The header of each report a script writes (reports/make_*.py) has its regeneration time in its first lines."""
    root = pathlib.Path(__file__).resolve().parent.parent / "reports"
    checked = []
    for path in sorted(root.glob("*.md")):
        if path.name in WITHOUT:
            continue
        head = path.read_text().splitlines()[:6]
        assert any(line.startswith("_Regenerated in ") for line in head), (path.name, head)
        checked.append(path.name)
    assert {"paper.md", "convergence.md", "dem.md", "equipotential.md", "extremes.md", "bodies.md"} <= set(checked)
