"""regolith_ref: reference solver for regolith flow on a rotating, gravitating ellipse.

Layout (derivation → generated code → model → numerics → run/results → CLI/plots):

- ``derivation/`` (top level): SymPy notebooks; ``python -m derivation.build`` writes
  ``regolith_ref/_generated/``, the only place model formulas live in this package.
- ``regolith_ref.body``: the body analysis of §3 (thresholds, static band, regimes, lift-off).
- ``regolith_ref.scene``: the immutable, validated scene (the TOML contract).
- ``regolith_ref.grid`` → ``kt`` (Kurganov–Tadmor operator) → ``friction``, ``shedding``,
  ``timestepping`` → ``solver.solve`` → ``result``; ``equipotential`` for (4.4).
- ``regolith_ref.result_files.open_result`` reads a run's folder back (``result.npz`` or the
  NetCDF ``result.nc`` of ``regolith_ref.netcdf``).
- ``regolith_ref.cli`` and ``regolith_ref.plots``: the ``regolith`` command and figures.
"""

from regolith_ref.body import REGIMES, Body, StaticBand
from regolith_ref.equipotential import equipotential
from regolith_ref.result_files import open_result
from regolith_ref.scene import Initial, Scene, SceneError
from regolith_ref.solver import solve

__all__ = ["Body", "StaticBand", "REGIMES", "Scene", "Initial", "SceneError", "solve", "equipotential", "open_result"]
__version__ = "0.1.0"
