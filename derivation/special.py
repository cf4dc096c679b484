"""Special functions the derivation needs beyond SymPy's own, with their 50-digit mpmath twins.

Each class is an undefined SymPy function: it stays symbolic in the notebooks, prints as the
SciPy routine in generated code and evaluates with mpmath in the oracle tests.
"""

import mpmath
import sympy as sp


class carlson_rd(sp.Function):
    """Carlson's symmetric integral R_D(x, y, z) = 3/2 ∫₀^∞ dt / ((t+z)^{3/2} √((t+x)(t+y)))."""

    nargs = 3


class ellipk_m1(sp.Function):
    """K(1 − p): the complete elliptic integral of the first kind near m = 1, p = 1 − m."""

    nargs = 1


class sign_nonzero(sp.Function):
    """sgn(x) with sgn(0) = +1: picks the cancellation-free root of a quadratic for every x."""

    nargs = 1

    @classmethod
    def eval(cls, x):
        if x.is_extended_negative:
            return sp.Integer(-1)
        if x.is_extended_nonnegative:
            return sp.Integer(1)
        return None


class nonzero_or_one(sp.Function):
    """x, or 1 where x = 0: the divisor of a removable 0/0 whose numerator vanishes there too."""

    nargs = 1


SCIPY_NAMES = {
    "carlson_rd": "elliprd",
    "ellipk_m1": "ellipkm1",
    "elliptic_k": "ellipk",
    "elliptic_e": "ellipe",
    "hyper": "hyp2f1",
}

MPMATH_FUNCTIONS = {
    "carlson_rd": mpmath.elliprd,
    "ellipk_m1": lambda p: mpmath.ellipk(1 - p),
    "elliptic_k": mpmath.ellipk,
    "elliptic_e": mpmath.ellipe,
    "hyper": mpmath.hyper,
    "sign_nonzero": lambda v: mpmath.mpf(-1) if v < 0 else mpmath.mpf(1),
    "nonzero_or_one": lambda v: v if v != 0 else mpmath.mpf(1),
}
