"""Grain shedding (§3.1, §3.3): where the basal pressure would be negative, ψ ≥ 0 with h > 0,
the grains of that cell leave the body for good. The ledger keeps every loss: when, where (ν),
how much mass (Σ q₁Δν) and the velocity it left with (ū₂ > 0 prograde, < 0 retrograde).
"""

from dataclasses import dataclass, field

import numpy as np


@dataclass
class Ledger:
    t: list = field(default_factory=list)
    nu: list = field(default_factory=list)
    mass: list = field(default_factory=list)
    u: list = field(default_factory=list)

    def arrays(self):
        return {f"shed_{name}": np.asarray(getattr(self, name), float) for name in ("t", "nu", "mass", "u")}

    def total(self, sign=0):
        mass, u = np.asarray(self.mass, float), np.asarray(self.u, float)
        if sign > 0:
            return float(np.sum(mass[u > 0]))
        if sign < 0:
            return float(np.sum(mass[u < 0]))
        return float(np.sum(mass))


def shed(q1, m, psi, u, enabled, ledgers, t, nu, dnu):
    """Remove the cells that lost contact; record them in each scene's ledger. In place."""
    lost = enabled & (psi >= 0.0) & (q1 > 0.0)
    if not lost.any():
        return
    for b, j in zip(*np.nonzero(lost)):
        ledger = ledgers[b]
        ledger.t.append(float(t[b]))
        ledger.nu.append(float(nu[j]))
        ledger.mass.append(float(q1[b, j] * dnu))
        ledger.u.append(float(u[b, j]))
    q1[lost] = 0.0
    m[lost] = 0.0
