"""regolith_ref: reference solver for regolith flow on a rotating, gravitating ellipse.

Layout (derivation → generated code → model → numerics → run/results → CLI/plots):

- ``derivation/`` (top level): SymPy notebooks; ``python -m derivation.build`` writes
  ``regolith_ref/_generated/``, the only place model formulas live in this package.
- ``regolith_ref.body``: the body analysis of §3 (thresholds, static band, regimes, lift-off).
- ``regolith_ref.cli``: the ``regolith`` command.
"""

from regolith_ref.body import REGIMES, Body, StaticBand

__all__ = ["Body", "StaticBand", "REGIMES"]
__version__ = "0.1.0"
